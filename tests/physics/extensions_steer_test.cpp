// Physics tests of three SMAC-87 extensions inside the engine (core/steering.cpp,
// core/joint_step.cpp): the steer degree of freedom (SteeringSystem), impulsive constraints between
// interlocked structures (ImpulsiveConstraint, SMAC-87 SNAG) and the dynamic weight transfer of the
// pitch mode (WeightTransfer). Each test checks measured quantities against an analytic expectation
// or a conservation law derived in its comment; measured values are printed ("[ measured ]") so the
// log documents them. SAE frame: X up the page, Y to the right, headings and yaw rates positive
// clockwise seen from above; vehicle x forward, y right (left = -y).
//
// Reference car: testing::mid_size_car() (m = 1500 kg, Iz = 2500 kg m^2, 4.6 m x 1.8 m, CG 2.1 m
// behind the front bumper, a = 1.2 m, b = 1.5 m, L = 2.7 m, track 1.5 m); crash_car() adds a
// uniform Kv = 7e5 N/m^2 structure.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <limits>
#include <string>
#include <vector>

#include "core/scenario.h"
#include "core/simulate.h"
#include "tests/support/physics_test_support.h"
#include "tests/support/test_scenarios.h"

namespace smacfit {
namespace {

using testing::kinetic_energy;
using testing::report;
using testing::run_ok;
using testing::total_kinetic_energy;

using testing::MomentumObserver;

using testing::crash_car;
using testing::start_at;
using testing::TraceRecord;
using testing::TraceRecorder;
using testing::two_body;

constexpr int kLF = static_cast<int>(Wheel::LF);
constexpr int kRF = static_cast<int>(Wheel::RF);
constexpr int kLR = static_cast<int>(Wheel::LR);
constexpr int kRR = static_cast<int>(Wheel::RR);

// Earth position of a point given in a vehicle's axes.
Vec2 earth_point(const VehicleState& s, const Vec2& local) {
  const double c = std::cos(s.heading);
  const double n = std::sin(s.heading);
  return s.position + Vec2{c * local.x() - n * local.y(), n * local.x() + c * local.y()};
}

void expect_same_state(const VehicleState& a, const VehicleState& b, const std::string& what) {
  EXPECT_EQ(a.position.x(), b.position.x()) << what;
  EXPECT_EQ(a.position.y(), b.position.y()) << what;
  EXPECT_EQ(a.heading, b.heading) << what;
  EXPECT_EQ(a.velocity.x(), b.velocity.x()) << what;
  EXPECT_EQ(a.velocity.y(), b.velocity.y()) << what;
  EXPECT_EQ(a.yaw_rate, b.yaw_rate) << what;
}

// Every double of the two results must be the same bit for bit (== on doubles).
void expect_identical(const SimulationResult& a, const SimulationResult& b) {
  EXPECT_EQ(a.status, b.status);
  EXPECT_EQ(a.steps, b.steps);
  EXPECT_EQ(a.end_time, b.end_time);
  EXPECT_EQ(a.contact, b.contact);
  ASSERT_EQ(a.vehicles.size(), b.vehicles.size());
  for (std::size_t i = 0; i < a.vehicles.size(); ++i) {
    const VehicleOutcome& x = a.vehicles[i];
    const VehicleOutcome& y = b.vehicles[i];
    const std::string what = "vehicle " + std::to_string(i);
    expect_same_state(x.final_state, y.final_state, what + " final state");
    expect_same_state(x.last_contact.state, y.last_contact.state, what + " separation");
    EXPECT_EQ(x.at_rest, y.at_rest) << what;
    EXPECT_EQ(x.rest_time, y.rest_time) << what;
    EXPECT_EQ(x.path_length, y.path_length) << what;
    EXPECT_EQ(x.delta_v, y.delta_v) << what;
    EXPECT_EQ(x.pdof, y.pdof) << what;
    EXPECT_EQ(x.impulse.x(), y.impulse.x()) << what;
    EXPECT_EQ(x.impulse.y(), y.impulse.y()) << what;
    EXPECT_EQ(x.contact, y.contact) << what;
    EXPECT_EQ(x.last_contact.time, y.last_contact.time) << what;
    EXPECT_EQ(x.steering_free_from, y.steering_free_from) << what;
    EXPECT_EQ(x.final_steer, y.final_steer) << what;
    for (int side = 0; side < 4; ++side) {
      EXPECT_EQ(x.crush[side].max_crush, y.crush[side].max_crush) << what;
    }
  }
  EXPECT_EQ(a.energy.crush, b.energy.crush);
  EXPECT_EQ(a.energy.restitution, b.energy.restitution);
  EXPECT_EQ(a.energy.friction, b.energy.friction);
  EXPECT_EQ(a.energy.constraint, b.energy.constraint);
  EXPECT_EQ(a.contacts.size(), b.contacts.size());
}

// ==== Steering degree of freedom ============================================================
//
// While free, I_s delta'' = -t_p (Fy_LF + Fy_RF) - friction - stops (scenario.h). The tire's
// side force opposes the wheel's lateral velocity, so a wheel sliding to its right (slip > 0)
// gets Fy < 0 and an aligning torque > 0 that steers it right, toward its direction of travel.

// A mid-size car at the origin heading along +X at `speed` with the given sideslip (the CG
// velocity `sideslip` to the right of the heading) and yaw rate, with this steering system.
Scenario sliding_car(const SteeringSystem& steering, double sideslip, double yaw_rate,
                     double speed = 15.0) {
  Vehicle car = testing::mid_size_car();
  car.steering = steering;
  Scenario scenario = testing::single_vehicle(car, speed);
  scenario.start[0] = start_at(0.0, 0.0, 0.0, speed, sideslip, yaw_rate);
  scenario.simulation.max_time = 3.0;
  return scenario;
}

SteeringSystem steering_mode(SteeringSystem::Mode mode) {
  SteeringSystem steering;
  steering.mode = mode;
  return steering;
}

// The step of update_steering from rest (rate 0) under the front side forces of a record:
// delta_1 = delta_0 + max(0, t_p |Fy_LF + Fy_RF| - T_f) dt^2 / I_s in the torque's direction.
double first_steer_step(const SteeringSystem& system, const TraceRecord& record, double dt) {
  const double aligning = -system.pneumatic_trail * (record.wheels[0][kLF].lateral_force +
                                                     record.wheels[0][kRF].lateral_force);
  const double net = std::max(0.0, std::abs(aligning) - system.friction_torque);
  return std::copysign(net * dt * dt / system.inertia, aligning);
}

// 1. A released wheel steers toward the direction of travel. The car heads along +X sliding at
// 30 deg sideslip to the right and turning right at 0.5 rad/s: the front wheels move to their
// right (front slip about 30 deg + r a / u), their saturated side forces point left
// (Fy_LF + Fy_RF = -mu W_f), and the aligning torque t_p mu W_f = 0.0381 x 0.75 x 8172 N
// = 234 N m beats the 113 N m of friction: from rest the wheel accelerates right at
// (234 - 113) / 56.5 = 2.1 rad/s^2, so the first step moves it by exactly that x dt^2, and the
// road-wheel angle becomes positive. Turning the wheel toward its velocity reduces its slip
// angle: until the wheel meets its direction of travel (slip 0, at 0.41 s here) the front slip
// with the wheel free is smaller, at every step, than with it held at 0 (mode Off). (The
// wheel's inertia then carries it past: only the Coulomb friction damps the steering, so the
// free wheel swings about the direction of travel; that is not asserted.)
TEST(Steering, FreeWheelSteersTowardTheDirectionOfTravel) {
  const double sideslip = 30.0 * kDegToRad;
  const SteeringSystem free = steering_mode(SteeringSystem::Mode::Free);
  TraceRecorder free_trace;
  TraceRecorder held_trace;
  const SimulationResult free_run = run_ok(sliding_car(free, sideslip, 0.5), &free_trace);
  const SimulationResult held_run =
      run_ok(sliding_car(SteeringSystem{}, sideslip, 0.5), &held_trace);
  ASSERT_GT(free_trace.records.size(), 50u);
  EXPECT_EQ(free_run.vehicles[0].steering_free_from, 0.0);
  EXPECT_EQ(held_run.vehicles[0].steering_free_from, -1.0);

  // Saturated front tires at the start: the aligning torque is t_p mu W_f.
  const TraceRecord& first = free_trace.records[0];
  const double front_load = first.wheels[0][kLF].load + first.wheels[0][kRF].load;
  const double aligning0 = -free.pneumatic_trail * (first.wheels[0][kLF].lateral_force +
                                                    first.wheels[0][kRF].lateral_force);
  EXPECT_NEAR(aligning0, free.pneumatic_trail * 0.75 * front_load, 1e-3 * aligning0);
  const double dt = free_trace.records[1].time - first.time;
  const double expected1 = first_steer_step(free, first, dt);
  EXPECT_GT(expected1, 0.0);
  EXPECT_NEAR(free_trace.records[1].wheels[0][kLF].steer, expected1, 1e-12 * expected1);
  report("free: aligning torque at t = 0 (N m)", aligning0);
  report("free: steer after the first step (rad)", free_trace.records[1].wheels[0][kLF].steer);

  // Until the wheel has caught up with its direction of travel (its slip angle reaches 0) the
  // angle is positive and the front slip is smaller than with the wheel held.
  double align_time = -1;
  double max_steer = 0;
  double free_slip_sum = 0;
  double held_slip_sum = 0;
  int compared = 0;
  const std::size_t n = std::min(free_trace.records.size(), held_trace.records.size());
  for (std::size_t k = 1; k < n; ++k) {
    const TraceRecord& f = free_trace.records[k];
    const TraceRecord& h = held_trace.records[k];
    ASSERT_EQ(f.time, h.time);
    const double free_slip = f.wheels[0][kLF].slip_angle;
    const double held_slip = h.wheels[0][kLF].slip_angle;
    if (free_slip <= 0.0) {
      align_time = f.time;
      break;
    }
    EXPECT_GT(f.wheels[0][kLF].steer, 0.0) << f.time;
    EXPECT_EQ(f.wheels[0][kLF].steer, f.wheels[0][kRF].steer);
    EXPECT_EQ(h.wheels[0][kLF].steer, 0.0);
    EXPECT_LT(std::abs(free_slip), std::abs(held_slip)) << f.time;
    max_steer = std::max(max_steer, f.wheels[0][kLF].steer);
    free_slip_sum += std::abs(free_slip);
    held_slip_sum += std::abs(held_slip);
    ++compared;
  }
  ASSERT_GT(align_time, 0.0);
  EXPECT_LT(align_time, 1.0);
  ASSERT_GT(compared, 10);
  EXPECT_GT(max_steer, 5.0 * kDegToRad);
  report("free: the wheel meets its direction of travel at (s)", align_time);
  report("free: road-wheel angle then (deg)", max_steer * kRadToDeg);
  report("free: mean |front slip| until then (deg)", free_slip_sum / compared * kRadToDeg);
  report("held: mean |front slip| over the same time (deg)", held_slip_sum / compared * kRadToDeg);
}

// 2. Coulomb friction holds. The side force of a tire is at most mu Fz (the friction circle),
// so the aligning torque is at most t_p mu (Fz_LF + Fz_RF) = t_p mu W b / L. With a friction
// torque 0.1 % above that bound the wheel can never break away: its angle stays at the table's
// first value exactly (==) however hard the car slides. 5 % below the bound, at 60 deg sideslip
// (both front tires saturated), it breaks away at once: the first step moves it by
// (t_p |Fy_LF + Fy_RF| - T_f) dt^2 / I_s.
TEST(Steering, FrictionHoldsTheWheelBelowTheBreakawayTorque) {
  const Vehicle car = testing::mid_size_car();
  const double b = car.geometry.cg_to_rear_axle();
  const double front_axle_load = car.mass * kGravity * b / car.geometry.wheelbase;
  SteeringSystem steering = steering_mode(SteeringSystem::Mode::Free);
  const double bound = steering.pneumatic_trail * 0.75 * front_axle_load;
  const double held_angle = 0.02;  // rad, the table's value

  for (const double sideslip : {60.0 * kDegToRad, -60.0 * kDegToRad}) {
    steering.friction_torque = 1.001 * bound;
    Scenario scenario = sliding_car(steering, sideslip, 0.0);
    testing::steer_constant(&scenario.vehicles[0], held_angle);
    TraceRecorder trace;
    const SimulationResult held = run_ok(scenario, &trace);
    for (const TraceRecord& record : trace.records) {
      ASSERT_EQ(record.wheels[0][kLF].steer, held_angle) << record.time;
    }
    EXPECT_EQ(held.vehicles[0].final_steer, held_angle);
    EXPECT_GT(trace.records.size(), 100u);

    steering.friction_torque = 0.95 * bound;
    scenario.vehicles[0].steering = steering;
    TraceRecorder moving;
    const SimulationResult moved = run_ok(scenario, &moving);
    const double dt = moving.records[1].time - moving.records[0].time;
    const double step = first_steer_step(steering, moving.records[0], dt);
    EXPECT_NE(step, 0.0);
    EXPECT_NEAR(moving.records[1].wheels[0][kLF].steer - held_angle, step, 1e-9 * std::abs(step));
    EXPECT_NE(moved.vehicles[0].final_steer, held_angle);
    report("friction 5 % below the bound, sideslip " + std::to_string(sideslip * kRadToDeg) +
               " deg: final steer (deg)",
           moved.vehicles[0].final_steer * kRadToDeg);
  }
  report("breakaway bound t_p mu W_f (N m)", bound);
}

// 3. The stops hold. At 70 deg sideslip the front tires stay saturated while the wheel turns,
// so the aligning torque drives the wheel to the stop; the stop is inelastic (update_steering
// clamps the angle to +-max_angle and zeroes the rate), so the angle reaches max_angle exactly
// and never exceeds it.
TEST(Steering, StopsHoldTheAngle) {
  SteeringSystem steering = steering_mode(SteeringSystem::Mode::Free);
  steering.max_angle = 20.0 * kDegToRad;
  for (const double sign : {1.0, -1.0}) {
    TraceRecorder trace;
    run_ok(sliding_car(steering, sign * 70.0 * kDegToRad, 0.0), &trace);
    double largest = 0;
    int at_stop = 0;
    for (const TraceRecord& record : trace.records) {
      const double angle = record.wheels[0][kLF].steer;
      EXPECT_GE(sign * angle, 0.0) << record.time;
      largest = std::max(largest, std::abs(angle));
      at_stop += std::abs(angle) == steering.max_angle;
    }
    EXPECT_LE(largest - steering.max_angle, 1e-12);
    EXPECT_GT(at_stop, 10);
    report("stops, sign " + std::to_string(sign) + ": records at the stop", at_stop);
  }
}

// 4a. AfterTable: the steer table drives the wheel until its last entry (t = 0.3 s, -0.1 rad),
// then the wheel is free from that angle with zero rate. Before 0.3 s the run is the plain
// (Off) run bit for bit; at the release the angle is the table's last value; after it the
// aligning torque (car sliding right) turns the wheel right, away from the table's -0.1 rad.
TEST(Steering, AfterTableFollowsTheTableThenIsFree) {
  const double sideslip = 30.0 * kDegToRad;
  Scenario free = sliding_car(steering_mode(SteeringSystem::Mode::AfterTable), sideslip, 0.0);
  free.vehicles[0].controls.steer.times = {0.0, 0.3};
  free.vehicles[0].controls.steer.values = {0.0, -0.1};
  Scenario held = free;
  held.vehicles[0].steering.mode = SteeringSystem::Mode::Off;
  TraceRecorder free_trace;
  TraceRecorder held_trace;
  const SimulationResult result = run_ok(free, &free_trace);
  run_ok(held, &held_trace);
  const double release = result.vehicles[0].steering_free_from;
  EXPECT_NEAR(release, 0.3, 1e-9);
  const TimeTable& table = free.vehicles[0].controls.steer;
  bool seen_release = false;
  double later = 0;
  for (std::size_t k = 0; k < free_trace.records.size(); ++k) {
    const TraceRecord& record = free_trace.records[k];
    const double steer = record.wheels[0][kLF].steer;
    if (record.time < release) {
      EXPECT_EQ(steer, table.at(record.time)) << record.time;
      expect_same_state(record.states[0], held_trace.records[k].states[0], "before release");
    } else if (record.time == release) {
      EXPECT_EQ(steer, -0.1);
      seen_release = true;
    } else if (record.time <= release + 0.5) {
      later = steer;
      EXPECT_GT(steer, -0.1) << record.time;
    }
  }
  EXPECT_TRUE(seen_release);
  EXPECT_GT(later, -0.1 + 0.05);  // well away from the table value
  report("AfterTable: road-wheel angle 0.5 s after the release (deg)", later * kRadToDeg);
}

// 4b. FromContact: the wheel follows the steer table (a ramp) until the vehicle's first contact
// with another vehicle, then is free from the angle the table gives at that instant. V2 strikes
// V1's left front; steering_free_from equals the first contact's start.
TEST(Steering, FromContactFollowsTheTableUntilTheFirstContact) {
  Vehicle v1 = crash_car("V1");
  v1.steering = steering_mode(SteeringSystem::Mode::FromContact);
  v1.controls.steer.times = {0.0, 2.0};
  v1.controls.steer.values = {0.0, 0.2};
  Scenario scenario = two_body(v1, start_at(0.0, 0.0, 0.0, 10.0), crash_car("V2"),
                               start_at(2.0, -4.0, 0.5 * kPi, 10.0));
  TraceRecorder trace;
  const SimulationResult result = run_ok(scenario, &trace);
  ASSERT_FALSE(result.contacts.empty());
  const double contact = result.contacts.front().start;
  EXPECT_EQ(result.vehicles[0].steering_free_from, contact);
  EXPECT_EQ(result.vehicles[1].steering_free_from, -1.0);  // V2 has no steering block
  const TimeTable& table = scenario.vehicles[0].controls.steer;
  bool seen_contact = false;
  double largest_departure = 0;
  for (const TraceRecord& record : trace.records) {
    const double steer = record.wheels[0][kLF].steer;
    if (record.time <= contact) {
      EXPECT_EQ(steer, table.at(record.time)) << record.time;
      seen_contact = seen_contact || record.time == contact;
    } else {
      largest_departure = std::max(largest_departure, std::abs(steer - table.at(record.time)));
    }
  }
  EXPECT_TRUE(seen_contact);
  EXPECT_GT(largest_departure, 0.01);
  report("FromContact: first contact (s)", contact);
  report("FromContact: largest |free angle - table| after it (deg)", largest_departure * kRadToDeg);
}

// 5. Mode Off is the plain model: a steering block with mode Off, whatever its parameters, must
// not change a single double of the result (collision run with a steer table).
TEST(Steering, OffIsBitIdenticalToThePlainVehicle) {
  Vehicle v1 = crash_car("V1");
  v1.controls.steer.times = {0.0, 0.5};
  v1.controls.steer.values = {0.0, 0.1};
  Scenario plain = two_body(v1, start_at(0.0, 0.0, 0.0, 10.0), crash_car("V2"),
                            start_at(2.0, -4.0, 0.5 * kPi, 10.0));
  Scenario off = plain;
  SteeringSystem& steering = off.vehicles[0].steering;
  steering.mode = SteeringSystem::Mode::Off;
  steering.inertia = 1.0;
  steering.friction_torque = 0.0;
  steering.max_angle = 0.01;
  steering.pneumatic_trail = 0.5;
  const SimulationResult a = run_ok(plain);
  const SimulationResult b = run_ok(off);
  ASSERT_TRUE(a.contact);
  expect_identical(a, b);
  EXPECT_EQ(b.vehicles[0].steering_free_from, -1.0);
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

// ==== Weight transfer =======================================================================

// Per step of vehicle 0: the four tire loads used and the collision force along its x axis.
struct LoadSample {
  double time = 0;
  double dt = 0;
  std::array<double, kWheelCount> load{};
  double fx = 0;  // N, collision force along the vehicle's x axis over [time, time + dt]
  bool contact = false;
  double yaw_rate = 0;
};

class LoadObserver : public StepObserver {
 public:
  void record(const StepRecord& step) override {
    LoadSample sample;
    sample.time = step.time;
    const VehicleState& s = (*step.states)[0];
    for (int w = 0; w < kWheelCount; ++w) sample.load[w] = (*step.wheels)[0][w].load;
    const Vec2& f = (*step.collision_force)[0];
    sample.fx = f.x() * std::cos(s.heading) + f.y() * std::sin(s.heading);
    sample.contact = step.contact;
    sample.yaw_rate = s.yaw_rate;
    if (!samples.empty()) samples.back().dt = step.time - samples.back().time;
    samples.push_back(sample);
  }
  std::vector<LoadSample> samples;
};

// A crash_car square into a wide rigid barrier (collision_test's set-up: the wall's face 5 cm
// ahead of the bumper), tires off so that the car keeps rebounding and the run lasts, with
// weight transfer on.
Scenario barrier_impact(double speed, const WeightTransfer& transfer) {
  Vehicle car = crash_car("V1");
  car.weight_transfer = transfer;
  Scenario scenario =
      two_body(car, start_at(0.0, 0.0, 0.0, speed), testing::fixed_barrier("wall", 1.0, 20.0),
               start_at(2.65, 0.0, 0.0, 0.0));
  testing::tires_off(&scenario);
  scenario.simulation.max_time = 4.0;
  return scenario;
}

// A local extremum of samples y[k-1], y[k], y[k+1] refined by the parabola through them.
struct Peak {
  double time = 0;
  double value = 0;
};
Peak refine(const std::vector<double>& t, const std::vector<double>& y, std::size_t k) {
  const double h = t[k + 1] - t[k];
  const double denominator = y[k - 1] - 2.0 * y[k] + y[k + 1];
  const double shift = denominator == 0.0 ? 0.0 : 0.5 * (y[k - 1] - y[k + 1]) / denominator;
  return {t[k] + shift * h, y[k] - 0.25 * (y[k - 1] - y[k + 1]) * shift};
}

// 12. After separation nothing drives the pitch mode, so q obeys the free damped oscillator and
// so does the load moved, dW = (Omega^2 q + 2 zeta Omega q') / L, a fixed combination of q and
// q': dW = A exp(-zeta Omega t) cos(Omega_d t + phi), Omega_d = Omega sqrt(1 - zeta^2). Its
// maxima come exactly one damped period 1 / (f sqrt(1 - zeta^2)) apart, each
// exp(-2 pi zeta / sqrt(1 - zeta^2)) times the one before (likewise the minima).
// Tolerances: the pitch step is semi-implicit Euler, q'_n+1 = q'_n + (u - 2 zeta Omega q'_n -
// Omega^2 q_n) h, q_n+1 = q_n + q'_n+1 h, whose free update matrix
//   [[1 - 2 zeta Omega h, -Omega^2 h], [h (1 - 2 zeta Omega h), 1 - Omega^2 h^2]]
// has eigenvalues rho exp(+-i theta), rho^2 = 1 - 2 zeta Omega h (its determinant): the discrete
// free response is exactly a sampled damped sinusoid of period 2 pi h / theta, decaying by
// rho^(2 pi / theta) per period. At h = 2 ms that is 0.87178 s and 0.13795 against the
// continuous 0.87357 s and 0.13863: errors of -0.2 % and -0.5 %, both first order in h
// (2 zeta Omega h = 0.9 %). So the measured period and ratio must equal the discrete-map values
// to 1e-4 (the peaks are refined by a parabola through three samples), and the continuous
// formulas within 1 % and 2 %.
// Magnitude: the pulse is known from the recorded collision force, so by Duhamel's integral
// with the impulse response g(t) = exp(-zeta Omega t) sin(Omega_d t) / Omega_d of
// q'' + 2 zeta Omega q' + Omega^2 q = u, u = -F_x arm, the first peak of dW is predicted (2 %:
// the same first-order step error over the 0.14 s to the peak, and the staggered q').
// The load moves between the axles, so the four loads always sum to the weight (1e-12), and
// the clamp keeps every tire load >= 0: at 15 m/s with a 0.5 m arm the transfer asks for more
// than the rear axle carries and the rear tires are unloaded to exactly 0.
TEST(WeightTransfer, DecaysAsAFreeDampedOscillatorAfterSeparation) {
  WeightTransfer transfer;
  transfer.enabled = true;
  Scenario scenario = barrier_impact(4.0, transfer);
  scenario.simulation.dt_trajectory = 0.002;
  scenario.simulation.dt_separation = 0.002;
  LoadObserver observer;
  const SimulationResult result = run_ok(scenario, &observer);
  ASSERT_TRUE(result.contact);
  const Vehicle& car = scenario.vehicles[0];
  const double weight = car.mass * kGravity;
  const double static_front = weight * car.geometry.cg_to_rear_axle() / car.geometry.wheelbase;
  const double separation = result.vehicles[0].last_contact.time;
  const double omega = 2.0 * kPi * transfer.frequency;
  const double zeta = transfer.damping_ratio;
  const double sigma = zeta * omega;
  const double omega_d = omega * std::sqrt(1.0 - zeta * zeta);

  std::vector<double> t;
  std::vector<double> dw;
  double min_load = std::numeric_limits<double>::infinity();
  double worst_sum = 0;
  double last_contact = 0;
  for (const LoadSample& s : observer.samples) {
    const double sum = s.load[0] + s.load[1] + s.load[2] + s.load[3];
    worst_sum = std::max(worst_sum, std::abs(sum - weight) / weight);
    min_load = std::min({min_load, s.load[0], s.load[1], s.load[2], s.load[3]});
    if (s.contact) last_contact = s.time + s.dt;
    if (s.time >= separation) {
      t.push_back(s.time);
      dw.push_back(s.load[kLF] + s.load[kRF] - static_front);
    }
  }
  EXPECT_LT(worst_sum, 1e-12);
  EXPECT_GT(min_load, 0.0);  // no clamping in this case: the free oscillator holds
  EXPECT_LE(last_contact, separation + 1e-9);

  std::vector<Peak> maxima;
  std::vector<Peak> minima;
  for (std::size_t k = 1; k + 1 < dw.size(); ++k) {
    if (dw[k] > dw[k - 1] && dw[k] >= dw[k + 1]) maxima.push_back(refine(t, dw, k));
    if (dw[k] < dw[k - 1] && dw[k] <= dw[k + 1]) minima.push_back(refine(t, dw, k));
  }
  ASSERT_GE(maxima.size(), 2u);
  ASSERT_GE(minima.size(), 2u);
  EXPECT_GT(maxima[0].value, 0.0);  // a frontal impact loads the front
  const double period = 1.0 / (transfer.frequency * std::sqrt(1.0 - zeta * zeta));
  const double ratio = std::exp(-2.0 * kPi * zeta / std::sqrt(1.0 - zeta * zeta));
  const double max_ratio = maxima[1].value / maxima[0].value;
  const double min_ratio = minima[1].value / minima[0].value;
  EXPECT_NEAR(maxima[1].time - maxima[0].time, period, 0.01 * period);
  EXPECT_NEAR(minima[1].time - minima[0].time, period, 0.01 * period);
  EXPECT_NEAR(max_ratio, ratio, 0.02 * ratio);
  EXPECT_NEAR(min_ratio, ratio, 0.02 * ratio);
  // The discrete map's eigenvalue lambda = rho exp(i theta) (trace 2 rho cos theta).
  const double h = scenario.simulation.dt_trajectory;
  const double d = 1.0 - 2.0 * zeta * omega * h;
  const double trace = d + 1.0 - omega * omega * h * h;
  const double rho = std::sqrt(d);
  const double theta = std::acos(0.5 * trace / rho);
  const double discrete_period = 2.0 * kPi * h / theta;
  const double discrete_ratio = std::pow(rho, 2.0 * kPi / theta);
  EXPECT_NEAR(maxima[1].time - maxima[0].time, discrete_period, 1e-4 * discrete_period);
  EXPECT_NEAR(minima[1].time - minima[0].time, discrete_period, 1e-4 * discrete_period);
  EXPECT_NEAR(max_ratio, discrete_ratio, 1e-4 * discrete_ratio);
  EXPECT_NEAR(min_ratio, discrete_ratio, 1e-4 * discrete_ratio);

  // Duhamel: each step's force as an impulse at the step's midpoint (error O((Omega dt)^2)).
  double q = 0;
  double q_rate = 0;
  const double when = maxima[0].time;
  for (const LoadSample& s : observer.samples) {
    if (!s.contact || s.fx == 0.0) continue;
    const double impulse = -s.fx * transfer.arm * s.dt;
    const double tau = when - (s.time + 0.5 * s.dt);
    const double decay = std::exp(-sigma * tau);
    q += impulse * decay * std::sin(omega_d * tau) / omega_d;
    q_rate +=
        impulse * decay * (std::cos(omega_d * tau) - sigma / omega_d * std::sin(omega_d * tau));
  }
  const double predicted =
      (omega * omega * q + 2.0 * zeta * omega * q_rate) / car.geometry.wheelbase;
  EXPECT_NEAR(maxima[0].value, predicted, 0.02 * predicted);
  report("transfer: separation (s)", separation);
  report("transfer: first peak dW (N)", maxima[0].value);
  report("transfer: Duhamel prediction at that time (N)", predicted);
  report("transfer: first peak at (s)", maxima[0].time);
  report("transfer: period between maxima (s)", maxima[1].time - maxima[0].time);
  report("transfer: period between minima (s)", minima[1].time - minima[0].time);
  report("transfer: 1 / (f sqrt(1 - zeta^2)) (s)", period);
  report("transfer: discrete-map period (s)", discrete_period);
  report("transfer: ratio of maxima", max_ratio);
  report("transfer: ratio of minima", min_ratio);
  report("transfer: exp(-2 pi zeta / sqrt(1 - zeta^2))", ratio);
  report("transfer: discrete-map ratio", discrete_ratio);
  report("transfer: worst |sum of loads - W| / W", worst_sum);

  // Severe: the clamp.
  WeightTransfer strong = transfer;
  strong.arm = 0.5;
  LoadObserver severe;
  const SimulationResult hard = run_ok(barrier_impact(15.0, strong), &severe);
  ASSERT_TRUE(hard.contact);
  double lowest = std::numeric_limits<double>::infinity();
  double worst = 0;
  int unloaded = 0;
  for (const LoadSample& s : severe.samples) {
    const double sum = s.load[0] + s.load[1] + s.load[2] + s.load[3];
    worst = std::max(worst, std::abs(sum - weight) / weight);
    lowest = std::min({lowest, s.load[0], s.load[1], s.load[2], s.load[3]});
    unloaded += s.load[kLR] == 0.0 && s.load[kRR] == 0.0;
  }
  EXPECT_GE(lowest, 0.0);
  EXPECT_GT(unloaded, 0);
  EXPECT_LT(worst, 1e-12);
  report("transfer, severe: steps with the rear axle unloaded", unloaded);
}

// 13. Yaw resistance drops while the transfer acts. The front-heavy reference car (a = 1.2 m
// < b = 1.5 m) strikes a rigid 0.3 m pole with the left 0.35 m of its front at 15 m/s; the
// frontal force at its left corner turns it counter-clockwise, and it leaves the pole still
// rolling forward at about 9 m/s while spinning. Its tires then slow the spin by the moment of
// their side forces: spinning counter-clockwise while moving forward, the rear tires slide
// outward at a large slip angle (v + |r| b over u) and their saturated forces, mu F_r at the
// lever b, resist the spin, while the front tires' smaller slip (v - |r| a over u) gives forces
// that push the same way at the lever a and so drive the spin. Moving dW from the rear axle to
// the front weakens the first and strengthens the second. (In a pure spin about the CG the
// change would be mu dW (rho_f - rho_r), also a loss for a < b, the front wheels being nearer
// the CG.) So over the 0.3 s after separation the yaw rate falls less with weight transfer than
// without. The transfer acts during the 0.3 s of contact too, so the two runs separate with
// different yaw rates (both shown); the front stays loaded over the interval (mean dW > 0), and
// no tire is unloaded.
TEST(WeightTransfer, YawResistanceDropsWhileTheTransferActs) {
  auto run = [](bool enabled, LoadObserver* observer) {
    Vehicle car = crash_car("V1");
    car.weight_transfer.enabled = enabled;
    Scenario scenario =
        two_body(car, start_at(0.0, 0.0, 0.0, 15.0), testing::fixed_barrier("pole", 0.3, 0.3),
                 start_at(2.3, -0.7, 0.0, 0.0));
    scenario.simulation.max_time = 3.0;
    return run_ok(scenario, observer);
  };
  struct Drop {
    double at_separation = 0;
    double later = 0;
    double mean_transfer = 0;
    double lowest_load = std::numeric_limits<double>::infinity();
  };
  const Vehicle reference = crash_car("V1");
  const double static_front = reference.mass * kGravity * reference.geometry.cg_to_rear_axle() /
                              reference.geometry.wheelbase;
  auto measure = [static_front](const SimulationResult& result, const LoadObserver& observer) {
    Drop drop;
    const double t0 = result.vehicles[0].primary_separation.time;
    drop.at_separation = result.vehicles[0].primary_separation.state.yaw_rate;
    int n = 0;
    for (const LoadSample& s : observer.samples) {
      drop.lowest_load = std::min({drop.lowest_load, s.load[0], s.load[1], s.load[2], s.load[3]});
      if (s.time < t0 || s.time > t0 + 0.3 + 1e-9) continue;
      EXPECT_FALSE(s.contact) << s.time;
      drop.later = s.yaw_rate;
      drop.mean_transfer += s.load[kLF] + s.load[kRF] - static_front;
      ++n;
    }
    EXPECT_GT(n, 10);
    drop.mean_transfer /= std::max(n, 1);
    return drop;
  };
  LoadObserver with_observer;
  LoadObserver without_observer;
  const SimulationResult with = run(true, &with_observer);
  const SimulationResult without = run(false, &without_observer);
  ASSERT_TRUE(with.contact);
  ASSERT_TRUE(without.contact);
  ASSERT_EQ(with.contacts.size(), 1u);
  ASSERT_EQ(without.contacts.size(), 1u);
  const Drop a = measure(with, with_observer);
  const Drop b = measure(without, without_observer);
  EXPECT_LT(a.at_separation, -0.5);  // spinning counter-clockwise
  EXPECT_LT(b.at_separation, -0.5);
  EXPECT_GT(a.mean_transfer, 200.0);  // the front is loaded over the interval
  EXPECT_NEAR(b.mean_transfer, 0.0, 1e-9);
  EXPECT_GT(a.lowest_load, 0.0);
  const double fall_with = std::abs(a.at_separation) - std::abs(a.later);
  const double fall_without = std::abs(b.at_separation) - std::abs(b.later);
  EXPECT_GT(fall_without, 0.0);
  EXPECT_LT(fall_with, 0.5 * fall_without);
  report("spin: yaw rate at separation with transfer (rad/s)", a.at_separation);
  report("spin: yaw rate at separation without (rad/s)", b.at_separation);
  report("spin: fall of |r| over 0.3 s with transfer (rad/s)", fall_with);
  report("spin: fall of |r| over 0.3 s without (rad/s)", fall_without);
  report("spin: mean dW over the 0.3 s (N)", a.mean_transfer);
  report("spin: lowest tire load with transfer (N)", a.lowest_load);
}

// 14. Weight transfer disabled, whatever its parameters, leaves every double unchanged.
TEST(WeightTransfer, DisabledIsBitIdenticalToThePlainVehicle) {
  Scenario plain = barrier_impact(8.0, WeightTransfer{});
  plain.surface.friction = 0.75;  // tires on
  plain.vehicles[0].tires.rolling_resistance = 0.01;
  Scenario disabled = plain;
  WeightTransfer& transfer = disabled.vehicles[0].weight_transfer;
  transfer.enabled = false;
  transfer.arm = 1.0;
  transfer.frequency = 5.0;
  transfer.damping_ratio = 0.9;
  const SimulationResult a = run_ok(plain);
  const SimulationResult b = run_ok(disabled);
  ASSERT_TRUE(a.contact);
  expect_identical(a, b);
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

// A wheel rolling backwards steers toward its travel too: the pneumatic trail lies ahead of
// the contact centre then, so the side force's torque changes sign. A car sliding backwards at
// 20 deg to its axis (velocity at 200 deg from its heading) turns its released front wheels to
// about +20 deg, where the wheel plane contains the velocity.
TEST(Steering, ABackwardsRollingWheelAlsoSteersTowardItsTravel) {
  Vehicle car = crash_car("V1");
  car.steering.mode = SteeringSystem::Mode::Free;
  Scenario scenario = testing::single_vehicle(car, 8.0);
  scenario.start[0].sideslip = 200.0 * kDegToRad;
  scenario.simulation.max_time = 0.4;
  TraceRecorder trace;
  run_ok(scenario, &trace);
  const double final_steer = trace.records.back().wheels[0][0].steer;
  EXPECT_GT(final_steer, 5.0 * kDegToRad);
  EXPECT_LE(final_steer, car.steering.max_angle);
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
