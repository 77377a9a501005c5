// Physics tests of the trajectory engine (core/simulate.h), braking and friction: the locked-wheel
// skid, friction zones, rolling resistance, TIRMU and REREAD, friction decreasing with speed.
// Beside it, in the same executable: cornering and spin-out (trajectory_handling_test.cpp), and
// the run itself (trajectory_run_test.cpp).
// Every expected value is an analytic solution or an independent mechanical relation derived in
// the comment of its test, never a number copied from a run. SAE frame throughout: X up the page,
// Y to the right, headings and yaw rates positive clockwise seen from above; vehicle x forward, y
// right.
//
// The reference vehicle is testing::mid_size_car(): m = 1500 kg, Iz = 2500 kg m^2, a = 1.2 m,
// b = 1.5 m (L = 2.7 m), track 1.5 m; static tire loads W b/2L (front) and W a/2L (rear). The
// mechanics and the scenarios the three files share: tests/support/trajectory_test_support.h.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <string>

#include "core/scenario.h"
#include "core/simulate.h"
#include "tests/support/physics_test_support.h"
#include "tests/support/test_scenarios.h"
#include "tests/support/trajectory_test_support.h"

namespace smacfit {
namespace {

using testing::kG;
using testing::kLF;
using testing::kLR;
using testing::kRF;
using testing::kRR;
using testing::locked_skid;
using testing::report;
using testing::run_ok;
using testing::TraceRecord;
using testing::TraceRecorder;

// ---- 1. Locked-wheel straight skid -----------------------------------------------------------

// Four locked wheels on a uniform surface give the constant deceleration mu g (sum of mu Fz over
// the tires = mu W), so the CG stops after v^2/(2 mu g) in v/(mu g). The semi-implicit step
// shortens the distance by about v dt/2 (sum of v_k dt with v_k = v0 - k a dt), well under 1 %.
TEST(StraightSkid, LockedWheelsStopInVSquaredOverTwoMuG) {
  double worst_distance = 0;
  double worst_time = 0;
  for (double v0 : {15.0, 25.0, 35.0}) {
    for (double mu : {0.3, 0.55, 0.8}) {
      const Scenario scenario = locked_skid(v0, mu);
      const SimulationResult result = run_ok(scenario);
      ASSERT_EQ(result.status, RunStatus::Completed);
      const VehicleOutcome& out = result.vehicles[0];
      ASSERT_TRUE(out.at_rest);
      const double d_exact = v0 * v0 / (2 * mu * kG);
      const double t_exact = v0 / (mu * kG);
      const double d = out.final_state.position.x();
      EXPECT_NEAR(d, d_exact, 0.01 * d_exact) << "v0 " << v0 << " mu " << mu;
      EXPECT_NEAR(out.rest_time, t_exact, 0.01 * t_exact) << "v0 " << v0 << " mu " << mu;
      EXPECT_NEAR(d, d_exact, v0 * scenario.simulation.dt_trajectory);  // first-order bound
      EXPECT_NEAR(out.path_length, d, 1e-9 * d);                        // straight line
      EXPECT_NEAR(out.final_state.position.y(), 0.0, 1e-9);
      EXPECT_NEAR(out.final_state.heading, 0.0, 1e-12);
      worst_distance = std::max(worst_distance, std::abs(d / d_exact - 1));
      worst_time = std::max(worst_time, std::abs(out.rest_time / t_exact - 1));
    }
  }
  report("skid distance worst relative error", worst_distance);
  report("skid time worst relative error", worst_time);
}

// ---- 2. Friction zones -------------------------------------------------------------------------

// Locked skid along +X from mu1 into a half-plane X > Xb of mu2. With static loads the front
// tires (total W b/L) reach the boundary when the CG is at Xb - a, the rear tires (W a/L) when it
// is at Xb + b. Piecewise constant deceleration:
//   CG < Xb - a:          a1  = mu1 g
//   Xb - a .. Xb + b:     a12 = g (mu2 b + mu1 a) / L   (over the distance L)
//   CG > Xb + b:          a2  = mu2 g
// and v^2 falls by 2 a_i times the distance in each phase. If the car gets through the whole
// transition, the work-energy balance sum(mu_i Fz_i s_i) = m v0^2/2 makes the answer equal to a
// CG-crossing model (the CG is the load-weighted centroid of the contacts); if it stops while
// straddling, the two differ, which the second case uses to make the comparison discriminating.
double axle_crossing_distance(double v0, double mu1, double mu2, double xb, double a, double b) {
  const double l = a + b;
  const double a1 = mu1 * kG;
  const double a12 = kG * (mu2 * b + mu1 * a) / l;
  const double a2 = mu2 * kG;
  const double x1 = xb - a;
  const double v1sq = v0 * v0 - 2 * a1 * x1;
  if (v1sq <= 0) return v0 * v0 / (2 * a1);
  const double v2sq = v1sq - 2 * a12 * l;
  if (v2sq <= 0) return x1 + v1sq / (2 * a12);
  return xb + b + v2sq / (2 * a2);
}

TEST(FrictionZones, SkidIntoLowFrictionHalfPlaneMatchesAxleCrossingSolution) {
  const double mu1 = 0.8;
  const double mu2 = 0.3;
  struct Case {
    double v0, xb;
    bool stops_straddling;
  };
  for (const Case& c : {Case{20.0, 10.0, false}, Case{18.0, 21.0, true}}) {
    Scenario scenario = locked_skid(c.v0, mu1);
    // Line from (Xb, 0) towards +Y; the side to its left (90 deg anticlockwise from +Y, seen
    // from above) is +X, so right_side = false selects X > Xb.
    scenario.surface.zones = {testing::half_plane_zone(mu2, {c.xb, 0.0}, {c.xb, 1.0}, false)};
    const Vehicle& car = scenario.vehicles[0];
    const double a = car.geometry.cg_to_front_axle;
    const double b = car.geometry.cg_to_rear_axle();
    const double expected = axle_crossing_distance(c.v0, mu1, mu2, c.xb, a, b);
    ASSERT_EQ(c.stops_straddling, expected < c.xb + b && expected > c.xb - a);
    const SimulationResult result = run_ok(scenario);
    ASSERT_EQ(result.status, RunStatus::Completed);
    const double d = result.vehicles[0].final_state.position.x();
    EXPECT_NEAR(d, expected, 0.01 * expected) << "v0 " << c.v0 << " Xb " << c.xb;
    EXPECT_NEAR(result.vehicles[0].final_state.heading, 0.0, 1e-12);  // symmetric: no yaw
    report("zone skid relative error (v0 " + std::to_string(c.v0) + ")", d / expected - 1);
    if (c.stops_straddling) {
      // A CG-crossing model would stop before the boundary at v0^2/(2 mu1 g); it is more than
      // 1.5 % off, so this case distinguishes per-wheel zone evaluation.
      const double cg_model = std::min(c.v0 * c.v0 / (2 * mu1 * kG), c.xb);
      EXPECT_GT(std::abs(cg_model / expected - 1), 0.015);
      EXPECT_GT(std::abs(d - cg_model), 0.5 * std::abs(expected - cg_model));
    }
  }
}

// Split-mu braking: left wheels on mu_L = 0.8, right wheels on mu_R = 0.3 (zone Y > 0, to the
// right of the directed line along +X). The braking forces -mu Fz act at y = -T/2 (left) and
// +T/2 (right), so M = sum(-y Fx) = (T/2)(W/2)(mu_R - mu_L) < 0: the stronger left side yaws the
// car to the left (counter-clockwise, negative SAE yaw rate). On the first step no wheel has
// lateral velocity yet, so r(dt) = M dt / Iz exactly.
TEST(FrictionZones, SplitFrictionBrakingYawsTowardTheHighFrictionSide) {
  const double mu_left = 0.8;
  const double mu_right = 0.3;
  Scenario scenario = locked_skid(20.0, mu_left);
  scenario.surface.zones = {testing::half_plane_zone(mu_right, {-1e3, 0.0}, {1e3, 0.0}, true)};
  TraceRecorder trace;
  const SimulationResult result = run_ok(scenario, &trace);
  ASSERT_GE(trace.records.size(), 60u);
  const Vehicle& car = scenario.vehicles[0];
  const auto& w0 = trace.records[0].wheels[0];
  EXPECT_DOUBLE_EQ(w0[kLF].friction, mu_left);
  EXPECT_DOUBLE_EQ(w0[kLR].friction, mu_left);
  EXPECT_DOUBLE_EQ(w0[kRF].friction, mu_right);
  EXPECT_DOUBLE_EQ(w0[kRR].friction, mu_right);

  const double weight = car.mass * kG;
  const double moment = 0.5 * car.geometry.track_front * 0.5 * weight * (mu_right - mu_left);
  const double dt = scenario.simulation.dt_trajectory;
  const double r1 = trace.records[1].states[0].yaw_rate;
  EXPECT_NEAR(r1, moment * dt / car.yaw_inertia, 1e-9 * std::abs(moment * dt / car.yaw_inertia));
  EXPECT_LT(r1, 0.0);
  // The yaw keeps its sign while the car slides, and the car ends up turned to the left.
  for (const TraceRecord& rec : trace.records) {
    if (rec.time > 0.0 && rec.time <= 1.0) {
      EXPECT_LT(rec.states[0].yaw_rate, 0.0) << rec.time;
    }
  }
  EXPECT_LT(result.vehicles[0].final_state.heading, -10.0 * kDegToRad);
  report("split-mu final heading (deg)", result.vehicles[0].final_state.heading * kRadToDeg);
}

// ---- 4. Rolling resistance -------------------------------------------------------------------

// Free rolling straight ahead: each tire resists with c_rr Fz, the sum is c_rr W, so the speed
// falls on the line v(t) = v0 - c_rr g t. A constant force is integrated exactly by the
// semi-implicit step, so the line holds at every step to round-off.
TEST(RollingResistance, FreeRollingDeceleratesAtCrrG) {
  const double c_rr = 0.015;
  const double v0 = 20.0;
  Vehicle car = testing::mid_size_car();
  car.tires.rolling_resistance = c_rr;
  Scenario scenario = testing::single_vehicle(car, v0);
  scenario.simulation.max_time = 5.0;
  TraceRecorder trace;
  run_ok(scenario, &trace);
  ASSERT_EQ(trace.records.size(), 501u);  // t = 0, 0.01, ..., 5 s (the last is the final record)
  for (const TraceRecord& rec : trace.records) {
    EXPECT_NEAR(rec.states[0].speed(), v0 - c_rr * kG * rec.time, 1e-9 * v0) << rec.time;
    EXPECT_NEAR(rec.states[0].position.y(), 0.0, 1e-12);
  }
  const TraceRecord& last = trace.records.back();
  EXPECT_NEAR(last.time, 5.0, 1e-12);
  EXPECT_NEAR(last.states[0].speed(), v0 - c_rr * kG * 5.0, 1e-9 * v0);
}

// ---- 6. TIRMU and REREAD -----------------------------------------------------------------------

// TIRMU k on a tire scales its available friction: locked skid deceleration is
// g mu (sum k_i Fz_i)/W. All four at 0.6: d = v^2/(2 0.6 mu g). Rear pair at 0.5:
// sum k_i Fz_i / W = (b + 0.5 a)/L, so the skid is longer by L/(b + 0.5 a) = 1.2857.
TEST(PropertyChanges, TirmuOnBrakedWheelsLengthensTheSkid) {
  const double v0 = 20.0;
  const double mu = 0.8;
  const Scenario base = locked_skid(v0, mu);
  const double d_base = run_ok(base).vehicles[0].final_state.position.x();

  Scenario all = base;
  all.vehicles[0].tires.friction_multiplier = {0.6, 0.6, 0.6, 0.6};
  const double d_all = run_ok(all).vehicles[0].final_state.position.x();
  const double all_expected = v0 * v0 / (2 * 0.6 * mu * kG);
  EXPECT_NEAR(d_all, all_expected, 0.01 * all_expected);

  Scenario rear = base;
  rear.vehicles[0].tires.friction_multiplier[kLR] = 0.5;
  rear.vehicles[0].tires.friction_multiplier[kRR] = 0.5;
  const Geometry& geo = base.vehicles[0].geometry;
  const double share = (geo.cg_to_rear_axle() + 0.5 * geo.cg_to_front_axle) / geo.wheelbase;
  const double rear_expected = v0 * v0 / (2 * share * mu * kG);
  const SimulationResult rear_result = run_ok(rear);
  EXPECT_NEAR(rear_result.vehicles[0].final_state.position.x(), rear_expected,
              0.01 * rear_expected);
  EXPECT_NEAR(rear_result.vehicles[0].final_state.heading, 0.0, 1e-12);
  EXPECT_GT(d_all, d_base);
  EXPECT_GT(rear_result.vehicles[0].final_state.position.x(), d_base);
  report("TIRMU rear-pair skid relative error",
         rear_result.vehicles[0].final_state.position.x() / rear_expected - 1);
}

// Deceleration between consecutive records of a straight locked skid (m/s^2).
double deceleration(const TraceRecord& from, const TraceRecord& to) {
  return (from.states[0].speed() - to.states[0].speed()) / (to.time - from.time);
}

// REREAD: the multiplier of all four tires drops from 1 to 0.5 at t = 0.35 s. The steps before
// must decelerate at mu g and the steps from 0.35 s on at 0.5 mu g (the change applies to the
// forces evaluated at 0.35 s); 0.35 is on the 0.01 s grid, so no step is shortened.
TEST(PropertyChanges, RereadOnTheStepGridTakesEffectExactlyThen) {
  const double mu = 0.8;
  Scenario scenario = locked_skid(20.0, mu);
  PropertyChange change;
  change.time = 0.35;
  change.friction_multiplier = {0.5, 0.5, 0.5, 0.5};
  scenario.vehicles[0].changes = {change};
  TraceRecorder trace;
  const SimulationResult result = run_ok(scenario, &trace);
  const auto& recs = trace.records;
  std::size_t at = 0;
  for (std::size_t k = 0; k < recs.size(); ++k) {
    if (std::abs(recs[k].time - 0.35) < 1e-12) at = k;
  }
  ASSERT_EQ(at, 35u);  // the 35th step ends on 0.35 s
  ASSERT_GT(recs.size(), at + 101);
  for (std::size_t k = 1; k <= at; ++k) EXPECT_NEAR(recs[k].dt, 0.01, 1e-15) << k;
  for (std::size_t k = 0; k < at; ++k) {
    EXPECT_NEAR(deceleration(recs[k], recs[k + 1]), mu * kG, 1e-9) << recs[k].time;
  }
  for (std::size_t k = at; k < at + 100; ++k) {
    EXPECT_NEAR(deceleration(recs[k], recs[k + 1]), 0.5 * mu * kG, 1e-9) << recs[k].time;
  }
  // Distance: mu g for 0.35 s, then 0.5 mu g to rest (within the 1 % discretisation margin).
  const double v1 = 20.0 - mu * kG * 0.35;
  const double expected = 20.0 * 0.35 - 0.5 * mu * kG * 0.35 * 0.35 + v1 * v1 / (2 * 0.5 * mu * kG);
  EXPECT_NEAR(result.vehicles[0].final_state.position.x(), expected, 0.01 * expected);
  EXPECT_GT(result.vehicles[0].final_state.position.x(),
            run_ok(locked_skid(20.0, mu)).vehicles[0].final_state.position.x());
}

// A change between grid points (0.355 s) shortens the step to land on it: the record at 0.355 s
// follows a 0.005 s step, the deceleration switches there, and the grid resumes from 0.355 s.
TEST(PropertyChanges, RereadBetweenGridPointsShortensTheStep) {
  const double mu = 0.8;
  Scenario scenario = locked_skid(20.0, mu);
  PropertyChange change;
  change.time = 0.355;
  change.friction_multiplier = {0.5, 0.5, 0.5, 0.5};
  scenario.vehicles[0].changes = {change};
  TraceRecorder trace;
  run_ok(scenario, &trace);
  const auto& recs = trace.records;
  ASSERT_GT(recs.size(), 40u);
  EXPECT_DOUBLE_EQ(recs[36].time, 0.355);
  EXPECT_NEAR(recs[36].dt, 0.005, 1e-12);
  EXPECT_NEAR(recs[37].time, 0.365, 1e-12);
  EXPECT_NEAR(recs[37].dt, 0.01, 1e-12);
  EXPECT_NEAR(deceleration(recs[35], recs[36]), mu * kG, 1e-9);
  EXPECT_NEAR(deceleration(recs[36], recs[37]), 0.5 * mu * kG, 1e-9);
}

// REREAD of the rolling resistance: free rolling decelerates at c1 g before t = 1 s and at c2 g
// after, so v(2 s) = v0 - (c1 + c2) g * 1 s.
TEST(PropertyChanges, RereadRollingResistanceChangesTheDeceleration) {
  Vehicle car = testing::mid_size_car();
  car.tires.rolling_resistance = 0.01;
  PropertyChange change;
  change.time = 1.0;
  change.rolling_resistance = 0.2;  // e.g. a rim on the road
  car.changes = {change};
  Scenario scenario = testing::single_vehicle(car, 20.0);
  scenario.simulation.max_time = 2.0;
  const SimulationResult result = run_ok(scenario);
  EXPECT_NEAR(result.vehicles[0].final_state.speed(), 20.0 - (0.01 + 0.2) * kG, 1e-9);
}

// ---- 9. Friction decreasing with speed -------------------------------------------------------

// m-smac speed decrement mu = mu0 (1 - C v). A locked straight skid obeys
// dv/dt = -mu0 g (1 - C v). With v dv = -mu0 g (1 - C v) dx:
//   d = (1/(mu0 g)) * integral_0^v0 v/(1 - C v) dv = (1/(mu0 g)) (-v0/C - ln(1 - C v0)/C^2),
//   t = (1/(mu0 g)) * integral_0^v0 dv/(1 - C v) = -ln(1 - C v0) / (C mu0 g),
// valid for C v0 < 1 (both tend to v0^2/(2 mu0 g), v0/(mu0 g) as C -> 0).
TEST(SpeedDecrement, LockedSkidMatchesClosedForm) {
  const double mu0 = 0.7;
  const double c = 0.0003 / 0.0254;    // 0.0003 s/in (m-smac's wet-road value) in s/m
  for (double v0 : {15.0, 26.8224}) {  // 26.8224 m/s = 60 mph
    Scenario scenario = locked_skid(v0, mu0);
    scenario.surface.speed_decrement = c;
    const SimulationResult result = run_ok(scenario);
    ASSERT_TRUE(result.vehicles[0].at_rest);
    const double d_exact = (-v0 / c - std::log(1 - c * v0) / (c * c)) / (mu0 * kG);
    const double t_exact = -std::log(1 - c * v0) / (c * mu0 * kG);
    const double d = result.vehicles[0].final_state.position.x();
    EXPECT_NEAR(d, d_exact, 0.01 * d_exact) << v0;
    EXPECT_NEAR(result.vehicles[0].rest_time, t_exact, 0.01 * t_exact) << v0;
    // The decrement matters: the constant-mu answer is far outside the tolerance.
    EXPECT_GT(d_exact / (v0 * v0 / (2 * mu0 * kG)) - 1, 0.05);
    report("speed-decrement skid relative error (v0 " + std::to_string(v0) + ")", d / d_exact - 1);
  }
}

// Design note G7: mu0 = 0.70, C = 0.0003 s/in gives 0.626, 0.552, 0.478 at 20, 40, 60 mph
// (0.70 (1 - 0.0003 * 352 k in/s), k = 1, 2, 3). The wheel friction of the first step must match.
TEST(SpeedDecrement, WheelFrictionMatchesDesignNoteValues) {
  const double expected[] = {0.626, 0.552, 0.478};
  for (int k = 1; k <= 3; ++k) {
    Scenario scenario = locked_skid(k * 20 * 0.44704, 0.70);  // 1 mph = 0.44704 m/s
    scenario.surface.speed_decrement = 0.0003 / 0.0254;
    scenario.simulation.max_time = 0.01;
    TraceRecorder trace;
    run_ok(scenario, &trace);
    ASSERT_FALSE(trace.records.empty());
    for (int w = 0; w < kWheelCount; ++w) {
      EXPECT_NEAR(trace.records[0].wheels[0][w].friction, expected[k - 1], 5e-4) << k * 20;
    }
  }
}

}  // namespace
}  // namespace smacfit
