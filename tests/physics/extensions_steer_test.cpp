// Physics tests of the SMAC-87 steer degree of freedom inside the engine (core/steering.cpp,
// SteeringSystem). Beside it, in the same executable: the impulsive constraints between
// interlocked structures (extensions_constraint_test.cpp) and the dynamic weight transfer of the
// pitch mode (extensions_weight_transfer_test.cpp).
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
#include <string>

#include "core/scenario.h"
#include "core/simulate.h"
#include "tests/support/physics_test_support.h"
#include "tests/support/smac87_test_support.h"
#include "tests/support/test_scenarios.h"

namespace smacfit {
namespace {

using testing::crash_car;
using testing::expect_identical;
using testing::expect_same_state;
using testing::kLF;
using testing::kRF;
using testing::report;
using testing::run_ok;
using testing::sliding_car;
using testing::start_at;
using testing::TraceRecord;
using testing::TraceRecorder;
using testing::two_body;

// ==== Steering degree of freedom ============================================================
//
// While free, I_s delta'' = -t_p (Fy_LF + Fy_RF) - friction - stops (scenario.h). The tire's
// side force opposes the wheel's lateral velocity, so a wheel sliding to its right (slip > 0)
// gets Fy < 0 and an aligning torque > 0 that steers it right, toward its direction of travel.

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

}  // namespace
}  // namespace smacfit
