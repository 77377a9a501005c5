// Tests of the CRASH3 / EDCRASH closed form (core/crash3.h), the speeds: impact speeds and PDOF
// from linear momentum, the spin-out seed of the separation velocities, the consistency checks.
// Section numbers refer to the design note core/physics-notes.md; in the executable of
// crash3_test.cpp.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "core/crash3.h"
#include "core/planar.h"

namespace smacfit {
namespace {

// ---- Momentum (D7) --------------------------------------------------------------------------

struct SyntheticCollision {
  MomentumVehicle first;
  MomentumVehicle second;
  double v1 = 0;
  double v2 = 0;
  Vec2 impulse_on_first{0, 0};
};

// Known impact velocities and an impulse J on vehicle 1 (-J on vehicle 2): momentum is exactly
// conserved.
SyntheticCollision synthetic(double theta1_deg, double theta2_deg, double v1, double v2,
                             const Vec2& impulse, double slip1_deg = 0, double slip2_deg = 0) {
  SyntheticCollision c;
  c.v1 = v1;
  c.v2 = v2;
  c.impulse_on_first = impulse;
  c.first.mass = 1600.0;
  c.second.mass = 1150.0;
  c.first.course = theta1_deg * kDegToRad;
  c.second.course = theta2_deg * kDegToRad;
  c.first.heading = c.first.course - slip1_deg * kDegToRad;
  c.second.heading = c.second.course - slip2_deg * kDegToRad;
  const Vec2 u1(std::cos(c.first.course), std::sin(c.first.course));
  const Vec2 u2(std::cos(c.second.course), std::sin(c.second.course));
  c.first.separation_velocity = v1 * u1 + impulse / c.first.mass;
  c.second.separation_velocity = v2 * u2 - impulse / c.second.mass;
  return c;
}

TEST(Crash3Momentum, RecoversKnownImpactSpeeds) {
  const std::vector<SyntheticCollision> cases = {
      synthetic(0, 90, 15.0, 12.0, {-9000, 6000}),
      synthetic(0, 60, 8.8, 8.8, {-7000, -9000}),
      synthetic(30, -100, 20.0, 5.0, {-12000, 14000}, 3, -4),
      synthetic(180, -60, 8.95, 8.86, {11000, 5000}),
      synthetic(-45, 170, 25.0, 18.0, {-3000, 20000}),
      synthetic(10, 35, 30.0, 10.0, {-15000, 2000})};
  for (const auto& c : cases) {
    const MomentumSolution m = momentum_solution(c.first, c.second);
    ASSERT_FALSE(m.singular);
    EXPECT_NEAR(m.vehicles[0].impact_speed, c.v1, 1e-9 * c.v1);
    EXPECT_NEAR(m.vehicles[1].impact_speed, c.v2, 1e-9 * c.v2);
    EXPECT_NEAR(m.vehicles[0].delta_v, c.impulse_on_first.norm() / c.first.mass,
                1e-9 * m.vehicles[0].delta_v);
    EXPECT_NEAR(m.vehicles[1].delta_v, c.impulse_on_first.norm() / c.second.mass,
                1e-9 * m.vehicles[1].delta_v);
  }
}

TEST(Crash3Momentum, PdofOfAKnownImpulse) {
  // Vehicle 1 heading 30 deg; the impulse on it points to earth 30 + 180 + 25 deg, i.e. it comes
  // from 25 deg to the right of straight ahead: PDOF1 = +25 deg. Vehicle 2 gets the opposite
  // impulse, pointing to earth 55 deg, so coming from earth 235 deg; heading -100 deg, so
  // PDOF2 = 235 - (-100) - 360 = -25 deg.
  const double impulse_direction = (30.0 + 180.0 + 25.0) * kDegToRad;
  const Vec2 impulse = 15000.0 * Vec2(std::cos(impulse_direction), std::sin(impulse_direction));
  const SyntheticCollision c = synthetic(30, -100, 20.0, 5.0, impulse);
  const MomentumSolution m = momentum_solution(c.first, c.second);
  ASSERT_FALSE(m.singular);
  EXPECT_NEAR(m.vehicles[0].pdof, 25.0 * kDegToRad, 1e-9);
  EXPECT_NEAR(m.vehicles[1].pdof, -25.0 * kDegToRad, 1e-9);
  EXPECT_NEAR(check_pdof_relation(m.vehicles[0].pdof, c.first.heading, m.vehicles[1].pdof,
                                  c.second.heading, 1e-6)
                  .deviation,
              0.0, 1e-9);
  // Kinetic-energy loss equals the work of the impulse, J.(v1i + v1s)/2 - J.(v2i + v2s)/2.
  const Vec2 v1i = m.vehicles[0].impact_velocity;
  const Vec2 v2i = m.vehicles[1].impact_velocity;
  const double work = impulse.dot(v1i + c.first.separation_velocity) / 2.0 -
                      impulse.dot(v2i + c.second.separation_velocity) / 2.0;
  EXPECT_NEAR(m.kinetic_energy_loss, -work, 1e-6);
}

TEST(Crash3Momentum, NearCollinearIsSingular) {
  for (double theta2 : {5.0, -8.0, 175.0, 185.0, -178.0, 360.0 + 3.0}) {
    const SyntheticCollision c = synthetic(0, theta2, 15.0, 10.0, {-5000, 100});
    const MomentumSolution m = momentum_solution(c.first, c.second);
    EXPECT_TRUE(m.singular) << theta2;
    EXPECT_FALSE(m.message.empty());
  }
  for (double theta2 : {11.0, 169.0, -30.0, 100.0}) {
    const SyntheticCollision c = synthetic(0, theta2, 15.0, 10.0, {-5000, 100});
    EXPECT_FALSE(momentum_solution(c.first, c.second).singular) << theta2;
  }
}

// ---- Spin-out seed (D8) ---------------------------------------------------------------------

TEST(Crash3SpinOut, StraightRolloutFromLockFractions) {
  Geometry geometry;
  geometry.wheelbase = 2.8;
  geometry.cg_to_front_axle = 1.12;  // 60 % of the weight on the front axle
  const auto loads = static_load_fractions(geometry);
  EXPECT_NEAR(loads[0] + loads[1], 0.6, 1e-12);
  EXPECT_NEAR(loads[2] + loads[3], 0.4, 1e-12);
  EXPECT_NEAR(lock_drag_factor(0.8, loads, {1, 1, 1, 1}), 0.8, 1e-12);
  EXPECT_NEAR(lock_drag_factor(0.8, loads, {1, 1, 0, 0}), 0.8 * 0.6, 1e-12);
  EXPECT_NEAR(lock_drag_factor(0.8, loads, {0, 0, 0, 1}), 0.8 * 0.2, 1e-12);

  SpinOutInput input;
  input.separation_position = {2.0, 1.0};
  input.rest_position = {2.0 + 18.0, 1.0 + 24.0};  // 30 m away
  input.separation_heading = 0.3;
  input.rest_heading = 0.35;
  input.friction = 0.8;
  input.load_fraction = loads;
  input.lock_fraction = {1, 1, 0, 0};
  const SpinOutEstimate s = estimate_spin_out(input);
  EXPECT_FALSE(s.rotating);
  EXPECT_NEAR(s.path_length, 30.0, 1e-12);
  EXPECT_NEAR(s.speed, std::sqrt(2.0 * kGravity * 0.48 * 30.0), 1e-12);
  EXPECT_DOUBLE_EQ(s.yaw_rate, 0.0);
  EXPECT_NEAR(s.departure_direction, std::atan2(24.0, 18.0), 1e-12);
}

TEST(Crash3SpinOut, RotatingSkidDepartsUpstream) {
  SpinOutInput input;
  input.rest_position = {20.0, 0.0};
  input.separation_heading = 0.0;
  input.rest_heading = 120 * kDegToRad;  // clockwise spin
  input.friction = 0.7;
  const SpinOutEstimate cw = estimate_spin_out(input);
  ASSERT_TRUE(cw.rotating);
  EXPECT_LT(cw.departure_direction, cw.chord_direction);  // clockwise: to the left of the rest
  EXPECT_NEAR(cw.course_change, 60 * kDegToRad, 1e-12);
  EXPECT_NEAR(cw.upstream_angle, -30 * kDegToRad, 1e-12);
  EXPECT_GT(cw.path_length, cw.chord_length);
  EXPECT_NEAR(cw.speed, std::sqrt(2.0 * 0.7 * kGravity * cw.path_length), 1e-12);
  EXPECT_NEAR(cw.yaw_rate, cw.speed * input.rest_heading / cw.path_length, 1e-12);
  EXPECT_GT(cw.yaw_rate, 0.0);
  EXPECT_NEAR(cw.time_to_rest, 2.0 * input.rest_heading / cw.yaw_rate, 1e-12);

  input.rest_heading = -400 * kDegToRad;  // counter-clockwise, more than a turn: course cap
  const SpinOutEstimate ccw = estimate_spin_out(input);
  EXPECT_GT(ccw.departure_direction, ccw.chord_direction);  // to the right
  EXPECT_NEAR(ccw.upstream_angle, 45 * kDegToRad, 1e-12);
  EXPECT_LT(ccw.yaw_rate, 0.0);

  input.course_fraction = 0.0;  // no path curvature: straight to rest
  const SpinOutEstimate straight = estimate_spin_out(input);
  EXPECT_NEAR(straight.departure_direction, straight.chord_direction, 1e-15);
  EXPECT_NEAR(straight.path_length, 20.0, 1e-12);
}

// ---- Consistency checks (EDCRASH ranges) ----------------------------------------------------

// The checks are data: their numbers in SI with their dimension (the text is made at the edge:
// tests/unit/warning_test.cpp, TheTextOfEachConsistencyCheck).
TEST(Crash3Consistency, RangesAndTheirNumbers) {
  EXPECT_TRUE(check_delta_v(0, 5.4, 5.0, 0.10).passed);
  const ConsistencyCheck dv = check_delta_v(1, 6.0, 5.0, 0.10);
  EXPECT_FALSE(dv.passed);
  EXPECT_EQ(dv.name, "delta_v");
  EXPECT_EQ(dv.vehicle, 1);
  EXPECT_EQ(dv.dimension, Dimension::Speed);
  EXPECT_EQ(dv.value, 6.0);
  EXPECT_EQ(dv.reference, 5.0);
  EXPECT_NEAR(dv.deviation, 0.2, 1e-12);
  EXPECT_EQ(dv.limit, 0.10);
  EXPECT_TRUE(check_pdof(0, 175 * kDegToRad, -178 * kDegToRad, 10 * kDegToRad).passed);
  const ConsistencyCheck pdof = check_pdof(0, 20 * kDegToRad, 5 * kDegToRad, 10 * kDegToRad);
  EXPECT_FALSE(pdof.passed);
  EXPECT_EQ(pdof.dimension, Dimension::Angle);
  EXPECT_NEAR(pdof.deviation, 15 * kDegToRad, 1e-12);
  EXPECT_TRUE(check_energy(120e3, 90e3, 0.5).passed);
  const ConsistencyCheck energy = check_energy(150e3, 90e3, 0.5);
  EXPECT_FALSE(energy.passed);
  EXPECT_EQ(energy.dimension, Dimension::Energy);
  EXPECT_EQ(energy.vehicle, -1);
  EXPECT_FALSE(check_energy(150e3, 0.0, 0.5).passed);  // no loss at all: not physical
  EXPECT_TRUE(check_forces(100e3, 190e3, 1.0).passed);
  const ConsistencyCheck force = check_forces(300e3, 100e3, 1.0);
  EXPECT_FALSE(force.passed);
  EXPECT_EQ(force.dimension, Dimension::Force);
  EXPECT_NEAR(force.deviation, 2.0, 1e-12);
  // PDOF1 + psi1 = PDOF2 + psi2 + 180: -30 + 180 = 150 and 30 - 60 + 180 = 150.
  EXPECT_TRUE(
      check_pdof_relation(-30 * kDegToRad, kPi, 30 * kDegToRad, -60 * kDegToRad, 10 * kDegToRad)
          .passed);
  EXPECT_FALSE(
      check_pdof_relation(-30 * kDegToRad, kPi, 50 * kDegToRad, -60 * kDegToRad, 10 * kDegToRad)
          .passed);
}

}  // namespace
}  // namespace smacfit
