// Hostile input never crashes, hangs or corrupts: each test reproduces one way a case file or a
// command line could once crash smacfit, run it out of time or memory, print inf or nan as a
// result, or leave output files half-written, and checks the located input error (exit 2), the
// numerical failure (exit 4) or the untouched outputs that replace it.
#include <fcntl.h>
#include <gtest/gtest.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <regex>
#include <string>
#include <thread>
#include <vector>

#include "tests/support/cli_harness.h"

extern char** environ;

namespace {

using smacfit::testing::CliHarness;
using smacfit::testing::CommandResult;
using smacfit::testing::read_file;
using smacfit::testing::replaced;
using smacfit::testing::write_file;
namespace fs = std::filesystem;

class RobustnessCliTest : public CliHarness {
 protected:
  // RICSAC 1 (two cars, crush and departure evidence, a fit section), edited per test.
  static std::string ricsac() {
    return read_file(smacfit::testing::bundled_case("ricsac-01.yaml"));
  }

  std::string write_case(const std::string& text, const std::string& name = "case.yaml") const {
    const fs::path path = dir_ / name;
    write_file(path, text);
    return path.string();
  }

  // Every line of stderr before the summary names file, line and column.
  static void expect_located(const std::string& err, const std::string& expected) {
    EXPECT_NE(err.find(expected), std::string::npos) << err;
    static const std::regex kLocated(R"(^[^:\n]+:[0-9]+:[0-9]+: .*)");
    std::istringstream lines(err);
    std::string line;
    while (std::getline(lines, line)) {
      if (line.starts_with("smacfit:") || line.empty()) continue;
      EXPECT_TRUE(std::regex_match(line, kLocated)) << "not located: " << line;
    }
  }

  // The files of the test directory other than the harness's own and `keep`.
  std::vector<std::string> stray_files(const std::vector<std::string>& keep = {}) const {
    std::vector<std::string> stray;
    for (const auto& entry : fs::recursive_directory_iterator(dir_)) {
      const std::string name = entry.path().filename().string();
      if (name == "stdout.txt" || name == "stderr.txt" || entry.is_directory()) continue;
      if (name.ends_with(".yaml")) continue;
      if (std::find(keep.begin(), keep.end(), name) != keep.end()) continue;
      stray.push_back(name);
    }
    return stray;
  }
};

std::string no_evidence(std::string text) {
  const std::size_t from = text.find("evidence:\n");
  const std::size_t to = text.find("fit:\n");
  return text.erase(from, to - from);
}

// ---- Crashes -------------------------------------------------------------------------------

// Was: a segfault in the covariance of a problem without residuals.
TEST_F(RobustnessCliTest, FitWithoutEvidenceIsALocatedInputError) {
  const std::string path = write_case(no_evidence(ricsac()));
  const CommandResult fit = smacfit("fit " + path + " --json " + (dir_ / "fit.json").string());
  EXPECT_EQ(fit.exit_status, 2) << fit.err;
  expect_located(fit.err, "evidence: nothing to fit against");
  EXPECT_FALSE(fs::exists(dir_ / "fit.json"));
  // The case has a fit section: check applies the fit's rules.
  const CommandResult check = smacfit("check " + path);
  EXPECT_EQ(check.exit_status, 2) << check.out;
  expect_located(check.err, "nothing to fit against");
}

// Was: minutes of deep interpenetration (or a runaway) per trial.
TEST_F(RobustnessCliTest, VehiclesStartingInsideEachOtherAreRefusedAtOnce) {
  const std::string path =
      write_case(replaced(ricsac(), "V2: {x: 3.89, y: 0.28", "V2: {x: 0.5, y: 0.0"));
  const auto started = std::chrono::steady_clock::now();
  const CommandResult fit = smacfit("fit " + path);
  EXPECT_LT(std::chrono::steady_clock::now() - started, std::chrono::seconds(10));
  EXPECT_EQ(fit.exit_status, 2);
  expect_located(fit.err, "start.V2: the centre of gravity of V2 is inside the outline of V1");
  EXPECT_EQ(smacfit("simulate " + path).exit_status, 2);
  EXPECT_EQ(smacfit("check " + path).exit_status, 2);
}

// Structures as stiff as the limits allow, overlapping at the start: every simulation runs away
// in its first step, whatever the speeds. Was: minutes of failing trials.
TEST_F(RobustnessCliTest, AFitWhoseEveryTrialFailsEndsAtOnceWithExitFour) {
  std::string text = replaced(ricsac(), "V2: {x: 3.89, y: 0.28", "V2: {x: 3.3, y: 0.28");
  text = replaced(text,
                  "      crash3:\n        front:", "      kv: 1e10\n      crash3:\n        front:");
  text = replaced(text,
                  "      crash3:\n        right:", "      kv: 1e10\n      crash3:\n        right:");
  for (int i = 0; i < 2; ++i) text = replaced(text, "restitution: normal", "restitution: elastic");
  const std::string path = write_case(text);
  const fs::path json = dir_ / "fit.json";
  const auto started = std::chrono::steady_clock::now();
  const CommandResult fit = smacfit("fit " + path + " --json " + json.string());
  EXPECT_LT(std::chrono::steady_clock::now() - started, std::chrono::seconds(20));
  EXPECT_EQ(fit.exit_status, 4) << fit.err;
  EXPECT_NE(fit.err.find("the simulation failed at every start point"), std::string::npos)
      << fit.err;
  EXPECT_FALSE(fs::exists(json));
  EXPECT_EQ(smacfit("simulate " + path).exit_status, 4);
}

// Was: `check` passed, `simulate` stopped at the first step with an unlocated message.
TEST_F(RobustnessCliTest, TouchingAtTheStartWithoutAStructureFailsCheck) {
  std::string text = replaced(ricsac(),
                              "    structure:\n      crash3:\n        right: {A: \"246 N/cm\", "
                              "B: \"46 N/cm^2\"}\n      restitution: normal\n",
                              "");
  text.erase(text.find("evidence:\n"));  // the crush of V2 and the fit need its structure
  const std::string path = write_case(text);
  const CommandResult check = smacfit("check " + path);
  EXPECT_EQ(check.exit_status, 2) << check.out;
  expect_located(check.err, "start.V2: V2 touches V1 at t = 0 but has no structure");
  EXPECT_EQ(smacfit("simulate " + path).exit_status, 2);
}

TEST_F(RobustnessCliTest, AnEmptyFileIsLocated) {
  const CommandResult r = smacfit("check " + write_case(""));
  EXPECT_EQ(r.exit_status, 2);
  expect_located(r.err, "case.yaml:1:1: the case is empty");
}

TEST_F(RobustnessCliTest, AFitUnknownWithAnEmptyRangeFailsCheck) {
  const std::string path = write_case(
      replaced(ricsac(), "{name: V1.speed, min: 0, max: 30}", "{name: V1.speed, min: 7, max: 7}"));
  const CommandResult check = smacfit("check " + path);
  EXPECT_EQ(check.exit_status, 2);
  expect_located(check.err, "fit.unknowns[0]: fit.unknowns V1.speed: empty range");
  EXPECT_EQ(smacfit("fit " + path).exit_status, 2);
}

// ---- Time and memory -----------------------------------------------------------------------

// Was: ~240 MB/s of history until bad_alloc.
TEST_F(RobustnessCliTest, MaxTimeIsLimited) {
  const std::string path =
      write_case(replaced(ricsac(), "  max_time: 1.0", "  max_time: 1e9"), "long.yaml");
  const CommandResult r = smacfit("simulate " + path);
  EXPECT_EQ(r.exit_status, 2);
  expect_located(r.err, "simulation.max_time: out of range");
}

// Was: a hang.
TEST_F(RobustnessCliTest, TimeStepsAndTheStepCountAreLimited) {
  const CommandResult tiny =
      smacfit("check " + write_case(replaced(ricsac(), "  max_time: 1.0",
                                             "  max_time: 1.0\n  dt: {collision: 1e-9}")));
  EXPECT_EQ(tiny.exit_status, 2);
  expect_located(tiny.err, "simulation.dt.collision: must be >= 1e-05 s and <= 0.1 s");
  const CommandResult many =
      smacfit("check " + write_case(replaced(ricsac(), "  max_time: 1.0",
                                             "  max_time: 500\n  dt: {collision: 1e-4}")));
  EXPECT_EQ(many.exit_status, 2);
  expect_located(many.err, "simulation.max_time: a run of 500 s at the smallest time step");
}

// A slide on ice to the largest max_time the steps allow: the history stays within its budget.
TEST_F(RobustnessCliTest, ALongRunRecordsABoundedHistory) {
  std::string text = replaced(ricsac(), "  max_time: 1.0", "  max_time: 900");
  text = replaced(text, "start:\n", "surface: {friction: 0}\nstart:\n");
  const fs::path json = dir_ / "long.json";
  const CommandResult r = smacfit("simulate " + write_case(text) + " --json " + json.string());
  ASSERT_EQ(r.exit_status, 0) << r.err;
  const nlohmann::json result = nlohmann::json::parse(read_file(json));
  const auto& t = result["history"]["t"];
  EXPECT_LE(t.size(), 20000u);
  EXPECT_GT(t.size(), 5000u);
  EXPECT_NEAR(t.back().get<double>(), 900.0, 1e-6);
  EXPECT_GT(result["history"]["interval"].get<double>(), 0.01);
}

// Was: silently capped at 1e9, then bad_alloc after 47 s.
TEST_F(RobustnessCliTest, FitStartsAndMonteCarloSamplesAreLimited) {
  const CommandResult starts =
      smacfit("fit " + write_case(replaced(ricsac(), "starts: 16", "starts: 1000000000000")));
  EXPECT_EQ(starts.exit_status, 2);
  expect_located(starts.err, "fit.starts: must be at most 1000");
  const CommandResult samples =
      smacfit("fit " + write_case(ricsac(), "ok.yaml") + " --monte-carlo 100000");
  EXPECT_EQ(samples.exit_status, 2);
  EXPECT_NE(samples.err.find("--monte-carlo 100000: must be 0 to 10000"), std::string::npos)
      << samples.err;
}

TEST_F(RobustnessCliTest, TooManyVehiclesAreRefused) {
  std::string text = "format: smacfit/1\nname: crowd\nvehicles:\n";
  std::string start = "start:\n";
  for (int i = 0; i < 21; ++i) {
    text += "  - {id: W" + std::to_string(i) + ", fixed: true, geometry: {length: 1, width: 1}}\n";
    start += "  W" + std::to_string(i) + ": {x: " + std::to_string(3 * i) + "}\n";
  }
  const CommandResult r = smacfit("check " + write_case(text + start));
  EXPECT_EQ(r.exit_status, 2);
  expect_located(r.err, "vehicles: at most 20 vehicles");
}

// Lists the engine or the fitter goes through at every step or evaluation are limited.
TEST_F(RobustnessCliTest, LongListsAreRefused) {
  std::string points;
  for (int i = 0; i <= 10000; ++i) points += (i ? ", [" : "[") + std::to_string(i) + ", 0]";
  const CommandResult marks =
      smacfit("check " +
              write_case(replaced(ricsac(), "evidence:\n",
                                  "evidence:\n  marks:\n    - {vehicle: V1, wheel: LF, points: [" +
                                      points + "]}\n")));
  EXPECT_EQ(marks.exit_status, 2);
  expect_located(marks.err, "evidence.marks[0].points: at most 10000 points, got 10001");
  std::string zones = "surface:\n  zones:\n";
  for (int i = 0; i <= 100; ++i) {
    zones +=
        "    - {friction: 0.5, polygon: [[0, 0], [1, 0], [1, " + std::to_string(i + 1) + "]]}\n";
  }
  const CommandResult many =
      smacfit("check " + write_case(replaced(ricsac(), "start:\n", zones + "start:\n"), "z.yaml"));
  EXPECT_EQ(many.exit_status, 2);
  expect_located(many.err, "surface.zones: at most 100 zones, got 101");
}

// ---- Values that would not stay finite --------------------------------------------------

// Was: `check` printed inf and exited 0.
TEST_F(RobustnessCliTest, AUnitConversionThatOverflowsIsAnInputError) {
  const std::string path =
      write_case(replaced(ricsac(), "      crash3:\n        front:",
                          "      kv: \"1e308 lb/in^2\"\n      crash3:\n        front:"));
  const CommandResult r = smacfit("check " + path);
  EXPECT_EQ(r.exit_status, 2);
  expect_located(r.err, "vehicles[0].structure.kv: '1e308 lb/in^2' is too large");
  EXPECT_EQ(r.out.find("inf"), std::string::npos);
}

// Was: `delta-V inf m/s`, `-nan %`, exit 0.
TEST_F(RobustnessCliTest, HugeValuesNeverReachTheCrashReport) {
  const std::vector<std::pair<std::string, std::string>> edits = {
      {"mass: 2096", "mass: 1e300"},
      {"{vehicle: V1, direction: 17, speed: 4.47", "{vehicle: V1, direction: 17, speed: 1e300"},
      {"depths: [0.10, 0.14", "depths: [1e300, 0.14"},
      {"width: 1.17", "width: 1e300"},
  };
  for (const auto& [from, to] : edits) {
    const fs::path json = dir_ / "crash.json";
    const CommandResult r =
        smacfit("crash " + write_case(replaced(ricsac(), from, to)) + " --json " + json.string());
    EXPECT_EQ(r.exit_status, 2) << to;
    expect_located(r.err, "out of range");
    EXPECT_EQ(r.out.find("inf"), std::string::npos) << to;
    EXPECT_EQ(r.out.find("nan"), std::string::npos) << to;
    EXPECT_FALSE(fs::exists(json));
  }
  const CommandResult stiffness = smacfit(
      "stiffness --mass 1e300 --speed \"29 mph\" --crush \"20 in\" --width \"60 in\" "
      "--no-damage-speed \"5 mph\"");
  EXPECT_EQ(stiffness.exit_status, 2);
  EXPECT_NE(stiffness.err.find("--mass: out of range"), std::string::npos) << stiffness.err;
}

// The range checks of the physical values name the limit.
TEST_F(RobustnessCliTest, PhysicalValuesHaveRanges) {
  const std::vector<std::pair<std::pair<std::string, std::string>, std::string>> edits = {
      {{"mass: 2096", "mass: 0.001"}, "vehicles[0].mass: must be between 1 kg and 1e+06 kg"},
      {{"yaw_inertia: 5054", "yaw_inertia: 1e12"}, "vehicles[0].yaw_inertia: out of range"},
      {{"length: 5.41", "length: 5000"}, "vehicles[0].geometry.length: must be between"},
      {{"B: \"23 N/cm^2\"", "B: 1e-9"}, "B: must be between 1 N/m^2"},
      {{"V1: {x: 0, y: 0, heading: 0, speed: 8.8}", "V1: {x: 0, y: 0, heading: 0, speed: 300}"},
       "start.V1.speed: out of range"},
      {{"depths: [0.10, 0.14", "depths: [12, 0.14"}, "depths[0]: must be <= 10 m"},
  };
  for (const auto& [edit, message] : edits) {
    const CommandResult r =
        smacfit("check " + write_case(replaced(ricsac(), edit.first, edit.second)));
    EXPECT_EQ(r.exit_status, 2) << edit.second;
    expect_located(r.err, message);
  }
}

// ---- Text the case reader must refuse --------------------------------------------------

// Was: `check` passed; `simulate --json` and `fit --json` died in the JSON writer (type_error
// 316, exit 1).
TEST_F(RobustnessCliTest, InvalidUtf8IsAnInputErrorAtReadTime) {
  const fs::path json = dir_ / "out.json";
  const std::vector<std::pair<std::string, std::string>> edits = {
      {"name: RICSAC 1", "name: \"RICSAC \xff\xfe 1\""},
      {"description: 1974 Ford Pinto", "description: 1974 Ford \xc3\x28 Pinto"},
  };
  for (const auto& [from, to] : edits) {
    const std::string path = write_case(replaced(ricsac(), from, to));
    const CommandResult check = smacfit("check " + path);
    EXPECT_EQ(check.exit_status, 2);
    expect_located(check.err, "not valid UTF-8");
    const CommandResult simulate = smacfit("simulate " + path + " --json " + json.string());
    EXPECT_EQ(simulate.exit_status, 2);
    EXPECT_FALSE(fs::exists(json));
    EXPECT_EQ(smacfit("fit " + path + " --json " + json.string()).exit_status, 2);
    EXPECT_FALSE(fs::exists(json));
  }
}

// "Never lose the evidence" 17: the closing line said "1001 problems" for a case with 1500 (the
// 1000 listed and the line counting the rest).
TEST_F(RobustnessCliTest, TheClosingLineCountsEveryProblem) {
  std::string text = ricsac();
  for (int i = 0; i < 1500; ++i) text += "k" + std::to_string(i) + ": 0\n";
  const std::string path = write_case(text);
  const CommandResult check = smacfit("check " + path);
  EXPECT_EQ(check.exit_status, 2);
  EXPECT_NE(check.err.find("and 500 more problems from here on, not listed"), std::string::npos);
  EXPECT_NE(check.err.find("smacfit: 1500 problems in " + path +
                           " (the first 1000 listed); nothing was written\n"),
            std::string::npos)
      << check.err.substr(check.err.rfind("smacfit:"));
  const CommandResult one = smacfit("check " + write_case(ricsac() + "k: 0\n", "one.yaml"));
  EXPECT_NE(one.err.find("smacfit: 1 problem in "), std::string::npos) << one.err;
  EXPECT_EQ(one.err.find("listed"), std::string::npos) << one.err;
}

// 17: a case file named with an ESC (the reader refuses control characters in a case's text,
// not in its name) had the name printed raw by `check`, `simulate`, `crash` and `fit`, into the
// terminal and the Markdown report.
TEST_F(RobustnessCliTest, AFileNameWithControlCharactersIsPrintedEscaped) {
  const std::string name = "a\x1b[31m\x1b]0;title\x07.yaml";
  const std::string shown = "a\\x1B[31m\\x1B]0;title\\x07.yaml";
  const std::string path = write_case(replaced(ricsac(), "starts: 16", "starts: 1"), name);
  const std::string quoted = "'" + path + "'";
  const auto expect_escaped = [&](const std::string& text, const std::string& where) {
    EXPECT_EQ(text.find('\x1b'), std::string::npos) << where;
    EXPECT_EQ(text.find('\x07'), std::string::npos) << where;
    EXPECT_NE(text.find(shown), std::string::npos) << where << ": " << text;
  };
  const CommandResult check = smacfit("check " + quoted);
  EXPECT_EQ(check.exit_status, 0) << check.err;
  expect_escaped(check.out, "check");
  expect_escaped(smacfit("simulate " + quoted).out, "simulate");
  expect_escaped(smacfit("crash " + quoted).out, "crash");
  const fs::path report = dir_ / "report.md";
  const CommandResult fit = smacfit("fit " + quoted + " --report " + report.string());
  EXPECT_EQ(fit.exit_status, 0) << fit.err;
  expect_escaped(fit.out, "fit");
  expect_escaped(read_file(report), "fit --report");
  EXPECT_EQ(fit.err.find('\x1b'), std::string::npos);

  const std::string bad = write_case(no_evidence(ricsac()), "b\x1b[1m.yaml");
  const CommandResult refused = smacfit("fit '" + bad + "'");
  EXPECT_EQ(refused.exit_status, 2);
  EXPECT_EQ(refused.err.find('\x1b'), std::string::npos) << refused.err;
  EXPECT_NE(refused.err.find("b\\x1B[1m.yaml:"), std::string::npos) << refused.err;
  // An output path from the command line, in the message that it cannot be written.
  const std::string output = (dir_ / "no\x1b[1m" / "out.json").string();
  const CommandResult unwritable = smacfit("simulate " + quoted + " --json '" + output + "'");
  EXPECT_EQ(unwritable.exit_status, 2);
  EXPECT_EQ(unwritable.err.find('\x1b'), std::string::npos) << unwritable.err;
  EXPECT_NE(unwritable.err.find("no\\x1B[1m/out.json: cannot"), std::string::npos)
      << unwritable.err;
  const CommandResult unreadable = smacfit("check '" + write_case("x: [\n", "c\x1b[1m.yaml") + "'");
  EXPECT_EQ(unreadable.exit_status, 2);
  EXPECT_EQ(unreadable.err.find('\x1b'), std::string::npos) << unreadable.err;
  EXPECT_NE(unreadable.err.find("problem in " + (dir_ / "c\\x1B[1m.yaml").string()),
            std::string::npos)
      << unreadable.err;
}

// Was: accepted as the number 2096.
TEST_F(RobustnessCliTest, YamlTagsAreRefused) {
  for (const std::string tag : {"!weird", "!!str", "!!float"}) {
    const CommandResult r =
        smacfit("check " + write_case(replaced(ricsac(), "mass: 2096", "mass: " + tag + " 2096")));
    EXPECT_EQ(r.exit_status, 2) << tag;
    expect_located(r.err, "vehicles[0].mass: YAML tag '" + tag + "' is not accepted");
  }
}

// Was: accepted.
TEST_F(RobustnessCliTest, TrailingCommasAreRefused) {
  const CommandResult list =
      smacfit("check " + write_case(replaced(ricsac(), "[0.10, 0.14, 0.18, 0.26, 0.31, 0.38]",
                                             "[0.10, 0.14, 0.18, 0.26, 0.31, 0.38, ]")));
  EXPECT_EQ(list.exit_status, 2);
  expect_located(list.err, "a comma before the closing ']'");
  const CommandResult map =
      smacfit("check " + write_case(replaced(ricsac(), "speed: 8.8}", "speed: 8.8,}"), "map.yaml"));
  EXPECT_EQ(map.exit_status, 2);
  expect_located(map.err, "a comma before the closing '}'");
  // JSON, as a JSON user would write it.
  const std::string json_case = R"({"format": "smacfit/1", "name": "json",
  "vehicles": [{"id": "W", "fixed": true, "geometry": {"length": 1, "width": 1},}],
  "start": {"W": {"x": 0}}})";
  const CommandResult json = smacfit("check " + write_case(json_case, "case.json.yaml"));
  EXPECT_EQ(json.exit_status, 2);
  expect_located(json.err, "case.json.yaml:2:");
  expect_located(json.err, "a comma before the closing '}'");
  // Commas and brackets in quoted text, comments and block text are text.
  std::string text =
      replaced(ricsac(), "name: RICSAC 1,", "name: \"RICSAC [1,] {a,}\" # [x,]\nx-n: 'RICSAC 1,");
  text = replaced(text, "about 20 mph each", "about 20 mph each [x,]'");
  text = replaced(text, "  Staged collision", "  [a, ] Staged collision");
  const CommandResult ok = smacfit("check " + write_case(text, "ok.yaml"));
  EXPECT_EQ(ok.exit_status, 0) << ok.err;
}

// A list reused through an alias could expand a small file into billions of values.
TEST_F(RobustnessCliTest, RepeatedCollectionsThroughAliasesAreRefused) {
  std::string text = replaced(ricsac(), "depths: [0.10, 0.14, 0.18, 0.26, 0.31, 0.38]",
                              "depths: &d [0.10, 0.14, 0.18, 0.26, 0.31, 0.38]");
  text = replaced(text, "depths: [0.01, 0.30, 0.27, 0.30, 0.23, 0.10]", "depths: *d");
  const CommandResult r = smacfit("check " + write_case(text));
  EXPECT_EQ(r.exit_status, 2);
  expect_located(r.err, "repeated through a YAML alias");
}

// ---- All-or-nothing outputs ---------------------------------------------------------------

// Was: out.json replaced, then exit 2 on the SVG.
TEST_F(RobustnessCliTest, AnUnwritableSecondOutputLeavesTheFirstUntouched) {
  const fs::path json = dir_ / "out.json";
  write_file(json, "old\n");
  const CommandResult r = smacfit("simulate " + write_case(ricsac()) + " --json " + json.string() +
                                  " --svg " + (dir_ / "nodir" / "x.svg").string());
  EXPECT_EQ(r.exit_status, 2);
  EXPECT_NE(r.err.find("x.svg: cannot create the file"), std::string::npos) << r.err;
  EXPECT_EQ(read_file(json), "old\n");
  EXPECT_EQ(r.out, "");
  EXPECT_EQ(stray_files({"out.json"}), std::vector<std::string>{});
}

// Was: exit 0 with a 0-byte file when the disk was full. /dev/full fails every write with
// ENOSPC, as a full file system does.
TEST_F(RobustnessCliTest, AFullDiskIsAnError) {
  if (!fs::exists("/dev/full")) GTEST_SKIP() << "no /dev/full on this system";
  const CommandResult r = smacfit("simulate " + write_case(ricsac()) + " --json /dev/full --svg " +
                                  (dir_ / "x.svg").string());
  EXPECT_EQ(r.exit_status, 2);
  EXPECT_NE(r.err.find("/dev/full: cannot write the file"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(dir_ / "x.svg"));
  EXPECT_EQ(stray_files(), std::vector<std::string>{});
}

// A file-size limit makes the writes of a regular file fail (EFBIG) as a full disk would: the
// destination keeps its old contents and no temporary file is left.
TEST_F(RobustnessCliTest, AFailedWriteReplacesNothing) {
  const fs::path json = dir_ / "out.json";
  write_file(json, "old\n");
  const std::string command = "trap '' XFSZ; ulimit -f 8; exec " +
                              smacfit::testing::smacfit_binary() + " simulate " +
                              write_case(ricsac()) + " --json " + json.string();
  const int status = smacfit::testing::run_command("bash -c \"" + command + "\" 2>" +
                                                   (dir_ / "stderr.txt").string() + " >/dev/null");
  EXPECT_EQ(status, 2) << read_file(dir_ / "stderr.txt");
  EXPECT_EQ(read_file(json), "old\n");
  EXPECT_EQ(stray_files({"out.json"}), std::vector<std::string>{});
}

// Was: an interrupted run left one file new, the others old, and a 0-byte x.svg.partial.
// Interrupted at many moments, a run writing four outputs leaves all of them complete or none,
// and never a temporary file.
TEST_F(RobustnessCliTest, AnInterruptLeavesNoPartialFiles) {
  std::string text = replaced(ricsac(), "  max_time: 1.0", "  max_time: 300");
  text = replaced(text, "start:\n", "surface: {friction: 0.01}\nstart:\n");
  const std::string slide = write_case(text, "slide.yaml");
  const std::string fit_case = write_case(ricsac(), "fit.yaml");
  const std::vector<std::string> outputs = {"a.json", "a.svg", "a.html", "a.out"};
  const auto run_and_signal = [&](const std::string& command, int signal_number,
                                  std::chrono::milliseconds delay) {
    for (const std::string& name : outputs) fs::remove(dir_ / name);
    std::vector<std::string> words = {smacfit::testing::smacfit_binary(), command,
                                      command == "fit" ? fit_case : slide};
    for (const std::string& name : outputs) {
      const std::string option = name.ends_with(".json")   ? "--json"
                                 : name.ends_with(".svg")  ? "--svg"
                                 : name.ends_with(".html") ? "--html"
                                 : command == "fit"        ? "--report"
                                                           : "--trace";
      words.push_back(option);
      words.push_back((dir_ / name).string());
    }
    std::vector<char*> argv;
    for (std::string& w : words) argv.push_back(w.data());
    argv.push_back(nullptr);
    posix_spawn_file_actions_t files;
    posix_spawn_file_actions_init(&files);
    posix_spawn_file_actions_addopen(&files, 1, "/dev/null", O_WRONLY, 0);
    posix_spawn_file_actions_addopen(&files, 2, "/dev/null", O_WRONLY, 0);
    posix_spawnattr_t attributes;
    posix_spawnattr_init(&attributes);
    sigset_t defaults;
    sigemptyset(&defaults);
    sigaddset(&defaults, SIGINT);
    sigaddset(&defaults, SIGTERM);
    posix_spawnattr_setsigdefault(&attributes, &defaults);
    posix_spawnattr_setflags(&attributes, POSIX_SPAWN_SETSIGDEF);
    pid_t child = 0;
    ASSERT_EQ(posix_spawn(&child, argv[0], &files, &attributes, argv.data(), environ), 0);
    posix_spawn_file_actions_destroy(&files);
    posix_spawnattr_destroy(&attributes);
    std::this_thread::sleep_for(delay);
    kill(child, signal_number);
    int status = 0;
    waitpid(child, &status, 0);
    std::size_t present = 0;
    for (const std::string& name : outputs) present += fs::exists(dir_ / name) ? 1 : 0;
    EXPECT_TRUE(present == 0 || present == outputs.size())
        << command << " after " << delay.count() << " ms: " << present << " of the outputs";
    if (present == outputs.size()) {
      EXPECT_TRUE(nlohmann::json::accept(read_file(dir_ / "a.json")));
      EXPECT_NE(read_file(dir_ / "a.html").find("</html>"), std::string::npos);
    }
    EXPECT_EQ(stray_files(outputs), std::vector<std::string>{})
        << command << " after " << delay.count() << " ms";
  };
  for (const int delay : {50, 150, 300, 450, 600, 800, 1000, 1300, 1700}) {
    run_and_signal("simulate", delay % 100 == 0 ? SIGTERM : SIGINT,
                   std::chrono::milliseconds(delay));
  }
  for (const int delay : {300, 1500, 3000}) {
    run_and_signal("fit", delay == 1500 ? SIGINT : SIGTERM, std::chrono::milliseconds(delay));
  }
}

}  // namespace
