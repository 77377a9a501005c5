// What the commands share: their exit statuses, the reporting of a case file's problems, and the
// reading of their options' values.
#pragma once

#include <cstdint>
#include <ostream>
#include <string>
#include <string_view>
#include <vector>

#include "core/limits.h"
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

// Refuses an output that would replace a file the case names (CaseFile::named_files: an input is
// never overwritten):
// each problem on `err`, located at the field that names the file, and false.
bool case_files_are_safe(const CaseFile& case_file, const std::vector<NamedPath>& outputs,
                         std::ostream& err);

// ---- The values of the options (cases/case-format.md, "Limits", the command line's rows) -----
// Every option's value is read by its own rule as the command line gives it, and a value the
// rule does not take stops the command before it runs (exit 2, nothing written), with the
// problem as option_problem writes it. No option takes an empty value.

// The whole numbers a whole-number option takes.
struct WholeNumberRange {
  int low = 0;
  int high = 0;
};
inline constexpr WholeNumberRange kThreadsRange{1, limits::kMaxThreads};  // --threads, --jobs
inline constexpr WholeNumberRange kMonteCarloRange{0, limits::kMaxMonteCarloSamples};
inline constexpr WholeNumberRange kPosteriorRange{0, limits::kMaxPosteriorSamples};

// The numbers a number option takes, and how a message says so.
struct NumberRange {
  bool (*holds)(double value);
  const char* requirement;  // "must be >= 0 and < 1"
};
// --restitution: 0 <= e < 1 (e = 1 would return all the approach speed: no crush).
bool restitution_in_range(double e);
inline constexpr NumberRange kRestitutionRange{&restitution_in_range, "must be >= 0 and < 1"};
// --timeout: 0 (none), or fit.max_wall_seconds' range, 1 ms to a week.
bool timeout_in_range(double seconds);
inline constexpr NumberRange kTimeoutRange{&timeout_in_range,
                                           "must be 0.001 to 604800 s (a week), or 0 for none"};

// "--threads 0: must be 1 to 256": the problem of the value `text` (as given, printable) of
// `option`; "--optimizer: an empty value" for an empty one.
std::string option_problem(std::string_view option, const std::string& text,
                           std::string_view problem);

// The problem of a value already read (a caller that skipped the command line), or empty.
std::string whole_number_problem(std::string_view option, long long value, WholeNumberRange range);
std::string number_problem(std::string_view option, double value, const NumberRange& range);

// Each reads the value `text` of `option`: empty when the option takes it (set in *value), else
// the problem (option_problem). A whole number and a number are written in decimal ("16", not
// "0x10"; "0.2", "1e-3"), all of the text; a seed is one fit.random_seed takes
// (fit/fit_spec.h seed_from_text); a choice is one of `choices`.
std::string read_text_option(std::string_view option, const std::string& text, std::string* value);
std::string read_choice_option(std::string_view option, const std::string& text,
                               const std::vector<std::string>& choices, std::string* value);
std::string read_whole_number_option(std::string_view option, const std::string& text,
                                     WholeNumberRange range, int* value);
std::string read_number_option(std::string_view option, const std::string& text,
                               const NumberRange& range, double* value);
std::string read_seed_option(std::string_view option, const std::string& text,
                             std::uint64_t* value);

}  // namespace smacfit
