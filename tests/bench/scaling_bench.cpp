// What a run costs as it grows: in time and in vehicles. The targets (medians on the
// project's two-core machine):
//   - `smacfit simulate tests/bench/long-run-out.yaml` (the whole process, default output) at
//     most 1.5 x BM_LongRunOut, the engine's own cost of the same run in process;
//   - 16 vehicles cost at most 2 x per vehicle-second what one vehicle costs (BM_Fleet).
//
// Counters: `per_simulated_s` and `per_vehicle_s` are wall seconds per simulated second and per
// simulated vehicle-second (each vehicle's time until it came to rest, summed).
// Run: build/bench/scaling_bench --benchmark_repetitions=5
#include <benchmark/benchmark.h>

#include <stdexcept>
#include <string>

#include "core/simulate.h"
#include "tests/support/test_scenarios.h"
#include "tools/case/case_reader.h"
#include "tools/report/report_data.h"
#include "tools/report/results_json.h"

namespace smacfit {
namespace {

CaseFile long_run_out_case() {
  const std::string path = std::string(SMACFIT_SOURCE_DIR) + "/tests/bench/long-run-out.yaml";
  CaseReadResult read = read_case_file(path);
  if (!read.ok()) throw std::runtime_error(path + ": " + read.diagnostics.front().to_string());
  return std::move(read.case_file);
}

// The engine alone on the long run-out (about 100 s of simulated time, 10,000 steps).
void BM_LongRunOut(benchmark::State& state) {
  const CaseFile case_file = long_run_out_case();
  double simulated = 0;
  for (auto _ : state) {
    const SimulationResult result = simulate(case_file.scenario);
    benchmark::DoNotOptimize(result.vehicles[0].final_state.position.x());
    simulated += result.end_time;
  }
  state.counters["per_simulated_s"] =
      benchmark::Counter(simulated, benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
}
BENCHMARK(BM_LongRunOut)->Unit(benchmark::kMillisecond);

// The same run with what `simulate --json` adds in process: the history recorded every step and
// the result object with its report data (scene, history, outlines), not written out.
void BM_LongRunOutWithReportData(benchmark::State& state) {
  const CaseFile case_file = long_run_out_case();
  double simulated = 0;
  for (auto _ : state) {
    HistoryRecorder history(case_file.scenario);
    const SimulationResult result = simulate(case_file.scenario, &history);
    nlohmann::json json = simulation_result_json(case_file, result);
    add_report_data(case_file, case_file.scenario, result, history, &json);
    benchmark::DoNotOptimize(json.size());
    simulated += result.end_time;
  }
  state.counters["per_simulated_s"] =
      benchmark::Counter(simulated, benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
}
BENCHMARK(BM_LongRunOutWithReportData)->Unit(benchmark::kMillisecond);

// Layouts of BM_Fleet.
enum Layout : int {
  kSpread = 0,    // four lanes 8 m apart, four cars a lane 30 m apart: nothing touches
  kTouching = 1,  // the same, but in two lanes the leader brakes hard and is rear-ended
};

// `count` crash cars (structure on every side) in lanes of four along +X, braked at 30 % of the
// friction (mu 0.75) from 15 m/s and more by lane (a lane's cars share their speed, so the gaps
// in a lane stay as they are); to rest in about 7-10 s. One car is lane 0's leader alone.
Scenario fleet(int count, Layout layout) {
  Scenario scenario;
  scenario.name = "fleet";
  scenario.surface.friction = 0.75;
  scenario.simulation.max_time = 30.0;
  for (int k = 0; k < count; ++k) {
    const int lane = k / 4;
    const int place = k % 4;  // 0: the lane's leader
    Vehicle car = testing::crash_car("V" + std::to_string(k + 1));
    const bool hard_stop = layout == kTouching && place == 0 && (lane == 0 || lane == 2);
    testing::brake_all(&car, hard_stop ? 0.8 : 0.3);
    scenario.vehicles.push_back(car);
    scenario.start.push_back(testing::start_at(-30.0 * place, 8.0 * lane, 0.0, 15.0 + 2.0 * lane));
  }
  return scenario;
}

void BM_Fleet(benchmark::State& state) {
  const Scenario scenario =
      fleet(static_cast<int>(state.range(0)), static_cast<Layout>(state.range(1)));
  double vehicle_seconds = 0;
  bool contact = false;
  long steps = 0;
  for (auto _ : state) {
    const SimulationResult result = simulate(scenario);
    benchmark::DoNotOptimize(result.vehicles[0].final_state.position.x());
    for (const VehicleOutcome& v : result.vehicles) vehicle_seconds += v.rest_time;
    contact = result.contact;
    steps = result.steps;
  }
  state.counters["per_vehicle_s"] = benchmark::Counter(
      vehicle_seconds, benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
  state.counters["contact"] = contact ? 1 : 0;
  state.counters["steps"] = static_cast<double>(steps);
}
BENCHMARK(BM_Fleet)
    ->ArgNames({"vehicles", "touching"})
    ->Args({1, kSpread})
    ->Args({4, kSpread})
    ->Args({16, kSpread})
    ->Args({16, kTouching})
    ->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace smacfit

BENCHMARK_MAIN();
