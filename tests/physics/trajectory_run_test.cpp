// Physics tests of the trajectory engine (core/simulate.h), the run itself: time-step
// convergence, determinism, numerical trouble and invalid inputs, no allocation in the step loop,
// and the rest criterion; in the executable of trajectory_test.cpp.
// Every expected value is an analytic solution or an independent mechanical relation derived in
// the comment of its test, never a number copied from a run. SAE frame throughout: X up the page,
// Y to the right, headings and yaw rates positive clockwise seen from above; vehicle x forward, y
// right.
//
// The reference vehicle is testing::mid_size_car(): m = 1500 kg, Iz = 2500 kg m^2, a = 1.2 m,
// b = 1.5 m (L = 2.7 m), track 1.5 m; static tire loads W b/2L (front) and W a/2L (rear). The
// mechanics and the scenarios the three files share: tests/support/trajectory_test_support.h.
#include <gtest/gtest.h>

#include <bit>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <limits>
#include <string>
#include <vector>

#include "core/scenario.h"
#include "core/simulate.h"
#include "tests/support/counting_allocator.h"  // defines this executable's operator new
#include "tests/support/physics_test_support.h"
#include "tests/support/test_scenarios.h"
#include "tests/support/trajectory_test_support.h"

namespace smacfit {
namespace {

using testing::body_load;
using testing::BodyLoad;
using testing::kG;
using testing::kLF;
using testing::kRR;
using testing::locked_skid;
using testing::report;
using testing::run_ok;
using testing::spin_out;
using testing::TraceRecord;
using testing::TraceRecorder;
using testing::wheel_offset;

// A braked turn: 15 m/s, 4 deg of steer, all wheels braked at 30 % of the friction.
Scenario braked_turn() {
  Vehicle car = testing::mid_size_car();
  testing::steer_constant(&car, 4.0 * kDegToRad);
  testing::brake_all(&car, 0.3);
  return testing::single_vehicle(car, 15.0);
}

// ---- 7. Time-step convergence ----------------------------------------------------------------

// The scheme is first order: the rest position error is e(dt) ~ c dt. With runs at dt, dt/2,
// dt/4, the differences D1 = |p(dt) - p(dt/2)| ~ c dt/2 and D2 = |p(dt/2) - p(dt/4)| ~ c dt/4,
// so D1 < 1 % of the path and D1/D2 ~ 2 (a second-order scheme would give 4).
TEST(Convergence, HalvingTheStepConvergesAtFirstOrder) {
  struct Case {
    std::string name;
    Scenario scenario;
  };
  const std::vector<Case> cases = {
      {"skid", locked_skid(25.0, 0.75)}, {"turn", braked_turn()}, {"spin-out", spin_out()}};
  for (const Case& c : cases) {
    std::vector<Vec2> rest;
    double path = 0;
    for (double dt : {0.01, 0.005, 0.0025}) {
      Scenario scenario = c.scenario;
      testing::set_time_step(&scenario, dt);
      const SimulationResult result = run_ok(scenario);
      ASSERT_TRUE(result.vehicles[0].at_rest) << c.name;
      rest.push_back(result.vehicles[0].final_state.position);
      path = result.vehicles[0].path_length;
    }
    const double d1 = (rest[0] - rest[1]).norm();
    const double d2 = (rest[1] - rest[2]).norm();
    EXPECT_LT(d1, 0.01 * path) << c.name;
    EXPECT_GT(d1 / d2, 1.6) << c.name;
    EXPECT_LT(d1 / d2, 2.5) << c.name;
    report(c.name + " step-halving change / path", d1 / path);
    report(c.name + " convergence ratio D1/D2", d1 / d2);
  }
}

// ---- 8. Determinism ----------------------------------------------------------------------------

bool same_bits(double x, double y) {
  return std::bit_cast<std::uint64_t>(x) == std::bit_cast<std::uint64_t>(y);
}

bool same_state(const VehicleState& a, const VehicleState& b) {
  return same_bits(a.position.x(), b.position.x()) && same_bits(a.position.y(), b.position.y()) &&
         same_bits(a.heading, b.heading) && same_bits(a.velocity.x(), b.velocity.x()) &&
         same_bits(a.velocity.y(), b.velocity.y()) && same_bits(a.yaw_rate, b.yaw_rate);
}

// The engine is a pure function of the scenario: two runs give the same bits everywhere.
TEST(Determinism, RepeatedRunsAreBitIdentical) {
  Scenario scenario = spin_out();
  scenario.surface.zones = {testing::half_plane_zone(0.4, {5.0, -50.0}, {5.0, 50.0}, true)};
  TraceRecorder first;
  TraceRecorder second;
  const SimulationResult a = run_ok(scenario, &first);
  const SimulationResult b = run_ok(scenario, &second);
  ASSERT_EQ(a.steps, b.steps);
  EXPECT_TRUE(same_bits(a.end_time, b.end_time));
  EXPECT_TRUE(same_state(a.vehicles[0].final_state, b.vehicles[0].final_state));
  EXPECT_TRUE(same_bits(a.vehicles[0].path_length, b.vehicles[0].path_length));
  EXPECT_TRUE(same_bits(a.vehicles[0].rest_time, b.vehicles[0].rest_time));
  ASSERT_EQ(first.records.size(), second.records.size());
  for (std::size_t k = 0; k < first.records.size(); ++k) {
    const TraceRecord& x = first.records[k];
    const TraceRecord& y = second.records[k];
    ASSERT_TRUE(same_bits(x.time, y.time) && same_bits(x.dt, y.dt)) << k;
    ASSERT_TRUE(same_state(x.states[0], y.states[0])) << k;
    for (int w = 0; w < kWheelCount; ++w) {
      const WheelState& p = x.wheels[0][w];
      const WheelState& q = y.wheels[0][w];
      ASSERT_TRUE(same_bits(p.longitudinal_force, q.longitudinal_force) &&
                  same_bits(p.lateral_force, q.lateral_force) &&
                  same_bits(p.slip_angle, q.slip_angle) && same_bits(p.friction, q.friction) &&
                  same_bits(p.position.x(), q.position.x()) &&
                  same_bits(p.position.y(), q.position.y()))
          << k << " wheel " << w;
    }
  }
}

// ---- 10. Numerical trouble -------------------------------------------------------------------

// A diverging integration must come back as NumericalFailure with a message and no vehicle
// results: (a) a turning car with an absurd yaw inertia, 0.01 kg m^2 (the yaw-damping mode,
// lambda = -(C_f a^2 + C_r b^2)/(Iz u), is stable for the explicit step only if
// dt < 2 Iz u/(C_f a^2 + C_r b^2) ~ 1.6e-6 s at 20 m/s), (b) a NaN start speed, (c) an infinite
// start yaw rate.
TEST(NumericalTrouble, DivergenceIsReportedNeverReturned) {
  Vehicle car = testing::mid_size_car();
  car.yaw_inertia = 0.01;
  testing::steer_constant(&car, 3.0 * kDegToRad);
  const SimulationResult tiny = simulate(testing::single_vehicle(car, 20.0));
  EXPECT_EQ(tiny.status, RunStatus::NumericalFailure);
  ASSERT_EQ(tiny.problems.size(), 1u);
  EXPECT_EQ(tiny.problems[0].kind, ProblemKind::NumericalFailure);
  EXPECT_FALSE(tiny.message().empty());
  EXPECT_TRUE(tiny.vehicles.empty());
  std::printf("[ message  ] %s\n", tiny.message().c_str());

  // A start state that is not finite never reaches a step: the rules refuse it as input
  // (StartState::validate), naming the field.
  Scenario nan_start = locked_skid(20.0, 0.7);
  nan_start.start[0].speed = std::numeric_limits<double>::quiet_NaN();
  const SimulationResult nan = simulate(nan_start);
  EXPECT_EQ(nan.status, RunStatus::InvalidInput);
  ASSERT_FALSE(nan.problems.empty());
  EXPECT_EQ(nan.problems[0].kind, ProblemKind::Input);
  EXPECT_NE(nan.message().find(".speed: must be finite"), std::string::npos) << nan.message();
  EXPECT_TRUE(nan.vehicles.empty());

  Scenario nan_yaw = spin_out();
  nan_yaw.start[0].yaw_rate = std::numeric_limits<double>::infinity();
  const SimulationResult inf = simulate(nan_yaw);
  EXPECT_EQ(inf.status, RunStatus::InvalidInput);
  EXPECT_NE(inf.message().find(".yaw_rate: must be finite"), std::string::npos) << inf.message();
  EXPECT_TRUE(inf.vehicles.empty());
}

// Settings the engine cannot run are rejected before any step, naming the field.
TEST(NumericalTrouble, InvalidSettingsAreRejected) {
  struct Case {
    std::string name;
    Scenario scenario;
    std::string field;
  };
  std::vector<Case> cases;
  Scenario s = locked_skid(20.0, 0.7);
  s.simulation.dt_trajectory = 0.0;
  cases.push_back({"zero dt", s, "simulation.dt.trajectory"});
  s = locked_skid(20.0, 0.7);
  s.simulation.max_time = -1.0;
  cases.push_back({"negative max_time", s, "simulation.max_time"});
  s = locked_skid(20.0, 0.7);
  s.simulation.rest_speed = std::numeric_limits<double>::quiet_NaN();
  cases.push_back({"NaN rest speed", s, "simulation.rest.speed"});
  s = locked_skid(20.0, 0.7);
  s.vehicles[0].mass = 0.0;
  cases.push_back({"zero mass", s, "mass"});
  s = locked_skid(20.0, 0.7);
  s.vehicles[0].geometry.cg_to_front_axle = 3.0;  // behind the rear axle
  cases.push_back({"CG outside the wheelbase", s, "cg_to_front_axle"});
  s = locked_skid(20.0, 0.7);
  s.start.clear();
  cases.push_back({"missing start", s, "start"});
  for (const Case& c : cases) {
    TraceRecorder trace;
    const SimulationResult result = simulate(c.scenario, &trace);
    EXPECT_EQ(result.status, RunStatus::InvalidInput) << c.name;
    EXPECT_NE(result.message().find(c.field), std::string::npos)
        << c.name << ": " << result.message();
    EXPECT_TRUE(result.vehicles.empty()) << c.name;
    EXPECT_EQ(result.steps, 0) << c.name;
    EXPECT_TRUE(trace.records.empty()) << c.name;
  }
}

// Friction and tire inputs that are not finite or are negative would be clamped away inside the
// tire model (max(0, NaN) is 0): the run would "complete" on a frictionless road. They must be
// rejected like the simulation settings, naming the field.
TEST(NumericalTrouble, InvalidSurfaceAndTireInputsAreRejected) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  struct Case {
    std::string name;
    Scenario scenario;
    std::string field;
  };
  std::vector<Case> cases;
  Scenario s = locked_skid(20.0, nan);
  cases.push_back({"NaN surface friction", s, "surface.friction"});
  s = locked_skid(20.0, 0.7);
  s.surface.zones = {testing::half_plane_zone(-0.2, {5.0, 0.0}, {5.0, 1.0}, false)};
  cases.push_back({"negative zone friction", s, "surface.zones[0].friction"});
  s = locked_skid(20.0, 0.7);
  s.surface.speed_decrement = nan;
  cases.push_back({"NaN speed decrement", s, "surface.friction_decrement"});
  s = locked_skid(20.0, 0.7);
  s.vehicles[0].tires.friction_multiplier[kRR] = nan;
  cases.push_back({"NaN TIRMU", s, "friction_multiplier"});
  s = locked_skid(20.0, 0.7);
  s.vehicles[0].tires.rolling_resistance = -0.01;
  cases.push_back({"negative rolling resistance", s, "rolling_resistance"});
  s = locked_skid(20.0, 0.7);
  s.vehicles[0].tires.cornering_stiffness[kLF] = nan;
  cases.push_back({"NaN cornering stiffness", s, "cornering_stiffness"});
  s = locked_skid(20.0, 0.7);
  PropertyChange change;
  change.time = 0.5;
  change.friction_multiplier[kLF] = -1.0;
  s.vehicles[0].changes = {change};
  cases.push_back({"negative REREAD multiplier", s, "changes[0]"});
  // A NaN change time would make the next event time NaN-poisoned (a zero-length step for ever).
  s.vehicles[0].changes[0].friction_multiplier[kLF] = 0.5;
  s.vehicles[0].changes[0].time = nan;
  cases.push_back({"NaN REREAD time", s, "changes[0].time"});
  PropertyChange later = change;
  later.friction_multiplier[kLF] = 0.5;
  PropertyChange earlier = later;
  earlier.time = 0.3;
  s.vehicles[0].changes = {later, earlier};
  cases.push_back({"unsorted REREAD", s, "changes[1].time"});
  for (const Case& c : cases) {
    const SimulationResult result = simulate(c.scenario);
    EXPECT_EQ(result.status, RunStatus::InvalidInput) << c.name;
    EXPECT_NE(result.message().find(c.field), std::string::npos)
        << c.name << ": " << result.message();
    EXPECT_TRUE(result.vehicles.empty()) << c.name;
  }
}

// ---- 11. No allocation in the step loop --------------------------------------------------------

// The same vehicles for 1 s and for 10 s (10x the steps), with every feature of the step in
// use: steer and brake tables, a friction zone, the speed decrement, a property change, an
// observer. Allocations must not depend on the number of steps.
TEST(Allocation, StepLoopDoesNotAllocate) {
  Vehicle car = testing::mid_size_car();
  car.controls.steer.times = {0.0, 2.0, 4.0};
  car.controls.steer.values = {0.0, 1.0 * kDegToRad, -1.0 * kDegToRad};
  for (TimeTable& brake : car.controls.brake) {
    brake.times = {0.0, 3.0};
    brake.values = {0.0, 0.02};
  }
  PropertyChange change;
  change.time = 0.5;
  change.friction_multiplier[kLF] = 0.9;
  car.changes = {change};
  Scenario scenario = testing::single_vehicle(car, 30.0);
  scenario.surface.speed_decrement = 0.002;
  scenario.surface.zones = {testing::half_plane_zone(0.5, {100.0, -50.0}, {100.0, 50.0}, false)};

  auto allocations_for = [&](double max_time, long* steps) {
    Scenario s = scenario;
    s.simulation.max_time = max_time;
    testing::CountingObserver observer;
    const testing::CountedRun run = testing::run_counting_allocations(s, &observer);
    EXPECT_EQ(run.result.status, RunStatus::Completed) << run.result.message();
    EXPECT_FALSE(run.result.vehicles.empty() || run.result.vehicles[0].at_rest);
    *steps = run.result.steps;
    return run.allocations;
  };
  long short_steps = 0;
  long long_steps = 0;
  const long short_run = allocations_for(1.0, &short_steps);
  const long long_run = allocations_for(10.0, &long_steps);
  EXPECT_EQ(long_steps, 10 * short_steps);
  EXPECT_GT(short_run, 0);  // the counter works (the result itself allocates)
  EXPECT_EQ(short_run, long_run) << "steps " << short_steps << " vs " << long_steps;
  report("allocations per run (1 s)", static_cast<double>(short_run));
  report("allocations per run (10 s)", static_cast<double>(long_run));
}

// ---- 12. Rest criterion ------------------------------------------------------------------------

// With rest_speed = 3 m/s a locked skid (v_k = v0 - k mu g dt exactly on the grid) is at rest at
// the first grid time where v_k < 3 m/s: k* = floor((v0 - 3)/(mu g dt)) + 1, and its position is
// the semi-implicit sum x = dt sum_{j=1..k*} v_j = dt (k* v0 - mu g dt k*(k*+1)/2).
TEST(RestCriterion, AtRestAtTheFirstStepBelowTheSpeedThreshold) {
  const double v0 = 20.0;
  const double mu = 0.8;
  Scenario scenario = locked_skid(v0, mu);
  scenario.simulation.rest_speed = 3.0;
  const double dt = scenario.simulation.dt_trajectory;
  const double a = mu * kG;
  const double k_star = std::floor((v0 - 3.0) / (a * dt)) + 1;
  const SimulationResult result = run_ok(scenario);
  const VehicleOutcome& out = result.vehicles[0];
  ASSERT_TRUE(out.at_rest);
  EXPECT_NEAR(out.rest_time, k_star * dt, 1e-9);
  EXPECT_NEAR(out.final_state.position.x(), dt * (k_star * v0 - a * dt * k_star * (k_star + 1) / 2),
              1e-9);
  EXPECT_EQ(out.final_state.speed(), 0.0);  // frozen at rest
  EXPECT_EQ(result.end_time, out.rest_time);
}

// Both conditions are needed: a car turning on the spot below rest_speed but above
// rest_yaw_rate keeps moving until the yaw rate has fallen below it. The state at the rest time
// is reconstructed from the last record by one semi-implicit step with the recorded forces
// (V' = V + F dt/m, r' = r + M dt/Iz) and must satisfy both thresholds, while every earlier
// record violates at least one.
TEST(RestCriterion, NeedsBothSpeedAndYawRateBelowThresholds) {
  Scenario scenario = spin_out();
  scenario.start[0].speed = 0.01;  // below rest_speed = 0.05 m/s
  scenario.start[0].yaw_rate = 30.0 * kDegToRad;
  const Vehicle& car = scenario.vehicles[0];
  const SimulationSettings& sim = scenario.simulation;
  TraceRecorder trace;
  const SimulationResult result = run_ok(scenario, &trace);
  const VehicleOutcome& out = result.vehicles[0];
  ASSERT_TRUE(out.at_rest);
  EXPECT_GT(out.rest_time, 0.05);
  const auto& recs = trace.records;
  ASSERT_GE(recs.size(), 2u);
  for (std::size_t k = 0; k + 1 < recs.size(); ++k) {
    const VehicleState& s = recs[k].states[0];
    EXPECT_FALSE(s.speed() < sim.rest_speed && std::abs(s.yaw_rate) < sim.rest_yaw_rate)
        << recs[k].time;
  }
  const TraceRecord& before = recs[recs.size() - 2];
  const double dt = out.rest_time - before.time;
  EXPECT_NEAR(dt, sim.dt_trajectory, 1e-12);
  const BodyLoad load = body_load(car, before.states[0], before.wheels[0]);
  const Vec2 v_rest = before.states[0].velocity + load.earth_force * (dt / car.mass);
  const double r_rest = before.states[0].yaw_rate + load.moment * dt / car.yaw_inertia;
  EXPECT_LT(v_rest.norm(), sim.rest_speed);
  EXPECT_LT(std::abs(r_rest), sim.rest_yaw_rate);
  EXPECT_EQ(out.final_state.yaw_rate, 0.0);

  // Already below both thresholds at t = 0: at rest at once, no step taken.
  Scenario parked = locked_skid(0.01, 0.7);
  const SimulationResult still = run_ok(parked);
  EXPECT_TRUE(still.vehicles[0].at_rest);
  EXPECT_EQ(still.vehicles[0].rest_time, 0.0);
  EXPECT_EQ(still.steps, 0);
}

// A vehicle at rest has zero velocity, so no contact point slides or rolls and every tire force
// is zero; the records must say so (not repeat the forces of the last moving step), and they must
// still show the real contact points: CG + R(psi) rho_i.
TEST(RestCriterion, VehicleAtRestCarriesNoTireForce) {
  for (double v0 : {20.0, 0.0}) {  // skids to rest; parked from the start
    const Scenario scenario = locked_skid(v0, 0.7);
    const Vehicle& car = scenario.vehicles[0];
    TraceRecorder trace;
    run_ok(scenario, &trace);
    ASSERT_FALSE(trace.records.empty());
    const TraceRecord& last = trace.records.back();
    ASSERT_TRUE(last.at_rest[0]);
    const VehicleState& s = last.states[0];
    for (int w = 0; w < kWheelCount; ++w) {
      const WheelState& ws = last.wheels[0][w];
      EXPECT_EQ(ws.longitudinal_force, 0.0) << "v0 " << v0 << " wheel " << w;
      EXPECT_EQ(ws.lateral_force, 0.0) << "v0 " << v0 << " wheel " << w;
      const Vec2 rho = wheel_offset(car, w);
      const Vec2 contact =
          s.position + Vec2{std::cos(s.heading) * rho.x() - std::sin(s.heading) * rho.y(),
                            std::sin(s.heading) * rho.x() + std::cos(s.heading) * rho.y()};
      EXPECT_NEAR((ws.position - contact).norm(), 0.0, 1e-12) << "v0 " << v0 << " wheel " << w;
      EXPECT_DOUBLE_EQ(ws.friction, 0.7) << "v0 " << v0 << " wheel " << w;
    }
  }
}

// When max_time comes first the vehicle is reported as still moving, with rest_time equal to
// the end time; a max_time off the step grid is reached exactly by a shortened last step.
TEST(RestCriterion, MaxTimeFirstReportsStillMoving) {
  Vehicle car = testing::mid_size_car();
  Scenario scenario = testing::single_vehicle(car, 20.0);
  scenario.simulation.max_time = 1.234;
  const SimulationResult result = run_ok(scenario);
  ASSERT_EQ(result.vehicles.size(), 1u);
  EXPECT_FALSE(result.vehicles[0].at_rest);
  EXPECT_DOUBLE_EQ(result.end_time, 1.234);
  EXPECT_EQ(result.vehicles[0].rest_time, result.end_time);
  EXPECT_EQ(result.steps, 124);  // 123 full steps of 0.01 s and one of 0.004 s
  EXPECT_GT(result.vehicles[0].final_state.speed(), scenario.simulation.rest_speed);
}

}  // namespace
}  // namespace smacfit
