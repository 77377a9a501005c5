#include "tools/cli/check_command.h"

#include <iostream>
#include <sstream>

#include "tools/case/case_rules.h"
#include "tools/case/case_summary.h"
#include "tools/case/input_text.h"
#include "tools/cli/cli_support.h"

namespace smacfit {

// The case must pass every rule of `simulate`, and of `fit` when it has a fit section (it is
// meant to be fitted); what would stop `crash` (or `fit`, without a fit section) is listed.
int run_check_command(const std::string& path) {
  CaseFile case_file;
  if (!load_case(path, &case_file, std::cerr)) return kExitBadInput;
  const CaseCommand required = case_file.has_fit_section ? CaseCommand::Fit : CaseCommand::Simulate;
  if (!report_command_problems(case_file, required, std::cerr)) return kExitBadInput;
  std::ostringstream out;
  out << describe_case(case_file);
  const auto list = [&](const char* command, const std::vector<Diagnostic>& problems) {
    if (problems.empty()) return;
    out << "\n`smacfit " << command << "` would not run on this case:\n";
    for (const Diagnostic& d : problems) out << "  " << d.to_string() << '\n';
  };
  list("crash", case_problems(case_file, CaseCommand::Crash));
  if (!case_file.has_fit_section) list("fit", case_problems(case_file, CaseCommand::Fit));
  out << "\n" << printable(path) << ": no problems found\n";
  std::cout << out.str();
  return kExitOk;
}

}  // namespace smacfit
