// Scenarios built in code for the physics tests and benchmarks (no case file needed).
#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <initializer_list>
#include <string>
#include <utility>
#include <vector>

#include "core/scenario.h"
#include "core/simulate.h"

namespace smacfit::testing {

// A mid-size passenger car: 1500 kg, Iz = 2500 kg m^2, 4.6 m x 1.8 m, wheelbase 2.7 m with the
// CG 1.2 m behind the front axle, track 1.5 m, default cornering stiffness, no structure.
inline Vehicle mid_size_car(const std::string& id = "V1") {
  Vehicle car;
  car.id = id;
  car.mass = 1500.0;
  car.yaw_inertia = 2500.0;
  car.geometry.length = 4.6;
  car.geometry.width = 1.8;
  car.geometry.cg_to_front = 2.1;
  car.geometry.wheelbase = 2.7;
  car.geometry.cg_to_front_axle = 1.2;
  car.geometry.track_front = 1.5;
  car.geometry.track_rear = 1.5;
  return car;
}

// All four wheels braked at `fraction` of the available friction from t = 0.
inline void brake_all(Vehicle* car, double fraction) {
  for (TimeTable& table : car->controls.brake) {
    table.times = {0.0};
    table.values = {fraction};
  }
}

// One vehicle on a uniform surface, starting at the origin heading along +X.
inline Scenario single_vehicle(const Vehicle& car, double speed, double friction = 0.75) {
  Scenario scenario;
  scenario.name = "test";
  scenario.surface.friction = friction;
  scenario.vehicles = {car};
  StartState start;
  start.speed = speed;
  scenario.start = {start};
  scenario.simulation.max_time = 30.0;
  return scenario;
}

// Both wheels of the vehicle's trailer (LT, RT) braked at `fraction` from t = 0.
inline void brake_trailer(Vehicle* vehicle, double fraction) {
  for (TimeTable& table : vehicle->trailer->brake) {
    table.times = {0.0};
    table.values = {fraction};
  }
}

// The listed wheels braked at `fraction` of the available friction from t = 0.
inline void brake_wheels(Vehicle* car, std::initializer_list<Wheel> wheels, double fraction) {
  for (Wheel wheel : wheels) {
    TimeTable& table = car->controls.brake[static_cast<int>(wheel)];
    table.times = {0.0};
    table.values = {fraction};
  }
}

// A constant front road-wheel angle (rad, + = right) from t = 0.
inline void steer_constant(Vehicle* car, double angle) {
  car->controls.steer.times = {0.0};
  car->controls.steer.values = {angle};
}

// A half-plane friction zone on the chosen side of the directed line from -> to (SAE frame:
// "right" is 90 deg clockwise from the line direction seen from above).
inline FrictionZone half_plane_zone(double friction, const Vec2& from, const Vec2& to,
                                    bool right_side) {
  FrictionZone zone;
  zone.name = "half-plane";
  zone.friction = friction;
  zone.kind = FrictionZone::Kind::HalfPlane;
  zone.line_from = from;
  zone.line_to = to;
  zone.right_side = right_side;
  return zone;
}

// A two-axle tractor (8000 kg, rear axle at the tandem centre) towing a loaded 14.6 m van
// semitrailer (20000 kg) by a fifth wheel 0.3 m ahead of the tractor's rear axle; the king-pin
// 1 m behind the trailer's front face, the trailer axle (tandem centre) 11 m behind it. Default
// cornering stiffness, no articulation friction, no structure.
inline Vehicle tractor_semitrailer(const std::string& id = "T1") {
  Vehicle tractor;
  tractor.id = id;
  tractor.mass = 8000.0;
  tractor.yaw_inertia = 30000.0;
  tractor.geometry.length = 6.0;
  tractor.geometry.width = 2.5;
  tractor.geometry.cg_to_front = 2.0;
  tractor.geometry.wheelbase = 4.5;
  tractor.geometry.cg_to_front_axle = 1.5;
  tractor.geometry.track_front = 2.0;
  tractor.geometry.track_rear = 1.85;
  Trailer trailer;
  trailer.mass = 20000.0;
  trailer.yaw_inertia = 20000.0 * (14.6 * 14.6 + 2.6 * 2.6) / 12.0;  // uniform box
  trailer.length = 14.6;
  trailer.width = 2.6;
  trailer.cg_to_front = 7.0;
  trailer.hitch_x = 6.0;
  trailer.tractor_hitch_x = -2.7;
  trailer.axle_x = -5.0;
  trailer.track = 1.85;
  tractor.trailer = trailer;
  return tractor;
}

// ---- Collision scenarios -------------------------------------------------------------------

// A uniform crushable structure: the same Kv (N/m^2) on all four sides and the given
// restitution parabola. 7e5 N/m^2 is about 100 lb/in^2, a typical passenger-car front (design
// note H: 30-130 lb/in^2).
inline void give_structure(Vehicle* car, double kv = 7.0e5,
                           const Restitution& restitution = Restitution::normal()) {
  Structure structure;
  for (auto& side : structure.kv) side = kv;
  structure.restitution = restitution;
  car->structure = structure;
}

// testing::mid_size_car() with a uniform structure.
inline Vehicle crash_car(const std::string& id = "V1", double kv = 7.0e5,
                         const Restitution& restitution = Restitution::normal()) {
  Vehicle car = mid_size_car(id);
  give_structure(&car, kv, restitution);
  return car;
}

// A fixed object (barrier, wall, pole): infinite mass, no tires. Without a structure it is
// rigid. The outline is a length x width rectangle centred on its reference point, its "front"
// along its heading.
inline Vehicle fixed_barrier(const std::string& id, double length, double width) {
  Vehicle barrier;
  barrier.id = id;
  barrier.fixed = true;
  barrier.geometry.length = length;
  barrier.geometry.width = width;
  barrier.geometry.cg_to_front = 0.5 * length;
  return barrier;
}

// A start state at (x, y) with heading, CG speed and sideslip (angles in rad).
inline StartState start_at(double x, double y, double heading, double speed, double sideslip = 0.0,
                           double yaw_rate = 0.0) {
  StartState start;
  start.x = x;
  start.y = y;
  start.heading = heading;
  start.speed = speed;
  start.sideslip = sideslip;
  start.yaw_rate = yaw_rate;
  return start;
}

// Two bodies (vehicles or fixed objects) on a uniform surface.
inline Scenario two_body(const Vehicle& first, const StartState& first_start, const Vehicle& second,
                         const StartState& second_start, double friction = 0.75) {
  Scenario scenario;
  scenario.name = "collision test";
  scenario.surface.friction = friction;
  scenario.vehicles = {first, second};
  scenario.start = {first_start, second_start};
  scenario.simulation.max_time = 3.0;
  return scenario;
}

// No tire force at all: zero road friction and zero rolling resistance, so during and after a
// collision only the interface forces act (momentum and energy checks).
inline void tires_off(Scenario* scenario) {
  scenario->surface.friction = 0.0;
  scenario->surface.zones.clear();
  for (Vehicle& vehicle : scenario->vehicles) vehicle.tires.rolling_resistance = 0.0;
}

// Every time step of the run (trajectory, collision, separation) set to dt.
inline void set_time_step(Scenario* scenario, double dt) {
  scenario->simulation.dt_trajectory = dt;
  scenario->simulation.dt_collision = dt;
  scenario->simulation.dt_separation = dt;
}

// Records the total linear momentum and the angular momentum about the earth origin of all
// bodies (a trailer with its own mass and inertia) after every step, and the largest change
// from the first record (fixed bodies excluded).
class MomentumObserver : public StepObserver {
 public:
  explicit MomentumObserver(const Scenario& scenario) : scenario_(scenario) {}
  void record(const StepRecord& step) override {
    Vec2 p{0, 0};
    double h = 0;
    for (std::size_t i = 0; i < step.states->size(); ++i) {
      double mass = 0;
      double inertia = 0;
      if (!mass_of(step, i, &mass, &inertia)) continue;
      const VehicleState& s = (*step.states)[i];
      p += mass * s.velocity;
      // H_z = m (X V_Y - Y V_X) + Iz r: about +Z (down), i.e. clockwise positive like r.
      h += mass * (s.position.x() * s.velocity.y() - s.position.y() * s.velocity.x()) +
           inertia * s.yaw_rate;
    }
    if (!started_) {
      p0_ = p;
      h0_ = h;
      started_ = true;
    }
    max_dp_ = std::max(max_dp_, (p - p0_).norm());
    max_dh_ = std::max(max_dh_, std::abs(h - h0_));
  }
  double max_dp() const { return max_dp_; }
  double max_dh() const { return max_dh_; }
  const Vec2& start_linear() const { return p0_; }
  double start_angular() const { return h0_; }

 private:
  // Mass and yaw inertia of body i of the record; false for a fixed object.
  bool mass_of(const StepRecord& step, std::size_t i, double* mass, double* inertia) const {
    if (i < scenario_.vehicles.size()) {
      const Vehicle& car = scenario_.vehicles[i];
      *mass = car.mass;
      *inertia = car.yaw_inertia;
      return !car.fixed;
    }
    for (std::size_t v = 0; v < scenario_.vehicles.size(); ++v) {
      if ((*step.trailer_body)[v] != static_cast<int>(i)) continue;
      *mass = scenario_.vehicles[v].trailer->mass;
      *inertia = scenario_.vehicles[v].trailer->yaw_inertia;
      return true;
    }
    return false;
  }
  const Scenario& scenario_;
  bool started_ = false;
  Vec2 p0_{0, 0};
  double h0_ = 0;
  double max_dp_ = 0;
  double max_dh_ = 0;
};

// A copy of one StepRecord.
struct TraceRecord {
  double time = 0;
  double dt = 0;
  Phase phase = Phase::Trajectory;
  std::vector<VehicleState> states;
  std::vector<std::array<WheelState, kWheelCount>> wheels;
  std::vector<bool> at_rest;
};

// An observer that keeps every record of a run (allocates; not for allocation tests).
class TraceRecorder : public StepObserver {
 public:
  void record(const StepRecord& step) override {
    TraceRecord copy;
    copy.time = step.time;
    copy.dt = step.dt;
    copy.phase = step.phase;
    copy.states = *step.states;
    copy.wheels = *step.wheels;
    copy.at_rest = *step.at_rest;
    records.push_back(std::move(copy));
  }
  std::vector<TraceRecord> records;
};

// A single-period sine lane change of a tractor-semitrailer at 25 m/s: 2 deg peak road-wheel
// angle over 2.5 s, then straight, 6 s in all.
inline Scenario lane_change(double dt) {
  Vehicle truck = tractor_semitrailer();
  TimeTable& steer = truck.controls.steer;
  for (int k = 0; k <= 50; ++k) {
    const double t = 2.5 * k / 50.0;
    steer.times.push_back(t);
    steer.values.push_back(2.0 * kDegToRad * std::sin(2.0 * kPi * t / 2.5));
  }
  Scenario scenario = single_vehicle(truck, 25.0);
  scenario.vehicles[0].tires.rolling_resistance = 0.0;
  scenario.simulation.max_time = 6.0;
  set_time_step(&scenario, dt);
  return scenario;
}

// A mid-size car towing a light 400 kg box trailer on a ball hitch 2.7 m behind its CG (the
// trailer's axle 3.1 m behind the ball, 0.2 m behind its CG, so the ball carries 6 % of its
// weight), in a single-period sine lane change at 25 m/s: 1.5 deg peak road-wheel angle over
// 2.5 s, 6 s in all, no rolling resistance.
inline Scenario car_trailer_lane_change(double dt) {
  Vehicle car = mid_size_car();
  Trailer trailer;
  trailer.mass = 400.0;
  trailer.yaw_inertia = 400.0 * (3.5 * 3.5 + 1.8 * 1.8) / 12.0;  // uniform box
  trailer.length = 3.5;
  trailer.width = 1.8;
  trailer.cg_to_front = 1.9;
  trailer.hitch_x = 2.9;
  trailer.tractor_hitch_x = -2.7;
  trailer.axle_x = -0.2;
  trailer.track = 1.5;
  car.trailer = trailer;
  TimeTable& steer = car.controls.steer;
  for (int k = 0; k <= 50; ++k) {
    const double t = 2.5 * k / 50.0;
    steer.times.push_back(t);
    steer.values.push_back(1.5 * kDegToRad * std::sin(2.0 * kPi * t / 2.5));
  }
  Scenario scenario = single_vehicle(car, 25.0);
  scenario.vehicles[0].tires.rolling_resistance = 0.0;
  scenario.simulation.max_time = 6.0;
  set_time_step(&scenario, dt);
  return scenario;
}

}  // namespace smacfit::testing
