// The golden regression tier: for every bundled case, what `smacfit simulate`, `crash` and `fit`
// print with --json (or, where a command refuses the case, its exit status and message), compared
// with the results checked into tests/golden/. The comparison is exact: smacfit promises the same
// output bit for bit for the same input and build, so any moved number is a change of behaviour.
// Run with SMACFIT_UPDATE_GOLDEN=1 (tools/scripts/regenerate_golden.sh) to rewrite the files; a
// change of a golden file is a commit of its own that says why (README, "Regression tests").
//
// Left out of the comparison: the wall time of a fit. The outlines (every radial vector's free
// surface, 100-200 kB per result) are kept as the SHA-256 of their JSON text, so that they are
// compared bit for bit without being stored.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <ostream>
#include <string>
#include <vector>

#include "tests/support/cli_harness.h"
#include "tools/case/case_reader.h"

namespace smacfit {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

// The commands of the tier and their options (a fit on two threads: the results are the same
// for any thread count, tests/fit/nuisance_test.cpp).
struct GoldenCommand {
  const char* name;
  const char* options;
};
constexpr GoldenCommand kCommands[] = {
    {"simulate", ""},
    {"crash", ""},
    {"fit", "--threads 2"},
};

struct GoldenRun {
  std::string case_name;  // file name in cases/ without .yaml
  GoldenCommand command;
};

// How a run is named in the test log.
void PrintTo(const GoldenRun& run, std::ostream* out) {
  *out << run.command.name << " cases/" << run.case_name << ".yaml";
}

std::vector<GoldenRun> golden_runs() {
  std::vector<std::string> cases;
  for (const auto& entry : fs::directory_iterator(fs::path(SMACFIT_SOURCE_DIR) / "cases")) {
    if (entry.path().extension() == ".yaml") cases.push_back(entry.path().stem().string());
  }
  std::sort(cases.begin(), cases.end());
  std::vector<GoldenRun> runs;
  for (const std::string& name : cases) {
    for (const GoldenCommand& command : kCommands) runs.push_back({name, command});
  }
  return runs;
}

fs::path golden_path(const GoldenRun& run) {
  return fs::path(SMACFIT_SOURCE_DIR) / "tests" / "golden" /
         (run.case_name + "." + run.command.name + ".json");
}

// The result as the tier keeps it: volatile fields removed, the outlines as their digest.
json canonical(json result) {
  if (result.contains("run") && result["run"].is_object()) result["run"].erase("wall_seconds");
  if (result.contains("outlines")) {
    result["outlines"] = json{{"sha256", sha256_hex(result["outlines"].dump())}};
  }
  return result;
}

// Every difference between two JSON values, as "pointer: expected ... got ...", at most `limit`.
void differences(const json& expected, const json& actual, const std::string& pointer,
                 std::vector<std::string>* out, std::size_t limit) {
  if (out->size() >= limit) return;
  if (expected.type() != actual.type() && !(expected.is_number() && actual.is_number())) {
    out->push_back(pointer + ": expected " + expected.dump() + ", got " + actual.dump());
    return;
  }
  if (expected.is_object()) {
    for (const auto& [key, value] : expected.items()) {
      if (!actual.contains(key)) {
        out->push_back(pointer + "/" + key + ": missing");
      } else {
        differences(value, actual[key], pointer + "/" + key, out, limit);
      }
    }
    for (const auto& [key, value] : actual.items()) {
      if (!expected.contains(key)) out->push_back(pointer + "/" + key + ": not in the golden file");
    }
  } else if (expected.is_array()) {
    if (expected.size() != actual.size()) {
      out->push_back(pointer + ": expected " + std::to_string(expected.size()) + " elements, got " +
                     std::to_string(actual.size()));
      return;
    }
    for (std::size_t i = 0; i < expected.size(); ++i) {
      differences(expected[i], actual[i], pointer + "/" + std::to_string(i), out, limit);
    }
  } else if (expected.is_number_float() || actual.is_number_float()) {
    // Exact: the JSON writer prints every double with the digits that read back to it.
    if (expected.get<double>() != actual.get<double>()) {
      out->push_back(pointer + ": expected " + expected.dump() + ", got " + actual.dump());
    }
  } else if (expected != actual) {
    out->push_back(pointer + ": expected " + expected.dump() + ", got " + actual.dump());
  }
}

class GoldenTest : public ::testing::TestWithParam<GoldenRun> {
 protected:
  void SetUp() override {
    const GoldenRun& run = GetParam();
    dir_ = testing::test_directory("golden_" + run.case_name + "_" + run.command.name);
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }

  // Runs the command from the source directory (the results name the case by the path given,
  // cases/<name>.yaml, the same on every machine) and returns what the tier keeps of it.
  json observed() const {
    const GoldenRun& run = GetParam();
    const fs::path result = dir_ / "result.json";
    const fs::path err = dir_ / "stderr.txt";
    const std::string command =
        "cd '" + std::string(SMACFIT_SOURCE_DIR) + "' && " + testing::smacfit_binary() + " " +
        run.command.name + " cases/" + run.case_name + ".yaml " + run.command.options +
        " --json '" + result.string() + "' >/dev/null 2>'" + err.string() + "' </dev/null";
    const int status = testing::run_command(command);
    json kept{{"exit_status", status}};
    if (fs::exists(result)) {
      kept["result"] = canonical(json::parse(testing::read_file(result)));
    } else {
      kept["stderr"] = testing::read_file(err);
    }
    return kept;
  }

  fs::path dir_;
};

TEST_P(GoldenTest, ResultIsTheGoldenOne) {
  const json actual = observed();
  const fs::path path = golden_path(GetParam());
  const char* update = std::getenv("SMACFIT_UPDATE_GOLDEN");
  if (update != nullptr && std::string(update) == "1") {
    testing::write_file(path, actual.dump(1) + "\n");
    return;
  }
  ASSERT_TRUE(fs::exists(path)) << path << " is missing: run tools/scripts/regenerate_golden.sh";
  const json expected = json::parse(testing::read_file(path));
  std::vector<std::string> found;
  differences(expected, actual, "", &found, 20);
  std::string listing;
  for (const std::string& line : found) listing += "  " + line + "\n";
  EXPECT_TRUE(found.empty())
      << path.filename().string() << " differs (first 20 differences):\n"
      << listing
      << "A meant change of results is a commit of its own that regenerates "
         "the golden files (tools/scripts/regenerate_golden.sh) and says why.";
}

std::string run_name(const ::testing::TestParamInfo<GoldenRun>& info) {
  std::string name = info.param.case_name + "_" + info.param.command.name;
  std::replace(name.begin(), name.end(), '-', '_');
  return name;
}

INSTANTIATE_TEST_SUITE_P(BundledCases, GoldenTest, ::testing::ValuesIn(golden_runs()), run_name);

}  // namespace
}  // namespace smacfit
