// What the physics tests of the trajectory engine share (tests/physics/trajectory_test.cpp,
// trajectory_handling_test.cpp, trajectory_run_test.cpp): gravity and the wheels' indices, the
// independent mechanics the checks use (a wheel's offset, the resultant of the tire forces), and
// the locked skid and spin-out scenarios.
#pragma once

#include <array>
#include <cmath>

#include "core/scenario.h"
#include "core/simulate.h"
#include "tests/support/test_scenarios.h"

namespace smacfit::testing {

inline constexpr double kG = kGravity;
inline constexpr int kLF = static_cast<int>(Wheel::LF);
inline constexpr int kRF = static_cast<int>(Wheel::RF);
inline constexpr int kLR = static_cast<int>(Wheel::LR);
inline constexpr int kRR = static_cast<int>(Wheel::RR);

// ---- Independent mechanics used by the checks ----------------------------------------------

// Wheel centre in vehicle axes (x forward, y right): LF (a, -Tf/2), RF (a, Tf/2),
// LR (-b, -Tr/2), RR (-b, Tr/2).
inline Vec2 wheel_offset(const Vehicle& car, int w) {
  const Geometry& geo = car.geometry;
  const double x = is_front(w) ? geo.cg_to_front_axle : -geo.cg_to_rear_axle();
  const double half_track = 0.5 * (is_front(w) ? geo.track_front : geo.track_rear);
  return {x, is_left(w) ? -half_track : half_track};
}

// Resultant of the recorded tire forces: earth-frame force, vehicle-frame force and the moment
// about the CG (M = x Fy - y Fx, clockwise positive).
struct BodyLoad {
  Vec2 earth_force{0, 0};
  Vec2 body_force{0, 0};
  double moment = 0;
};

inline BodyLoad body_load(const Vehicle& car, const VehicleState& s,
                          const std::array<WheelState, kWheelCount>& wheels) {
  BodyLoad load;
  for (int w = 0; w < kWheelCount; ++w) {
    const WheelState& ws = wheels[w];
    const double c = std::cos(ws.steer);
    const double sn = std::sin(ws.steer);
    const double fx = ws.longitudinal_force * c - ws.lateral_force * sn;
    const double fy = ws.longitudinal_force * sn + ws.lateral_force * c;
    const Vec2 rho = wheel_offset(car, w);
    load.body_force += Vec2{fx, fy};
    load.moment += rho.x() * fy - rho.y() * fx;
  }
  const double ch = std::cos(s.heading);
  const double sh = std::sin(s.heading);
  load.earth_force = {ch * load.body_force.x() - sh * load.body_force.y(),
                      sh * load.body_force.x() + ch * load.body_force.y()};
  return load;
}

inline Scenario locked_skid(double speed, double friction) {
  Vehicle car = testing::mid_size_car();
  testing::brake_all(&car, 1.0);
  return testing::single_vehicle(car, speed, friction);
}

// High yaw rate at low speed: 8 m/s, 30 deg sideslip, 200 deg/s, rear wheels locked (a
// handbrake or damaged-axle spin). The wheel velocities (|r rho| ~ 5 m/s) are as large as the
// CG velocity, so the per-wheel kinematics dominate the tire forces.
inline Scenario spin_out() {
  Vehicle car = testing::mid_size_car();
  testing::brake_wheels(&car, {Wheel::LR, Wheel::RR}, 1.0);
  Scenario scenario = testing::single_vehicle(car, 8.0);
  scenario.start[0].sideslip = 30.0 * kDegToRad;
  scenario.start[0].yaw_rate = 200.0 * kDegToRad;
  return scenario;
}

}  // namespace smacfit::testing
