// Display units (cases/case-format.md, "Display units"): a case written in ft, in, mph and lb
// gets its fit report, crash report and simulate summary in US units; `--units si` gives SI; a
// SI case's text is SI unless `--units us`; a bad `units` or `--units` is refused (exit 2). The
// other outputs follow: the scene diagram, the HTML page (its tables are drawn by its script:
// tests/report/browser_test.cpp reads them), `crash --html`, the EDR plots, the batch's index
// and printed summary, `check`'s echo (each value as written, SI beside), the posterior section,
// the run's notes and `stiffness`; every command that prints takes `--units`. JSON stays SI.
#include <gtest/gtest.h>

#include <cstdio>
#include <nlohmann/json.hpp>
#include <string>

#include "tests/support/cli_harness.h"
#include "tools/report/edr_report.h"

namespace {

using smacfit::testing::CliHarness;
using smacfit::testing::CommandResult;
using smacfit::testing::read_file;
using smacfit::testing::replaced;
using smacfit::testing::write_file;

class UnitsCliTest : public CliHarness {
 protected:
  static std::string us_case() {
    return std::string(SMACFIT_SOURCE_DIR) + "/tests/data/ricsac-08-us.yaml";
  }
  static bool has(const std::string& text, const std::string& part) {
    return text.find(part) != std::string::npos;
  }
  std::string path(const std::string& name) const { return (dir_ / name).string(); }
};

TEST_F(UnitsCliTest, FitReportOfAUsCaseIsInUsUnitsAndSiOnRequest) {
  const CommandResult us = smacfit("fit " + us_case());
  ASSERT_EQ(us.exit_status, 0) << us.err;
  // The bounds as written: 67 mph (29.95 m/s in SI).
  EXPECT_TRUE(has(us.out, "| 0 mph | 67 mph |")) << us.out;
  EXPECT_TRUE(has(us.out, "| in | 2.8 |")) << us.out;  // crush station C1 as measured
  EXPECT_TRUE(has(us.out, "| departure V1 | speed | mph | 10.1 |")) << us.out;
  EXPECT_FALSE(has(us.out, " m/s |")) << us.out;  // no table cell in m/s
  // The CRASH3 section's consistency warnings: mph, SI beside.
  EXPECT_TRUE(has(us.out,
                  "- CRASH3 warning: V1: damage delta-V 10.08 mph [4.50 m/s] vs momentum "
                  "12.05 mph [5.38 m/s]: -16.3 % (limit +-10 %)"))
      << us.out;
  const CommandResult si = smacfit("fit " + us_case() + " --units si");
  ASSERT_EQ(si.exit_status, 0) << si.err;
  EXPECT_TRUE(has(si.out, "| 0 m/s | 29.95 m/s |")) << si.out;
  EXPECT_TRUE(has(si.out, "| crush V1 front | C1 | m | 0.071 |")) << si.out;
  EXPECT_FALSE(has(si.out, " mph |")) << si.out;
  EXPECT_TRUE(has(si.out,
                  "- CRASH3 warning: V1: damage delta-V 4.50 m/s vs momentum 5.38 m/s: "
                  "-16.3 % (limit +-10 %)"))
      << si.out;
}

TEST_F(UnitsCliTest, CrashReportLeadsWithUsUnitsThenSi) {
  const CommandResult us = smacfit("crash " + us_case());
  ASSERT_EQ(us.exit_status, 0) << us.err;
  EXPECT_TRUE(has(us.out, "US customary units")) << us.out;
  EXPECT_TRUE(has(us.out, "mass 4478 lb [2031.2 kg]")) << us.out;
  EXPECT_TRUE(has(us.out, "A 356.00 lb/in [62345 N/m]")) << us.out;
  EXPECT_TRUE(has(us.out, "speed 10.1 mph (4.52 m/s")) << us.out;
  // The inputs: dimensions in in, positions in ft, crush in in, each with SI beside (they were in
  // m alone).
  EXPECT_TRUE(has(us.out, "length 213.0 in [5.410 m], width 77.2 in [1.960 m]")) << us.out;
  EXPECT_TRUE(has(us.out, "yaw inertia 3613 lb ft s^2 [4898.6 kg m^2]")) << us.out;
  EXPECT_TRUE(has(us.out, "at impact (start): X 12.00 ft [3.66 m], Y -1.38 ft [-0.42 m]"))
      << us.out;
  EXPECT_TRUE(has(us.out, "in: 6.3 8.3 9.1 5.9 4.3 0.8 [m: 0.160 0.211 0.231 0.150 0.109 0.020]"))
      << us.out;
  EXPECT_TRUE(has(us.out, "offset D +15.0 in [+0.381 m]")) << us.out;
  // The damage worksheet and solution: the zone table in in, lb/in, lb/in^2, lb and ft-lb.
  EXPECT_TRUE(has(us.out, "zone width(in)  C_i(in) C_i+1(in)  A(lb/in) B(lb/in^2)   G(lb)"))
      << us.out;
  EXPECT_TRUE(has(us.out, "moment arm h   46.9 in [1.190 m]")) << us.out;
  EXPECT_TRUE(has(us.out, "impulse 2057 lb s [9150 N s]")) << us.out;
  EXPECT_TRUE(has(us.out, "vehicle crush energy(ft-lb)  delta-V(mph)")) << us.out;
  const CommandResult si = smacfit("crash " + us_case() + " --units si");
  ASSERT_EQ(si.exit_status, 0) << si.err;
  EXPECT_TRUE(has(si.out, "SI units, inch-pound in brackets")) << si.out;
  EXPECT_TRUE(has(si.out, "mass 2031.2 kg [4478 lb]")) << si.out;
  EXPECT_TRUE(has(si.out, "length 5.410 m [213.0 in]")) << si.out;
}

// The trajectory analysis of the separation (the intersection example has rest positions, no
// departure speeds) in the report's system: rest positions, paths and misses in ft with m beside
// (they were in m alone), the seed's speed in mph.
TEST_F(UnitsCliTest, CrashTrajectoryAnalysisIsInTheReportsUnits) {
  const CommandResult us = smacfit(
      "crash " + smacfit::testing::bundled_case("intersection-synthetic.yaml") + " --units us");
  ASSERT_EQ(us.exit_status, 0) << us.err;
  EXPECT_TRUE(has(us.out, "(rest X 16.50 ft [5.03 m], Y 4.86 ft [1.48 m]")) << us.out;
  EXPECT_TRUE(has(us.out, "miss:  position 0.057 ft [0.017 m]")) << us.out;
  EXPECT_TRUE(has(us.out, "path 17.51 ft [5.34 m]")) << us.out;
  EXPECT_TRUE(has(us.out, "): 19.8 mph (8.86 m/s")) << us.out;
  const CommandResult si =
      smacfit("crash " + smacfit::testing::bundled_case("intersection-synthetic.yaml"));
  ASSERT_EQ(si.exit_status, 0) << si.err;
  EXPECT_TRUE(has(si.out, "(rest X 5.03 m [16.50 ft], Y 1.48 m [4.86 ft]")) << si.out;
}

// The CRASH3 consistency checks (RICSAC 1 fails four kinds of them) in the report's system: a US
// case's in mph, ft-lb and lbf with SI beside, in the printed report and in `--html`'s copy of it;
// the JSON's messages and warnings stay SI, and a SI case's text is what it was.
TEST_F(UnitsCliTest, CrashConsistencyWarningsAreInTheReportsUnits) {
  const std::string si_case = smacfit::testing::bundled_case("ricsac-01.yaml");
  write_file(dir_ / "us.yaml",
             replaced(read_file(si_case), "format: smacfit/1\n", "format: smacfit/1\nunits: us\n"));
  const CommandResult us = smacfit("crash " + path("us.yaml") + " --html " + path("us.html") +
                                   " --json " + path("us.json"));
  ASSERT_EQ(us.exit_status, 0) << us.err;
  const char* const us_warnings[] = {
      "WARNING  V1: damage delta-V 14.49 mph [6.48 m/s] vs momentum 9.80 mph [4.38 m/s]: "
      "+47.9 % (limit +-10 %)",
      "WARNING  crush energy 117818 ft-lb [159.7 kJ] vs kinetic-energy loss 53744 ft-lb "
      "[72.9 kJ]: +119.2 % (limit +-50 %)",
      "WARNING  crush forces 34739 lbf [154.5 kN] and 169451 lbf [753.8 kN] differ by 388 % of "
      "the smaller (limit 100 %)",
      // Angles are degrees in both systems.
      "WARNING  V1: damage PDOF -30.0 deg vs momentum -17.4 deg: -12.6 deg (limit +-10 deg)"};
  const std::string page = read_file(path("us.html"));
  for (const char* warning : us_warnings) {
    EXPECT_TRUE(has(us.out, warning)) << warning << "\n" << us.out;
    EXPECT_TRUE(has(page, warning)) << warning;
  }
  EXPECT_FALSE(has(us.out, "WARNING  V2: damage delta-V 9.71 m/s")) << us.out;
  const nlohmann::json json = nlohmann::json::parse(read_file(path("us.json")));
  EXPECT_EQ(json["warnings"][0],
            "V1: damage delta-V 6.48 m/s vs momentum 4.38 m/s: +47.9 % (limit +-10 %)");
  EXPECT_EQ(json["checks"][0]["message"], json["warnings"][0]);

  const CommandResult si = smacfit("crash " + si_case);
  ASSERT_EQ(si.exit_status, 0) << si.err;
  EXPECT_TRUE(has(si.out,
                  "WARNING  V1: damage delta-V 6.48 m/s vs momentum 4.38 m/s: +47.9 % (limit "
                  "+-10 %)\n"))
      << si.out;
  EXPECT_TRUE(has(si.out,
                  "WARNING  crush energy 159.7 kJ vs kinetic-energy loss 72.9 kJ: +119.2 % "
                  "(limit +-50 %)\n"))
      << si.out;
  EXPECT_TRUE(has(si.out,
                  "WARNING  crush forces 154.5 kN and 753.8 kN differ by 388 % of the smaller "
                  "(limit 100 %)\n"))
      << si.out;
  EXPECT_FALSE(has(si.out, " mph [")) << si.out;
}

TEST_F(UnitsCliTest, SimulateSummaryOfAUsCaseIsInUsUnits) {
  const CommandResult us = smacfit("simulate " + us_case());
  ASSERT_EQ(us.exit_status, 0) << us.err;
  EXPECT_TRUE(has(us.out, "X (ft)")) << us.out;
  EXPECT_TRUE(has(us.out, "delta-V (mph)")) << us.out;
  EXPECT_TRUE(has(us.out, "max crush (in)")) << us.out;
  const CommandResult si = smacfit("simulate " + us_case() + " --units si");
  ASSERT_EQ(si.exit_status, 0) << si.err;
  EXPECT_TRUE(has(si.out, "X (m)")) << si.out;
  EXPECT_TRUE(has(si.out, "delta-V (m/s)")) << si.out;
  EXPECT_TRUE(has(si.out, "max crush (m)")) << si.out;
}

TEST_F(UnitsCliTest, SiCaseStaysSiUnlessAskedAndTheCaseKeyChoosesToo) {
  const std::string si_case = smacfit::testing::bundled_case("ricsac-08.yaml");
  const CommandResult si = smacfit("simulate " + si_case);
  ASSERT_EQ(si.exit_status, 0) << si.err;
  EXPECT_TRUE(has(si.out, "X (m)")) << si.out;
  const CommandResult us = smacfit("simulate " + si_case + " --units us");
  EXPECT_TRUE(has(us.out, "X (ft)")) << us.out;
  // `units: us` in the case chooses the same; check names the system and why.
  const std::string text = read_file(si_case);
  write_file(dir_ / "keyed.yaml",
             replaced(text, "format: smacfit/1\n", "format: smacfit/1\nunits: us\n"));
  const CommandResult keyed = smacfit("simulate " + (dir_ / "keyed.yaml").string());
  ASSERT_EQ(keyed.exit_status, 0) << keyed.err;
  EXPECT_TRUE(has(keyed.out, "X (ft)")) << keyed.out;
  const CommandResult check = smacfit("check " + (dir_ / "keyed.yaml").string());
  EXPECT_TRUE(has(check.out, "Display units: us (the case's units)")) << check.out;
}

TEST_F(UnitsCliTest, BadUnitsAreRefused) {
  const std::string text = read_file(smacfit::testing::bundled_case("ricsac-08.yaml"));
  write_file(dir_ / "bad.yaml",
             replaced(text, "format: smacfit/1\n", "format: smacfit/1\nunits: imperial\n"));
  const CommandResult bad = smacfit("check " + (dir_ / "bad.yaml").string());
  EXPECT_EQ(bad.exit_status, 2);
  EXPECT_TRUE(has(bad.err, "bad.yaml:2:8: units: must be \"si\" or \"us\", got \"imperial\""))
      << bad.err;
  const CommandResult flag = smacfit("crash " + us_case() + " --units metric");
  EXPECT_EQ(flag.exit_status, 2);
}

TEST_F(UnitsCliTest, SceneDiagramIsDrawnInTheDisplaySystem) {
  const std::string si_case = smacfit::testing::bundled_case("ricsac-08.yaml");
  // --units us draws an SI case in feet, --units si a US case in metres.
  ASSERT_EQ(smacfit("simulate " + si_case + " --units us --svg " + path("us.svg")).exit_status, 0);
  const std::string us = read_file(path("us.svg"));
  EXPECT_TRUE(has(us, "data-length-unit=\"ft\"")) << us.substr(0, 600);
  EXPECT_TRUE(has(us, "X (ft), + to the right")) << us.substr(0, 600);
  EXPECT_TRUE(has(us, "data-unit=\"ft\"")) << us.substr(0, 600);  // the scale bar
  ASSERT_EQ(smacfit("simulate " + us_case() + " --units si --svg " + path("si.svg") + " --json " +
                    path("si.json"))
                .exit_status,
            0);
  const std::string si = read_file(path("si.svg"));
  EXPECT_TRUE(has(si, "data-length-unit=\"m\"")) << si.substr(0, 600);
  EXPECT_TRUE(has(si, "X (m), + to the right")) << si.substr(0, 600);
  // The saved result remembers the system (scene.length_unit, its values SI); report redraws it
  // so, or in the system --units names.
  const nlohmann::json result = nlohmann::json::parse(read_file(path("si.json")));
  EXPECT_EQ(result["scene"]["length_unit"], "m");
  ASSERT_EQ(smacfit("report " + path("si.json") + " --svg " + path("again.svg")).exit_status, 0);
  EXPECT_EQ(read_file(path("again.svg")), si);
  ASSERT_EQ(
      smacfit("report " + path("si.json") + " --units us --svg " + path("ft.svg")).exit_status, 0);
  EXPECT_TRUE(has(read_file(path("ft.svg")), "X (ft), + to the right"));
  // `units: us` in the case draws in feet too.
  write_file(dir_ / "keyed.yaml",
             replaced(read_file(si_case), "format: smacfit/1\n", "format: smacfit/1\nunits: us\n"));
  ASSERT_EQ(smacfit("simulate " + path("keyed.yaml") + " --svg " + path("keyed.svg")).exit_status,
            0);
  EXPECT_TRUE(has(read_file(path("keyed.svg")), "data-length-unit=\"ft\""));
}

TEST_F(UnitsCliTest, HtmlPageIsMarkedWithTheDisplaySystemAndDrawsInIt) {
  ASSERT_EQ(smacfit("simulate " + us_case() + " --html " + path("us.html")).exit_status, 0);
  const std::string us = read_file(path("us.html"));
  EXPECT_TRUE(has(us, "<body data-units=\"us\">"));  // read by report.js for every table
  EXPECT_TRUE(has(us, "data-length-unit=\"ft\""));
  ASSERT_EQ(smacfit("simulate " + us_case() + " --units si --html " + path("si.html")).exit_status,
            0);
  const std::string si = read_file(path("si.html"));
  EXPECT_TRUE(has(si, "<body data-units=\"si\">"));
  EXPECT_TRUE(has(si, "data-length-unit=\"m\""));
}

TEST_F(UnitsCliTest, CrashPageLeadsWithTheDisplaySystem) {
  ASSERT_EQ(smacfit("crash " + us_case() + " --html " + path("us.html")).exit_status, 0);
  const std::string us = read_file(path("us.html"));
  EXPECT_TRUE(has(us, "<th>crush energy (ft-lb)</th><th>delta-V (mph)</th>")) << us;
  EXPECT_TRUE(has(us, "<th>impact speed (mph)</th><th>impact speed (km/h)</th>")) << us;
  EXPECT_TRUE(has(us, "US customary units")) << us;  // the text report as printed
  ASSERT_EQ(smacfit("crash " + us_case() + " --units si --html " + path("si.html")).exit_status, 0);
  const std::string si = read_file(path("si.html"));
  EXPECT_TRUE(has(si, "<th>crush energy (kJ)</th><th>delta-V (m/s)</th>")) << si;
  EXPECT_TRUE(has(si, "SI units, inch-pound in brackets")) << si;
}

TEST_F(UnitsCliTest, EdrPlotsAreInMphAndTheDecelerationInG) {
  const nlohmann::json series = {{"t", {0.0, 0.01}},
                                 {"recorded", {0.0, -4.0}},
                                 {"simulated", {0.0, -3.9}},
                                 {"sigma", {0.3, 0.3}}};
  const nlohmann::json result = {
      {"edr",
       {{{"vehicle", "V1"},
         {"braking_deceleration", {{"value", 0.62 * 9.80665}, {"sd", 0.1 * 9.80665}}},
         {"longitudinal", series},
         {"pre_crash", series}}}}};
  const std::string si = smacfit::edr_section_html(result, smacfit::UnitSystem::Si);
  EXPECT_TRUE(has(si, "delta-V (km/h)")) << si;
  EXPECT_TRUE(has(si, "6.08 &#177; 0.98 m/s&#178; (0.62 &#177; 0.10 g)")) << si;
  const std::string us = smacfit::edr_section_html(result, smacfit::UnitSystem::Us);
  EXPECT_TRUE(has(us, "delta-V (mph)")) << us;
  EXPECT_TRUE(has(us, "speed (mph)")) << us;
  EXPECT_FALSE(has(us, "km/h")) << us;
  EXPECT_TRUE(has(us, "0.62 &#177; 0.10 g (6.08 &#177; 0.98 m/s&#178;)")) << us;
}

TEST_F(UnitsCliTest, BatchIndexAndPrintedSummaryGiveEachCaseInItsUnits) {
  const std::string si_case = smacfit::testing::bundled_case("ricsac-08.yaml");
  const CommandResult batch =
      smacfit("batch " + us_case() + " " + si_case + " --out " + path("out") + " --threads 2");
  ASSERT_EQ(batch.exit_status, 0) << batch.err;
  // One line a case, each in its case's units.
  EXPECT_TRUE(has(batch.out, "V1 17.00 ± 2.39; V2 20.07 ± 2.89 mph")) << batch.out;
  EXPECT_TRUE(has(batch.out, "V2 9.01 ± 1.29 m/s")) << batch.out;
  const std::string index = read_file(path("out/index.html"));
  EXPECT_TRUE(has(index, "Impact speeds in each case's display units")) << index;
  EXPECT_TRUE(has(index, "<td>V1 17.00 ± 2.39; V2 20.07 ± 2.89 mph</td>")) << index;
  EXPECT_TRUE(has(index, "<td>V1 15.72; V2 20.37 mph</td>")) << index;  // CRASH3 beside
  EXPECT_TRUE(has(index, "V2 9.01 ± 1.29 m/s</td>")) << index;
  // The CSV and the JSON stay SI.
  const nlohmann::json summary = nlohmann::json::parse(read_file(path("out/summary.json")));
  const double v1 = summary["cases"][0]["vehicles"][0]["impact_speed"].get<double>();
  EXPECT_NEAR(v1, 7.60, 0.01);
  EXPECT_TRUE(has(read_file(path("out/summary.csv")), "," + nlohmann::json(v1).dump() + ","));
  // Asked for SI, the US case is fitted again (its kept reports are in US units) and shown in
  // m/s; the SI case is kept.
  const CommandResult si = smacfit("batch " + us_case() + " " + si_case + " --out " + path("out") +
                                   " --threads 2 --units si");
  ASSERT_EQ(si.exit_status, 0) << si.err;
  EXPECT_TRUE(has(si.out, "V1 7.60 ± 1.07; V2 8.97 ± 1.29 m/s")) << si.out;
  EXPECT_TRUE(has(si.out, "reports are in US units; this run's are SI")) << si.out;
  EXPECT_TRUE(has(si.out, "(1 kept from an earlier run)")) << si.out;
  EXPECT_TRUE(has(read_file(path("out/index.html")), "Impact speeds in m/s"));
}

TEST_F(UnitsCliTest, CheckEchoesEachValueAsWrittenWithTheSiValueBeside) {
  const CommandResult us = smacfit("check " + us_case());
  ASSERT_EQ(us.exit_status, 0) << us.err;
  EXPECT_TRUE(has(us.out, "mass 4478 lb [2031.19 kg]")) << us.out;
  EXPECT_TRUE(has(us.out, "wheelbase 116 in [2.9464 m]")) << us.out;    // as written, not in ft
  EXPECT_TRUE(has(us.out, "CG to rear 9.52 ft [2.9017 m]")) << us.out;  // derived: display units
  EXPECT_TRUE(has(us.out, "CRASH3 A 356 lbf/in [62345.2 N/m]")) << us.out;
  EXPECT_TRUE(has(us.out, "speed 20.6 mi/h [9.20902 m/s]")) << us.out;
  EXPECT_TRUE(has(us.out,
                  "depths 2.8 in, 3.5 in, 0 in, 0 in, 0 in, 0 in [0.07112, 0.0889, 0, 0, "
                  "0, 0 m]"))
      << us.out;
  EXPECT_TRUE(has(us.out, "min 0 mph [0 m/s], max 67 mph [29.9517 m/s]")) << us.out;
  // A value written 6 in is echoed so in an SI case too (not "0.1524 m" alone); plain numbers
  // stay as read.
  const std::string si_case = smacfit::testing::bundled_case("ricsac-08.yaml");
  write_file(dir_ / "inches.yaml",
             replaced(read_file(si_case), "depths: [0.07,", "depths: [\"6 in\","));
  const CommandResult si = smacfit("check " + path("inches.yaml") + " --json " + path("c.json"));
  ASSERT_EQ(si.exit_status, 0) << si.err;
  EXPECT_TRUE(has(si.out, "depths 6 in, 0.09 m, 0 m, 0 m, 0 m, 0 m [0.1524, 0.09, 0, 0, 0, 0 m]"))
      << si.out;
  EXPECT_TRUE(has(si.out, "mass 2031 kg,")) << si.out;
  // --json's summary is the text printed; its values stay SI.
  const nlohmann::json j = nlohmann::json::parse(read_file(path("c.json")));
  EXPECT_TRUE(has(j["summary"].get<std::string>(), "depths 6 in, 0.09 m"));
  EXPECT_NEAR(j["evidence"]["crush"][0]["depths"][0].get<double>(), 0.1524, 1e-12);
}

TEST_F(UnitsCliTest, PosteriorSectionAndNotesAreInUsUnits) {
  const CommandResult us = smacfit("fit " + us_case() + " --threads 2 --posterior 100");
  ASSERT_TRUE(us.exit_status == 0 || us.exit_status == 3) << us.err;
  const std::size_t section = us.out.find("## Posterior");
  ASSERT_NE(section, std::string::npos) << us.out;
  const std::string posterior = us.out.substr(section, us.out.find("\n## ", section + 3) - section);
  EXPECT_TRUE(has(posterior, "| V1.speed | ")) << posterior;
  EXPECT_TRUE(has(posterior, " mph | ")) << posterior;
  EXPECT_FALSE(has(posterior, "m/s")) << posterior;
  EXPECT_TRUE(has(us.out, "(posterior median and 16-84 % interval")) << us.out;
  EXPECT_FALSE(has(us.out.substr(0, section), "m/s (")) << us.out;  // the headline
  // The run's notes: Kv in lbf/in^2 and the crush in inches, SI beside.
  EXPECT_TRUE(has(us.out, "- V1 front: Kv = ")) << us.out;
  EXPECT_TRUE(has(us.out, " lbf/in^2 [3.2")) << us.out;
  EXPECT_TRUE(has(us.out, " in [0.0")) << us.out;
}

TEST_F(UnitsCliTest, StiffnessLeadsWithTheSystemItsQuantitiesAreWrittenIn) {
  const std::string test =
      "stiffness --mass \"3000 lb\" --speed \"29 mph\" --crush \"20 in\" --width \"60 in\" "
      "--no-damage-speed \"5 mph\"";
  const CommandResult us = smacfit(test);
  ASSERT_EQ(us.exit_status, 0) << us.err;
  EXPECT_TRUE(has(us.out, "test mass m            3000.0 lb [1360.78 kg]")) << us.out;
  EXPECT_TRUE(has(us.out, "A = m b0 b1 / L        240.691 lb/in [42151.4 N/m]")) << us.out;
  const CommandResult si = smacfit(test + " --units si");
  ASSERT_EQ(si.exit_status, 0) << si.err;
  EXPECT_TRUE(has(si.out, "test mass m            1360.78 kg [3000.0 lb]")) << si.out;
  EXPECT_TRUE(has(si.out, "A = m b0 b1 / L        42151.4 N/m [240.691 lb/in]")) << si.out;
  // Plain numbers are SI: SI first unless asked.
  const CommandResult plain = smacfit(
      "stiffness --mass 1360.77711 --speed 12.96416 --crush 0.508 --width 1.524 "
      "--no-damage-speed 2.2352 --units us");
  ASSERT_EQ(plain.exit_status, 0) << plain.err;
  EXPECT_TRUE(has(plain.out, "test mass m            3000.0 lb [1360.78 kg]")) << plain.out;
}

TEST_F(UnitsCliTest, EveryCommandThatPrintsTakesUnits) {
  for (const char* command :
       {"check", "simulate", "fit", "crash", "stiffness", "report", "batch"}) {
    const CommandResult help = smacfit(std::string(command) + " --help");
    EXPECT_EQ(help.exit_status, 0) << command;
    EXPECT_TRUE(has(help.out, "--units")) << command << ":\n" << help.out;
    EXPECT_TRUE(has(help.out, "si or us")) << command << ":\n" << help.out;
  }
  const CommandResult bad = smacfit("report " + us_case() + " --units metric --svg x.svg");
  EXPECT_EQ(bad.exit_status, 2);
}

}  // namespace
