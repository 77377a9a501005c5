// The rules a case must satisfy for each command, beyond what the case reader checks field by
// field: one set, run by the commands themselves before they start and by `smacfit check`, so
// that check passes only what the commands accept. Every problem is located in the file.
#pragma once

#include <ostream>
#include <string>
#include <vector>

#include "tools/case/case_reader.h"

namespace smacfit {

enum class CaseCommand { Simulate, Crash, Fit };

// The problems that stop `command` on this case (empty: it can run). `fit` simulates, so its
// problems include those of `simulate`.
std::vector<Diagnostic> case_problems(const CaseFile& case_file, CaseCommand command);

// Writes the problems that stop `command` and a summary line to `err`; false when there are any.
bool report_command_problems(const CaseFile& case_file, CaseCommand command, std::ostream& err);

}  // namespace smacfit
