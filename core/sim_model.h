// The engine's model and data of a run (core/README.md, "The model and the data of a run").
//
// A run of simulate() is split as MuJoCo splits it into mjModel and mjData (and named m and d as
// there): a SimModel, everything derived from the Scenario and the EngineOptions before the first
// step and constant during the run, and a SimData, everything the run changes, made afresh from
// the model per run. Each step is a pipeline of functions of (const SimModel&, SimData&) (step.h),
// run by simulate.cpp; the SimulationResult is built from the SimData at the end.
#pragma once

#include <array>
#include <limits>
#include <string>
#include <utility>
#include <vector>

#include "core/broad_phase.h"
#include "core/collision.h"
#include "core/scenario.h"
#include "core/simulate.h"
#include "core/tire_set.h"
#include "core/warning.h"

namespace smacfit {

// A pair of bodies that can collide: `a` is the lighter one (or the moving one against a
// fixed object). The interface is searched from both (collide()), so the order only fixes the
// sign conventions of the pair's bookkeeping, never the result.
struct Pair {
  int a = 0;
  int b = 1;
};

// What a run changes of a pair.
struct PairState {
  CollisionWorkspace workspace;  // reserved before the pair's first collide() (take_workspace)
  bool has_workspace = false;
  PairForce force;
  bool touched = false;     // has been in contact before
  bool in_contact = false;  // in contact during the current step
  int interval = -1;        // index of the open or last contact interval, -1: none
  // outline_gap at the start of the current step, computed by collision_forces for choose_step
  // (the states do not move in between); not valid when the pair was in static contact.
  bool gap_valid = false;
  double gap = 0;  // m
};

// The free steering of one vehicle (design note C2).
struct SteeringState {
  bool free = false;
  double free_from = -1;  // s, when it became free (-1: never)
  double angle = 0;       // rad, front road-wheel angle
  double rate = 0;        // rad/s
};

// The pitch mode of one vehicle's sprung mass (WeightTransfer): q = I_pitch theta, kg m^2.
struct PitchState {
  double q = 0;
  double q_rate = 0;
  double transfer = 0;       // N, load moved from the rear axle to the front this step
  Vec2 joint_impulse{0, 0};  // N s, impulsive constraints' impulse on the vehicle this step
};

// The hitch of an articulated vehicle: body `tractor` and body `trailer` share a point.
struct Hitch {
  int tractor = 0;
  int trailer = 0;
  Vec2 tractor_point{0, 0};  // m, hitch in the tractor's axes
  Vec2 trailer_point{0, 0};  // m, hitch in the trailer's axes
  const Trailer* spec = nullptr;
  double stop_rate = 0;         // N m/rad, of the articulation stops
  double spring_stiffness = 0;  // N/m, EngineOptions::Hitch::Spring only
  double spring_damping = 0;    // N s/m
};

// What a run changes of a hitch: its joint data per step (solve_joints).
struct HitchState {
  Vec2 step_point{0, 0};  // m, where the hitch impulse acts
  Vec2 step_bias{0, 0};   // m/s, drift correction
  Eigen::Matrix2d step_mass_inverse = Eigen::Matrix2d::Zero();
  Vec2 step_impulse{0, 0};      // N s, on the tractor
  double step_friction = 0;     // N m s, articulation friction on the tractor
  double step_stop = 0;         // N m s, articulation stop on the tractor
  double step_stop_excess = 0;  // rad, signed articulation beyond stop_start (0: not in a stop)
  double step_stop_gamma = 0;
  double step_stop_bias_rate = 0;  // 1/s
};

// An impulsive constraint between body `a` and body `b`.
struct Constraint {
  const ImpulsiveConstraint* spec = nullptr;
  int a = 0;
  int b = -1;  // -1: a point fixed in space
};

// What a run changes of an impulsive constraint.
struct ConstraintState {
  bool open = false;
  bool done = false;
  double close_time = 0;      // s
  Vec2 point_a{0, 0};         // m, the material point in a's axes
  Vec2 point_b{0, 0};         // m, the coincident point in b's axes (or in earth axes for ground)
  double heading_offset = 0;  // rad, relative heading held (a - b, or a's heading)
  bool linear_active = false;
  bool angular_active = false;
  // Per step (solve_joints).
  Vec2 step_impulse{0, 0};  // N s, on a (sequential accumulation)
  double step_angular = 0;  // N m s, on a
  Vec2 step_point{0, 0};    // m, where the linear impulse acts
  Vec2 step_gap{0, 0};      // m, separation of the two material points
  Vec2 step_bias{0, 0};     // m/s
  double step_gamma = 0;
  Eigen::Matrix2d step_mass_inverse = Eigen::Matrix2d::Zero();
  double step_angular_gamma = 0;
  double step_angular_bias = 0;  // rad/s
  double step_angular_mass = 0;  // 1/(kg m^2), effective inverse inertia plus softness
  Vec2 step_rate_before{0, 0};   // m/s, relative velocity at step_point before the joints
  double step_angular_rate_before = 0;
};

// The engine's split of a run (as MuJoCo's mjModel / mjData, and named m and d as there): the
// model is everything derived from the Scenario and the options before the first step, constant
// during the run; the data is everything the run changes, reset per run. The parts of the state
// that start from derived data (tires, peripheries, body states) are held by the model as their
// values at t = 0, and make_data copies them. The pairs, hitches and constraints are the model's;
// the data holds the run state of each, entry k of its list for entry k of the model's.
struct SimModel {
  SimModel() = default;
  // The bodies and specs point into the model's own scenario and trailer bodies, which a move
  // keeps in place and a copy would not.
  SimModel(const SimModel&) = delete;
  SimModel& operator=(const SimModel&) = delete;
  SimModel(SimModel&&) = default;
  SimModel& operator=(SimModel&&) = default;

  Scenario scenario;
  EngineOptions options;
  int vehicle_count = 0;
  std::vector<Vehicle> trailer_bodies;       // the trailers described as vehicles
  std::vector<const Vehicle*> bodies;        // vehicles, then trailers
  std::vector<int> owner;                    // per body: the vehicle it belongs to
  std::vector<int> trailer_body;             // per vehicle: its trailer's body, or -1
  std::vector<TireSet> tires;                // before any property change
  std::vector<VehicleState> initial_states;  // per body, at t = 0
  double energy_limit = 0;                   // J, the runaway limit (check_numerics)
  // Which extensions the scenario uses: the plain model skips their per-step work.
  bool any_steering = false;
  bool any_weight_transfer = false;
  std::vector<Hitch> hitches;
  std::vector<Constraint> constraints;  // one per scenario constraint
  CollisionSettings collision_settings;
  std::vector<Periphery> peripheries;  // undeformed, per body (empty: no pair can collide)
  std::vector<Pair> pairs;             // the pairs that can collide
  // The broad phase (find_near_pairs). Per body the radius of the circle about the CG that holds
  // its undeformed outline; the pair of each two bodies (-1: they cannot collide), row-major.
  std::vector<double> bounding_radius;
  std::vector<int> pair_index;
  // The radial vectors of the spare collision workspaces (SimData::spare_workspaces).
  int spare_vectors = 0;
  Warnings warnings;  // found while building the model (the peripheries)
};

// What a run changes: the state of the bodies and of their joints, contacts and crush, the
// per-step scratch, and the accumulators the results are built from (finish).
struct SimData {
  StepObserver* observer = nullptr;  // sees every step (set by run)
  std::vector<TireSet> tires;        // with the property changes applied so far
  std::vector<VehicleState> states;
  std::vector<VehicleState> previous_states;  // at the start of the current step
  std::vector<std::array<WheelState, kWheelCount>> wheels;
  std::vector<Vec2> force;            // N, earth frame, sum of all forces on the vehicle this step
  std::vector<double> moment;         // N m, about the CG, + clockwise
  std::vector<Vec2> collision_force;  // N, the collision part of force
  std::vector<double> collision_moment;  // N m, the collision part of moment
  std::vector<bool> at_rest;  // per body; SimData::outcomes[i].rest_time is when it came to rest
  // Per body, m/s, earth: its CG velocity at the end of the last step it moved faster than
  // kStillSpeed (track_motion), its start's if it never did. Its direction is taken only where a
  // separation is recorded (record_separation), not at every step.
  std::vector<Vec2> last_motion;
  // Per body: has touched another body, or been acted on by an impulsive constraint.
  std::vector<bool> touched;
  std::vector<int> rest_group;  // per body, update_rest's grouping (kept to avoid allocation)
  std::vector<VehicleOutcome> outcomes;
  std::vector<SteeringState> steering;  // per vehicle
  std::vector<PitchState> pitch;        // per vehicle
  std::vector<HitchState> hitches;
  std::vector<TrailerOutcome> trailer_outcomes;  // per hitch
  std::vector<ConstraintState> constraints;
  std::vector<ConstraintOutcome> constraint_outcomes;
  std::vector<Periphery> peripheries;  // crush state
  std::vector<PairState> pairs;
  // The broad phase's scratch (find_near_pairs): the bodies' boxes, and the pairs near enough
  // for the narrow checks this step and the last, by index (the order of pairs, which every loop
  // over pairs keeps: contact intervals are numbered and forces summed in it).
  std::vector<Box> boxes;
  SweepAndPrune sweep;
  std::vector<std::pair<int, int>> overlaps;
  std::vector<int> near_pairs;
  std::vector<int> previous_near_pairs;
  // Collision workspaces reserved before the run for the first pairs to touch, each for
  // SimModel::spare_vectors radial vectors on both bodies: one per body, as a run where more
  // pairs touch than there are bodies is rare. So the set-up does not grow as the square of the
  // bodies (a workspace holds some 75 kB at 1 deg vectors) and the step loop does not allocate;
  // a pair beyond them, or with other vector counts, reserves its own at its first contact.
  std::vector<CollisionWorkspace> spare_workspaces;
  std::vector<ContactInterval> contacts;
  Warnings warnings;
  CollisionEnergy energy;
  double last_contact_end = -std::numeric_limits<double>::infinity();  // s
  bool contact_this_step = false;
  bool primary_over = false;  // the first collision event has ended (see run())
  bool any_constraint_open = false;
  double previous_time = 0;  // s, start of the current step
  Phase phase = Phase::Trajectory;
};

// The model of a scenario (which must pass Scenario::validate) under these options.
SimModel make_model(const Scenario& scenario, const EngineOptions& options = {});

// The parts of a model that a change of its own scenario makes stale. A caller that runs one
// model many times with different inputs (the fitter) changes SimModel::scenario in place, field
// by field (never replacing a vehicle, a trailer or a vector, which the model points into), and
// refreshes the parts the change touches. The driver inputs (controls) and the road (surface) are
// read from the scenario as the run goes: a change of them needs no refresh.
struct ModelRefresh {
  bool start_states = false;  // scenario.start: the bodies' start states, the runaway limit
  // A trailer's own inputs (its brake tables, its structure): the trailers' bodies, which are
  // described as vehicles from them (trailer_body).
  bool trailer_bodies = false;
  // The vehicles' and trailers' structures and the inter-vehicle friction: the trailers' bodies,
  // the collision settings, the peripheries and their notes, the pairs.
  bool collisions = false;
};

// Re-derives those parts as make_model does: the model then runs as the model made from its
// changed scenario, bit for bit (tests/fit/model_reuse_test.cpp). The scenario must still pass
// Scenario::validate.
void refresh_model(SimModel* m, const ModelRefresh& parts);

// A CG moving slower than this has no direction of its own (SimData::last_motion), m/s.
inline constexpr double kStillSpeed = 1e-3;

// Sets each body's last_motion to its CG velocity where it moves faster than kStillSpeed, and
// keeps the last one where it does not.
void track_motion(SimData& d);

// The data of a run of the model at t = 0.
SimData make_data(const SimModel& m);

// Runs the model from its start state to rest of all vehicles or simulation.max_time: the result
// of simulate(scenario, observer, options) for the scenario and options it was made from.
SimulationResult simulate(const SimModel& m, StepObserver* observer = nullptr);

}  // namespace smacfit
