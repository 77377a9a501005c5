// Scene diagrams (SVG) and HTML reports: valid XML, to scale, one outline per vehicle per state,
// the report data in --json, `smacfit report` redrawing a saved result, the page embedding
// exactly the --json result.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>

#include "core/simulate.h"
#include "tests/report/report_test_support.h"
#include "tests/support/test_scenarios.h"
#include "tools/case/case_reader.h"
#include "tools/report/report_data.h"
#include "tools/report/result_checks.h"
#include "tools/report/results_json.h"
#include "tools/report/scene_svg.h"
#include "tools/report/trace_csv.h"

namespace smacfit::testing {
namespace {

using nlohmann::json;

const XmlElement* find_first(const XmlElement& root, const std::string& name,
                             const std::string& css_class = "") {
  std::vector<const XmlElement*> found;
  root.collect(
      [&](const XmlElement& e) {
        return e.name == name && (css_class.empty() || e.has_class(css_class));
      },
      &found);
  return found.empty() ? nullptr : found.front();
}

std::vector<const XmlElement*> outlines(const XmlElement& root, const std::string& vehicle,
                                        const std::string& state) {
  std::vector<const XmlElement*> found;
  root.collect(
      [&](const XmlElement& e) {
        return e.name == "polygon" && e.has_class("outline") &&
               e.attribute("data-vehicle") == vehicle && e.attribute("data-state") == state;
      },
      &found);
  return found;
}

// Extent of a polygon along a direction given as a heading (deg, clockwise from +X).
double extent_along(const XmlElement& polygon, double heading_deg) {
  const double h = heading_deg * kDegToRad;
  double lo = 1e300;
  double hi = -1e300;
  for (const auto& [x, y] : svg_points(polygon)) {
    const double d = x * std::cos(h) + y * std::sin(h);
    lo = std::min(lo, d);
    hi = std::max(hi, d);
  }
  return hi - lo;
}

class ReportTest : public ReportTestDir {};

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

// ---- SMAC-87 extensions: trailers, free steering, impulsive constraints --------------------

// The bundled cases have no trailer, steering or constraint but one; these are the outputs of
// articulated_case(), compared with the run in process (the engine is deterministic, so the
// command's run is this run bit for bit).
class ArticulatedReportTest : public ReportTestDir {
 protected:
  void SetUp() override {
    ReportTestDir::SetUp();
    write_file(path("truck.yaml"), articulated_case());
    const CaseReadResult read = read_case_file(path("truck.yaml"));
    ASSERT_TRUE(read.ok()) << (read.diagnostics.empty() ? "" : read.diagnostics[0].to_string());
    case_file_ = read.case_file;
    result_ = simulate(case_file_.scenario);
    ASSERT_EQ(result_.status, RunStatus::Completed) << result_.message();
    ASSERT_EQ(result_.trailers.size(), 1u);
    ASSERT_TRUE(result_.trailers[0].body.contact) << "the case must strike the trailer";
  }
  CaseFile case_file_;
  SimulationResult result_;
};

// Earth position of a point given in a body's axes, for an outline state {x, y, heading}.
Vec2 earth_point(const json& state, double x_body) {
  const double h = state["heading"].get<double>() * kDegToRad;
  return {state["x"].get<double>() + std::cos(h) * x_body,
          state["y"].get<double>() + std::sin(h) * x_body};
}

TEST_F(ArticulatedReportTest, JsonHasTheTrailerSteeringAndConstraintsOfTheRun) {
  ASSERT_EQ(smacfit("simulate " + path("truck.yaml") + " --json " + path("r.json")), 0) << err();
  const json r = json::parse(read_file(path("r.json")));
  const TrailerOutcome& trailer = result_.trailers[0];
  const VehicleOutcome& body = trailer.body;

  const json& t = r["vehicles"][0]["trailer"];
  EXPECT_EQ(t["id"], "T1 trailer");
  EXPECT_EQ(t["at_rest"].get<bool>(), body.at_rest);
  EXPECT_DOUBLE_EQ(t["rest"]["x"].get<double>(), body.final_state.position.x());
  EXPECT_DOUBLE_EQ(t["rest"]["y"].get<double>(), body.final_state.position.y());
  EXPECT_DOUBLE_EQ(t["rest"]["heading"].get<double>(), body.final_state.heading * kRadToDeg);
  EXPECT_DOUBLE_EQ(t["rest"]["time"].get<double>(), body.rest_time);
  EXPECT_DOUBLE_EQ(t["path_length"].get<double>(), body.path_length);
  EXPECT_DOUBLE_EQ(t["articulation"].get<double>(), trailer.articulation * kRadToDeg);
  EXPECT_DOUBLE_EQ(t["max_articulation"].get<double>(), trailer.max_articulation * kRadToDeg);
  EXPECT_NEAR(t["max_articulation"].get<double>(), 2.0, 0.5);  // the start articulation
  EXPECT_FALSE(t["jackknifed"].get<bool>());
  EXPECT_FALSE(t.contains("jackknife_time"));
  EXPECT_DOUBLE_EQ(t["max_hitch_gap"].get<double>(), trailer.max_hitch_gap);
  // Struck: the collision fields, as a vehicle's.
  EXPECT_DOUBLE_EQ(t["delta_v"].get<double>(), body.delta_v);
  EXPECT_GT(body.delta_v, 0.1);
  EXPECT_DOUBLE_EQ(t["pdof"].get<double>(), body.pdof * kRadToDeg);
  EXPECT_DOUBLE_EQ(t["impulse"][0].get<double>(), body.impulse.x());
  EXPECT_DOUBLE_EQ(t["impulse"][1].get<double>(), body.impulse.y());
  // Its separation is the primary one, and the end of its last contact has its own name.
  EXPECT_DOUBLE_EQ(t["separation"]["time"].get<double>(), body.primary_separation.time);
  EXPECT_DOUBLE_EQ(t["separation"]["speed"].get<double>(), body.primary_separation.speed());
  EXPECT_DOUBLE_EQ(t["last_contact"]["time"].get<double>(), body.last_contact.time);
  EXPECT_GE(body.last_contact.time, body.primary_separation.time);
  EXPECT_TRUE(t["crush"].contains("right")) << t["crush"].dump();
  // The tractor itself was not touched; its own entry is as a plain vehicle's.
  EXPECT_FALSE(r["vehicles"][0].contains("delta_v"));
  EXPECT_FALSE(r["vehicles"][0].contains("steering"));
  EXPECT_FALSE(r["vehicles"][1].contains("trailer"));

  // V2's steering became free at its first contact.
  const VehicleOutcome& car = result_.vehicles[1];
  const json& steering = r["vehicles"][1]["steering"];
  EXPECT_DOUBLE_EQ(steering["free_from"].get<double>(), car.steering_free_from);
  EXPECT_NEAR(car.steering_free_from, result_.contacts.front().start, 1e-9);
  EXPECT_DOUBLE_EQ(steering["final_angle"].get<double>(), car.final_steer * kRadToDeg);

  // The snag.
  ASSERT_EQ(r["constraints"].size(), 1u);
  const json& c = r["constraints"][0];
  const ConstraintOutcome& snag = result_.constraints[0];
  EXPECT_EQ(c["name"], "snag");
  EXPECT_TRUE(c["opened"].get<bool>());
  EXPECT_DOUBLE_EQ(c["opened_at"].get<double>(), snag.opened_at);
  EXPECT_DOUBLE_EQ(c["closed_at"].get<double>(), snag.closed_at);
  EXPECT_EQ(c["released"].get<bool>(), snag.released);
  EXPECT_DOUBLE_EQ(c["linear_impulse"].get<double>(), snag.linear_impulse);
  EXPECT_DOUBLE_EQ(c["angular_impulse"].get<double>(), snag.angular_impulse);
  EXPECT_DOUBLE_EQ(c["work"].get<double>(), snag.work);
  EXPECT_GT(snag.linear_impulse, 0.0);
  EXPECT_DOUBLE_EQ(r["energy"]["constraint"].get<double>(), result_.energy.constraint);

  // Contacts name the trailer body by its id.
  ASSERT_EQ(r["contacts"].size(), result_.contacts.size());
  ASSERT_FALSE(r["contacts"].empty());
  for (const json& contact : r["contacts"]) {
    EXPECT_EQ(contact["vehicles"], json::array({"V2", "T1 trailer"}));
  }

  // Report data: the trailer's geometry, history and outlines.
  const json& scene_trailer = r["scene"]["vehicles"][0]["trailer"];
  EXPECT_EQ(scene_trailer["id"], "T1 trailer");
  EXPECT_DOUBLE_EQ(scene_trailer["hitch"]["x"].get<double>(), -2.7);
  EXPECT_DOUBLE_EQ(scene_trailer["hitch"]["trailer_x"].get<double>(), 6.0);
  EXPECT_DOUBLE_EQ(scene_trailer["length"].get<double>(), 14.6);
  const std::size_t samples = r["history"]["t"].size();
  const json& h = r["history"]["vehicles"][0]["trailer"];
  EXPECT_EQ(h["id"], "T1 trailer");
  for (const char* key :
       {"x", "y", "heading", "speed", "yaw_rate", "collision_force", "delta_v", "articulation"}) {
    EXPECT_EQ(h[key].size(), samples) << key;
  }
  EXPECT_NEAR(h["x"].back().get<double>(), body.final_state.position.x(), 1e-3);
  EXPECT_NEAR(h["articulation"].front().get<double>(), 2.0, 1e-3);
  EXPECT_NEAR(h["articulation"].back().get<double>(), trailer.articulation * kRadToDeg, 1e-2);
  EXPECT_NEAR(h["delta_v"].back().get<double>(), body.delta_v, 1e-3);
  EXPECT_FALSE(r["history"]["vehicles"][1].contains("trailer"));

  // Both bodies at the same instants, those of the combination, joined at the hitch.
  const json& vehicle_states = r["outlines"]["vehicles"][0]["states"];
  const json& trailer_states = r["outlines"]["vehicles"][0]["trailer"]["states"];
  for (const char* state : {"start", "first_contact", "separation", "rest"}) {
    SCOPED_TRACE(state);
    ASSERT_TRUE(vehicle_states.contains(state));
    ASSERT_TRUE(trailer_states.contains(state));
    EXPECT_NEAR(trailer_states[state]["time"].get<double>(),
                vehicle_states[state]["time"].get<double>(), 1e-6);
    const Vec2 gap =
        earth_point(vehicle_states[state], -2.7) - earth_point(trailer_states[state], 6.0);
    EXPECT_LT(gap.norm(), 1e-3);
  }
  EXPECT_NEAR(trailer_states["first_contact"]["time"].get<double>(), result_.contacts.front().start,
              1e-6);
  EXPECT_NEAR(trailer_states["separation"]["time"].get<double>(), body.primary_separation.time,
              1e-6);
  EXPECT_NEAR(trailer_states["separation"]["x"].get<double>(),
              body.primary_separation.state.position.x(), 1e-9);
}

TEST_F(ArticulatedReportTest, PlainResultsHaveNoExtensionFields) {
  ASSERT_EQ(smacfit("simulate " + bundled_case("ricsac-01.yaml") + " --json " + path("r.json")), 0)
      << err();
  const json r = json::parse(read_file(path("r.json")));
  EXPECT_FALSE(r.contains("constraints"));
  EXPECT_FALSE(r["energy"].contains("constraint"));
  for (const char* part : {"vehicles"}) {
    for (const json& v : r[part]) {
      EXPECT_FALSE(v.contains("trailer"));
      EXPECT_FALSE(v.contains("steering"));
    }
  }
  for (const json& v : r["scene"]["vehicles"]) EXPECT_FALSE(v.contains("trailer"));
  for (const json& v : r["history"]["vehicles"]) EXPECT_FALSE(v.contains("trailer"));
  for (const json& v : r["outlines"]["vehicles"]) EXPECT_FALSE(v.contains("trailer"));
}

TEST_F(ArticulatedReportTest, SvgDrawsTheTrailerAndItsHitchAtEveryStateOfItsVehicle) {
  ASSERT_EQ(smacfit("simulate " + path("truck.yaml") + " --json " + path("r.json") + " --svg " +
                    path("r.svg") + " --html " + path("r.html")),
            0)
      << err();
  const XmlDocument svg = parse_xml(read_file(path("r.svg")));
  ASSERT_TRUE(svg.error.empty()) << svg.error;
  const XmlElement& root = *svg.root;
  const json r = json::parse(read_file(path("r.json")));
  const json& states = r["outlines"]["vehicles"][0]["trailer"]["states"];
  auto hitches = [&](const std::string& state) {
    std::vector<const XmlElement*> found;
    root.collect(
        [&](const XmlElement& e) {
          return e.name == "circle" && e.has_class("hitch") && e.attribute("data-state") == state;
        },
        &found);
    return found;
  };
  int drawn = 0;
  for (const char* state : {"start", "first-contact", "separation", "rest"}) {
    SCOPED_TRACE(state);
    const std::size_t vehicle = outlines(root, "T1", state).size();
    EXPECT_EQ(outlines(root, "T1 trailer", state).size(), vehicle);
    EXPECT_EQ(hitches(state).size(), vehicle);
    drawn += static_cast<int>(vehicle);
  }
  EXPECT_EQ(drawn, 4);  // the tractor moves before the car reaches the trailer: start drawn too
  // To scale: the undeformed trailer at first contact is 14.6 m x 2.6 m.
  const XmlElement& first = *outlines(root, "T1 trailer", "first-contact").front();
  EXPECT_TRUE(first.has_class("trailer"));
  const double heading = std::stod(first.attribute("data-heading"));
  EXPECT_NEAR(extent_along(first, heading), 14.6, 2e-3);
  EXPECT_NEAR(extent_along(first, heading + 90), 2.6, 2e-3);
  EXPECT_NEAR(heading, states["first_contact"]["heading"].get<double>(), 1e-3);
  // The hitch point is the king-pin of the trailer's outline state.
  const XmlElement& pin = *hitches("first-contact").front();
  const Vec2 expected = earth_point(states["first_contact"], 6.0);
  EXPECT_NEAR(std::stod(pin.attribute("cx")), expected.x(), 1e-3);
  EXPECT_NEAR(std::stod(pin.attribute("cy")), expected.y(), 1e-3);
  // The trailer's paths and its crush.
  std::vector<const XmlElement*> wheel_paths;
  root.collect(
      [](const XmlElement& e) {
        return e.has_class("wheel-path") && e.attribute("data-vehicle") == "T1 trailer";
      },
      &wheel_paths);
  ASSERT_EQ(wheel_paths.size(), 2u);
  EXPECT_EQ(wheel_paths[0]->attribute("data-wheel"), "LT");
  EXPECT_EQ(wheel_paths[1]->attribute("data-wheel"), "RT");
  std::vector<const XmlElement*> cg;
  root.collect(
      [](const XmlElement& e) {
        return e.has_class("cg-path") && e.attribute("data-vehicle") == "T1 trailer";
      },
      &cg);
  EXPECT_EQ(cg.size(), 1u);
  std::vector<const XmlElement*> crush;
  root.collect(
      [](const XmlElement& e) {
        return e.has_class("crush") && e.attribute("data-vehicle") == "T1 trailer";
      },
      &crush);
  EXPECT_FALSE(crush.empty());

  // The page's inline diagram is the same drawing, and `report` redraws both identically.
  const std::string html = read_file(path("r.html"));
  EXPECT_EQ(json::parse(embedded_result(html)), r);
  ASSERT_EQ(smacfit("report " + path("r.json") + " --html " + path("again.html") + " --svg " +
                    path("again.svg")),
            0)
      << err();
  EXPECT_EQ(read_file(path("again.svg")), read_file(path("r.svg")));
  EXPECT_EQ(read_file(path("again.html")), html);
}

TEST_F(ArticulatedReportTest, TraceHasTheTrailerColumnsAfterItsVehicle) {
  ASSERT_EQ(smacfit("simulate " + path("truck.yaml") + " --trace " + path("r.csv")), 0) << err();
  std::istringstream lines(read_file(path("r.csv")));
  auto split = [](const std::string& line) {
    std::vector<std::string> fields;
    std::istringstream in(line);
    std::string field;
    while (std::getline(in, field, ',')) fields.push_back(field);
    return fields;
  };
  std::string line;
  ASSERT_TRUE(std::getline(lines, line));
  const std::vector<std::string> header = split(line);
  auto column = [&](const std::string& name) {
    const auto it = std::find(header.begin(), header.end(), name);
    return it == header.end() ? -1 : static_cast<int>(it - header.begin());
  };
  const int first = column("T1.trailer.X_m");
  ASSERT_GT(first, 0);
  EXPECT_EQ(first, column("T1.RR.mu") + 1);
  const std::vector<std::string> expected = {
      "X_m",     "Y_m",     "heading_deg", "speed_mps",    "r_degps",      "articulation_deg",
      "Fcx_N",   "Fcy_N",   "Mc_Nm",       "crush_max_m",  "LT.steer_deg", "LT.slip_deg",
      "LT.Fx_N", "LT.Fy_N", "LT.mu",       "RT.steer_deg", "RT.slip_deg",  "RT.Fx_N",
      "RT.Fy_N", "RT.mu"};
  for (std::size_t k = 0; k < expected.size(); ++k) {
    EXPECT_EQ(header[first + k], "T1.trailer." + expected[k]);
  }
  EXPECT_EQ(column("V2.X_m"), first + static_cast<int>(expected.size()));
  std::vector<std::string> last;
  double largest_force = 0;
  int rows = 0;
  while (std::getline(lines, line)) {
    last = split(line);
    ASSERT_EQ(last.size(), header.size()) << "row " << rows;
    largest_force = std::max(largest_force, std::abs(std::stod(last[column("T1.trailer.Fcy_N")])));
    ++rows;
  }
  ASSERT_GT(rows, 100);
  const TrailerOutcome& trailer = result_.trailers[0];
  EXPECT_NEAR(std::stod(last[first]), trailer.body.final_state.position.x(), 1e-6);
  EXPECT_NEAR(std::stod(last[column("T1.trailer.articulation_deg")]),
              trailer.articulation * kRadToDeg, 1e-6);
  EXPECT_GT(largest_force, 1e4);  // struck
  // The trailer's wheels carry load and brake: a longitudinal force once the brakes apply.
  EXPECT_LT(std::stod(last[column("T1.trailer.LT.mu")]), 1.0);
  EXPECT_GT(std::stod(last[column("T1.trailer.LT.mu")]), 0.5);
}

TEST_F(ArticulatedReportTest, OutlineFileHasTheTrailer) {
  ASSERT_EQ(smacfit("simulate " + path("truck.yaml") + " --outline " + path("o.json")), 0) << err();
  const json o = json::parse(read_file(path("o.json")));
  const json& t = o["vehicles"][0]["trailer"];
  EXPECT_EQ(t["id"], "T1 trailer");
  EXPECT_EQ(t["undeformed_vehicle_axes"].size(), 360u);
  ASSERT_TRUE(t.contains("separation"));
  EXPECT_DOUBLE_EQ(t["separation"]["time"].get<double>(),
                   result_.trailers[0].body.primary_separation.time);
  EXPECT_DOUBLE_EQ(t["rest"]["x"].get<double>(), result_.trailers[0].body.final_state.position.x());
  EXPECT_EQ(t["rest"]["points"].size(), 360u);
}

// In the library, without a case file: testing::tractor_semitrailer() in a lane change (no
// contact: the trailer is drawn at the start and at rest only).
TEST(ReportData, TrailerOfALaneChangeIsRecordedTracedAndOutlined) {
  const Scenario scenario = lane_change(0.01);
  TraceCsv trace(scenario);
  HistoryRecorder history(scenario, &trace);
  const SimulationResult result = simulate(scenario, &history);
  ASSERT_EQ(result.status, RunStatus::Completed) << result.message();
  EXPECT_EQ(history.trailer_body(0), 1);
  const std::vector<HistoryRecorder::Sample> samples = history.samples();
  ASSERT_FALSE(samples.empty());
  EXPECT_EQ(samples.back().states.size(), 2u);
  // state_at: exact at a sample, interpolated between two.
  const HistoryRecorder::Sample& a = samples[100];
  const HistoryRecorder::Sample& b = samples[101];
  EXPECT_EQ(history.state_at(1, a.time)->position, a.states[1].position);
  const double mid = 0.5 * (a.time + b.time);
  EXPECT_NEAR(history.state_at(1, mid)->position.x(),
              0.5 * (a.states[1].position.x() + b.states[1].position.x()), 1e-12);
  EXPECT_FALSE(history.state_at(1, -1.0).has_value());

  // Every trace row has the header's columns.
  std::istringstream lines(trace.text());
  std::string line;
  std::getline(lines, line);
  const auto columns = std::count(line.begin(), line.end(), ',');
  EXPECT_NE(line.find("T1.trailer.articulation_deg"), std::string::npos);
  int rows = 0;
  while (std::getline(lines, line)) {
    EXPECT_EQ(std::count(line.begin(), line.end(), ','), columns);
    ++rows;
  }
  EXPECT_GT(rows, 500);

  CaseFile case_file;
  case_file.scenario = scenario;
  json r = simulation_result_json(case_file, result);
  add_report_data(case_file, scenario, result, history, &r);
  EXPECT_EQ(r["vehicles"][0]["trailer"]["id"], "T1 trailer");
  EXPECT_FALSE(r["vehicles"][0]["trailer"].contains("delta_v"));
  const json& outline = r["outlines"]["vehicles"][0]["trailer"];
  EXPECT_EQ(outline["states"].size(), 2u);  // start and rest: no contact
  const json& rest = outline["states"]["rest"];
  const XmlDocument drawn = parse_xml(scene_svg(r));
  ASSERT_TRUE(drawn.error.empty()) << drawn.error;
  const auto trailer_rest = outlines(*drawn.root, "T1 trailer", "rest");
  ASSERT_EQ(trailer_rest.size(), 1u);
  EXPECT_NEAR(extent_along(*trailer_rest.front(), rest["heading"].get<double>()), 14.6, 2e-3);
  EXPECT_EQ(outlines(*drawn.root, "T1 trailer", "start").size(), 1u);
}

// ---- the posterior's figures: the draws in the report data --------------------------------

std::string data_case(const std::string& name) {
  return std::string(SMACFIT_SOURCE_DIR) + "/tests/data/" + name;
}

// The rows of a --chain CSV after its header, as numbers.
std::vector<std::vector<double>> chain_rows(const std::string& csv) {
  std::vector<std::vector<double>> rows;
  std::istringstream lines(csv);
  std::string line;
  std::getline(lines, line);  // the header
  while (std::getline(lines, line)) {
    std::vector<double> row;
    std::istringstream fields(line);
    std::string field;
    while (std::getline(fields, field, ',')) row.push_back(std::stod(field));
    rows.push_back(row);
  }
  return rows;
}

// Two impact speeds, 4100 samples asked of 16 walkers: 4112 kept, so every 3rd is drawn (1371,
// at most 2000), in the chain's order; the `posterior` summary keeps its fields; `report`
// redraws the page byte for byte from the saved result.
TEST_F(ReportTest, FitWithAPosteriorCarriesEveryKthDrawOfTheImpactSpeeds) {
  const int status =
      smacfit("fit " + data_case("two-cars-braking.yaml") + " --posterior 4100 --chain " +
              path("chain.csv") + " --json " + path("fit.json") + " --html " + path("fit.html"));
  ASSERT_TRUE(status == 0 || status == 3) << err();
  const json result = json::parse(read_file(path("fit.json")));
  ASSERT_TRUE(result.contains("posterior_draws")) << result.dump().substr(0, 2000);
  const json& draws = result["posterior_draws"];
  const long kept = result["posterior"]["samples"].get<long>();
  ASSERT_GT(kept, 2000);
  const long every = (kept + 1999) / 2000;
  EXPECT_EQ(draws["kept"].get<long>(), kept);
  EXPECT_EQ(draws["every"].get<long>(), every);
  const long count = (kept + every - 1) / every;
  EXPECT_EQ(draws["count"].get<long>(), count);
  EXPECT_LE(count, 2000);
  ASSERT_EQ(draws["unknowns"].size(), 2u);
  const std::vector<std::vector<double>> rows = chain_rows(read_file(path("chain.csv")));
  ASSERT_EQ(static_cast<long>(rows.size()), kept);
  for (std::size_t s = 0; s < 2; ++s) {
    const json& speed = draws["unknowns"][s];
    EXPECT_EQ(speed["name"], s == 0 ? "V1.speed" : "V2.speed");
    EXPECT_EQ(speed["unit"], "m/s");
    ASSERT_EQ(static_cast<long>(speed["values"].size()), count);
    for (long k = 0; k < count; ++k) {  // chain columns: step, walker, V1.speed, V2.speed
      ASSERT_NEAR(speed["values"][k].get<double>(), rows[k * every][2 + s], 0.5e-4 + 1e-9)
          << speed["name"] << " draw " << k;
    }
  }
  std::set<std::string> summary_keys;
  for (const auto& [key, value] : result["posterior"].items()) summary_keys.insert(key);
  EXPECT_EQ(summary_keys,
            (std::set<std::string>{"samples", "walkers", "steps", "burn_in", "acceptance",
                                   "evaluations", "converged", "until_converged", "message",
                                   "unknowns", "delta_v", "basins"}));
  EXPECT_EQ(json::parse(embedded_result(read_file(path("fit.html")))), result);
  ASSERT_EQ(smacfit("report " + path("fit.json") + " --html " + path("again.html")), 0) << err();
  EXPECT_EQ(read_file(path("again.html")), read_file(path("fit.html")));
}

// A short posterior of all its kept samples (every 1); none without --posterior.
TEST_F(ReportTest, ShortPosteriorDrawsAllItsSamplesAndAFitWithoutOneHasNoDraws) {
  const int status = smacfit("fit " + data_case("two-cars-braking.yaml") +
                             " --posterior 300 --json " + path("fit.json"));
  ASSERT_TRUE(status == 0 || status == 3) << err();
  const json result = json::parse(read_file(path("fit.json")));
  const json& draws = result["posterior_draws"];
  EXPECT_EQ(draws["every"], 1);
  EXPECT_EQ(draws["count"], result["posterior"]["samples"]);
  ASSERT_EQ(smacfit("fit " + data_case("two-cars-braking.yaml") + " --json " + path("plain.json")),
            0)
      << err();
  EXPECT_FALSE(json::parse(read_file(path("plain.json"))).contains("posterior_draws"));
}

// `posterior_draws` of a saved result read as hostile input: lengths bounded, every value a
// number, each list as long as `count`, located by its JSON pointer.
json draws_result(const json& draws) {
  return {{"format", "smacfit-result/1"}, {"command", "fit"}, {"posterior_draws", draws}};
}
json good_draws() {
  return {{"every", 1},
          {"count", 3},
          {"kept", 3},
          {"unknowns",
           {{{"name", "V1.speed"}, {"unit", "m/s"}, {"values", {11.5, 11.7, 11.9}}},
            {{"name", "V2.speed"}, {"unit", "m/s"}, {"values", {8.5, 8.7, 8.9}}}}}};
}
std::string first_problem(const json& draws) {
  const std::vector<std::string> problems = result_problems(draws_result(draws), "r.json");
  return problems.empty() ? "" : problems.front();
}

TEST(PosteriorDrawsChecks, WellFormedDrawsPass) { EXPECT_EQ(first_problem(good_draws()), ""); }

TEST(PosteriorDrawsChecks, HostileDrawsAreRefusedWithTheirPointer) {
  json draws = good_draws();
  draws["count"] = 2001;
  EXPECT_EQ(first_problem(draws),
            "r.json: /posterior_draws/count: must be an integer within 0 .. 2000, got 2001");
  draws = good_draws();
  draws["count"] = 1.5;
  EXPECT_NE(first_problem(draws).find("/posterior_draws/count: must be an integer"),
            std::string::npos);
  draws = good_draws();
  draws["unknowns"][1]["values"].erase(0);
  EXPECT_EQ(first_problem(draws),
            "r.json: /posterior_draws/unknowns/1/values: expected a list of the 3 draws, got 2 "
            "values");
  draws = good_draws();
  draws["unknowns"][0]["values"][2] = "fast";
  EXPECT_EQ(first_problem(draws),
            "r.json: /posterior_draws/unknowns/0/values/2: expected a number, got \"fast\"");
  draws = good_draws();
  draws["unknowns"][0]["values"][1] = nullptr;
  EXPECT_NE(first_problem(draws).find("/posterior_draws/unknowns/0/values/1: expected a number"),
            std::string::npos);
  draws = good_draws();
  draws["unknowns"][0].erase("unit");
  EXPECT_NE(first_problem(draws).find("/posterior_draws/unknowns/0: expected {name, unit, values}"),
            std::string::npos);
  draws = good_draws();
  for (int i = 0; i < 21; ++i) draws["unknowns"].push_back(good_draws()["unknowns"][0]);
  EXPECT_NE(first_problem(draws).find("/posterior_draws/unknowns: expected a list of at most 20"),
            std::string::npos);
  draws = good_draws();
  draws["every"] = 0;
  EXPECT_NE(first_problem(draws).find("/posterior_draws/every: must be an integer >= 1"),
            std::string::npos);
  EXPECT_NE(first_problem(json::array({1, 2})).find("/posterior_draws: expected an object"),
            std::string::npos);
}

TEST(PosteriorDrawsChecks, ANonFiniteOrAbsurdDrawIsRefused) {
  // A JSON file cannot hold inf or nan; a number beyond 1e15 is what a hostile file can.
  json draws = good_draws();
  draws["unknowns"][0]["values"][0] = 1e300;
  EXPECT_NE(first_problem(draws).find("/posterior_draws/unknowns/0/values/0"), std::string::npos);
  draws["unknowns"][0]["values"][0] = std::numeric_limits<double>::infinity();
  EXPECT_NE(first_problem(draws).find("/posterior_draws/unknowns/0/values/0"), std::string::npos);
}

}  // namespace
}  // namespace smacfit::testing
