// `smacfit batch` as a user runs it: one result per case and a summary, a bad case recorded and
// the batch going on, the exit status, identical results for any --jobs, resuming by input
// hash, the manifest and globs, and nothing written for a bad command line or manifest.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <nlohmann/json.hpp>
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

// One car braked to one rest item, its speed unknown (tests/data/straight-braking.yaml).
const std::string kBrakingCase = smacfit::testing::test_case_text("straight-braking.yaml");

std::string faster_case() { return replaced(kBrakingCase, "x: 14.0, y: 0.6", "x: 22.0, y: 0.9"); }

std::string bad_case() { return replaced(kBrakingCase, "mass: 1500", "mass: -1500"); }

nlohmann::json read_json(const fs::path& path) { return nlohmann::json::parse(read_file(path)); }

// A result or a summary without the wall times (the only fields that differ between runs) and
// the case paths (which differ between directories).
nlohmann::json comparable(nlohmann::json value) {
  if (value.is_object()) {
    value.erase("wall_seconds");
    value.erase("case");
    for (auto& [key, item] : value.items()) item = comparable(item);
  } else if (value.is_array()) {
    for (auto& item : value) item = comparable(item);
  }
  return value;
}

class BatchCliTest : public CliHarness {
 protected:
  fs::path cases_dir() const { return dir_ / "cases"; }

  void write_cases(const std::vector<std::pair<std::string, std::string>>& cases) const {
    fs::create_directories(cases_dir());
    for (const auto& [name, text] : cases) write_file(cases_dir() / name, text);
  }

  static std::vector<std::string> statuses(const nlohmann::json& summary) {
    std::vector<std::string> out;
    for (const nlohmann::json& c : summary["cases"]) out.push_back(c["status"]);
    return out;
  }
};

TEST_F(BatchCliTest, EveryCaseGetsItsResultAndABadCaseIsRecordedWhileTheBatchGoesOn) {
  write_cases({{"braking.yaml", kBrakingCase},
               {"faster.yaml", faster_case()},
               {"bad.yaml", bad_case()},
               {"notes.txt", "not a case"}});
  const fs::path out = dir_ / "out";
  const CommandResult batch =
      smacfit("batch " + cases_dir().string() + " --out " + out.string() + " --jobs 2");
  EXPECT_EQ(batch.exit_status, 2) << batch.err;
  EXPECT_EQ(batch.err.find("cases ["), std::string::npos) << "no progress bar off a terminal";
  EXPECT_NE(batch.err.find("bad.yaml:5:11: vehicles[0].mass: must be > 0 kg"), std::string::npos)
      << batch.err;

  const nlohmann::json summary = read_json(out / "summary.json");
  EXPECT_EQ(summary["format"], "smacfit-batch/1");
  EXPECT_EQ(summary["exit_status"], 2);
  ASSERT_EQ(summary["cases"].size(), 3u);
  EXPECT_EQ(statuses(summary), (std::vector<std::string>{"bad_input", "converged", "converged"}));
  EXPECT_EQ(summary["cases"][0]["name"], "bad");
  EXPECT_NE(summary["cases"][0]["errors"][0].get<std::string>().find("vehicles[0].mass"),
            std::string::npos);
  EXPECT_FALSE(fs::exists(out / "bad.json"));
  EXPECT_FALSE(fs::exists(out / "bad.html"));

  for (const std::string name : {"braking", "faster"}) {
    const nlohmann::json result = read_json(out / (name + ".json"));
    EXPECT_EQ(result["command"], "fit");
    EXPECT_EQ(result["batch"]["name"], name);
    EXPECT_EQ(result["batch"]["input_sha256"].get<std::string>().size(), 64u);
    EXPECT_TRUE(fs::exists(out / (name + ".html")));
    EXPECT_NE(read_file(out / (name + ".md")).find("# smacfit fit"), std::string::npos);
    // The batch's result is the fit's: `smacfit fit --json` of the same case.
    const fs::path single = dir_ / (name + "-single.json");
    ASSERT_EQ(
        smacfit("fit " + (cases_dir() / (name + ".yaml")).string() + " --json " + single.string())
            .exit_status,
        0);
    nlohmann::json batch_result = result;
    batch_result.erase("batch");
    EXPECT_EQ(comparable(batch_result), comparable(read_json(single)));
  }
  const nlohmann::json& braking = summary["cases"][1];
  EXPECT_EQ(braking["vehicles"][0]["id"], "V1");
  EXPECT_GT(braking["vehicles"][0]["impact_speed"].get<double>(), 10.0);
  EXPECT_GT(braking["vehicles"][0]["impact_speed_sd"].get<double>(), 0.0);
  EXPECT_TRUE(braking["p_value"].is_number());

  const std::string csv = read_file(out / "summary.csv");
  EXPECT_EQ(csv.substr(0, csv.find('\n')),
            "case,name,status,quality,cost,degrees_of_freedom,p_value,vehicle_1,impact_speed_1,"
            "impact_speed_sd_1,crash3_impact_speed_1,wall_seconds,resumed,result,report,error");
  EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), 4);
  const std::string index = read_file(out / "index.html");
  EXPECT_NE(index.find("href=\"braking.html\""), std::string::npos);
  EXPECT_NE(index.find("href=\"faster.html\""), std::string::npos);
  EXPECT_EQ(index.find("href=\"bad.html\""), std::string::npos);
}

TEST_F(BatchCliTest, ResultsAndSummaryAreIdenticalForOneAndTwoJobs) {
  write_cases({{"a.yaml", kBrakingCase}, {"b.yaml", faster_case()}, {"c.yaml", kBrakingCase}});
  const CommandResult one =
      smacfit("batch " + cases_dir().string() + " --out " + (dir_ / "one").string());
  const CommandResult two = smacfit("batch " + cases_dir().string() + " --out " +
                                    (dir_ / "two").string() + " --jobs 2 --threads 2");
  ASSERT_EQ(one.exit_status, 0) << one.err;
  ASSERT_EQ(two.exit_status, 0) << two.err;
  nlohmann::json summary_one = read_json(dir_ / "one" / "summary.json");
  nlohmann::json summary_two = read_json(dir_ / "two" / "summary.json");
  EXPECT_EQ(comparable(summary_one), comparable(summary_two));
  for (const std::string name : {"a", "b", "c"}) {
    nlohmann::json a = read_json(dir_ / "one" / (name + ".json"));
    nlohmann::json b = read_json(dir_ / "two" / (name + ".json"));
    a["run"].erase("threads");
    b["run"].erase("threads");
    EXPECT_EQ(comparable(a), comparable(b)) << name;
  }
}

TEST_F(BatchCliTest, ACaseWhoseResultHasTheSameInputHashIsKept) {
  write_cases({{"braking.yaml", kBrakingCase}, {"faster.yaml", faster_case()}});
  const std::string command = "batch " + cases_dir().string() + " --out " + (dir_ / "out").string();
  ASSERT_EQ(smacfit(command).exit_status, 0);
  const std::string braking = read_file(dir_ / "out" / "braking.json");
  const std::string faster = read_file(dir_ / "out" / "faster.json");

  const CommandResult again = smacfit(command);
  ASSERT_EQ(again.exit_status, 0) << again.err;
  EXPECT_NE(again.out.find("(2 kept from an earlier run)"), std::string::npos) << again.out;
  EXPECT_EQ(read_file(dir_ / "out" / "braking.json"), braking);
  nlohmann::json summary = read_json(dir_ / "out" / "summary.json");
  EXPECT_TRUE(summary["cases"][0]["resumed"].get<bool>());

  // A changed case is fitted again; the other is kept.
  write_file(cases_dir() / "faster.yaml",
             replaced(faster_case(), "x: 22.0, y: 0.9", "x: 21.0, y: 0.9"));
  const CommandResult changed = smacfit(command);
  ASSERT_EQ(changed.exit_status, 0) << changed.err;
  EXPECT_NE(changed.out.find("(1 kept from an earlier run)"), std::string::npos) << changed.out;
  EXPECT_NE(read_file(dir_ / "out" / "faster.json"), faster);
  EXPECT_EQ(read_file(dir_ / "out" / "braking.json"), braking);

  // Other options are another input: every case runs again.
  const CommandResult sampled = smacfit(command + " --monte-carlo 3");
  ASSERT_EQ(sampled.exit_status, 0) << sampled.err;
  EXPECT_EQ(sampled.out.find("kept from an earlier run"), std::string::npos) << sampled.out;
  EXPECT_EQ(read_json(dir_ / "out" / "braking.json")["monte_carlo"]["samples"], 3);

  // A case that has become bad loses its earlier result.
  write_file(cases_dir() / "faster.yaml", bad_case());
  EXPECT_EQ(smacfit(command + " --monte-carlo 3").exit_status, 2);
  EXPECT_FALSE(fs::exists(dir_ / "out" / "faster.json"));
  EXPECT_FALSE(fs::exists(dir_ / "out" / "faster.html"));
  EXPECT_TRUE(fs::exists(dir_ / "out" / "braking.json"));
}

TEST_F(BatchCliTest, AManifestListsCasesWithTheirOwnOptions) {
  write_cases({{"braking.yaml", kBrakingCase}, {"faster.yaml", faster_case()}});
  write_file(dir_ / "manifest.txt",
             "# the cases of a study\n"
             "cases/braking.yaml name=first monte_carlo=4 seed=7\n"
             "\n"
             "cases/faster.yaml   # the defaults\n"
             "cases/braking.yaml name=second optimizer=LN_SBPLX\n");
  const CommandResult batch = smacfit("batch --manifest " + (dir_ / "manifest.txt").string() +
                                      " --out " + (dir_ / "out").string());
  ASSERT_EQ(batch.exit_status, 0) << batch.err;
  const nlohmann::json summary = read_json(dir_ / "out" / "summary.json");
  ASSERT_EQ(summary["cases"].size(), 3u);
  EXPECT_EQ(summary["cases"][0]["name"], "first");
  EXPECT_EQ(summary["cases"][1]["name"], "faster");
  EXPECT_EQ(summary["cases"][2]["name"], "second");
  const nlohmann::json first = read_json(dir_ / "out" / "first.json");
  EXPECT_EQ(first["monte_carlo"]["samples"], 4);
  EXPECT_EQ(first["run"]["random_seed"], 7);
  EXPECT_EQ(read_json(dir_ / "out" / "second.json")["run"]["optimizer"], "LN_SBPLX");
  EXPECT_FALSE(read_json(dir_ / "out" / "faster.json").contains("monte_carlo"));
}

TEST_F(BatchCliTest, ABadManifestOrCommandLineRunsAndWritesNothing) {
  write_cases({{"braking.yaml", kBrakingCase}});
  write_file(dir_ / "manifest.txt",
             "cases/braking.yaml\ncases/braking.yaml name=other monte_carlo=lots\n"
             "cases/missing.yaml\n");
  const fs::path out = dir_ / "out";
  const CommandResult manifest =
      smacfit("batch --manifest " + (dir_ / "manifest.txt").string() + " --out " + out.string());
  EXPECT_EQ(manifest.exit_status, 2);
  EXPECT_NE(manifest.err.find("manifest.txt:2:31: monte_carlo: must be a whole number"),
            std::string::npos)
      << manifest.err;
  EXPECT_NE(manifest.err.find("manifest.txt:3:1: case:"), std::string::npos) << manifest.err;
  EXPECT_NE(manifest.err.find("nothing was run or written"), std::string::npos);
  EXPECT_FALSE(fs::exists(out));

  const CommandResult same_name =
      smacfit("batch " + cases_dir().string() + " " + (cases_dir() / "braking.yaml").string() +
              " --out " + out.string());
  EXPECT_EQ(same_name.exit_status, 2);
  EXPECT_NE(same_name.err.find("would be named \"braking\""), std::string::npos) << same_name.err;
  EXPECT_FALSE(fs::exists(out));

  const CommandResult no_match =
      smacfit("batch '" + (cases_dir() / "*.json").string() + "' --out " + out.string());
  EXPECT_EQ(no_match.exit_status, 2);
  EXPECT_NE(no_match.err.find("no case file matches this pattern"), std::string::npos);
  EXPECT_FALSE(fs::exists(out));
}

TEST_F(BatchCliTest, AGlobSelectsItsCasesInNameOrder) {
  write_cases({{"z-braking.yaml", kBrakingCase},
               {"a-faster.yaml", faster_case()},
               {"other.yml", kBrakingCase}});
  const CommandResult batch = smacfit("batch '" + (cases_dir() / "*-*.yaml").string() + "' --out " +
                                      (dir_ / "out").string());
  ASSERT_EQ(batch.exit_status, 0) << batch.err;
  const nlohmann::json summary = read_json(dir_ / "out" / "summary.json");
  ASSERT_EQ(summary["cases"].size(), 2u);
  EXPECT_EQ(summary["cases"][0]["name"], "a-faster");
  EXPECT_EQ(summary["cases"][1]["name"], "z-braking");
}

}  // namespace
