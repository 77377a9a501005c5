// The guards against hostile input below the command line: the checks of a case's raw text,
// the all-or-nothing writer and its last guard against numbers that are not finite, and a fit
// that cannot simulate at all.
#include <gtest/gtest.h>

#include <cmath>
#include <ctime>
#include <filesystem>
#include <limits>
#include <sstream>

#include "fit/fitter.h"
#include "tests/support/cli_harness.h"
#include "tests/support/counting_allocator.h"  // defines this executable's operator new
#include "tests/support/grown_text.h"
#include "tools/case/case_reader.h"
#include "tools/case/case_text_checks.h"
#include "tools/case/input_text.h"
#include "tools/cli/cli_support.h"
#include "tools/cli/output_files.h"
#include "tools/report/finite_guard.h"
#include "tools/report/text_format.h"

namespace smacfit {
namespace {

namespace fs = std::filesystem;

std::string where(const std::vector<Diagnostic>& problems) {
  std::string text;
  for (const Diagnostic& d : problems) {
    text += std::to_string(d.line) + ":" + std::to_string(d.column) + " ";
  }
  return text;
}

TEST(Utf8, AcceptsValidTextAndLocatesTheFirstBadByte) {
  EXPECT_TRUE(utf8_problems("name: Citro\xc3\xabn \xe2\x82\xac \xf0\x9f\x9a\x97\n", "c").empty());
  EXPECT_EQ(where(utf8_problems("a: 1\nname: x\xff\n", "c")), "2:8 ");
  EXPECT_EQ(where(utf8_problems("\xc0\xaf", "c")), "1:1 ");          // overlong '/'
  EXPECT_EQ(where(utf8_problems("ab\xed\xa0\x80", "c")), "1:3 ");    // a surrogate
  EXPECT_EQ(where(utf8_problems("\xf4\x90\x80\x80", "c")), "1:1 ");  // above U+10FFFF
  EXPECT_EQ(where(utf8_problems("x\xe2\x82", "c")), "1:2 ");         // cut short
}

// A file name is shown with its control characters and stray bytes escaped, its valid UTF-8
// (other than C1 controls) as it is.
TEST(Printable, EscapesControlCharactersAndBytesThatAreNotUtf8) {
  EXPECT_EQ(printable("cases/Citro\xc3\xabn \xe2\x82\xac.yaml"),
            "cases/Citro\xc3\xabn \xe2\x82\xac.yaml");
  EXPECT_EQ(printable("a\x1b[31m\x07\t\n\x7f.yaml"), "a\\x1B[31m\\x07\\x09\\x0A\\x7F.yaml");
  EXPECT_EQ(printable(std::string("a\0b", 3)), "a\\x00b");
  EXPECT_EQ(printable("c1 \xc2\x9b \xc2\x85 \xc2\xa0"), "c1 \\u009B \\u0085 \xc2\xa0");
  EXPECT_EQ(printable("bad \xff \xc3( \xe2\x82"), "bad \\xFF \\xC3( \\xE2\\x82");
}

TEST(TrailingCommas, FindsCommasThatCloseAFlowCollection) {
  EXPECT_EQ(where(trailing_comma_problems("a: [1, 2,]\n", "c")), "1:9 ");
  EXPECT_EQ(where(trailing_comma_problems("a: {x: 1,\n   }\n", "c")), "1:9 ");
  EXPECT_EQ(where(trailing_comma_problems("a: [1, # one\n  2, # two\n]\n", "c")), "2:4 ");
  EXPECT_EQ(where(trailing_comma_problems("a: [[1, 2], [3,],]\n", "c")), "1:15 1:17 ");
  EXPECT_EQ(where(trailing_comma_problems("a: [, 1]\n", "c")), "1:5 ");
  EXPECT_EQ(where(trailing_comma_problems("{\"a\": [1],\n \"b\": 2,\n}\n", "c")), "2:8 ");
}

TEST(TrailingCommas, LeavesTextAlone) {
  for (const char* text : {
           "a: [1, 2]\nb: {x: 1, y: 2}\n",
           "a: \"[1,]\"\nb: '{x,}'\nc: 'it''s [1,]'\n",
           "a: Bob's car [1,]\n",  // a plain scalar: its brackets are text
           "a: [1, 2] # [3,]\n",
           "notes: >\n  see [1,] and {a,}\n  more [x,]\nb: [1]\n",
           "notes: |-\n  [1,]\n\n  {2,}\nlist:\n  - [1, 2]\n",
       }) {
    EXPECT_TRUE(trailing_comma_problems(text, "c").empty()) << text;
  }
}

class OutputFilesTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("smacfit_outputs_" +
            std::string(::testing::UnitTest::GetInstance()->current_test_info()->name()));
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  std::size_t entries() const {
    return static_cast<std::size_t>(std::distance(fs::directory_iterator(dir_), {}));
  }
  fs::path dir_;
};

TEST_F(OutputFilesTest, WritesEveryFileOrNone) {
  OutputFiles outputs;
  outputs.add((dir_ / "a.txt").string(), "a\n");
  outputs.add_json((dir_ / "b.json").string(), nlohmann::json{{"x", 1.5}}, 2);
  outputs.set_stdout("done\n");
  std::ostringstream out;
  std::ostringstream err;
  EXPECT_EQ(outputs.commit(out, err), kExitOk) << err.str();
  EXPECT_EQ(out.str(), "done\n");
  EXPECT_EQ(testing::read_file(dir_ / "a.txt"), "a\n");
  EXPECT_EQ(entries(), 2u);

  OutputFiles failing;
  failing.add((dir_ / "a.txt").string(), "new\n");
  failing.add((dir_ / "missing" / "c.txt").string(), "c\n");
  failing.set_stdout("done\n");
  std::ostringstream out2;
  EXPECT_EQ(failing.commit(out2, err), kExitBadInput);
  EXPECT_EQ(out2.str(), "");
  EXPECT_EQ(testing::read_file(dir_ / "a.txt"), "a\n");
  EXPECT_EQ(entries(), 2u);  // no temporary file left
}

TEST_F(OutputFilesTest, ANonFiniteJsonNumberWritesNothing) {
  OutputFiles outputs;
  outputs.add((dir_ / "a.txt").string(), "a\n");
  outputs.add_json((dir_ / "b.json").string(),
                   nlohmann::json{{"v", {{"delta_v", std::numeric_limits<double>::infinity()}}}},
                   2);
  std::ostringstream out;
  std::ostringstream err;
  EXPECT_EQ(outputs.commit(out, err), kExitNumericalFailure);
  EXPECT_NE(err.str().find("/v/delta_v"), std::string::npos) << err.str();
  EXPECT_EQ(entries(), 0u);
  EXPECT_EQ(first_non_finite(nlohmann::json{{"a", {1.0, std::nan("")}}}), "/a/1");
  EXPECT_EQ(first_non_finite(nlohmann::json{{"a", {1.0, 2}}}), "");
}

// Last in this file: the count of non-finite numbers lasts for the rest of the process.
TEST_F(OutputFilesTest, ANonFiniteNumberFormattedAnywhereWritesNothing) {
  install_finite_guard();
  EXPECT_EQ(fixed(2.5, 1), "2.5");
  EXPECT_EQ(non_finite_numbers(), 0);
  std::ostringstream report;
  report << "delta-V " << std::numeric_limits<double>::infinity() << " m/s";
  EXPECT_EQ(non_finite_numbers(), 1);
  OutputFiles outputs;
  outputs.add((dir_ / "report.txt").string(), report.str());
  outputs.set_stdout(report.str());
  std::ostringstream out;
  std::ostringstream err;
  EXPECT_EQ(outputs.commit(out, err), kExitNumericalFailure);
  EXPECT_EQ(out.str(), "");
  EXPECT_EQ(entries(), 0u);
}

// A fit in which no simulation can run ends after one evaluation per start point, failed
// numerically (the case itself is not refused: each point's scenario is); options that break a
// rule are refused before any simulation, as input.
TEST(FitThatCannotSimulate, EndsAtOnceAsFailed) {
  Scenario scenario;
  Vehicle car;
  car.id = "V1";
  car.mass = 0;  // the engine refuses it: every evaluation fails
  car.yaw_inertia = 2000;
  car.geometry = {4.5, 1.8, 2.0, 2.7, 1.2, 1.5, 1.5};
  scenario.vehicles.push_back(car);
  scenario.start.push_back(StartState{});
  RestEvidence rest;
  rest.position = {10, 0};
  scenario.evidence.rest.push_back(rest);
  FitSpec spec;
  std::vector<Problem> problems;
  const ParameterSet parameters = build_parameters(scenario, spec, &problems);
  ASSERT_TRUE(problems.empty());
  const ResidualModel model(scenario, parameters);
  FitOptions options;
  options.starts = 16;
  const FitSummary summary = fit(model, options);
  EXPECT_EQ(summary.status, FitStatus::Failed);
  EXPECT_NE(summary.message().find("every start point"), std::string::npos) << summary.message();
  ASSERT_EQ(summary.problems.size(), 1u);
  EXPECT_EQ(summary.problems[0].kind, ProblemKind::NumericalFailure);
  EXPECT_LE(summary.evaluations, 16 + 1 + 1);

  options.optimizer = "simplex";
  options.starts = -1;
  const FitSummary refused = fit(model, options);
  EXPECT_EQ(refused.status, FitStatus::Failed);
  EXPECT_EQ(refused.evaluations, 0);
  ASSERT_EQ(refused.problems.size(), 2u);
  for (const Problem& problem : refused.problems) EXPECT_EQ(problem.kind, ProblemKind::Input);
  EXPECT_EQ(refused.message(), join_problems(refused.problems));
}

// Was: "simulation failed at every start point ()", an empty reason, where every start's
// residuals were not finite. A run's rules take any sigma > 0 (a case's are at least a millionth
// of the unit): 1e-200 makes the squared residual overflow at every start, and the fit says so.
TEST(FitThatCannotSimulate, SaysWhyEveryStartFailed) {
  Scenario scenario;
  Vehicle car;
  car.id = "V1";
  car.mass = 1500;
  car.yaw_inertia = 2500;
  car.geometry = {4.5, 1.8, 2.0, 2.7, 1.2, 1.5, 1.5};
  scenario.vehicles.push_back(car);
  StartState start;
  start.speed = 10;
  scenario.start.push_back(start);
  RestEvidence rest;
  rest.position = {14, 0.6};
  rest.sigma_position = 1e-200;
  scenario.evidence.rest.push_back(rest);
  std::vector<Problem> problems;
  const ParameterSet parameters = build_parameters(scenario, FitSpec{}, &problems);
  ASSERT_TRUE(problems.empty());
  const ResidualModel model(scenario, parameters);
  FitOptions options;
  options.starts = 2;
  const FitSummary summary = fit(model, options);
  EXPECT_EQ(summary.status, FitStatus::Failed);
  EXPECT_NE(summary.message().find(
                "failed at every start point (the residual of rest V1 is not a finite number)"),
            std::string::npos)
      << summary.message();
}

// ---- The cost of reading a case -----------------------------------------------------------

using testing::grown_text;

struct ReadCost {
  double seconds = 0;
  long peak_bytes = 0;  // of the C++ heap, above what was live before
  std::size_t problems = 0;
};

// The processor time of the read (std::clock), not the wall-clock time: the bound is on the
// reader's work, which other processes sharing the machine (ctest -j2, a build) do not change.
ReadCost read_cost(const std::string& text) {
  ReadCost cost;
  const std::clock_t started = std::clock();
  cost.peak_bytes = testing::peak_bytes_of(
      [&] { cost.problems = read_case_text(text, "big.yaml").diagnostics.size(); });
  cost.seconds = static_cast<double>(std::clock() - started) / CLOCKS_PER_SEC;
  return cost;
}

// Was: 8 s and 1.4 GB for a 4 MiB flow list of zeros (yaml-cpp's node tree, about 690 bytes per
// value), 7 s for a 1 MiB map of many keys (a linear search per key). Now linear: about 28 bytes
// per value, refused or read within the bounds of tests/robustness.md (generous here, for the
// sanitizers).
TEST(ReadingCost, ALargeFlowListIsReadInBoundedTimeAndMemory) {
  const std::string text =
      grown_text(4u << 20, "format: smacfit/1\nname: big\nvehicles: [0", ",0", "]\n");
  const ReadCost cost = read_cost(text);
  EXPECT_LT(cost.seconds, 4.0);
  EXPECT_LT(cost.peak_bytes, 64 * static_cast<long>(text.size()));
  EXPECT_EQ(cost.problems, 2u);  // more than 20 vehicles, no start
}

TEST(ReadingCost, AFlowListInABlockListIsReadInBoundedTimeAndMemory) {
  // yaml-cpp's scanner kept every token of such a list until its end (140 bytes per byte).
  const std::string text = grown_text(4u << 20, "format: smacfit/1\nx-rows:\n  - [0", ",0", "]\n");
  const ReadCost cost = read_cost(text);
  EXPECT_LT(cost.seconds, 4.0);
  EXPECT_LT(cost.peak_bytes, 64 * static_cast<long>(text.size()));
}

TEST(ReadingCost, AMapOfManyKeysIsReadInBoundedTimeAndMemory) {
  const std::string text = grown_text(
      1u << 20, "format: smacfit/1\nname: big\nvehicles: []\nstart: {}\n", "x-k{}: 0\n", "");
  const ReadCost cost = read_cost(text);
  EXPECT_LT(cost.seconds, 4.0);
  EXPECT_LT(cost.peak_bytes, 64 * static_cast<long>(text.size()));
  EXPECT_EQ(cost.problems, 1u);  // no vehicle
}

// Was: 5.7 s for 4 MiB of one duplicate key (19 s for 16 MiB), though at most 1000 problems
// are listed: each listed one located its field by a search of the whole map, a million keys.
// Now a map that large is looked up through a hash of its keys.
TEST(ReadingCost, AMapOfDuplicateKeysIsReadInBoundedTime) {
  const std::string head = "format: smacfit/1\nname: big\nvehicles:\n  - id: V1\n";
  const std::string text = grown_text(6u << 20, head, "    mass: 1500\n", "start: {}\n");
  const ReadCost cost = read_cost(text);
  EXPECT_LT(cost.seconds, 4.0);
  EXPECT_LT(cost.peak_bytes, 64 * static_cast<long>(text.size()));
  EXPECT_EQ(cost.problems, 1001u);  // 1000 listed, and one line for the others
}

// Was: 38 bytes of memory per byte for a text of control characters (630 MB for 16 MiB), each
// placed and parsed to be reported. Now the first is reported, the others counted, unparsed.
TEST(ReadingCost, ATextOfControlCharactersIsRefusedInBoundedMemory) {
  for (const char byte : {'\x00', '\x01', '\x1b'}) {
    const std::string text(4u << 20, byte);
    const ReadCost cost = read_cost(text);
    EXPECT_LT(cost.seconds, 4.0);
    EXPECT_LT(cost.peak_bytes, 4 * static_cast<long>(text.size())) << int(byte);
    EXPECT_EQ(cost.problems, 1u);
  }
}

}  // namespace
}  // namespace smacfit
