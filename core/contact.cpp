// The contact of the step: the broad phase, the collision forces of the pairs near enough to
// touch, the contact intervals, and the impulses, separations and collision work they leave.
#include <algorithm>
#include <cmath>
#include <cstddef>
#include <sstream>
#include <string>
#include <utility>

#include "core/broad_phase.h"
#include "core/collision.h"
#include "core/planar.h"
#include "core/sim_model.h"
#include "core/step.h"

namespace smacfit {

namespace {

// Contacts of one pair separated by less than this are one contact (flicker while the
// structures disengage), s.
constexpr double kContactBridge = 0.01;

// The broad phase: this step's near pairs (SimData::near_pairs) from the bodies' boxes. A pair
// needs the narrow checks of a step when its outlines may overlap (collision_forces) or, not
// having touched yet, may come closer than the approach distance of the step choice, closing
// speed x 1.5 dt_trajectory (choose_step). A pair whose bodies' boxes (body_box, over that
// horizon) are apart is neither, as the narrow checks compute them: leaving it out changes no
// result, bit for bit (EngineOptions::broad_phase, and tests/physics/broad_phase_test.cpp).
void find_near_pairs(const SimModel& m, SimData& d) {
  std::swap(d.previous_near_pairs, d.near_pairs);
  d.near_pairs.clear();
  if (!m.options.broad_phase) {
    for (std::size_t k = 0; k < m.pairs.size(); ++k) d.near_pairs.push_back(static_cast<int>(k));
    return;
  }
  const double horizon = 1.5 * m.scenario.simulation.dt_trajectory;
  const std::size_t n = d.states.size();
  for (std::size_t i = 0; i < n; ++i) {
    const VehicleState& s = d.states[i];
    d.boxes[i] = body_box(s.position, s.velocity, s.yaw_rate, m.bounding_radius[i], horizon);
  }
  d.sweep.find_pairs(d.boxes, &d.overlaps);
  for (const auto& [i, j] : d.overlaps) {
    const int k = m.pair_index[static_cast<std::size_t>(i) * n + j];
    if (k >= 0) d.near_pairs.push_back(k);
  }
  std::sort(d.near_pairs.begin(), d.near_pairs.end());
}

// Gives the pair its collision workspace, as reserved for it (a spare one when they fit).
void take_workspace(const SimModel& m, SimData& d, const Pair& pair, PairState* state) {
  const int vectors_a = d.peripheries[pair.a].count();
  const int vectors_b = d.peripheries[pair.b].count();
  // A spare one is as the pair's own would be when just reserved: no state of an earlier run.
  if (!d.spare_workspaces.empty() && vectors_a == m.spare_vectors && vectors_b == m.spare_vectors) {
    state->workspace = std::move(d.spare_workspaces.back());
    d.spare_workspaces.pop_back();
  } else {
    state->workspace.reserve(vectors_a, vectors_b);
  }
  state->has_workspace = true;
}

// What the narrow checks find for a pair that is not in contact at time t: no force, and its
// open contact interval, if any, ends.
void no_contact(SimData& d, PairState* state, double t) {
  state->in_contact = false;
  state->force = PairForce{};
  if (state->interval >= 0 && d.contacts[state->interval].end < 0) {
    d.contacts[state->interval].end = t;  // the outlines have separated
  }
}

}  // namespace

// Collision forces of every pair whose outlines are close enough to touch during this step.
// A problem (Input: the case gives a body no structure to collide with) when vehicles without a
// structure overlap; none otherwise.
std::optional<Problem> collision_forces(const SimModel& m, SimData& d, double t) {
  d.contact_this_step = false;
  for (std::size_t i = 0; i < d.states.size(); ++i) {
    d.collision_force[i].setZero();
    d.collision_moment[i] = 0.0;
  }
  find_near_pairs(m, d);
  // A pair near at the last step and not at this one has moved apart (find_near_pairs): it gets
  // what the narrow checks would give it. The pairs near at neither step are in that state.
  auto near = d.near_pairs.begin();
  for (const int k : d.previous_near_pairs) {
    while (near != d.near_pairs.end() && *near < k) ++near;
    if (near == d.near_pairs.end() || *near != k) no_contact(d, &d.pairs[k], t);
  }
  for (const int k : d.near_pairs) {
    const Pair& pair = m.pairs[k];
    PairState& state = d.pairs[k];
    state.in_contact = false;
    state.force = PairForce{};
    state.gap_valid = false;
    Periphery& a = d.peripheries[pair.a];
    Periphery& b = d.peripheries[pair.b];
    const VehicleState& sa = d.states[pair.a];
    const VehicleState& sb = d.states[pair.b];
    // Two bodies that came to rest pressed together (or a body at rest against a fixed object)
    // are in static contact: the residual pressure between them is balanced by their tires and
    // moves neither, so the contact is over (update_rest).
    const bool static_contact = (d.at_rest[pair.a] || m.bodies[pair.a]->fixed) &&
                                (d.at_rest[pair.b] || m.bodies[pair.b]->fixed);
    if (!static_contact) {
      state.gap = outline_gap(a, sa.position, sa.heading, b, sb.position, sb.heading);
      state.gap_valid = true;
    }
    if (static_contact || state.gap > 0.0) {
      no_contact(d, &state, t);
      continue;
    }
    const Vehicle& va = *m.bodies[pair.a];
    const Vehicle& vb = *m.bodies[pair.b];
    if ((!va.structure && !va.fixed) || (!vb.structure && !vb.fixed)) {
      std::ostringstream out;
      out << "vehicles " << va.id << " and " << vb.id << " touch at t = " << t << " s, but "
          << (!va.structure ? va.id : vb.id)
          << " has no structure (kv or crash3) to compute the collision with";
      return Problem{"", out.str()};
    }
    if (!state.has_workspace) take_workspace(m, d, pair, &state);
    state.force = collide(m.collision_settings, sa, &a, sb, &b, &state.workspace);
    state.in_contact = state.force.contact;
    if (state.in_contact) {
      d.contact_this_step = true;
      state.touched = true;
      d.collision_force[pair.a] += state.force.force_on_a;
      d.collision_moment[pair.a] += state.force.moment_on_a;
      d.collision_force[pair.b] -= state.force.force_on_a;
      d.collision_moment[pair.b] += state.force.moment_on_b;
      // Contact bookkeeping: continue the open interval, bridge a short gap, or start anew.
      const bool bridge =
          state.interval >= 0 && (d.contacts[state.interval].end < 0 ||
                                  t - d.contacts[state.interval].end <= kContactBridge);
      if (bridge) {
        d.contacts[state.interval].end = -1.0;
      } else {
        d.contacts.push_back({pair.a, pair.b, t, -1.0});
        state.interval = static_cast<int>(d.contacts.size()) - 1;
      }
    } else if (state.interval >= 0 && d.contacts[state.interval].end < 0) {
      d.contacts[state.interval].end = t;
    }
  }
  if (d.contact_this_step) {
    for (std::size_t i = 0; i < d.states.size(); ++i) {
      if (m.bodies[i]->fixed || d.collision_force[i].isZero(0.0)) continue;
      d.touched[i] = true;
      if (d.at_rest[i]) wake(m, d, m.owner[i]);  // struck while at rest: it moves again
    }
  }
  return std::nullopt;
}

void record_separation(SimData& d, double t) {
  for (std::size_t i = 0; i < d.states.size(); ++i) {
    if (!d.touched[i]) continue;
    const Vec2& motion = d.last_motion[i];
    d.outcomes[i].last_contact = {true, t, d.states[i], std::atan2(motion.y(), motion.x())};
    if (!d.primary_over) d.outcomes[i].primary_separation = d.outcomes[i].last_contact;
  }
}

// The collision impulse of the step (tire forces excluded), in earth and in vehicle axes.
void record_impulses(const SimModel& m, SimData& d, double dt) {
  if (!d.contact_this_step) return;
  for (std::size_t i = 0; i < d.states.size(); ++i) {
    if (m.bodies[i]->fixed || d.collision_force[i].isZero(0.0)) continue;
    d.outcomes[i].impulse += d.collision_force[i] * dt;
    d.outcomes[i].impulse_body +=
        Rotation(d.states[i].heading).apply_inverse(d.collision_force[i]) * dt;
  }
}

namespace {

// The step's interface impulses of a pair in contact, added to its contact interval (read-only
// outputs; ContactInterval).
void record_interface_impulses(const PairState& state, double dt, ContactInterval* interval) {
  for (int i = 0; i < state.force.point_count; ++i) {
    const ContactPoint& point = state.workspace.points[i];
    interval->normal_impulse += point.normal_force * dt;
    interval->friction_impulse += point.friction_force * dt;
    interval->normal_impulse_sum += point.normal_force.norm() * dt;
    interval->friction_impulse_sum += point.friction_force.norm() * dt;
  }
  interval->angular_impulse_a += state.force.moment_on_a * dt;
  interval->angular_impulse_b += state.force.moment_on_b * dt;
}

}  // namespace

// Splits the work of the interface forces over the step into crush, restitution and friction.
// With the semi-implicit step the kinetic-energy change of a body under a force F at a point
// (held over the step) is exactly F . v_mid dt, where v_mid is the point's velocity from the
// mean of the start and end CG velocity and yaw rate; so this bookkeeping balances the
// kinetic energy lost to round-off.
void account_collision_work(const SimModel& m, SimData& d, double dt) {
  for (const int k : d.near_pairs) {
    const Pair& pair = m.pairs[k];
    const PairState& state = d.pairs[k];
    if (!state.in_contact) continue;
    const VehicleState& a0 = d.previous_states[pair.a];
    const VehicleState& a1 = d.states[pair.a];
    const VehicleState& b0 = d.previous_states[pair.b];
    const VehicleState& b1 = d.states[pair.b];
    const VehicleState mean_a{a0.position, a0.heading, 0.5 * (a0.velocity + a1.velocity),
                              0.5 * (a0.yaw_rate + a1.yaw_rate)};
    const VehicleState mean_b{b0.position, b0.heading, 0.5 * (b0.velocity + b1.velocity),
                              0.5 * (b0.yaw_rate + b1.yaw_rate)};
    for (int i = 0; i < state.force.point_count; ++i) {
      const ContactPoint& point = state.workspace.points[i];
      const Vec2 relative =
          mean_a.point_velocity(point.position) - mean_b.point_velocity(point.position);
      const double normal_work = point.normal_force.dot(relative) * dt;
      if (normal_work < 0.0) {
        d.energy.crush -= normal_work;
      } else {
        d.energy.restitution += normal_work;
      }
      d.energy.friction -= point.friction_force.dot(relative) * dt;
    }
    if (state.interval >= 0) record_interface_impulses(state, dt, &d.contacts[state.interval]);
  }
}

}  // namespace smacfit
