// Display units (cases/case-format.md, "Display units"): a case written in ft, in, mph and lb
// gets its fit report, crash report and simulate summary in US units; `--units si` gives SI; a
// SI case's text is SI unless `--units us`; a bad `units` or `--units` is refused (exit 2).
#include <gtest/gtest.h>

#include <string>

#include "tests/support/cli_harness.h"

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
};

TEST_F(UnitsCliTest, FitReportOfAUsCaseIsInUsUnitsAndSiOnRequest) {
  const CommandResult us = smacfit("fit " + us_case());
  ASSERT_EQ(us.exit_status, 0) << us.err;
  // The bounds as written: 67 mph (29.95 m/s in SI).
  EXPECT_TRUE(has(us.out, "| 0 mph | 67 mph |")) << us.out;
  EXPECT_TRUE(has(us.out, "| in | 2.8 |")) << us.out;  // crush station C1 as measured
  EXPECT_TRUE(has(us.out, "| departure V1 | speed | mph | 10.1 |")) << us.out;
  EXPECT_FALSE(has(us.out, " m/s |")) << us.out;  // no table cell in m/s
  const CommandResult si = smacfit("fit " + us_case() + " --units si");
  ASSERT_EQ(si.exit_status, 0) << si.err;
  EXPECT_TRUE(has(si.out, "| 0 m/s | 29.95 m/s |")) << si.out;
  EXPECT_TRUE(has(si.out, "| crush V1 front | C1 | m | 0.071 |")) << si.out;
  EXPECT_FALSE(has(si.out, " mph |")) << si.out;
}

TEST_F(UnitsCliTest, CrashReportLeadsWithUsUnitsThenSi) {
  const CommandResult us = smacfit("crash " + us_case());
  ASSERT_EQ(us.exit_status, 0) << us.err;
  EXPECT_TRUE(has(us.out, "US customary units")) << us.out;
  EXPECT_TRUE(has(us.out, "mass 4478 lb [2031.2 kg]")) << us.out;
  EXPECT_TRUE(has(us.out, "A 356.00 lb/in [62345 N/m]")) << us.out;
  EXPECT_TRUE(has(us.out, "speed 10.1 mph (4.52 m/s")) << us.out;
  const CommandResult si = smacfit("crash " + us_case() + " --units si");
  ASSERT_EQ(si.exit_status, 0) << si.err;
  EXPECT_TRUE(has(si.out, "SI units, inch-pound in brackets")) << si.out;
  EXPECT_TRUE(has(si.out, "mass 2031.2 kg [4478 lb]")) << si.out;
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

}  // namespace
