// The joints of the step: the impulsive constraints' windows, the hitch springs, the sequential
// impulses of the hitches and constraints (joints.h), and the articulation of each trailer.
#include <algorithm>
#include <cmath>
#include <cstddef>

#include "core/joints.h"
#include "core/planar.h"
#include "core/sim_model.h"
#include "core/step.h"
#include "core/warning.h"

namespace smacfit {

namespace {

JointBody joint_body(const SimModel& m, SimData& d, int body) {
  JointBody joint;
  if (body < 0) return joint;  // ground
  joint.state = &d.states[body];
  const Vehicle& vehicle = *m.bodies[body];
  if (!vehicle.fixed && !d.at_rest[body]) {
    joint.inverse_mass = 1.0 / vehicle.mass;
    joint.inverse_inertia = 1.0 / vehicle.yaw_inertia;
  }
  return joint;
}

// Adds a constraint's step impulse to the body's collision impulse; `acted`: the constraint
// delivered a linear or angular impulse this step (which counts as contact).
void record_joint_impulse(const SimModel& m, SimData& d, int body, const Vec2& impulse,
                          bool acted) {
  if (!acted) return;
  d.outcomes[body].impulse += impulse;
  d.outcomes[body].impulse_body += Rotation(d.previous_states[body].heading).apply_inverse(impulse);
  d.touched[body] = true;
  if (m.any_weight_transfer && body < m.vehicle_count) d.pitch[body].joint_impulse += impulse;
}

}  // namespace

// Opens an impulsive constraint's window at its start time (or at the first contact of its
// two vehicles, or of its vehicle for a point fixed in space), recording the material points
// that coincide at that instant, and closes it at the end of the window.
void update_constraint_windows(const SimModel& m, SimData& d, double t) {
  d.any_constraint_open = false;
  for (std::size_t k = 0; k < m.constraints.size(); ++k) {
    const Constraint& c = m.constraints[k];
    ConstraintState& state = d.constraints[k];
    ConstraintOutcome& outcome = d.constraint_outcomes[k];
    if (state.done) continue;
    if (state.open && t >= state.close_time - kTimeTolerance) {
      state.open = false;
      state.done = true;
      outcome.closed_at = t;
      continue;
    }
    if (!state.open) {
      bool due = false;
      if (c.spec->start) {
        due = t >= *c.spec->start - kTimeTolerance;
      } else {
        for (const int near : d.near_pairs) {
          const Pair& pair = m.pairs[near];
          const bool has_a = pair.a == c.a || pair.b == c.a;
          const bool has_b = c.b < 0 || pair.a == c.b || pair.b == c.b;
          due = due || (d.pairs[near].in_contact && has_a && has_b);
        }
      }
      if (!due) continue;
      state.open = true;
      state.close_time = t + c.spec->duration;
      state.linear_active = c.spec->max_impulse > 0;
      state.angular_active = c.spec->max_angular_impulse > 0;
      const JointBody a = joint_body(m, d, c.a);
      const Vec2 earth = body_point(a, c.spec->point);
      state.point_a = c.spec->point;
      if (c.b >= 0) {
        const VehicleState& sb = d.states[c.b];
        state.point_b = Rotation(sb.heading).apply_inverse(earth - sb.position);
        state.heading_offset = d.states[c.a].heading - sb.heading;
        wake(m, d, m.owner[c.b]);
      } else {
        state.point_b = earth;
        state.heading_offset = d.states[c.a].heading;
      }
      wake(m, d, m.owner[c.a]);
      outcome.opened = true;
      outcome.opened_at = t;
    }
    d.any_constraint_open = true;
  }
}

// The seed's spring coupling of the hitch (EngineOptions::Hitch::Spring): F = -k d - c d' on
// the tractor at the midpoint of the two hitch points, the negative on the trailer.
void hitch_springs(const SimModel& m, SimData& d) {
  for (const Hitch& hitch : m.hitches) {
    const JointBody a = joint_body(m, d, hitch.tractor);
    const JointBody b = joint_body(m, d, hitch.trailer);
    const Vec2 pa = body_point(a, hitch.tractor_point);
    const Vec2 pb = body_point(b, hitch.trailer_point);
    const Vec2 mid = 0.5 * (pa + pb);
    const Vec2 gap_rate = point_velocity(a, pa) - point_velocity(b, pb);
    const Vec2 force = -hitch.spring_stiffness * (pa - pb) - hitch.spring_damping * gap_rate;
    d.force[hitch.tractor] += force;
    d.moment[hitch.tractor] += cross(mid - d.states[hitch.tractor].position, force);
    d.force[hitch.trailer] -= force;
    d.moment[hitch.trailer] -= cross(mid - d.states[hitch.trailer].position, force);
  }
}

namespace {

constexpr double kHitchDriftCorrection = 0.5;  // of the hitch gap closed per step
constexpr int kJointIterations = 12;

// How many joint rows act this step: each hitch's point constraint (Hitch::Constraint), its
// articulation friction and an engaged articulation stop; each open constraint's linear and
// angular rows. One row is solved exactly in one pass; several are iterated.
int count_active_joints(const SimModel& m, const SimData& d) {
  int active = 0;
  for (const Hitch& hitch : m.hitches) {
    active += m.options.hitch == EngineOptions::Hitch::Constraint ? 1 : 0;
    active += hitch.spec->articulation_friction > 0 ? 1 : 0;
    const double gamma = d.states[hitch.tractor].heading - d.states[hitch.trailer].heading;
    active += std::abs(gamma) > hitch.spec->stop_start ? 1 : 0;
  }
  for (const ConstraintState& state : d.constraints) {
    if (!state.open) continue;
    active += (state.linear_active ? 1 : 0) + (state.angular_active ? 1 : 0);
  }
  return active;
}

// Per-step hitch data at the start-of-step positions (the positions do not move here): the
// point, the drift bias, the inverse point mass matrix and the articulation stop's spring.
void prepare_hitches(const SimModel& m, SimData& d, double dt) {
  for (std::size_t k = 0; k < m.hitches.size(); ++k) {
    const Hitch& hitch = m.hitches[k];
    HitchState& state = d.hitches[k];
    const JointBody a = joint_body(m, d, hitch.tractor);
    const JointBody b = joint_body(m, d, hitch.trailer);
    const Vec2 pa = body_point(a, hitch.tractor_point);
    const Vec2 pb = body_point(b, hitch.trailer_point);
    state.step_point = 0.5 * (pa + pb);
    state.step_bias = (kHitchDriftCorrection / dt) * (pa - pb);
    const bool movable = a.movable() || b.movable();  // both at rest: nothing to solve
    state.step_mass_inverse =
        movable ? Eigen::Matrix2d(point_mass_matrix(a, b, state.step_point).inverse())
                : Eigen::Matrix2d::Zero();
    state.step_friction = 0.0;
    state.step_impulse.setZero();
    // Articulation stops (m-smac cards 22/23): beyond stop_start a moment rising linearly to
    // stop_moment at stop_end, and at the same rate beyond, pushes the articulation back. Solved
    // as an implicit one-sided torsional spring, stable for any trailer inertia.
    const double gamma = d.states[hitch.tractor].heading - d.states[hitch.trailer].heading;
    const double excess = std::abs(gamma) - hitch.spec->stop_start;
    state.step_stop = 0.0;
    state.step_stop_excess = excess > 0.0 ? std::copysign(excess, gamma) : 0.0;
    const Softness stop = spring_damper_softness(hitch.stop_rate, 0.0, dt);
    state.step_stop_gamma = stop.gamma;
    state.step_stop_bias_rate = stop.bias_rate;
  }
}

// Per-step data of the open constraints at the start-of-step positions: the soft point and
// angular rows (spring-damper softness), and the relative velocities at the start of the step.
void prepare_constraints(const SimModel& m, SimData& d, double dt) {
  for (std::size_t k = 0; k < m.constraints.size(); ++k) {
    const Constraint& c = m.constraints[k];
    ConstraintState& state = d.constraints[k];
    if (!state.open) continue;
    const JointBody a = joint_body(m, d, c.a);
    const JointBody b = joint_body(m, d, c.b);
    const Vec2 pa = body_point(a, state.point_a);
    const Vec2 pb = c.b >= 0 ? body_point(b, state.point_b) : state.point_b;
    state.step_point = 0.5 * (pa + pb);
    state.step_gap = pa - pb;
    const Softness linear = spring_damper_softness(c.spec->stiffness, c.spec->damping, dt);
    state.step_gamma = linear.gamma;
    state.step_bias = linear.bias_rate * state.step_gap;
    state.step_mass_inverse =
        (point_mass_matrix(a, b, state.step_point) + linear.gamma * Eigen::Matrix2d::Identity())
            .inverse();
    const Softness angular =
        spring_damper_softness(c.spec->angular_stiffness, c.spec->angular_damping, dt);
    const double heading_b = c.b >= 0 ? d.states[c.b].heading : 0.0;
    state.step_angular_gamma = angular.gamma;
    state.step_angular_bias =
        angular.bias_rate * (d.states[c.a].heading - heading_b - state.heading_offset);
    state.step_angular_mass = a.inverse_inertia + b.inverse_inertia + angular.gamma;
    state.step_impulse.setZero();
    state.step_angular = 0.0;
    // Relative velocities at the start of the step (before the forces too): the work booked as
    // P . (c_start + c_end) / 2 then closes the energy balance exactly together with the
    // collision work, which is booked with the start and end velocities as well
    // (account_collision_work).
    const auto start_velocity = [&](int body, const Vec2& p) -> Vec2 {
      if (body < 0) return Vec2::Zero();
      return d.previous_states[body].point_velocity(p);
    };
    state.step_rate_before =
        start_velocity(c.a, state.step_point) - start_velocity(c.b, state.step_point);
    state.step_angular_rate_before =
        d.previous_states[c.a].yaw_rate - (c.b >= 0 ? d.previous_states[c.b].yaw_rate : 0.0);
  }
}

// Coulomb articulation friction: the angular impulse that stops the relative rotation, its
// accumulated total within +-N F dt.
void articulation_friction_impulse(const JointBody& a, const JointBody& b, double friction,
                                   double dt, HitchState& state) {
  const double relative_rate = a.state->yaw_rate - b.state->yaw_rate;
  const double impulse = -relative_rate / (a.inverse_inertia + b.inverse_inertia);
  const double limit = friction * dt;
  const double total = std::clamp(state.step_friction + impulse, -limit, limit);
  apply_angular_impulse(a, b, total - state.step_friction);
  state.step_friction = total;
}

// The articulation stop's impulse, a soft one-sided angular row.
void articulation_stop_impulse(const JointBody& a, const JointBody& b, HitchState& state) {
  const double relative_rate = a.state->yaw_rate - b.state->yaw_rate;
  const double impulse = -(relative_rate + state.step_stop_bias_rate * state.step_stop_excess +
                           state.step_stop_gamma * state.step_stop) /
                         (a.inverse_inertia + b.inverse_inertia + state.step_stop_gamma);
  // A stop only pushes back: its accumulated impulse opposes the excess.
  double total = state.step_stop + impulse;
  total = state.step_stop_excess > 0.0 ? std::min(total, 0.0) : std::max(total, 0.0);
  apply_angular_impulse(a, b, total - state.step_stop);
  state.step_stop = total;
}

// One pass over the hitches: friction, stop and (Hitch::Constraint) the exact point
// constraint, whose bias closes a fraction of the gap per step.
void hitch_impulse_pass(const SimModel& m, SimData& d, double dt) {
  for (std::size_t k = 0; k < m.hitches.size(); ++k) {
    const Hitch& hitch = m.hitches[k];
    HitchState& state = d.hitches[k];
    const JointBody a = joint_body(m, d, hitch.tractor);
    const JointBody b = joint_body(m, d, hitch.trailer);
    const double friction = hitch.spec->articulation_friction;
    if (friction > 0 && (a.movable() || b.movable())) {
      articulation_friction_impulse(a, b, friction, dt, state);
    }
    if (state.step_stop_excess != 0.0 && (a.movable() || b.movable())) {
      articulation_stop_impulse(a, b, state);
    }
    if (m.options.hitch != EngineOptions::Hitch::Constraint || !(a.movable() || b.movable())) {
      continue;
    }
    const Vec2 pa = body_point(a, hitch.tractor_point);
    const Vec2 pb = body_point(b, hitch.trailer_point);
    const Vec2 gap_rate = point_velocity(a, pa) - point_velocity(b, pb);
    const Vec2 impulse = -state.step_mass_inverse * (gap_rate + state.step_bias);
    apply_point_impulse(a, b, state.step_point, impulse);
    state.step_impulse += impulse;
  }
}

// One pass over the open constraints: the soft point row and the soft angular row.
void constraint_impulse_pass(const SimModel& m, SimData& d) {
  for (std::size_t k = 0; k < m.constraints.size(); ++k) {
    const Constraint& c = m.constraints[k];
    ConstraintState& state = d.constraints[k];
    if (!state.open) continue;
    const JointBody a = joint_body(m, d, c.a);
    const JointBody b = joint_body(m, d, c.b);
    if (state.linear_active) {
      const Vec2 pa = body_point(a, state.point_a);
      const Vec2 pb = c.b >= 0 ? body_point(b, state.point_b) : state.point_b;
      const Vec2 gap_rate = point_velocity(a, pa) - point_velocity(b, pb);
      const Vec2 impulse = -state.step_mass_inverse *
                           (gap_rate + state.step_bias + state.step_gamma * state.step_impulse);
      apply_point_impulse(a, b, state.step_point, impulse);
      state.step_impulse += impulse;
    }
    if (state.angular_active) {
      const double rate = a.state->yaw_rate - (c.b >= 0 ? b.state->yaw_rate : 0.0);
      const double impulse =
          -(rate + state.step_angular_bias + state.step_angular_gamma * state.step_angular) /
          state.step_angular_mass;
      apply_angular_impulse(a, b, impulse);
      state.step_angular += impulse;
    }
  }
}

// Capacities: a constraint that would exceed its maximum impulse delivers what is left of it
// (the excess of the step impulse is taken back, exactly, since velocities are linear in the
// impulses) and then releases.
void limit_constraint_impulse(const JointBody& a, const JointBody& b, const Constraint& c,
                              ConstraintState& state, ConstraintOutcome& outcome) {
  if (state.linear_active) {
    const double magnitude = state.step_impulse.norm();
    const double left = c.spec->max_impulse - outcome.linear_impulse;
    if (magnitude >= left) {
      const Vec2 excess = state.step_impulse * (1.0 - left / magnitude);
      apply_point_impulse(a, b, state.step_point, -excess);
      state.step_impulse -= excess;
      state.linear_active = false;
      outcome.released = true;
    }
    outcome.linear_impulse += state.step_impulse.norm();
  }
  if (state.angular_active) {
    const double magnitude = std::abs(state.step_angular);
    const double left = c.spec->max_angular_impulse - outcome.angular_impulse;
    if (magnitude >= left) {
      const double excess = state.step_angular * (1.0 - left / magnitude);
      apply_angular_impulse(a, b, -excess);
      state.step_angular -= excess;
      state.angular_active = false;
      outcome.released = true;
    }
    outcome.angular_impulse += std::abs(state.step_angular);
  }
}

// After the passes: each open constraint's capacity, the work of its step impulses, its share
// of the collision impulse, and its release once both rows have given out.
void settle_constraints(const SimModel& m, SimData& d, double dt) {
  for (std::size_t k = 0; k < m.constraints.size(); ++k) {
    const Constraint& c = m.constraints[k];
    ConstraintState& state = d.constraints[k];
    if (!state.open) continue;
    ConstraintOutcome& outcome = d.constraint_outcomes[k];
    const JointBody a = joint_body(m, d, c.a);
    const JointBody b = joint_body(m, d, c.b);
    limit_constraint_impulse(a, b, c, state, outcome);
    // Work of the step's impulses, from the relative velocities at the start and at the end.
    const Vec2 rate_after =
        point_velocity(a, state.step_point) - point_velocity(b, state.step_point);
    const double angular_rate_after = a.state->yaw_rate - (c.b >= 0 ? b.state->yaw_rate : 0.0);
    const double work =
        state.step_impulse.dot(0.5 * (state.step_rate_before + rate_after)) +
        state.step_angular * 0.5 * (state.step_angular_rate_before + angular_rate_after);
    outcome.work += work;
    d.energy.constraint -= work;
    // The constraint's impulse is part of the collision between the two vehicles: it counts in
    // their delta-V and PDOF.
    const bool acted = !state.step_impulse.isZero(0.0) || state.step_angular != 0.0;
    record_joint_impulse(m, d, c.a, state.step_impulse, acted);
    if (c.b >= 0) record_joint_impulse(m, d, c.b, -state.step_impulse, acted);
    if (!state.linear_active && !state.angular_active) {
      state.open = false;
      state.done = true;
      outcome.closed_at = d.previous_time + dt;
    }
  }
}

}  // namespace

// The joints of the step as sequential impulses (joints.h): each hitch an exact point
// constraint (its drift corrected by a fraction kHitchDriftCorrection of the gap per step) and a
// Coulomb articulation friction; each open impulsive constraint a soft point and/or angular
// constraint. One pass is exact for a single joint; several joints are iterated.
void solve_joints(const SimModel& m, SimData& d, double dt) {
  const int active = count_active_joints(m, d);
  if (active == 0) return;
  const int iterations = active > 1 ? kJointIterations : 1;
  prepare_hitches(m, d, dt);
  prepare_constraints(m, d, dt);
  for (int iteration = 0; iteration < iterations; ++iteration) {
    hitch_impulse_pass(m, d, dt);
    constraint_impulse_pass(m, d);
  }
  settle_constraints(m, d, dt);
}

void track_articulation(const SimModel& m, SimData& d, double t) {
  for (std::size_t k = 0; k < m.hitches.size(); ++k) {
    const Hitch& hitch = m.hitches[k];
    TrailerOutcome& outcome = d.trailer_outcomes[k];
    const double gamma = d.states[hitch.tractor].heading - d.states[hitch.trailer].heading;
    outcome.max_articulation = std::max(outcome.max_articulation, std::abs(gamma));
    const JointBody a = joint_body(m, d, hitch.tractor);
    const JointBody b = joint_body(m, d, hitch.trailer);
    const double gap =
        (body_point(a, hitch.tractor_point) - body_point(b, hitch.trailer_point)).norm();
    outcome.max_hitch_gap = std::max(outcome.max_hitch_gap, gap);
    if (!outcome.jackknifed && std::abs(gamma) > hitch.spec->jackknife_angle) {
      outcome.jackknifed = true;
      outcome.jackknife_time = t;
      Warning jackknife;
      jackknife.kind = WarningKind::Jackknife;
      jackknife.body = hitch.tractor;
      jackknife.time = t;
      jackknife.articulation = gamma;
      jackknife.articulation_limit = hitch.spec->jackknife_angle;
      d.warnings.add(jackknife);
    }
  }
}

}  // namespace smacfit
