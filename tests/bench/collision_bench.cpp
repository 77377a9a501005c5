// Collision speed. The target: a two-vehicle 60 deg front-to-side collision from first
// contact to rest (1 deg radial vectors) in at most 2 ms per simulation on one core.
//
// BM_FrontToSideToRest times the whole run; BM_FrontToSideToSeparation stops the same run at
// the end of the last contact (max_time = separation time of a reference run), so the
// difference is the post-impact trajectory phase. Counters: simulated steps and the share of
// the run's time spent up to separation.
#include <benchmark/benchmark.h>

#include <algorithm>

#include "core/simulate.h"
#include "tests/support/test_scenarios.h"

namespace smacfit {
namespace {

// V1 (1500 kg) along +X at 12 m/s strikes the right side of V2 (1200 kg) crossing at 60 deg at
// 10 m/s, the outlines 1 cm apart at t = 0 (first contact in the first steps); all wheels braked
// at 80 % of the friction (mu 0.75), so both come to rest within about 2 s.
Scenario front_to_side() {
  Vehicle v1 = testing::crash_car("V1");
  Vehicle v2 = testing::crash_car("V2");
  v2.mass = 1200.0;
  v2.yaw_inertia = 1900.0;
  testing::brake_all(&v1, 0.8);
  testing::brake_all(&v2, 0.8);
  // V1's front bumper at X = -0.9 + 2.1 = 1.2 m; V2's right side (heading 60 deg) passes 1 cm
  // ahead of it along V1's axis.
  Scenario scenario = testing::two_body(v1, testing::start_at(-0.9, 0.0, 0.0, 12.0), v2,
                                        testing::start_at(2.3, -1.28, 60.0 * kDegToRad, 10.0));
  scenario.simulation.vector_spacing = 1.0 * kDegToRad;
  scenario.simulation.max_time = 10.0;
  return scenario;
}

double separation_time(const Scenario& scenario) {
  const SimulationResult result = simulate(scenario);
  double end = 0;
  for (const ContactInterval& contact : result.contacts) end = std::max(end, contact.end);
  return end;
}

void BM_FrontToSideToRest(benchmark::State& state) {
  const Scenario scenario = front_to_side();
  long steps = 0;
  long runs = 0;
  double simulated = 0;
  for (auto _ : state) {
    const SimulationResult result = simulate(scenario);
    benchmark::DoNotOptimize(result.vehicles[0].final_state.position.x());
    steps += result.steps;
    simulated += result.end_time;
    ++runs;
  }
  state.counters["steps_per_run"] = static_cast<double>(steps) / static_cast<double>(runs);
  state.counters["simulated_s"] = simulated / static_cast<double>(runs);
}
BENCHMARK(BM_FrontToSideToRest)->Unit(benchmark::kMillisecond);

void BM_FrontToSideToSeparation(benchmark::State& state) {
  Scenario scenario = front_to_side();
  scenario.simulation.max_time = separation_time(scenario);
  long steps = 0;
  long runs = 0;
  for (auto _ : state) {
    const SimulationResult result = simulate(scenario);
    benchmark::DoNotOptimize(result.vehicles[0].final_state.position.x());
    steps += result.steps;
    ++runs;
  }
  state.counters["steps_per_run"] = static_cast<double>(steps) / static_cast<double>(runs);
  state.counters["separation_s"] = scenario.simulation.max_time;
}
BENCHMARK(BM_FrontToSideToSeparation)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace smacfit

BENCHMARK_MAIN();
