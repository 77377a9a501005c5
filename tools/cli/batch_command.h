// `smacfit batch`: fits many cases (directories, globs, case files, a manifest) into one output
// directory: per case its `fit --json` result, Markdown report and HTML page, each case's files
// all-or-nothing; then a summary (CSV, JSON) and an HTML index linking every case's report. A
// case that cannot be read or fitted is recorded with its error and the batch goes on. Cases
// whose result is already there with the same input hash are not run again (tools/cli/batch.md).
#pragma once

#include <iosfwd>
#include <optional>
#include <string>
#include <vector>

namespace smacfit {

struct BatchCommandOptions {
  std::vector<std::string> inputs;                // directories, glob patterns or case files
  std::string manifest_path;                      // --manifest FILE
  std::string output_dir;                         // --out DIR
  int jobs = 1;                                   // --jobs N: cases fitted at once
  int threads = 1;                                // --threads N: threads of each case's fit
  int monte_carlo = 0;                            // --monte-carlo N: the default of every case
  std::string optimizer;                          // --optimizer: the default of every case
  std::optional<unsigned long long> random_seed;  // --seed: every case's fit.random_seed
  std::string units;   // --units si|us: every case's report.md; empty: each case's own
  bool rerun = false;  // --rerun: fit every case, even one with a result
  // --timeout SECONDS: each case's wall-clock limit (FitRunOptions::max_wall_seconds); a case
  // that reaches it is recorded as not converged, its results written saying so. 0 is none.
  double timeout_seconds = 0;
  bool progress = true;  // a progress bar, when stderr is a terminal
};

// One case of a batch and its own options (a manifest line may set them).
struct BatchCase {
  std::string path;
  std::string name;  // the base name of its files in the output directory
  int monte_carlo = 0;
  std::string optimizer;
  std::optional<unsigned long long> random_seed;
};

// The cases the inputs and the manifest list, in a deterministic order (each directory's and
// glob's files sorted by name, then the manifest's lines); every problem (a missing input, a
// bad manifest line, two cases of the same name) in `problems`, located.
struct BatchCaseList {
  std::vector<BatchCase> cases;
  std::vector<std::string> problems;
};
BatchCaseList list_batch_cases(const BatchCommandOptions& options);

// An input that is a glob pattern (`*`, `?` or `[`), expanded by the batch, not the shell.
bool is_glob_pattern(const std::string& input);

// The input hash of a case in a batch: the SHA-256 of the case file's bytes and of every option
// that changes its result (not the thread count, which does not).
std::string batch_input_hash(const std::string& case_bytes, const BatchCase& batch_case);

// Exit status: 0 every case converged; 3 every case has a result but some did not converge; 2
// some case was bad input; 4 some case failed numerically (and none was bad input); 1 an
// internal error in some case. A bad command line or manifest: 2, nothing run or written.
int run_batch_command(const BatchCommandOptions& options, std::ostream& out, std::ostream& err);

}  // namespace smacfit
