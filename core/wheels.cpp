// The driver inputs and the wheels of the step: the property changes due, the next event a step
// must end on, and the tire forces on each body.
#include <algorithm>
#include <cmath>
#include <cstddef>
#include <limits>

#include "core/planar.h"
#include "core/sim_model.h"
#include "core/step.h"
#include "core/terrain.h"
#include "core/tire.h"
#include "core/tire_set.h"

namespace smacfit {

void apply_due_changes(const SimModel& m, SimData& d, double t) {
  for (int i = 0; i < m.vehicle_count; ++i) {
    const auto& changes = m.scenario.vehicles[i].changes;
    TireSet& tires = d.tires[i];
    while (tires.next_change < changes.size() &&
           changes[tires.next_change].time <= t + kTimeTolerance) {
      apply_change(changes[tires.next_change], &tires);
      ++tires.next_change;
    }
  }
}

double next_change_time(const SimModel& m, const SimData& d, double t) {
  double next = std::numeric_limits<double>::infinity();
  for (int i = 0; i < m.vehicle_count; ++i) {
    const auto& changes = m.scenario.vehicles[i].changes;
    if (d.tires[i].next_change < changes.size()) {
      next = std::min(next, std::max(t, changes[d.tires[i].next_change].time));
    }
  }
  // Impulsive constraint windows open and close on a step boundary.
  for (std::size_t k = 0; k < m.constraints.size(); ++k) {
    const Constraint& c = m.constraints[k];
    const ConstraintState& state = d.constraints[k];
    if (state.done) continue;
    if (state.open) {
      next = std::min(next, std::max(t, state.close_time));
    } else if (c.spec->start) {
      next = std::min(next, std::max(t, *c.spec->start));
    }
  }
  return next;
}

namespace {

void tire_forces(const SimModel& m, SimData& d, std::size_t i, double t, double dt) {
  const Vehicle& vehicle = *m.bodies[i];
  const VehicleState& state = d.states[i];
  const TireSet& tires = d.tires[i];
  const Rotation vehicle_axes(state.heading);
  // CG velocity in vehicle axes (u forward, v right).
  const Vec2 cg_velocity = vehicle_axes.apply_inverse(state.velocity);
  const double u = cg_velocity.x();
  const double v = cg_velocity.y();
  const double r = state.yaw_rate;
  const bool is_vehicle = i < static_cast<std::size_t>(m.vehicle_count);
  double front_steer = vehicle.controls.steer.empty() ? 0.0 : vehicle.controls.steer.at(t);
  if (m.any_steering && is_vehicle && d.steering[i].free) front_steer = d.steering[i].angle;
  // Weight transfer of the pitch mode: dW from the rear axle to the front, shared equally.
  const double half_transfer =
      m.any_weight_transfer && is_vehicle ? 0.5 * d.pitch[i].transfer : 0.0;
  const Rotation front_wheel_axes(front_steer);  // wheel axes -> vehicle axes

  Vec2 body_force{0, 0};
  double moment = 0;
  for (int w = tires.first_wheel; w < kWheelCount; ++w) {
    const Vec2& offset = tires.offset[w];
    // Wheel-centre velocity from the full rigid-body motion (SMAC-87 TRAJ correction):
    // v_wheel = v_cg + omega x rho with omega = r along +z (down): (-r y, r x).
    double wheel_u = u;
    double wheel_v = v;
    if (!m.options.cg_velocity_for_all_wheels) {
      wheel_u -= r * offset.y();
      wheel_v += r * offset.x();
    }
    const double steer = is_front(w) ? front_steer : 0.0;
    const Rotation wheel_axes = is_front(w) ? front_wheel_axes : Rotation();

    WheelState& wheel = d.wheels[i][w];
    wheel.position = state.position + vehicle_axes.apply(offset);
    wheel.steer = steer;
    wheel.load = tires.load[w] + (is_front(w) ? half_transfer : -half_transfer);
    const double tire_speed = std::sqrt(wheel_u * wheel_u + wheel_v * wheel_v);
    wheel.friction = surface_friction(m.scenario.surface, wheel.position) *
                     tires.friction_multiplier[w] *
                     std::max(0.0, 1.0 - m.scenario.surface.speed_decrement * tire_speed);

    TireInput input;
    input.load = wheel.load;
    input.friction = wheel.friction;
    input.cornering_stiffness = tires.cornering_stiffness[w];
    const TimeTable& brake = vehicle.controls.brake[w];
    input.brake_fraction = brake.empty() ? 0.0 : std::clamp(brake.at(t), 0.0, 1.0);
    input.rolling_resistance = tires.rolling_resistance;
    const Vec2 wheel_velocity = wheel_axes.apply_inverse({wheel_u, wheel_v});
    input.longitudinal_velocity = wheel_velocity.x();
    input.lateral_velocity = wheel_velocity.y();
    input.stopping_gain = tires.stopping_mass[w] / dt;
    const TireForce tire = tire_force(input);
    wheel.slip_angle = tire.slip_angle;
    wheel.longitudinal_force = tire.longitudinal;
    wheel.lateral_force = tire.lateral;

    // Wheel-plane force resolved into vehicle axes, and its moment about the CG
    // (M = x Fy - y Fx, clockwise positive).
    const Vec2 wheel_force = wheel_axes.apply({tire.longitudinal, tire.lateral});
    body_force += wheel_force;
    moment += cross(offset, wheel_force);
  }
  d.force[i] += vehicle_axes.apply(body_force);
  d.moment[i] += moment;
}

}  // namespace

void compute_tire_forces(const SimModel& m, SimData& d, double t, double dt) {
  for (std::size_t i = 0; i < d.states.size(); ++i) {
    d.force[i].setZero();
    d.moment[i] = 0.0;
    if (m.bodies[i]->fixed) continue;
    // Wheels of a vehicle at rest are evaluated too when an observer records them, so that the
    // records show its real contact points and friction and zero force, not the stale forces of
    // its last moving step (or, when parked from the start, no wheel data at all). At rest the
    // velocity is exactly zero, so the tires give no force; the totals and wheel forces are
    // cleared to make that explicit. The engine itself reads the wheels of moving bodies only
    // (update_rest, update_steering; a body struck while at rest is woken before this), so
    // without an observer a body at rest costs nothing here.
    if (d.at_rest[i] && d.observer == nullptr) continue;
    tire_forces(m, d, i, t, dt);
    if (d.at_rest[i]) {
      d.force[i].setZero();
      d.moment[i] = 0.0;
      for (WheelState& wheel : d.wheels[i]) {
        wheel.slip_angle = 0.0;
        wheel.longitudinal_force = 0.0;
        wheel.lateral_force = 0.0;
      }
    }
  }
}

}  // namespace smacfit
