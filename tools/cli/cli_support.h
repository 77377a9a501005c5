// What the commands share: their exit statuses and the reporting of a case file's problems.
#pragma once

#include <ostream>
#include <string>

#include "tools/case/case_reader.h"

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

}  // namespace smacfit
