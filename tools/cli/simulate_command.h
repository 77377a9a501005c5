// `smacfit simulate`: the case run from its start state to rest, the summary printed and the
// requested result files written.
#pragma once

#include <string>
#include <vector>

#include "tools/cli/output_targets.h"

namespace smacfit {

struct SimulateCommandOptions {
  std::string case_path;
  std::string json_path;     // --json: the result object
  std::string trace_path;    // --trace: the time history (CSV)
  std::string outline_path;  // --outline: deformed outlines (JSON)
  std::string svg_path;      // --svg: the scene diagram
  std::string html_path;     // --html: the report page
  std::string units;         // --units si|us: the printed summary's system; empty: the case's
};

// Exit status 0, 2 for bad input, 4 for a numerical failure (nothing written).
int run_simulate_command(const SimulateCommandOptions& options);

// The outputs of `simulate`, each with its option (empty paths for those not given).
std::vector<NamedPath> simulate_outputs(const SimulateCommandOptions& options);

}  // namespace smacfit
