#include "tools/cli/fit_command.h"

#include <unistd.h>

#include <iostream>

#include "tools/case/input_text.h"
#include "tools/cli/cli_support.h"
#include "tools/cli/fit_run.h"
#include "tools/cli/output_files.h"
#include "tools/cli/progress_line.h"
#include "tools/cli/report_command.h"
#include "tools/report/posterior_report.h"

namespace smacfit {

std::vector<NamedPath> fit_outputs(const FitCommandOptions& options) {
  return {{"--json", options.json_path},
          {"--report", options.report_path},
          {"--svg", options.svg_path},
          {"--html", options.html_path},
          {"--chain", options.chain_path}};
}

int run_fit_command(const FitCommandOptions& options) {
  const auto started = std::chrono::steady_clock::now();
  CaseReadResult read = read_case_file(options.case_path);
  if (!report_case_problems(read, options.case_path, std::cerr)) return kExitBadInput;
  const CaseFile& case_file = read.case_file;
  if (!case_files_are_safe(case_file, fit_outputs(options), std::cerr)) return kExitBadInput;
  if (!options.chain_path.empty() && options.posterior == 0 && !options.posterior_until_converged &&
      !case_file.fit.posterior.samples) {
    std::cerr << "smacfit: --chain: no posterior to write; give --posterior N (or fit.posterior "
                 "in the case); nothing was run or written\n";
    return kExitBadInput;
  }

  FitRunOptions run_options;
  run_options.monte_carlo = options.monte_carlo;
  run_options.threads = options.threads;
  run_options.optimizer = options.optimizer;
  run_options.posterior = options.posterior;
  run_options.posterior_until_converged = options.posterior_until_converged;
  run_options.random_seed = options.random_seed;
  run_options.units = unit_system_named(options.units);
  // Only the files drawn from the result object need its report data; the printed report and
  // --report do not.
  run_options.report_data =
      !options.json_path.empty() || !options.svg_path.empty() || !options.html_path.empty();
  // Each stage's progress on a terminal, for a run longer than a second; silent off one.
  ProgressLine progress(std::cerr, "smacfit fit: ", isatty(STDERR_FILENO) != 0);
  run_options.progress = [&progress](const char* stage, int done, int total) {
    progress.update(stage, done, total);
  };
  const FitRun run = run_fit(case_file, run_options, started);
  progress.finish();
  if (run.exit_status == kExitBadInput || run.exit_status == kExitNumericalFailure) {
    for (const std::string& e : run.errors) std::cerr << e << '\n';
    std::cerr << run.errors_closing << '\n';
    return run.exit_status;
  }
  OutputFiles outputs;
  if (!options.json_path.empty()) outputs.add_json(options.json_path, run.result, 2);
  add_figure_outputs(run.result, options.svg_path, options.html_path, &outputs);
  if (!options.report_path.empty()) outputs.add(options.report_path, run.report);
  if (!options.chain_path.empty()) {
    if (!run.posterior || !run.posterior->ok) {
      std::cerr << "smacfit: --chain: the posterior could not be sampled ("
                << (run.posterior ? run.posterior->message : std::string("the fit stopped"))
                << "); nothing was written\n";
      return kExitNotConverged;
    }
    outputs.add(options.chain_path, posterior_chain_csv(*run.posterior, run.parameters));
  }
  outputs.set_stdout(run.report);
  const int status = outputs.commit(std::cout, std::cerr);
  if (status != kExitOk) return status;
  return run.exit_status;
}

}  // namespace smacfit
