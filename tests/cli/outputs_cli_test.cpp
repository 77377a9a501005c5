// Where a command's outputs go (tools/cli/outputs.md): never over a file the case reads (its
// survey too), never over a symbolic link (the file it names is written, the link stays), through
// an open descriptor, a device or a FIFO as a stream without waiting for a reader that is not
// there, and every path that cannot be written refused by its option before any work.
#include <fcntl.h>
#include <gtest/gtest.h>
#include <poll.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>
#include <thread>
#include <vector>

#include "tests/support/cli_harness.h"

namespace {

namespace fs = std::filesystem;

using smacfit::testing::CliHarness;
using smacfit::testing::CommandResult;
using smacfit::testing::read_file;
using smacfit::testing::replaced;
using smacfit::testing::write_file;

const std::string kSurvey = "x,y,code\n0,-2,EP\n20,-2,EP\n0,2,EP2\n20,2,EP2\n";

bool contains(const std::string& text, const std::string& part) {
  return text.find(part) != std::string::npos;
}

class OutputsCliTest : public CliHarness {
 protected:
  // One car braked to one rest item, its speed unknown, with `site` appended when given.
  std::string write_case(const std::string& site = "", const std::string& name = "c.yaml") const {
    std::string text = smacfit::testing::test_case_text("straight-braking.yaml");
    text = replaced(text, "starts: 2", "starts: 1");
    write_file(dir_ / name, text + site);
    return (dir_ / name).string();
  }

  // smacfit in the test directory, stopped after 20 s (a command that waits on a FIFO would
  // otherwise never end).
  CommandResult in_dir(const std::string& arguments) const {
    CommandResult result;
    const fs::path out = dir_ / "stdout.txt";
    const fs::path err = dir_ / "stderr.txt";
    result.exit_status = smacfit::testing::run_command(
        "cd '" + dir_.string() + "' && timeout 20 " + smacfit::testing::smacfit_binary() + " " +
        arguments + " >" + out.string() + " 2>" + err.string() + " </dev/null");
    result.out = read_file(out);
    result.err = read_file(err);
    return result;
  }
};

// probe 32, 1: `fit case.yaml --json survey.csv` replaced the case's survey with the result;
// so did every other output option of every command.
TEST_F(OutputsCliTest, NoOutputReplacesTheCasesSurvey) {
  write_file(dir_ / "survey.csv", kSurvey);
  write_case("site: {survey: survey.csv}\n");
  write_case("site:\n  survey: {file: survey.csv, unit: m}\n", "m.yaml");
  fs::create_symlink("survey.csv", dir_ / "link.csv");
  fs::create_hard_link(dir_ / "survey.csv", dir_ / "hard.csv");
  const std::vector<std::string> commands = {
      "fit c.yaml --json survey.csv",
      "fit c.yaml --report ./survey.csv",
      "fit c.yaml --svg link.csv",
      "fit c.yaml --html hard.csv",
      "fit c.yaml --posterior 2 --chain survey.csv",
      "simulate c.yaml --json survey.csv",
      "simulate c.yaml --trace survey.csv",
      "simulate c.yaml --html survey.csv",
      "check c.yaml --json survey.csv",
      "crash c.yaml --json survey.csv",
      "check m.yaml --json survey.csv",
  };
  for (const std::string& command : commands) {
    const CommandResult r = in_dir(command);
    EXPECT_EQ(r.exit_status, 2) << command << "\n" << r.err;
    EXPECT_TRUE(contains(r.err, "site.survey")) << command << "\n" << r.err;
    EXPECT_TRUE(contains(r.err, "an input is never overwritten")) << command << "\n" << r.err;
    EXPECT_TRUE(contains(r.err, "nothing was run or written")) << command;
    EXPECT_EQ(r.out, "") << command;
    EXPECT_EQ(read_file(dir_ / "survey.csv"), kSurvey) << command;
  }
  // Located at the field that names the survey, and naming the option.
  const CommandResult located = in_dir("fit c.yaml --json survey.csv");
  EXPECT_TRUE(contains(located.err,
                       "c.yaml:23:16: site.survey: --json survey.csv would overwrite survey.csv, "
                       "the file this field names, which the command reads"))
      << located.err;
  const CommandResult map = in_dir("check m.yaml --json survey.csv");
  EXPECT_TRUE(contains(map.err, "m.yaml:24:18: site.survey.file: --json survey.csv")) << map.err;
  // Another file beside it is written as ever.
  const CommandResult ok = in_dir("check c.yaml --json checked.json");
  EXPECT_EQ(ok.exit_status, 0) << ok.err;
  EXPECT_TRUE(nlohmann::json::accept(read_file(dir_ / "checked.json")));
}

// probe 32, 2: the link was replaced by a regular file (the temporary file renamed over it).
TEST_F(OutputsCliTest, ASymbolicLinkIsWrittenAtTheFileItNamesAndStays) {
  write_case();
  fs::create_directories(dir_ / "other");
  write_file(dir_ / "other" / "real.json", "old\n");
  fs::create_symlink("other/real.json", dir_ / "out.json");
  const CommandResult r = in_dir("simulate c.yaml --json out.json");
  ASSERT_EQ(r.exit_status, 0) << r.err;
  EXPECT_TRUE(fs::is_symlink(dir_ / "out.json"));
  EXPECT_EQ(fs::read_symlink(dir_ / "out.json"), "other/real.json");
  EXPECT_TRUE(nlohmann::json::accept(read_file(dir_ / "other" / "real.json")));
  EXPECT_EQ(std::vector<fs::path>(fs::directory_iterator(dir_ / "other"), {}).size(), 1u);

  // A dangling link: the file is created where it points, when that folder is there.
  fs::create_symlink("other/new.svg", dir_ / "new.svg");
  const CommandResult dangling = in_dir("simulate c.yaml --svg new.svg");
  ASSERT_EQ(dangling.exit_status, 0) << dangling.err;
  EXPECT_TRUE(fs::is_symlink(dir_ / "new.svg"));
  EXPECT_TRUE(contains(read_file(dir_ / "other" / "new.svg"), "</svg>"));
  // ... and refused before any work when it is not.
  fs::create_symlink("nowhere/x.json", dir_ / "lost.json");
  const CommandResult lost = in_dir("simulate c.yaml --json lost.json");
  EXPECT_EQ(lost.exit_status, 2);
  EXPECT_TRUE(contains(lost.err,
                       "--json lost.json: cannot create the file: it is a symbolic "
                       "link to " +
                           (dir_ / "nowhere" / "x.json").string() + ", whose folder " +
                           (dir_ / "nowhere").string() + " does not exist"))
      << lost.err;
  EXPECT_EQ(lost.out, "");
  EXPECT_FALSE(fs::exists(dir_ / "nowhere"));
  EXPECT_TRUE(fs::is_symlink(dir_ / "lost.json"));

  // A link to the case is the case.
  fs::create_symlink("c.yaml", dir_ / "case-link.json");
  const std::string before = read_file(dir_ / "c.yaml");
  const CommandResult onto_case = in_dir("simulate c.yaml --json case-link.json");
  EXPECT_EQ(onto_case.exit_status, 2);
  EXPECT_TRUE(contains(onto_case.err, "an input is never overwritten")) << onto_case.err;
  EXPECT_EQ(read_file(dir_ / "c.yaml"), before);
}

// probe 32, 2: `ln -s /proc/self/fd/1 mystdout; smacfit simulate c.yaml --json mystdout > log`
// replaced the link by a file (and once the system's /dev/stdout); /proc/self/fd/1 itself could
// not be written (its temporary file in /proc).
TEST_F(OutputsCliTest, AnOpenDescriptorIsWrittenThroughAsAStream) {
  write_case();
  fs::create_symlink("/proc/self/fd/1", dir_ / "mystdout");
  for (const char* output : {"mystdout", "/proc/self/fd/1", "/dev/fd/1"}) {
    const CommandResult r = in_dir(std::string("simulate c.yaml --json ") + output);
    ASSERT_EQ(r.exit_status, 0) << output << ": " << r.err;
    EXPECT_TRUE(fs::is_symlink(dir_ / "mystdout"));
    EXPECT_EQ(fs::read_symlink(dir_ / "mystdout"), "/proc/self/fd/1");
    // The result, then the printed summary after it, in one stream.
    const std::size_t summary = r.out.find("smacfit simulate:");
    ASSERT_NE(summary, std::string::npos) << output << ": " << r.out.substr(0, 200);
    EXPECT_TRUE(nlohmann::json::accept(r.out.substr(0, summary))) << output;
  }
  // Written to stderr; a descriptor that is not open is refused.
  const CommandResult err = in_dir("check c.yaml --json /dev/fd/2");
  EXPECT_EQ(err.exit_status, 0);
  EXPECT_TRUE(nlohmann::json::accept(err.err)) << err.err.substr(0, 200);
  const CommandResult closed = in_dir("check c.yaml --json /proc/self/fd/9");
  EXPECT_EQ(closed.exit_status, 2);
  EXPECT_TRUE(contains(closed.err,
                       "--json /proc/self/fd/9: names the file descriptor 9, which "
                       "is not open"))
      << closed.err;
}

// probe 32, 3: `mkfifo ff; smacfit check c.yaml --json ff` waited for ever for a reader.
TEST_F(OutputsCliTest, AFifoThatNoProcessReadsIsRefusedAtOnce) {
  write_case();
  ASSERT_EQ(mkfifo((dir_ / "ff").c_str(), 0600), 0);
  for (const char* command :
       {"check c.yaml --json ff", "simulate c.yaml --json ff", "fit c.yaml --svg ff"}) {
    const auto started = std::chrono::steady_clock::now();
    const CommandResult r = in_dir(command);
    EXPECT_LT(std::chrono::steady_clock::now() - started, std::chrono::seconds(5)) << command;
    EXPECT_EQ(r.exit_status, 2) << command;
    EXPECT_TRUE(contains(r.err, "ff: a FIFO that no process reads")) << command << ": " << r.err;
    EXPECT_TRUE(contains(r.err, "nothing was run or written")) << command;
    EXPECT_EQ(r.out, "") << command;
  }
  // With a reader, written through to it. (The check result fits in the pipe's buffer, so the
  // reader can wait until the command has ended.)
  const int reader = open((dir_ / "ff").c_str(), O_RDONLY | O_NONBLOCK | O_CLOEXEC);
  ASSERT_GE(reader, 0);
  const CommandResult read = in_dir("check c.yaml --json ff");
  EXPECT_EQ(read.exit_status, 0) << read.err;
  std::string received;
  char buffer[4096];
  for (ssize_t got; (got = ::read(reader, buffer, sizeof buffer)) > 0;) {
    received.append(buffer, static_cast<std::size_t>(got));
  }
  close(reader);
  EXPECT_TRUE(nlohmann::json::accept(received)) << received.substr(0, 200);
  EXPECT_EQ(fs::status(dir_ / "ff").type(), fs::file_type::fifo);
}

// A reader that goes away while a stream is written: the write fails (EPIPE) with exit 2 and
// nothing is written, instead of SIGPIPE ending the program with its temporary files left.
TEST_F(OutputsCliTest, AFifoReaderThatGoesAwayFailsTheWriteAndLeavesNoTemporaries) {
  write_case();
  ASSERT_EQ(mkfifo((dir_ / "ff").c_str(), 0600), 0);
  const int reader = open((dir_ / "ff").c_str(), O_RDONLY | O_NONBLOCK | O_CLOEXEC);
  ASSERT_GE(reader, 0);
  // Gone once the result starts to arrive: it is larger than the pipe's buffer, so the writer
  // is still writing.
  std::thread leaving([reader] {
    pollfd arrived{reader, POLLIN, 0};
    poll(&arrived, 1, 20000);
    close(reader);
  });
  const CommandResult r = in_dir("simulate c.yaml --json ff --svg x.svg");
  leaving.join();
  EXPECT_EQ(r.exit_status, 2) << r.err;
  EXPECT_TRUE(contains(r.err, "ff: cannot write the file: Broken pipe; nothing was written"))
      << r.err;
  EXPECT_EQ(r.out, "");
  std::vector<std::string> names;
  for (const auto& entry : fs::directory_iterator(dir_)) {
    names.push_back(entry.path().filename().string());
  }
  std::sort(names.begin(), names.end());
  EXPECT_EQ(names, (std::vector<std::string>{"c.yaml", "ff", "stderr.txt", "stdout.txt"}));
}

// probe 32, 4: "smacfit: a: cannot replace the file: Is a directory", said after the work.
TEST_F(OutputsCliTest, AFolderIsRefusedByItsOption) {
  write_case();
  fs::create_directories(dir_ / "a");
  const std::vector<std::pair<std::string, std::string>> refused = {
      {"simulate c.yaml --json a", "--json a: is a folder, not a file"},
      {"simulate c.yaml --svg a/", "--svg a/: is a folder, not a file"},
      {"check c.yaml --json .", "--json .: is a folder, not a file"},
      {"fit c.yaml --report b/", "--report b/: names a folder (it ends in '/'), not a file"},
      {"crash c.yaml --html nodir/x.html",
       "--html nodir/x.html: cannot create the file: the folder nodir does not exist"},
  };
  for (const auto& [command, message] : refused) {
    const CommandResult r = in_dir(command);
    EXPECT_EQ(r.exit_status, 2) << command;
    EXPECT_TRUE(contains(r.err, "smacfit: " + message)) << command << ": " << r.err;
    EXPECT_TRUE(contains(r.err, "nothing was run or written")) << command;
    EXPECT_EQ(r.out, "") << command;
  }
  EXPECT_TRUE(fs::is_empty(dir_ / "a"));
  EXPECT_FALSE(fs::exists(dir_ / "b"));
}

// probe 32, 4: `--json ''` wrote nothing, silently, and exited 0.
TEST_F(OutputsCliTest, AnEmptyOutputPathIsRefused) {
  write_case();
  write_file(dir_ / "r.json", "{}\n");
  const std::vector<std::pair<std::string, std::string>> commands = {
      {"check c.yaml --json ''", "--json"},
      {"simulate c.yaml --trace ''", "--trace"},
      {"simulate c.yaml --outline ''", "--outline"},
      {"fit c.yaml --report ''", "--report"},
      {"fit c.yaml --chain ''", "--chain"},
      {"crash c.yaml --html ''", "--html"},
      {"report r.json --svg ''", "--svg"},
      {"stiffness --mass 1500 --speed 15 --crush 0.3 --width 1.5 --no-damage-speed 2 --json ''",
       "--json"},
  };
  for (const auto& [command, option] : commands) {
    const CommandResult r = in_dir(command);
    EXPECT_EQ(r.exit_status, 2) << command;
    EXPECT_TRUE(contains(r.err, "smacfit: " + option + ": an empty path")) << command << r.err;
    EXPECT_EQ(r.out, "") << command;
  }
}

}  // namespace
