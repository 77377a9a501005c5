// CRASH3 speed. Targets (the crash issue): the damage analysis of one six-point crush profile in
// under 10 us; a whole `smacfit crash` run on RICSAC 1 well under 1 s.
#include <benchmark/benchmark.h>

#include <string>

#include "core/crash3.h"
#include "core/trajectory_analysis.h"
#include "tests/support/test_scenarios.h"
#include "tools/case/case_reader.h"
#include "tools/cli/crash_command.h"
#include "tools/report/crash_report.h"

namespace smacfit {
namespace {

// RICSAC 1, vehicle 1 (Chevelle front): the profile and stiffness of cases/ricsac-01.yaml.
Vehicle chevelle() {
  Vehicle car;
  car.id = "V1";
  car.mass = 2096;
  car.yaw_inertia = 5054;
  car.geometry.length = 5.41;
  car.geometry.width = 1.96;
  car.geometry.cg_to_front = 2.51;
  car.geometry.wheelbase = 2.9464;
  car.geometry.cg_to_front_axle = 1.33;
  car.geometry.track_front = 1.55;
  car.geometry.track_rear = 1.55;
  Structure structure;
  structure.crash3[static_cast<std::size_t>(Side::Front)] = Crash3Stiffness{62400, 230000};
  car.structure = structure;
  return car;
}

CrushEvidence chevelle_front_crush() {
  CrushEvidence crush;
  crush.vehicle = 0;
  crush.side = Side::Front;
  crush.width = 1.17;
  crush.offset = 0.36;
  crush.depths = {0.10, 0.14, 0.18, 0.26, 0.31, 0.38};
  crush.pdof = -30.0 * kDegToRad;
  return crush;
}

// The damage analysis alone (D2-D4): zones, energy, force, impulse centre, moment arm, gamma.
void BM_DamageAnalysisSixPoints(benchmark::State& state) {
  const Vehicle car = chevelle();
  const CrushEvidence crush = chevelle_front_crush();
  for (auto _ : state) {
    const DamageAnalysis damage = analyze_damage(crush, car, 0);
    benchmark::DoNotOptimize(damage.gamma);
  }
}
BENCHMARK(BM_DamageAnalysisSixPoints);

// Trajectory analysis of a clockwise spin-out to a known rest (shooting with the engine).
void BM_TrajectoryAnalysisSpinOut(benchmark::State& state) {
  Vehicle car = testing::mid_size_car();
  testing::brake_all(&car, 0.2);
  Scenario scenario = testing::single_vehicle(car, 9.0);
  scenario.start[0].sideslip = 40.0 * kDegToRad;
  scenario.start[0].yaw_rate = 120.0 * kDegToRad;
  const SimulationResult truth = simulate(scenario);
  RestEvidence rest;
  rest.position = truth.vehicles[0].final_state.position;
  rest.heading = truth.vehicles[0].final_state.heading;
  scenario.evidence.rest = {rest};
  for (auto _ : state) {
    const TrajectoryAnalysis analysis = analyze_trajectory(scenario, 0, 0);
    benchmark::DoNotOptimize(analysis.best.speed);
  }
}
BENCHMARK(BM_TrajectoryAnalysisSpinOut)->Unit(benchmark::kMillisecond);

// A whole `smacfit crash` on cases/ricsac-01.yaml: read the case, analyse, build the report and
// the JSON (no file writing, no printing).
void BM_CrashCommandRicsac1(benchmark::State& state) {
  const std::string path = std::string(SMACFIT_SOURCE_DIR) + "/cases/ricsac-01.yaml";
  for (auto _ : state) {
    const CaseReadResult read = read_case_file(path);
    const Crash3CaseAnalysis analysis = analyze_case_crash3(read.case_file.scenario, 0.0);
    const std::string report = crash_report(read.case_file, analysis);
    const std::string json = crash_result_json(read.case_file, analysis).dump(2);
    benchmark::DoNotOptimize(report.size() + json.size());
  }
}
BENCHMARK(BM_CrashCommandRicsac1)->Unit(benchmark::kMicrosecond);

}  // namespace
}  // namespace smacfit

BENCHMARK_MAIN();
