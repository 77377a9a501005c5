// Scene diagrams (SVG) and HTML reports: valid XML, to scale, one outline per vehicle per state,
// the report data in --json, `smacfit report` redrawing a saved result, the page embedding
// exactly the --json result. Beside it, in the same executable: the outputs of an articulated
// run (report_articulated_test.cpp) and the posterior's draws (report_posterior_test.cpp).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>

#include "core/simulate.h"
#include "tests/report/report_test_checks.h"
#include "tests/report/report_test_support.h"
#include "tools/case/case_reader.h"
#include "tools/report/report_data.h"

namespace smacfit::testing {
namespace {

using nlohmann::json;

TEST_F(ReportTest, SimulateSvgIsValidXmlToScaleWithOneOutlinePerVehicleAndState) {
  ASSERT_EQ(smacfit("simulate " + bundled_case("ricsac-01.yaml") + " --json " + path("r.json") +
                    " --svg " + path("r.svg")),
            0)
      << err();
  const XmlDocument svg = parse_xml(read_file(path("r.svg")));
  ASSERT_TRUE(svg.error.empty()) << svg.error;
  ASSERT_NE(svg.root, nullptr);
  const XmlElement& root = *svg.root;
  EXPECT_EQ(root.name, "svg");
  EXPECT_EQ(root.attribute("xmlns"), "http://www.w3.org/2000/svg");
  EXPECT_EQ(root.attribute("data-length-unit"), "m");

  // The viewBox is in metres; the pixel size is the viewBox times the stated scale.
  std::istringstream box(root.attribute("viewBox"));
  double vx = 0, vy = 0, vw = 0, vh = 0;
  box >> vx >> vy >> vw >> vh;
  const double scale = std::stod(root.attribute("data-px-per-unit"));
  EXPECT_NEAR(std::stod(root.attribute("width")), vw * scale, 1e-2);
  EXPECT_NEAR(std::stod(root.attribute("height")), vh * scale, 1e-2);

  const json result = json::parse(read_file(path("r.json")));
  for (const json& v : result["scene"]["vehicles"]) {
    const std::string id = v["id"];
    SCOPED_TRACE(id);
    // One outline per state: the two cars start in contact, so no separate start outline.
    EXPECT_EQ(outlines(root, id, "first-contact").size(), 1u);
    EXPECT_EQ(outlines(root, id, "separation").size(), 1u);
    EXPECT_EQ(outlines(root, id, "rest").size(), 1u);
    EXPECT_EQ(outlines(root, id, "start").size(), 0u);
    // To scale: the undeformed outline at first contact measures the car's length along its
    // heading and its width across, in user units (metres).
    const XmlElement& first = *outlines(root, id, "first-contact").front();
    const double heading = std::stod(first.attribute("data-heading"));
    EXPECT_NEAR(extent_along(first, heading), v["length"].get<double>(), 2e-3);
    EXPECT_NEAR(extent_along(first, heading + 90), v["width"].get<double>(), 2e-3);
    EXPECT_NEAR(
        heading,
        result["outlines"]["vehicles"][id == "V1" ? 0 : 1]["states"]["first_contact"]["heading"]
            .get<double>(),
        1e-3);
  }
  // Crush is shaded where the cars hit: V1's front, V2's right side.
  std::vector<const XmlElement*> crush;
  root.collect([](const XmlElement& e) { return e.has_class("crush"); }, &crush);
  std::set<std::string> crushed;
  for (const XmlElement* c : crush) crushed.insert(c->attribute("data-vehicle"));
  EXPECT_EQ(crushed, (std::set<std::string>{"V1", "V2"}));

  // The scale bar is as long as its label says.
  const XmlElement* bar = find_first(root, "g", "scale-bar");
  ASSERT_NE(bar, nullptr);
  const double bar_length = std::stod(bar->attribute("data-length"));
  const XmlElement* frame = find_first(*bar, "rect", "scale-bar-frame");
  const XmlElement* label = find_first(*bar, "text", "scale-bar-label");
  ASSERT_NE(frame, nullptr);
  ASSERT_NE(label, nullptr);
  EXPECT_NEAR(std::stod(frame->attribute("width")), bar_length, 1e-9);
  std::ostringstream expected;
  expected << bar_length << " m";
  EXPECT_EQ(label->text, expected.str());
  // Paths: a CG path and four wheel paths per car; a legend and the axes.
  std::vector<const XmlElement*> wheel_paths;
  root.collect([](const XmlElement& e) { return e.has_class("wheel-path"); }, &wheel_paths);
  EXPECT_EQ(wheel_paths.size(), 8u);
  EXPECT_NE(find_first(root, "g", "legend"), nullptr);
  EXPECT_NE(find_first(root, "g", "axes"), nullptr);
}

TEST_F(ReportTest, JsonCarriesTheHistoryAndOutlinesOfTheRun) {
  ASSERT_EQ(smacfit("simulate " + bundled_case("ricsac-01.yaml") + " --json " + path("r.json")), 0)
      << err();
  const json result = json::parse(read_file(path("r.json")));
  // The contract's fields are still there.
  for (const char* key : {"format", "command", "contact", "vehicles"}) {
    EXPECT_TRUE(result.contains(key)) << key;
  }
  const json& history = result["history"];
  const std::vector<double> t = history["t"];
  ASSERT_GT(t.size(), 10u);
  EXPECT_EQ(t.front(), 0.0);
  for (std::size_t i = 1; i < t.size(); ++i) {
    EXPECT_GT(t[i], t[i - 1]);
    EXPECT_LE(t[i] - t[i - 1], history["interval"].get<double>() + 1e-9);
  }
  EXPECT_NEAR(t.back(), result["run"]["end_time"].get<double>(), 1e-6);
  for (std::size_t v = 0; v < result["vehicles"].size(); ++v) {
    const json& outcome = result["vehicles"][v];
    const json& h = history["vehicles"][v];
    SCOPED_TRACE(outcome["id"].get<std::string>());
    EXPECT_EQ(h["id"], outcome["id"]);
    for (const char* key :
         {"x", "y", "heading", "speed", "yaw_rate", "collision_force", "delta_v"}) {
      EXPECT_EQ(h[key].size(), t.size()) << key;
    }
    // The delta-V build-up ends at the run's delta-V; the last sample is the rest state.
    EXPECT_NEAR(h["delta_v"].back().get<double>(), outcome["delta_v"].get<double>(), 1e-3);
    EXPECT_NEAR(h["x"].back().get<double>(), outcome["rest"]["x"].get<double>(), 1e-3);
    EXPECT_NEAR(h["y"].back().get<double>(), outcome["rest"]["y"].get<double>(), 1e-3);
    EXPECT_NEAR(h["heading"].back().get<double>(), outcome["rest"]["heading"].get<double>(), 1e-2);
    EXPECT_GT(*std::max_element(h["collision_force"].begin(), h["collision_force"].end()), 1e4);
    const json& states = result["outlines"]["vehicles"][v]["states"];
    for (const char* state : {"start", "first_contact", "separation", "rest"}) {
      EXPECT_TRUE(states.contains(state)) << state;
    }
    EXPECT_NEAR(states["separation"]["time"].get<double>(),
                outcome["separation"]["time"].get<double>(), 1e-6);
    EXPECT_EQ(result["outlines"]["vehicles"][v]["undeformed"].size(),
              result["outlines"]["vehicles"][v]["deformed"].size());
  }
  EXPECT_EQ(result["scene"]["length_unit"], "m");
}

TEST_F(ReportTest, LongRunHistoryIsDownsampled) {
  ASSERT_EQ(smacfit("simulate " + bundled_case("spin-out-gravel-shoulder.yaml") + " --json " +
                    path("s.json") + " --svg " + path("s.svg")),
            0)
      << err();
  const json result = json::parse(read_file(path("s.json")));
  const std::size_t samples = result["history"]["t"].size();
  const double duration = result["run"]["end_time"];
  // About one sample per 10 ms, not one per step.
  EXPECT_GT(samples, static_cast<std::size_t>(duration / 0.01) - 2);
  EXPECT_LT(samples, static_cast<std::size_t>(duration / 0.01) + 10);
  // Both friction zones (a polygon and a half-plane) are drawn inside the plot.
  const XmlDocument svg = parse_xml(read_file(path("s.svg")));
  ASSERT_TRUE(svg.error.empty()) << svg.error;
  std::istringstream plot(svg.root->attribute("data-plot"));
  double x0 = 0, y0 = 0, w = 0, h = 0;
  plot >> x0 >> y0 >> w >> h;
  std::vector<const XmlElement*> zones;
  svg.root->collect([](const XmlElement& e) { return e.has_class("zone"); }, &zones);
  ASSERT_EQ(zones.size(), 2u);
  for (const XmlElement* zone : zones) {
    for (const auto& [x, y] : svg_points(*zone)) {
      EXPECT_GE(x, x0 - 1e-3);
      EXPECT_LE(x, x0 + w + 1e-3);
      EXPECT_GE(y, y0 - 1e-3);
      EXPECT_LE(y, y0 + h + 1e-3);
    }
  }
  // No contact: the outline at the start and the one at rest.
  EXPECT_EQ(outlines(*svg.root, "V1", "start").size(), 1u);
  EXPECT_EQ(outlines(*svg.root, "V1", "rest").size(), 1u);
  EXPECT_EQ(outlines(*svg.root, "V1", "first-contact").size(), 0u);
}

TEST_F(ReportTest, HtmlEmbedsExactlyTheJsonResultAndAWellFormedDiagram) {
  ASSERT_EQ(smacfit("simulate " + bundled_case("ricsac-01.yaml") + " --json " + path("r.json") +
                    " --html " + path("r.html")),
            0)
      << err();
  const std::string html = read_file(path("r.html"));
  const std::string embedded = embedded_result(html);
  ASSERT_FALSE(embedded.empty());
  EXPECT_EQ(embedded.find('<'), std::string::npos);
  EXPECT_EQ(json::parse(embedded), json::parse(read_file(path("r.json"))));
  // Self-contained: no external resources.
  for (const char* external : {"src=\"http", "href=\"http", "<link ", "src=\"//", "@import"}) {
    EXPECT_EQ(html.find(external), std::string::npos) << external;
  }
  // The inline diagram is well-formed XML with the layer the slider moves.
  const std::size_t begin = html.find("<svg ");
  const std::size_t end = html.find("</svg>", begin);
  ASSERT_NE(begin, std::string::npos);
  const XmlDocument svg = parse_xml(html.substr(begin, end + 6 - begin));
  ASSERT_TRUE(svg.error.empty()) << svg.error;
  std::vector<const XmlElement*> moving;
  svg.root->collect([](const XmlElement& e) { return e.attribute("id") == "smacfit-moving"; },
                    &moving);
  EXPECT_EQ(moving.size(), 1u);
  // The moving vehicles are drawn under the labels: at the slider's start (and in print) they
  // sit on the start outlines, whose labels they hid.
  const std::size_t moving_at = html.find("<g id=\"smacfit-moving\">");
  ASSERT_NE(moving_at, std::string::npos);
  EXPECT_LT(html.find("<g class=\"outlines\">"), moving_at);
  EXPECT_LT(moving_at, html.find("<g class=\"labels\">"));
  EXPECT_NE(html.find("id=\"time-slider\""), std::string::npos);
  EXPECT_NE(html.find("@media print"), std::string::npos);
}

// The print stylesheet: controls hidden, figures kept whole, and on every page the case name,
// the command, "page N of M" and the SHA-256 of the input the result records (run.input_sha256),
// the case's text escaped so that it cannot end the style element.
TEST_F(ReportTest, PrintStyleCarriesTheCaseNameAndInputShaOnEveryPage) {
  write_file(path("skid.yaml"),
             replaced(skid_case(false), "name: Braked skid to rest (report test)",
                      "name: 'Skid \"A\" </style> test'"));
  ASSERT_EQ(smacfit("simulate " + path("skid.yaml") + " --json " + path("r.json") + " --html " +
                    path("r.html")),
            0)
      << err();
  const std::string html = read_file(path("r.html"));
  const std::string sha = json::parse(read_file(path("r.json")))["run"]["input_sha256"];
  ASSERT_EQ(sha.size(), 64u);
  const std::size_t head = html.find("<style media=\"print\" id=\"print-running-head\">");
  ASSERT_NE(head, std::string::npos);
  const std::string style = html.substr(head, html.find("</style>", head) - head);
  EXPECT_NE(style.find("@top-left { content: \"Skid \\22 A\\22  \\3c /style> test\"; }"),
            std::string::npos)
      << style;
  EXPECT_NE(style.find("@top-right { content: \"smacfit simulate"), std::string::npos) << style;
  EXPECT_NE(style.find("@bottom-left { content: \"case input SHA-256 " + sha + "\"; }"),
            std::string::npos)
      << style;
  for (const char* rule :
       {"@media print", "@page", "counter(page)", "counter(pages)", "break-inside: avoid",
        ".controls, .noprint, #selftest, noscript { display: none !important; }"}) {
    EXPECT_NE(html.find(rule), std::string::npos) << rule;
  }
}

TEST_F(ReportTest, ReportCommandRedrawsASavedResultIdentically) {
  ASSERT_EQ(smacfit("simulate " + bundled_case("ricsac-01.yaml") + " --json " + path("r.json") +
                    " --svg " + path("r.svg") + " --html " + path("r.html")),
            0)
      << err();
  ASSERT_EQ(smacfit("report " + path("r.json") + " --html " + path("again.html") + " --svg " +
                    path("again.svg")),
            0)
      << err();
  EXPECT_EQ(read_file(path("again.html")), read_file(path("r.html")));
  EXPECT_EQ(read_file(path("again.svg")), read_file(path("r.svg")));
}

TEST_F(ReportTest, AlternativesAreDrawnFaintlyByTheirRestOutlines) {
  ASSERT_EQ(smacfit("simulate " + bundled_case("ricsac-01.yaml") + " --json " + path("r.json")), 0)
      << err();
  json result = json::parse(read_file(path("r.json")));
  // A fit's alternatives in the same form as add_fit_report_data writes them.
  json vehicles = json::array();
  for (const json& v : result["outlines"]["vehicles"]) {
    json rest = v["states"]["rest"];
    rest["id"] = v["id"];
    vehicles.push_back(rest);
  }
  result["command"] = "fit";
  result["outlines"]["alternatives"] = json::array({{{"cost", 12.5}, {"vehicles", vehicles}}});
  write_file(path("alt.json"), result.dump());
  ASSERT_EQ(smacfit("report " + path("alt.json") + " --svg " + path("alt.svg")), 0) << err();
  const XmlDocument svg = parse_xml(read_file(path("alt.svg")));
  ASSERT_TRUE(svg.error.empty()) << svg.error;
  for (const char* id : {"V1", "V2"}) {
    const auto alternative = outlines(*svg.root, id, "alternative-rest");
    ASSERT_EQ(alternative.size(), 1u) << id;
    EXPECT_EQ(alternative.front()->attribute("data-alternative"), "1");
    EXPECT_EQ(outlines(*svg.root, id, "rest").size(), 1u);
  }
}

TEST_F(ReportTest, FeetCaseIsDrawnInFeetToScale) {
  write_file(path("feet.yaml"), skid_case(true));
  ASSERT_EQ(smacfit("simulate " + path("feet.yaml") + " --json " + path("f.json") + " --svg " +
                    path("f.svg")),
            0)
      << err();
  const json result = json::parse(read_file(path("f.json")));
  EXPECT_EQ(result["scene"]["length_unit"], "ft");
  // The JSON stays SI.
  EXPECT_NEAR(result["scene"]["vehicles"][0]["length"].get<double>(), 4.6, 1e-9);
  const XmlDocument svg = parse_xml(read_file(path("f.svg")));
  ASSERT_TRUE(svg.error.empty()) << svg.error;
  EXPECT_EQ(svg.root->attribute("data-length-unit"), "ft");
  const auto start = outlines(*svg.root, "V1", "start");
  ASSERT_EQ(start.size(), 1u);
  EXPECT_NEAR(extent_along(*start.front(), 0.0), 4.6 / 0.3048, 2e-3);
  const XmlElement* label = find_first(*svg.root, "text", "scale-bar-label");
  ASSERT_NE(label, nullptr);
  EXPECT_NE(label->text.find(" ft"), std::string::npos);
  // Measured rest (dashed, one), the measured tire mark and position.
  EXPECT_EQ(outlines(*svg.root, "V1", "measured-rest").size(), 1u);
  EXPECT_NE(find_first(*svg.root, "polyline", "mark"), nullptr);
  EXPECT_NE(find_first(*svg.root, "path", "position"), nullptr);
}

TEST(DrawingLengthUnit, FeetOnlyWhenTheCaseMostlyWritesFeet) {
  EXPECT_EQ(drawing_length_unit("x: \"52 ft\"\ny: '3.5 ft'\nlength: 4.6\n"), "ft");
  EXPECT_EQ(drawing_length_unit("x: 52 ft\n"), "ft");
  EXPECT_EQ(drawing_length_unit("wheelbase: \"116 in\"\nspeed: \"20 ft/s\"\n"), "m");
  EXPECT_EQ(drawing_length_unit("x: \"10 m\"\ny: \"3 ft\"\nz: \"4 m\"\n"), "m");
  EXPECT_EQ(drawing_length_unit("speed: \"8.8 m/s\"\nyaw_inertia: \"2500 kg m^2\"\n"), "m");
  EXPECT_EQ(drawing_length_unit("# measured 52 ft from the kerb\nx: 16\n"), "m");
  EXPECT_EQ(drawing_length_unit("{\"x\": \"52 ft\", \"speed\": \"35 mph\"}"), "ft");
}

// The wheel offsets in `scene` put the wheels where the engine has them.
TEST(ReportData, WheelOffsetsMatchTheEngine) {
  const CaseReadResult read = read_case_file(bundled_case("spin-out-gravel-shoulder.yaml"));
  ASSERT_TRUE(read.ok());
  const Scenario& scenario = read.case_file.scenario;
  struct Wheels : StepObserver {
    json offsets;
    double worst = 0;
    int records = 0;
    void record(const StepRecord& step) override {
      if (offsets.is_null()) return;
      const VehicleState& s = (*step.states)[0];
      const double c = std::cos(s.heading);
      const double sn = std::sin(s.heading);
      for (int w = 0; w < kWheelCount; ++w) {
        const json& o = offsets[std::string(kWheelNames[w])];
        const double ox = o[0];
        const double oy = o[1];
        const Vec2 expected = s.position + Vec2(c * ox - sn * oy, sn * ox + c * oy);
        worst = std::max(worst, (expected - (*step.wheels)[0][w].position).norm());
      }
      ++records;
    }
  } wheels;
  HistoryRecorder first(scenario);
  const SimulationResult plain = simulate(scenario, &first);
  json result = json::object();
  add_report_data(read.case_file, scenario, plain, first, &result);
  wheels.offsets = result["scene"]["vehicles"][0]["wheels"];
  HistoryRecorder history(scenario, &wheels);
  simulate(scenario, &history);
  EXPECT_GT(wheels.records, 100);
  EXPECT_LT(wheels.worst, 1e-9);
}

TEST_F(ReportTest, ReportCommandRejectsWhatItCannotDraw) {
  EXPECT_EQ(smacfit("report " + path("missing.json") + " --html " + path("out.html")), 2);
  EXPECT_NE(err().find("cannot open"), std::string::npos);
  write_file(path("bad.json"), "{not json");
  EXPECT_EQ(smacfit("report " + path("bad.json") + " --html " + path("out.html")), 2);
  ASSERT_EQ(smacfit("crash " + bundled_case("ricsac-01.yaml") + " --json " + path("crash.json")), 0)
      << err();
  EXPECT_EQ(smacfit("report " + path("crash.json") + " --html " + path("out.html")), 2);
  EXPECT_NE(err().find("crash"), std::string::npos);
  write_file(path("old.json"), R"({"format": "smacfit-result/1", "command": "simulate"})");
  EXPECT_EQ(smacfit("report " + path("old.json") + " --html " + path("out.html")), 2);
  EXPECT_NE(err().find("report data"), std::string::npos);
  ASSERT_EQ(smacfit("simulate " + bundled_case("ricsac-01.yaml") + " --json " + path("r.json")), 0);
  EXPECT_EQ(smacfit("report " + path("r.json")), 2);
  EXPECT_FALSE(fs::exists(path("out.html")));
}

TEST_F(ReportTest, FitReportCarriesMeasuredRestResidualsAndMonteCarloSamples) {
  write_file(path("skid.yaml"), skid_case(false));
  const int status =
      smacfit("fit " + path("skid.yaml") + " --monte-carlo 6 --threads 2 --json " +
              path("fit.json") + " --svg " + path("fit.svg") + " --html " + path("fit.html"));
  ASSERT_TRUE(status == 0 || status == 3) << err();
  const json result = json::parse(read_file(path("fit.json")));
  EXPECT_EQ(result["command"], "fit");
  ASSERT_TRUE(result.contains("history"));
  ASSERT_TRUE(result["outlines"].contains("alternatives"));
  // The re-run for the report is the fit's best run.
  EXPECT_NEAR(result["history"]["vehicles"][0]["x"].back().get<double>(),
              result["vehicles"][0]["rest"]["x"].get<double>(), 1e-3);
  const json& mc = result["monte_carlo"];
  ASSERT_TRUE(mc.contains("unknown_values"));
  ASSERT_EQ(mc["unknown_values"].size(), 2u);  // the speed and the road friction (a nuisance)
  EXPECT_EQ(mc["unknown_values"][0].size(),
            static_cast<std::size_t>(mc["samples"].get<int>() - mc["failed"].get<int>()));
  EXPECT_EQ(json::parse(embedded_result(read_file(path("fit.html")))), result);

  const XmlDocument svg = parse_xml(read_file(path("fit.svg")));
  ASSERT_TRUE(svg.error.empty()) << svg.error;
  EXPECT_EQ(outlines(*svg.root, "V1", "measured-rest").size(), 1u);
  EXPECT_EQ(outlines(*svg.root, "V1", "rest").size(), 1u);
  EXPECT_EQ(outlines(*svg.root, "V1", "start").size(), 1u);
  const XmlElement* measured = outlines(*svg.root, "V1", "measured-rest").front();
  EXPECT_FALSE(measured->attribute("stroke-dasharray").empty());
}

}  // namespace
}  // namespace smacfit::testing
