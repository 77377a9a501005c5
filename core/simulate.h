// The SMAC engine: planar 3-DOF vehicles under tire forces, from the start state to rest.
//
// `simulate` is a pure function of the Scenario: no globals, no I/O; the same input gives the
// same result bit for bit. Per vehicle the state is the CG position (X, Y), the cumulative
// heading psi, the earth-frame CG velocity and the yaw rate r (VehicleState, SAE frame; see
// planar.h).
#pragma once

#include <array>
#include <cmath>
#include <string>
#include <vector>

#include "core/collision.h"
#include "core/planar.h"
#include "core/problem.h"
#include "core/scenario.h"
#include "core/warning.h"

namespace smacfit {

// What one tire did during a step (for traces and tests).
struct WheelState {
  Vec2 position{0, 0};            // m, earth position of the wheel centre (contact point)
  double steer = 0;               // rad, road-wheel angle, + = right
  double load = 0;                // N
  double friction = 0;            // friction coefficient used (zone x multiplier x speed decrement)
  double slip_angle = 0;          // rad
  double longitudinal_force = 0;  // N, along the wheel heading
  double lateral_force = 0;       // N, across the wheel, + to the right
};

enum class Phase { Trajectory, Collision, Separation };

// A view of the run after each step, given to an observer (trace writers, tests).
//
// The per-body arrays hold the vehicles first, in the case's order (entry i is vehicle i),
// then the trailers of articulated vehicles: trailer_body[i] is the entry of vehicle i's
// trailer, or -1. Without trailers every array has one entry per vehicle.
struct StepRecord {
  double time = 0;  // s, at the end of the step
  double dt = 0;    // s, the step just taken (0 for the initial record)
  Phase phase = Phase::Trajectory;
  const std::vector<VehicleState>* states = nullptr;
  const std::vector<std::array<WheelState, kWheelCount>>* wheels = nullptr;  // forces used
  const std::vector<bool>* at_rest = nullptr;
  const std::vector<Vec2>* collision_force = nullptr;     // N, earth frame, per vehicle
  const std::vector<double>* collision_moment = nullptr;  // N m about the CG, per vehicle
  const std::vector<Periphery>* peripheries = nullptr;    // crush state, per vehicle
  bool contact = false;  // some pair of vehicles was in contact during the step
  int vehicle_count = 0;
  const std::vector<int>* trailer_body = nullptr;  // per vehicle
};

class StepObserver {
 public:
  virtual ~StepObserver() = default;
  virtual void record(const StepRecord& step) = 0;
};

// The CG state of a vehicle at the end of a contact.
struct SeparationState {
  bool valid = false;  // false when the vehicle never touched another (in that collision)
  double time = 0;     // s
  VehicleState state;
  // Earth direction the CG moves in (rad): of its velocity, or, for a body standing still in
  // this state, of the velocity it last moved with (SimData::last_motion). A pair still in
  // contact when the run ends is separated at the end state, and one that came to rest locked
  // together has a velocity with no direction: atan2(0, 0) made it 0 deg whatever way it went.
  double motion_direction = 0;
  double speed() const { return state.speed(); }
  double direction() const { return motion_direction; }
};

// Crush of one side of a vehicle at the end of the run.
struct SideCrush {
  bool damaged = false;     // some vector of the side has residual crush > 5 mm
  double max_crush = 0;     // m, deepest dynamic crush, perpendicular to the side
  double max_residual = 0;  // m, deepest residual crush (after restitution)
  double width = 0;         // m, damaged width L along the side (0: one vector)
  double offset = 0;        // m, D of the damage centre (CRASH convention, case format)
  // The damage is wide enough (kMinimumProfileWidth) to measure a profile across it; else only
  // max_crush, max_residual, width and offset mean anything.
  bool has_profile = false;
  std::array<double, 6> profile{};  // m, residual C1..C6 across the damaged width
};

// A damaged width below which a side has no crush profile (a damage at one radial vector has
// width 0; six stations across less than a centimetre would only repeat one depth).
inline constexpr double kMinimumProfileWidth = 0.01;  // m

struct VehicleOutcome {
  std::string id;
  bool at_rest = false;  // met the rest criterion before max_time
  double rest_time = 0;  // s, when it came to rest (or the end time if still moving)
  VehicleState final_state;
  double path_length = 0;  // m, distance travelled by the CG
  bool contact = false;    // touched another vehicle or object
  // At the end of the primary collision: the contacts up to the first gap of more than
  // separation_window without contact (side-slaps included, later run-out collisions not).
  // What a departure measured at the scene refers to, and the results' `separation`. Not valid
  // for a body that took part only in a later collision.
  SeparationState primary_separation;
  // At the end of the last contact of the whole run, a later collision's included (the
  // results' `last_contact`); the primary separation when there was one collision.
  SeparationState last_contact;
  Vec2 impulse{0, 0};       // N s, collision impulse (tire forces excluded), earth frame
  Vec2 impulse_body{0, 0};  // N s, the same accumulated in vehicle axes step by step
  double delta_v = 0;       // m/s, |impulse| / mass
  double pdof = 0;          // rad, direction the impulse comes from, vehicle axes, CRASH sense
  std::array<SideCrush, 4> crush{};  // per Side
  // Steer degree of freedom: when the steering became free (-1: never), and the road-wheel
  // angle at the end of the run.
  double steering_free_from = -1;  // s
  double final_steer = 0;          // rad
};

// The trailer of an articulated vehicle at the end of the run.
struct TrailerOutcome {
  int vehicle = 0;              // the towing vehicle's index
  VehicleOutcome body;          // the trailer body (id "<vehicle> trailer"); at_rest as its vehicle
  double articulation = 0;      // rad, final vehicle heading minus trailer heading
  double max_articulation = 0;  // rad, largest |articulation| reached
  bool jackknifed = false;      // |articulation| exceeded the trailer's jackknife angle
  double jackknife_time = 0;    // s, when it first did
  double max_hitch_gap = 0;     // m, largest distance between the two hitch points (drift)
};

// An impulsive constraint as it acted.
struct ConstraintOutcome {
  std::string name;
  bool opened = false;         // its window opened during the run
  double opened_at = 0;        // s
  double closed_at = 0;        // s, window end or release
  bool released = false;       // a capacity was used up before the window ended
  double linear_impulse = 0;   // N s, sum of the magnitudes of the linear step impulses
  double angular_impulse = 0;  // N m s, likewise
  double work = 0;             // J, work of the constraint on the pair (negative: absorbed)
};

// One period of contact between two vehicles (gaps shorter than 10 ms are bridged).
//
// The interface impulses of the interval are read-only outputs for the analysis of a contact
// (core/collision.md, "Outputs"): nothing of the run depends on them. Each is the sum over the
// steps of the forces at the interface points times the step, as the collision work is
// accounted (contact.cpp, account_collision_work), on vehicle_a (vehicle_b gets the negative).
struct ContactInterval {
  int vehicle_a = 0;
  int vehicle_b = 0;
  double start = 0;             // s
  double end = 0;               // s
  Vec2 normal_impulse{0, 0};    // N s, earth frame: the pressures, normal to the local interface
  Vec2 friction_impulse{0, 0};  // N s, earth frame: inter-vehicle friction, along it
  // N s: the sums over points and steps of |normal force| dt and |friction force| dt. Their
  // ratio is the impulse ratio in the local frame of the interface: the friction coefficient
  // while every point slides faster than the null band, less once the contact sticks.
  double normal_impulse_sum = 0;
  double friction_impulse_sum = 0;
  double angular_impulse_a = 0;  // N m s, moment of the interface forces about a's CG
  double angular_impulse_b = 0;  // N m s, about b's CG
};

// Where the kinetic energy lost in collisions went (J), from the work of the interface
// forces: the pressure's work while loading (crush) and unloading (restitution returned), and
// the inter-vehicle friction's work.
struct CollisionEnergy {
  double crush = 0;        // absorbed by the structures
  double restitution = 0;  // returned by the structures as they unload
  double friction = 0;     // dissipated by sliding between the structures
  double constraint = 0;   // absorbed by impulsive constraints (minus their work)
};

enum class RunStatus {
  Completed,         // ran to rest or to max_time; results usable
  NumericalFailure,  // NaN or runaway detected; results must not be used
  InvalidInput,      // the scenario failed validation; nothing was run
};

struct SimulationResult {
  RunStatus status = RunStatus::InvalidInput;
  // Why, when status is not Completed: the Input problems of InvalidInput (the scenario's, at
  // their fields; two bodies touching where one has no structure), the NumericalFailure of a run
  // that diverged (no field).
  std::vector<Problem> problems;
  // The problems as one line, "field: message; field: message".
  std::string message() const { return join_problems(problems); }
  double end_time = 0;  // s
  long steps = 0;
  std::vector<VehicleOutcome> vehicles;
  bool contact = false;
  std::vector<ContactInterval> contacts;
  CollisionEnergy energy;
  std::vector<TrailerOutcome> trailers;
  std::vector<ConstraintOutcome> constraints;  // one per scenario constraint, same order
  // Final crush state per body (vehicles, then trailers; empty: no pair can collide).
  std::vector<Periphery> peripheries;
  Warnings warnings;  // modelling notes the user should see (tools/report/warning_text.h)
};

// Engine switches that are not part of the case format.
struct EngineOptions {
  // Legacy (pre-SMAC-87 TRAJ correction) kinematics: every wheel sees the CG velocity instead
  // of its own rigid-body velocity. Only for comparison tests; never correct.
  bool cg_velocity_for_all_wheels = false;
  // The broad phase of the pair checks: each step only the pairs of bodies near enough to touch
  // or to approach within a step go through the narrow checks (the pair work grows about as the
  // number of bodies). Off, every pair is checked at every step: the same results bit for bit,
  // at a cost that grows as the square; only for the tests that prove it.
  bool broad_phase = true;
  // How a trailer is held at the hitch: the exact point constraint (the model), or a stiff,
  // damped spring between the two hitch points as in the seed's check of its articulated
  // option (PIN = the heavier body's weight per inch, CFW = 0.5 sqrt(PIN * its mass)). The
  // spring needs a much smaller step; only for comparison tests and benchmarks.
  enum class Hitch { Constraint, Spring };
  Hitch hitch = Hitch::Constraint;
};

// Initial state of a vehicle from its start entry.
VehicleState initial_state(const StartState& start);

// Runs the scenario from its start state to rest of all vehicles or simulation.max_time. A
// scenario with problems (Scenario::validate) is not run: InvalidInput, with those problems.
SimulationResult simulate(const Scenario& scenario, StepObserver* observer = nullptr,
                          const EngineOptions& options = {});

// The result of a scenario that is not run: InvalidInput, with its problems.
SimulationResult invalid_input(const std::vector<Problem>& problems);

}  // namespace smacfit
