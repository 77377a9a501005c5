// The output directory of `smacfit batch` (tools/cli/batch.md, "The output directory"): which files
// are a case's, which are provably this batch's (and so may be replaced, or removed when the
// case fails), and the checks made before any case runs: no output is an input, no file the
// batch did not write is in the way, one batch at a time, and the temporary files of a run that
// was killed are swept.
#pragma once

#include <filesystem>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include "tools/cli/batch_command.h"
#include "tools/report/batch_summary.h"

namespace smacfit {

// The files of one case in the output directory: NAME.json, NAME.md, NAME.html.
struct CaseFiles {
  std::filesystem::path json;
  std::filesystem::path report;
  std::filesystem::path html;
};
CaseFiles case_files(const std::filesystem::path& output_dir, const std::string& name);

// The batch's own files: summary.csv, summary.json, index.html.
const std::vector<std::string>& summary_file_names();

// A case name whose files would meet the batch's own (summary, index; in any letter case, for a
// file system that ignores it).
bool is_reserved_case_name(const std::string& name);

// What an earlier run left of a case: NAME.json, if it names this case in its `batch` member
// (and so is this batch's), with the hashes it recorded and its summary fields, checked.
struct EarlierResult {
  bool claimed = false;  // NAME.json is there and its batch.name is this case's
  std::string input_sha256;
  std::string md_sha256;  // of NAME.md and NAME.html as written (empty when not recorded)
  std::string html_sha256;
  std::optional<double> timeout_seconds;  // the --timeout it ran with, if any
  ResultFields fields;
};
EarlierResult read_earlier_result(const CaseFiles& files, const std::string& name);

// Why an earlier result that was claimed, with this input hash, cannot be kept ("NAME.md is
// missing", "cost: not a finite number"); empty when it can.
std::string kept_result_problem(const CaseFiles& files, const EarlierResult& earlier);

// Removes the files of a case that are provably this batch's (NAME.json naming the case, and
// NAME.md and NAME.html as it recorded them); returns a note for each file it left in place.
std::vector<std::string> remove_own_files(const CaseFiles& files, const std::string& name);

// The problems of the output directory, before anything runs: an output that would replace an
// input (the same file: device and inode, after links), a directory input that is the output
// directory, a file in the way that the batch did not write. Fills `earlier` (one per case) when
// the directory exists.
std::vector<std::string> output_directory_problems(const BatchCommandOptions& options,
                                                   const std::vector<BatchCase>& cases,
                                                   std::vector<EarlierResult>* earlier);

// An exclusive lock on the output directory (flock), held while the batch runs, so that two
// batches never write into one directory, nor sweep each other's temporary files.
class OutputDirectoryLock {
 public:
  OutputDirectoryLock() = default;
  OutputDirectoryLock(const OutputDirectoryLock&) = delete;
  OutputDirectoryLock& operator=(const OutputDirectoryLock&) = delete;
  ~OutputDirectoryLock();
  // False, with the reason in `problem`, when the directory cannot be locked.
  bool lock(const std::filesystem::path& dir, std::string* problem);

 private:
  int fd_ = -1;
};

// Removes the temporary files (`.FILE.smacfit-XXXXXX`, tools/cli/output_files.h) that a killed run
// left beside this batch's outputs; returns how many.
int sweep_temporaries(const std::filesystem::path& dir, const std::vector<BatchCase>& cases);

}  // namespace smacfit
