// What the physics tests of the SMAC-87 extensions in the engine share
// (tests/physics/extensions_steer_test.cpp, extensions_constraint_test.cpp,
// extensions_weight_transfer_test.cpp): the wheels' indices, the bit-for-bit comparison of two
// runs, and a car sliding with a given steering system.
#pragma once

#include <gtest/gtest.h>

#include <cstddef>
#include <string>

#include "core/scenario.h"
#include "core/simulate.h"
#include "tests/support/test_scenarios.h"

namespace smacfit::testing {

inline constexpr int kLF = static_cast<int>(Wheel::LF);
inline constexpr int kRF = static_cast<int>(Wheel::RF);
inline constexpr int kLR = static_cast<int>(Wheel::LR);
inline constexpr int kRR = static_cast<int>(Wheel::RR);

inline void expect_same_state(const VehicleState& a, const VehicleState& b,
                              const std::string& what) {
  EXPECT_EQ(a.position.x(), b.position.x()) << what;
  EXPECT_EQ(a.position.y(), b.position.y()) << what;
  EXPECT_EQ(a.heading, b.heading) << what;
  EXPECT_EQ(a.velocity.x(), b.velocity.x()) << what;
  EXPECT_EQ(a.velocity.y(), b.velocity.y()) << what;
  EXPECT_EQ(a.yaw_rate, b.yaw_rate) << what;
}

// Every double of the two results must be the same bit for bit (== on doubles).
inline void expect_identical(const SimulationResult& a, const SimulationResult& b) {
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

// A mid-size car at the origin heading along +X at `speed` with the given sideslip (the CG
// velocity `sideslip` to the right of the heading) and yaw rate, with this steering system.
inline Scenario sliding_car(const SteeringSystem& steering, double sideslip, double yaw_rate,
                            double speed = 15.0) {
  Vehicle car = testing::mid_size_car();
  car.steering = steering;
  Scenario scenario = testing::single_vehicle(car, speed);
  scenario.start[0] = start_at(0.0, 0.0, 0.0, speed, sideslip, yaw_rate);
  scenario.simulation.max_time = 3.0;
  return scenario;
}

}  // namespace smacfit::testing
