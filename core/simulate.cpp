// The engine's run: simulate() validates the scenario, builds its model (sim_model.cpp) and runs
// it; run() is the step pipeline, each stage a function of the constant model and the changing
// data (step.h) in the file of its concept:
//   wheels.cpp      driver inputs, property changes, tire forces
//   contact.cpp     broad phase, collision forces, contact intervals, impulses, collision work
//   joint_step.cpp  impulsive constraint windows, hitch springs, joint impulses, articulation
//   steering.cpp    free steering and the pitch mode
//   rest.cpp        coming to rest and waking
// and here the time integration, the step-size choice, the observer's records, the numerical
// checks and the result built from the data at the end.
#include "core/simulate.h"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <optional>
#include <sstream>
#include <utility>

#include "core/crush_summary.h"
#include "core/planar.h"
#include "core/sim_model.h"
#include "core/step.h"

namespace smacfit {

namespace {

// Limits beyond which a run is declared a runaway: no passenger-car motion in a collision
// reconstruction comes near them, so reaching one means the integration has diverged.
constexpr double kRunawaySpeed = 200.0;    // m/s
constexpr double kRunawayYawRate = 100.0;  // rad/s (about 16 turns per second)

void finish(const SimModel& m, SimData& d, SimulationResult* result);
std::optional<Problem> check_numerics(const SimModel& m, const SimData& d, double t);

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

// The clock of a run. Time runs in segments of constant step size: t = segment_start + k * dt,
// so that step boundaries do not drift by round-off. A new segment starts whenever the step size
// changes (phase change) and where a step is shortened to end exactly on a property change or
// at max_time.
struct StepClock {
  double t = 0.0;
  double segment_start = 0.0;
  double segment_dt = 0.0;
  long segment_steps = 0;
};

// The step about to be taken: its size, and whether it was shortened to end on an event.
struct Step {
  double nominal_dt = 0.0;
  double dt = 0.0;
  double event_time = 0.0;
  bool truncated = false;
};

// The phase's step size (choose_step), shortened to end exactly on the next property change
// or at max_time; a new step size starts a new segment of the clock.
Step next_step(const SimModel& m, const SimData& d, StepClock& clock) {
  const double t = clock.t;
  Step step;
  step.nominal_dt = choose_step(m, d, t);
  if (step.nominal_dt != clock.segment_dt) {
    clock.segment_start = t;
    clock.segment_steps = 0;
    clock.segment_dt = step.nominal_dt;
  }
  step.event_time = std::min(next_change_time(m, d, t), m.scenario.simulation.max_time);
  step.dt = step.nominal_dt;
  if (step.event_time - t < step.nominal_dt - kTimeTolerance) {
    step.dt = step.event_time - t;
    step.truncated = true;
  }
  return step;
}

// The clock after a step: on the event that shortened it, or the segment's next multiple.
void advance(const Step& step, StepClock& clock) {
  if (step.truncated) {
    clock.t = step.event_time;
    clock.segment_start = clock.t;
    clock.segment_steps = 0;
  } else {
    ++clock.segment_steps;
    clock.t = clock.segment_start + static_cast<double>(clock.segment_steps) * step.nominal_dt;
  }
}

// Contact bookkeeping at the start of a step. The primary collision is over once no contact
// has begun for separation_window after the last one ended; a later contact is a secondary
// collision (e.g. in the run-out). A contact that ended at the start of this step records the
// separation state.
void track_contacts(const SimModel& m, SimData& d, double t, bool was_in_contact) {
  const SimulationSettings& sim = m.scenario.simulation;
  if (!d.primary_over && !d.contact_this_step &&
      t > d.last_contact_end + sim.separation_window + kTimeTolerance) {
    d.primary_over = std::isfinite(d.last_contact_end);
  }
  if (was_in_contact && !d.contact_this_step) {
    d.last_contact_end = t;
    record_separation(d, t);
  }
}

// The phase of the step (which the observer records): collision while in contact, separation
// for the window after the end of a contact, whatever the step, trajectory otherwise.
void set_phase(const SimModel& m, SimData& d, double t) {
  const SimulationSettings& sim = m.scenario.simulation;
  const bool in_separation_window =
      t >= d.last_contact_end && t < d.last_contact_end + sim.separation_window - kTimeTolerance;
  d.phase = d.contact_this_step    ? Phase::Collision
            : in_separation_window ? Phase::Separation
                                   : Phase::Trajectory;
}

// The end of the run at t: a contact still open is separated at the end state (with a
// warning); the observer's final record is the end state with the forces acting on it.
void end_run(const SimModel& m, SimData& d, double t, double last_dt, bool was_in_contact) {
  if (was_in_contact) {
    record_separation(d, t);
    Warning contact_at_end;
    contact_at_end.kind = WarningKind::ContactAtEnd;
    contact_at_end.time = t;
    d.warnings.add(contact_at_end);
  }
  if (d.observer != nullptr) {
    for (std::size_t i = 0; i < d.states.size(); ++i) {
      d.collision_force[i].setZero();
      d.collision_moment[i] = 0.0;
    }
    d.contact_this_step = false;
    compute_tire_forces(m, d, t, last_dt > 0 ? last_dt : m.scenario.simulation.dt_trajectory);
    notify(m, d, t, last_dt);
  }
}

// A run stopped at t before its end.
SimulationResult stopped(SimulationResult result, RunStatus status, double t) {
  result.status = status;
  result.end_time = t;
  return result;
}

// The step pipeline: contact first (a contact found now, a side-slap say, gets the collision
// step at once), joints' windows and steering modes, the step size, tire forces and hitch
// springs, then the integration with the joint impulses, the collision work, the articulation
// and the numerical checks; until max_time or everything is at rest out of contact.
SimulationResult run(const SimModel& m, SimData& d) {
  SimulationResult result;
  StepClock clock;
  double last_dt = 0.0;
  bool was_in_contact = false;
  update_rest(m, d, clock.t);
  while (true) {
    const double t = clock.t;
    apply_due_changes(m, d, t);
    if (t >= m.scenario.simulation.max_time - kTimeTolerance) break;
    if (!m.pairs.empty()) {
      if (const std::optional<Problem> problem = collision_forces(m, d, t)) {
        result.problems.push_back(*problem);
        return stopped(std::move(result), RunStatus::InvalidInput, t);
      }
    }
    if (!m.constraints.empty()) update_constraint_windows(m, d, t);
    if (m.any_steering) update_steering_modes(m, d, t);
    track_contacts(m, d, t, was_in_contact);
    const Step step = next_step(m, d, clock);
    compute_tire_forces(m, d, t, step.dt);
    if (!m.hitches.empty() && m.options.hitch == EngineOptions::Hitch::Spring) hitch_springs(m, d);
    record_impulses(m, d, step.dt);
    was_in_contact = d.contact_this_step;
    set_phase(m, d, t);
    if (all_at_rest(d) && !d.contact_this_step) break;
    notify(m, d, t, last_dt);
    d.previous_time = t;
    integrate(m, d, step.dt);
    if (d.contact_this_step) account_collision_work(m, d, step.dt);
    ++result.steps;
    last_dt = step.dt;
    advance(step, clock);
    if (!m.hitches.empty()) track_articulation(m, d, clock.t);
    if (const std::optional<Problem> problem = check_numerics(m, d, clock.t)) {
      result.problems.push_back(*problem);
      return stopped(std::move(result), RunStatus::NumericalFailure, clock.t);
    }
    track_motion(d);
    update_rest(m, d, clock.t);
  }
  end_run(m, d, clock.t, last_dt, was_in_contact);
  result.status = RunStatus::Completed;
  result.end_time = clock.t;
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

// A numerical failure of the whole run (no field) when a state is not finite or runs away.
std::optional<Problem> check_numerics(const SimModel& m, const SimData& d, double t) {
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
      return Problem{"", out.str(), ProblemKind::NumericalFailure};
    }
    energy += kinetic_energy(*m.bodies[i], s);
  }
  if (energy > m.energy_limit) {
    std::ostringstream out;
    out << "runaway at t = " << t << " s: kinetic energy " << energy
        << " J exceeds what the start state can supply";
    return Problem{"", out.str(), ProblemKind::NumericalFailure};
  }
  return std::nullopt;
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
  result.problems = problems;
  return result;
}

SimulationResult simulate(const SimModel& m, StepObserver* observer) {
  SimData d = make_data(m);
  d.observer = observer;
  return run(m, d);
}

}  // namespace smacfit
