// One place decides whether a case is valid: a case that breaks one rule of the model gets the
// same located problems ("file:line:col: field: problem") from every command that reads it:
// `check`, `simulate`, `fit`, `crash`, and `batch` in its summary. Each fixture is the RICSAC 1
// case (cases/ricsac-01.yaml, which every command accepts) with one field broken; what the
// Python module says of the same fixtures is tools/python/tests/test_bindings.py's.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>
#include <regex>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "tests/support/cli_harness.h"

namespace smacfit::testing {
namespace {

struct Fixture {
  const char* name;
  const char* from;  // the text of cases/ricsac-01.yaml that is broken
  const char* to;
};

// The test's name in gtest's output, not the struct's bytes.
void PrintTo(const Fixture& fixture, std::ostream* out) { *out << fixture.name; }

// One per kind of rule: reader syntax and types, units, references, and the model's ranges.
const Fixture kFixtures[] = {
    {"negative_wheelbase", "wheelbase: \"116 in\"", "wheelbase: \"-116 in\""},
    {"zero_mass", "mass: 2096", "mass: 0"},
    {"zero_yaw_inertia", "yaw_inertia: 2659", "yaw_inertia: 0"},
    {"zero_track", "track: 1.55}", "track: 0}"},
    {"cg_behind_the_car", "cg_to_front: 2.51", "cg_to_front: 7.51"},
    {"negative_stiffness", "A: \"624 N/cm\"", "A: \"-624 N/cm\""},
    {"unknown_restitution", "restitution: normal\n  - id: V2", "restitution: bouncy\n  - id: V2"},
    {"heading_not_a_number", "heading: 0, speed: 8.8", "heading: north, speed: 8.8"},
    {"speed_in_a_wrong_unit", "heading: 0, speed: 8.8", "heading: 0, speed: \"8.8 kg\""},
    {"negative_max_time", "max_time: 1.0", "max_time: -1.0"},
    {"crush_of_an_unknown_vehicle", "{vehicle: V1, side: front", "{vehicle: V9, side: front"},
    {"crush_deeper_than_a_car", "depths: [0.10, 0.14", "depths: [12.10, 0.14"},
    {"misspelt_key", "yaw_inertia: 5054", "yaw_inertia: 5054\n    yaw_inertai: 5054"},
    // The vehicles' ranges, decided by the model's rules (Vehicle::validate,
    // core/rules_vehicle.cpp).
    {"mass_below_its_limit", "mass: 2096", "mass: 0.5"},
    {"wheelbase_longer_than_the_car", "wheelbase: \"116 in\"", "wheelbase: \"300 in\""},
    {"front_axle_ahead_of_the_bumper", "cg_to_front_axle: 1.33", "cg_to_front_axle: 2.6"},
    {"restitution_past_elastic", "restitution: normal\n  - id: V2",
     "restitution: {c0: 1.2}\n  - id: V2"},
    {"stiffness_below_its_limit", "B: \"23 N/cm^2\"", "B: 0.5"},
    {"kv_for_every_side_at_once",
     "crash3:\n        right:", "kv: 0\n      crash3:\n        right:"},
    // The road's and the run's: start states and constraints (StartState::validate,
    // ImpulsiveConstraint::validate).
    {"start_speed_backwards", "heading: 0, speed: 8.8", "heading: 0, speed: -8.8"},
    {"constraint_without_a_window", "simulation:\n",
     "constraints:\n  - {between: [V1, V2], point: [2.5, 0], duration: 0,\n"
     "     linear: {stiffness: 5000, max_impulse: 0}}\nsimulation:\n"},
    // The evidence's (the items' validate(), core/rules_evidence.cpp); an item with a problem of
    // the reader's own keeps its index, and its range problem is listed with it.
    {"crush_wider_than_its_limit", "width: 1.17", "width: 150"},
    {"departure_sigma_of_zero", "yaw_rate: 90}", "yaw_rate: 90, sigma: {speed: 0}}"},
    {"crush_of_an_unknown_vehicle_with_a_negative_depth",
     "{vehicle: V1, side: front, width: 1.17, offset: 0.36,\n       depths: [0.10",
     "{vehicle: V9, side: front, width: 1.17, offset: 0.36,\n       depths: [-0.10"},
    // A sigma > 0 below a millionth of its unit: `check` passed it and `fit` failed at every
    // start, unlocated; a crush profile wider than its side, centred off the car or deeper than
    // the car across it: every command passed it.
    {"departure_sigma_below_a_millionth", "yaw_rate: 90}", "yaw_rate: 90, sigma: {speed: 5e-324}}"},
    {"crush_wider_than_the_front", "width: 1.17", "width: 20"},
    {"crush_centred_off_the_car", "offset: 0.36", "offset: 50"},
    {"crush_deeper_than_the_car_is_long", "depths: [0.10, 0.14", "depths: [6.0, 0.14"},
    // A run shorter than one time step ran no step, and `fit` called that converged.
    {"max_time_below_one_step", "max_time: 1.0", "max_time: 5e-324"},
    // A start with one car on the other's spot: `crash` gave impact speeds for it.
    {"second_car_on_the_first", "V2: {x: 3.89, y: 0.28,", "V2: {x: 0, y: 0,"},
    // The fit block's (FitSpec::validate, fit/fit_spec.cpp).
    {"unknown_range_upside_down", "{name: V1.speed, min: 0, max: 30}",
     "{name: V1.speed, min: 40, max: 30}"},
    {"prior_without_a_spread", "{name: V2.speed, min: 0, max: 30}",
     "{name: V2.speed, min: 0, max: 30, prior: {mean: 8, sd: 0}}"},
    {"prior_spread_below_a_millionth", "{name: V2.speed, min: 0, max: 30}",
     "{name: V2.speed, min: 0, max: 30, prior: {mean: 8, sd: 1e-320}}"},
    {"no_start_at_all", "starts: 16", "starts: 0"},
    {"posterior_of_no_samples", "random_seed: 1", "random_seed: 1\n  posterior: {samples: 0}"},
    // A problem of the reader's own and a range problem, listed together.
    {"a_type_and_a_range_together", "geometry: {length: 5.41, width: 1.96",
     "geometry: {length: long, width: -1.96"},
};

// The located problem lines of a command's stderr (or a batch entry's errors), as a set: the
// commands may close with different summary lines, never with different problems.
std::set<std::string> located_lines(const std::string& text, const std::string& path) {
  std::set<std::string> lines;
  std::istringstream in(text);
  const std::regex located(
      "^" + std::regex_replace(path, std::regex(R"([.^$|()\[\]{}*+?\\])"), R"(\$&)") +
      R"(:\d+:\d+: .*)");
  for (std::string line; std::getline(in, line);) {
    if (std::regex_match(line, located)) lines.insert(line);
  }
  return lines;
}

class SameProblemsTest : public CliHarness, public ::testing::WithParamInterface<Fixture> {};

TEST_P(SameProblemsTest, EveryCommandNamesTheSameProblemsOfABrokenCase) {
  const Fixture& fixture = GetParam();
  const fs::path cases = dir_ / "cases";
  fs::create_directories(cases);
  const fs::path path = cases / (std::string(fixture.name) + ".yaml");
  write_file(path, replaced(read_file(bundled_case("ricsac-01.yaml")), fixture.from, fixture.to));

  const CommandResult check = smacfit("check " + path.string());
  ASSERT_EQ(check.exit_status, 2) << check.out << check.err;
  const std::set<std::string> expected = located_lines(check.err, path.string());
  ASSERT_FALSE(expected.empty()) << check.err;

  for (const std::string command : {"simulate", "fit", "crash"}) {
    const CommandResult run =
        smacfit(command + " " + path.string() + " --json " + (dir_ / (command + ".json")).string());
    EXPECT_EQ(run.exit_status, 2) << command << ": " << run.err;
    EXPECT_EQ(located_lines(run.err, path.string()), expected) << command << ":\n" << run.err;
    EXPECT_FALSE(fs::exists(dir_ / (command + ".json"))) << command << " wrote its result";
  }

  const fs::path out = dir_ / "batch";
  const CommandResult batch = smacfit("batch " + path.string() + " --out " + out.string());
  EXPECT_NE(batch.exit_status, 0) << batch.err;
  const nlohmann::json summary = nlohmann::json::parse(read_file(out / "summary.json"));
  std::string errors;
  for (const nlohmann::json& entry : summary.at("cases")) {
    for (const nlohmann::json& error : entry.at("errors"))
      errors += error.get<std::string>() + "\n";
  }
  EXPECT_EQ(located_lines(errors, path.string()), expected) << "batch:\n" << errors;
}

INSTANTIATE_TEST_SUITE_P(OneRuleBroken, SameProblemsTest, ::testing::ValuesIn(kFixtures),
                         [](const ::testing::TestParamInfo<Fixture>& param) {
                           return std::string(param.param.name);
                         });

}  // namespace
}  // namespace smacfit::testing
