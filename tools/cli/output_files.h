// Writing a command's results all-or-nothing. Every output of a command (its files and what it
// prints) is rendered first and staged here; commit() then
//   1. refuses the lot if any number rendered since the program started is not finite
//      (tools/report/finite_guard.h) or a JSON result holds one: exit 4, nothing written;
//   2. writes each file to a new temporary file of a unique name in its destination directory,
//      flushed to the disk and closed with every error checked;
//   3. only when all of them were written, renames each over its destination, and prints.
// On any failure no destination is replaced and every temporary file is removed; an interrupt
// (SIGINT, SIGTERM) removes them too (install_output_signal_handlers). Each destination is
// resolved as tools/cli/output_targets.h says: a symbolic link is followed and the file it names
// replaced (the link stays); an open descriptor (/dev/stdout), a device or a FIFO is written
// through as a stream, after the files are written and before they are renamed, never renamed
// over; a FIFO that no process reads is an error.
#pragma once

#include <sys/types.h>

#include <nlohmann/json.hpp>
#include <optional>
#include <ostream>
#include <string>
#include <vector>

#include "tools/cli/output_targets.h"

namespace smacfit {

class OutputFiles {
 public:
  void add(std::string path, std::string contents);
  // A JSON document: checked for numbers that are not finite (JSON would write them as null),
  // and written as UTF-8 (invalid bytes replaced).
  void add_json(std::string path, const nlohmann::json& value, int indent);
  // Checks a JSON document that goes into the outputs in another form (an HTML report).
  void check_json(const nlohmann::json& value, const std::string& what);
  // Text printed on `out` once every file is written.
  void set_stdout(std::string text) { stdout_text_ = std::move(text); }
  // Judges the text outputs by the numbers this thread formatted after it had formatted
  // `baseline` (non_finite_numbers_on_this_thread()), not by those of the whole program: for a
  // command that runs many cases, each on one thread.
  void count_this_thread_since(long baseline) { thread_baseline_ = baseline; }

  // Writes everything, or nothing; returns the command's exit status: kExitOk, or
  // kExitNumericalFailure (a number that is not finite) or kExitBadInput (a file that cannot
  // be written), with a message on `err`.
  int commit(std::ostream& out, std::ostream& err) const;

 private:
  struct File {
    std::string path;
    std::string contents;
  };
  std::vector<File> files_;
  std::string stdout_text_;
  std::string non_finite_;  // where a JSON document held a number that is not finite
  std::optional<long> thread_baseline_;
};

// An existing file's identity: its device and inode, links followed, so that a hard link, a
// symbolic link and another spelling of its path are one file.
struct FileId {
  dev_t device = 0;
  ino_t inode = 0;
  bool character_device = false;  // /dev/null, a terminal
  bool operator==(const FileId& other) const {
    return device == other.device && inode == other.inode;
  }
  bool operator<(const FileId& other) const {
    return device != other.device ? device < other.device : inode < other.inode;
  }
};
// nullopt when no file is there.
std::optional<FileId> file_id(const std::string& path);

// The outputs that would destroy evidence: an output that is the same file as an input (an input
// is never overwritten), or as another output (one of the two would be lost). Files are compared
// as the system sees them: an existing file by device and inode after following links (a hard
// link, a symbolic link, `./case.yaml` and `case.yaml` are the same file), a file still to be
// created by the path it would be created at (resolve_output: a dangling link's target).
// Character devices (/dev/null, a terminal) may take several outputs. One message a problem,
// each naming both options.
std::vector<std::string> output_path_problems(const std::vector<NamedPath>& inputs,
                                              const std::vector<NamedPath>& outputs);

// Whether writing the output `output` would replace the existing file `input` (compared as
// output_path_problems compares them).
bool output_would_replace(const std::string& output, const std::string& input);

// The first number in `value` that is not finite, as a JSON pointer ("/vehicles/0/delta_v"), or
// empty when all are.
std::string first_non_finite(const nlohmann::json& value);

// Installs SIGINT and SIGTERM handlers that remove the temporary files of a commit in progress,
// then end the program as the signal would have.
void install_output_signal_handlers();

}  // namespace smacfit
