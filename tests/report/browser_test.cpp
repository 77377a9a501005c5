// The HTML report in a real browser: headless Chromium loads the page from a file.
//
// How: `chromium --headless --dump-dom file:///...report.html#selftest` prints the DOM after the
// page has loaded. Opened with #selftest, the page's own script moves the time slider from the
// start to the end of the run, presses play and pause, and writes into <pre id="selftest"> what
// it saw: every window error and console.error (captured from the first script on), whether
// the vehicles moved, how many plots it drew. The test reads that element from the dumped DOM.
// `--screenshot` then renders the page and the scene diagram to PNG files, which are checked
// for content (not a blank page) and kept in the build tree (report-images/) for the README.
//
// The tests skip, with a message, only when Chromium cannot be started at all;
// tools/scripts/install-deps.sh installs it, so in CI they run.
#include <gtest/gtest.h>
#include <png.h>

#include <cmath>
#include <cstdlib>
#include <nlohmann/json.hpp>
#include <regex>

#include "tests/report/report_test_support.h"
#include "tools/case/case_reader.h"
#include "tools/report/results_json.h"

namespace smacfit::testing {
namespace {

using nlohmann::json;

// The flags this closed network and a root account need: no sandbox (root), no GPU, and no
// background connections (they are refused here and would stall or fail the run).
const char* kChromiumFlags =
    "--headless --no-sandbox --disable-gpu --disable-quic --no-first-run "
    "--disable-background-networking --disable-component-update --disable-sync "
    "--disable-dev-shm-usage --hide-scrollbars --mute-audio";

std::string find_chromium() {
  if (const char* configured = std::getenv("SMACFIT_CHROMIUM")) return configured;
  for (const char* name : {"chromium", "chromium-browser", "google-chrome"}) {
    if (run_command(std::string("command -v ") + name + " >/dev/null 2>&1") == 0) return name;
  }
  return "";
}

class BrowserTest : public ReportTestDir {
 protected:
  void SetUp() override {
    ReportTestDir::SetUp();
    chromium_ = find_chromium();
    if (chromium_.empty()) {
      GTEST_SKIP() << "chromium cannot be started: no chromium on the PATH (the Debian package "
                      "`chromium`; tools/scripts/install-deps.sh installs it)";
    }
    if (run_browser("--dump-dom about:blank", "probe.html") != 0 ||
        read_file(path("probe.html")).find("<html") == std::string::npos) {
      GTEST_SKIP() << "chromium cannot be started (" << chromium_
                   << "): " << read_file(path("browser-stderr.txt")).substr(0, 2000);
    }
  }

  // Runs the browser with a fresh profile; stdout to `out_name` in the test directory.
  int run_browser(const std::string& arguments, const std::string& out_name) {
    const std::string profile = path("profile-" + std::to_string(runs_++));
    return run_command("timeout 180 " + chromium_ + " " + kChromiumFlags +
                       " --user-data-dir=" + profile + " " + arguments + " >" + path(out_name) +
                       " 2>" + path("browser-stderr.txt") + " </dev/null");
  }

  // Prints `html` to `pdf` as a browser's "print to PDF" does, without its own header and footer.
  int print(const std::string& html, const std::string& pdf) {
    return run_browser("--no-pdf-header-footer --print-to-pdf=" + pdf + " \"file://" + html + "\"",
                       "print.txt");
  }

  // Prints `html` to PDF and returns the text of each page (pdftotext -layout), none when
  // pdftotext is not installed.
  std::vector<std::string> printed_pages(const std::string& html, const std::string& pdf) {
    EXPECT_EQ(print(html, pdf), 0) << read_file(path("browser-stderr.txt"));
    std::vector<std::string> pages;
    if (run_command("command -v pdftotext >/dev/null 2>&1") != 0) return pages;
    for (int page = 1; page < 100; ++page) {
      const std::string text_file = pdf + "." + std::to_string(page) + ".txt";
      if (run_command("pdftotext -layout -f " + std::to_string(page) + " -l " +
                      std::to_string(page) + " " + pdf + " " + text_file + " 2>/dev/null") != 0) {
        break;
      }
      pages.push_back(read_file(text_file));
    }
    return pages;
  }

  // Loads the page with #selftest and returns what its self-test wrote.
  json selftest(const std::string& html) {
    EXPECT_EQ(run_browser("--dump-dom \"file://" + html + "#selftest\"", "dom.html"), 0)
        << read_file(path("browser-stderr.txt"));
    const std::string dom = read_file(path("dom.html"));
    const std::string open = "<pre id=\"selftest\"";
    const std::size_t begin = dom.find(open);
    if (begin == std::string::npos) {
      ADD_FAILURE() << "no self-test element in the dumped DOM:\n" << dom.substr(0, 2000);
      return json();
    }
    const std::size_t text = dom.find('>', begin) + 1;
    const std::string tag = dom.substr(begin, text - begin);
    EXPECT_NE(tag.find("data-status=\"pass\""), std::string::npos) << tag;
    std::string content = dom.substr(text, dom.find("</pre>", text) - text);
    for (const auto& [entity, character] : {std::pair<std::string, std::string>{"&lt;", "<"},
                                            {"&gt;", ">"},
                                            {"&nbsp;", " "},
                                            {"&amp;", "&"}}) {
      for (std::size_t at = content.find(entity); at != std::string::npos;
           at = content.find(entity, at + character.size())) {
        content.replace(at, entity.size(), character);
      }
    }
    dom_ = dom;
    return json::parse(content, nullptr, false);
  }

  std::string chromium_;
  std::string dom_;
  int runs_ = 0;
};

struct PngStats {
  bool ok = false;
  int width = 0;
  int height = 0;
  double non_white = 0;  // fraction of pixels that are not (near) white
  long near_colour = 0;  // pixels within a distance of the colour asked for
};

PngStats png_stats(const std::string& file, int r, int g, int b) {
  PngStats stats;
  png_image image{};
  image.version = PNG_IMAGE_VERSION;
  if (png_image_begin_read_from_file(&image, file.c_str()) == 0) return stats;
  image.format = PNG_FORMAT_RGB;
  std::vector<png_byte> pixels(PNG_IMAGE_SIZE(image));
  if (png_image_finish_read(&image, nullptr, pixels.data(), 0, nullptr) == 0) return stats;
  stats.ok = true;
  stats.width = static_cast<int>(image.width);
  stats.height = static_cast<int>(image.height);
  long non_white = 0;
  const std::size_t count = static_cast<std::size_t>(image.width) * image.height;
  for (std::size_t i = 0; i < count; ++i) {
    const int pr = pixels[3 * i];
    const int pg = pixels[3 * i + 1];
    const int pb = pixels[3 * i + 2];
    if (pr < 245 || pg < 245 || pb < 245) ++non_white;
    if (std::abs(pr - r) + std::abs(pg - g) + std::abs(pb - b) < 60) ++stats.near_colour;
  }
  stats.non_white = static_cast<double>(non_white) / static_cast<double>(count);
  return stats;
}

fs::path image_dir() {
  const fs::path dir = SMACFIT_TEST_OUTPUT_DIR;
  fs::create_directories(dir);
  return dir;
}

TEST_F(BrowserTest, SimulateReportRunsWithoutErrorsAndTheSliderMovesTheVehicles) {
  ASSERT_EQ(smacfit("simulate " + bundled_case("ricsac-01.yaml") + " --json " + path("r.json") +
                    " --html " + path("r.html")),
            0)
      << err();
  const json result = selftest(path("r.html"));
  ASSERT_TRUE(result.is_object()) << dom_.substr(0, 2000);
  EXPECT_TRUE(result["errors"].empty()) << result["errors"].dump(1);
  const json& checks = result["checks"];
  EXPECT_TRUE(checks["animated"].get<bool>());
  EXPECT_TRUE(checks["slider_moves_vehicles"].get<bool>()) << checks.dump(1);
  EXPECT_EQ(checks["moving_outlines"], 2);
  EXPECT_GE(checks["chart_series"].get<int>(), 8);  // speed, yaw rate, force, delta-V x 2 cars
  EXPECT_TRUE(checks["play_pause"].get<bool>());
  const json run = json::parse(read_file(path("r.json")));
  const double end = run["run"]["end_time"];
  EXPECT_NEAR(checks["slider_times"].back().get<double>(), end, 1e-9);
  // The tables show the numbers of the --json file.
  char delta_v[32];
  std::snprintf(delta_v, sizeof delta_v, ">%.2f<", run["vehicles"][0]["delta_v"].get<double>());
  EXPECT_NE(dom_.find(delta_v), std::string::npos) << delta_v;
  EXPECT_NE(dom_.find("id=\"histories\""), std::string::npos);
}

// A run without a collision (the bundled spin-out onto a gravel shoulder) plots the speed and
// the yaw rate only, and says why: the collision force and delta-V plots were drawn empty.
TEST_F(BrowserTest, ARunWithoutACollisionHasNoEmptyForceOrDeltaVPlot) {
  ASSERT_EQ(smacfit("simulate " + bundled_case("spin-out-gravel-shoulder.yaml") + " --html " +
                    path("r.html")),
            0)
      << err();
  const json result = selftest(path("r.html"));
  ASSERT_TRUE(result.is_object()) << dom_.substr(0, 2000);
  EXPECT_TRUE(result["errors"].empty()) << result["errors"].dump(1);
  const json& checks = result["checks"];
  EXPECT_EQ(checks["history_charts"], 2) << checks.dump(1);
  EXPECT_EQ(checks["chart_series"], 2);  // one car's speed and yaw rate
  EXPECT_EQ(dom_.find("Collision force ("), std::string::npos);
  EXPECT_NE(dom_.find("No collision in this run"), std::string::npos);
}

// SMAC-87 extensions: the trailer moves with the slider, and the page lists the trailer's
// articulation, the free steering and the constraint.
TEST_F(BrowserTest, ArticulatedReportMovesTheTrailerAndListsTheExtensions) {
  write_file(path("truck.yaml"), articulated_case());
  ASSERT_EQ(smacfit("simulate " + path("truck.yaml") + " --json " + path("r.json") + " --html " +
                    path("r.html")),
            0)
      << err();
  const json result = selftest(path("r.html"));
  ASSERT_TRUE(result.is_object()) << dom_.substr(0, 2000);
  EXPECT_TRUE(result["errors"].empty()) << result["errors"].dump(1);
  const json& checks = result["checks"];
  EXPECT_TRUE(checks["animated"].get<bool>());
  EXPECT_EQ(checks["moving_outlines"], 3);  // tractor, trailer, car
  EXPECT_EQ(checks["moving_trailers"], 1);
  EXPECT_TRUE(checks["slider_moves_trailers"].get<bool>()) << checks.dump(1);
  EXPECT_EQ(checks["trailer_rows"], 1);
  EXPECT_EQ(checks["constraint_rows"], 1);
  // The constraint's form and magnitudes are stated with its results.
  const std::string form = checks["constraint_form"].get<std::string>();
  EXPECT_NE(form.find("stiffness"), std::string::npos) << form;
  EXPECT_NE(form.find("capacity"), std::string::npos) << form;
  // Speed, yaw rate, force and delta-V of the three bodies (the trailer is struck), and the
  // articulation.
  EXPECT_EQ(checks["chart_series"].get<int>(), 13);
  for (const char* section : {"id=\"trailers\"", "id=\"steering\"", "id=\"constraints\""}) {
    EXPECT_NE(dom_.find(section), std::string::npos) << section;
  }
  const json run = json::parse(read_file(path("r.json")));
  char max_articulation[32];
  std::snprintf(max_articulation, sizeof max_articulation, ">%.1f<",
                run["vehicles"][0]["trailer"]["max_articulation"].get<double>());
  EXPECT_NE(dom_.find(max_articulation), std::string::npos) << max_articulation;
  // The struck trailer touches again after its primary separation: the vehicles table says its
  // separation is the primary one and a table of its own lists the later last contact.
  EXPECT_NE(dom_.find(">primary separation t (s)<"), std::string::npos);
  const double later = run["vehicles"][0]["trailer"]["last_contact"]["time"].get<double>();
  ASSERT_GT(later, run["vehicles"][0]["trailer"]["separation"]["time"].get<double>());
  char last_time[32];
  std::snprintf(last_time, sizeof last_time, ">%.3f<", later);
  const std::size_t row = dom_.find("<tr class=\"last-contact\">");
  ASSERT_NE(row, std::string::npos) << dom_.substr(0, 2000);
  EXPECT_NE(dom_.find(last_time, row), std::string::npos) << last_time;
}

TEST_F(BrowserTest, FitReportShowsResidualsCrash3AndMonteCarloHistograms) {
  write_file(path("skid.yaml"), skid_case(false));
  const int status = smacfit("fit " + path("skid.yaml") + " --monte-carlo 6 --threads 2 --html " +
                             path("fit.html"));
  ASSERT_TRUE(status == 0 || status == 3) << err();
  const json result = selftest(path("fit.html"));
  ASSERT_TRUE(result.is_object()) << dom_.substr(0, 2000);
  EXPECT_TRUE(result["errors"].empty()) << result["errors"].dump(1);
  const json& checks = result["checks"];
  EXPECT_TRUE(checks["slider_moves_vehicles"].get<bool>());
  EXPECT_EQ(checks["histograms"], 2);  // the speed and the road friction (a nuisance)
  // Every histogram text clear of every other, as the browser drew them (getBBox), the
  // percentile and best-fit markers included; titles with the unknown's name and its unit.
  ASSERT_TRUE(checks["histogram_text_overlaps"].is_array()) << checks.dump(1);
  EXPECT_TRUE(checks["histogram_text_overlaps"].empty())
      << checks["histogram_text_overlaps"].dump(1);
  EXPECT_TRUE(checks["histogram_labels_over_bars"].empty())
      << checks["histogram_labels_over_bars"].dump(1);
  ASSERT_EQ(checks["histogram_titles"].size(), 2u);
  EXPECT_EQ(checks["histogram_titles"][0],
            "V1.speed | in m/s; 6 Monte Carlo samples; count per bin");
  EXPECT_GE(checks["residual_rows"].get<int>(), 4);  // rest x, y, heading and the mark
  // The skid's sigmas are wide (p = 1.0): its verdict, "suspiciously good", is a warning, in the
  // colour of "questionable" and with its paragraph; it was drawn green, as "good".
  ASSERT_EQ(checks["badges"].size(), 2u) << checks.dump(1);
  EXPECT_EQ(checks["badges"][1], "fit: suspiciously good | rgb(252, 243, 207)");
  EXPECT_NE(dom_.find("Suspiciously good fit (p &gt; 0.999)"), std::string::npos);
  EXPECT_NE(dom_.find("id=\"crash3\""), std::string::npos);
  EXPECT_NE(dom_.find("id=\"unknowns\""), std::string::npos);
}

// The consistency checks CRASH3 fails are on the fit's page, in its CRASH3 section, as its text
// report lists them (the intersection example: damage and momentum delta-V 22.6 % apart).
TEST_F(BrowserTest, FitPageListsTheConsistencyChecksCrash3Fails) {
  const std::string text = read_file(bundled_case("intersection-synthetic.yaml"));
  write_file(path("case.yaml"), replaced(text, "  starts: 16\n", "  starts: 2\n"));
  const int status = smacfit("fit " + path("case.yaml") + " --threads 2 --json " +
                             path("fit.json") + " --html " + path("fit.html"));
  ASSERT_TRUE(status == 0 || status == 3) << err();
  const json fit = json::parse(read_file(path("fit.json")));
  const json& warnings = fit["crash3"]["warnings"];
  ASSERT_EQ(warnings.size(), 2u) << fit["crash3"].dump(1);
  const json result = selftest(path("fit.html"));
  ASSERT_TRUE(result.is_object()) << dom_.substr(0, 2000);
  EXPECT_TRUE(result["errors"].empty()) << result["errors"].dump(1);
  const std::size_t section = dom_.find("id=\"crash3\"");
  ASSERT_NE(section, std::string::npos);
  const std::size_t next_section = dom_.find("<section", section);
  for (const json& warning : warnings) {
    const std::size_t at = dom_.find("<li>" + warning.get<std::string>() + "</li>", section);
    EXPECT_LT(at, next_section) << warning;
  }
  EXPECT_NE(dom_.find("CRASH3 fails its own consistency checks", section), std::string::npos);
}

// Display units (cases/case-format.md, "Display units"): the page of a case written in ft, in,
// mph and lb shows its tables, plots and keys in ft and mph (the embedded result stays SI), the
// crush residuals in inches; `report --units si` redraws the same result in m and m/s.
TEST_F(BrowserTest, PageOfAUsCaseShowsItsTablesAndPlotsInFeetAndMph) {
  const std::string us_case = std::string(SMACFIT_SOURCE_DIR) + "/tests/data/ricsac-08-us.yaml";
  const int status = smacfit("fit " + us_case + " --threads 2 --monte-carlo 3 --posterior 60" +
                             " --json " + path("us.json") + " --html " + path("us.html"));
  ASSERT_TRUE(status == 0 || status == 3) << err();
  const json result = selftest(path("us.html"));
  ASSERT_TRUE(result.is_object()) << dom_.substr(0, 2000);
  EXPECT_TRUE(result["errors"].empty()) << result["errors"].dump(1);
  for (const char* heading : {">X (ft)<", ">speed (mph)<", ">collision force (lbf)<",
                              ">impact speed (mph)<", ">rest X (ft)<", ">fit delta-V (mph)<",
                              ">crush energy (ft-lb)<", "Speed of the CG (mph)"}) {
    EXPECT_NE(dom_.find(heading), std::string::npos) << heading;
  }
  EXPECT_EQ(dom_.find(">X (m)<"), std::string::npos);
  EXPECT_EQ(dom_.find("(m/s)<"), std::string::npos);
  const json& checks = result["checks"];
  EXPECT_EQ(checks["histogram_titles"][0],
            "V1.speed | in mph; 3 Monte Carlo samples; count per bin");
  ASSERT_FALSE(checks["corner_titles"].empty()) << checks.dump(1);
  EXPECT_EQ(checks["corner_titles"][0], "V1.speed (mph)");
  // The numbers are the JSON's, converted: the impact speed and a crush station as measured.
  const json saved = json::parse(read_file(path("us.json")));
  const double speed = saved["vehicles"][0]["impact_speed"].get<double>();
  char text[32];
  std::snprintf(text, sizeof text, ">%.2f<", speed * 3600.0 / 1609.344);
  EXPECT_NE(dom_.find(text), std::string::npos) << text;
  // A crush station in inches, to the decimal its sigma (2.0 in) supports, its unit in its row.
  EXPECT_NE(dom_.find(">C1</td><td class=\"text\">in</td><td class=\"num\">2.8<"),
            std::string::npos);
  // The same result in SI.
  ASSERT_EQ(smacfit("report " + path("us.json") + " --units si --html " + path("si.html")), 0)
      << err();
  const json si = selftest(path("si.html"));
  ASSERT_TRUE(si.is_object()) << dom_.substr(0, 2000);
  EXPECT_NE(dom_.find(">X (m)<"), std::string::npos);
  EXPECT_NE(dom_.find(">impact speed (m/s)<"), std::string::npos);
  std::snprintf(text, sizeof text, ">%.2f<", speed);
  EXPECT_NE(dom_.find(text), std::string::npos) << text;
  EXPECT_NE(dom_.find(">C1</td><td class=\"text\">m</td><td class=\"num\">0.071<"),
            std::string::npos);
}

// The residual table as the Markdown report gives it: each row's unit in a column of its own,
// its values to the decimal its sigma supports, an EDR's delta-V and speeds in km/h (the unit of
// the EDR plot and of the recorder's printout; they were in m/s, -1.111 for the -4 km/h
// recorded), and no "-0.00".
TEST_F(BrowserTest, ResidualRowsCarryTheirUnitAndTheEdrsInKmh) {
  const std::string text = read_file(bundled_case("edr-synthetic.yaml"));
  write_file(path("case.yaml"), replaced(text, "  starts: 8\n", "  starts: 2\n"));
  const int status = smacfit("fit " + path("case.yaml") + " --threads 2 --html " + path("r.html"));
  ASSERT_TRUE(status == 0 || status == 3) << err();
  const json result = selftest(path("r.html"));
  ASSERT_TRUE(result.is_object()) << dom_.substr(0, 2000);
  EXPECT_NE(dom_.find(">unit</th><th class=\"\">measured</th>"), std::string::npos);
  EXPECT_NE(dom_.find(">t = +0.010 s</td><td class=\"text\">km/h</td><td class=\"num\">-4.0<"),
            std::string::npos);
  EXPECT_NE(dom_.find(">C1</td><td class=\"text\">m</td><td class=\"num\">0.240<"),
            std::string::npos);
  EXPECT_NE(dom_.find(">factor (sd of ln)</td><td class=\"text\">-</td>"), std::string::npos);
  EXPECT_EQ(dom_.find(">-0.00<"), std::string::npos);
}

// A short posterior (exit 3, not converged, outputs written): a histogram per impact speed with
// its median, 16/84 % and 5/95 % marks, and the corner plot with one point per draw for the one
// pair of speeds; every text of them clear of every other as drawn (getBBox). A case with one
// speed has its histogram and no corner plot.
TEST_F(BrowserTest, PosteriorHistogramsAndCornerPlotRenderWithoutOverlaps) {
  const std::string data = std::string(SMACFIT_SOURCE_DIR) + "/tests/data/";
  const int status = smacfit("fit " + data + "two-cars-braking.yaml --posterior 400 --json " +
                             path("fit.json") + " --html " + path("fit.html"));
  ASSERT_TRUE(status == 0 || status == 3) << err();
  const json saved = json::parse(read_file(path("fit.json")));
  const int count = saved["posterior_draws"]["count"].get<int>();
  ASSERT_GT(count, 0);
  const json result = selftest(path("fit.html"));
  ASSERT_TRUE(result.is_object()) << dom_.substr(0, 2000);
  EXPECT_TRUE(result["errors"].empty()) << result["errors"].dump(1);
  const json& checks = result["checks"];
  ASSERT_TRUE(checks["histogram_text_overlaps"].is_array()) << checks.dump(1);
  EXPECT_TRUE(checks["histogram_text_overlaps"].empty())
      << checks["histogram_text_overlaps"].dump(1);
  const std::string key =
      " | in m/s; " + std::to_string(count) + " posterior draws; count per bin | 5 marks";
  EXPECT_EQ(checks["posterior_histograms"], json::array({"V1.speed" + key, "V2.speed" + key}));
  EXPECT_EQ(checks["corner_titles"], json::array({"V1.speed (m/s)", "V2.speed (m/s)"}));
  EXPECT_EQ(checks["corner_points"], count);  // one pair of speeds
  EXPECT_EQ(checks["histograms"], 0);         // no Monte Carlo

  const int one = smacfit("fit " + data + "braking-two-unknowns.yaml --posterior 300 --html " +
                          path("one.html"));
  ASSERT_TRUE(one == 0 || one == 3) << err();
  const json single = selftest(path("one.html"));
  ASSERT_TRUE(single.is_object()) << dom_.substr(0, 2000);
  EXPECT_EQ(single["checks"]["posterior_histograms"].size(), 1u);
  EXPECT_EQ(single["checks"]["corner_points"], 0);
  EXPECT_TRUE(single["checks"]["histogram_text_overlaps"].empty())
      << single["checks"]["histogram_text_overlaps"].dump(1);
}

// The marks' labels of a histogram sit above its bars: a posterior whose draws crowd at the
// median (the tallest bars beside the median's line, where its label goes) is redrawn with
// `report`; the labels were drawn over the bars that reached the plot's top (the intersection
// example's V2.speed). The Monte Carlo histograms share the drawing.
TEST_F(BrowserTest, HistogramMarkLabelsAreClearOfTheBars) {
  const std::string data = std::string(SMACFIT_SOURCE_DIR) + "/tests/data/";
  const int status =
      smacfit("fit " + data + "two-cars-braking.yaml --posterior 400 --json " + path("fit.json"));
  ASSERT_TRUE(status == 0 || status == 3) << err();
  json saved = json::parse(read_file(path("fit.json")));
  for (json& u : saved["posterior_draws"]["unknowns"]) {
    json summary;
    for (const json& s : saved["posterior"]["unknowns"]) {
      if (s["name"] == u["name"]) summary = s;
    }
    ASSERT_TRUE(summary.is_object()) << u["name"];
    const double median = summary["median"];
    const double spread = summary["p84"].get<double>() - summary["p16"].get<double>();
    json& values = u["values"];
    for (std::size_t k = 0; k < values.size(); ++k) {
      values[k] = median + (static_cast<double>(k % 21) - 10.0) * 0.01 * spread;
    }
    values[0] = summary["p05"].get<double>() - spread;
    values[1] = summary["p95"].get<double>() + spread;
  }
  write_file(path("crowded.json"), saved.dump());
  ASSERT_EQ(smacfit("report " + path("crowded.json") + " --html " + path("crowded.html")), 0)
      << err();
  const json result = selftest(path("crowded.html"));
  ASSERT_TRUE(result.is_object()) << dom_.substr(0, 2000);
  const json& checks = result["checks"];
  ASSERT_EQ(checks["posterior_histograms"].size(), 2u) << checks.dump(1);
  ASSERT_TRUE(checks["histogram_labels_over_bars"].is_array()) << checks.dump(1);
  EXPECT_TRUE(checks["histogram_labels_over_bars"].empty())
      << checks["histogram_labels_over_bars"].dump(1);
  EXPECT_TRUE(checks["histogram_text_overlaps"].empty())
      << checks["histogram_text_overlaps"].dump(1);
}

// The page printed to PDF as a browser's "print to PDF" does: every page names the case and
// carries the input's SHA-256 and its number ("page N of M"); the controls are not printed.
// The PDF's pages are counted in the file; its text is read with pdftotext (poppler-utils).
TEST_F(BrowserTest, PrintedToPdfEveryPageCarriesTheCaseTheInputShaAndItsNumber) {
  ASSERT_EQ(smacfit("simulate " + bundled_case("ricsac-01.yaml") + " --json " + path("r.json") +
                    " --html " + path("r.html")),
            0)
      << err();
  ASSERT_EQ(run_browser("--no-pdf-header-footer --print-to-pdf=" + path("r.pdf") + " \"file://" +
                            path("r.html") + "\"",
                        "print.txt"),
            0)
      << read_file(path("browser-stderr.txt"));
  const std::string pdf = read_file(path("r.pdf"));
  ASSERT_EQ(pdf.rfind("%PDF-", 0), 0u);
  int pages = 0;
  for (std::size_t at = pdf.find("/Type /Page"); at != std::string::npos;
       at = pdf.find("/Type /Page", at + 1)) {
    if (pdf.compare(at, 12, "/Type /Pages") != 0) ++pages;
  }
  EXPECT_GE(pages, 2);
  EXPECT_LE(pages, 6);  // the diagram, the plots and the tables: a few pages, not one per element
  if (run_command("command -v pdftotext >/dev/null 2>&1") != 0) {
    GTEST_SKIP() << "pdftotext (poppler-utils) is not installed: the pages were counted, their "
                    "text not read";
  }
  const std::string sha = json::parse(read_file(path("r.json")))["run"]["input_sha256"];
  for (int page = 1; page <= pages; ++page) {
    const std::string text_file = path("page" + std::to_string(page) + ".txt");
    ASSERT_EQ(run_command("pdftotext -f " + std::to_string(page) + " -l " + std::to_string(page) +
                          " " + path("r.pdf") + " " + text_file),
              0);
    const std::string text = read_file(text_file);
    EXPECT_NE(text.find("RICSAC 1, 60 degree front-to-side"), std::string::npos) << page;
    EXPECT_NE(text.find("case input SHA-256 " + sha), std::string::npos) << page << ":\n" << text;
    EXPECT_NE(text.find("page " + std::to_string(page) + " of " + std::to_string(pages)),
              std::string::npos)
        << page << ":\n"
        << text;
    EXPECT_EQ(text.find("Play"), std::string::npos) << page;  // no controls
  }
}

// The page of `pages` (from 0) that holds `text`, or -1.
int page_of(const std::vector<std::string>& pages, const std::string& text) {
  for (std::size_t i = 0; i < pages.size(); ++i) {
    if (pages[i].find(text) != std::string::npos) return static_cast<int>(i);
  }
  return -1;
}

// A table longer than a page (the intersection example's 43 residual rows) breaks between its
// rows under its title: it was pushed whole to the next page, which left a page holding its
// title alone.
TEST_F(BrowserTest, PrintedLongTableStartsOnThePageOfItsTitle) {
  std::string text = read_file(bundled_case("intersection-synthetic.yaml"));
  write_file(path("case.yaml"), replaced(text, "  starts: 16\n", "  starts: 2\n"));
  const int status = smacfit("fit " + path("case.yaml") + " --threads 2 --html " + path("r.html"));
  ASSERT_TRUE(status == 0 || status == 3) << err();
  const std::vector<std::string> pages = printed_pages(path("r.html"), path("r.pdf"));
  if (pages.empty()) GTEST_SKIP() << "pdftotext (poppler-utils) is not installed";
  const int title = page_of(pages, "Residuals: what fits and what does not");
  ASSERT_GE(title, 0);
  EXPECT_NE(pages[title].find("rest V1"), std::string::npos) << pages[title];
  EXPECT_NE(pages[title].find("normalized"), std::string::npos) << pages[title];
}

// `crash --html` printed: each page names the case and carries the input's SHA-256 and its
// number, as the fit's page does, and the text report's tables keep each row on one line (the
// damage solution's header and rows wrapped, splitting their columns over two lines).
TEST_F(BrowserTest, PrintedCrashPageKeepsItsTableRowsWholeAndNamesTheRunOnEveryPage) {
  const std::string case_path = bundled_case("edr-synthetic.yaml");
  ASSERT_EQ(smacfit("crash " + case_path + " --html " + path("crash.html")), 0) << err();
  const std::vector<std::string> pages = printed_pages(path("crash.html"), path("crash.pdf"));
  if (pages.empty()) GTEST_SKIP() << "pdftotext (poppler-utils) is not installed";
  const std::string sha = sha256_hex(read_file(case_path));
  for (std::size_t i = 0; i < pages.size(); ++i) {
    EXPECT_NE(pages[i].find("Intersection collision with an EDR download"), std::string::npos) << i;
    EXPECT_NE(pages[i].find("smacfit crash"), std::string::npos) << i;
    EXPECT_NE(pages[i].find("case input SHA-256 " + sha), std::string::npos) << i;
    EXPECT_NE(
        pages[i].find("page " + std::to_string(i + 1) + " of " + std::to_string(pages.size())),
        std::string::npos)
        << i;
  }
  std::string all;
  for (const std::string& page : pages) all += page;
  // The damage solution's heading row and V1's row, each on one line of the page.
  EXPECT_TRUE(std::regex_search(all, std::regex("dVx\\(m/s\\) +dVy\\(m/s\\) +PDOF\\(deg\\) +"
                                                "yaw change\\(deg/s\\)")))
      << all;
  EXPECT_TRUE(std::regex_search(all, std::regex("V1 +47\\.36 +6\\.72 m/s \\([^)]*\\) +-6\\.72 +"
                                                "-?0\\.00 +0\\.0 +-4\\.4")))
      << all;
}

// The batch's index printed: a case's problem (a long located message) wraps within its cell,
// so that every column is on the page; unwrapped, it widened the table past the page and the
// CRASH3, wall time and files columns were cut off.
TEST_F(BrowserTest, PrintedBatchIndexKeepsEveryColumnOnThePage) {
  fs::create_directories(path("cases"));
  write_file(path("cases/skid.yaml"), skid_case(false));
  write_file(path("cases/nothing.yaml"),
             "format: smacfit/1\nname: nothing to fit\nsurface: {friction: 0.7}\nvehicles:\n"
             "  - id: V1\n    mass: 1500\n    yaw_inertia: 2500\n"
             "    geometry: {length: 4.6, width: 1.8, cg_to_front: 2.1, wheelbase: 2.7,\n"
             "               cg_to_front_axle: 1.2, track: 1.5}\n"
             "start:\n  V1: {x: 0, y: 0, heading: 0, speed: 10}\n");
  const int status = smacfit("batch " + path("cases") + " --out " + path("out"));
  ASSERT_EQ(status, 2) << err();  // one case is bad input
  const std::vector<std::string> pages =
      printed_pages(path("out") + "/index.html", path("index.pdf"));
  if (pages.empty()) GTEST_SKIP() << "pdftotext (poppler-utils) is not installed";
  ASSERT_EQ(pages.size(), 1u);
  for (const char* text :
       {"CRASH3", "wall", "files", "report", "nothing to fit against", "for the fit to match"}) {
    std::string page = pages[0];
    // The wrapped message's lines joined with single blanks.
    page = std::regex_replace(page, std::regex("\\s+"), " ");
    EXPECT_NE(page.find(text), std::string::npos) << text << ":\n" << pages[0];
  }
}

// A batch index longer than a page: no case's row is split across two pages (each page holds
// as many ends of the bad cases' messages as beginnings), and every page names the batch, the
// program and its own number in its margins, as a fit's page does.
TEST_F(BrowserTest, PrintedBatchIndexKeepsEachCasesRowOnOnePage) {
  fs::create_directories(path("cases"));
  for (int i = 0; i < 14; ++i) {
    write_file(path("cases/nothing-" + std::to_string(10 + i) + ".yaml"),
               "format: smacfit/1\nname: nothing to fit\nsurface: {friction: 0.7}\nvehicles:\n"
               "  - id: V1\n    mass: 1500\n    yaw_inertia: 2500\n"
               "    geometry: {length: 4.6, width: 1.8, cg_to_front: 2.1, wheelbase: 2.7,\n"
               "               cg_to_front_axle: 1.2, track: 1.5}\n"
               "start:\n  V1: {x: 0, y: 0, heading: 0, speed: 10}\n");
  }
  ASSERT_EQ(smacfit("batch " + path("cases") + " --out " + path("out")), 2) << err();
  const std::vector<std::string> pages =
      printed_pages(path("out") + "/index.html", path("index.pdf"));
  if (pages.empty()) GTEST_SKIP() << "pdftotext (poppler-utils) is not installed";
  ASSERT_GE(pages.size(), 2u);
  const auto count = [](const std::string& text, const std::string& what) {
    const std::string flat = std::regex_replace(text, std::regex("\\s+"), " ");
    int n = 0;
    for (std::size_t at = flat.find(what); at != std::string::npos; at = flat.find(what, at + 1)) {
      ++n;
    }
    return n;
  };
  int total = 0;
  const std::string batch = "smacfit batch: 14 cases in " + path("cases") + "/";
  for (std::size_t k = 0; k < pages.size(); ++k) {
    const std::string& page = pages[k];
    EXPECT_EQ(count(page, "nothing to fit against"), count(page, "the fit to match")) << page;
    total += count(page, "the fit to match");
    EXPECT_EQ(count(page, batch), 1) << page;
    EXPECT_EQ(count(page, std::string("smacfit batch ") + program_version()), 1) << page;
    EXPECT_EQ(count(page, "page " + std::to_string(k + 1) + " of " + std::to_string(pages.size())),
              1)
        << page;
  }
  EXPECT_EQ(total, 14);
}

TEST_F(BrowserTest, ScreenshotsOfThePageAndTheDiagramShowTheScene) {
  ASSERT_EQ(smacfit("simulate " + bundled_case("ricsac-01.yaml") + " --svg " + path("r.svg") +
                    " --html " + path("r.html")),
            0)
      << err();
  const std::string page_png = (image_dir() / "ricsac-01-report.png").string();
  fs::remove(page_png);
  ASSERT_EQ(run_browser("--screenshot=" + page_png + " --window-size=1200,900 \"file://" +
                            path("r.html") + "\"",
                        "shot.txt"),
            0)
      << read_file(path("browser-stderr.txt"));
  // V1 is drawn in #1f5fbf, V2 in #c0392b.
  const PngStats page = png_stats(page_png, 0x1f, 0x5f, 0xbf);
  ASSERT_TRUE(page.ok) << page_png;
  EXPECT_EQ(page.width, 1200);
  EXPECT_GT(page.non_white, 0.08);
  EXPECT_GT(page.near_colour, 500);
  EXPECT_GT(png_stats(page_png, 0xc0, 0x39, 0x2b).near_colour, 500);

  // The standalone diagram, at its own pixel size: the picture in the README.
  const XmlDocument svg = parse_xml(read_file(path("r.svg")));
  ASSERT_TRUE(svg.error.empty()) << svg.error;
  const int width = static_cast<int>(std::ceil(std::stod(svg.root->attribute("width"))));
  const int height = static_cast<int>(std::ceil(std::stod(svg.root->attribute("height"))));
  const std::string scene_png = (image_dir() / "ricsac-01-scene.png").string();
  fs::remove(scene_png);
  ASSERT_EQ(run_browser("--screenshot=" + scene_png + " --window-size=" + std::to_string(width) +
                            "," + std::to_string(height) + " \"file://" + path("r.svg") + "\"",
                        "shot.txt"),
            0)
      << read_file(path("browser-stderr.txt"));
  const PngStats scene = png_stats(scene_png, 0x1f, 0x5f, 0xbf);
  ASSERT_TRUE(scene.ok) << scene_png;
  EXPECT_GT(scene.non_white, 0.08);
  EXPECT_GT(scene.near_colour, 500);
}

}  // namespace
}  // namespace smacfit::testing
