// The SMAC-87 extensions (trailers, free steering, impulsive constraints) as a user meets them
// through `smacfit`: the three bundled cases check and simulate, their `--json` carries the
// extension fields with values consistent with each case, the text summary states a
// constraint's form and what it delivered, a fit on an articulated vehicle recovers the speeds
// and reports the trailer, and bad extension input is exit 2 with file:line:col.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <regex>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "tests/support/cli_harness.h"

namespace {

namespace fs = std::filesystem;

using smacfit::testing::CliHarness;
using smacfit::testing::CommandResult;
using smacfit::testing::read_file;
using smacfit::testing::replaced;
using smacfit::testing::write_file;

// A tractor-semitrailer at 15 m/s strikes the side of a car crossing at 7 m/s (the bundled
// tractor case, simplified: plain Kv structures, no tire multipliers); both brake. The fit test
// runs it at these true speeds to make its rest evidence.
const char* kArticulatedCase = R"(format: smacfit/1
name: tractor-semitrailer strikes a crossing car (fit test)
vehicles:
  - id: T1
    mass: 8000
    yaw_inertia: 30000
    geometry: {length: 6.0, width: 2.5, cg_to_front: 2.0, wheelbase: 4.5, cg_to_front_axle: 1.5,
               track_front: 2.05, track_rear: 1.85}
    structure: {kv: "300 lb/in^2"}
    controls:
      brake: {all: [[0, 0.0], [0.25, 0.8]]}
    trailer:
      mass: 20000
      yaw_inertia: 370000
      geometry: {length: 14.6, width: 2.6, cg_to_front: 7.0, axle_x: -5.0, track: 1.85}
      hitch: {x: -2.7, trailer_x: 6.0}
      controls:
        brake: {all: [[0, 0.0], [0.25, 0.8]]}
      structure: {kv: "150 lb/in^2"}
  - id: V2
    mass: 1600
    yaw_inertia: 2800
    geometry: {length: 4.8, width: 1.8, cg_to_front: 2.2, wheelbase: 2.75, cg_to_front_axle: 1.2,
               track: 1.55}
    structure: {kv: "100 lb/in^2"}
    controls:
      brake: {all: [[0, 0.0], [0.4, 1.0]]}
start:
  T1: {x: 0, y: 0, heading: 0, speed: 15}
  V2: {x: 3.05, y: 0.9, heading: -90, speed: 7}
simulation:
  max_time: 10
)";

class ExtensionsCliTest : public CliHarness {
 protected:
  static std::string bundled(const std::string& name) {
    return smacfit::testing::bundled_case(name);
  }

  fs::path write_case(const std::string& name, const std::string& text) const {
    const fs::path path = dir_ / name;
    write_file(path, text);
    return path;
  }

  // `simulate CASE --json` (exit 0 expected), the text summary in `*out` if given.
  nlohmann::json simulate_json(const std::string& case_path, std::string* out = nullptr) const {
    const fs::path json_path = dir_ / "result.json";
    fs::remove(json_path);
    const CommandResult r = smacfit("simulate " + case_path + " --json " + json_path.string());
    EXPECT_EQ(r.exit_status, 0) << r.err;
    if (out != nullptr) *out = r.out;
    if (r.exit_status != 0 || !fs::exists(json_path)) return nlohmann::json::object();
    return nlohmann::json::parse(read_file(json_path));
  }

  // `check CASE` exits 0 and finds no problems.
  void expect_check_passes(const std::string& case_path) const {
    const CommandResult r = smacfit("check " + case_path);
    EXPECT_EQ(r.exit_status, 0) << r.err;
    EXPECT_NE(r.out.find("no problems found"), std::string::npos) << r.out;
  }
};

// ":line:col:" of the first occurrence of `token` in `text` (1-based, as the reader reports).
std::string location_of(const std::string& text, const std::string& token) {
  const std::size_t at = text.find(token);
  EXPECT_NE(at, std::string::npos) << token;
  if (at == std::string::npos) return "?";
  const std::size_t line_start = text.rfind('\n', at);
  const std::size_t column = line_start == std::string::npos ? at + 1 : at - line_start;
  const long line = std::count(text.begin(), text.begin() + static_cast<long>(at), '\n') + 1;
  return ":" + std::to_string(line) + ":" + std::to_string(column) + ":";
}

// The case text without its `constraints:` block (up to the next top-level key).
std::string without_constraints(const std::string& text) {
  const std::size_t from = text.find("\nconstraints:\n");
  EXPECT_NE(from, std::string::npos);
  if (from == std::string::npos) return text;
  std::size_t to = from + 1;
  do {
    to = text.find('\n', to);
    if (to == std::string::npos) return text.substr(0, from + 1);
    ++to;
  } while (to < text.size() && (text[to] == ' ' || text[to] == '-' || text[to] == '\n'));
  return text.substr(0, from + 1) + text.substr(to);
}

// Released steering: V2's steering is free from the first contact (t = 0 here: the cars touch
// at the start), and the road-wheel angle ends within the stops (+-25 deg). V1 has no steering
// block, so no `steering` object; no trailer, no constraints in the result.
TEST_F(ExtensionsCliTest, ReleasedSteeringRearEndReportsTheFreeSteering) {
  const std::string case_path = bundled("released-steering-rear-end.yaml");
  expect_check_passes(case_path);
  std::string text;
  const nlohmann::json j = simulate_json(case_path, &text);
  ASSERT_EQ(j["vehicles"].size(), 2u) << j.dump(1);
  const nlohmann::json& v1 = j["vehicles"][0];
  const nlohmann::json& v2 = j["vehicles"][1];
  EXPECT_EQ(v2["id"], "V2");
  EXPECT_FALSE(v1.contains("steering")) << v1.dump(1);
  EXPECT_FALSE(v1.contains("trailer"));
  EXPECT_FALSE(j.contains("constraints"));
  EXPECT_FALSE(j["energy"].contains("constraint"));
  ASSERT_TRUE(v2.contains("steering")) << v2.dump(1);
  ASSERT_TRUE(v2["steering"]["free_from"].is_number()) << v2["steering"].dump();
  ASSERT_FALSE(j["contacts"].empty());
  const double free_from = v2["steering"]["free_from"].get<double>();
  const double first_contact = j["contacts"][0]["start"].get<double>();
  EXPECT_TRUE(free_from == 0.0 || std::abs(free_from - first_contact) < 1e-9)
      << free_from << " vs first contact " << first_contact;
  const double final_angle = v2["steering"]["final_angle"].get<double>();
  EXPECT_LE(std::abs(final_angle), 25.0 + 1e-9);
  EXPECT_NE(text.find("SMAC-87 options:"), std::string::npos) << text;
  EXPECT_NE(text.find("V2 steering (from_contact"), std::string::npos) << text;
  std::printf(
      "[ measured ] released steering: V2 free from %g s (first contact %g s), final "
      "road-wheel angle %g deg, rest heading %g deg\n",
      free_from, first_contact, final_angle, v2["rest"]["heading"].get<double>());
}

// Narrow offset: the constraint opens at the case's start time (0.04 s, after the first
// contact), delivers exactly its capacity (15,000 N s) and releases before its 0.1 s window
// ends, absorbing energy; its form is the case's. V1 ends at a negative heading
// (counter-clockwise); with the constraints block removed the corners slide apart and V1 turns
// clockwise (positive heading), the result without the constraint fields.
TEST_F(ExtensionsCliTest, NarrowOffsetConstraintHoldsAndReversesTheRotation) {
  const std::string case_path = bundled("narrow-offset-snag.yaml");
  expect_check_passes(case_path);
  const nlohmann::json j = simulate_json(case_path);
  ASSERT_TRUE(j.contains("constraints")) << j.dump(1);
  ASSERT_EQ(j["constraints"].size(), 1u);
  const nlohmann::json& c = j["constraints"][0];
  EXPECT_EQ(c["name"], "interlocked left front corners");
  EXPECT_EQ(c["between"], nlohmann::json({"V1", "V2"}));
  ASSERT_EQ(c["point"].size(), 2u);
  EXPECT_NEAR(c["point"][0].get<double>(), 2.1, 1e-12);
  EXPECT_NEAR(c["point"][1].get<double>(), -0.675, 1e-12);
  EXPECT_NEAR(c["start"].get<double>(), 0.04, 1e-12);
  const double duration = 0.1;  // the case's duration
  EXPECT_NEAR(c["duration"].get<double>(), duration, 1e-12);
  ASSERT_TRUE(c.contains("linear")) << c.dump(1);
  EXPECT_NEAR(c["linear"]["stiffness"].get<double>(), 5e6, 1e-6);
  EXPECT_NEAR(c["linear"]["damping"].get<double>(), 5e4, 1e-8);
  EXPECT_NEAR(c["linear"]["max_impulse"].get<double>(), 15000.0, 1e-8);
  EXPECT_FALSE(c.contains("angular")) << c.dump(1);  // no angular part in the case

  EXPECT_TRUE(c["opened"].get<bool>());
  ASSERT_FALSE(j["contacts"].empty());
  const double first_contact = j["contacts"][0]["start"].get<double>();
  const double opened_at = c["opened_at"].get<double>();
  const double closed_at = c["closed_at"].get<double>();
  EXPECT_LT(first_contact, 0.04);
  EXPECT_NEAR(opened_at, 0.04, 1e-9);  // on a step boundary at the case's start time
  EXPECT_LT(closed_at - opened_at, duration);
  EXPECT_TRUE(c["released"].get<bool>());
  const double linear_impulse = c["linear_impulse"].get<double>();
  EXPECT_NEAR(linear_impulse, 15000.0, 1e-9 * 15000.0);  // exactly its capacity
  EXPECT_EQ(c["angular_impulse"].get<double>(), 0.0);
  const double absorbed = j["energy"]["constraint"].get<double>();
  EXPECT_GT(absorbed, 0.0);
  EXPECT_NEAR(absorbed, -c["work"].get<double>(), 1e-6 * absorbed);
  const double heading = j["vehicles"][0]["rest"]["heading"].get<double>();
  EXPECT_LT(heading, 0.0);

  const fs::path free_path =
      write_case("no-constraint.yaml", without_constraints(read_file(case_path)));
  expect_check_passes(free_path.string());
  const nlohmann::json unconstrained = simulate_json(free_path.string());
  EXPECT_FALSE(unconstrained.contains("constraints")) << unconstrained.dump(1);
  EXPECT_FALSE(unconstrained["energy"].contains("constraint"));
  ASSERT_EQ(unconstrained["vehicles"].size(), 2u);
  const double free_heading = unconstrained["vehicles"][0]["rest"]["heading"].get<double>();
  EXPECT_GT(free_heading, 0.0);
  std::printf(
      "[ measured ] narrow offset: constraint open %g..%g s, %g N s linear, absorbed "
      "%g J; V1 heading %g deg (at rest %d), without the constraint %g deg (at rest %d)\n",
      opened_at, closed_at, linear_impulse, absorbed, heading,
      j["vehicles"][0]["at_rest"].get<bool>() ? 1 : 0, free_heading,
      unconstrained["vehicles"][0]["at_rest"].get<bool>() ? 1 : 0);
}

// Tractor-semitrailer: T1 carries its trailer's results, not jackknifed, an exact hitch (gap
// below 1 mm), the articulation within the jackknife angle (90 deg in the case); V2 has none.
TEST_F(ExtensionsCliTest, TractorTrailerReportsTheTrailer) {
  const std::string case_path = bundled("tractor-trailer-side-impact.yaml");
  expect_check_passes(case_path);
  std::string text;
  const nlohmann::json j = simulate_json(case_path, &text);
  ASSERT_EQ(j["vehicles"].size(), 2u) << j.dump(1);
  const nlohmann::json& t1 = j["vehicles"][0];
  EXPECT_EQ(t1["id"], "T1");
  ASSERT_TRUE(t1.contains("trailer")) << t1.dump(1);
  const nlohmann::json& trailer = t1["trailer"];
  EXPECT_EQ(trailer["id"], "T1 trailer");
  EXPECT_FALSE(trailer["jackknifed"].get<bool>());
  EXPECT_FALSE(trailer.contains("jackknife_time"));
  const double gap = trailer["max_hitch_gap"].get<double>();
  EXPECT_LT(gap, 1e-3);
  const double max_articulation = trailer["max_articulation"].get<double>();
  EXPECT_LT(max_articulation, 90.0);
  EXPECT_GE(max_articulation, std::abs(trailer["articulation"].get<double>()));
  EXPECT_EQ(trailer["at_rest"].get<bool>(), t1["at_rest"].get<bool>());
  for (const char* key : {"x", "y", "heading", "time"}) {
    EXPECT_TRUE(trailer["rest"][key].is_number()) << key;
  }
  EXPECT_GT(trailer["path_length"].get<double>(), 0.0);
  EXPECT_FALSE(j["vehicles"][1].contains("trailer"));
  EXPECT_FALSE(j.contains("constraints"));
  EXPECT_NE(text.find("T1 trailer: at rest"), std::string::npos) << text;
  std::printf(
      "[ measured ] tractor-trailer: articulation %g deg (largest %g deg), hitch gap at "
      "most %g m, trailer rest (%g, %g) m\n",
      trailer["articulation"].get<double>(), max_articulation, gap,
      trailer["rest"]["x"].get<double>(), trailer["rest"]["y"].get<double>());
}

// The simulate text summary states the constraint's form (as in the case: stiffness, damping,
// capacity) and what it delivered, the same numbers as the JSON.
TEST_F(ExtensionsCliTest, SimulateSummaryStatesTheConstraintFormAndDelivery) {
  std::string text;
  const nlohmann::json j = simulate_json(bundled("narrow-offset-snag.yaml"), &text);
  const std::size_t section = text.find("SMAC-87 options:");
  ASSERT_NE(section, std::string::npos) << text;
  const std::string options = text.substr(section);
  EXPECT_NE(options.find("\"interlocked left front corners\": V1 to V2 at (2.1, -0.675) m in "
                         "V1's axes, from 0.04 s for 0.1 s"),
            std::string::npos)
      << options;
  EXPECT_NE(options.find("stiffness 5e+06 N/m"), std::string::npos) << options;
  EXPECT_NE(options.find("damping 50000 N s/m"), std::string::npos) << options;
  EXPECT_NE(options.find("releases beyond 15000 N s"), std::string::npos) << options;
  EXPECT_NE(options.find("(released: capacity used up)"), std::string::npos) << options;
  std::smatch m;
  const std::regex delivered(
      R"(open ([0-9.]+) s to ([0-9.]+) s \(released: capacity used up\); delivered ([0-9.e+]+) N s linear, ([0-9.e+]+) N m s )"
      R"(angular; work (-?[0-9.e+]+) J)");
  ASSERT_TRUE(std::regex_search(options, m, delivered)) << options;
  ASSERT_EQ(j["constraints"].size(), 1u);
  const nlohmann::json& c = j["constraints"][0];
  EXPECT_NEAR(std::stod(m[1].str()), c["opened_at"].get<double>(), 1e-3);
  EXPECT_NEAR(std::stod(m[2].str()), c["closed_at"].get<double>(), 1e-3);
  const double linear = c["linear_impulse"].get<double>();
  EXPECT_NEAR(std::stod(m[3].str()), linear, 1e-4 * linear);
  EXPECT_EQ(std::stod(m[4].str()), 0.0);
  const double work = c["work"].get<double>();
  EXPECT_NEAR(std::stod(m[5].str()), work, 1e-4 * std::abs(work));
}

// With weight transfer the trace carries the vehicle's tire loads: the four always sum to its
// weight, and the frontal impact of the striking sedan moves load to its front axle (more than
// 3 kN above the static front-axle load at some step); the struck car, without weight
// transfer, has no load columns.
TEST_F(ExtensionsCliTest, TraceCarriesTheTireLoadsUnderWeightTransfer) {
  const fs::path trace = dir_ / "trace.csv";
  const CommandResult run = smacfit("simulate " + bundled("released-steering-rear-end.yaml") +
                                    " --trace " + trace.string());
  ASSERT_EQ(run.exit_status, 0) << run.err;
  std::istringstream csv(read_file(trace));
  std::string header;
  std::getline(csv, header);
  std::vector<std::string> names;
  std::stringstream header_stream(header);
  for (std::string name; std::getline(header_stream, name, ',');) names.push_back(name);
  std::vector<std::size_t> loads;
  for (const char* wheel : {"LF", "RF", "LR", "RR"}) {
    const auto it = std::find(names.begin(), names.end(), std::string("V1.") + wheel + ".Fz_N");
    ASSERT_NE(it, names.end()) << header;
    loads.push_back(static_cast<std::size_t>(it - names.begin()));
  }
  EXPECT_EQ(header.find("V2.LF.Fz_N"), std::string::npos);
  const double weight = 1700.0 * 9.80665;
  double static_front = -1.0;
  double largest_front = 0.0;
  for (std::string line; std::getline(csv, line);) {
    std::vector<double> row;
    std::stringstream line_stream(line);
    for (std::string cell; std::getline(line_stream, cell, ',');) {
      row.push_back(std::strtod(cell.c_str(), nullptr));
    }
    const double front = row[loads[0]] + row[loads[1]];
    EXPECT_NEAR(front + row[loads[2]] + row[loads[3]], weight, 1e-6 * weight);
    if (static_front < 0) static_front = front;
    largest_front = std::max(largest_front, front);
  }
  EXPECT_GT(largest_front, static_front + 3000.0);
  std::printf("[ measured ] weight transfer: front axle %g N static, %g N at most\n", static_front,
              largest_front);
}

// A fit on an articulated vehicle: rest evidence of both vehicles from a run at the true speeds
// (15 and 7 m/s), the fit started from 12 and 9 m/s. It recovers both within 2 %, its vehicles[0]
// has the trailer object, and the report has the SMAC-87 section.
TEST_F(ExtensionsCliTest, FitOnAnArticulatedCaseRecoversTheSpeeds) {
  const fs::path truth_path = write_case("truth.yaml", kArticulatedCase);
  const nlohmann::json truth = simulate_json(truth_path.string());
  ASSERT_EQ(truth["vehicles"].size(), 2u) << truth.dump(1);
  ASSERT_TRUE(truth["vehicles"][0].contains("trailer"));
  ASSERT_FALSE(truth["contacts"].empty());  // the evidence depends on the collision

  std::ostringstream evidence;
  evidence.precision(17);
  evidence << "evidence:\n  rest:\n";
  for (const nlohmann::json& v : truth["vehicles"]) {
    ASSERT_TRUE(v["at_rest"].get<bool>()) << v.dump(1);
    evidence << "    - {vehicle: " << v["id"].get<std::string>()
             << ", x: " << v["rest"]["x"].get<double>() << ", y: " << v["rest"]["y"].get<double>()
             << ", heading: " << v["rest"]["heading"].get<double>() << "}\n";
  }
  std::string text = replaced(kArticulatedCase, "speed: 15}", "speed: 12}");
  text = replaced(text, "speed: 7}", "speed: 9}");
  text += evidence.str() +
          "fit:\n  unknowns:\n    - {name: T1.speed, min: 5, max: 30}\n"
          "    - {name: V2.speed, min: 2, max: 20}\n  starts: 4\n";
  const fs::path case_path = write_case("fit.yaml", text);
  const fs::path json_path = dir_ / "fit.json";
  const fs::path report_path = dir_ / "fit.md";
  const CommandResult r = smacfit("fit " + case_path.string() + " --json " + json_path.string() +
                                  " --report " + report_path.string());
  ASSERT_EQ(r.exit_status, 0) << r.err;
  const nlohmann::json j = nlohmann::json::parse(read_file(json_path));
  EXPECT_EQ(j["status"], "converged");
  // The two speeds; the default nuisance parameters of rest evidence after a collision: the road
  // friction and the collision's inputs (each car's stiffness, restitution, inter-vehicle
  // friction), fit/fit.md "Priors and nuisance parameters".
  ASSERT_EQ(j["unknowns"].size(), 2u);
  std::set<std::string> nuisance;
  for (const nlohmann::json& u : j["nuisance_parameters"]) {
    EXPECT_TRUE(u["nuisance"].get<bool>()) << u["name"];
    nuisance.insert(u["name"].get<std::string>());
  }
  EXPECT_EQ(nuisance,
            (std::set<std::string>{"surface.friction", "restitution", "inter_vehicle_friction",
                                   "T1.stiffness", "V2.stiffness"}));
  const double truck = j["unknowns"][0]["value"].get<double>();
  const double car = j["unknowns"][1]["value"].get<double>();
  EXPECT_EQ(j["unknowns"][0]["name"], "T1.speed");
  EXPECT_NEAR(truck, 15.0, 0.02 * 15.0);
  EXPECT_EQ(j["unknowns"][1]["name"], "V2.speed");
  EXPECT_NEAR(car, 7.0, 0.02 * 7.0);
  ASSERT_EQ(j["vehicles"].size(), 2u);
  ASSERT_TRUE(j["vehicles"][0].contains("trailer")) << j["vehicles"][0].dump(1);
  const nlohmann::json& trailer = j["vehicles"][0]["trailer"];
  EXPECT_EQ(trailer["id"], "T1 trailer");
  EXPECT_FALSE(trailer["jackknifed"].get<bool>());
  EXPECT_LT(trailer["max_hitch_gap"].get<double>(), 1e-3);
  EXPECT_FALSE(j["vehicles"][1].contains("trailer"));
  EXPECT_FALSE(j.contains("constraints"));
  const std::string report = read_file(report_path);
  const std::size_t section = report.find("## SMAC-87 options at the best fit");
  ASSERT_NE(section, std::string::npos) << report;
  EXPECT_NE(report.find("T1 trailer: at rest", section), std::string::npos) << report;
  std::printf(
      "[ measured ] articulated fit: T1.speed %.5f m/s, V2.speed %.5f m/s (true 15, 7), "
      "cost %g, %d evaluations\n",
      truck, car, j["cost"].get<double>(), j["run"]["evaluations"].get<int>());
}

// `fit --json` carries a case's constraints as `simulate --json` does: the same list (form and
// delivery) and `energy.constraint`, for the best fit (the true speed is recovered, so the same
// run as the simulation).
TEST_F(ExtensionsCliTest, FitJsonCarriesTheConstraints) {
  const std::string case_text = read_file(bundled("narrow-offset-snag.yaml"));
  const nlohmann::json simulated = simulate_json(bundled("narrow-offset-snag.yaml"));
  ASSERT_EQ(simulated["vehicles"].size(), 2u);
  const nlohmann::json& v1 = simulated["vehicles"][0];
  std::ostringstream fit;
  fit.precision(17);
  fit << "evidence:\n  rest:\n    - {vehicle: V1, x: " << v1["rest"]["x"].get<double>()
      << ", y: " << v1["rest"]["y"].get<double>()
      << ", heading: " << v1["rest"]["heading"].get<double>() << "}\n"
      << "fit:\n  unknowns:\n    - {name: V1.speed, min: 2, max: 30}\n  starts: 2\n";
  const std::string text = replaced(case_text, "V1: {x: -2.3, y: 0, heading: 0, speed: 12}",
                                    "V1: {x: -2.3, y: 0, heading: 0, speed: 10}") +
                           fit.str();
  const fs::path case_path = write_case("fit.yaml", text);
  const fs::path json_path = dir_ / "fit.json";
  const fs::path report_path = dir_ / "fit.md";
  const CommandResult r = smacfit("fit " + case_path.string() + " --json " + json_path.string() +
                                  " --report " + report_path.string());
  ASSERT_EQ(r.exit_status, 0) << r.err;
  const nlohmann::json j = nlohmann::json::parse(read_file(json_path));
  // The speed; the road friction and the collision's inputs are the rest evidence's default
  // nuisance parameters.
  ASSERT_EQ(j["unknowns"].size(), 1u);
  EXPECT_EQ(j["nuisance_parameters"].size(), 5u);
  EXPECT_NEAR(j["unknowns"][0]["value"].get<double>(), 12.0, 0.02 * 12.0);
  ASSERT_TRUE(j.contains("constraints")) << j.dump(1);
  ASSERT_EQ(j["constraints"].size(), 1u);
  const nlohmann::json& c = j["constraints"][0];
  const nlohmann::json& s = simulated["constraints"][0];
  for (const char* key : {"name", "between", "point", "start", "duration", "linear", "opened",
                          "opened_at", "released"}) {
    EXPECT_EQ(c[key], s[key]) << key;
  }
  EXPECT_NEAR(c["linear_impulse"].get<double>(), s["linear_impulse"].get<double>(),
              1e-3 * s["linear_impulse"].get<double>());
  ASSERT_TRUE(j["energy"]["constraint"].is_number()) << j.dump(1);
  EXPECT_NEAR(j["energy"]["constraint"].get<double>(),
              simulated["energy"]["constraint"].get<double>(),
              1e-3 * simulated["energy"]["constraint"].get<double>());
  // The rest of the energy balance at the best fit, as simulate gives it.
  for (const char* part : {"crush", "friction", "restitution"}) {
    ASSERT_TRUE(j["energy"][part].is_number()) << part;
    EXPECT_NEAR(j["energy"][part].get<double>(), simulated["energy"][part].get<double>(),
                1e-3 * simulated["energy"][part].get<double>() + 1e-6)
        << part;
  }
  const std::string report = read_file(report_path);
  const std::size_t section = report.find("## SMAC-87 options at the best fit");
  ASSERT_NE(section, std::string::npos) << report;
  EXPECT_NE(report.find("releases beyond 15000 N s", section), std::string::npos) << report;
  EXPECT_NE(report.find("\"interlocked left front corners\" acted", section), std::string::npos)
      << report;
}

// Bad input in the new blocks reaches the command line as any bad input does: exit 2, the
// problem at file:line:col with the field named, nothing written.
TEST_F(ExtensionsCliTest, BadExtensionInputExitsTwoWithTheLocation) {
  struct BadCase {
    const char* label;
    const char* bundled_name;
    const char* from;
    const char* to;
    const char* token;  // where the reader points
    const char* field;
  };
  const BadCase cases[] = {
      {"constraint with an unknown vehicle", "narrow-offset-snag.yaml", "between: [V1, V2]",
       "between: [V1, V9]", "V9]", "constraints[0].between[1]"},
      {"unknown steering mode", "released-steering-rear-end.yaml", "steering: {mode: from_contact}",
       "steering: {mode: sometimes}", "sometimes}", "vehicles[1].steering.mode"},
      {"unknown articulation field", "tractor-trailer-side-impact.yaml", "jackknife: 90}",
       "jackknife: 90, spring: 3}", "spring: 3}", "vehicles[0].trailer.articulation.spring"},
  };
  for (const BadCase& bad : cases) {
    SCOPED_TRACE(bad.label);
    const std::string text = replaced(read_file(bundled(bad.bundled_name)), bad.from, bad.to);
    const fs::path case_path = write_case("bad.yaml", text);
    const fs::path json_path = dir_ / "out.json";
    const CommandResult r =
        smacfit("simulate " + case_path.string() + " --json " + json_path.string());
    EXPECT_EQ(r.exit_status, 2) << r.err;
    EXPECT_NE(r.err.find(case_path.string() + location_of(text, bad.token) + " " + bad.field + ":"),
              std::string::npos)
        << r.err;
    EXPECT_FALSE(fs::exists(json_path));
    EXPECT_TRUE(r.out.empty()) << r.out;
    const CommandResult check = smacfit("check " + case_path.string());
    EXPECT_EQ(check.exit_status, 2);
    EXPECT_NE(check.err.find(bad.field), std::string::npos) << check.err;
  }
}

// The model's own rules (Scenario::validate, core/rules.cpp) that the reader does not check
// field by field reach `check` and `simulate` located like the reader's: exit 2, the problem at
// file:line:col of the field its path names. (cg_to_front_axle against the wheelbase is also
// the reader's, with the value as written; it is here to show both meet at the same place.)
TEST_F(ExtensionsCliTest, TheModelsRulesAreLocatedInTheFile) {
  struct RuleCase {
    const char* label;
    const char* bundled_name;
    const char* from;
    const char* to;
    const char* token;  // where the problem is located
    const char* field;
    const char* message;
  };
  const RuleCase cases[] = {
      // A 17600 lb tractor cannot carry the trailer's 89 kN 2.8 m behind its rear axle.
      {"a hitch that lifts the front axle", "tractor-trailer-side-impact.yaml", "hitch: {x: -2.7,",
       "hitch: {x: -5.8,", "-5.8,", "vehicles[0].trailer.hitch.x",
       "the hitch at x = -5.8 m lifts an axle of the vehicle off the road (the front axle"},
      {"a constraint whose first body is fixed", "barrier-35mph.yaml", "simulation:\n",
       "constraints:\n  - {between: [wall, car], point: [-0.5, 0], duration: 0.1,\n"
       "     linear: {stiffness: 1e6, max_impulse: 1000}}\nsimulation:\n",
       "[wall, car]", "constraints[0].between",
       "the first body cannot be fixed (wall is a fixed object); name the moving vehicle first"},
      {"the CG behind the rear axle", "barrier-35mph.yaml", "cg_to_front_axle: 1.2",
       "cg_to_front_axle: 2.8", "2.8,", "vehicles[0].geometry.cg_to_front_axle",
       "must be > 0 m and < wheelbase (2.7 m), got 2.8"},
  };
  for (const RuleCase& bad : cases) {
    SCOPED_TRACE(bad.label);
    const std::string text = replaced(read_file(bundled(bad.bundled_name)), bad.from, bad.to);
    const fs::path case_path = write_case("bad.yaml", text);
    const std::string expected =
        case_path.string() + location_of(text, bad.token) + " " + bad.field + ": " + bad.message;
    const CommandResult check = smacfit("check " + case_path.string());
    EXPECT_EQ(check.exit_status, 2);
    EXPECT_NE(check.err.find(expected), std::string::npos) << expected << "\n" << check.err;
    const fs::path json_path = dir_ / "out.json";
    const CommandResult r =
        smacfit("simulate " + case_path.string() + " --json " + json_path.string());
    EXPECT_EQ(r.exit_status, 2) << r.err;
    EXPECT_NE(r.err.find(expected), std::string::npos) << expected << "\n" << r.err;
    EXPECT_FALSE(fs::exists(json_path));
  }
}

}  // namespace
