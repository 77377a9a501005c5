// libFuzzer target: what `smacfit simulate --json --svg --html` does with a case that passes
// `check`: the run, the result object with its report data, the scene diagram and the report
// page. The run is capped (1 s of simulated time, steps of at least 1 ms) so that each input
// takes milliseconds; the case's own limits are tested by the CLI suites.
#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <string>

#include "core/simulate.h"
#include "tools/case/case_reader.h"
#include "tools/case/case_rules.h"
#include "tools/report/html_report.h"
#include "tools/report/report_data.h"
#include "tools/report/results_json.h"
#include "tools/report/scene_svg.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  smacfit::CaseReadResult read = smacfit::read_case_text(text, "fuzz.yaml");
  if (!read.ok()) return 0;
  smacfit::CaseFile& case_file = read.case_file;
  if (!smacfit::case_problems(case_file, smacfit::CaseCommand::Simulate).empty()) return 0;
  smacfit::SimulationSettings& sim = case_file.scenario.simulation;
  sim.max_time = std::min(sim.max_time, 1.0);
  sim.dt_trajectory = std::max(sim.dt_trajectory, 0.01);
  sim.dt_collision = std::max(sim.dt_collision, 0.001);
  sim.dt_separation = std::max(sim.dt_separation, 0.005);
  smacfit::HistoryRecorder history(case_file.scenario);
  const smacfit::SimulationResult result = smacfit::simulate(case_file.scenario, &history);
  if (result.status != smacfit::RunStatus::Completed) return 0;
  nlohmann::json json = smacfit::simulation_result_json(case_file, result);
  smacfit::add_report_data(case_file, case_file.scenario, result, history, &json);
  (void)json.dump(2, ' ', false, nlohmann::json::error_handler_t::replace);
  (void)smacfit::outline_json(result).dump(1);
  (void)smacfit::scene_svg(json);
  (void)smacfit::html_report(json);
  return 0;
}
