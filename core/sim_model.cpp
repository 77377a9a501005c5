// The model and the data of a run (sim_model.h): the SimModel from the Scenario and the
// EngineOptions, its partial refresh for a fit, and a run's fresh SimData.
#include "core/sim_model.h"

#include <algorithm>
#include <cmath>
#include <cstddef>

#include "core/planar.h"
#include "core/step.h"
#include "core/structure.h"
#include "core/tire_set.h"
#include "core/trailer.h"

namespace smacfit {

VehicleState initial_state(const StartState& start) {
  VehicleState state;
  state.position = {start.x, start.y};
  state.heading = start.heading;
  const double course = start.heading + start.sideslip;  // earth direction of the CG velocity
  state.velocity = start.speed * Rotation(course).forward();
  state.yaw_rate = start.yaw_rate;
  return state;
}

double kinetic_energy(const Vehicle& vehicle, const VehicleState& state) {
  if (vehicle.fixed) return 0.0;
  return 0.5 * vehicle.mass * state.velocity.squaredNorm() +
         0.5 * vehicle.yaw_inertia * state.yaw_rate * state.yaw_rate;
}

namespace {

// The runaway limit on the kinetic energy (check_numerics): tires only dissipate energy, so
// kinetic energy above the start value (with a margin for the second-order term of the explicit
// step) means the integration has diverged.
constexpr double kRunawayEnergyFactor = 1.5;
constexpr double kRunawayEnergyMargin = 1000.0;  // J

// Position and velocity of a trailer at t = 0 from its vehicle's start state and the start
// articulation: the hitch points coincide, and the trailer turns at r - articulation rate.
VehicleState trailer_initial_state(const VehicleState& tractor, const Trailer& trailer,
                                   const StartState& start) {
  VehicleState state;
  state.heading = tractor.heading - start.articulation;
  state.yaw_rate = tractor.yaw_rate - start.articulation_rate;
  const Vec2 hitch =
      tractor.position + Rotation(tractor.heading).apply({trailer.tractor_hitch_x, 0.0});
  const Vec2 hitch_velocity = tractor.point_velocity(hitch);
  state.position = hitch - Rotation(state.heading).apply({trailer.hitch_x, 0.0});
  state.velocity = hitch_velocity + state.yaw_rate * perp(state.position - hitch);
  return state;
}

void prepare_trailers(SimModel* m) {
  for (int i = 0; i < m->vehicle_count; ++i) {
    if (m->trailer_body[i] < 0) continue;
    const Trailer& trailer = *m->scenario.vehicles[i].trailer;
    Hitch hitch;
    hitch.tractor = i;
    hitch.trailer = m->trailer_body[i];
    hitch.tractor_point = {trailer.tractor_hitch_x, 0.0};
    hitch.trailer_point = {trailer.hitch_x, 0.0};
    hitch.spec = &trailer;
    hitch.stop_rate = trailer.stop_moment / (trailer.stop_end - trailer.stop_start);
    // The seed's spring coupling for its check: PIN = the heavier body's weight per inch (N/m),
    // CFW = 0.5 sqrt(PIN m) with m that body's mass.
    const double heavier = std::max(m->scenario.vehicles[i].mass, trailer.mass);
    hitch.spring_stiffness = heavier * kGravity / 0.0254;
    hitch.spring_damping = 0.5 * std::sqrt(hitch.spring_stiffness * heavier);
    m->hitches.push_back(hitch);
  }
}

// The bodies' start states (the vehicles' from scenario.start, each trailer's from its vehicle's)
// and the runaway limit on the kinetic energy (check_numerics).
void prepare_start_states(SimModel* m) {
  const Scenario& s = m->scenario;
  const std::size_t n = m->bodies.size();
  m->initial_states.resize(n);
  m->energy_limit = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    const int owner = m->owner[i];
    VehicleState& state = m->initial_states[i];
    state = i < static_cast<std::size_t>(m->vehicle_count)
                ? initial_state(s.start[i])
                : trailer_initial_state(m->initial_states[owner], *s.vehicles[owner].trailer,
                                        s.start[owner]);
    m->energy_limit += kinetic_energy(*m->bodies[i], state);
    if (m->bodies[i]->fixed) {
      state.velocity.setZero();
      state.yaw_rate = 0.0;
    }
  }
  m->energy_limit = kRunawayEnergyFactor * m->energy_limit + kRunawayEnergyMargin;
}

// The collision part of the model, made anew: the inter-vehicle friction, the undeformed
// peripheries (and their warnings, the only ones of the model), the pairs that can collide and
// the broad phase's radii.
void prepare_collisions(SimModel* m) {
  const int n = static_cast<int>(m->bodies.size());
  const SimulationSettings& sim = m->scenario.simulation;
  m->peripheries.clear();
  m->pairs.clear();
  m->pair_index.clear();
  m->bounding_radius.clear();
  m->warnings = Warnings{};
  m->collision_settings.inter_vehicle_friction = sim.inter_vehicle_friction;
  m->collision_settings.friction_full_speed = sim.inter_vehicle_friction_speed;
  m->peripheries.reserve(n);
  for (int i = 0; i < n; ++i) {
    m->peripheries.push_back(prepare_periphery(*m->bodies[i], i, sim.vector_spacing, &m->warnings));
  }
  m->pair_index.assign(static_cast<std::size_t>(n) * n, -1);
  for (int i = 0; i < n; ++i) {
    for (int j = i + 1; j < n; ++j) {
      const Vehicle& vi = *m->bodies[i];
      const Vehicle& vj = *m->bodies[j];
      if (vi.fixed && vj.fixed) continue;
      // No contact between a vehicle and its own trailer (as EDSMAC4; a jackknife is flagged).
      if (m->owner[i] == m->owner[j]) continue;
      m->pair_index[static_cast<std::size_t>(i) * n + j] = static_cast<int>(m->pairs.size());
      const bool i_first = vj.fixed || (!vi.fixed && vi.mass <= vj.mass);
      m->pairs.push_back(i_first ? Pair{i, j} : Pair{j, i});
    }
  }
  for (const Periphery& p : m->peripheries) {
    m->bounding_radius.push_back(std::hypot(std::max(p.cg_to_front, p.cg_to_rear), p.half_width));
  }
  m->spare_vectors = m->peripheries.front().count();
}

}  // namespace

SimModel make_model(const Scenario& scenario, const EngineOptions& options) {
  SimModel m;
  m.scenario = scenario;
  m.options = options;
  const Scenario& s = m.scenario;
  m.vehicle_count = static_cast<int>(s.vehicles.size());
  m.trailer_body.assign(m.vehicle_count, -1);
  int trailers = 0;
  for (const Vehicle& vehicle : s.vehicles) trailers += vehicle.trailer ? 1 : 0;
  m.trailer_bodies.reserve(trailers);
  for (int i = 0; i < m.vehicle_count; ++i) {
    m.bodies.push_back(&s.vehicles[i]);
    m.owner.push_back(i);
  }
  for (int i = 0; i < m.vehicle_count; ++i) {
    if (!s.vehicles[i].trailer) continue;
    m.trailer_bodies.push_back(trailer_body(s.vehicles[i]));
    m.trailer_body[i] = static_cast<int>(m.bodies.size());
    m.bodies.push_back(&m.trailer_bodies.back());
    m.owner.push_back(i);
  }
  const std::size_t n = m.bodies.size();
  m.tires.reserve(n);
  for (int i = 0; i < m.vehicle_count; ++i) {
    const Vehicle& vehicle = s.vehicles[i];
    m.tires.push_back(vehicle.trailer ? prepare_tires(vehicle, hitch_load(*vehicle.trailer),
                                                      vehicle.trailer->tractor_hitch_x)
                                      : prepare_tires(vehicle));
  }
  for (std::size_t b = m.vehicle_count; b < n; ++b) {
    m.tires.push_back(prepare_trailer_tires(*m.bodies[b]));
  }
  for (const Vehicle& vehicle : s.vehicles) {
    m.any_steering = m.any_steering || vehicle.steering.active();
    m.any_weight_transfer = m.any_weight_transfer || vehicle.weight_transfer.enabled;
  }
  prepare_start_states(&m);
  prepare_trailers(&m);
  if (n > 1) prepare_collisions(&m);
  for (const ImpulsiveConstraint& spec : s.constraints) {
    m.constraints.push_back({&spec, spec.vehicle, spec.other});
  }
  return m;
}

void refresh_model(SimModel* m, const ModelRefresh& parts) {
  if (parts.trailer_bodies || parts.collisions) {
    // Described again, in place, so that the bodies keep pointing at them. The trailers' bodies
    // follow the vehicles in the order of the vehicles (make_model).
    for (int i = 0; i < m->vehicle_count; ++i) {
      if (m->trailer_body[i] < 0) continue;
      m->trailer_bodies[m->trailer_body[i] - m->vehicle_count] =
          trailer_body(m->scenario.vehicles[i]);
    }
  }
  if (parts.start_states) prepare_start_states(m);
  if (parts.collisions && m->bodies.size() > 1) prepare_collisions(m);
}

void track_motion(SimData& d) {
  for (std::size_t i = 0; i < d.states.size(); ++i) {
    const Vec2& velocity = d.states[i].velocity;
    if (velocity.norm() > kStillSpeed) d.last_motion[i] = velocity;
  }
}

SimData make_data(const SimModel& m) {
  SimData d;
  const std::size_t n = m.bodies.size();
  d.tires = m.tires;
  d.states = m.initial_states;
  d.previous_states.resize(n);
  d.wheels.resize(n);
  d.force.assign(n, Vec2::Zero());
  d.moment.assign(n, 0.0);
  d.collision_force.assign(n, Vec2::Zero());
  d.collision_moment.assign(n, 0.0);
  d.at_rest.assign(n, false);
  d.last_motion.assign(n, Vec2::Zero());
  track_motion(d);
  d.touched.assign(n, false);
  d.rest_group.assign(n, 0);
  d.outcomes.resize(n);
  for (std::size_t i = 0; i < n; ++i) d.outcomes[i].id = m.bodies[i]->id;
  d.steering.resize(m.vehicle_count);
  d.pitch.resize(m.vehicle_count);
  d.hitches.resize(m.hitches.size());
  for (const Hitch& hitch : m.hitches) {
    TrailerOutcome outcome;
    outcome.vehicle = hitch.tractor;
    d.trailer_outcomes.push_back(outcome);
  }
  d.constraints.resize(m.constraints.size());
  for (const Constraint& c : m.constraints) {
    ConstraintOutcome outcome;
    outcome.name = c.spec->name;
    d.constraint_outcomes.push_back(outcome);
  }
  d.warnings = m.warnings;
  if (n > 1) {
    d.peripheries = m.peripheries;
    d.pairs.resize(m.pairs.size());
    d.spare_workspaces.resize(std::min(m.pairs.size(), n));
    for (CollisionWorkspace& workspace : d.spare_workspaces) {
      workspace.reserve(m.spare_vectors, m.spare_vectors);
    }
    d.boxes.resize(n);
    d.sweep.reserve(static_cast<int>(n));
    d.overlaps.reserve(n * (n - 1) / 2);
    d.near_pairs.reserve(m.pairs.size());
    d.previous_near_pairs.reserve(m.pairs.size());
    d.contacts.reserve(16);
  }
  return d;
}

}  // namespace smacfit
