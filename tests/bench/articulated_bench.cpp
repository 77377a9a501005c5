// Articulated vehicles. The targets: trailers do not slow plain simulations (compare
// smacfit_collision_bench and smacfit_bench with the figures before trailers existed), and the
// articulated lane change runs much faster with the exact hitch than with the seed's spring
// coupling, which needs a smaller step (tests/physics/extensions_test.cpp: the spring runs away
// at 0.02 s; both agree within 2 % with the hitch at 0.02 s and the spring at 0.001 s; with a
// car towing a light trailer the spring runs away at 0.01 s and the hitch is within 2 % at
// 0.03 s).
#include <benchmark/benchmark.h>

#include "core/simulate.h"
#include "tests/support/test_scenarios.h"

namespace smacfit {
namespace {

// A 6 s lane change built by `lane_change` (a test scenario taking the step, s) at the step
// state.range(0) microseconds, with the hitch held as `hitch` says.
void run_lane_change(benchmark::State& state, Scenario (*lane_change)(double),
                     EngineOptions::Hitch hitch) {
  const Scenario scenario = lane_change(static_cast<double>(state.range(0)) * 1e-6);
  EngineOptions options;
  options.hitch = hitch;
  for (auto _ : state) {
    const SimulationResult result = simulate(scenario, nullptr, options);
    benchmark::DoNotOptimize(result.trailers[0].articulation);
  }
}

// The tractor-semitrailer of testing::lane_change.
void BM_LaneChangeExactHitch(benchmark::State& state) {
  run_lane_change(state, testing::lane_change, EngineOptions::Hitch::Constraint);
}
BENCHMARK(BM_LaneChangeExactHitch)->Arg(20000)->Arg(10000)->Unit(benchmark::kMicrosecond);

void BM_LaneChangeSpringHitch(benchmark::State& state) {
  run_lane_change(state, testing::lane_change, EngineOptions::Hitch::Spring);
}
BENCHMARK(BM_LaneChangeSpringHitch)->Arg(10000)->Arg(1000)->Unit(benchmark::kMicrosecond);

// A car towing a light trailer (testing::car_trailer_lane_change): the spring runs away above
// 5 ms; the exact hitch at 30 ms gives the same answer within 2 %.
void BM_CarTrailerExactHitch(benchmark::State& state) {
  run_lane_change(state, testing::car_trailer_lane_change, EngineOptions::Hitch::Constraint);
}
BENCHMARK(BM_CarTrailerExactHitch)->Arg(30000)->Arg(10000)->Unit(benchmark::kMicrosecond);

void BM_CarTrailerSpringHitch(benchmark::State& state) {
  run_lane_change(state, testing::car_trailer_lane_change, EngineOptions::Hitch::Spring);
}
BENCHMARK(BM_CarTrailerSpringHitch)->Arg(5000)->Arg(1000)->Unit(benchmark::kMicrosecond);

}  // namespace
}  // namespace smacfit

BENCHMARK_MAIN();
