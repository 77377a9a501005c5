// Physics tests of the trajectory engine (core/simulate.h), handling: steady cornering against
// the linear bicycle model and its saturation, and the spin-out's per-wheel kinematics and
// energy; in the executable of trajectory_test.cpp.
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

using testing::body_load;
using testing::BodyLoad;
using testing::kG;
using testing::kinetic_energy;
using testing::kLF;
using testing::kLR;
using testing::locked_skid;
using testing::report;
using testing::run_ok;
using testing::spin_out;
using testing::TraceRecord;
using testing::TraceRecorder;
using testing::wheel_offset;

// Power of one tire force at its own contact-point velocity, v_i = v_cg + omega x rho
// (u_i = u - r y, v_i = v + r x), in the wheel plane. A passive tire must have power <= 0.
double wheel_power(const Vehicle& car, const VehicleState& s, const WheelState& ws, int w) {
  const Vec2 rho = wheel_offset(car, w);
  const double ui = s.forward_velocity() - s.yaw_rate * rho.y();
  const double vi = s.lateral_velocity() + s.yaw_rate * rho.x();
  const double c = std::cos(ws.steer);
  const double sn = std::sin(ws.steer);
  return ws.longitudinal_force * (ui * c + vi * sn) + ws.lateral_force * (-ui * sn + vi * c);
}

// ---- 3. Steady cornering ---------------------------------------------------------------------

// Linear bicycle model (two axles, small angles, static loads): steady state
//   delta = L/R + K ay,  ay = u r,  K = m_f/C_f - m_r/C_r,  m_f = m b/L, m_r = m a/L,
// with C_f, C_r the axle cornering stiffnesses (two tires each), so r = u delta / (L + K u^2).
// The engine has four wheels on a track, a saturating tire and a finite step, so agreement
// within 3 % is the test. The small steer angles keep the normalised slip beta below ~0.1, where
// f(beta)/beta > 0.97; for the neutral car (C proportional to Fz: K = 0, equal front and rear
// beta) the tire nonlinearity cancels entirely.
TEST(SteadyCornering, SmallSteerMatchesLinearBicycleModel) {
  struct Case {
    double speed;
    double steer_deg;
    bool understeer;  // explicit 40/45 kN/rad front/rear tires; else the (neutral) default
  };
  for (const Case& c : {Case{15.0, 0.5, true}, Case{25.0, 0.25, true}, Case{25.0, 0.5, false}}) {
    Vehicle car = testing::mid_size_car();
    car.tires.rolling_resistance = 0.0;  // keep the speed constant
    double c_front = 0;
    double c_rear = 0;
    const double l = car.geometry.wheelbase;
    const double a = car.geometry.cg_to_front_axle;
    const double b = car.geometry.cg_to_rear_axle();
    if (c.understeer) {
      c_front = 2 * 40000.0;
      c_rear = 2 * 45000.0;
      for (int w = 0; w < kWheelCount; ++w) {
        car.tires.cornering_stiffness[w] = is_front(w) ? 40000.0 : 45000.0;
      }
    } else {
      c_front = 2 * 0.165 * kRadToDeg * car.mass * kG * b / (2 * l);
      c_rear = 2 * 0.165 * kRadToDeg * car.mass * kG * a / (2 * l);
    }
    const double delta = c.steer_deg * kDegToRad;
    testing::steer_constant(&car, delta);
    Scenario scenario = testing::single_vehicle(car, c.speed);
    scenario.simulation.max_time = 5.0;
    TraceRecorder trace;
    const SimulationResult result = run_ok(scenario, &trace);
    ASSERT_FALSE(result.vehicles[0].at_rest);
    ASSERT_FALSE(trace.records.empty());
    const TraceRecord& last = trace.records.back();
    const VehicleState& s = last.states[0];
    const double u = s.forward_velocity();
    const double k = car.mass * b / (l * c_front) - car.mass * a / (l * c_rear);
    const double r_model = u * delta / (l + k * u * u);
    const double ay_model = u * r_model;
    const double ay = body_load(car, s, last.wheels[0]).body_force.y() / car.mass;
    const std::string label = "v " + std::to_string(c.speed) + " steer " +
                              std::to_string(c.steer_deg) + (c.understeer ? " US" : " neutral");
    EXPECT_NEAR(s.yaw_rate, r_model, 0.03 * r_model) << label;
    EXPECT_NEAR(ay, ay_model, 0.03 * ay_model) << label;
    EXPECT_NEAR(u, c.speed, 0.01 * c.speed) << label;  // the speed stayed (nearly) constant
    report("bicycle yaw-rate rel. error (" + label + ")", s.yaw_rate / r_model - 1);
    report("bicycle ay rel. error (" + label + ")", ay / ay_model - 1);
  }
}

// At a large steer angle the linear model asks for several g, but the tire forces are bounded by
// the friction circle: |sum F| <= sum mu Fz = mu W, so |a| <= mu g at every step, and the
// lateral acceleration saturates just below mu g (part of the circle goes to the longitudinal
// drag component of the steered front tires' side force).
TEST(SteadyCornering, LateralAccelerationSaturatesAtMuG) {
  const double mu = 0.75;
  Vehicle car = testing::mid_size_car();
  car.tires.rolling_resistance = 0.0;
  const double delta = 12.0 * kDegToRad;
  testing::steer_constant(&car, delta);
  const double v0 = 20.0;
  Scenario scenario = testing::single_vehicle(car, v0, mu);
  scenario.simulation.max_time = 3.0;
  TraceRecorder trace;
  run_ok(scenario, &trace);
  const double linear_ay = v0 * v0 * delta / car.geometry.wheelbase;  // neutral car, K = 0
  ASSERT_GT(linear_ay, 3 * mu * kG);
  double max_ay = 0;
  for (const TraceRecord& rec : trace.records) {
    const BodyLoad load = body_load(car, rec.states[0], rec.wheels[0]);
    EXPECT_LE(load.body_force.norm() / car.mass, mu * kG * (1 + 1e-12)) << rec.time;
    max_ay = std::max(max_ay, std::abs(load.body_force.y()) / car.mass);
  }
  EXPECT_LE(max_ay, mu * kG * (1 + 1e-12));
  EXPECT_GE(max_ay, 0.9 * mu * kG);
  report("max lateral acceleration / (mu g)", max_ay / (mu * kG));
}

// ---- 5. Spin-out -----------------------------------------------------------------------------

// With per-wheel velocities the wheels of a spinning car slide sideways (|r rho| ~ 5 m/s here)
// and their forces brake the rotation. The legacy CG-velocity kinematics has no yaw damping: once
// the CG has stopped, every wheel sees zero velocity, so no tire force acts and the car keeps
// spinning in place at a constant rate until max_time. "Substantially different" is therefore
// checked as: the legacy run never comes to rest and turns at least one extra revolution, and the
// rest positions differ by more than 5 % of the path (five times the 1 % step-size effect that
// the convergence test allows).
TEST(SpinOut, PerWheelVelocitiesChangeTheOutcome) {
  const Scenario scenario = spin_out();
  const SimulationResult correct = run_ok(scenario);
  EngineOptions legacy_options;
  legacy_options.cg_velocity_for_all_wheels = true;
  const SimulationResult legacy = run_ok(scenario, nullptr, legacy_options);
  ASSERT_EQ(correct.status, RunStatus::Completed);
  ASSERT_EQ(legacy.status, RunStatus::Completed);
  const VehicleOutcome& a = correct.vehicles[0];
  const VehicleOutcome& b = legacy.vehicles[0];
  ASSERT_TRUE(a.at_rest);
  EXPECT_FALSE(b.at_rest);
  EXPECT_GT(std::abs(b.final_state.yaw_rate), 10 * scenario.simulation.rest_yaw_rate);
  const double position_gap = (a.final_state.position - b.final_state.position).norm();
  const double heading_gap = std::abs(a.final_state.heading - b.final_state.heading);
  EXPECT_GT(position_gap, 0.05 * a.path_length);
  EXPECT_GT(heading_gap, 2 * kPi);
  report("spin-out rest-position gap / path (legacy vs per-wheel)", position_gap / a.path_length);
  report("spin-out rest-heading gap (deg)", heading_gap * kRadToDeg);
  report("spin-out cumulative rotation (deg)", a.final_state.heading * kRadToDeg);
}

// Pure spin on the spot (CG at rest, r0 = 2 rad/s) with all wheels locked: each contact point
// slides tangentially at |r0| rho_i, so each tire gives mu Fz_i against that velocity (the
// locked-wheel Coulomb limit). First step, exactly:
//   r1 = r0 - dt mu sum(Fz_i rho_i) / Iz,
//   V_Y1 = dt F_y / m,  F_y = -mu sum(Fz_i x_i / rho_i) = -2 mu Fz_f a (1/rho_f - 1/rho_r)
// (F_x cancels left/right; Fz_f a = Fz_r b by the static moment balance). With CG velocities at
// every wheel nothing moves relative to the road, no force acts, and r stays r0 for ever.
TEST(SpinOut, PureSpinFirstStepMatchesRigidBodyKinematics) {
  const double mu = 0.75;
  const double r0 = 2.0;
  Scenario scenario = locked_skid(0.0, mu);
  scenario.start[0].yaw_rate = r0;
  scenario.simulation.max_time = 0.5;
  const Vehicle& car = scenario.vehicles[0];
  const double dt = scenario.simulation.dt_trajectory;
  const double l = car.geometry.wheelbase;
  const double a = car.geometry.cg_to_front_axle;
  const double b = car.geometry.cg_to_rear_axle();
  const double fz_front = car.mass * kG * b / (2 * l);
  const double fz_rear = car.mass * kG * a / (2 * l);
  const double rho_front = wheel_offset(car, kLF).norm();
  const double rho_rear = wheel_offset(car, kLR).norm();
  const double moment = -mu * 2 * (fz_front * rho_front + fz_rear * rho_rear);
  const double force_y = -2 * mu * fz_front * a * (1 / rho_front - 1 / rho_rear);

  TraceRecorder trace;
  run_ok(scenario, &trace);
  ASSERT_GE(trace.records.size(), 2u);
  const VehicleState& s1 = trace.records[1].states[0];
  EXPECT_NEAR(s1.yaw_rate, r0 + dt * moment / car.yaw_inertia, 1e-12);
  EXPECT_NEAR(s1.velocity.y(), dt * force_y / car.mass, 1e-12);
  EXPECT_NEAR(s1.velocity.x(), 0.0, 1e-12);
  EXPECT_LT(force_y, 0.0);  // nonzero: rho_front != rho_rear

  EngineOptions legacy_options;
  legacy_options.cg_velocity_for_all_wheels = true;
  const SimulationResult legacy = run_ok(scenario, nullptr, legacy_options);
  EXPECT_EQ(legacy.vehicles[0].final_state.yaw_rate, r0);
  EXPECT_NEAR(legacy.vehicles[0].final_state.heading, r0 * 0.5, 1e-12);
  EXPECT_EQ(legacy.vehicles[0].final_state.speed(), 0.0);
}

// Kinetic energy T = m|V|^2/2 + Iz r^2/2 of the spinning car, step by step. For the
// semi-implicit step V' = V + F dt/m, r' = r + M dt/Iz exactly
//   T' - T = dt (F.V + M r) + dt^2 (|F|^2/(2m) + M^2/(2 Iz)),
// and F.V + M r = sum_i F_i . v_i (rigid body), the power of each tire force at its own contact
// velocity, which is <= 0 for a passive tire (each component opposes its sliding velocity). So
// T can rise only by the second-order term, which the test bounds and shows to be tiny; every
// tire's power is checked separately, and the identity confirms the recorded forces are the
// ones integrated.
TEST(SpinOut, KineticEnergyOnlyDecreases) {
  const Scenario scenario = spin_out();
  const Vehicle& car = scenario.vehicles[0];
  TraceRecorder trace;
  const SimulationResult result = run_ok(scenario, &trace);
  ASSERT_TRUE(result.vehicles[0].at_rest);
  const auto& recs = trace.records;
  ASSERT_GT(recs.size(), 50u);
  const double t0 = kinetic_energy(car, recs.front().states[0]);
  int increases = 0;
  double max_increase = 0;
  double max_second_order_share = 0;
  for (std::size_t k = 0; k + 1 < recs.size(); ++k) {
    const TraceRecord& now = recs[k];
    const TraceRecord& next = recs[k + 1];
    if (now.at_rest[0]) break;
    const VehicleState& s = now.states[0];
    const double dt = next.time - now.time;
    const BodyLoad load = body_load(car, s, now.wheels[0]);
    double power = 0;
    for (int w = 0; w < kWheelCount; ++w) {
      const double p = wheel_power(car, s, now.wheels[0][w], w);
      EXPECT_LE(p, 1e-9 * t0) << "wheel " << w << " t " << now.time;
      power += p;
    }
    const double second_order = dt * dt *
                                (load.earth_force.squaredNorm() / (2 * car.mass) +
                                 load.moment * load.moment / (2 * car.yaw_inertia));
    const double change = kinetic_energy(car, next.states[0]) - kinetic_energy(car, s);
    if (!next.at_rest[0]) {  // the rest step zeroes the velocities: no identity there
      EXPECT_NEAR(change, dt * power + second_order, 1e-9 * t0) << now.time;
    }
    EXPECT_LE(change, second_order + 1e-9 * t0) << now.time;
    if (change > 0) {
      ++increases;
      max_increase = std::max(max_increase, change);
    }
    if (power < 0) {
      max_second_order_share = std::max(max_second_order_share, second_order / (-dt * power));
    }
  }
  EXPECT_LE(max_increase, 1e-4 * t0);
  report("spin-out steps with an energy increase", increases);
  report("spin-out largest energy increase / T0", max_increase / t0);
  report("spin-out max second-order / first-order energy term", max_second_order_share);
  EXPECT_EQ(kinetic_energy(car, result.vehicles[0].final_state), 0.0);
}

// Coulomb friction can only bring a rotation to rest: a car spinning on the spot with all wheels
// locked decelerates at dr/dt = -mu sum(Fz_i rho_i)/Iz (see the pure-spin test) and must stop
// there, never reverse its yaw rate, and be at rest after about r0 Iz/(mu sum Fz_i rho_i). The
// friction null band must not overshoot zero in the last step. Here sum(m_i rho_i^2) = 3544
// kg m^2 (m_i = Fz_i/g): a band sized for the tire's translational mass share alone reverses r
// by (3544/Iz - 1) of itself per step, i.e. it flips sign for every Iz below 3544 and, for the
// low inertias (k = sqrt(Iz/m) = 1.0, 0.9 m: 3544/Iz > 2), chatters for ever above
// rest_yaw_rate.
TEST(SpinOut, CoulombSpinStopsWithoutYawReversal) {
  const double mu = 0.75;
  for (double iz : {2500.0, 2000.0, 1500.0, 1200.0, 1000.0}) {
    for (double r0 : {0.3, 0.5, 0.8}) {
      Scenario scenario = locked_skid(0.0, mu);
      scenario.vehicles[0].yaw_inertia = iz;
      scenario.start[0].yaw_rate = r0;
      scenario.simulation.max_time = 5.0;
      const Vehicle& car = scenario.vehicles[0];
      const Geometry& geo = car.geometry;
      double friction_moment = 0;
      for (int w = 0; w < kWheelCount; ++w) {
        const double lever = is_front(w) ? geo.cg_to_rear_axle() : geo.cg_to_front_axle;
        const double fz = car.mass * kG * lever / (2 * geo.wheelbase);
        friction_moment += mu * fz * wheel_offset(car, w).norm();
      }
      const double stop_time = r0 * iz / friction_moment;
      TraceRecorder trace;
      const SimulationResult result = run_ok(scenario, &trace);
      const std::string label = "Iz " + std::to_string(iz) + " r0 " + std::to_string(r0);
      EXPECT_TRUE(result.vehicles[0].at_rest) << label;
      EXPECT_LE(result.vehicles[0].rest_time, stop_time + 5 * scenario.simulation.dt_trajectory)
          << label;
      double previous = r0;
      double first_violation = -1;
      for (const TraceRecord& rec : trace.records) {
        const double r = rec.states[0].yaw_rate;
        // Never reversed, and only decreasing.
        if (first_violation < 0 && (r < 0.0 || r > previous + 1e-12)) first_violation = rec.time;
        previous = r;
      }
      EXPECT_LT(first_violation, 0.0)
          << label << ": yaw rate reversed or grew at t = " << first_violation;
    }
  }
}

}  // namespace
}  // namespace smacfit
