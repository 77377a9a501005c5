// What the commands share: their exit statuses and the reporting of a case file's problems.
#pragma once

#include <ostream>
#include <string>
#include <vector>

#include "tools/case/case_reader.h"
#include "tools/cli/output_targets.h"

namespace smacfit {

// Exit statuses of every `smacfit` command (README).
inline constexpr int kExitOk = 0;
inline constexpr int kExitInternalError = 1;
inline constexpr int kExitBadInput = 2;          // bad case file or command line; nothing written
inline constexpr int kExitNotConverged = 3;      // fit: not converged; results still written
inline constexpr int kExitNumericalFailure = 4;  // NaN or runaway; nothing written

// When the case could not be read, writes every diagnostic (printable) and a closing line that
// counts every problem found, listed or not, to `err` and returns false.
bool report_case_problems(const CaseReadResult& read, const std::string& path, std::ostream& err);

// Reads the case; on failure writes every diagnostic to `err` (as report_case_problems) and
// returns false.
bool load_case(const std::string& path, CaseFile* case_file, std::ostream& err);

// A file a case names besides itself (cases/case-format.md: its `site.survey`), resolved as the
// reader resolves it (a relative path from the case file's folder), with where the case names
// it (`where`: the case file, line, column and field; no message).
struct CaseNamedFile {
  std::string path;
  Diagnostic where;
};
// The files the case names, from its document (so also when the case has other problems).
std::vector<CaseNamedFile> case_named_files(const CaseFile& case_file);
// The same, of the case file at `path` read only as far as its YAML document, for a check made
// before the case is read (`batch`); none when it cannot be read that far.
std::vector<CaseNamedFile> case_named_files_at(const std::string& path);

// Refuses an output that would replace a file the case names (an input is never overwritten):
// each problem on `err`, located at the field that names the file, and false.
bool case_files_are_safe(const CaseFile& case_file, const std::vector<NamedPath>& outputs,
                         std::ostream& err);

}  // namespace smacfit
