// The `smacfit` command as a user runs it: exit statuses, output files, determinism.
#include <gtest/gtest.h>

#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include "tests/support/cli_harness.h"

namespace {

using smacfit::testing::CliHarness;
using smacfit::testing::CommandResult;
using smacfit::testing::read_file;
using smacfit::testing::write_file;
namespace fs = std::filesystem;

class CliTest : public CliHarness {
 protected:
  static std::string bundled(const std::string& name) {
    return smacfit::testing::bundled_case(name);
  }
};

const char* kBadCase = R"(format: smacfit/1
name: bad vehicle
vehicles:
  - id: V1
    mass: -5
    yaw_inertia: 2500
    geometry: {length: 4.6, width: 1.8, cg_to_front: 2.1, wheelbase: 2.7,
               cg_to_front_axle: 1.2, track: 1.5}
start:
  V1: {speed: 20}
)";

TEST_F(CliTest, HelpListsCommandsAndOptions) {
  const CommandResult top = smacfit("--help");
  EXPECT_EQ(top.exit_status, 0);
  EXPECT_NE(top.out.find("simulate"), std::string::npos);
  EXPECT_NE(top.out.find("check"), std::string::npos);
  const CommandResult sub = smacfit("simulate --help");
  EXPECT_EQ(sub.exit_status, 0);
  EXPECT_NE(sub.out.find("--json"), std::string::npos);
  EXPECT_NE(sub.out.find("--trace"), std::string::npos);
}

TEST_F(CliTest, UnknownOptionIsBadInput) {
  const CommandResult r =
      smacfit("simulate --no-such-option " + bundled("spin-out-gravel-shoulder.yaml"));
  EXPECT_EQ(r.exit_status, 2);
}

// Was: "A subcommand is required" for a misspelt command.
TEST_F(CliTest, AnUnknownCommandIsNamedWithTheClosestOne) {
  const CommandResult misspelt = smacfit("fitt x");
  EXPECT_EQ(misspelt.exit_status, 2);
  EXPECT_NE(misspelt.err.find("unknown command 'fitt' (did you mean 'fit'?); the commands are "
                              "check, simulate, fit"),
            std::string::npos)
      << misspelt.err;
  const CommandResult unlike = smacfit("zzzz");
  EXPECT_EQ(unlike.exit_status, 2);
  EXPECT_EQ(unlike.err.find("did you mean"), std::string::npos) << unlike.err;
}

// fit and batch take --seed, as the manifest (seed=) and Python (seed=) do.
TEST_F(CliTest, FitAndBatchTakeASeed) {
  const std::string text = smacfit::testing::test_case_text("straight-braking.yaml");
  fs::create_directories(dir_ / "cases");
  write_file(dir_ / "cases" / "braking.yaml", text);
  const fs::path json = dir_ / "fit.json";
  ASSERT_EQ(smacfit("fit " + (dir_ / "cases" / "braking.yaml").string() + " --seed 7 --json " +
                    json.string())
                .exit_status,
            0);
  EXPECT_EQ(nlohmann::json::parse(read_file(json))["run"]["random_seed"], 7);
  ASSERT_EQ(
      smacfit("batch " + (dir_ / "cases").string() + " --seed 9 --out " + (dir_ / "out").string())
          .exit_status,
      0);
  EXPECT_EQ(nlohmann::json::parse(read_file(dir_ / "out" / "braking.json"))["run"]["random_seed"],
            9);
}

// Was: the barrier case's delta-V table printed "PDOF -0.00" (a computed -0.0): a figure that
// shows as zero has no sign in the printed summary.
TEST_F(CliTest, SimulateSummaryPrintsNoNegativeZero) {
  const CommandResult r = smacfit("simulate " + bundled("barrier-35mph.yaml"));
  ASSERT_EQ(r.exit_status, 0) << r.err;
  EXPECT_NE(r.out.find("PDOF (deg)"), std::string::npos) << r.out;
  EXPECT_EQ(r.out.find("-0.00"), std::string::npos) << r.out;
}

// ---- The options' values ------------------------------------------------------------------

class OptionValueTest : public CliTest {
 protected:
  // `command` (its --json, when it writes one, in the test's directory) refused before it runs.
  void expect_refused(const std::string& command, const std::string& expected) {
    SCOPED_TRACE(command);
    const fs::path json = dir_ / "out.json";
    const std::string line = replaced_all(command, "JSON", json.string());
    const CommandResult r = smacfit(line);
    EXPECT_EQ(r.exit_status, 2) << r.err;
    EXPECT_NE(r.err.find("smacfit: " + expected + "\n"), std::string::npos) << r.err;
    EXPECT_EQ(r.err.find("not in range"), std::string::npos) << r.err;
    EXPECT_TRUE(r.out.empty()) << r.out;
    EXPECT_FALSE(fs::exists(json));
    EXPECT_FALSE(fs::exists(dir_ / "out"));
  }

  static std::string replaced_all(std::string text, const std::string& from,
                                  const std::string& to) {
    for (std::size_t at = text.find(from); at != std::string::npos;
         at = text.find(from, at + to.size())) {
      text.replace(at, from.size(), to);
    }
    return text;
  }

  std::string braking() const {
    const fs::path path = dir_ / "braking.yaml";
    if (!fs::exists(path)) {
      write_file(path, smacfit::testing::test_case_text("straight-braking.yaml"));
    }
    return path.string();
  }

  std::string batch() const { return "batch " + braking() + " --out " + (dir_ / "out").string(); }
};

// Was: `--optimizer ''`, `--restitution ''` and `--timeout ''` were taken as no option at all,
// exit 0. No option takes an empty value.
TEST_F(OptionValueTest, AnEmptyValueIsRefusedNamingTheOption) {
  const std::string fit = "fit " + braking() + " --json JSON";
  const std::string crash = "crash " + bundled("ricsac-01.yaml") + " --json JSON";
  const std::string stiffness = "stiffness --speed 13 --crush 0.5 --width 1.5 --json JSON";
  for (const auto& [command, option] : std::vector<std::pair<std::string, std::string>>{
           {fit + " --optimizer ''", "--optimizer"},
           {fit + " --threads ''", "--threads"},
           {fit + " --monte-carlo ''", "--monte-carlo"},
           {fit + " --posterior ''", "--posterior"},
           {fit + " --seed ''", "--seed"},
           {fit + " --units ''", "--units"},
           {crash + " --restitution ''", "--restitution"},
           {crash + " --units ''", "--units"},
           {"check " + braking() + " --json JSON --units ''", "--units"},
           {"simulate " + braking() + " --json JSON --units ''", "--units"},
           {batch() + " --timeout ''", "--timeout"},
           {batch() + " --optimizer ''", "--optimizer"},
           {batch() + " --jobs ''", "--jobs"},
           {batch() + " --seed ''", "--seed"},
           {batch() + " --manifest ''", "--manifest"},
           {"batch '' --out " + (dir_ / "out").string(), "INPUT"},
           {stiffness + " --no-damage-speed 2.2 --mass ''", "--mass"},
           {stiffness + " --mass 1500 --no-damage-speed ''", "--no-damage-speed"},
           {stiffness + " --mass 1500 --no-damage-speed 2.2 --units ''", "--units"},
           {"check '' --json JSON", "CASE"},
           {"report '' --svg JSON", "RESULT"},
       }) {
    expect_refused(command, option + ": an empty value");
  }
}

// Was: `--threads 0` said "Value 0 not in range 0.000000 to 17976931348623157...000000" (309
// digits), a range the option does not have, without "smacfit: ". Every numeric option says
// its own range (cases/case-format.md, "Limits").
TEST_F(OptionValueTest, ANumberOutOfItsRangeIsToldWithTheRange) {
  const std::string fit = "fit " + braking() + " --json JSON";
  const std::string crash = "crash " + bundled("ricsac-01.yaml") + " --json JSON";
  for (const auto& [command, expected] : std::vector<std::pair<std::string, std::string>>{
           {fit + " --threads 0", "--threads 0: must be 1 to 256"},
           {fit + " --threads 257", "--threads 257: must be 1 to 256"},
           {fit + " --threads 0x10", "--threads 0x10: not a whole number; must be 1 to 256"},
           {fit + " --threads 2.5", "--threads 2.5: not a whole number; must be 1 to 256"},
           {fit + " --monte-carlo -1", "--monte-carlo -1: must be 0 to 10000"},
           {fit + " --monte-carlo 100000", "--monte-carlo 100000: must be 0 to 10000"},
           {fit + " --posterior -3",
            "--posterior -3: must be auto or a whole number from 0 to "
            "1000000"},
           {fit + " --units metric", "--units metric: must be si or us"},
           {batch() + " --jobs 0", "--jobs 0: must be 1 to 256"},
           {batch() + " --threads 0", "--threads 0: must be 1 to 256"},
           {batch() + " --monte-carlo -1", "--monte-carlo -1: must be 0 to 10000"},
           {batch() + " --timeout -1",
            "--timeout -1: must be 0.001 to 604800 s (a week), or 0 for none"},
           {batch() + " --timeout abc",
            "--timeout abc: not a finite number; must be 0.001 to 604800 s (a week), or 0 for "
            "none"},
           {crash + " --restitution 1", "--restitution 1: must be >= 0 and < 1"},
           {crash + " --restitution nan",
            "--restitution nan: not a finite number; must be >= 0 "
            "and < 1"},
       }) {
    expect_refused(command, expected);
  }
}

// Was: `--seed -1`, `--seed 18446744073709551616` and `--seed 99999999999999999999999` ran with
// seed 18446744073709551615, `--seed 0x10` with 16. `--seed` takes what fit.random_seed takes:
// a whole number from 0 to 2^63 - 1 (fit/fit_spec.h seed_from_text), and so does a manifest's
// seed=.
TEST_F(OptionValueTest, ASeedIsWhatFitRandomSeedTakes) {
  const std::string fit = "fit " + braking() + " --json JSON";
  for (const std::string seed : {"-1", "18446744073709551616", "99999999999999999999999", "0x10",
                                 "+5", "1e3", "9223372036854775808"}) {
    const std::string expected =
        "--seed " + seed + ": must be a whole number from 0 to 9223372036854775807";
    expect_refused(fit + " --seed " + seed, expected + ", as fit.random_seed");
    expect_refused(batch() + " --seed " + seed, expected + ", as fit.random_seed");
  }
  const fs::path json = dir_ / "fit.json";
  ASSERT_EQ(smacfit("fit " + braking() + " --seed 9223372036854775807 --json " + json.string())
                .exit_status,
            0);
  EXPECT_EQ(nlohmann::json::parse(read_file(json))["run"]["random_seed"].get<std::uint64_t>(),
            9223372036854775807u);
  // The case and the manifest draw the line at the same place.
  const std::string text = read_file(braking());
  ASSERT_NE(text.find("fit:\n"), std::string::npos);
  const fs::path big = dir_ / "big-seed.yaml";
  write_file(big, replaced_all(text, "fit:\n", "fit:\n  random_seed: 9223372036854775808\n"));
  EXPECT_EQ(smacfit("check " + big.string()).exit_status, 2);
  const fs::path manifest = dir_ / "manifest.txt";
  write_file(manifest, braking() + " seed=9223372036854775808\n");
  const CommandResult listed =
      smacfit("batch --manifest " + manifest.string() + " --out " + (dir_ / "out").string());
  EXPECT_EQ(listed.exit_status, 2);
  EXPECT_NE(listed.err.find("seed: must be a whole number from 0 to 9223372036854775807"),
            std::string::npos)
      << listed.err;
}

TEST_F(CliTest, SimulateWritesTheSpecResultObject) {
  const fs::path json_path = dir_ / "result.json";
  const CommandResult r = smacfit("simulate " + bundled("spin-out-gravel-shoulder.yaml") +
                                  " --json " + json_path.string());
  ASSERT_EQ(r.exit_status, 0) << r.err;
  EXPECT_NE(r.out.find("V1"), std::string::npos);
  const nlohmann::json result = nlohmann::json::parse(read_file(json_path));
  EXPECT_EQ(result["format"], "smacfit-result/1");
  EXPECT_EQ(result["command"], "simulate");
  ASSERT_EQ(result["vehicles"].size(), 1u);
  const auto& vehicle = result["vehicles"][0];
  EXPECT_EQ(vehicle["id"], "V1");
  EXPECT_TRUE(vehicle["at_rest"].get<bool>());
  for (const char* key : {"x", "y", "heading", "time"}) {
    EXPECT_TRUE(vehicle["rest"][key].is_number()) << key;
  }
  EXPECT_GT(vehicle["path_length"].get<double>(), 0.0);
}

TEST_F(CliTest, IdenticalOutputsAcrossRuns) {
  const std::string case_path = bundled("spin-out-gravel-shoulder.yaml");
  std::string json[2];
  std::string trace[2];
  for (int run = 0; run < 2; ++run) {
    const fs::path json_path = dir_ / ("run" + std::to_string(run) + ".json");
    const fs::path trace_path = dir_ / ("run" + std::to_string(run) + ".csv");
    const CommandResult r = smacfit("simulate " + case_path + " --json " + json_path.string() +
                                    " --trace " + trace_path.string());
    ASSERT_EQ(r.exit_status, 0) << r.err;
    json[run] = read_file(json_path);
    trace[run] = read_file(trace_path);
  }
  EXPECT_FALSE(json[0].empty());
  EXPECT_EQ(json[0], json[1]);
  EXPECT_GT(trace[0].size(), 1000u);
  EXPECT_EQ(trace[0], trace[1]);
}

TEST_F(CliTest, TraceHasOneRowPerStepWithHeader) {
  const fs::path trace_path = dir_ / "trace.csv";
  const CommandResult r = smacfit("simulate " + bundled("spin-out-gravel-shoulder.yaml") +
                                  " --trace " + trace_path.string());
  ASSERT_EQ(r.exit_status, 0) << r.err;
  std::istringstream lines(read_file(trace_path));
  std::string header;
  std::getline(lines, header);
  EXPECT_EQ(header.rfind("t_s,phase,contact,V1.X_m,V1.Y_m,V1.heading_deg", 0), 0u) << header;
  EXPECT_NE(header.find("V1.RR.slip_deg"), std::string::npos);
  std::string first;
  std::getline(lines, first);
  EXPECT_EQ(first.rfind("0,trajectory,0,", 0), 0u) << first;
}

TEST_F(CliTest, BadCaseExitsTwoAndWritesNothing) {
  const fs::path case_path = dir_ / "bad.yaml";
  write_file(case_path, kBadCase);
  const fs::path json_path = dir_ / "existing.json";
  write_file(json_path, "keep");
  const fs::path trace_path = dir_ / "trace.csv";
  const CommandResult r = smacfit("simulate " + case_path.string() + " --json " +
                                  json_path.string() + " --trace " + trace_path.string());
  EXPECT_EQ(r.exit_status, 2);
  // file:line:col: field: problem
  EXPECT_NE(r.err.find(case_path.string() + ":5:"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("vehicles[0].mass"), std::string::npos) << r.err;
  EXPECT_EQ(read_file(json_path), "keep");
  EXPECT_FALSE(fs::exists(trace_path));
  EXPECT_TRUE(r.out.empty()) << r.out;
}

TEST_F(CliTest, CheckReportsProblemsOrWhatWasRead) {
  const CommandResult good = smacfit("check " + bundled("spin-out-gravel-shoulder.yaml"));
  EXPECT_EQ(good.exit_status, 0) << good.err;
  EXPECT_NE(good.out.find("no problems found"), std::string::npos);
  EXPECT_NE(good.out.find("kg"), std::string::npos);

  const fs::path case_path = dir_ / "bad.yaml";
  write_file(case_path, kBadCase);
  const CommandResult bad = smacfit("check " + case_path.string());
  EXPECT_EQ(bad.exit_status, 2);
  EXPECT_NE(bad.err.find("vehicles[0].mass"), std::string::npos) << bad.err;
}

// `check --json`: the case as read, SI with angles in degrees, with what would stop `crash`
// (a case without crush evidence), located; the text is still printed. Bad input writes
// nothing, and an input is never written over.
TEST_F(CliTest, CheckWritesTheCaseAsReadAsJsonAndNothingOnBadInput) {
  const std::string case_path = bundled("spin-out-gravel-shoulder.yaml");
  const fs::path json_path = dir_ / "check.json";
  const CommandResult good = smacfit("check " + case_path + " --json " + json_path.string());
  ASSERT_EQ(good.exit_status, 0) << good.err;
  EXPECT_NE(good.out.find("no problems found"), std::string::npos);
  const nlohmann::json j = nlohmann::json::parse(read_file(json_path));
  EXPECT_EQ(j["format"], "smacfit-result/1");
  EXPECT_EQ(j["command"], "check");
  EXPECT_EQ(j["summary"], good.out.substr(0, j["summary"].get<std::string>().size()));
  ASSERT_FALSE(j["vehicles"].empty());
  const nlohmann::json& v = j["vehicles"][0];
  EXPECT_GT(v["mass"].get<double>(), 0.0);
  EXPECT_TRUE(v["start"]["heading"].is_number());
  EXPECT_TRUE(v["geometry"]["wheelbase"].is_number());
  EXPECT_EQ(j["run"]["input_sha256"].get<std::string>().size(), 64u);
  ASSERT_FALSE(j["would_not_run"]["crash"].empty());
  const nlohmann::json& problem = j["would_not_run"]["crash"][0];
  EXPECT_EQ(problem["field"], "evidence.crush");
  EXPECT_GT(problem["line"].get<int>(), 0);
  EXPECT_EQ(problem["file"], case_path);

  const fs::path bad_path = dir_ / "bad.yaml";
  write_file(bad_path, kBadCase);
  const fs::path bad_json = dir_ / "bad.json";
  const CommandResult bad = smacfit("check " + bad_path.string() + " --json " + bad_json.string());
  EXPECT_EQ(bad.exit_status, 2);
  EXPECT_NE(bad.err.find(bad_path.string() + ":5:"), std::string::npos) << bad.err;
  EXPECT_FALSE(fs::exists(bad_json));
  EXPECT_TRUE(bad.out.empty()) << bad.out;

  const std::string before = read_file(bad_path);
  const CommandResult over = smacfit("check " + bad_path.string() + " --json " + bad_path.string());
  EXPECT_EQ(over.exit_status, 2);
  EXPECT_NE(over.err.find("an input is never overwritten"), std::string::npos) << over.err;
  EXPECT_EQ(read_file(bad_path), before);
}

// Crush summaries: a profile only across a damaged width of at least 1 cm, every station no
// deeper than the side's deepest residual crush. In RICSAC 3 (cases/ricsac-03.yaml) the
// Torino's bumper corner leaves residual crush at a single vector of its right side: that
// side has its max and residual_max but no profile, in the JSON and in the printed table.
TEST_F(CliTest, CrushSummaryListsAProfileOnlyAcrossADamagedWidth) {
  const fs::path json_path = dir_ / "result.json";
  const CommandResult r =
      smacfit("simulate " + bundled("ricsac-03.yaml") + " --json " + json_path.string());
  ASSERT_EQ(r.exit_status, 0) << r.err;
  const nlohmann::json result = nlohmann::json::parse(read_file(json_path));
  int without_profile = 0;
  for (const auto& vehicle : result["vehicles"]) {
    for (const auto& [side, crush] : vehicle["crush"].items()) {
      const std::string name = vehicle["id"].get<std::string>() + " " + side;
      const double residual = crush["residual_max"].get<double>();
      if (!crush.contains("profile")) {
        if (residual > 0.005) {
          ++without_profile;
          // The printed row: the side, its crush, and no C1..C6.
          std::istringstream lines(r.out);
          std::string line;
          bool printed = false;
          while (std::getline(lines, line)) {
            if (line.rfind(vehicle["id"].get<std::string>(), 0) != 0 ||
                line.find(" " + side + " ") == std::string::npos) {
              continue;
            }
            printed = true;
            EXPECT_NE(line.find("none (damaged width below 0.01 m)"), std::string::npos) << line;
          }
          EXPECT_TRUE(printed) << name << "\n" << r.out;
        }
        continue;
      }
      const auto& profile = crush["profile"];
      EXPECT_GE(profile["width"].get<double>(), 0.01) << name;
      ASSERT_EQ(profile["depths"].size(), 6u) << name;
      for (const auto& depth : profile["depths"]) {
        EXPECT_LE(depth.get<double>(), residual + 1e-9) << name;
      }
    }
  }
  EXPECT_EQ(without_profile, 1) << r.out;
}

// `separation` in simulate's results is the primary separation; the end of the run's last
// contact is `last_contact`, the same fields, printed in a table of its own only when a later
// collision ends after the primary one. RICSAC 1 as bundled has one contact (the two agree);
// with V1 at 11.5 m/s the cars separate after about 0.11 s and touch again from about 0.97 s
// to the end of the run.
TEST_F(CliTest, SimulateSeparationIsPrimaryAndTheLastContactHasItsOwnName) {
  const std::string text = read_file(bundled("ricsac-01.yaml"));
  const std::string from = "V1: {x: 0, y: 0, heading: 0, speed: 8.8}";
  ASSERT_NE(text.find(from), std::string::npos);
  {
    SCOPED_TRACE("one collision");
    const fs::path json_path = dir_ / "one.json";
    const CommandResult r =
        smacfit("simulate " + bundled("ricsac-01.yaml") + " --json " + json_path.string());
    ASSERT_EQ(r.exit_status, 0) << r.err;
    const nlohmann::json result = nlohmann::json::parse(read_file(json_path));
    ASSERT_EQ(result["contacts"].size(), 1u);
    for (const auto& vehicle : result["vehicles"]) {
      EXPECT_EQ(vehicle["last_contact"], vehicle["separation"]) << vehicle.dump();
      EXPECT_DOUBLE_EQ(vehicle["separation"]["time"].get<double>(),
                       result["contacts"][0]["end"].get<double>());
    }
    EXPECT_NE(r.out.find("primary separation: time (s)"), std::string::npos) << r.out;
    EXPECT_EQ(r.out.find("last contact"), std::string::npos) << r.out;
  }
  {
    SCOPED_TRACE("a later contact in the run-out");
    std::string faster = text;
    faster.replace(faster.find(from), from.size(), "V1: {x: 0, y: 0, heading: 0, speed: 11.5}");
    const fs::path case_path = dir_ / "faster.yaml";
    write_file(case_path, faster);
    const fs::path json_path = dir_ / "two.json";
    const CommandResult r =
        smacfit("simulate " + case_path.string() + " --json " + json_path.string());
    ASSERT_EQ(r.exit_status, 0) << r.err;
    const nlohmann::json result = nlohmann::json::parse(read_file(json_path));
    ASSERT_EQ(result["contacts"].size(), 2u);
    const double primary_end = result["contacts"][0]["end"].get<double>();
    const double last_end = result["contacts"][1]["end"].get<double>();
    for (const auto& vehicle : result["vehicles"]) {
      const auto& separation = vehicle["separation"];
      const auto& last = vehicle["last_contact"];
      EXPECT_DOUBLE_EQ(separation["time"].get<double>(), primary_end);
      EXPECT_DOUBLE_EQ(last["time"].get<double>(), last_end);
      for (const char* key : {"time", "speed", "direction", "yaw_rate", "x", "y", "heading"}) {
        EXPECT_TRUE(separation[key].is_number() && last[key].is_number()) << key;
      }
    }
    EXPECT_NE(r.out.find("last contact (a later collision): time (s)"), std::string::npos) << r.out;
  }
}

// Every output costs only what it needs (the history and the report data only for --json,
// --svg and --html, the trace's rows only for --trace), and asking for one output changes no
// other: on every bundled case, what `simulate` prints is the same byte for byte whatever
// files it is asked for, and each file is the same asked for alone or with all the others.
TEST_F(CliTest, SimulateOutputsAreTheSameAloneOrTogether) {
  for (const auto& entry : fs::directory_iterator(fs::path(SMACFIT_SOURCE_DIR) / "cases")) {
    if (entry.path().extension() != ".yaml") continue;
    const std::string case_path = entry.path().string();
    SCOPED_TRACE(case_path);
    const CommandResult plain = smacfit("simulate " + case_path);
    ASSERT_EQ(plain.exit_status, 0) << plain.err;
    const fs::path all = dir_ / "all";
    const fs::path alone = dir_ / "alone";
    fs::create_directories(all);
    fs::create_directories(alone);
    const CommandResult together =
        smacfit("simulate " + case_path + " --json " + (all / "r.json").string() + " --trace " +
                (all / "t.csv").string() + " --outline " + (all / "o.json").string() + " --svg " +
                (all / "s.svg").string() + " --html " + (all / "h.html").string());
    ASSERT_EQ(together.exit_status, 0) << together.err;
    EXPECT_EQ(together.out, plain.out);
    for (const auto& [option, file] :
         {std::pair{"--json", "r.json"}, std::pair{"--trace", "t.csv"},
          std::pair{"--outline", "o.json"}, std::pair{"--svg", "s.svg"},
          std::pair{"--html", "h.html"}}) {
      SCOPED_TRACE(option);
      const CommandResult one =
          smacfit("simulate " + case_path + " " + option + " " + (alone / file).string());
      ASSERT_EQ(one.exit_status, 0) << one.err;
      EXPECT_EQ(one.out, plain.out);
      const std::string text = read_file(alone / file);
      EXPECT_FALSE(text.empty());
      EXPECT_EQ(text, read_file(all / file));
    }
    fs::remove_all(all);
    fs::remove_all(alone);
  }
}

// `fit` needs the report data (the best fit re-run with its history) only for --json, --svg
// and --html: without them the printed report is the same (but for the wall time).
TEST_F(CliTest, FitReportIsTheSameWithoutTheResultFiles) {
  const fs::path case_path = dir_ / "braking.yaml";
  write_file(case_path, smacfit::testing::test_case_text("straight-braking.yaml"));
  const auto without_wall_time = [](const std::string& report) {
    std::istringstream lines(report);
    std::string line;
    std::string kept;
    while (std::getline(lines, line)) {
      if (line.find("wall_seconds") == std::string::npos) kept += line + "\n";
    }
    return kept;
  };
  const CommandResult plain = smacfit("fit " + case_path.string());
  ASSERT_EQ(plain.exit_status, 0) << plain.err;
  const fs::path json_path = dir_ / "fit.json";
  const CommandResult with_json =
      smacfit("fit " + case_path.string() + " --json " + json_path.string());
  ASSERT_EQ(with_json.exit_status, 0) << with_json.err;
  EXPECT_EQ(without_wall_time(with_json.out), without_wall_time(plain.out));
  EXPECT_NE(plain.out.find("wall_seconds"), std::string::npos);
  const nlohmann::json result = nlohmann::json::parse(read_file(json_path));
  for (const char* key : {"scene", "history", "outlines"}) EXPECT_TRUE(result.contains(key)) << key;
}

TEST_F(CliTest, MissingCaseFileIsBadInput) {
  const CommandResult r = smacfit("simulate " + (dir_ / "nope.yaml").string());
  EXPECT_EQ(r.exit_status, 2);
  EXPECT_NE(r.err.find("nope.yaml"), std::string::npos);
}

}  // namespace
