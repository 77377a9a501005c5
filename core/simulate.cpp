#include "core/simulate.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>

#include "core/broad_phase.h"
#include "core/crash3.h"
#include "core/crush_summary.h"
#include "core/joints.h"
#include "core/planar.h"
#include "core/sim_model.h"
#include "core/structure.h"
#include "core/terrain.h"
#include "core/tire.h"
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

namespace {

// Limits beyond which a run is declared a runaway: no passenger-car motion in a collision
// reconstruction comes near them, so reaching one means the integration has diverged.
constexpr double kRunawaySpeed = 200.0;    // m/s
constexpr double kRunawayYawRate = 100.0;  // rad/s (about 16 turns per second)
// Tires only dissipate energy, so kinetic energy above the start value (with a margin for the
// second-order term of the explicit step) also means divergence.
constexpr double kRunawayEnergyFactor = 1.5;
constexpr double kRunawayEnergyMargin = 1000.0;  // J
// Times closer than this are the same instant (event alignment, s).
constexpr double kTimeTolerance = 1e-9;
// Contacts of one pair separated by less than this are one contact (flicker while the
// structures disengage), s.
constexpr double kContactBridge = 0.01;

double kinetic_energy(const Vehicle& vehicle, const VehicleState& state) {
  if (vehicle.fixed) return 0.0;
  return 0.5 * vehicle.mass * state.velocity.squaredNorm() +
         0.5 * vehicle.yaw_inertia * state.yaw_rate * state.yaw_rate;
}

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

// The collision part of the model: the inter-vehicle friction, the undeformed peripheries (and
// their notes), the pairs that can collide and the broad phase's radii.
void prepare_collisions(SimModel* m) {
  const int n = static_cast<int>(m->bodies.size());
  const SimulationSettings& sim = m->scenario.simulation;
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
  if (parts.collisions && m->bodies.size() > 1) {
    m->peripheries.clear();
    m->pairs.clear();
    m->pair_index.clear();
    m->bounding_radius.clear();
    m->warnings = Warnings{};
    prepare_collisions(m);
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

namespace {

// The step and its parts: functions of the constant model and the changing data.
JointBody joint_body(const SimModel& m, SimData& d, int body);
void apply_due_changes(const SimModel& m, SimData& d, double t);
double next_change_time(const SimModel& m, const SimData& d, double t);
void compute_tire_forces(const SimModel& m, SimData& d, double t, double dt);
void tire_forces(const SimModel& m, SimData& d, std::size_t i, double t, double dt);
void record_impulses(const SimModel& m, SimData& d, double dt);
bool collision_forces(const SimModel& m, SimData& d, double t, std::string* failure);
void account_collision_work(const SimModel& m, SimData& d, double dt);
void update_steering_modes(const SimModel& m, SimData& d, double t);
void update_constraint_windows(const SimModel& m, SimData& d, double t);
void hitch_springs(const SimModel& m, SimData& d);
void integrate(const SimModel& m, SimData& d, double dt);
void solve_joints(const SimModel& m, SimData& d, double dt);
// Adds a constraint's step impulse to the body's collision impulse; `acted`: the constraint
// delivered a linear or angular impulse this step (which counts as contact).
void record_joint_impulse(const SimModel& m, SimData& d, int body, const Vec2& impulse, bool acted);
void update_steering(const SimModel& m, SimData& d, double dt);
void update_pitch(const SimModel& m, SimData& d, double dt);
void track_articulation(const SimModel& m, SimData& d, double t);
bool check_numerics(const SimModel& m, const SimData& d, double t, std::string* message);
void update_rest(const SimModel& m, SimData& d, double t);
// The rest criterion of one body's CG speed and yaw rate (simulation.rest).
bool below_rest_thresholds(const SimModel& m, const VehicleState& state);
// Holds a body still from time t on.
void bring_to_rest(SimData& d, std::size_t body, double t);
void wake(const SimModel& m, SimData& d, int vehicle);
// The separation state of every body that has touched another, at the end of a contact at t:
// the last contact's, and the primary separation's while the primary collision lasts.
void record_separation(SimData& d, double t);
double choose_step(const SimModel& m, const SimData& d, double t);
// The broad phase: this step's near pairs (SimData::near_pairs) from the bodies' boxes.
void find_near_pairs(const SimModel& m, SimData& d);
// What the narrow checks find for a pair that is not in contact at time t: no force, and its
// open contact interval, if any, ends.
void no_contact(SimData& d, PairState* state, double t);
// Gives the pair its collision workspace, as reserved for it (a spare one when they fit).
void take_workspace(const SimModel& m, SimData& d, const Pair& pair, PairState* state);
void notify(const SimModel& m, const SimData& d, double t, double dt);
SimulationResult run(const SimModel& m, SimData& d);
void finish(const SimModel& m, SimData& d, SimulationResult* result);
bool constraint_holds(const SimModel& m, const SimData& d, int body);

bool all_at_rest(const SimData& d) {
  return std::all_of(d.at_rest.begin(), d.at_rest.end(), [](bool rest) { return rest; });
}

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

// The broad phase. A pair needs the narrow checks of a step when its outlines may overlap
// (collision_forces) or, not having touched yet, may come closer than the approach distance of
// the step choice, closing speed x 1.5 dt_trajectory (choose_step). A pair whose bodies' boxes
// (body_box, over that horizon) are apart is neither, as the narrow checks compute them: leaving
// it out changes no result, bit for bit (EngineOptions::broad_phase, and
// tests/physics/broad_phase_test.cpp).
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

void no_contact(SimData& d, PairState* state, double t) {
  state->in_contact = false;
  state->force = PairForce{};
  if (state->interval >= 0 && d.contacts[state->interval].end < 0) {
    d.contacts[state->interval].end = t;  // the outlines have separated
  }
}

// Collision forces of every pair whose outlines are close enough to touch during this step.
// Returns false (with a message) when vehicles without a structure overlap.
bool collision_forces(const SimModel& m, SimData& d, double t, std::string* failure) {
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
      *failure = out.str();
      return false;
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
  return true;
}

void record_separation(SimData& d, double t) {
  for (std::size_t i = 0; i < d.states.size(); ++i) {
    if (!d.touched[i]) continue;
    d.outcomes[i].last_contact = {true, t, d.states[i]};
    if (!d.primary_over) d.outcomes[i].primary_separation = d.outcomes[i].last_contact;
  }
}

void wake(const SimModel& m, SimData& d, int vehicle) {
  for (std::size_t i = 0; i < d.states.size(); ++i) {
    if (m.owner[i] != vehicle || !d.at_rest[i]) continue;
    d.at_rest[i] = false;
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
  }
}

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

// Semi-implicit (symplectic) Euler: velocities from the forces at the start of the step, then
// the joint impulses, then positions from the new velocities. One force evaluation per step,
// first-order accurate, and it conserves the linear and angular momentum of a pair of bodies
// exactly under equal and opposite forces (and impulses) applied at the same earth point (see
// core/engine.md).
void integrate(const SimModel& m, SimData& d, double dt) {
  // Without joints each body moves on at once (one pass, as the plain model always did).
  const bool joints = !m.hitches.empty() || d.any_constraint_open;
  for (std::size_t i = 0; i < d.states.size(); ++i) {
    d.previous_states[i] = d.states[i];
    const Vehicle& vehicle = *m.bodies[i];
    if (d.at_rest[i] || vehicle.fixed) continue;
    VehicleState& state = d.states[i];
    const Vec2 force = d.force[i] + d.collision_force[i];
    const double moment = d.moment[i] + d.collision_moment[i];
    state.velocity += force * (dt / vehicle.mass);
    state.yaw_rate += moment * (dt / vehicle.yaw_inertia);
    if (joints) continue;
    state.position += state.velocity * dt;
    state.heading += state.yaw_rate * dt;
    d.outcomes[i].path_length += state.velocity.norm() * dt;
  }
  if (joints) {
    solve_joints(m, d, dt);
    for (std::size_t i = 0; i < d.states.size(); ++i) {
      if (d.at_rest[i] || m.bodies[i]->fixed) continue;
      VehicleState& state = d.states[i];
      state.position += state.velocity * dt;
      state.heading += state.yaw_rate * dt;
      d.outcomes[i].path_length += state.velocity.norm() * dt;
    }
  }
  if (m.any_steering) update_steering(m, d, dt);
  if (m.any_weight_transfer) update_pitch(m, d, dt);
}

// The joints of the step as sequential impulses (joints.h): each hitch an exact point
// constraint (its drift corrected by a fraction kHitchDriftCorrection of the gap per step) and a
// Coulomb articulation friction; each open impulsive constraint a soft point and/or angular
// constraint. One pass is exact for a single joint; several joints are iterated.
void solve_joints(const SimModel& m, SimData& d, double dt) {
  constexpr double kHitchDriftCorrection = 0.5;  // of the hitch gap closed per step
  constexpr int kJointIterations = 12;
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
  if (active == 0) return;
  const int iterations = active > 1 ? kJointIterations : 1;

  // Per-step joint data at the start-of-step positions (the positions do not move here).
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

  for (int iteration = 0; iteration < iterations; ++iteration) {
    for (std::size_t k = 0; k < m.hitches.size(); ++k) {
      const Hitch& hitch = m.hitches[k];
      HitchState& state = d.hitches[k];
      const JointBody a = joint_body(m, d, hitch.tractor);
      const JointBody b = joint_body(m, d, hitch.trailer);
      const double friction = hitch.spec->articulation_friction;
      if (friction > 0 && (a.movable() || b.movable())) {
        // Coulomb: the angular impulse that stops the relative rotation, within +-NF dt.
        const double relative_rate = a.state->yaw_rate - b.state->yaw_rate;
        const double impulse = -relative_rate / (a.inverse_inertia + b.inverse_inertia);
        const double limit = friction * dt;
        const double total = std::clamp(state.step_friction + impulse, -limit, limit);
        apply_angular_impulse(a, b, total - state.step_friction);
        state.step_friction = total;
      }
      if (state.step_stop_excess != 0.0 && (a.movable() || b.movable())) {
        const double relative_rate = a.state->yaw_rate - b.state->yaw_rate;
        const double impulse =
            -(relative_rate + state.step_stop_bias_rate * state.step_stop_excess +
              state.step_stop_gamma * state.step_stop) /
            (a.inverse_inertia + b.inverse_inertia + state.step_stop_gamma);
        // A stop only pushes back: its accumulated impulse opposes the excess.
        double total = state.step_stop + impulse;
        total = state.step_stop_excess > 0.0 ? std::min(total, 0.0) : std::max(total, 0.0);
        apply_angular_impulse(a, b, total - state.step_stop);
        state.step_stop = total;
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
  for (std::size_t k = 0; k < m.constraints.size(); ++k) {
    const Constraint& c = m.constraints[k];
    ConstraintState& state = d.constraints[k];
    if (!state.open) continue;
    ConstraintOutcome& outcome = d.constraint_outcomes[k];
    const JointBody a = joint_body(m, d, c.a);
    const JointBody b = joint_body(m, d, c.b);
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

void record_joint_impulse(const SimModel& m, SimData& d, int body, const Vec2& impulse,
                          bool acted) {
  if (!acted) return;
  d.outcomes[body].impulse += impulse;
  d.outcomes[body].impulse_body += Rotation(d.previous_states[body].heading).apply_inverse(impulse);
  d.touched[body] = true;
  if (m.any_weight_transfer && body < m.vehicle_count) d.pitch[body].joint_impulse += impulse;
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

bool below_rest_thresholds(const SimModel& m, const VehicleState& state) {
  const SimulationSettings& sim = m.scenario.simulation;
  return state.speed() < sim.rest_speed && std::abs(state.yaw_rate) < sim.rest_yaw_rate;
}

void bring_to_rest(SimData& d, std::size_t body, double t) {
  d.at_rest[body] = true;
  d.states[body].velocity.setZero();
  d.states[body].yaw_rate = 0.0;
  d.outcomes[body].rest_time = t;
}

// Phase-dependent step (SMAC's DTTRAJ / DTCOLL / DTCOLT): the collision step while any pair is
// in contact or close enough to touch within a trajectory step; the separation step for
// separation_window after a contact ends; the trajectory step otherwise.
double choose_step(const SimModel& m, const SimData& d, double t) {
  const SimulationSettings& sim = m.scenario.simulation;
  // An open impulsive constraint acts at the collision step (SMAC-87: TSBEG switches to DTCOLL).
  if (d.any_constraint_open) return sim.dt_collision;
  // The pairs the broad phase left out are neither in contact nor approaching (find_near_pairs).
  for (const int k : d.near_pairs) {
    const Pair& pair = m.pairs[k];
    const PairState& state = d.pairs[k];
    if (state.in_contact) return sim.dt_collision;
    if (state.touched) continue;
    const VehicleState& sa = d.states[pair.a];
    const VehicleState& sb = d.states[pair.b];
    // Approach: the outlines could meet within the next trajectory step (closing speed bounded
    // by the CG speeds and the yaw rates times the outline radii).
    const double closing = (sa.velocity - sb.velocity).norm() +
                           std::abs(sa.yaw_rate) * m.bounding_radius[pair.a] +
                           std::abs(sb.yaw_rate) * m.bounding_radius[pair.b];
    // The gap as collision_forces found it at the same states, unless it did not need it.
    const double gap = state.gap_valid
                           ? state.gap
                           : outline_gap(d.peripheries[pair.a], sa.position, sa.heading,
                                         d.peripheries[pair.b], sb.position, sb.heading);
    if (gap < closing * sim.dt_trajectory * 1.5) return sim.dt_collision;
  }
  if (t < d.last_contact_end + sim.separation_window - kTimeTolerance) return sim.dt_separation;
  return sim.dt_trajectory;
}

void notify(const SimModel& m, const SimData& d, double t, double dt) {
  if (d.observer == nullptr) return;
  StepRecord record;
  record.time = t;
  record.dt = dt;
  record.phase = d.phase;
  record.states = &d.states;
  record.wheels = &d.wheels;
  record.at_rest = &d.at_rest;
  record.collision_force = &d.collision_force;
  record.collision_moment = &d.collision_moment;
  record.peripheries = &d.peripheries;
  record.contact = d.contact_this_step;
  record.vehicle_count = m.vehicle_count;
  record.trailer_body = &m.trailer_body;
  d.observer->record(record);
}

SimulationResult run(const SimModel& m, SimData& d) {
  const SimulationSettings& sim = m.scenario.simulation;
  SimulationResult result;

  // Time runs in segments of constant step size: t = segment_start + k * dt, so that step
  // boundaries do not drift by round-off. A new segment starts whenever the step size changes
  // (phase change) and where a step is shortened to end exactly on a property change or at
  // max_time.
  double t = 0.0;
  double segment_start = 0.0;
  double segment_dt = 0.0;
  long segment_steps = 0;
  double last_dt = 0.0;
  bool was_in_contact = false;
  update_rest(m, d, t);
  while (true) {
    apply_due_changes(m, d, t);
    if (t >= sim.max_time - kTimeTolerance) break;
    // Contact first: a contact found now (a side-slap, say) gets the collision step at once.
    if (!m.pairs.empty() && !collision_forces(m, d, t, &result.message)) {
      result.status = RunStatus::InvalidInput;
      result.end_time = t;
      return result;
    }
    if (!m.constraints.empty()) update_constraint_windows(m, d, t);
    if (m.any_steering) update_steering_modes(m, d, t);
    // The primary collision is over once no contact has begun for separation_window after
    // the last one ended; a later contact is a secondary collision (e.g. in the run-out).
    if (!d.primary_over && !d.contact_this_step &&
        t > d.last_contact_end + sim.separation_window + kTimeTolerance) {
      d.primary_over = std::isfinite(d.last_contact_end);
    }
    // A contact that ended at the start of this step: record the separation state.
    if (was_in_contact && !d.contact_this_step) {
      d.last_contact_end = t;
      record_separation(d, t);
    }
    const double nominal_dt = choose_step(m, d, t);
    if (nominal_dt != segment_dt) {
      segment_start = t;
      segment_steps = 0;
      segment_dt = nominal_dt;
    }
    const double event_time = std::min(next_change_time(m, d, t), sim.max_time);
    double dt = nominal_dt;
    bool truncated = false;
    if (event_time - t < nominal_dt - kTimeTolerance) {
      dt = event_time - t;
      truncated = true;
    }
    compute_tire_forces(m, d, t, dt);
    if (!m.hitches.empty() && m.options.hitch == EngineOptions::Hitch::Spring) hitch_springs(m, d);
    record_impulses(m, d, dt);
    was_in_contact = d.contact_this_step;
    // Separation is the window after the end of a contact, whatever the step.
    const bool in_separation_window =
        t >= d.last_contact_end && t < d.last_contact_end + sim.separation_window - kTimeTolerance;
    d.phase = d.contact_this_step    ? Phase::Collision
              : in_separation_window ? Phase::Separation
                                     : Phase::Trajectory;
    if (all_at_rest(d) && !d.contact_this_step) break;
    notify(m, d, t, last_dt);
    d.previous_time = t;
    integrate(m, d, dt);
    if (d.contact_this_step) account_collision_work(m, d, dt);
    ++result.steps;
    last_dt = dt;

    if (truncated) {
      t = event_time;
      segment_start = t;
      segment_steps = 0;
    } else {
      ++segment_steps;
      t = segment_start + static_cast<double>(segment_steps) * nominal_dt;
    }
    if (!m.hitches.empty()) track_articulation(m, d, t);
    if (!check_numerics(m, d, t, &result.message)) {
      result.status = RunStatus::NumericalFailure;
      result.end_time = t;
      return result;
    }
    update_rest(m, d, t);
  }

  // A contact still open at the end: separation is the end state.
  if (was_in_contact) {
    record_separation(d, t);
    Warning contact_at_end;
    contact_at_end.kind = WarningKind::ContactAtEnd;
    contact_at_end.time = t;
    d.warnings.add(contact_at_end);
  }
  // Final record: the end state with the forces acting on it.
  if (d.observer != nullptr) {
    for (std::size_t i = 0; i < d.states.size(); ++i) {
      d.collision_force[i].setZero();
      d.collision_moment[i] = 0.0;
    }
    d.contact_this_step = false;
    compute_tire_forces(m, d, t, last_dt > 0 ? last_dt : sim.dt_trajectory);
    notify(m, d, t, last_dt);
  }
  result.status = RunStatus::Completed;
  result.end_time = t;
  finish(m, d, &result);
  return result;
}

void finish(const SimModel& m, SimData& d, SimulationResult* result) {
  for (ContactInterval& contact : d.contacts) {
    if (contact.end < 0) contact.end = result->end_time;
  }
  for (std::size_t i = 0; i < d.states.size(); ++i) {
    VehicleOutcome& outcome = d.outcomes[i];
    outcome.final_state = d.states[i];
    outcome.at_rest = d.at_rest[i];
    outcome.contact = d.touched[i];
    if (!outcome.at_rest) outcome.rest_time = result->end_time;
    const Vehicle& vehicle = *m.bodies[i];
    if (!vehicle.fixed && outcome.contact) {
      outcome.delta_v = outcome.impulse.norm() / vehicle.mass;
      // CRASH sense: the direction the force comes from, 0 = from ahead, + clockwise.
      outcome.pdof = std::atan2(-outcome.impulse_body.y(), -outcome.impulse_body.x());
    }
    if (!d.peripheries.empty()) {
      for (int side = 0; side < 4; ++side) {
        outcome.crush[side] =
            summarise_side(d.peripheries[i], static_cast<Side>(side), vehicle.geometry);
      }
    }
  }
  for (int i = 0; i < m.vehicle_count; ++i) {
    const Vehicle& vehicle = m.scenario.vehicles[i];
    const TimeTable& table = vehicle.controls.steer;
    d.outcomes[i].steering_free_from = d.steering[i].free_from;
    d.outcomes[i].final_steer = d.steering[i].free
                                    ? d.steering[i].angle
                                    : (table.empty() ? 0.0 : table.at(result->end_time));
  }
  for (std::size_t k = 0; k < m.hitches.size(); ++k) {
    const Hitch& hitch = m.hitches[k];
    TrailerOutcome& trailer = d.trailer_outcomes[k];
    trailer.body = d.outcomes[hitch.trailer];
    trailer.articulation = d.states[hitch.tractor].heading - d.states[hitch.trailer].heading;
  }
  for (std::size_t k = 0; k < d.constraints.size(); ++k) {
    if (d.constraints[k].open) d.constraint_outcomes[k].closed_at = result->end_time;
  }
  result->vehicles.assign(d.outcomes.begin(), d.outcomes.begin() + m.vehicle_count);
  result->trailers = d.trailer_outcomes;
  result->constraints = d.constraint_outcomes;
  result->contact = !d.contacts.empty();
  result->contacts = d.contacts;
  result->energy = d.energy;
  result->peripheries = d.peripheries;
  result->warnings = d.warnings;
}

bool check_numerics(const SimModel& m, const SimData& d, double t, std::string* message) {
  double energy = 0;
  for (std::size_t i = 0; i < d.states.size(); ++i) {
    const VehicleState& s = d.states[i];
    const bool finite = std::isfinite(s.position.x()) && std::isfinite(s.position.y()) &&
                        std::isfinite(s.heading) && std::isfinite(s.velocity.x()) &&
                        std::isfinite(s.velocity.y()) && std::isfinite(s.yaw_rate);
    const bool runaway =
        finite && (s.speed() > kRunawaySpeed || std::abs(s.yaw_rate) > kRunawayYawRate);
    if (!finite || runaway) {
      std::ostringstream out;
      out << "vehicle " << m.bodies[i]->id;
      if (!finite) {
        out << ": state is not a finite number at t = " << t << " s";
      } else {
        out << ": runaway at t = " << t << " s (speed " << s.speed() << " m/s, yaw rate "
            << s.yaw_rate * kRadToDeg << " deg/s)";
      }
      *message = out.str();
      return false;
    }
    energy += kinetic_energy(*m.bodies[i], s);
  }
  if (energy > m.energy_limit) {
    std::ostringstream out;
    out << "runaway at t = " << t << " s: kinetic energy " << energy
        << " J exceeds what the start state can supply";
    *message = out.str();
    return false;
  }
  return true;
}
}  // namespace

SimulationResult simulate(const Scenario& scenario, StepObserver* observer,
                          const EngineOptions& options) {
  // The rules of the model (core/rules.cpp); the engine relies on them from here on.
  const std::vector<Problem> problems = scenario.validate();
  if (!problems.empty()) return invalid_input(problems);
  return simulate(make_model(scenario, options), observer);
}

SimulationResult invalid_input(const std::vector<Problem>& problems) {
  SimulationResult result;
  result.status = RunStatus::InvalidInput;
  result.message = join_problems(problems);
  return result;
}

SimulationResult simulate(const SimModel& m, StepObserver* observer) {
  SimData d = make_data(m);
  d.observer = observer;
  return run(m, d);
}

}  // namespace smacfit
