// An input is never an output, and a run is bounded: each test reproduces one way a command
// could once destroy the evidence with exit 0 (a result written over its own case file, two
// outputs in one file) or run without end, and checks the refusal (exit 2, nothing written) or
// the guard (exit 3, results that say why).
#include <gtest/gtest.h>
#include <sys/stat.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <functional>
#include <nlohmann/json.hpp>
#include <string>

#include "tests/support/cli_harness.h"

namespace {

using smacfit::testing::CliHarness;
using smacfit::testing::CommandResult;
using smacfit::testing::read_file;
using smacfit::testing::replaced;
using smacfit::testing::write_file;
namespace fs = std::filesystem;

class EvidenceCliTest : public CliHarness {
 protected:
  // A cheap fit: one car braking to rest, one rest item, its speed the one unknown.
  std::string write_braking_case(const std::string& extra_fit = "",
                                 const std::string& name = "case.yaml") const {
    std::string text = smacfit::testing::test_case_text("straight-braking.yaml");
    if (!extra_fit.empty()) {
      text = replaced(text, "  starts: 2\n", "  starts: 2\n" + extra_fit);
    }
    const fs::path path = dir_ / name;
    write_file(path, text);
    return path.string();
  }

  // The command must refuse (exit 2) before anything runs, leave `kept` as it was and write
  // none of `absent`.
  void expect_refused(const std::string& arguments, const std::string& kept,
                      const std::string& expected_message) const {
    const std::string before = read_file(kept);
    const CommandResult result = smacfit(arguments);
    EXPECT_EQ(result.exit_status, 2) << result.err;
    EXPECT_NE(result.err.find(expected_message), std::string::npos) << result.err;
    EXPECT_NE(result.err.find("nothing was run or written"), std::string::npos) << result.err;
    EXPECT_EQ(read_file(kept), before) << "the input was changed by: " << arguments;
    EXPECT_TRUE(result.out.empty()) << result.out;
  }
};

TEST_F(EvidenceCliTest, AFitResultIsNeverWrittenOverItsOwnCase) {
  const std::string path = write_braking_case();
  for (const char* option : {"--json", "--report", "--svg", "--html"}) {
    expect_refused("fit " + path + " " + option + " " + path, path,
                   std::string(option) + " " + path + ": is the CASE");
  }
}

TEST_F(EvidenceCliTest, TheCaseIsRecognisedThroughLinksAndOtherSpellingsOfItsPath) {
  const std::string path = write_braking_case();
  const fs::path symbolic = dir_ / "link.yaml";
  const fs::path hard = dir_ / "hard.yaml";
  fs::create_symlink(path, symbolic);
  fs::create_hard_link(path, hard);
  const std::string dotted = (dir_ / "." / "sub" / ".." / "case.yaml").string();
  fs::create_directories(dir_ / "sub");
  for (const std::string& output : {symbolic.string(), hard.string(), dotted}) {
    expect_refused("fit " + path + " --json " + output, path, "an input is never overwritten");
  }
  // The case named through the link, the result over the real file.
  expect_refused("fit " + symbolic.string() + " --report " + path, path, "is the CASE");
}

TEST_F(EvidenceCliTest, EveryCommandThatWritesRefusesToWriteOverItsInput) {
  const std::string path = write_braking_case();
  expect_refused("simulate " + path + " --trace " + path, path, "--trace");
  expect_refused("simulate " + path + " --outline " + path, path, "--outline");
  expect_refused("crash " + path + " --json " + path, path, "--json");
  // A saved result is the input of `report`.
  const std::string result_path = (dir_ / "result.json").string();
  ASSERT_EQ(smacfit("simulate " + path + " --json " + result_path).exit_status, 0);
  expect_refused("report " + result_path + " --html " + result_path, result_path, "is the RESULT");
}

TEST_F(EvidenceCliTest, TwoOutputsInOneFileAreRefusedBeforeTheRun) {
  const std::string path = write_braking_case();
  const std::string both = (dir_ / "both").string();
  const CommandResult result = smacfit("fit " + path + " --json " + both + " --html " + both);
  EXPECT_EQ(result.exit_status, 2);
  EXPECT_NE(result.err.find("--html " + both + ": is the same file as --json " + both),
            std::string::npos)
      << result.err;
  EXPECT_FALSE(fs::exists(both));
  // An existing file reached by two names is one file too.
  write_file(both, "kept");
  fs::create_symlink(both, dir_ / "other");
  EXPECT_EQ(smacfit("simulate " + path + " --json " + both + " --svg " + (dir_ / "other").string())
                .exit_status,
            2);
  EXPECT_EQ(read_file(both), "kept");
}

TEST_F(EvidenceCliTest, ACharacterDeviceMayTakeSeveralOutputs) {
  const std::string path = write_braking_case();
  const CommandResult result = smacfit("simulate " + path + " --json /dev/null --svg /dev/null");
  EXPECT_EQ(result.exit_status, 0) << result.err;
}

TEST_F(EvidenceCliTest, AnOutputNamedCloseToTheSystemsLimitIsWritten) {
  const std::string path = write_braking_case();
  const std::string name = std::string(240, 'r') + ".json";  // 245 bytes, under NAME_MAX (255)
  const CommandResult result = smacfit("simulate " + path + " --json " + (dir_ / name).string());
  EXPECT_EQ(result.exit_status, 0) << result.err;
  EXPECT_TRUE(fs::exists(dir_ / name));
}

// A fit that meets every input limit may still ask for hours of search: its guards stop it
// with the best point so far, as not converged, and the results say which guard did.
TEST_F(EvidenceCliTest, TheEvaluationLimitStopsAFitWithItsBestPointAndSaysWhy) {
  const std::string path = write_braking_case("  max_evaluations: 6\n");
  const std::string json = (dir_ / "fit.json").string();
  const CommandResult result = smacfit("fit " + path + " --json " + json);
  ASSERT_EQ(result.exit_status, 3) << result.err;
  EXPECT_NE(result.out.find("stopped before converging"), std::string::npos) << result.out;
  const nlohmann::json fit = nlohmann::json::parse(read_file(json));
  EXPECT_EQ(fit["status"], "not_converged");
  EXPECT_NE(fit["stopped_by"].get<std::string>().find("6 evaluations (fit.max_evaluations)"),
            std::string::npos);
  EXPECT_TRUE(fit["unknowns"][0]["sd"].is_null()) << "a stopped run has no error bar";
  EXPECT_EQ(fit["run"]["max_evaluations"], 6);
  // The limit's evaluations, plus the final evaluation of the best point; without the guard
  // this fit asks for about 80.
  EXPECT_LE(fit["run"]["evaluations"].get<long>(), 6 + 1);
}

TEST_F(EvidenceCliTest, TheWallClockLimitStopsAFitAndItsMonteCarlo) {
  const std::string path = write_braking_case("  max_wall_seconds: 0.001\n");
  const std::string json = (dir_ / "fit.json").string();
  const CommandResult result = smacfit("fit " + path + " --monte-carlo 20 --json " + json);
  ASSERT_EQ(result.exit_status, 3) << result.err;
  const nlohmann::json fit = nlohmann::json::parse(read_file(json));
  EXPECT_NE(fit["stopped_by"].get<std::string>().find("wall-clock time (fit.max_wall_seconds)"),
            std::string::npos);
  EXPECT_FALSE(fit.contains("monte_carlo")) << "a stopped fit has no Monte Carlo";
}

TEST_F(EvidenceCliTest, TheGuardsOfARunHaveRanges) {
  const std::string path = write_braking_case("  max_evaluations: 0\n  max_wall_seconds: -1\n");
  const CommandResult result = smacfit("check " + path);
  EXPECT_EQ(result.exit_status, 2);
  EXPECT_NE(result.err.find("fit.max_evaluations: must be between 1 and 10000000, got 0"),
            std::string::npos)
      << result.err;
  EXPECT_NE(result.err.find("fit.max_wall_seconds: must be > 0 s"), std::string::npos)
      << result.err;
}

// ---- The rules finish their job -------------------------------------------------------------

class RulesCliTest : public EvidenceCliTest {
 protected:
  // `check` on a bundled case edited from `from` to `to`: exit 2, `expected` in stderr.
  void expect_check_refuses(const std::string& bundled, const std::string& from,
                            const std::string& to, const std::string& expected) const {
    const std::string text = replaced(read_file(smacfit::testing::bundled_case(bundled)), from, to);
    const fs::path path = dir_ / "edited.yaml";
    write_file(path, text);
    const CommandResult result = smacfit("check " + path.string());
    EXPECT_EQ(result.exit_status, 2) << result.out;
    EXPECT_NE(result.err.find(expected), std::string::npos) << result.err;
  }
};

TEST_F(RulesCliTest, AFixedObjectHasNoSpeedToFitAndNoEvidenceOfMotion) {
  const std::string fit_the_wall =
      "  max_time: 5\nevidence:\n  crush:\n    - {vehicle: car, side: front, width: 1.8, "
      "depths: [0.4, 0.4, 0.4, 0.4, 0.4, 0.4]}\nfit:\n  unknowns:\n    - {name: car.speed, "
      "min: 5, max: 30}\n    - {name: wall.speed, min: 0, max: 30}\n";
  expect_check_refuses("barrier-35mph.yaml", "  max_time: 5\n", fit_the_wall,
                       "fit.unknowns wall.speed: wall is a fixed object, which never moves");
  const std::string rest_of_the_wall =
      "  max_time: 5\nevidence:\n  rest:\n    - {vehicle: wall, x: 3, y: 0, heading: 0}\n";
  expect_check_refuses("barrier-35mph.yaml", "  max_time: 5\n", rest_of_the_wall,
                       "evidence.rest[0].vehicle: 'wall' is a fixed object, which never moves");
}

TEST_F(RulesCliTest, AHitchOrARecorderFarOutsideItsBodyIsRefused) {
  expect_check_refuses("tractor-trailer-side-impact.yaml", "trailer_x: 6.0", "trailer_x: 900",
                       "hitch.trailer_x: must be at most the CG's distance to the front face plus "
                       "the trailer's length (21.6 m), got 900");
  expect_check_refuses(
      "tractor-trailer-side-impact.yaml", "hitch: {x: -2.7", "hitch: {x: -270",
      "trailer.hitch.x: must lie on the vehicle, at most 2 m behind its rear bumper");
  expect_check_refuses("edr-synthetic.yaml", "module: [0.3, 0.0]", "module: [90 km, 0.0]",
                       "evidence.edr[0].module: the module at (90000 m, 0 m) from the CG lies "
                       "outside V1's outline");
}

// Was: "simulation failed at every start point ()", an empty reason, where every start's
// residuals were not finite (a recorder 90 km from its car, then a sigma so small that the
// squared residual overflows). Both are now refused by the rules, where they are written, by
// `check` as by `fit` (`check` passed the sigma, and `fit` failed unlocated, exit 4); the reason
// a fit gives when every start fails is robustness_test's FitThatCannotSimulate.
TEST_F(RulesCliTest, AFitWhoseEveryStartFailsSaysWhy) {
  const std::string path = write_braking_case();
  write_file(path, replaced(read_file(path), "sigma: {position: 0.3, heading: 5}",
                            "sigma: {position: 1e-200, heading: 5}"));
  for (const std::string command : {"check", "fit"}) {
    const CommandResult result = smacfit(command + " " + path);
    EXPECT_EQ(result.exit_status, 2) << command << ": " << result.err;
    EXPECT_NE(result.err.find(path + ":"), std::string::npos) << result.err;
    EXPECT_NE(result.err.find(": evidence.rest[0].sigma.position: must be >= 1e-06 m, a millionth "
                              "of the SI unit: no measurement is finer, got 1e-200"),
              std::string::npos)
        << command << ": " << result.err;
  }
}

TEST_F(RulesCliTest, ATimeZeroKnownExactlyIsHeldNotReportedAsAnEmptyRange) {
  const std::string text =
      replaced(read_file(smacfit::testing::bundled_case("edr-synthetic.yaml")),
               "time_zero: {min: -20 ms, max: 20 ms}", "time_zero: {min: 5 ms, max: 5 ms}");
  const fs::path path = dir_ / "known.yaml";
  write_file(path, text);
  const CommandResult result = smacfit("check " + path.string());
  EXPECT_EQ(result.exit_status, 0) << result.err;
  EXPECT_EQ(result.err.find("empty range"), std::string::npos) << result.err;
}

TEST_F(RulesCliTest, APriorMeanOutOfRangeIsReportedOnceAsItself) {
  const std::string path = write_braking_case();
  std::string text = read_file(path);
  text = replaced(text, "{name: V1.speed, min: 0, max: 40}",
                  "{name: V1.speed, min: 0, max: 40, prior: {mean: 400, sd: 1}}");
  write_file(path, text);
  const CommandResult result = smacfit("check " + path);
  EXPECT_EQ(result.exit_status, 2);
  EXPECT_NE(result.err.find("prior.mean"), std::string::npos) << result.err;
  EXPECT_EQ(result.err.find("needs its mean"), std::string::npos) << result.err;
}

TEST_F(RulesCliTest, AStiffnessNoCaseCouldHoldIsNoAnswer) {
  const CommandResult result = smacfit(
      "stiffness --mass '3000 lb' --speed '100 mph' --crush '0.0001 in' --width '60 in' "
      "--no-damage-speed '5 mph'");
  EXPECT_EQ(result.exit_status, 2) << result.out;
  EXPECT_NE(result.err.find("beyond the"), std::string::npos) << result.err;
  EXPECT_TRUE(result.out.empty()) << result.out;
}

// ---- `report` reads a result file as hostile input ------------------------------------------

class HostileResultTest : public EvidenceCliTest {
 protected:
  // A saved simulate result of the braking case, edited by `edit`, and `report` run on it: it
  // must refuse within a second, with `expected` in its message and nothing written.
  void expect_refused_result(const std::function<void(nlohmann::json&)>& edit,
                             const std::string& expected) {
    const std::string path = write_braking_case();
    const std::string result_path = (dir_ / "result.json").string();
    ASSERT_EQ(smacfit("simulate " + path + " --json " + result_path).exit_status, 0);
    nlohmann::json result = nlohmann::json::parse(read_file(result_path));
    edit(result);
    write_file(result_path, result.dump());
    expect_refused_text(result_path, expected);
  }

  void expect_refused_text(const std::string& result_path, const std::string& expected) {
    const auto started = std::chrono::steady_clock::now();
    const CommandResult result =
        smacfit("report " + result_path + " --html " + (dir_ / "r.html").string() + " --svg " +
                (dir_ / "r.svg").string());
    const double seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
    EXPECT_EQ(result.exit_status, 2) << result.err;
    EXPECT_NE(result.err.find(expected), std::string::npos) << result.err;
    EXPECT_LT(seconds, 5.0) << "a hostile result must be refused at once (1 s on this machine)";
    EXPECT_FALSE(fs::exists(dir_ / "r.html"));
    EXPECT_FALSE(fs::exists(dir_ / "r.svg"));
  }
};

TEST_F(HostileResultTest, AbsurdHistoryTimesAreRefusedNotDrawnForEver) {
  expect_refused_result(
      [](nlohmann::json& r) {
        for (auto& t : r["history"]["t"]) t = 1e20;
      },
      "/history/t/0: 1e+20 is not a number any smacfit result holds");
  expect_refused_result(
      [](nlohmann::json& r) {
        for (auto& t : r["history"]["t"]) t = 1e10;
      },
      "/history/t/0: the history's times must be numbers in order within 0 .. 3600 s");
  expect_refused_result([](nlohmann::json& r) { r["history"]["t"][3] = -1.0; },
                        "/history/t/3: the history's times must be numbers in order");
}

TEST_F(HostileResultTest, AHistoryWhoseSeriesDoNotMatchItsTimesIsRefused) {
  expect_refused_result([](nlohmann::json& r) { r["history"]["vehicles"][0]["x"].erase(0); },
                        "/history/vehicles/0/x: ");
}

TEST_F(HostileResultTest, AHugeZoneOrAFarPositionIsRefused) {
  expect_refused_result(
      [](nlohmann::json& r) {
        r["scene"]["surface"]["zones"] = nlohmann::json::array(
            {{{"name", "huge"}, {"friction", 0.5}, {"polygon", {{0, 0}, {1e9, 0}, {0, 1e9}}}}});
      },
      "/scene/surface/zones/0/polygon/1: the point [1000000000.0,0] lies more than 1e+06 m");
  expect_refused_result([](nlohmann::json& r) { r["history"]["vehicles"][0]["x"][2] = 5e7; },
                        "/history/vehicles/0/x/2: 50000000.0 m lies more than 1e+06 m");
}

// Was: a width of 1e15 m drew a viewBox 1.4e15 m wide at data-px-per-unit="0", and a width of
// -1, a length of 0 and a length_unit of "12", null or [] were drawn too (exit 0). A body's
// outline is held to the case's rule (0.01 m to 1000 m, the CG within the length) and the length
// unit to the documented ones.
TEST_F(HostileResultTest, AnOutlineOrALengthUnitNoCaseCouldGiveIsRefused) {
  expect_refused_result([](nlohmann::json& r) { r["scene"]["vehicles"][0]["width"] = 1e15; },
                        "/scene/vehicles/0/width: must be between 0.01 m and 1000 m, got 1e+15 m");
  expect_refused_result([](nlohmann::json& r) { r["scene"]["vehicles"][0]["width"] = -1; },
                        "/scene/vehicles/0/width: must be > 0 m, got -1 m");
  expect_refused_result([](nlohmann::json& r) { r["scene"]["vehicles"][0]["length"] = 0; },
                        "/scene/vehicles/0/length: must be > 0 m, got 0 m");
  expect_refused_result([](nlohmann::json& r) { r["scene"]["vehicles"][0]["length"] = "4.5"; },
                        "/scene/vehicles/0/length: expected a length (m), got \"4.5\"");
  expect_refused_result([](nlohmann::json& r) { r["scene"]["vehicles"][0]["cg_to_front"] = 9; },
                        "/scene/vehicles/0/cg_to_front: must be > 0 m and < length");
  expect_refused_result(
      [](nlohmann::json& r) {
        r["scene"]["vehicles"][0]["trailer"] = {{"length", 2000}, {"width", 2}, {"cg_to_front", 1}};
      },
      "/scene/vehicles/0/trailer/length: must be between 0.01 m and 1000 m, got 2000 m");
  for (const nlohmann::json& unit : {nlohmann::json("12"), nlohmann::json(nullptr),
                                     nlohmann::json::array(), nlohmann::json("M")}) {
    SCOPED_TRACE(unit.dump());
    expect_refused_result([&unit](nlohmann::json& r) { r["scene"]["length_unit"] = unit; },
                          "/scene/length_unit: must be \"m\" or \"ft\", got " + unit.dump());
  }
}

TEST_F(HostileResultTest, DeepNestingAndLongListsAreRefused) {
  const std::string deep = (dir_ / "deep.json").string();
  write_file(deep, "{\"format\": \"smacfit-result/1\", \"x\": " + std::string(100000, '[') +
                       std::string(100000, ']') + "}");
  expect_refused_text(deep, "nested more than 64 levels deep");
  expect_refused_result(
      [](nlohmann::json& r) { r["scene"]["padding"] = std::vector<int>(100001, 0); },
      "/scene/padding: a list of 100001 entries, more than the 100000 a result may have");
}

// Found by fuzz_report: a number beyond a double threw out of the JSON parser (exit 1).
TEST_F(HostileResultTest, ANumberBeyondADoubleIsRefused) {
  const std::string path = (dir_ / "overflow.json").string();
  write_file(path,
             "{\"format\": \"smacfit-result/1\", \"command\": \"simulate\", \"x\": 1e+20772}");
  expect_refused_text(path, "number overflow");
}

TEST_F(HostileResultTest, AFifoIsRefusedWithoutWaitingForAWriter) {
  const std::string fifo = (dir_ / "result.json").string();
  ASSERT_EQ(mkfifo(fifo.c_str(), 0600), 0);
  expect_refused_text(fifo, "not a regular file");
}

}  // namespace
