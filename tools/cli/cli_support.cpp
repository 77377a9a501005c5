#include "tools/cli/cli_support.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <system_error>

#include "core/limits.h"
#include "core/units.h"
#include "fit/fit_spec.h"
#include "tools/case/case_text_checks.h"
#include "tools/case/input_text.h"
#include "tools/cli/output_files.h"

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

bool restitution_in_range(double e) { return e >= 0.0 && e < 1.0; }

bool timeout_in_range(double seconds) {
  return seconds == 0 ||
         (seconds >= limits::kMinFitWallSeconds && seconds <= limits::kMaxFitWallSeconds);
}

namespace {

// "must be 1 to 256".
std::string range_requirement(WholeNumberRange range) {
  return "must be " + std::to_string(range.low) + " to " + std::to_string(range.high);
}

// A number in decimal, all of `text` (from_chars: no "+", no "0x", no leading space).
template <typename Number>
bool parse_all(const std::string& text, Number* value) {
  const char* end = text.data() + text.size();
  const auto [next, code] = std::from_chars(text.data(), end, *value);
  return code == std::errc() && next == end;
}

}  // namespace

bool case_files_are_safe(const CaseFile& case_file, const std::vector<NamedPath>& outputs,
                         std::ostream& err) {
  bool safe = true;
  for (const CaseNamedFile& input : case_file.named_files) {
    for (const NamedPath& output : outputs) {
      if (output.path.empty() || !output_would_replace(output.path, input.path)) continue;
      Diagnostic problem = input.where;
      problem.message = output.option + " " + printable(output.path) + " would overwrite " +
                        printable(input.path) +
                        ", the file this field names, which the command reads; an input is never "
                        "overwritten";
      err << problem.to_string() << '\n';
      safe = false;
    }
  }
  if (!safe) err << "smacfit: nothing was run or written\n";
  return safe;
}

std::string option_problem(std::string_view option, const std::string& text,
                           std::string_view problem) {
  if (text.empty()) return std::string(option) + ": an empty value";
  return std::string(option) + " " + printable(text) + ": " + std::string(problem);
}

std::string whole_number_problem(std::string_view option, long long value, WholeNumberRange range) {
  if (value >= range.low && value <= range.high) return "";
  return option_problem(option, std::to_string(value), range_requirement(range));
}

std::string number_problem(std::string_view option, double value, const NumberRange& range) {
  if (range.holds(value)) return "";
  return option_problem(option, number_text(value), range.requirement);
}

std::string read_text_option(std::string_view option, const std::string& text, std::string* value) {
  if (text.empty()) return option_problem(option, text, "");
  *value = text;
  return "";
}

std::string read_choice_option(std::string_view option, const std::string& text,
                               const std::vector<std::string>& choices, std::string* value) {
  if (std::find(choices.begin(), choices.end(), text) != choices.end()) {
    *value = text;
    return "";
  }
  std::string list;
  for (std::size_t i = 0; i < choices.size(); ++i) {
    list += (i == 0 ? "" : i + 1 == choices.size() ? " or " : ", ") + choices[i];
  }
  return option_problem(option, text, "must be " + list);
}

std::string read_whole_number_option(std::string_view option, const std::string& text,
                                     WholeNumberRange range, int* value) {
  long long number = 0;
  if (!parse_all(text, &number)) {
    return option_problem(option, text, "not a whole number; " + range_requirement(range));
  }
  if (number < range.low || number > range.high) {
    return option_problem(option, text, range_requirement(range));
  }
  *value = static_cast<int>(number);
  return "";
}

std::string read_number_option(std::string_view option, const std::string& text,
                               const NumberRange& range, double* value) {
  double number = 0;
  if (!parse_all(text, &number) || !std::isfinite(number)) {
    return option_problem(option, text, std::string("not a finite number; ") + range.requirement);
  }
  if (!range.holds(number)) return option_problem(option, text, range.requirement);
  *value = number;
  return "";
}

std::string read_seed_option(std::string_view option, const std::string& text,
                             std::uint64_t* value) {
  const std::optional<std::uint64_t> seed = seed_from_text(text);
  if (!seed) {
    return option_problem(option, text,
                          "must be a whole number from 0 to " + std::to_string(kMaxRandomSeed) +
                              ", as fit.random_seed");
  }
  *value = *seed;
  return "";
}

}  // namespace smacfit
