#include "tools/cli/check_command.h"

#include <iostream>
#include <sstream>

#include "tools/case/case_rules.h"
#include "tools/case/case_summary.h"
#include "tools/case/input_text.h"
#include "tools/case/unit_system.h"
#include "tools/cli/cli_support.h"
#include "tools/cli/output_files.h"
#include "tools/report/case_json.h"

namespace smacfit {

// The case must pass every rule of `simulate`, and of `fit` when it has a fit section (it is
// meant to be fitted); what would stop `crash` (or `fit`, without a fit section) is listed.
std::vector<NamedPath> check_outputs(const std::string& json_path) {
  return {{"--json", json_path}};
}

int run_check_command(const std::string& path, const std::string& json_path,
                      const std::string& units) {
  CaseFile case_file;
  if (!load_case(path, &case_file, std::cerr)) return kExitBadInput;
  if (!case_files_are_safe(case_file, check_outputs(json_path), std::cerr)) return kExitBadInput;
  const CaseCommand required = case_file.has_fit_section ? CaseCommand::Fit : CaseCommand::Simulate;
  if (!report_command_problems(case_file, required, std::cerr)) return kExitBadInput;
  const std::vector<Diagnostic> crash_problems = case_problems(case_file, CaseCommand::Crash);
  const std::vector<Diagnostic> fit_problems = case_file.has_fit_section
                                                   ? std::vector<Diagnostic>{}
                                                   : case_problems(case_file, CaseCommand::Fit);
  // Each value as the case writes it with the SI value beside, the rest in the display system;
  // the last line names that system, which the other commands' outputs use too, and why.
  const std::optional<UnitSystem> chosen = unit_system_named(units);
  const UnitSystem system = display_unit_system(case_file, chosen);
  std::ostringstream out;
  out << describe_case(case_file, system);
  out << "Display units: " << unit_system_name(system)
      << (chosen            ? " (--units)"
          : case_file.units ? " (the case's units)"
                            : " (the system the case's lengths are written in)")
      << "\n";
  const auto list = [&](const char* command, const std::vector<Diagnostic>& problems) {
    if (problems.empty()) return;
    out << "\n`smacfit " << command << "` would not run on this case:\n";
    for (const Diagnostic& d : problems) out << "  " << d.to_string() << '\n';
  };
  list("crash", crash_problems);
  list("fit", fit_problems);
  // What reads, but may not be what was meant: a number without a unit among values in one.
  const std::vector<Diagnostic> warnings = case_file.warnings();
  if (!warnings.empty()) {
    out << "\nWarnings:\n";
    for (const Diagnostic& d : warnings) out << "  " << d.to_string() << '\n';
  }
  out << "\n" << printable(path) << ": no problems found\n";
  OutputFiles outputs;
  if (!json_path.empty()) {
    outputs.add_json(json_path, check_result_json(case_file, crash_problems, fit_problems, system),
                     2);
  }
  outputs.set_stdout(out.str());
  return outputs.commit(std::cout, std::cerr);
}

}  // namespace smacfit
