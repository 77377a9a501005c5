#include "tools/cli/simulate_command.h"

#include <iostream>

#include "core/simulate.h"
#include "tools/case/case_rules.h"
#include "tools/case/input_text.h"
#include "tools/case/unit_system.h"
#include "tools/cli/cli_support.h"
#include "tools/cli/output_files.h"
#include "tools/cli/report_command.h"
#include "tools/report/report_data.h"
#include "tools/report/results_json.h"
#include "tools/report/simulation_report.h"
#include "tools/report/trace_csv.h"

namespace smacfit {

std::vector<NamedPath> simulate_outputs(const SimulateCommandOptions& options) {
  return {{"--json", options.json_path},
          {"--trace", options.trace_path},
          {"--outline", options.outline_path},
          {"--svg", options.svg_path},
          {"--html", options.html_path}};
}

int run_simulate_command(const SimulateCommandOptions& options) {
  const std::string& path = options.case_path;
  const std::string& json_path = options.json_path;
  const std::string& trace_path = options.trace_path;
  const std::string& svg_path = options.svg_path;
  const std::string& html_path = options.html_path;
  CaseFile case_file;
  if (!load_case(path, &case_file, std::cerr)) return kExitBadInput;
  if (!case_files_are_safe(case_file, simulate_outputs(options), std::cerr)) return kExitBadInput;
  if (!report_command_problems(case_file, CaseCommand::Simulate, std::cerr)) return kExitBadInput;

  // Each output costs only what it needs: the result object with its report data (the history,
  // sampled every step, and the outlines) only for --json, --svg and --html, and the trace's rows
  // only for --trace. The printed summary and --outline come from the SimulationResult alone,
  // which is the same with or without an observer; without either the engine runs on its own.
  const bool report_data = !json_path.empty() || !svg_path.empty() || !html_path.empty();
  TraceCsv trace(case_file.scenario);
  StepObserver* const trace_observer = trace_path.empty() ? nullptr : &trace;
  HistoryRecorder history(case_file.scenario, trace_observer);
  StepObserver* const observer = report_data ? &history : trace_observer;
  const SimulationResult result = simulate(case_file.scenario, observer);
  if (result.status == RunStatus::InvalidInput) {
    std::cerr << printable(path) << ": " << result.message() << "\nsmacfit: nothing was written\n";
    return kExitBadInput;
  }
  if (result.status == RunStatus::NumericalFailure) {
    std::cerr << printable(path) << ": numerical failure: " << result.message()
              << "\nsmacfit: the run is not usable; nothing was written\n";
    return kExitNumericalFailure;
  }

  if (trace.overflowed()) {
    std::cerr << printable(path) << ": --trace: the trace of this run would be larger than "
              << (TraceCsv::kMaxTraceBytes >> 20)
              << " MiB; shorten simulation.max_time or lengthen the time steps\n"
                 "smacfit: nothing was written\n";
    return kExitBadInput;
  }

  const UnitSystem units = display_unit_system(case_file, unit_system_named(options.units));
  OutputFiles outputs;
  if (report_data) {
    nlohmann::json result_json = simulation_result_json(case_file, result);
    add_report_data(case_file, case_file.scenario, result, history, &result_json, units);
    if (!json_path.empty()) outputs.add_json(json_path, result_json, 2);
    add_figure_outputs(result_json, svg_path, html_path, &outputs);
  }
  if (!trace_path.empty()) outputs.add(trace_path, trace.text());
  if (!options.outline_path.empty())
    outputs.add_json(options.outline_path, outline_json(result), 1);
  outputs.set_stdout(simulation_summary(case_file, result, units));
  return outputs.commit(std::cout, std::cerr);
}

}  // namespace smacfit
