// Physics tests of the SMAC-87 impulsive constraints between interlocked structures inside the
// engine (core/joint_step.cpp, ImpulsiveConstraint, SMAC-87 SNAG); in the executable of
// extensions_steer_test.cpp.
// Each test checks measured quantities against an analytic expectation or a conservation law
// derived in its comment; measured values are printed ("[ measured ]") so the log documents them.
// SAE frame: X up the page, Y to the right, headings and yaw rates positive clockwise seen from
// above; vehicle x forward, y right (left = -y). What the three files share (the bit-for-bit
// comparison, the sliding car): tests/support/smac87_test_support.h.
//
// Reference car: testing::mid_size_car() (m = 1500 kg, Iz = 2500 kg m^2, 4.6 m x 1.8 m, CG 2.1 m
// behind the front bumper, a = 1.2 m, b = 1.5 m, L = 2.7 m, track 1.5 m); crash_car() adds a
// uniform Kv = 7e5 N/m^2 structure.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include "core/scenario.h"
#include "core/simulate.h"
#include "tests/support/physics_test_support.h"
#include "tests/support/smac87_test_support.h"
#include "tests/support/test_scenarios.h"

namespace smacfit {
namespace {

using testing::crash_car;
using testing::expect_identical;
using testing::kinetic_energy;
using testing::MomentumObserver;
using testing::report;
using testing::run_ok;
using testing::sliding_car;
using testing::start_at;
using testing::total_kinetic_energy;
using testing::TraceRecord;
using testing::TraceRecorder;
using testing::two_body;

// Earth position of a point given in a vehicle's axes.
Vec2 earth_point(const VehicleState& s, const Vec2& local) {
  const double c = std::cos(s.heading);
  const double n = std::sin(s.heading);
  return s.position + Vec2{c * local.x() - n * local.y(), n * local.x() + c * local.y()};
}

// ==== Impulsive constraints =================================================================

// The narrow-offset frontal: two crash_cars head-on at `speed` each, their left front corners
// overlapping by `overlap` (V1 along +X, its left at -Y; V2 along -X with its CG at
// Y = -(1.8 m - overlap), its left at +Y). Fronts 0.4 m apart at t = 0.
Scenario narrow_offset(double overlap, double speed) {
  Scenario scenario = two_body(crash_car("V1"), start_at(-2.3, 0.0, 0.0, speed), crash_car("V2"),
                               start_at(2.3, -(1.8 - overlap), kPi, speed));
  scenario.simulation.max_time = 10.0;
  return scenario;
}

// A snag of V1 to V2 at the middle of the overlap on V1's front face, opening at the first
// contact, for `duration`, with a large capacity.
ImpulsiveConstraint corner_snag(double overlap, double duration) {
  ImpulsiveConstraint snag;
  snag.name = "corner snag";
  snag.vehicle = 0;
  snag.other = 1;
  snag.point = {2.1, -0.9 + 0.5 * overlap};
  snag.duration = duration;
  snag.stiffness = 1.0e8;
  snag.damping = 1.0e5;
  snag.max_impulse = 1.0e6;
  return snag;
}

// 6. The constraint impulse acts equal and opposite at one earth point (joints.h), so with tires
// off and no inter-vehicle friction (the interface forces alone are conservative of momentum
// too, collision_test) the pair's linear momentum and its angular momentum about the earth
// origin must be unchanged by the step, to round-off, at every step, with both the linear and
// the angular part of the constraint acting during and after the collision (V2 lighter, V1
// turning at the start, so that the relative heading changes). Scales: sum m|v0|,
// and that times (|X0| + vehicle length) for the angular momentum.
TEST(Constraint, MomentumOfThePairIsConserved) {
  const double overlap = 0.45;
  Scenario scenario = narrow_offset(overlap, 12.0);
  testing::tires_off(&scenario);
  scenario.simulation.inter_vehicle_friction = 0.0;
  scenario.simulation.max_time = 1.0;
  // Not the symmetric pair of test 7 (whose relative heading never changes, leaving the
  // angular part idle).
  scenario.vehicles[1].mass = 1200.0;
  scenario.vehicles[1].yaw_inertia = 1900.0;
  scenario.start[0].yaw_rate = 0.5;
  ImpulsiveConstraint snag = corner_snag(overlap, 0.2);
  snag.angular_stiffness = 1.0e7;
  snag.angular_damping = 1.0e5;
  snag.max_angular_impulse = 1.0e6;
  scenario.constraints = {snag};
  MomentumObserver observer(scenario);
  const SimulationResult result = run_ok(scenario, &observer);
  ASSERT_TRUE(result.contact);
  ASSERT_EQ(result.constraints.size(), 1u);
  EXPECT_TRUE(result.constraints[0].opened);
  EXPECT_GT(result.constraints[0].linear_impulse, 1000.0);
  EXPECT_GT(result.constraints[0].angular_impulse, 100.0);
  double p_scale = 0;
  double h_scale = 0;
  for (std::size_t i = 0; i < scenario.start.size(); ++i) {
    const VehicleState s = initial_state(scenario.start[i]);
    const double mv = scenario.vehicles[i].mass * s.speed();
    p_scale += mv;
    h_scale += mv * (s.position.norm() + scenario.vehicles[i].geometry.length);
  }
  EXPECT_LT(observer.max_dp() / p_scale, 1e-12);
  EXPECT_LT(observer.max_dh() / h_scale, 1e-12);
  report("snag: linear impulse (N s)", result.constraints[0].linear_impulse);
  report("snag: angular impulse (N m s)", result.constraints[0].angular_impulse);
  report("snag: max |dP| / sum m|v|", observer.max_dp() / p_scale);
  report("snag: max |dH| / H scale", observer.max_dh() / h_scale);
}

// 7. The seed's Figure 3: a narrow-offset frontal (0.45 m of overlap at the left front corners,
// 12 m/s each, brakes at half the friction so that both come to rest) reverses V1's yaw when
// the overlapping corners are held together.
//
// Mechanism. Without the snag the corners crush and slide past each other: the interface at
// V1's left front corner is oblique, so V1's collision impulse has a large component to its
// right, away from V2 (PDOF about -28 deg), acting 2.1 m ahead of the CG; its clockwise moment
// beats the counter-clockwise moment of the rearward component, whose lever arm is only the
// 0.7 m lateral offset of the contact from V1's centreline, and V1 leaves turning clockwise
// (yaw > 0), with a small delta-V since most of the closing motion is never stopped. With the
// snag the corners cannot slide past: the whole closing speed is removed at the snag point, the
// impulse is more than twice as large and nearly longitudinal (PDOF about -14 deg), and its
// rearward part at the left corner turns V1 counter-clockwise. Equivalently: the pair's angular
// momentum about its common CG, -m v d (d = 1.35 m between the CG lines, counter-clockwise),
// is carried by the cars' translation when they slide past, but when the snag stops their
// relative motion it must go into the rotation of the joined pair, in its own sense.
TEST(Constraint, SnagReversesTheYawOfANarrowOffsetFrontal) {
  const double overlap = 0.45;
  Scenario plain = narrow_offset(overlap, 12.0);
  testing::brake_all(&plain.vehicles[0], 0.5);
  testing::brake_all(&plain.vehicles[1], 0.5);
  Scenario snagged = plain;
  snagged.constraints = {corner_snag(overlap, 0.1)};

  const SimulationResult a = run_ok(plain);
  TraceRecorder trace;
  const SimulationResult b = run_ok(snagged, &trace);
  ASSERT_TRUE(a.contact);
  ASSERT_TRUE(b.contact);
  const ConstraintOutcome& snag = b.constraints[0];
  EXPECT_TRUE(snag.opened);
  EXPECT_FALSE(snag.released);
  EXPECT_EQ(snag.opened_at, b.contacts.front().start);
  EXPECT_NEAR(snag.closed_at - snag.opened_at, 0.1, 1e-9);
  double r_close = std::numeric_limits<double>::quiet_NaN();
  for (const TraceRecord& record : trace.records) {
    if (std::abs(record.time - snag.closed_at) < 1e-12) r_close = record.states[0].yaw_rate;
  }

  const VehicleOutcome& free_v1 = a.vehicles[0];
  const VehicleOutcome& snag_v1 = b.vehicles[0];
  EXPECT_TRUE(free_v1.at_rest);
  EXPECT_TRUE(snag_v1.at_rest);
  // Plain: clockwise at separation and at rest.
  EXPECT_GT(free_v1.primary_separation.state.yaw_rate, 0.1);
  EXPECT_GT(free_v1.final_state.heading, 1.0 * kDegToRad);
  // Snagged: counter-clockwise when the snag lets go and at rest.
  EXPECT_LT(r_close, -0.5);
  EXPECT_LT(snag_v1.final_state.heading, -10.0 * kDegToRad);
  // The mechanism: the plain impulse is oblique and small, the snagged one nearly longitudinal
  // and large.
  EXPECT_LT(free_v1.pdof, -20.0 * kDegToRad);
  EXPECT_GT(snag_v1.pdof, -20.0 * kDegToRad);
  EXPECT_GT(snag_v1.delta_v, 2.0 * free_v1.delta_v);
  report("plain: V1 yaw rate at separation (rad/s)", free_v1.primary_separation.state.yaw_rate);
  report("plain: V1 heading at rest (deg)", free_v1.final_state.heading * kRadToDeg);
  report("plain: V1 PDOF (deg)", free_v1.pdof * kRadToDeg);
  report("plain: V1 delta-V (m/s)", free_v1.delta_v);
  report("snag: V1 yaw rate when the snag closes (rad/s)", r_close);
  report("snag: V1 heading at rest (deg)", snag_v1.final_state.heading * kRadToDeg);
  report("snag: V1 PDOF (deg)", snag_v1.pdof * kRadToDeg);
  report("snag: V1 delta-V (m/s)", snag_v1.delta_v);
  report("snag: linear impulse (N s)", snag.linear_impulse);
}

// 8. Capacity. With max_impulse = 10000 N s, far below the ~36000 N s the snag of test 7 takes,
// the snag delivers exactly its capacity (the last step's impulse is scaled back to what is
// left) and releases before its window ends. Its impulse is part of the collision: with tires
// off the only impulses on a car are the interface's and the constraint's, so the recorded
// impulse must equal m (v_end - v_0) and delta-V = |v_end - v_0|, to round-off. The same holds
// for the angular part's capacity (max_angular_impulse = 200 N m s, linear part off; V1 turning
// at the start so that the relative heading changes).
TEST(Constraint, CapacityReleasesAndTheImpulseCountsInDeltaV) {
  const double overlap = 0.45;
  Scenario scenario = narrow_offset(overlap, 12.0);
  testing::tires_off(&scenario);
  scenario.simulation.max_time = 0.6;
  ImpulsiveConstraint snag = corner_snag(overlap, 0.1);
  snag.max_impulse = 10000.0;
  scenario.constraints = {snag};
  const SimulationResult result = run_ok(scenario);
  const ConstraintOutcome& outcome = result.constraints[0];
  EXPECT_TRUE(outcome.opened);
  EXPECT_TRUE(outcome.released);
  EXPECT_NEAR(outcome.linear_impulse, snag.max_impulse, 1e-9 * snag.max_impulse);
  EXPECT_LT(outcome.closed_at, outcome.opened_at + snag.duration - 1e-6);
  const SimulationResult without = run_ok([&] {
    Scenario s = scenario;
    s.constraints.clear();
    return s;
  }());
  for (int i = 0; i < 2; ++i) {
    const double m = scenario.vehicles[i].mass;
    const Vec2 dv =
        result.vehicles[i].final_state.velocity - initial_state(scenario.start[i]).velocity;
    EXPECT_NEAR((result.vehicles[i].impulse - m * dv).norm(), 0.0, 1e-9 * m * 12.0) << i;
    EXPECT_NEAR(result.vehicles[i].delta_v, dv.norm(), 1e-9 * dv.norm()) << i;
    EXPECT_NE(result.vehicles[i].delta_v, without.vehicles[i].delta_v) << i;
    report("capacity: V" + std::to_string(i + 1) + " delta-V with / without the snag (m/s)",
           result.vehicles[i].delta_v);
    report("  without", without.vehicles[i].delta_v);
  }
  report("capacity: released after (s)", outcome.closed_at - outcome.opened_at);

  ImpulsiveConstraint twist = corner_snag(overlap, 0.1);
  twist.max_impulse = 0.0;  // no linear part
  twist.angular_stiffness = 1.0e7;
  twist.angular_damping = 1.0e5;
  twist.max_angular_impulse = 200.0;
  scenario.constraints = {twist};
  scenario.start[0].yaw_rate = 0.5;
  const SimulationResult angular = run_ok(scenario);
  EXPECT_TRUE(angular.constraints[0].released);
  EXPECT_EQ(angular.constraints[0].linear_impulse, 0.0);
  EXPECT_NEAR(angular.constraints[0].angular_impulse, 200.0, 1e-9 * 200.0);
}

// 9. A ground constraint (other = -1) on a car sliding along +X at 10 m/s on a frictionless road,
// holding its left front corner q = (2.1, -0.9) from t = 0 for 1 s. Only the constraint acts and
// its impulse acts at the anchor (to half the gap), so the angular momentum about the anchor,
// H = m (r_cg - p) x v = -m 0.9 v, is kept: the car pivots counter-clockwise about the corner
// at omega = H / (Iz + m |q|^2) = -1.307 rad/s. Tolerances from the stiffness k = 1e8 N/m:
//  * the constraint cannot create energy (test 10), so the spring's energy 1/2 k gap^2 never
//    exceeds the start kinetic energy: gap <= sqrt(2 KE_0 / k) = 39 mm, through the transient
//    of arresting the corner's 10 m/s;
//  * once that has decayed (damping 2e5 N s/m, about 0.3 of critical, decay time ~10 ms), the
//    spring carries the centripetal force m omega^2 |q|, stretching by m omega^2 |q| / k
//    = 0.06 mm; 2x that is asserted over the second half of the window.
// At 1 s the window closes (not released): from then on nothing acts, the car keeps its
// velocity and yaw rate exactly and the corner moves off the anchor.
TEST(Constraint, GroundConstraintHoldsThePointThenReleases) {
  Scenario scenario = testing::single_vehicle(testing::mid_size_car(), 10.0);
  testing::tires_off(&scenario);
  scenario.simulation.max_time = 2.0;
  ImpulsiveConstraint pin;
  pin.name = "pin";
  pin.vehicle = 0;
  pin.other = -1;
  pin.point = {2.1, -0.9};
  pin.start = 0.0;
  pin.duration = 1.0;
  pin.stiffness = 1.0e8;
  pin.damping = 2.0e5;
  pin.max_impulse = 1.0e9;
  scenario.constraints = {pin};
  TraceRecorder trace;
  const SimulationResult result = run_ok(scenario, &trace);
  const ConstraintOutcome& outcome = result.constraints[0];
  EXPECT_TRUE(outcome.opened);
  EXPECT_FALSE(outcome.released);
  EXPECT_EQ(outcome.opened_at, 0.0);
  EXPECT_NEAR(outcome.closed_at, 1.0, 1e-9);

  const Vehicle& car = scenario.vehicles[0];
  const Vec2 anchor = pin.point;  // the corner's earth position at t = 0
  const double m = car.mass;
  const double rho2 = pin.point.squaredNorm();
  const Vec2 v0{10.0, 0.0};
  const Vec2 arm = -pin.point;  // CG relative to the anchor at t = 0
  const double omega = m * (arm.x() * v0.y() - arm.y() * v0.x()) / (car.yaw_inertia + m * rho2);
  const double ke0 = 0.5 * m * 100.0;
  const double transient_bound = std::sqrt(2.0 * ke0 / pin.stiffness);
  const double steady_bound = 2.0 * m * omega * omega * std::sqrt(rho2) / pin.stiffness;
  double max_gap = 0;
  double max_steady_gap = 0;
  const TraceRecord* at_close = nullptr;
  for (const TraceRecord& record : trace.records) {
    const double gap = (earth_point(record.states[0], pin.point) - anchor).norm();
    if (record.time <= outcome.closed_at) {
      max_gap = std::max(max_gap, gap);
      if (record.time >= 0.5) max_steady_gap = std::max(max_steady_gap, gap);
    }
    if (std::abs(record.time - outcome.closed_at) < 1e-12) at_close = &record;
  }
  ASSERT_NE(at_close, nullptr);
  EXPECT_LT(max_gap, transient_bound);
  EXPECT_LT(max_steady_gap, steady_bound);
  EXPECT_NEAR(at_close->states[0].yaw_rate, omega, 0.005 * std::abs(omega));
  // Free after the window: constant velocity and yaw rate, the corner leaves the anchor.
  const VehicleState& end = result.vehicles[0].final_state;
  EXPECT_EQ(end.velocity.x(), at_close->states[0].velocity.x());
  EXPECT_EQ(end.velocity.y(), at_close->states[0].velocity.y());
  EXPECT_EQ(end.yaw_rate, at_close->states[0].yaw_rate);
  EXPECT_GT((earth_point(end, pin.point) - anchor).norm(), 1.0);
  report("pin: predicted pivot rate (rad/s)", omega);
  report("pin: yaw rate at the window end (rad/s)", at_close->states[0].yaw_rate);
  report("pin: largest gap (m)", max_gap);
  report("pin: transient bound sqrt(2 KE0 / k) (m)", transient_bound);
  report("pin: largest gap over 0.5-1 s (m)", max_steady_gap);
  report("pin: steady bound 2 m omega^2 |q| / k (m)", steady_bound);
}

// Kinetic energy of all vehicles after every step, and the potential energy of the springs of
// one constraint (1/2 k |gap|^2 + 1/2 k_theta dtheta^2, from the material points and heading
// offset fixed when its window opened at t = 0).
class EnergyObserver : public StepObserver {
 public:
  EnergyObserver(const Scenario& scenario, const ImpulsiveConstraint& constraint)
      : scenario_(scenario), constraint_(constraint) {
    const VehicleState a = initial_state(scenario.start[constraint.vehicle]);
    const Vec2 earth = earth_point(a, constraint.point);
    if (constraint.other >= 0) {
      const VehicleState b = initial_state(scenario.start[constraint.other]);
      const Vec2 rel = earth - b.position;
      const double c = std::cos(b.heading);
      const double n = std::sin(b.heading);
      point_b_ = {c * rel.x() + n * rel.y(), -n * rel.x() + c * rel.y()};
      offset_ = a.heading - b.heading;
    } else {
      point_b_ = earth;
      offset_ = a.heading;
    }
  }
  void record(const StepRecord& step) override {
    const std::vector<VehicleState>& states = *step.states;
    double ke = 0;
    for (std::size_t i = 0; i < scenario_.vehicles.size(); ++i) {
      ke += kinetic_energy(scenario_.vehicles[i], states[i]);
    }
    const VehicleState& a = states[constraint_.vehicle];
    const bool ground = constraint_.other < 0;
    const Vec2 pa = earth_point(a, constraint_.point);
    const Vec2 pb = ground ? point_b_ : earth_point(states[constraint_.other], point_b_);
    const double dtheta = a.heading - (ground ? 0.0 : states[constraint_.other].heading) - offset_;
    const bool open = step.time <= constraint_.duration + 1e-9;
    const double pe = open ? 0.5 * constraint_.stiffness * (pa - pb).squaredNorm() +
                                 0.5 * constraint_.angular_stiffness * dtheta * dtheta
                           : 0.0;
    if (kinetic.empty()) start = ke;
    max_kinetic = std::max(max_kinetic, ke);
    if (!kinetic.empty() && open) {
      max_mechanical_rise = std::max(max_mechanical_rise, ke + pe - last_mechanical_);
    }
    last_mechanical_ = ke + pe;
    kinetic.push_back(ke);
  }
  std::vector<double> kinetic;
  double start = 0;
  double max_kinetic = 0;
  double max_mechanical_rise = -std::numeric_limits<double>::infinity();

 private:
  const Scenario& scenario_;
  ImpulsiveConstraint constraint_;
  Vec2 point_b_{0, 0};
  double offset_ = 0;
  double last_mechanical_ = 0;
};

// 10. The constraint never creates energy. Its springs are integrated by backward Euler
// (joints.h: the step impulse is -dt (c v' + k x') with x' = x + dt v'), for which
//   1/2 m v'^2 + 1/2 k x'^2 - (1/2 m v^2 + 1/2 k x^2)
//     = -dt c v'^2 - 1/2 m (v' - v)^2 - 1/2 k (x' - x)^2 <= 0:
// kinetic plus spring energy cannot rise, so the kinetic energy never exceeds its start value.
// (The identity is exact for fixed lever arms; within a step the arms rotate, which the
// linearised gap update misses at second order: a rise of a few mJ against 75 kJ is allowed,
// 1e-7 of the start energy, and it must shrink by more than half when the step is halved.)
// With tires off and no collision only the constraint acts, so the kinetic energy lost over the
// run must be what the engine books as absorbed by it (result.energy.constraint, the negative
// of its work: the impulse times the mean of the relative velocity before and after, exact for
// the quadratic kinetic energy), to round-off. Two cases: a tether between two cars side by side
// (V2 at rest 4 m to V1's right, the point midway; linear and angular parts), and a ground pin of
// a sliding car's corner with both parts (the car is stopped).
TEST(Constraint, NeverCreatesEnergyAndBooksWhatItAbsorbs) {
  ImpulsiveConstraint tether;
  tether.name = "tether";
  tether.vehicle = 0;
  tether.other = 1;
  tether.point = {0.0, 2.0};
  tether.start = 0.0;
  tether.duration = 0.5;
  tether.stiffness = 1.0e6;
  tether.damping = 1.0e4;
  tether.max_impulse = 1.0e9;
  tether.angular_stiffness = 1.0e6;
  tether.angular_damping = 1.0e4;
  tether.max_angular_impulse = 1.0e9;
  Scenario pair = two_body(crash_car("V1"), start_at(0.0, 0.0, 0.0, 10.0), crash_car("V2"),
                           start_at(0.0, 4.0, 0.0, 0.0));
  pair.constraints = {tether};
  Scenario pair_fine = pair;
  pair_fine.simulation.dt_collision = 0.5 * pair.simulation.dt_collision;
  pair_fine.constraints[0].name = "tether, half step";

  ImpulsiveConstraint pin = tether;
  pin.name = "pin";
  pin.other = -1;
  pin.point = {2.1, -0.9};
  pin.stiffness = 1.0e7;
  pin.damping = 1.0e5;
  Scenario single = testing::single_vehicle(testing::mid_size_car(), 10.0);
  single.constraints = {pin};

  std::vector<double> rises;
  for (Scenario* scenario : {&pair, &pair_fine, &single}) {
    testing::tires_off(scenario);
    scenario->simulation.max_time = 1.0;
    const std::string name = scenario->constraints[0].name;
    EnergyObserver observer(*scenario, scenario->constraints[0]);
    const SimulationResult result = run_ok(*scenario, &observer);
    EXPECT_TRUE(result.contacts.empty()) << name;
    const ConstraintOutcome& outcome = result.constraints[0];
    EXPECT_TRUE(outcome.opened) << name;
    const double before = observer.start;
    std::vector<VehicleState> end;
    for (const VehicleOutcome& v : result.vehicles) end.push_back(v.final_state);
    const double after = total_kinetic_energy(*scenario, end);
    const double lost = before - after;
    EXPECT_LE(after, before) << name;
    EXPECT_GT(lost, 0.05 * before) << name;  // the constraint did absorb something
    EXPECT_LE(observer.max_kinetic, before * (1.0 + 1e-12)) << name;
    EXPECT_LE(observer.max_mechanical_rise, 1e-7 * before) << name;
    EXPECT_NEAR(result.energy.constraint, lost, 1e-6 * lost) << name;
    EXPECT_NEAR(outcome.work, -result.energy.constraint, 1e-9 * lost) << name;
    rises.push_back(observer.max_mechanical_rise);
    report(name + ": kinetic energy before (J)", before);
    report(name + ": kinetic energy lost (J)", lost);
    report(name + ": (booked - lost) / lost", (result.energy.constraint - lost) / lost);
    report(name + ": largest rise of kinetic + spring energy in a step (J)",
           observer.max_mechanical_rise);
  }
  EXPECT_LT(rises[1], 0.5 * rises[0]);
}

// 11. No constraint, and a constraint whose window never opens (starting after max_time; or
// opening at a first contact that never comes), leave every double of the result unchanged.
TEST(Constraint, OneThatNeverOpensIsBitIdenticalToNone) {
  Scenario plain = narrow_offset(0.45, 12.0);
  testing::brake_all(&plain.vehicles[0], 0.5);
  testing::brake_all(&plain.vehicles[1], 0.5);
  plain.simulation.max_time = 3.0;
  Scenario late = plain;
  ImpulsiveConstraint snag = corner_snag(0.45, 0.1);
  snag.start = plain.simulation.max_time + 1.0;
  snag.angular_stiffness = 1.0e6;
  snag.max_angular_impulse = 1.0e6;
  late.constraints = {snag};
  const SimulationResult a = run_ok(plain);
  const SimulationResult b = run_ok(late);
  ASSERT_TRUE(a.contact);
  expect_identical(a, b);
  ASSERT_EQ(b.constraints.size(), 1u);
  EXPECT_FALSE(b.constraints[0].opened);
  EXPECT_EQ(b.energy.constraint, 0.0);

  Scenario alone = sliding_car(SteeringSystem{}, 20.0 * kDegToRad, 0.3);
  Scenario waiting = alone;
  ImpulsiveConstraint pin;
  pin.vehicle = 0;
  pin.other = -1;
  pin.duration = 0.5;
  pin.stiffness = 1.0e7;
  pin.max_impulse = 1.0e6;
  waiting.constraints = {pin};  // opens at the first contact: there is none
  const SimulationResult c = run_ok(alone);
  const SimulationResult d = run_ok(waiting);
  expect_identical(c, d);
  EXPECT_FALSE(d.constraints[0].opened);
}

// The energy books close with a collision and a constraint acting in the same steps: with tires
// off, the kinetic energy lost equals crush - restitution + inter-vehicle friction + the
// constraint's absorption to round-off (the constraint's work is booked with the start-of-step
// velocities, like the collision's, so the two do not count their cross term twice).
TEST(Constraint, EnergyBooksCloseWithACollisionAndAConstraintTogether) {
  Scenario scenario = narrow_offset(0.45, 12.0);
  testing::tires_off(&scenario);
  scenario.simulation.max_time = 1.0;
  scenario.constraints = {corner_snag(0.45, 0.1)};
  scenario.constraints[0].stiffness = 5.0e6;
  scenario.constraints[0].damping = 5.0e4;
  scenario.constraints[0].start = 0.03;  // opens during the collision
  const double before = total_kinetic_energy(
      scenario, {initial_state(scenario.start[0]), initial_state(scenario.start[1])});
  const SimulationResult result = run_ok(scenario);
  ASSERT_TRUE(result.constraints[0].opened);
  std::vector<VehicleState> end;
  for (const VehicleOutcome& v : result.vehicles) end.push_back(v.final_state);
  const double lost = before - total_kinetic_energy(scenario, end);
  const CollisionEnergy& e = result.energy;
  EXPECT_GT(e.crush, 1000.0);
  EXPECT_GT(e.constraint, 1000.0);
  EXPECT_NEAR(lost, e.crush - e.restitution + e.friction + e.constraint, 1e-10 * before);
}

// An angular-only constraint acts as contact: both vehicles are marked as in contact (its
// impulse is part of the collision) and a from_contact steering is released by it.
TEST(Constraint, AnAngularOnlyConstraintCountsAsContact) {
  Vehicle turning = crash_car("V1");
  Vehicle other = crash_car("V2");
  other.steering.mode = SteeringSystem::Mode::FromContact;
  Scenario scenario = two_body(turning, start_at(0.0, 0.0, 0.0, 0.0, 0.0, 1.0), other,
                               start_at(0.0, 5.0, 0.0, 0.0));
  testing::tires_off(&scenario);
  scenario.simulation.max_time = 0.3;
  ImpulsiveConstraint link;
  link.name = "angular link";
  link.vehicle = 0;
  link.other = 1;
  link.start = 0.0;
  link.duration = 0.2;
  link.angular_stiffness = 1.0e5;
  link.angular_damping = 1.0e3;
  link.max_angular_impulse = 1.0e5;
  scenario.constraints = {link};
  const SimulationResult result = run_ok(scenario);
  EXPECT_GT(result.constraints[0].angular_impulse, 0.0);
  EXPECT_TRUE(result.vehicles[0].contact);
  EXPECT_TRUE(result.vehicles[1].contact);
  EXPECT_GE(result.vehicles[1].steering_free_from, 0.0);
}

}  // namespace
}  // namespace smacfit
