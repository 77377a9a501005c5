// Engine speed. The target: a single-vehicle spin-out from 25 m/s to rest at
// dt = 0.01 s runs at >= 20,000 simulated vehicle-seconds per wall second on one core.
#include <benchmark/benchmark.h>

#include "core/simulate.h"
#include "tests/support/test_scenarios.h"

namespace smacfit {
namespace {

// 25 m/s with 60 deg/s of yaw rate and a 20 deg sideslip, rear wheels locked: the vehicle
// swaps ends and slides to rest in about 5.9 s (68 m of path).
Scenario spin_out_scenario() {
  Vehicle car = testing::mid_size_car();
  for (int w : {static_cast<int>(Wheel::LR), static_cast<int>(Wheel::RR)}) {
    car.controls.brake[w].times = {0.0};
    car.controls.brake[w].values = {1.0};
  }
  Scenario scenario = testing::single_vehicle(car, 25.0);
  scenario.start[0].yaw_rate = 60.0 * kDegToRad;
  scenario.start[0].sideslip = 20.0 * kDegToRad;
  scenario.simulation.dt_trajectory = 0.01;
  return scenario;
}

void BM_SpinOutToRest(benchmark::State& state) {
  const Scenario scenario = spin_out_scenario();
  double simulated_seconds = 0;
  for (auto _ : state) {
    const SimulationResult result = simulate(scenario);
    benchmark::DoNotOptimize(result.vehicles[0].final_state.position.x());
    simulated_seconds += result.end_time;
  }
  state.counters["vehicle_seconds_per_second"] =
      benchmark::Counter(simulated_seconds, benchmark::Counter::kIsRate);
}
BENCHMARK(BM_SpinOutToRest);

}  // namespace
}  // namespace smacfit

BENCHMARK_MAIN();
