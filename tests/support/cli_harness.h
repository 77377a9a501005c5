// Running the `smacfit` command in the tests as a user runs it: a fresh directory per test,
// the command's exit status, stdout and stderr, and small file helpers.
#pragma once

#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <system_error>
#include <thread>

namespace smacfit::testing {

namespace fs = std::filesystem;

inline std::string read_file(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

inline void write_file(const fs::path& path, const std::string& text) {
  std::ofstream out(path, std::ios::binary);
  out << text;
}

// `text` with the first occurrence of `from` replaced by `to` (which must be there).
inline std::string replaced(std::string text, const std::string& from, const std::string& to) {
  const std::size_t at = text.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  if (at != std::string::npos) text.replace(at, from.size(), to);
  return text;
}

// Runs a shell command; returns its exit status (-1 when it did not exit normally).
inline int run_command(const std::string& command) {
  const int raw = std::system(command.c_str());
  return WIFEXITED(raw) ? WEXITSTATUS(raw) : -1;
}

// The `smacfit` program under test: the build's own, or the one SMACFIT_TEST_BINARY names (the
// sanitized build runs these suites against its program, tools/scripts/sanitize.sh).
inline std::string smacfit_binary() {
  const char* other = std::getenv("SMACFIT_TEST_BINARY");
  return other != nullptr && *other != '\0' ? std::string(other) : std::string(SMACFIT_BINARY);
}

// The text of a test case in tests/data/.
inline std::string test_case_text(const std::string& name) {
  return read_file(fs::path(SMACFIT_SOURCE_DIR) / "tests" / "data" / name);
}

// A case bundled in cases/.
inline std::string bundled_case(const std::string& name) {
  return std::string(SMACFIT_SOURCE_DIR) + "/cases/" + name;
}

struct CommandResult {
  int exit_status = -1;
  std::string out;
  std::string err;
};

// A directory of its own for one test of this process: the test's name and the process id, so
// that two test runs at once (a sanitized and a plain one) never share one.
inline fs::path test_directory(const std::string& name) {
  return fs::temp_directory_path() / ("smacfit_" + name + "_" + std::to_string(getpid()));
}

// A fresh directory for each test (removed afterwards) and the `smacfit` command run in it.
class CliHarness : public ::testing::Test {
 protected:
  void SetUp() override {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    dir_ = test_directory(std::string(info->test_suite_name()) + "_" + info->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  // A helper process the test started (the browser of the report tests) may still be writing
  // into the directory as it exits: the clean-up tries again and never fails the test.
  void TearDown() override {
    for (int attempt = 0; attempt < 5; ++attempt) {
      std::error_code error;
      fs::remove_all(dir_, error);
      if (!error) return;
      std::this_thread::sleep_for(std::chrono::milliseconds(200));
    }
  }

  // Runs smacfit with the arguments, stdout and stderr captured separately, no stdin.
  CommandResult smacfit(const std::string& arguments) const {
    const fs::path out = dir_ / "stdout.txt";
    const fs::path err = dir_ / "stderr.txt";
    CommandResult result;
    result.exit_status = run_command(smacfit_binary() + " " + arguments + " >" + out.string() +
                                     " 2>" + err.string() + " </dev/null");
    result.out = read_file(out);
    result.err = read_file(err);
    return result;
  }

  fs::path dir_;
};

}  // namespace smacfit::testing
