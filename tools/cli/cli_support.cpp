#include "tools/cli/cli_support.h"

#include "tools/case/case_text_checks.h"
#include "tools/case/input_text.h"

namespace smacfit {

bool report_case_problems(const CaseReadResult& read, const std::string& path, std::ostream& err) {
  if (read.ok()) return true;
  for (const Diagnostic& d : read.diagnostics) err << d.to_string() << '\n';
  const std::size_t count = read.problem_count();
  err << "smacfit: " << count << " problem" << (count == 1 ? "" : "s") << " in " << printable(path);
  if (read.unlisted_problems > 0) {
    err << " (the first " << read.diagnostics.size() - 1 << " listed)";
  }
  err << "; nothing was written\n";
  return false;
}

bool load_case(const std::string& path, CaseFile* case_file, std::ostream& err) {
  CaseReadResult read = read_case_file(path);
  if (!report_case_problems(read, path, err)) return false;
  *case_file = std::move(read.case_file);
  return true;
}

}  // namespace smacfit
