// The steering and pitch modes of the step (extensions.md): when the steer becomes free, the free
// steer, and the pitch mode's weight transfer.
#include <algorithm>
#include <cmath>

#include "core/planar.h"
#include "core/sim_model.h"
#include "core/step.h"
#include "core/tire_set.h"

namespace smacfit {

// The steer degree of freedom becomes free as its mode says (design note C2), at the angle the
// steer table gives at that moment and with zero rate.
void update_steering_modes(const SimModel& m, SimData& d, double t) {
  for (int i = 0; i < m.vehicle_count; ++i) {
    const Vehicle& vehicle = m.scenario.vehicles[i];
    SteeringState& steering = d.steering[i];
    if (!vehicle.steering.active() || steering.free) continue;
    const TimeTable& table = vehicle.controls.steer;
    bool release = false;
    switch (vehicle.steering.mode) {
      case SteeringSystem::Mode::Off:
        break;
      case SteeringSystem::Mode::Free:
        release = true;
        break;
      case SteeringSystem::Mode::AfterTable:
        release = table.empty() || t >= table.times.back() - kTimeTolerance;
        break;
      case SteeringSystem::Mode::FromContact:
        release = d.touched[i];
        break;
    }
    if (!release) continue;
    steering.free = true;
    steering.angle = table.empty() ? 0.0 : table.at(t);
    steering.rate = 0.0;
    steering.free_from = t;
  }
}

// The free steering (design note C2): I_s delta'' = -t_p (F_s,LF + F_s,RF) with Coulomb
// friction solved implicitly (the wheels stay put while the aligning torque is below the
// friction torque) and inelastic stops at +-max_angle.
void update_steering(const SimModel& m, SimData& d, double dt) {
  for (int i = 0; i < m.vehicle_count; ++i) {
    SteeringState& steering = d.steering[i];
    if (!steering.free || d.at_rest[i]) continue;
    const SteeringSystem& system = m.scenario.vehicles[i].steering;
    // The pneumatic trail lies behind the contact centre in the direction the wheel rolls, so
    // a wheel rolling backwards has it ahead: the torque of its side force changes sign.
    // The wheel's rolling velocity from the state its tire forces were computed with (the start
    // of the step): u_w = (u - r y_w) cos(delta) + (v + r x_w) sin(delta).
    const VehicleState& state = d.previous_states[i];
    const double u = state.forward_velocity();
    const double v = state.lateral_velocity();
    double aligning = 0.0;
    for (const int w : {static_cast<int>(Wheel::LF), static_cast<int>(Wheel::RF)}) {
      const Vec2& offset = d.tires[i].offset[w];
      const double steer = d.wheels[i][w].steer;
      const Vec2 wheel_velocity{u - state.yaw_rate * offset.y(),
                                v + state.yaw_rate * offset.x()};  // vehicle axes
      const double rolling_velocity = Rotation(steer).apply_inverse(wheel_velocity).x();
      const double rolling = rolling_velocity < 0.0 ? -1.0 : 1.0;
      aligning -= system.pneumatic_trail * rolling * d.wheels[i][w].lateral_force;
    }
    const double free_rate = steering.rate + aligning * dt / system.inertia;
    const double friction_change = system.friction_torque * dt / system.inertia;
    steering.rate = std::abs(free_rate) <= friction_change
                        ? 0.0
                        : free_rate - std::copysign(friction_change, free_rate);
    steering.angle += steering.rate * dt;
    if (std::abs(steering.angle) > system.max_angle) {
      steering.angle = std::copysign(system.max_angle, steering.angle);
      steering.rate = 0.0;
    }
  }
}

// The pitch mode of WeightTransfer, semi-implicit like the body, driven by the longitudinal
// collision force of the step (impulsive constraints included); the load it moves is used from
// the next step on.
void update_pitch(const SimModel& m, SimData& d, double dt) {
  for (int i = 0; i < m.vehicle_count; ++i) {
    const Vehicle& vehicle = m.scenario.vehicles[i];
    if (!vehicle.weight_transfer.enabled) continue;
    const WeightTransfer& model = vehicle.weight_transfer;
    PitchState& pitch = d.pitch[i];
    const double heading = d.previous_states[i].heading;
    // The collision force and an impulsive constraint's impulse of the step, as a force.
    const Vec2 force = d.collision_force[i] + pitch.joint_impulse / dt;
    pitch.joint_impulse.setZero();
    const double longitudinal = Rotation(heading).apply_inverse(force).x();
    const double omega = 2.0 * kPi * model.frequency;
    const double drive = -longitudinal * model.arm;
    pitch.q_rate +=
        (drive - 2.0 * model.damping_ratio * omega * pitch.q_rate - omega * omega * pitch.q) * dt;
    pitch.q += pitch.q_rate * dt;
    const TireSet& tires = d.tires[i];
    const double front = tires.load[0] + tires.load[1];
    const double rear = tires.load[2] + tires.load[3];
    const double transfer =
        (omega * omega * pitch.q + 2.0 * model.damping_ratio * omega * pitch.q_rate) /
        vehicle.geometry.wheelbase;
    pitch.transfer = std::clamp(transfer, -front, rear);  // no axle below zero load
  }
}

}  // namespace smacfit
