// `smacfit fit`: argument handling and the calls: the fit in process (tools/cli/fit_run.h), its
// report (Markdown, also printed) and its `--json` result object (tools/report/fit_report.h).
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "tools/cli/output_targets.h"

namespace smacfit {

struct FitCommandOptions {
  std::string case_path;
  std::string json_path;    // --json
  std::string report_path;  // --report (Markdown)
  std::string svg_path;     // --svg (scene diagram of the best fit)
  std::string html_path;    // --html (report page)
  int monte_carlo = 0;      // --monte-carlo N
  int threads = 1;          // --threads N
  std::string optimizer;    // --optimizer: overrides the case's fit.optimizer when set
  int posterior = 0;        // --posterior N: kept samples (0: fit.posterior's, or none)
  bool posterior_until_converged = false;    // --posterior auto
  std::optional<std::uint64_t> random_seed;  // --seed: replaces fit.random_seed
  std::string chain_path;                    // --chain FILE: the kept posterior samples (CSV)
  std::string units;  // --units si|us: the report's system; empty: the case's
};

// Runs the command; returns the exit status (0 converged, 3 not converged, 2 bad input, 4
// numerical failure).
int run_fit_command(const FitCommandOptions& options);

// The outputs of `fit`, each with its option (empty paths for those not given).
std::vector<NamedPath> fit_outputs(const FitCommandOptions& options);

}  // namespace smacfit
