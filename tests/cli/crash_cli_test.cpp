// `smacfit crash` and `smacfit stiffness` as a user runs them: the RICSAC cases, the JSON
// contract, determinism, the trajectory analysis through the command, the input errors (exit 2,
// field named, nothing written) and the stiffness round trip of design note G6.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>

#include "tests/support/cli_harness.h"

namespace {

namespace fs = std::filesystem;

using smacfit::testing::CliHarness;
using smacfit::testing::CommandResult;
using smacfit::testing::read_file;
using smacfit::testing::replaced;
using smacfit::testing::write_file;

class CrashCliTest : public CliHarness {
 protected:
  static std::string bundled(const std::string& name) {
    return smacfit::testing::bundled_case(name);
  }

  static std::string ricsac1_text() { return read_file(bundled("ricsac-01.yaml")); }

  // Runs `crash` on a modified case and expects exit 2 naming `field`, nothing written.
  void expect_bad_input(const std::string& case_text, const std::string& field,
                        bool with_line = true) {
    const fs::path case_path = dir_ / "bad.yaml";
    write_file(case_path, case_text);
    const fs::path json_path = dir_ / "out.json";
    const CommandResult r =
        smacfit("crash " + case_path.string() + " --json " + json_path.string());
    EXPECT_EQ(r.exit_status, 2) << r.err;
    EXPECT_NE(r.err.find(field + ":"), std::string::npos) << r.err;
    EXPECT_NE(r.err.find(case_path.string() + (with_line ? ":" : "")), std::string::npos) << r.err;
    if (with_line) {
      // file:line:column: field: ...
      const std::string prefix = case_path.string() + ":";
      const std::size_t at = r.err.find(prefix);
      ASSERT_NE(at, std::string::npos);
      EXPECT_TRUE(std::isdigit(static_cast<unsigned char>(r.err[at + prefix.size()]))) << r.err;
    }
    EXPECT_FALSE(fs::exists(json_path));
    EXPECT_TRUE(r.out.empty()) << r.out;
  }
};

bool finite_number(const nlohmann::json& value) {
  return value.is_number() && std::isfinite(value.get<double>());
}

// ---- The RICSAC cases ------------------------------------------------------------------------

TEST_F(CrashCliTest, RicsacCasesGiveTheSpecFieldsFinite) {
  struct Expected {
    const char* file;
    const char* method;
  };
  for (const Expected& e :
       {Expected{"ricsac-01.yaml", "momentum"}, Expected{"ricsac-03.yaml", "damage"},
        Expected{"ricsac-08.yaml", "momentum"}}) {
    SCOPED_TRACE(e.file);
    const fs::path json_path = dir_ / "result.json";
    const CommandResult r = smacfit("crash " + bundled(e.file) + " --json " + json_path.string());
    ASSERT_EQ(r.exit_status, 0) << r.err;
    for (const char* section :
         {"INPUTS", "DAMAGE ANALYSIS", "DAMAGE SOLUTION", "SEPARATION VELOCITIES", "IMPACT SPEEDS",
          "CONSISTENCY CHECKS", "NOTES AND ASSUMPTIONS"}) {
      EXPECT_NE(r.out.find(section), std::string::npos) << section;
    }
    const nlohmann::json result = nlohmann::json::parse(read_file(json_path));
    EXPECT_EQ(result["format"], "smacfit-result/1");
    EXPECT_EQ(result["command"], "crash");
    EXPECT_EQ(result["method"], e.method);
    ASSERT_EQ(result["vehicles"].size(), 2u);
    for (const auto& vehicle : result["vehicles"]) {
      EXPECT_TRUE(vehicle["id"].is_string());
      for (const char* key : {"crush_energy", "delta_v", "pdof", "impact_speed", "crush_force",
                              "gamma", "delta_v_damage", "pdof_damage"}) {
        EXPECT_TRUE(finite_number(vehicle[key])) << key << " " << vehicle[key];
      }
      EXPECT_GT(vehicle["crush_energy"].get<double>(), 0.0);
      EXPECT_GT(vehicle["delta_v"].get<double>(), 0.0);
      EXPECT_LE(std::abs(vehicle["pdof"].get<double>()), 180.0);  // degrees
      EXPECT_EQ(vehicle["separation"]["source"], "departure");
    }
    ASSERT_EQ(result["damage"].size(), 2u);
    for (const auto& item : result["damage"]) {
      for (const char* key : {"crush_energy", "crush_force", "moment_arm", "gamma", "pdof"}) {
        EXPECT_TRUE(finite_number(item[key])) << key;
      }
    }
    EXPECT_TRUE(result["checks"].is_array());
    EXPECT_TRUE(result["notes"].is_array());
  }
}

TEST_F(CrashCliTest, TenDegreeRuleGivesDamagePlusSeparationForRicsac3) {
  const fs::path json_path = dir_ / "result.json";
  const CommandResult r =
      smacfit("crash " + bundled("ricsac-03.yaml") + " --json " + json_path.string());
  ASSERT_EQ(r.exit_status, 0) << r.err;
  EXPECT_NE(r.out.find("10 deg rule"), std::string::npos) << r.out;
  const nlohmann::json result = nlohmann::json::parse(read_file(json_path));
  EXPECT_TRUE(result["momentum"]["singular"].get<bool>());
  for (const auto& vehicle : result["vehicles"]) {
    EXPECT_EQ(vehicle["impact_speed_method"], "separation_minus_damage_delta_v");
    EXPECT_TRUE(vehicle["delta_v_momentum"].is_null());
  }
}

// A figure that rounds to zero has no sign: V1's lateral delta-V in RICSAC 3's damage solution
// is a small negative number, which the table printed "-0.00".
TEST_F(CrashCliTest, AFigureThatRoundsToZeroHasNoSign) {
  const CommandResult r = smacfit("crash " + bundled("ricsac-03.yaml"));
  ASSERT_EQ(r.exit_status, 0) << r.err;
  EXPECT_NE(r.out.find("dVy(m/s)"), std::string::npos) << r.out;
  EXPECT_EQ(r.out.find("-0.00"), std::string::npos) << r.out;
}

TEST_F(CrashCliTest, IdenticalOutputsAcrossRuns) {
  for (const char* file : {"ricsac-01.yaml", "ricsac-03.yaml", "ricsac-08.yaml"}) {
    SCOPED_TRACE(file);
    std::string json[2];
    std::string out[2];
    for (int run = 0; run < 2; ++run) {
      const fs::path json_path = dir_ / ("run" + std::to_string(run) + ".json");
      const CommandResult r = smacfit("crash " + bundled(file) + " --json " + json_path.string());
      ASSERT_EQ(r.exit_status, 0) << r.err;
      json[run] = read_file(json_path);
      out[run] = r.out;
    }
    EXPECT_GT(json[0].size(), 1000u);
    EXPECT_EQ(json[0], json[1]);
    EXPECT_EQ(out[0], out[1]);
  }
}

TEST_F(CrashCliTest, WithoutDepartureSpeedsTheDamageGivesDeltaVOnly) {
  std::string text = ricsac1_text();
  text = replaced(text, "direction: 17, speed: 4.47, yaw_rate: 90", "direction: 17");
  text = replaced(text, "direction: 67, speed: 5.57, yaw_rate: 0", "direction: 67");
  const fs::path case_path = dir_ / "damage-only.yaml";
  write_file(case_path, text);
  const fs::path json_path = dir_ / "result.json";
  const CommandResult r = smacfit("crash " + case_path.string() + " --json " + json_path.string());
  ASSERT_EQ(r.exit_status, 0) << r.err;
  const nlohmann::json result = nlohmann::json::parse(read_file(json_path));
  EXPECT_EQ(result["method"], "damage");
  for (const auto& vehicle : result["vehicles"]) {
    EXPECT_TRUE(vehicle["impact_speed"].is_null());
    EXPECT_TRUE(finite_number(vehicle["delta_v"]));
    EXPECT_EQ(vehicle["separation"]["source"], "none");
  }
  EXPECT_NE(r.out.find("impact speeds unknown"), std::string::npos) << r.out;
}

TEST_F(CrashCliTest, RestEvidenceGoesThroughTheTrajectoryAnalysis) {
  // RICSAC 1 with braked run-outs to chosen rest positions and no departure speeds.
  std::string text = ricsac1_text();
  const std::size_t departure = text.find("  departure:");
  ASSERT_NE(departure, std::string::npos);
  text = text.substr(0, departure) +
         "  rest:\n"
         "    - {vehicle: V1, x: 9.0, y: 4.0, heading: 60}\n"
         "    - {vehicle: V2, x: 9.0, y: 9.0, heading: 150}\n";
  // Both cars braked at half the available friction (a free-rolling car would roll on).
  const std::string restitution = "      restitution: normal\n";
  const std::string braked = restitution + "    controls: {brake: {all: [[0, 0.5]]}}\n";
  for (std::size_t at = text.find(restitution); at != std::string::npos;
       at = text.find(restitution, at + braked.size())) {
    text.replace(at, restitution.size(), braked);
  }
  const fs::path case_path = dir_ / "rest.yaml";
  write_file(case_path, text);
  const fs::path json_path = dir_ / "result.json";
  const CommandResult r = smacfit("crash " + case_path.string() + " --json " + json_path.string());
  ASSERT_EQ(r.exit_status, 0) << r.err;
  const nlohmann::json result = nlohmann::json::parse(read_file(json_path));
  EXPECT_EQ(result["method"], "momentum");
  for (const auto& vehicle : result["vehicles"]) {
    const auto& separation = vehicle["separation"];
    EXPECT_EQ(separation["source"], "trajectory");
    const auto& trajectory = separation["trajectory"];
    EXPECT_TRUE(trajectory["converged"].get<bool>());
    EXPECT_LE(trajectory["miss"]["position"].get<double>(),
              trajectory["miss"]["position_tolerance"].get<double>());
    EXPECT_LE(std::abs(trajectory["miss"]["heading"].get<double>()),
              trajectory["miss"]["heading_tolerance"].get<double>());
    EXPECT_GT(trajectory["iterations"].get<int>() + trajectory["starts"].get<int>(), 0);
    EXPECT_TRUE(finite_number(vehicle["impact_speed"]));
  }
  EXPECT_NE(r.out.find("trajectory analysis of evidence.rest[0]"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("converged"), std::string::npos);
}

TEST_F(CrashCliTest, OneVehicleIsABarrierImpact) {
  const std::string text = R"(format: smacfit/1
name: barrier test
vehicles:
  - id: V1
    mass: 1500
    yaw_inertia: 2500
    geometry: {length: 4.6, width: 1.8, cg_to_front: 2.1, wheelbase: 2.7,
               cg_to_front_axle: 1.2, track: 1.5}
    structure:
      crash3:
        front: {A: "300 lb/in", B: "100 lb/in^2"}
start:
  V1: {speed: 10}
evidence:
  crush:
    - {vehicle: V1, side: front, width: 1.5, offset: 0, depths: [0.3, 0.3, 0.3, 0.3]}
  departure:
    - {vehicle: V1, direction: 180, speed: 1.0}
)";
  const fs::path case_path = dir_ / "barrier.yaml";
  write_file(case_path, text);
  const fs::path json_path = dir_ / "result.json";
  const CommandResult r = smacfit("crash " + case_path.string() + " --json " + json_path.string());
  ASSERT_EQ(r.exit_status, 0) << r.err;
  const nlohmann::json result = nlohmann::json::parse(read_file(json_path));
  EXPECT_TRUE(result["barrier"].get<bool>());
  EXPECT_EQ(result["method"], "damage");
  ASSERT_EQ(result["vehicles"].size(), 1u);
  const auto& vehicle = result["vehicles"][0];
  // Uniform crush, central impact: dV = sqrt(2 E / m); impact velocity = V_sep - dV, so with a
  // rebound of 1 m/s the impact speed is dV - 1.
  const double delta_v = vehicle["delta_v"].get<double>();
  EXPECT_NEAR(delta_v, std::sqrt(2.0 * vehicle["crush_energy"].get<double>() / 1500.0), 1e-9);
  EXPECT_NEAR(vehicle["impact_speed"].get<double>(), delta_v - 1.0, 1e-9);
  EXPECT_NE(r.out.find("barrier"), std::string::npos);
}

// ---- Bad input: exit 2, the field named, nothing written -------------------------------------

TEST_F(CrashCliTest, MissingStiffnessForADamagedSideIsBadInput) {
  const std::string text = replaced(ricsac1_text(), "right: {A: \"246 N/cm\", B: \"46 N/cm^2\"}",
                                    "left: {A: \"246 N/cm\", B: \"46 N/cm^2\"}");
  expect_bad_input(text, "evidence.crush[1]");
}

TEST_F(CrashCliTest, StiffnessZoneCountMismatchIsBadInput) {
  const std::string text =
      replaced(ricsac1_text(), "pdof: 30}", "pdof: 30,\n       stiffness: [{A: 1000, B: 2000}]}");
  expect_bad_input(text, "evidence.crush[1].stiffness");
}

TEST_F(CrashCliTest, PdofBeyondNinetyDegreesOfTheSideIsBadInput) {
  const std::string text = replaced(ricsac1_text(), "pdof: -30}", "pdof: 120}");
  expect_bad_input(text, "evidence.crush[0].pdof");
  const CommandResult r = smacfit("crash " + (dir_ / "bad.yaml").string());
  EXPECT_NE(r.err.find("90 deg"), std::string::npos) << r.err;
}

TEST_F(CrashCliTest, NoCrushEvidenceIsBadInput) {
  std::string text = ricsac1_text();
  const std::size_t crush = text.find("  crush:");
  const std::size_t departure = text.find("  departure:");
  ASSERT_NE(crush, std::string::npos);
  ASSERT_NE(departure, std::string::npos);
  text.erase(crush, departure - crush);
  expect_bad_input(text, "evidence.crush");
}

TEST_F(CrashCliTest, UnreadableCaseIsBadInput) {
  const std::string text = replaced(ricsac1_text(), "mass: 2096", "mass: -5");
  expect_bad_input(text, "vehicles[0].mass");
}

TEST_F(CrashCliTest, HelpListsTheCommands) {
  const CommandResult top = smacfit("--help");
  EXPECT_EQ(top.exit_status, 0);
  EXPECT_NE(top.out.find("crash"), std::string::npos);
  EXPECT_NE(top.out.find("stiffness"), std::string::npos);
  const CommandResult stiffness = smacfit("stiffness --help");
  EXPECT_EQ(stiffness.exit_status, 0);
  EXPECT_NE(stiffness.out.find("--no-damage-speed"), std::string::npos);
  EXPECT_NE(stiffness.out.find("5 mph"), std::string::npos);
}

// Was: "restitution e = -0.00" for `--restitution -0`. A figure that shows as zero has no sign in
// the text report and the HTML page; the JSON keeps the number.
TEST_F(CrashCliTest, ANegativeZeroIsPrintedWithoutItsSign) {
  const fs::path html_path = dir_ / "crash.html";
  const CommandResult r = smacfit("crash " + bundled("ricsac-01.yaml") +
                                  " --restitution -0 --html " + html_path.string());
  ASSERT_EQ(r.exit_status, 0) << r.err;
  EXPECT_NE(r.out.find("restitution e = 0.00 "), std::string::npos) << r.out;
  EXPECT_EQ(r.out.find("-0.00"), std::string::npos) << r.out;
  EXPECT_EQ(read_file(html_path).find("restitution e = -0"), std::string::npos);
}

// ---- smacfit stiffness -----------------------------------------------------------------------

TEST_F(CrashCliTest, StiffnessRoundTripOfDesignNoteG6) {
  const fs::path json_path = dir_ / "stiffness.json";
  const CommandResult r = smacfit(
      "stiffness --mass \"3000 lb\" --speed \"29 mph\" --crush \"20 in\" --width \"60 in\" "
      "--no-damage-speed \"5 mph\" --json " +
      json_path.string());
  ASSERT_EQ(r.exit_status, 0) << r.err;
  EXPECT_NE(r.out.find("lb/in"), std::string::npos);
  const nlohmann::json result = nlohmann::json::parse(read_file(json_path));
  EXPECT_EQ(result["command"], "stiffness");
  const auto& ip = result["inch_pound"];
  // G6 works in SMAC units, m = W / 386.4 in/s^2; we use the standard pound-force (g = 9.80665
  // m/s^2 = 386.0886 in/s^2), so A, B, G and Kv (all proportional to m) come out larger by
  // 386.4 / 386.0886 (0.08 %), d0 and d1 (proportional to sqrt(m)) by its square root.
  const double smac_g = 386.0886 / 386.4;
  EXPECT_NEAR(ip["A_lb_per_in"].get<double>() * smac_g, 240.50, 0.01);
  EXPECT_NEAR(ip["B_lb_per_in2"].get<double>() * smac_g, 57.719, 0.001);
  EXPECT_NEAR(ip["G_lb"].get<double>() * smac_g, 501.04, 0.01);
  EXPECT_NEAR(ip["d0_sqrt_lb"].get<double>() * std::sqrt(smac_g), 31.656, 0.001);
  EXPECT_NEAR(ip["d1_sqrt_lb_per_in"].get<double>() * std::sqrt(smac_g), 7.5973, 0.0001);
  EXPECT_NEAR(ip["kv_lb_per_in2"].get<double>() * smac_g, 84.27, 0.01);
  EXPECT_NEAR(ip["b1_mph_per_in"].get<double>(), 1.2, 1e-12);
  // The raw values are within 0.1 % of the design note's.
  EXPECT_NEAR(ip["A_lb_per_in"].get<double>(), 240.50, 0.001 * 240.50);
  EXPECT_NEAR(ip["B_lb_per_in2"].get<double>(), 57.719, 0.001 * 57.719);
  EXPECT_NEAR(ip["G_lb"].get<double>(), 501.04, 0.001 * 501.04);
  // Round trip: the barrier-equivalent speed of the test crush is the test speed, 29 mph.
  EXPECT_NEAR(result["check"]["barrier_equivalent_speed_at_test_crush"].get<double>(),
              29.0 * 0.44704, 1e-9);
  // G = A^2 / (2B) (D1).
  EXPECT_NEAR(result["G"].get<double>(),
              std::pow(result["A"].get<double>(), 2) / (2.0 * result["B"].get<double>()), 1e-6);
}

TEST_F(CrashCliTest, StiffnessAcceptsPlainSiNumbers) {
  const fs::path json_path = dir_ / "stiffness.json";
  const CommandResult r = smacfit(
      "stiffness --mass 1360.77711 --speed 12.96416 --crush 0.508 --width 1.524 "
      "--no-damage-speed 2.2352 --json " +
      json_path.string());
  ASSERT_EQ(r.exit_status, 0) << r.err;
  const nlohmann::json result = nlohmann::json::parse(read_file(json_path));
  EXPECT_NEAR(result["b1"].get<double>(), 21.12, 1e-9);
}

TEST_F(CrashCliTest, StiffnessNeedsANoDamageSpeed) {
  const fs::path json_path = dir_ / "stiffness.json";
  const CommandResult r = smacfit(
      "stiffness --mass \"3000 lb\" --speed \"29 mph\" --crush \"20 in\" --width \"60 in\" "
      "--json " +
      json_path.string());
  EXPECT_EQ(r.exit_status, 2);
  EXPECT_NE((r.err + r.out).find("--no-damage-speed"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(json_path));
}

TEST_F(CrashCliTest, StiffnessRejectsAWrongUnitNamingTheOption) {
  const fs::path json_path = dir_ / "stiffness.json";
  const CommandResult r = smacfit(
      "stiffness --mass \"3000 lb\" --speed \"29 in\" --crush \"20 in\" --width \"60 in\" "
      "--no-damage-speed \"5 mph\" --json " +
      json_path.string());
  EXPECT_EQ(r.exit_status, 2);
  EXPECT_NE(r.err.find("--speed"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(json_path));
  const CommandResult slow = smacfit(
      "stiffness --mass \"3000 lb\" --speed \"4 mph\" --crush \"20 in\" --width \"60 in\" "
      "--no-damage-speed \"5 mph\" --json " +
      json_path.string());
  EXPECT_EQ(slow.exit_status, 2);
  EXPECT_NE(slow.err.find("no-damage speed"), std::string::npos) << slow.err;
  EXPECT_FALSE(fs::exists(json_path));
}

// Was: a test mass of 1e-320 kg gave "test mass 0.0 lb", A = 3e-319 N/m, B = 3e-318 N/m^2, exit
// 0. The inputs and what they give are held to a case's rules (1 kg to 10^6 kg; B and Kv at
// least 1 N/m^2), each problem naming the option, exit 2, nothing written.
TEST_F(CrashCliTest, StiffnessHoldsItsInputsAndResultsToACasesLimits) {
  const fs::path json_path = dir_ / "stiffness.json";
  const auto run = [&](const std::string& options) {
    return smacfit("stiffness " + options + " --json " + json_path.string());
  };
  const CommandResult tiny =
      run("--mass 1e-320 --speed \"29 mph\" --crush \"20 in\" --width \"60 in\" "
          "--no-damage-speed \"5 mph\"");
  EXPECT_EQ(tiny.exit_status, 2);
  EXPECT_NE(
      tiny.err.find("smacfit: --mass: must be between 1 kg and 1e+06 kg, got 9.99989e-321 kg"),
      std::string::npos)
      << tiny.err;
  EXPECT_TRUE(tiny.out.empty()) << tiny.out;
  EXPECT_FALSE(fs::exists(json_path));
  const CommandResult wide =
      run("--mass \"3000 lb\" --speed \"29 mph\" --crush \"20 in\" --width 200 "
          "--no-damage-speed \"5 mph\"");
  EXPECT_EQ(wide.exit_status, 2);
  EXPECT_NE(wide.err.find("--width: must be between 0.01 m and 100 m, got 200 m"),
            std::string::npos)
      << wide.err;
  // 0.1 mm/s above b0 over half a metre: B = 1000 kg (2e-4 /s)^2 / 1 m = 4e-5 N/m^2.
  const CommandResult soft =
      run("--mass 1000 --speed 2.2353 --crush 0.5 --width 1 --no-damage-speed 2.2352");
  EXPECT_EQ(soft.exit_status, 2);
  EXPECT_NE(soft.err.find("the test's B: must be between 1 N/m^2 and 1e+10 N/m^2"),
            std::string::npos)
      << soft.err;
  EXPECT_NE(soft.err.find("--no-damage-speed"), std::string::npos) << soft.err;
  // B = 1e6 kg (31.6 /s)^2 / 1 m, about 1e9 N/m^2, and Kv = B (V / (V - b0))^2, about 1e11.
  const CommandResult stiff =
      run("--mass 1e6 --speed 3.16 --crush 0.01 --width 1 --no-damage-speed 2.844");
  EXPECT_EQ(stiff.exit_status, 2);
  EXPECT_NE(stiff.err.find("the test's Kv at the test crush: must be between 1 N/m^2 and"),
            std::string::npos)
      << stiff.err;
  EXPECT_FALSE(fs::exists(json_path));
  EXPECT_EQ(run("--mass 1 --speed \"29 mph\" --crush \"20 in\" --width \"60 in\" "
                "--no-damage-speed \"5 mph\"")
                .exit_status,
            0);
}

// Was: V1 of 1 kg and 1 cm gave "V1 impact speed 7185.95 m/s (16074.5 mph)", exit 0, with
// warnings only. An impact speed or delta-V beyond the case format's 150 m/s is no result: exit
// 4, the vehicle, the figure and why, nothing written.
// RICSAC 1 with V1 a body of 1 kg, its size kept (so that its crush profile fits it,
// case-format.md "Limits"): a case within every limit whose CRASH3 estimate is no road vehicle's.
std::string tiny_striking_car(const std::string& ricsac1) {
  std::string text = replaced(ricsac1, "mass: 2096", "mass: 1");
  return replaced(text, "yaw_inertia: 5054", "yaw_inertia: 2");
}

TEST_F(CrashCliTest, AnImpactSpeedBeyondAnyRoadVehiclesIsNoResult) {
  const fs::path case_path = dir_ / "tiny.yaml";
  write_file(case_path, tiny_striking_car(ricsac1_text()));
  ASSERT_EQ(smacfit("check " + case_path.string()).exit_status, 0);
  const fs::path json_path = dir_ / "crash.json";
  const fs::path html_path = dir_ / "crash.html";
  const CommandResult r = smacfit("crash " + case_path.string() + " --json " + json_path.string() +
                                  " --html " + html_path.string());
  EXPECT_EQ(r.exit_status, 4) << r.out;
  EXPECT_NE(r.err.find(case_path.string() +
                       ": numerical failure: V1: impact speed 7185.95 m/s (16074.5 mph) is "
                       "beyond 150 m/s, the case format's limit for any road vehicle: the crush, "
                       "stiffness or masses given are not a vehicle's"),
            std::string::npos)
      << r.err;
  EXPECT_NE(r.err.find("V1: damage delta-V 380.72 m/s"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("nothing was written"), std::string::npos) << r.err;
  EXPECT_TRUE(r.out.empty()) << r.out;
  EXPECT_FALSE(fs::exists(json_path));
  EXPECT_FALSE(fs::exists(html_path));
}

// Was: the fit took that estimate, clipped to the bounds (30 m/s), as its CRASH3 start point. It
// is no start; the result says why, and the fit starts from its other points.
TEST_F(CrashCliTest, TheFitTakesNoStartFromAnEstimateBeyondAnyRoadVehicles) {
  const fs::path case_path = dir_ / "tiny.yaml";
  write_file(case_path, replaced(tiny_striking_car(ricsac1_text()), "starts: 16",
                                 "starts: 1\n  max_evaluations: 30"));
  const fs::path json_path = dir_ / "fit.json";
  const CommandResult r = smacfit("fit " + case_path.string() + " --json " + json_path.string());
  ASSERT_TRUE(r.exit_status == 0 || r.exit_status == 3) << r.err;
  const nlohmann::json crash3 = nlohmann::json::parse(read_file(json_path))["crash3"];
  const nlohmann::json& seed = crash3["seed"];
  EXPECT_EQ(seed["start_point"], false) << seed;
  EXPECT_NE(seed.value("refused", "")
                .find("CRASH3's estimate is no start point: V1: impact "
                      "speed 7185.95 m/s"),
            std::string::npos)
      << seed;
  // Nor is it printed as CRASH3's answer beside the fit: `crash` gives none.
  EXPECT_EQ(crash3["method"], "none") << crash3;
  EXPECT_TRUE(crash3["vehicles"].empty()) << crash3;
  EXPECT_NE(crash3["problems"].dump().find("V1: impact speed 7185.95 m/s (16074.5 mph) is beyond"),
            std::string::npos)
      << crash3;
  EXPECT_NE(r.out.find("CRASH3 gives no result: `smacfit crash` stops on this case (exit 4)"),
            std::string::npos)
      << r.out;
  EXPECT_EQ(r.out.find("| 7185.95"), std::string::npos) << r.out;
}

// `crash --html`: the report as one self-contained page (no external resource) with the case's
// SHA-256, the result table, the text report and the `--json` object embedded, the same object
// `--json` writes. Bad input writes nothing; an input is never written over.
TEST_F(CrashCliTest, HtmlIsOneSelfContainedPageWithTheResult) {
  const std::string case_path = bundled("intersection-synthetic.yaml");
  const fs::path html_path = dir_ / "crash.html";
  const fs::path json_path = dir_ / "crash.json";
  const CommandResult r = smacfit("crash " + case_path + " --html " + html_path.string() +
                                  " --json " + json_path.string());
  ASSERT_EQ(r.exit_status, 0) << r.err;
  const std::string html = read_file(html_path);
  EXPECT_EQ(html.rfind("<!DOCTYPE html>", 0), 0u);
  EXPECT_NE(html.find("</html>"), std::string::npos);
  for (const char* external : {"src=", "href=", "http://", "https://", "@import"}) {
    EXPECT_EQ(html.find(external), std::string::npos) << external;
  }
  const nlohmann::json result = nlohmann::json::parse(read_file(json_path));
  EXPECT_NE(html.find(result["run"]["input_sha256"].get<std::string>()), std::string::npos);
  EXPECT_NE(html.find("<td class=\"number\">16.44</td>"), std::string::npos) << html;
  EXPECT_NE(html.find("<td class=\"number\">9.05</td>"), std::string::npos) << html;
  EXPECT_NE(html.find("IMPACT SPEEDS"), std::string::npos);
  const std::string open = "<script type=\"application/json\" id=\"smacfit-result\">";
  const std::size_t from = html.find(open);
  ASSERT_NE(from, std::string::npos);
  const std::size_t to = html.find("</script>", from);
  ASSERT_NE(to, std::string::npos);
  EXPECT_EQ(nlohmann::json::parse(html.substr(from + open.size(), to - from - open.size())),
            result);

  const fs::path bad_path = dir_ / "bad.yaml";
  write_file(bad_path, replaced(ricsac1_text(), "  crush:", "  crushh:"));
  const fs::path bad_html = dir_ / "bad.html";
  const CommandResult bad = smacfit("crash " + bad_path.string() + " --html " + bad_html.string());
  EXPECT_EQ(bad.exit_status, 2) << bad.err;
  EXPECT_FALSE(fs::exists(bad_html));

  const std::string before = read_file(bad_path);
  const CommandResult over = smacfit("crash " + bad_path.string() + " --html " + bad_path.string());
  EXPECT_EQ(over.exit_status, 2);
  EXPECT_NE(over.err.find("an input is never overwritten"), std::string::npos) << over.err;
  EXPECT_EQ(read_file(bad_path), before);
}

}  // namespace
