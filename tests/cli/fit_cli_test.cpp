// `smacfit fit` as a user runs it: identical JSON for 1 and 2 threads, the residual report
// against a hand computation, the exit codes (0 converged, 3 not converged with the results
// still written, 2 for a bad `fit` section with the field named and nothing written).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <regex>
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

// One car braked on all wheels at 0.8 from 10 m/s (the fit's start), one rest item at
// (14.0, 0.6) heading 15 deg with sigmas 0.3 m and 5 deg; the unknown is the speed. The road
// friction is given exactly (no nuisance parameter), so that the residuals can be checked by
// hand; the friction nuisance has its own tests (tests/fit/nuisance_test.cpp). Shared with the
// batch and Python tests and the batch benchmark.
const std::string kStraightBrakingCase = smacfit::testing::test_case_text("straight-braking.yaml");

// Whether a line of `text` matches `pattern` whole.
bool has_line(const std::string& text, const std::string& pattern) {
  const std::regex line_pattern(pattern);
  std::istringstream lines(text);
  for (std::string line; std::getline(lines, line);) {
    if (std::regex_match(line, line_pattern)) return true;
  }
  return false;
}

class FitCliTest : public CliHarness {
 protected:
  fs::path write_case(const std::string& name, const std::string& text) const {
    const fs::path path = dir_ / name;
    write_file(path, text);
    return path;
  }

  static std::string ricsac1_text() {
    return read_file(smacfit::testing::bundled_case("ricsac-01.yaml"));
  }

  // RICSAC 1 without its `fit` section (the last one of the file), for tests that write their
  // own.
  static std::string ricsac1_without_fit() {
    const std::string text = ricsac1_text();
    const std::size_t at = text.find("\nfit:\n");
    EXPECT_NE(at, std::string::npos);
    return at == std::string::npos ? text : text.substr(0, at + 1);
  }

  // Runs `fit` (with `extra` arguments) on a case and expects exit 2 with `field` named on
  // stderr, and neither the JSON nor the report written, nothing on stdout.
  void expect_bad_input(const std::string& case_text, const std::string& field,
                        const std::string& extra = "") {
    const fs::path case_path = write_case("bad.yaml", case_text);
    const fs::path json_path = dir_ / "out.json";
    const fs::path report_path = dir_ / "out.md";
    const CommandResult r = smacfit("fit " + case_path.string() + " --json " + json_path.string() +
                                    " --report " + report_path.string() + " " + extra);
    EXPECT_EQ(r.exit_status, 2) << r.err;
    EXPECT_NE(r.err.find(field + ":"), std::string::npos) << r.err;
    EXPECT_NE(r.err.find(case_path.string() + ":"), std::string::npos) << r.err;
    EXPECT_FALSE(fs::exists(json_path));
    EXPECT_FALSE(fs::exists(report_path));
    EXPECT_TRUE(r.out.empty()) << r.out;
  }

  // One CRASH3 answer: the fit's CRASH3 section (report and JSON) is `smacfit crash`'s result
  // for the case, the same method and numbers. The intersection case has no departure
  // evidence: the fit's CRASH3 said "n/a" (method damage: its start point's separation
  // velocities are those of evidence.departure only) where `crash`, with the trajectory
  // analysis of the rest positions, gives 16.44 / 9.05 m/s by momentum.
  void expect_crash_commands_answer(const std::string& case_path, const nlohmann::json& fit,
                                    const std::string& report) const {
    const fs::path crash_json = dir_ / "crash.json";
    const CommandResult crash = smacfit("crash " + case_path + " --json " + crash_json.string());
    ASSERT_EQ(crash.exit_status, 0) << crash.err;
    const nlohmann::json c = nlohmann::json::parse(read_file(crash_json));
    EXPECT_EQ(c["method"], "momentum");
    EXPECT_EQ(fit["crash3"]["method"], c["method"]);
    ASSERT_EQ(fit["crash3"]["vehicles"].size(), c["vehicles"].size());
    for (std::size_t v = 0; v < c["vehicles"].size(); ++v) {
      const nlohmann::json& mine = fit["crash3"]["vehicles"][v];
      const nlohmann::json& theirs = c["vehicles"][v];
      EXPECT_EQ(mine["id"], theirs["id"]);
      EXPECT_EQ(mine["impact_speed"], theirs["impact_speed"]);
      EXPECT_EQ(mine["delta_v"], theirs["delta_v"]);
      EXPECT_EQ(mine["impact_speed_method"], "momentum");
      EXPECT_EQ(mine["separation_source"], "trajectory");
    }
    EXPECT_EQ(fit["crash3"]["seed"]["method"], "damage");  // what seeded the search
    // The consistency checks CRASH3 fails (here damage and momentum delta-V 22.6 % apart), as
    // `crash --json` words them: the HTML page lists them from the JSON.
    ASSERT_FALSE(c["warnings"].empty());
    EXPECT_EQ(fit["crash3"]["warnings"], c["warnings"]);
    EXPECT_NE(report.find("| V1 | 8.63 m/s | "), std::string::npos) << report;
    EXPECT_NE(report.find("| 16.44 m/s (momentum) |"), std::string::npos) << report;
    EXPECT_NE(report.find("| 9.05 m/s (momentum) |"), std::string::npos) << report;
    EXPECT_NE(report.find("**The search's CRASH3 start point differs:**"), std::string::npos)
        << report;
  }
};

// `smacfit fit --json` on RICSAC 1 (two speeds, crush and departure evidence, the CRASH3 seed;
// 2 quasi-random starts and a 2 ms collision step to keep it short) is identical for 1 and 2
// threads once the run record's wall_seconds and threads are removed; the CRASH3 estimate is
// there (the seed helper now lives in fit/).
TEST_F(FitCliTest, JsonIsIdenticalForOneAndTwoThreads) {
  std::string text = replaced(ricsac1_text(), "  starts: 16\n", "  starts: 2\n");
  text = replaced(text, "simulation:\n  max_time: 1.0\n",
                  "simulation:\n  max_time: 1.0\n  dt: {collision: 0.002}\n");
  const fs::path case_path = write_case("ricsac-01-quick.yaml", text);
  nlohmann::json results[2];
  for (int threads : {1, 2}) {
    const fs::path json_path = dir_ / ("fit-" + std::to_string(threads) + ".json");
    const CommandResult r = smacfit("fit " + case_path.string() + " --json " + json_path.string() +
                                    " --threads " + std::to_string(threads));
    ASSERT_TRUE(r.exit_status == 0 || r.exit_status == 3) << r.err;
    nlohmann::json j = nlohmann::json::parse(read_file(json_path));
    EXPECT_EQ(j["run"]["threads"], threads);
    ASSERT_TRUE(j["run"].contains("wall_seconds"));
    j["run"].erase("wall_seconds");
    j["run"].erase("threads");
    results[threads - 1] = j;
  }
  EXPECT_EQ(results[0], results[1]) << results[0].dump(1) << "\n" << results[1].dump(1);
  const nlohmann::json& j = results[0];
  EXPECT_EQ(j["command"], "fit");
  EXPECT_EQ(j["crash3"]["method"], "momentum");
  for (const auto& v : j["crash3"]["vehicles"]) {
    ASSERT_TRUE(v["impact_speed"].is_number()) << v.dump();
  }
  for (const auto& u : j["unknowns"]) {
    std::printf("[ measured ] RICSAC 1 quick fit %s = %g +- %g\n",
                u["name"].get<std::string>().c_str(), u["value"].get<double>(),
                u["sd"].is_number() ? u["sd"].get<double>() : -1.0);
  }
}

// The residual report against a hand computation. Straight braking keeps the car on its axis
// (y = 0, heading 0), the speed is fitted to the measured x, so by hand:
//   y: (0 - 0.6) / 0.3 = -2.00, heading: (0 - 15) / 5 = -3.00, cost = 4 + 9 = 13,
//   shares 4/13 = 30.8 % and 9/13 = 69.2 %; the block cost and the top-level cost are 13.
TEST_F(FitCliTest, ResidualReportMatchesAHandComputation) {
  const fs::path case_path = write_case("straight.yaml", kStraightBrakingCase);
  const fs::path json_path = dir_ / "fit.json";
  const fs::path report_path = dir_ / "fit.md";
  const CommandResult r = smacfit("fit " + case_path.string() + " --json " + json_path.string() +
                                  " --report " + report_path.string());
  ASSERT_EQ(r.exit_status, 0) << r.err;
  const nlohmann::json j = nlohmann::json::parse(read_file(json_path));
  EXPECT_EQ(j["status"], "converged");
  ASSERT_EQ(j["residuals"].size(), 1u);
  const nlohmann::json& rest = j["residuals"][0];
  EXPECT_EQ(rest["evidence"], "rest V1");
  EXPECT_NEAR(rest["normalized"][1].get<double>(), -2.0, 1e-8);
  EXPECT_NEAR(rest["normalized"][2].get<double>(), -3.0, 1e-8);
  double sum = 0;
  for (std::size_t k = 0; k < rest["normalized"].size(); ++k) {
    const double n = rest["normalized"][k].get<double>();
    EXPECT_NEAR(n,
                (rest["simulated"][k].get<double>() - rest["measured"][k].get<double>()) /
                    rest["sigma"][k].get<double>(),
                1e-12);
    sum += n * n;
  }
  EXPECT_NEAR(rest["cost"].get<double>(), sum, 1e-12);
  EXPECT_NEAR(j["cost"].get<double>(), sum, 1e-12);
  EXPECT_NEAR(j["cost"].get<double>(), 13.0, 1e-3);
  // x, y and heading less the speed: the still-moving penalty is not a measurement.
  EXPECT_EQ(j["degrees_of_freedom"], 2);
  const std::string report = read_file(report_path);
  EXPECT_EQ(report, r.out);  // the report printed is the report written
  // Each row with its unit, at the decimals of two significant digits of its sigma.
  EXPECT_NE(report.find("| rest V1 | y | m | 0.60 | 0.00 | 0.30 | -2.00 | 30.8 % |"),
            std::string::npos)
      << report;
  EXPECT_NE(report.find("| rest V1 | heading | deg | 15.0 | 0.0 | 5.0 | -3.00 | 69.2 % |"),
            std::string::npos)
      << report;
  EXPECT_EQ(report.find("-0.0"), std::string::npos) << report;
  EXPECT_NE(report.find("Cost (chi-square) 13.000 over 4 residuals, 2 degrees of freedom"),
            std::string::npos)
      << report;
}

// One meaning of `separation`: the primary separation, the end of the primary collision, which
// the departure evidence is compared with; the end of the run's last contact is `last_contact`.
// RICSAC 1 near its fit (V1 11-12.5 m/s, V2 8-9 m/s): the cars separate after about 0.11 s
// (V1 departing at about 6 deg) and touch again in the run-out, in contact at the end of the
// 1 s run (V1 then moving at about 45 deg). In `fit --json` each vehicle's separation is
// exactly what its departure residual simulates (direction, speed, yaw rate); the report
// names both.
TEST_F(FitCliTest, SeparationIsThePrimaryOneAndTheDepartureResidualUsesIt) {
  const fs::path case_path = write_case("ricsac-01-near.yaml", ricsac1_without_fit() + R"(fit:
  unknowns:
    - {name: V1.speed, min: 11.0, max: 12.5}
    - {name: V2.speed, min: 8.0, max: 9.0}
  starts: 2
)");
  const fs::path json_path = dir_ / "fit.json";
  const fs::path report_path = dir_ / "fit.md";
  const CommandResult r = smacfit("fit " + case_path.string() + " --threads 2 --json " +
                                  json_path.string() + " --report " + report_path.string());
  ASSERT_TRUE(r.exit_status == 0 || r.exit_status == 3) << r.err;
  const nlohmann::json j = nlohmann::json::parse(read_file(json_path));
  ASSERT_EQ(j["vehicles"].size(), 2u);
  for (const auto& vehicle : j["vehicles"]) {
    const std::string id = vehicle["id"].get<std::string>();
    SCOPED_TRACE(id);
    ASSERT_TRUE(vehicle.contains("separation")) << vehicle.dump();
    ASSERT_TRUE(vehicle.contains("last_contact")) << vehicle.dump();
    const auto& separation = vehicle["separation"];
    const auto& last = vehicle["last_contact"];
    EXPECT_LT(separation["time"].get<double>(), 0.2);
    EXPECT_GT(last["time"].get<double>(), separation["time"].get<double>() + 0.5);
    EXPECT_GT(std::abs(last["direction"].get<double>() - separation["direction"].get<double>()),
              10.0);
    const auto residual = std::find_if(
        j["residuals"].begin(), j["residuals"].end(),
        [&](const nlohmann::json& item) { return item["evidence"] == "departure " + id; });
    ASSERT_NE(residual, j["residuals"].end());
    EXPECT_EQ((*residual)["components"], nlohmann::json::array({"direction", "speed", "yaw rate"}));
    EXPECT_NEAR((*residual)["simulated"][0].get<double>(), separation["direction"].get<double>(),
                1e-9);
    EXPECT_NEAR((*residual)["simulated"][1].get<double>(), separation["speed"].get<double>(),
                1e-12);
    EXPECT_NEAR((*residual)["simulated"][2].get<double>(), separation["yaw_rate"].get<double>(),
                1e-9);
  }
  const double v1_direction = j["vehicles"][0]["separation"]["direction"].get<double>();
  EXPECT_GT(v1_direction, 0.0);
  EXPECT_LT(v1_direction, 15.0);
  std::printf(
      "[ measured ] RICSAC 1 near its fit: V1 separation direction %g deg, last contact "
      "direction %g deg at %g s\n",
      v1_direction, j["vehicles"][0]["last_contact"]["direction"].get<double>(),
      j["vehicles"][0]["last_contact"]["time"].get<double>());
  const std::string report = read_file(report_path);
  EXPECT_NE(report.find("| primary separation (dir, speed, yaw rate) |"), std::string::npos)
      << report;
  EXPECT_NE(report.find("- V1: last contact ends at 1.000 s"), std::string::npos) << report;
}

// Cells of a Markdown table row "| a | b |" (the text between the pipes), or none for a line
// that is not a table row.
std::vector<std::string> table_cells(const std::string& line) {
  std::vector<std::string> cells;
  if (line.size() < 2 || line.front() != '|' || line.back() != '|') return cells;
  std::size_t from = 1;
  for (std::size_t at = line.find('|', from); at != std::string::npos; at = line.find('|', from)) {
    cells.push_back(line.substr(from, at - from));
    from = at + 1;
  }
  return cells;
}

// Every Markdown table of the fit report is well formed: its separator row has one `---` cell
// per header column, and every row as many cells. The alternatives table is among them: an
// unknown the evidence does not depend on (the inter-vehicle friction of a single car) leaves
// equally good minima at distinct values of it, which the report lists as alternatives.
TEST_F(FitCliTest, EveryMarkdownTableHasOneSeparatorCellPerColumn) {
  const std::string text =
      replaced(kStraightBrakingCase, "    - {name: V1.speed, min: 0, max: 40}\n",
               "    - {name: V1.speed, min: 0, max: 40}\n"
               "    - {name: inter_vehicle_friction, min: 0.3, max: 1.0}\n");
  const fs::path case_path =
      write_case("flat.yaml", replaced(text, "  starts: 2\n", "  starts: 4\n"));
  const fs::path report_path = dir_ / "fit.md";
  const CommandResult r =
      smacfit("fit " + case_path.string() + " --report " + report_path.string());
  ASSERT_TRUE(r.exit_status == 0 || r.exit_status == 3) << r.err;
  const std::string report = read_file(report_path);
  ASSERT_NE(report.find("## Alternative solutions\n\nOther distinct minima"), std::string::npos)
      << report;
  std::istringstream lines(report);
  std::string line;
  std::vector<std::string> header;
  int tables = 0;
  int rows_in_table = 0;
  while (std::getline(lines, line)) {
    const std::vector<std::string> cells = table_cells(line);
    if (cells.empty()) {
      header.clear();
      continue;
    }
    if (header.empty()) {
      header = cells;
      rows_in_table = 0;
      ++tables;
      continue;
    }
    ++rows_in_table;
    EXPECT_EQ(cells.size(), header.size()) << line << "\n" << report;
    if (rows_in_table == 1) {
      for (const std::string& cell : cells) EXPECT_EQ(cell, "---") << line;
    }
  }
  // Unknowns, vehicles, residuals, alternatives; no CRASH3 table: the case has no crush
  // evidence, and the section says why `smacfit crash` refuses it, located, instead of a table
  // of "n/a".
  EXPECT_EQ(tables, 4) << report;
  EXPECT_NE(report.find("CRASH3 was not run: `smacfit crash` refuses this case:\n\n- " +
                        case_path.string() + ":"),
            std::string::npos)
      << report;
  EXPECT_NE(report.find("| cost | V1.speed | inter_vehicle_friction |\n|---|---|---|\n"),
            std::string::npos)
      << report;
}

// A bad `fit` section (or evidence for a vehicle that is not in the case) is bad input: exit
// 2, the field named, no JSON or report written.
TEST_F(FitCliTest, BadFitSectionsExitTwoNamingTheField) {
  const std::string base = ricsac1_without_fit();
  {
    SCOPED_TRACE("unknown parameter name");
    expect_bad_input(base + "fit:\n  unknowns:\n    - {name: V1.sped}\n", "fit.unknowns[0].name");
  }
  {
    SCOPED_TRACE("unknown vehicle in a parameter name");
    expect_bad_input(base + "fit:\n  unknowns:\n    - {name: V3.speed}\n", "fit.unknowns[0].name");
  }
  {
    SCOPED_TRACE("min > max");
    expect_bad_input(base + "fit:\n  unknowns:\n    - {name: V1.speed, min: 20, max: 10}\n",
                     "fit.unknowns[0].min");
  }
  {
    SCOPED_TRACE("min = max: an empty range");
    expect_bad_input(base + "fit:\n  unknowns:\n    - {name: V1.speed, min: 10, max: 10}\n",
                     "fit.unknowns V1.speed");
  }
  {
    SCOPED_TRACE("evidence for a vehicle not in the case");
    expect_bad_input(
        replaced(base, "- {vehicle: V1, direction: 17", "- {vehicle: V9, direction: 17"),
        "evidence.departure[0].vehicle");
  }
  {
    SCOPED_TRACE("unknown optimizer in the case");
    expect_bad_input(base + "fit:\n  optimizer: simplex\n", "fit.optimizer");
  }
  {
    SCOPED_TRACE("unknown optimizer on the command line");
    expect_bad_input(base, "fit.optimizer", "--optimizer simplex");
  }
}

// A search that stops at its evaluation budget exits 3 and still writes its results. Honest
// case: GN_DIRECT_L (a global search that does not stop on a tolerance in practice) run alone
// with the fixed budget of 150 evaluations per unknown on a two-unknown problem.
TEST_F(FitCliTest, NotConvergedExitsThreeAndStillWritesTheResults) {
  std::string text =
      replaced(kStraightBrakingCase, "  starts: 2\n", "  starts: 2\n  optimizer: GN_DIRECT_L\n");
  text =
      replaced(text, "    - {name: V1.speed, min: 0, max: 40}\n",
               "    - {name: V1.speed, min: 0, max: 40}\n    - {name: V1.heading, within: 10}\n");
  const fs::path case_path = write_case("direct.yaml", text);
  const fs::path json_path = dir_ / "fit.json";
  const fs::path report_path = dir_ / "fit.md";
  const CommandResult r = smacfit("fit " + case_path.string() + " --json " + json_path.string() +
                                  " --report " + report_path.string());
  EXPECT_EQ(r.exit_status, 3) << r.err;
  ASSERT_TRUE(fs::exists(json_path));
  ASSERT_TRUE(fs::exists(report_path));
  const nlohmann::json j = nlohmann::json::parse(read_file(json_path));
  EXPECT_EQ(j["status"], "not_converged");
  EXPECT_EQ(j["run"]["optimizer"], "GN_DIRECT_L");
  EXPECT_EQ(j["unknowns"].size(), 2u);
  EXPECT_TRUE(j["unknowns"][0]["value"].is_number());
  EXPECT_NE(read_file(report_path).find("**Status: not_converged**"), std::string::npos);
}

// The worked example, as the README runs it: the synthetic intersection case is fitted from its
// rest positions, tire marks and crush profiles with a point of impact under priors, and the
// truth it was made from (tools/scripts/make_synthetic_intersection.py: 15.6 and 9.4 m/s) lies
// within 2 sd of each fitted speed; the fit is called good and every default nuisance parameter is
// in the result with its prior. `check` lists the priors the fit will use.
TEST_F(FitCliTest, IntersectionWorkedExampleRecoversItsTruth) {
  const std::string case_path = smacfit::testing::bundled_case("intersection-synthetic.yaml");
  const CommandResult check = smacfit("check " + case_path);
  ASSERT_EQ(check.exit_status, 0) << check.err;
  EXPECT_NE(check.out.find("prior V2.x: normal"), std::string::npos) << check.out;
  EXPECT_NE(check.out.find("prior V1.stiffness: log-normal, median 1, sd of ln 0.3"),
            std::string::npos)
      << check.out;
  EXPECT_NE(check.out.find("prior surface.friction: normal, 0.75 +- 0.075"), std::string::npos)
      << check.out;

  const fs::path json_path = dir_ / "fit.json";
  const CommandResult r = smacfit("fit " + case_path + " --threads 2 --json " + json_path.string());
  ASSERT_EQ(r.exit_status, 0) << r.err;
  const nlohmann::json j = nlohmann::json::parse(read_file(json_path));
  EXPECT_EQ(j["quality"], "good");
  expect_crash_commands_answer(case_path, j, r.out);
  const std::vector<std::pair<std::string, double>> truth = {{"V1.speed", 15.6}, {"V2.speed", 9.4}};
  std::vector<std::string> names;
  std::vector<std::string> nuisance;
  for (const nlohmann::json& u : j["nuisance_parameters"]) {
    nuisance.push_back(u["name"]);
    EXPECT_TRUE(u.contains("prior")) << u["name"];
  }
  for (const nlohmann::json& u : j["unknowns"]) {
    names.push_back(u["name"]);
    for (const auto& [name, value] : truth) {
      if (u["name"] != name) continue;
      ASSERT_TRUE(u["sd"].is_number()) << name;
      const double error = u["value"].get<double>() - value;
      std::printf("[ measured ] intersection %s error %.3f m/s, sd %.3f m/s\n", name.c_str(), error,
                  u["sd"].get<double>());
      EXPECT_LE(std::abs(error), 2.0 * u["sd"].get<double>()) << name;
    }
  }
  EXPECT_EQ(names,
            (std::vector<std::string>{"V1.speed", "V2.speed", "V2.x", "V2.y", "V2.heading"}));
  EXPECT_EQ(nuisance, (std::vector<std::string>{"V1.stiffness", "V2.stiffness", "restitution",
                                                "inter_vehicle_friction", "surface.friction"}));
}

// The EDR worked example, as the README runs it: V1's EDR download and both crush profiles
// (tools/scripts/make_synthetic_edr.py: truth 17.0 and 8.5 m/s, recorder time zero 5 ms after first
// contact) give both impact speeds within 2 sd, a good fit, the result's `edr` array with the
// fitted time zero and braking deceleration, residual rows with their times, and the report's
// plots.
TEST_F(FitCliTest, EdrWorkedExampleRecoversItsTruthAndPlotsTheRecord) {
  const std::string case_path = smacfit::testing::bundled_case("edr-synthetic.yaml");
  const fs::path json_path = dir_ / "edr.json";
  const fs::path html_path = dir_ / "edr.html";
  const CommandResult r = smacfit("fit " + case_path + " --threads 2 --json " + json_path.string() +
                                  " --html " + html_path.string());
  ASSERT_EQ(r.exit_status, 0) << r.err;
  const nlohmann::json j = nlohmann::json::parse(read_file(json_path));
  // p = 1.0000 at chi-square/dof 0.11: the synthetic record's sigmas are wide, and the verdict
  // says so (it said "good").
  EXPECT_EQ(j["quality"], "suspiciously good");
  EXPECT_NE(r.out.find("**fit suspiciously good**"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("**Suspiciously good fit:** p > 0.999"), std::string::npos) << r.out;
  // Each quantity with its unit: the time zero in ms, the deceleration in g, the EDR's rows in
  // km/h like its plot; the message not said twice after the status.
  EXPECT_TRUE(
      has_line(r.out, R"(\| V1\.edr_time_zero \| \d\.\d ms \| \d\.\d ms \| -20 ms \| 20 ms \|.*)"))
      << r.out;
  EXPECT_TRUE(has_line(r.out, R"(\| V1\.braking_deceleration \| 0\.\d{3} g \| 0\.0\d{2} g \|.*)"))
      << r.out;
  EXPECT_TRUE(
      has_line(r.out, R"(\| edr V1 pre-crash speed \| t = -2\.000 s \| km/h \| 84\.0 \| .*)"))
      << r.out;
  EXPECT_EQ(r.out.find("(converged)"), std::string::npos) << r.out;
  EXPECT_EQ(r.out.find("-0.00 "), std::string::npos) << r.out;
  // Every unknown says whether its prior set it; the speeds and the time zero have no prior, so
  // the evidence alone sets them (the rule itself: fit_report_test, SetByPrior).
  for (const char* list : {"unknowns", "nuisance_parameters"}) {
    for (const nlohmann::json& u : j[list]) {
      ASSERT_TRUE(u["set_by_prior"].is_boolean()) << u["name"];
      const std::string name = u["name"].get<std::string>();
      if (name.ends_with(".speed") || name.ends_with(".edr_time_zero")) {
        EXPECT_FALSE(u["set_by_prior"].get<bool>()) << name;
      }
    }
  }
  for (const nlohmann::json& u : j["unknowns"]) {
    const double truth = u["name"] == "V1.speed" ? 17.0 : 8.5;
    ASSERT_TRUE(u["sd"].is_number()) << u["name"];
    const double error = u["value"].get<double>() - truth;
    std::printf("[ measured ] edr case %s error %.3f m/s, sd %.3f m/s\n",
                u["name"].get<std::string>().c_str(), error, u["sd"].get<double>());
    EXPECT_LE(std::abs(error), 2.0 * u["sd"].get<double>()) << u["name"];
  }
  ASSERT_EQ(j["edr"].size(), 1u);
  const nlohmann::json& edr = j["edr"][0];
  EXPECT_NEAR(edr["time_zero"]["value"].get<double>(), 0.005,
              2.0 * edr["time_zero"]["sd"].get<double>());
  EXPECT_TRUE(edr["braking_deceleration"]["sd"].is_number());
  EXPECT_EQ(edr["pre_crash"]["t"].size(), 11u);
  bool timed = false;
  for (const nlohmann::json& block : j["residuals"]) {
    if (block["evidence"] == "edr V1 longitudinal delta-V") timed = block["times"].size() == 26;
  }
  EXPECT_TRUE(timed);
  const std::string html = read_file(html_path);
  EXPECT_NE(html.find("<section id=\"edr\">"), std::string::npos);
  EXPECT_NE(html.find("V1 pre-crash speed"), std::string::npos);
}

}  // namespace

// Monte Carlo re-fits must be able to leave the best fit: on a near-linear case (the rest
// position of a braked car fixes its speed and heading almost linearly within their sigmas) the
// 5-95 % band of 400 re-fits is the 90 % interval of the sd, 2 x 1.645 sd, within 25 % (the
// band's own sampling error at 400 samples is about 7 %).
TEST(FitMonteCarlo, TheBandOfANearLinearFitIsTheSdsNinetyPercentInterval) {
  const fs::path dir = smacfit::testing::test_directory("FitMonteCarlo_Band");
  fs::create_directories(dir);
  const fs::path json = dir / "fit.json";
  const std::string case_path =
      (fs::path(SMACFIT_SOURCE_DIR) / "tests" / "data" / "braking-two-unknowns.yaml").string();
  ASSERT_EQ(smacfit::testing::run_command(smacfit::testing::smacfit_binary() + " fit " + case_path +
                                          " --monte-carlo 400 --threads 2 --json " + json.string() +
                                          " >/dev/null"),
            0);
  const nlohmann::json result = nlohmann::json::parse(read_file(json));
  fs::remove_all(dir);
  for (const nlohmann::json& unknown : result["unknowns"]) {
    const double band = unknown["p95"].get<double>() - unknown["p05"].get<double>();
    const double interval = 2.0 * 1.645 * unknown["sd"].get<double>();
    std::printf("[ measured ] %s: Monte Carlo band %.4f, 2 x 1.645 sd %.4f, ratio %.3f\n",
                unknown["name"].get<std::string>().c_str(), band, interval, band / interval);
    EXPECT_NEAR(band / interval, 1.0, 0.25) << unknown["name"];
  }
}

// ---- The posterior (fit --posterior) ---------------------------------------------------------

class PosteriorCliTest : public FitCliTest {
 protected:
  static std::string near_linear_case() {
    return (fs::path(SMACFIT_SOURCE_DIR) / "tests" / "data" / "braking-two-unknowns.yaml").string();
  }
  nlohmann::json fit_with_posterior(const std::string& arguments, int expected_exit) const {
    const fs::path json = dir_ / "fit.json";
    const CommandResult result =
        smacfit("fit " + near_linear_case() + " " + arguments + " --json " + json.string());
    EXPECT_EQ(result.exit_status, expected_exit) << result.err << result.out;
    return nlohmann::json::parse(read_file(json));
  }
};

// On a near-linear fit the posterior is the Laplace approximation the sd measures: its median at
// the best fit and its 68 % half-width the sd, within the Monte Carlo error of 20000 samples
// (about 4 % for a half-width at an effective sample size of 600).
TEST_F(PosteriorCliTest, ANearLinearPosteriorIsTheFitsValueAndSd) {
  const nlohmann::json result = fit_with_posterior("--posterior 20000 --threads 2", 0);
  const nlohmann::json& posterior = result["posterior"];
  ASSERT_TRUE(posterior["converged"].get<bool>()) << posterior["message"];
  for (std::size_t i = 0; i < result["unknowns"].size(); ++i) {
    const nlohmann::json& fitted = result["unknowns"][i];
    const nlohmann::json& sampled = posterior["unknowns"][i];
    const double sd = fitted["sd"].get<double>();
    const double half_width = 0.5 * (sampled["p84"].get<double>() - sampled["p16"].get<double>());
    std::printf("[ measured ] %s: value %.4f sd %.4f, posterior median %.4f half-width %.4f\n",
                fitted["name"].get<std::string>().c_str(), fitted["value"].get<double>(), sd,
                sampled["median"].get<double>(), half_width);
    EXPECT_NEAR(sampled["median"].get<double>(), fitted["value"].get<double>(), 0.2 * sd);
    EXPECT_NEAR(half_width / sd, 1.0, 0.15);
    EXPECT_GE(sampled["ess"].get<double>(), 400);
    EXPECT_LE(sampled["split_rhat"].get<double>(), 1.01);
  }
  EXPECT_EQ(posterior["basins"][0]["share"].get<double>(), 1.0);
}

TEST_F(PosteriorCliTest, TheSamplesAreTheSameOnAnyNumberOfThreads) {
  const nlohmann::json one = fit_with_posterior("--posterior 2000 --threads 1", 0)["posterior"];
  const nlohmann::json two = fit_with_posterior("--posterior 2000 --threads 2", 0)["posterior"];
  EXPECT_EQ(one, two);
}

// `--posterior auto` runs until the chain has converged: it ends converged, within a fifth of
// the steps where it was first checked converged (the checks are 1.2 x apart), the same chain on
// one thread and on two; `fit.posterior: {samples: auto}` in the case does the same.
TEST_F(PosteriorCliTest, ARunUntilConvergedEndsConvergedTheSameOnAnyNumberOfThreads) {
  const nlohmann::json one = fit_with_posterior("--posterior auto --threads 1", 0)["posterior"];
  const nlohmann::json two = fit_with_posterior("--posterior auto --threads 2", 0)["posterior"];
  EXPECT_EQ(one, two);
  ASSERT_TRUE(one["converged"].get<bool>()) << one["message"];
  EXPECT_TRUE(one["until_converged"].get<bool>());
  const int steps = one["steps"].get<int>();
  std::printf("[ measured ] until converged: %d steps, %d samples, %ld simulations\n", steps,
              one["samples"].get<int>(), one["evaluations"].get<long>());
  // Far fewer than the near-linear test's 20000 samples need: the chain stops once it is enough.
  EXPECT_LT(one["samples"].get<int>(), 20000);
  for (const nlohmann::json& unknown : one["unknowns"]) {
    EXPECT_GE(unknown["ess"].get<double>(), 400);
    EXPECT_LE(unknown["split_rhat"].get<double>(), 1.01);
  }

  std::string text = read_file(near_linear_case());
  text += "  posterior: {samples: auto}\n";
  const fs::path in_case = dir_ / "auto.yaml";
  write_file(in_case, text);
  const fs::path json = dir_ / "auto.json";
  const CommandResult result = smacfit("fit " + in_case.string() + " --json " + json.string());
  ASSERT_EQ(result.exit_status, 0) << result.err;
  const nlohmann::json from_case = nlohmann::json::parse(read_file(json));
  EXPECT_EQ(from_case["posterior"], one);
  EXPECT_EQ(from_case["run"]["posterior"], "auto");
  EXPECT_NE(result.out.find("run until converged"), std::string::npos) << result.out;
}

TEST_F(PosteriorCliTest, AShortChainSaysItHasNotConvergedAndExitsThree) {
  const fs::path chain = dir_ / "chain.csv";
  const CommandResult result =
      smacfit("fit " + near_linear_case() + " --posterior 320 --chain " + chain.string());
  EXPECT_EQ(result.exit_status, 3) << result.err;
  EXPECT_NE(result.out.find("**not converged**"), std::string::npos) << result.out;
  EXPECT_NE(result.out.find("samples would meet the criteria"), std::string::npos);
  // The kept samples: a header and one row per walker and kept step (16 walkers x 20 steps).
  const std::string csv = read_file(chain);
  EXPECT_TRUE(csv.starts_with("step,walker,V1.speed,V1.heading,log_density\n")) << csv;
  EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), 1 + 16 * 20);
}

// 256 samples of 64 walkers keep 4 steps, in which some walker does not move (at this seed; at
// an acceptance of 0.6 a walker stays put over 4 steps one time in 40): its autocorrelation time
// cannot be estimated. That is a chain too short (exit 3, JSON null with the reason, the text
// says so), not a numerical failure (exit 4, nothing written).
TEST_F(PosteriorCliTest, ATauThatCannotBeEstimatedIsNotConvergedNotANumericalFailure) {
  const fs::path in_case = dir_ / "short.yaml";
  write_file(in_case, read_file(near_linear_case()) + "  posterior: {samples: 256, walkers: 64}\n");
  const fs::path json = dir_ / "fit.json";
  const CommandResult result = smacfit("fit " + in_case.string() + " --json " + json.string());
  EXPECT_EQ(result.exit_status, 3) << result.err;
  EXPECT_NE(result.out.find("not estimated: chain too short"), std::string::npos) << result.out;
  const nlohmann::json posterior = nlohmann::json::parse(read_file(json))["posterior"];
  EXPECT_FALSE(posterior["converged"].get<bool>());
  bool some_not_estimated = false;
  for (const nlohmann::json& unknown : posterior["unknowns"]) {
    if (!unknown["tau"].is_null()) continue;
    some_not_estimated = true;
    EXPECT_TRUE(unknown["ess"].is_null());
    EXPECT_NE(unknown["tau_not_estimated"].get<std::string>().find("chain too short"),
              std::string::npos);
  }
  EXPECT_TRUE(some_not_estimated) << posterior.dump(1);
  EXPECT_NE(posterior["message"].get<std::string>().find("not estimated"), std::string::npos);
}

TEST_F(PosteriorCliTest, AChainWithoutAPosteriorIsABadCommandLine) {
  const CommandResult result =
      smacfit("fit " + near_linear_case() + " --chain " + (dir_ / "chain.csv").string());
  EXPECT_EQ(result.exit_status, 2);
  EXPECT_NE(result.err.find("--chain: no posterior to write"), std::string::npos) << result.err;
  EXPECT_FALSE(fs::exists(dir_ / "chain.csv"));
}
