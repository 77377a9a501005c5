// Scene diagrams (SVG), report data, trace and outlines of a run with the SMAC-87 extensions:
// the trailer, free steering and impulsive constraints in every output; in the executable of
// report_test.cpp.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <nlohmann/json.hpp>
#include <sstream>

#include "core/simulate.h"
#include "tests/report/report_test_checks.h"
#include "tests/report/report_test_support.h"
#include "tests/support/test_scenarios.h"
#include "tools/case/case_reader.h"
#include "tools/report/report_data.h"
#include "tools/report/results_json.h"
#include "tools/report/scene_svg.h"
#include "tools/report/trace_csv.h"

namespace smacfit::testing {
namespace {

using nlohmann::json;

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
  // What `simulate --json` writes for the case.
  json simulated_json() {
    EXPECT_EQ(smacfit("simulate " + path("truck.yaml") + " --json " + path("r.json")), 0) << err();
    return json::parse(read_file(path("r.json")));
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

TEST_F(ArticulatedReportTest, JsonHasTheTrailerAsAStruckBodyOfTheRun) {
  const json r = simulated_json();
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
}

TEST_F(ArticulatedReportTest, JsonHasTheFreedSteeringAndTheSnagOfTheRun) {
  const json r = simulated_json();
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
}

TEST_F(ArticulatedReportTest, ContactsAndReportDataCarryTheTrailer) {
  const json r = simulated_json();
  const TrailerOutcome& trailer = result_.trailers[0];
  const VehicleOutcome& body = trailer.body;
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
}

TEST_F(ArticulatedReportTest, TrailerOutlinesMeetTheTractorAtTheHitch) {
  const json r = simulated_json();
  const VehicleOutcome& body = result_.trailers[0].body;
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

}  // namespace
}  // namespace smacfit::testing
