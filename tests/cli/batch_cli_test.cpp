// `smacfit batch` as a user runs it: one result per case and a summary, a bad case recorded and
// the batch going on, the exit status, identical results for any --jobs, resuming by input
// hash, the manifest and globs, and nothing written for a bad command line or manifest.
#include <fcntl.h>
#include <gtest/gtest.h>
#include <sys/file.h>
#include <sys/resource.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cstdio>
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
using smacfit::testing::smacfit_binary;
using smacfit::testing::write_file;

// One car braked to one rest item, its speed unknown (tests/data/straight-braking.yaml).
const std::string kBrakingCase = smacfit::testing::test_case_text("straight-braking.yaml");

std::string faster_case() { return replaced(kBrakingCase, "x: 14.0, y: 0.6", "x: 22.0, y: 0.9"); }

std::string bad_case() { return replaced(kBrakingCase, "mass: 1500", "mass: -1500"); }

// The braking case written as JSON (a case file may be JSON, which is YAML).
const std::string kJsonCase = R"({"format": "smacfit/1", "name": "straight braking, JSON",
 "vehicles": [{"id": "V1", "mass": 1500, "yaw_inertia": 2500,
   "geometry": {"length": 4.6, "width": 1.8, "cg_to_front": 2.1, "wheelbase": 2.7,
                "cg_to_front_axle": 1.2, "track": 1.5},
   "controls": {"brake": {"all": [[0, 0.8]]}}}],
 "start": {"V1": {"x": 0, "y": 0, "heading": 0, "speed": 10}},
 "simulation": {"max_time": 10},
 "evidence": {"rest": [{"vehicle": "V1", "x": 14.0, "y": 0.6, "heading": 15,
                        "sigma": {"position": 0.3, "heading": 5}}]},
 "fit": {"unknowns": [{"name": "V1.speed", "min": 0, "max": 40}], "starts": 2,
         "model_uncertainty": {"nuisance": "none"}}}
)";

nlohmann::json read_json(const fs::path& path) { return nlohmann::json::parse(read_file(path)); }

void write_json(const fs::path& path, const nlohmann::json& value) {
  write_file(path, value.dump(2) + "\n");
}

// The names of the files in a directory, sorted (hidden ones too).
std::vector<std::string> listing(const fs::path& dir) {
  std::vector<std::string> names;
  for (const fs::directory_entry& entry : fs::directory_iterator(dir)) {
    names.push_back(entry.path().filename().string());
  }
  std::sort(names.begin(), names.end());
  return names;
}

bool contains(const std::string& text, const std::string& part) {
  return text.find(part) != std::string::npos;
}

// The peak resident memory (KiB) of a shell command and of what it runs: a child process runs
// it and reports the largest of its children (getrusage), so no earlier command counts.
long peak_memory_kib(const std::string& command, const fs::path& report) {
  const pid_t child = fork();
  if (child == 0) {
    const int status = std::system(command.c_str());
    rusage usage{};
    getrusage(RUSAGE_CHILDREN, &usage);
    if (FILE* out = std::fopen(report.c_str(), "w")) {
      std::fprintf(out, "%ld %d\n", usage.ru_maxrss, status);
      std::fclose(out);
    }
    _exit(0);
  }
  int ignored = 0;
  waitpid(child, &ignored, 0);
  long kib = -1;
  int status = -1;
  if (FILE* in = std::fopen(report.c_str(), "r")) {
    EXPECT_EQ(std::fscanf(in, "%ld %d", &kib, &status), 2);
    std::fclose(in);
  }
  EXPECT_EQ(status, 0) << command;
  return kib;
}

// A result or a summary without the wall times (the only fields that differ between runs), the
// hashes of the report files (which show the wall time) and the case paths (which differ
// between directories).
nlohmann::json comparable(nlohmann::json value) {
  if (value.is_object()) {
    value.erase("wall_seconds");
    value.erase("md_sha256");
    value.erase("html_sha256");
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

// The summary's CRASH3 columns are `smacfit crash`'s impact speeds for the case (16.44 and
// 9.05 m/s by momentum for the intersection example, whose separation velocities come from the
// trajectory analysis of its rest positions); they were empty.
TEST_F(BatchCliTest, TheSummarysCrash3ColumnsAreTheCrashCommandsAnswer) {
  const std::string text = read_file(smacfit::testing::bundled_case("intersection-synthetic.yaml"));
  write_cases({{"intersection.yaml", replaced(text, "  starts: 16\n", "  starts: 2\n")}});
  const fs::path out = dir_ / "out";
  const CommandResult batch = smacfit("batch " + cases_dir().string() + " --out " + out.string());
  ASSERT_TRUE(batch.exit_status == 0 || batch.exit_status == 3) << batch.err;
  const nlohmann::json summary = read_json(out / "summary.json");
  ASSERT_EQ(summary["cases"].size(), 1u);
  const nlohmann::json& vehicles = summary["cases"][0]["vehicles"];
  ASSERT_EQ(vehicles.size(), 2u);
  EXPECT_NEAR(vehicles[0]["crash3_impact_speed"].get<double>(), 16.44, 0.005);
  EXPECT_NEAR(vehicles[1]["crash3_impact_speed"].get<double>(), 9.05, 0.005);
  const std::string csv = read_file(out / "summary.csv");
  const std::string row = csv.substr(csv.find('\n') + 1);
  EXPECT_NE(row.find(vehicles[0]["crash3_impact_speed"].dump()), std::string::npos) << csv;
  EXPECT_NE(row.find(vehicles[1]["crash3_impact_speed"].dump()), std::string::npos) << csv;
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

// "Never lose the evidence" 2: a JSON case in the output directory was replaced by its result,
// and a rerun read the result as a case, called it bad input and deleted it.
TEST_F(BatchCliTest, AnOutputDirectoryWhereAResultWouldReplaceAnInputIsRefused) {
  write_cases({{"a.yaml", kBrakingCase}, {"b.json", kJsonCase}});
  const std::vector<std::string> before = listing(cases_dir());
  const CommandResult same_dir =
      smacfit("batch " + cases_dir().string() + " --out " + cases_dir().string());
  EXPECT_EQ(same_dir.exit_status, 2) << same_dir.err;
  EXPECT_TRUE(contains(same_dir.err, (cases_dir() / "b.json").string() + ": is the input " +
                                         (cases_dir() / "b.json").string() + " (the same file)"))
      << same_dir.err;
  EXPECT_TRUE(contains(same_dir.err, "is the input directory")) << same_dir.err;
  EXPECT_TRUE(contains(same_dir.err, "nothing was run or written"));

  // The same file through a link to its folder: compared by device and inode, not by name.
  fs::create_directory_symlink(cases_dir(), dir_ / "link");
  const CommandResult linked =
      smacfit("batch " + (cases_dir() / "b.json").string() + " --out " + (dir_ / "link").string());
  EXPECT_EQ(linked.exit_status, 2) << linked.err;
  EXPECT_TRUE(contains(linked.err, (dir_ / "link" / "b.json").string() + ": is the input"))
      << linked.err;
  EXPECT_EQ(listing(cases_dir()), before);
  EXPECT_EQ(read_file(cases_dir() / "b.json"), kJsonCase);

  // Elsewhere, the JSON case is a case like any other, and a rerun keeps both.
  const std::string command = "batch " + cases_dir().string() + " --out " + (dir_ / "out").string();
  ASSERT_EQ(smacfit(command).exit_status, 0);
  const CommandResult again = smacfit(command);
  EXPECT_EQ(again.exit_status, 0) << again.err;
  EXPECT_TRUE(contains(again.out, "(2 kept from an earlier run)")) << again.out;
  EXPECT_EQ(read_file(cases_dir() / "b.json"), kJsonCase);
}

// 4: cases named summary and index had their results overwritten by the batch's own summary and
// index, which linked to the wrong files.
TEST_F(BatchCliTest, ACaseNamedLikeTheBatchsOwnFilesIsRefusedUnlessRenamed) {
  write_cases({{"summary.yaml", kBrakingCase}, {"Index.yaml", faster_case()}});
  const fs::path out = dir_ / "out";
  const CommandResult batch = smacfit("batch " + cases_dir().string() + " --out " + out.string());
  EXPECT_EQ(batch.exit_status, 2);
  EXPECT_TRUE(contains(batch.err,
                       "summary.yaml: its results would be named \"summary\", which "
                       "the batch's own"))
      << batch.err;
  EXPECT_TRUE(contains(batch.err, "Index.yaml: its results would be named \"Index\"")) << batch.err;
  EXPECT_FALSE(fs::exists(out));

  write_file(dir_ / "manifest.txt", "cases/summary.yaml name=INDEX\n");
  const CommandResult reserved =
      smacfit("batch --manifest " + (dir_ / "manifest.txt").string() + " --out " + out.string());
  EXPECT_EQ(reserved.exit_status, 2);
  EXPECT_TRUE(contains(reserved.err, "manifest.txt:1:20: name: its results would be named"))
      << reserved.err;
  EXPECT_FALSE(fs::exists(out));

  write_file(dir_ / "manifest.txt",
             "cases/summary.yaml name=summary-case\ncases/Index.yaml name=index-case\n");
  const CommandResult renamed =
      smacfit("batch --manifest " + (dir_ / "manifest.txt").string() + " --out " + out.string());
  ASSERT_EQ(renamed.exit_status, 0) << renamed.err;
  EXPECT_EQ(read_json(out / "summary-case.json")["batch"]["name"], "summary-case");
  EXPECT_EQ(read_json(out / "summary.json")["format"], "smacfit-batch/1");
  const std::string index = read_file(out / "index.html");
  EXPECT_TRUE(contains(index, "href=\"summary-case.html\"")) << index;
  EXPECT_TRUE(contains(index, "href=\"index-case.html\"")) << index;
}

// 8: a resumed batch trusted a hand-edited kept result ("NaN", "hello", an object as cost reached
// summary.csv, a row of 18 columns under a header of 16), and never rewrote a kept case whose
// .md had been deleted.
TEST_F(BatchCliTest, AKeptResultIsCheckedBeforeItIsTrusted) {
  write_cases({{"a.yaml", kBrakingCase},
               {"b.yaml", kBrakingCase},
               {"c.yaml", kBrakingCase},
               {"d.yaml", kBrakingCase},
               {"e.yaml", kBrakingCase},
               {"f.yaml", kBrakingCase},
               {"g.yaml", kBrakingCase}});
  const fs::path out = dir_ / "out";
  const std::string command = "batch " + cases_dir().string() + " --out " + out.string();
  ASSERT_EQ(smacfit(command).exit_status, 0);
  const std::vector<std::pair<std::string, nlohmann::json>> edits = {
      {"a", "NaN"}, {"b", "hello"}, {"c", {{"x", 1}, {"y", 2}}}};
  for (const auto& [name, cost] : edits) {
    nlohmann::json result = read_json(out / (name + ".json"));
    result["cost"] = cost;
    write_json(out / (name + ".json"), result);
  }
  nlohmann::json d = read_json(out / "d.json");
  d["vehicles"][0]["impact_speed"] = "fast";
  write_json(out / "d.json", d);
  fs::remove(out / "e.md");
  write_file(out / "f.html", read_file(out / "f.html") + "<p>edited</p>\n");

  const CommandResult again = smacfit(command);
  ASSERT_EQ(again.exit_status, 0) << again.err;
  EXPECT_TRUE(contains(again.out, "(1 kept from an earlier run)")) << again.out;
  EXPECT_TRUE(contains(again.err, (out / "a.json").string() +
                                      ": the kept result is not trusted: cost: not a finite "
                                      "number; the case was fitted again"))
      << again.err;
  EXPECT_TRUE(contains(again.err, "vehicles[0].impact_speed: not a finite number")) << again.err;
  EXPECT_TRUE(contains(again.err, "e.md is missing")) << again.err;
  EXPECT_TRUE(contains(again.err, "f.html is not as this batch wrote it")) << again.err;
  const nlohmann::json summary = read_json(out / "summary.json");
  for (int i = 0; i < 6; ++i) {
    EXPECT_FALSE(summary["cases"][i]["resumed"].get<bool>()) << i;
    EXPECT_TRUE(summary["cases"][i]["cost"].is_number()) << i;
    EXPECT_TRUE(contains(summary["cases"][i]["notes"][0].get<std::string>(), "not trusted"));
  }
  EXPECT_TRUE(summary["cases"][6]["resumed"].get<bool>());
  for (const std::string name : {"a", "b", "c"}) {
    EXPECT_TRUE(read_json(out / (name + ".json"))["cost"].is_number()) << name;
  }
  EXPECT_TRUE(fs::exists(out / "e.md"));
  EXPECT_FALSE(contains(read_file(out / "f.html"), "<p>edited</p>"));
  std::istringstream csv(read_file(out / "summary.csv"));
  std::string row;
  while (std::getline(csv, row)) EXPECT_EQ(std::count(row.begin(), row.end(), ','), 15) << row;
}

// 2 (its other half): a failed case's earlier files were removed whoever had written them.
TEST_F(BatchCliTest, OnlyFilesThisBatchWroteAreReplacedOrRemoved) {
  write_cases({{"braking.yaml", kBrakingCase}, {"faster.yaml", faster_case()}});
  const fs::path out = dir_ / "out";
  fs::create_directories(out);
  write_file(out / "faster.json", "{\"my\": \"own notes\"}\n");
  const std::string command = "batch " + cases_dir().string() + " --out " + out.string();
  const CommandResult foreign = smacfit(command);
  EXPECT_EQ(foreign.exit_status, 2);
  EXPECT_TRUE(
      contains(foreign.err, (out / "faster.json").string() + ": is there and is not this batch's"))
      << foreign.err;
  EXPECT_EQ(read_file(out / "faster.json"), "{\"my\": \"own notes\"}\n");
  EXPECT_EQ(listing(out), std::vector<std::string>{"faster.json"});

  fs::remove(out / "faster.json");
  ASSERT_EQ(smacfit(command).exit_status, 0);
  write_file(out / "braking.md", read_file(out / "braking.md") + "\nReviewed by hand.\n");
  write_file(cases_dir() / "braking.yaml", bad_case());
  const CommandResult failed = smacfit(command);
  EXPECT_EQ(failed.exit_status, 2);
  EXPECT_FALSE(fs::exists(out / "braking.json"));
  EXPECT_FALSE(fs::exists(out / "braking.html"));
  EXPECT_TRUE(contains(read_file(out / "braking.md"), "Reviewed by hand."));
  EXPECT_TRUE(contains(
      failed.err, (out / "braking.md").string() + ": left in place: not as this batch wrote it"))
      << failed.err;
}

// 16: `kill -KILL` mid-batch left its hidden temporary files forever.
TEST_F(BatchCliTest, TheTemporaryFilesOfAKilledRunAreSweptAtTheNextStart) {
  write_cases({{"braking.yaml", kBrakingCase}});
  const fs::path out = dir_ / "out";
  const std::string command = "batch " + cases_dir().string() + " --out " + out.string();
  ASSERT_EQ(smacfit(command).exit_status, 0);
  // What a run killed while it wrote leaves (tools/cli/output_files.cpp names them so).
  for (const std::string name : {".braking.json.smacfit-Ab12Cd", ".braking.html.smacfit-x9Y8z7",
                                 ".summary.csv.smacfit-QQQQQQ", ".other.json.smacfit-Ab12Cd",
                                 ".braking.json.smacfit-short", "braking.json.smacfit-Ab12Cd"}) {
    write_file(out / name, "partial");
  }
  const CommandResult again = smacfit(command);
  ASSERT_EQ(again.exit_status, 0) << again.err;
  EXPECT_TRUE(contains(again.err, "removed 3 temporary files of an interrupted run")) << again.err;
  EXPECT_EQ(listing(out),
            (std::vector<std::string>{".braking.json.smacfit-short", ".other.json.smacfit-Ab12Cd",
                                      "braking.html", "braking.json", "braking.json.smacfit-Ab12Cd",
                                      "braking.md", "index.html", "summary.csv", "summary.json"}));
}

// 15: a bad optimizer, in the manifest or on the command line, and a repeated option on a
// manifest line: the batch ran and marked every case bad input, unlocated, or took the last.
TEST_F(BatchCliTest, ABadOptimizerOrARepeatedOptionIsRefusedBeforeAnyCaseRuns) {
  write_cases({{"braking.yaml", kBrakingCase}});
  write_file(dir_ / "manifest.txt",
             "cases/braking.yaml optimizer=LN_NOPE\n"
             "cases/braking.yaml name=two seed=1 name=three seed=2\n");
  const fs::path out = dir_ / "out";
  const CommandResult manifest =
      smacfit("batch --manifest " + (dir_ / "manifest.txt").string() + " --out " + out.string());
  EXPECT_EQ(manifest.exit_status, 2);
  EXPECT_TRUE(contains(manifest.err,
                       "manifest.txt:1:20: optimizer: unknown optimizer 'LN_NOPE'; "
                       "expected one of auto,"))
      << manifest.err;
  EXPECT_TRUE(contains(manifest.err,
                       "manifest.txt:2:36: name: given twice on this line (first at column 20)"))
      << manifest.err;
  EXPECT_TRUE(contains(manifest.err,
                       "manifest.txt:2:47: seed: given twice on this line (first at column 29)"))
      << manifest.err;
  EXPECT_FALSE(fs::exists(out));

  const CommandResult command_line =
      smacfit("batch " + cases_dir().string() + " --out " + out.string() + " --optimizer LN_NOPE");
  EXPECT_EQ(command_line.exit_status, 2);
  EXPECT_TRUE(contains(command_line.err, "--optimizer: unknown optimizer 'LN_NOPE'"))
      << command_line.err;
  EXPECT_FALSE(fs::exists(out));
}

// 10: the memory of a batch grew with its cases, each kept case's whole result held to the end
// (about 760 MB for 1,000 kept cases); now only its summary entry is.
TEST_F(BatchCliTest, TheMemoryOfAResumedBatchDoesNotGrowWithItsCases) {
  write_cases({{"c0.yaml", kBrakingCase}});
  const fs::path out = dir_ / "out";
  ASSERT_EQ(smacfit("batch " + cases_dir().string() + " --out " + out.string()).exit_status, 0);
  // Copies of the case and of its result under other names: the same input hash, so kept.
  constexpr int kCases = 300;
  const nlohmann::json result = read_json(out / "c0.json");
  for (int i = 1; i < kCases; ++i) {
    const std::string name = "c" + std::to_string(i);
    write_file(cases_dir() / (name + ".yaml"), kBrakingCase);
    nlohmann::json copy = result;
    copy["batch"]["name"] = name;
    write_json(out / (name + ".json"), copy);
    fs::copy_file(out / "c0.md", out / (name + ".md"));
    fs::copy_file(out / "c0.html", out / (name + ".html"));
  }
  const std::string quiet = " >/dev/null 2>&1";
  const long one =
      peak_memory_kib(smacfit_binary() + " batch " + (cases_dir() / "c0.yaml").string() +
                          " --out " + out.string() + quiet,
                      dir_ / "rss-one.txt");
  const long all = peak_memory_kib(
      smacfit_binary() + " batch " + cases_dir().string() + " --out " + out.string() + quiet,
      dir_ / "rss-all.txt");
  EXPECT_EQ(read_json(out / "summary.json")["cases"].size(), static_cast<std::size_t>(kCases));
  EXPECT_EQ(read_json(out / "summary.json")["cases"][kCases - 1]["resumed"], true);
  // Holding each result (0.2 MB of this small case in memory) added 57 MB here.
  EXPECT_LT(all - one, 15 * 1024) << "peak " << one << " KiB for one case, " << all << " KiB for "
                                  << kCases;
}

// Two batches writing into one directory would replace each other's files and sweep each other's
// temporary files: the second is refused while the first holds the directory.
TEST_F(BatchCliTest, ASecondBatchIntoTheSameDirectoryIsRefusedWhileTheFirstRuns) {
  write_cases({{"braking.yaml", kBrakingCase}});
  const fs::path out = dir_ / "out";
  fs::create_directories(out);
  const int held = open(out.c_str(), O_RDONLY | O_DIRECTORY);
  ASSERT_GE(held, 0);
  ASSERT_EQ(flock(held, LOCK_EX | LOCK_NB), 0);  // as a running batch holds it
  const CommandResult second = smacfit("batch " + cases_dir().string() + " --out " + out.string());
  close(held);
  EXPECT_EQ(second.exit_status, 2);
  EXPECT_TRUE(contains(second.err, "another smacfit batch is writing into this directory"))
      << second.err;
  EXPECT_TRUE(listing(out).empty());
}

// 9: a batch had no per-case time limit, so one case stalled the batch.
TEST_F(BatchCliTest, ACaseThatReachesTheTimeoutIsRecordedAsNotConvergedAndTheBatchGoesOn) {
  // 1000 starts take seconds; the quick case, milliseconds.
  write_cases({{"quick.yaml", kBrakingCase},
               {"slow.yaml", replaced(kBrakingCase, "starts: 2", "starts: 1000")}});
  const fs::path out = dir_ / "out";
  const std::string command = "batch " + cases_dir().string() + " --out " + out.string();
  const CommandResult batch = smacfit(command + " --timeout 0.2");
  EXPECT_EQ(batch.exit_status, 3) << batch.err;
  const nlohmann::json slow = read_json(out / "slow.json");
  EXPECT_EQ(slow["status"], "not_converged");
  EXPECT_TRUE(contains(slow["stopped_by"].get<std::string>(), "0.2 s of wall-clock time"))
      << slow["stopped_by"];
  EXPECT_EQ(slow["batch"]["timeout_seconds"], 0.2);
  EXPECT_TRUE(contains(read_file(out / "slow.md"), "stopped before converging"));
  const nlohmann::json summary = read_json(out / "summary.json");
  EXPECT_EQ(statuses(summary), (std::vector<std::string>{"converged", "not_converged"}));
  EXPECT_TRUE(summary["cases"][0]["stopped_by"].is_null());
  EXPECT_EQ(summary["cases"][1]["stopped_by"], slow["stopped_by"]);
  EXPECT_TRUE(contains(batch.out, "stopped: the run reached its limit")) << batch.out;

  // The same command keeps the stopped result; another --timeout fits it again.
  const CommandResult again = smacfit(command + " --timeout 0.2");
  EXPECT_EQ(again.exit_status, 3);
  EXPECT_TRUE(contains(again.out, "(2 kept from an earlier run)")) << again.out;
  const CommandResult longer = smacfit(command + " --timeout 0.25");
  EXPECT_EQ(longer.exit_status, 3);
  EXPECT_TRUE(contains(longer.out, "(1 kept from an earlier run)")) << longer.out;
  EXPECT_TRUE(contains(longer.err, "under --timeout 0.2 s; this run has --timeout 0.25 s"))
      << longer.err;

  const CommandResult bad = smacfit(command + " --timeout -1");
  EXPECT_EQ(bad.exit_status, 2);
  EXPECT_TRUE(contains(bad.err, "--timeout -1: must be 0.001 to 604800 s")) << bad.err;
}

// "Never lose the evidence" 14: `--manifest FIFO` waited for a writer forever; a manifest of
// any size and a line of any length were read whole.
TEST_F(BatchCliTest, AManifestThatIsNotARegularFileOrTooLargeIsRefusedUnread) {
  const fs::path fifo = dir_ / "manifest.fifo";
  ASSERT_EQ(mkfifo(fifo.c_str(), 0600), 0);
  const fs::path out = dir_ / "out";
  const fs::path err = dir_ / "fifo.err";
  // `timeout` ends a run that blocks (status 124): the refusal must come at once.
  const int status = smacfit::testing::run_command(
      "timeout 10 " + smacfit_binary() + " batch --manifest " + fifo.string() + " --out " +
      out.string() + " 2>" + err.string() + " </dev/null");
  EXPECT_EQ(status, 2);
  EXPECT_TRUE(contains(read_file(err), fifo.string() +
                                           ": not a regular file (a pipe); a manifest is read "
                                           "from a file"))
      << read_file(err);
  const CommandResult directory =
      smacfit("batch --manifest " + dir_.string() + " --out " + out.string());
  EXPECT_EQ(directory.exit_status, 2);
  EXPECT_TRUE(contains(directory.err, "not a regular file (a directory)")) << directory.err;
  // A case the manifest lists is named for what it is, not called missing.
  write_file(dir_ / "lists-a-pipe.txt", fifo.string() + "\n");
  const CommandResult listed = smacfit("batch --manifest " + (dir_ / "lists-a-pipe.txt").string() +
                                       " --out " + out.string() + " </dev/null");
  EXPECT_EQ(listed.exit_status, 2);
  EXPECT_TRUE(contains(
      listed.err, "lists-a-pipe.txt:1:1: case: " + fifo.string() + ": a pipe, not a case file"))
      << listed.err;

  const fs::path huge = dir_ / "huge.txt";
  write_file(huge, "");
  fs::resize_file(huge, (17u << 20));  // sparse: refused by its size, never read
  const CommandResult large =
      smacfit("batch --manifest " + huge.string() + " --out " + out.string());
  EXPECT_EQ(large.exit_status, 2);
  EXPECT_TRUE(contains(large.err,
                       "huge.txt: the manifest has 17,825,792 bytes, more than the 16 MiB "
                       "(16,777,216 bytes) a manifest may have"))
      << large.err;

  write_cases({{"braking.yaml", kBrakingCase}});
  write_file(dir_ / "manifest.txt", "cases/braking.yaml\n" + std::string(70000, 'a') + "\n");
  const CommandResult long_line =
      smacfit("batch --manifest " + (dir_ / "manifest.txt").string() + " --out " + out.string());
  EXPECT_EQ(long_line.exit_status, 2);
  EXPECT_TRUE(contains(long_line.err,
                       "manifest.txt:2: the line has 70,000 bytes, more than the 64 KiB (65,536 "
                       "bytes) a manifest line may have"))
      << long_line.err;
  EXPECT_FALSE(fs::exists(out));
}

// 14: an ESC in a manifest word reached the terminal raw in "unknown option" and "no such case
// file"; bytes that are not UTF-8 were taken as a path.
TEST_F(BatchCliTest, ControlCharactersAndInvalidUtf8InAManifestAreRefusedLocated) {
  write_cases({{"braking.yaml", kBrakingCase}});
  write_file(dir_ / "manifest.txt",
             "cases/braking.yaml\n"
             "cases/braking.yaml \x1b]0;owned\x07=1\n"
             "cases/\x1b[31mmissing.yaml\n"
             "cases/braking.yaml  # a comment \x7f\n"
             "cases/braking.yaml name=c1\xc2\x9b\n"
             "cases/br\xff"
             "aking.yaml\n"
             "cases/braking.yaml name=crlf\r\n");
  const fs::path out = dir_ / "out";
  const CommandResult manifest =
      smacfit("batch --manifest " + (dir_ / "manifest.txt").string() + " --out " + out.string());
  EXPECT_EQ(manifest.exit_status, 2);
  const std::string advice = "; a manifest may hold no control characters (only tabs)";
  EXPECT_TRUE(contains(manifest.err, "manifest.txt:2:20: the control character U+001B" + advice))
      << manifest.err;
  EXPECT_TRUE(contains(manifest.err, "manifest.txt:3:7: the control character U+001B" + advice));
  EXPECT_TRUE(contains(manifest.err, "manifest.txt:4:33: the control character U+007F" + advice));
  EXPECT_TRUE(contains(manifest.err, "manifest.txt:5:27: the control character U+009B" + advice));
  EXPECT_TRUE(contains(manifest.err,
                       "manifest.txt:6:9: the manifest is not valid UTF-8 (byte 0xFF here); save "
                       "it as UTF-8"));
  EXPECT_FALSE(contains(manifest.err, "manifest.txt:7:")) << manifest.err;  // CR LF is a break
  for (const char raw : {'\x1b', '\x07', '\x7f', '\xff', '\x9b'}) {
    EXPECT_EQ(manifest.err.find(raw), std::string::npos) << static_cast<int>(raw);
  }
  EXPECT_FALSE(fs::exists(out));

  // A case file named with an ESC, from a directory: its name is shown escaped.
  write_cases({{"a\x1b[31m.yaml", kBrakingCase}});
  const CommandResult directory =
      smacfit("batch " + cases_dir().string() + " --out " + out.string());
  EXPECT_EQ(directory.exit_status, 2);
  EXPECT_TRUE(contains(directory.err, "a\\x1B[31m.yaml: its name is not usable")) << directory.err;
  EXPECT_EQ(directory.err.find('\x1b'), std::string::npos) << directory.err;
}

// A manifest of many bad lines lists at most limits::kMaxProblems of them, and counts the rest.
TEST_F(BatchCliTest, AManifestListsAtMostAThousandProblems) {
  std::string text;
  for (int i = 0; i < 1500; ++i) text += "missing.yaml\n";
  write_file(dir_ / "manifest.txt", text);
  const fs::path out = dir_ / "out";
  const CommandResult manifest =
      smacfit("batch --manifest " + (dir_ / "manifest.txt").string() + " --out " + out.string());
  EXPECT_EQ(manifest.exit_status, 2);
  EXPECT_TRUE(contains(manifest.err, "manifest.txt:1000:1: case:")) << manifest.err;
  EXPECT_FALSE(contains(manifest.err, "manifest.txt:1001:1: case:"));
  EXPECT_TRUE(contains(manifest.err,
                       "manifest.txt:1001:1: and 500 more problems from here on, not listed (at "
                       "most 1000 are)"))
      << manifest.err.substr(manifest.err.size() - std::min<std::size_t>(manifest.err.size(), 500));
  EXPECT_FALSE(fs::exists(out));
}

// probe 32, 1: a case whose survey is one of the batch's outputs (`site: {survey:
// ../out1/summary.csv}`) had the survey replaced by the summary; a case with other problems too
// (it fails, and the summary is still written).
TEST_F(BatchCliTest, ACaseWhoseSurveyIsAnOutputOfTheBatchIsRefused) {
  write_cases({{"a.yaml", kBrakingCase}});
  const fs::path out = dir_ / "out";
  ASSERT_EQ(smacfit("batch " + cases_dir().string() + " --out " + out.string()).exit_status, 0);
  const std::string summary = read_file(out / "summary.csv");
  const std::vector<std::string> before = listing(out);
  write_cases({{"s.yaml", kBrakingCase + "site: {survey: ../out/summary.csv}\n"},
               {"t.yaml", bad_case() + "site:\n  survey: {file: ../out/a.md}\n"}});
  const CommandResult batch = smacfit("batch " + cases_dir().string() + " --out " + out.string());
  EXPECT_EQ(batch.exit_status, 2) << batch.err;
  EXPECT_TRUE(contains(batch.err, (cases_dir() / "s.yaml").string() + ":23:16: site.survey: " +
                                      (cases_dir() / "../out/summary.csv").string() +
                                      " is the batch's output " + (out / "summary.csv").string() +
                                      " (the same file), which the batch would replace; an input "
                                      "is never overwritten"))
      << batch.err;
  EXPECT_TRUE(contains(batch.err, (cases_dir() / "t.yaml").string() + ":24:18: site.survey.file: " +
                                      (cases_dir() / "../out/a.md").string() +
                                      " is the batch's output " + (out / "a.md").string()))
      << batch.err;
  EXPECT_TRUE(contains(batch.err, "nothing was run or written")) << batch.err;
  EXPECT_EQ(read_file(out / "summary.csv"), summary);
  EXPECT_EQ(listing(out), before);
}

// probe 32, 5: a directory's `.yaml` entry that is a FIFO, a dangling link, a link to a device or
// a directory was skipped, and its case silently dropped out of the study.
TEST_F(BatchCliTest, ACaseEntryThatIsNoRegularFileIsAnError) {
  write_cases({{"a.yaml", kBrakingCase}});
  ASSERT_EQ(mkfifo((cases_dir() / "pipe.yaml").c_str(), 0600), 0);
  fs::create_symlink("gone.yaml", cases_dir() / "dangling.yaml");
  fs::create_symlink("/dev/null", cases_dir() / "null.yaml");
  fs::create_directories(cases_dir() / "dir.yaml");
  fs::create_directories(cases_dir() / "notes");  // no case's name: not a case
  const fs::path out = dir_ / "out";
  for (const std::string& input : {cases_dir().string(), "'" + cases_dir().string() + "/*'"}) {
    const CommandResult batch = smacfit("batch " + input + " --out " + out.string());
    EXPECT_EQ(batch.exit_status, 2) << input;
    const std::string dir = cases_dir().string() + "/";
    EXPECT_TRUE(contains(batch.err, dir + "pipe.yaml: a pipe, not a case file")) << batch.err;
    EXPECT_TRUE(contains(batch.err,
                         dir + "dangling.yaml: a symbolic link to gone.yaml, which does not exist"))
        << batch.err;
    EXPECT_TRUE(contains(batch.err, dir + "null.yaml: a symbolic link to /dev/null, which is a "
                                          "character device, not a case file"))
        << batch.err;
    EXPECT_TRUE(contains(batch.err, dir + "dir.yaml: a directory, not a case file")) << batch.err;
    EXPECT_FALSE(contains(batch.err, "notes")) << batch.err;
    EXPECT_TRUE(contains(batch.err, "nothing was run or written")) << batch.err;
    EXPECT_FALSE(fs::exists(out)) << input;
  }
}

// probe 32, 4: `--out FILE` and `--out /dev/null` said "cannot create the output directory",
// without a reason; `--out ''` that the directory is required.
TEST_F(BatchCliTest, AnOutputDirectoryThatCannotBeMadeSaysWhy) {
  write_cases({{"a.yaml", kBrakingCase}});
  write_file(dir_ / "file", "mine\n");
  const std::vector<std::pair<std::string, std::string>> refused = {
      {(dir_ / "file").string(),
       "cannot create the output directory: it exists and is not a "
       "folder (a file)"},
      {"/dev/null",
       "cannot create the output directory: it exists and is not a folder (a "
       "character device)"},
  };
  for (const auto& [out, message] : refused) {
    const CommandResult batch = smacfit("batch " + cases_dir().string() + " --out " + out);
    EXPECT_EQ(batch.exit_status, 2) << out;
    EXPECT_TRUE(contains(batch.err, "--out " + out + ": " + message)) << batch.err;
  }
  EXPECT_EQ(read_file(dir_ / "file"), "mine\n");
  const CommandResult empty = smacfit("batch " + cases_dir().string() + " --out ''");
  EXPECT_EQ(empty.exit_status, 2);
  EXPECT_TRUE(contains(empty.err, "--out: an empty path")) << empty.err;
}

}  // namespace
