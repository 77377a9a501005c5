// Coming to rest and waking again: the rest groups of the step, the rest criterion, and the
// bodies held still.
#include <algorithm>
#include <cmath>
#include <cstddef>

#include "core/sim_model.h"
#include "core/step.h"
#include "core/tire_set.h"

namespace smacfit {

bool all_at_rest(const SimData& d) {
  return std::all_of(d.at_rest.begin(), d.at_rest.end(), [](bool rest) { return rest; });
}

void wake(const SimModel& m, SimData& d, int vehicle) {
  for (std::size_t i = 0; i < d.states.size(); ++i) {
    if (m.owner[i] != vehicle || !d.at_rest[i]) continue;
    d.at_rest[i] = false;
  }
}

namespace {

// An open impulsive constraint keeps its vehicles awake.
bool constraint_holds(const SimModel& m, const SimData& d, int body) {
  for (std::size_t k = 0; k < m.constraints.size(); ++k) {
    const Constraint& c = m.constraints[k];
    if (d.constraints[k].open &&
        (m.owner[c.a] == m.owner[body] || (c.b >= 0 && m.owner[c.b] == m.owner[body]))) {
      return true;
    }
  }
  return false;
}

// The rest criterion of one body's CG speed and yaw rate (simulation.rest).
bool below_rest_thresholds(const SimModel& m, const VehicleState& state) {
  const SimulationSettings& sim = m.scenario.simulation;
  return state.speed() < sim.rest_speed && std::abs(state.yaw_rate) < sim.rest_yaw_rate;
}

// Holds a body still from time t on.
void bring_to_rest(SimData& d, std::size_t body, double t) {
  d.at_rest[body] = true;
  d.states[body].velocity.setZero();
  d.states[body].yaw_rate = 0.0;
  d.outcomes[body].rest_time = t;
}

}  // namespace

// Rest is decided per group of bodies that move together: a vehicle with its trailer, joined
// with every body it is in contact with this step. A group comes to rest when each of its
// bodies meets the rest criterion (fixed objects always do) and no open impulsive constraint
// holds one of them; a body under a contact force must also be in equilibrium (its tires can
// hold the contact force and moment). So a body pushed by a moving body keeps moving, and two slow
// bodies left pressed against each other (or a car against a wall) come to rest together instead of
// being held awake by the static contact force.
void update_rest(const SimModel& m, SimData& d, double t) {
  const std::size_t n = d.states.size();
  if (!d.contact_this_step && m.hitches.empty() && m.constraints.empty()) {
    // The plain model without contact: every body is its own group.
    for (std::size_t i = 0; i < n; ++i) {
      if (!d.at_rest[i] && (m.bodies[i]->fixed || below_rest_thresholds(m, d.states[i]))) {
        bring_to_rest(d, i, t);
      }
    }
    return;
  }
  for (std::size_t i = 0; i < n; ++i) d.rest_group[i] = m.owner[i];
  bool merged = d.contact_this_step;  // without contact the groups are the vehicles
  while (merged) {
    merged = false;
    for (const int k : d.near_pairs) {
      const Pair& pair = m.pairs[k];
      if (!d.pairs[k].in_contact) continue;
      const int low = std::min(d.rest_group[pair.a], d.rest_group[pair.b]);
      const int high = std::max(d.rest_group[pair.a], d.rest_group[pair.b]);
      if (low == high) continue;
      for (std::size_t i = 0; i < n; ++i) {
        if (d.rest_group[i] == high) d.rest_group[i] = low;
      }
      merged = true;
    }
  }
  for (std::size_t g = 0; g < n; ++g) {
    bool rest = true;
    bool any_moving = false;
    for (std::size_t i = 0; i < n; ++i) {
      if (d.rest_group[i] != static_cast<int>(g) || d.at_rest[i]) continue;
      any_moving = true;
      bool slow = below_rest_thresholds(m, d.states[i]);
      if (slow && !d.collision_force[i].isZero(0.0)) {
        // Pushed: at rest only when its tires can hold the contact force and moment without
        // sliding (a static equilibrium); a body passing through zero velocity at the height of
        // a collision, under more force than its tires can take, is not at rest.
        double grip = 0.0;         // N, friction force the tires can develop
        double grip_moment = 0.0;  // N m, friction moment about the CG
        for (int w = d.tires[i].first_wheel; w < kWheelCount; ++w) {
          const double available = d.wheels[i][w].friction * d.wheels[i][w].load;
          grip += available;
          grip_moment += available * d.tires[i].offset[w].norm();
        }
        slow =
            d.collision_force[i].norm() <= grip && std::abs(d.collision_moment[i]) <= grip_moment;
      }
      rest = rest && (m.bodies[i]->fixed || slow);
    }
    if (!any_moving || !rest) continue;
    bool held = false;
    for (std::size_t i = 0; i < n && !m.constraints.empty(); ++i) {
      held = held || (d.rest_group[i] == static_cast<int>(g) &&
                      constraint_holds(m, d, static_cast<int>(i)));
    }
    if (held) continue;
    for (std::size_t i = 0; i < n; ++i) {
      if (d.rest_group[i] == static_cast<int>(g) && !d.at_rest[i]) bring_to_rest(d, i, t);
    }
  }
}

}  // namespace smacfit
