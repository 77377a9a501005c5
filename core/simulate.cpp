#include "core/simulate.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>

#include "core/crash3.h"
#include "core/crush_summary.h"
#include "core/joints.h"
#include "core/structure.h"
#include "core/terrain.h"
#include "core/tire.h"
#include "core/tire_set.h"
#include "core/trailer.h"

namespace smacfit {

double VehicleState::forward_velocity() const {
  return velocity.x() * std::cos(heading) + velocity.y() * std::sin(heading);
}

double VehicleState::lateral_velocity() const {
  return -velocity.x() * std::sin(heading) + velocity.y() * std::cos(heading);
}

VehicleState initial_state(const StartState& start) {
  VehicleState state;
  state.position = {start.x, start.y};
  state.heading = start.heading;
  const double course = start.heading + start.sideslip;  // earth direction of the CG velocity
  state.velocity = {start.speed * std::cos(course), start.speed * std::sin(course)};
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

// Rotation from vehicle axes to earth axes (SAE: heading clockwise from +X seen from above),
// given the cosine and sine of the heading.
Vec2 to_earth(double cos_heading, double sin_heading, const Vec2& body) {
  return {cos_heading * body.x() - sin_heading * body.y(),
          sin_heading * body.x() + cos_heading * body.y()};
}

double kinetic_energy(const Vehicle& vehicle, const VehicleState& state) {
  if (vehicle.fixed) return 0.0;
  return 0.5 * vehicle.mass * state.velocity.squaredNorm() +
         0.5 * vehicle.yaw_inertia * state.yaw_rate * state.yaw_rate;
}

// A pair of bodies that can collide: `a` is the lighter one (or the moving one against a
// fixed object). The interface is searched from both (collide()), so the order only fixes the
// sign conventions of the pair's bookkeeping, never the result.
struct PairState {
  int a = 0;
  int b = 1;
  CollisionWorkspace workspace;
  PairForce force;
  bool touched = false;     // has been in contact before
  bool in_contact = false;  // in contact during the current step
  int interval = -1;        // index of the open or last contact interval, -1: none
};

// The free steering of one vehicle (design note C2).
struct SteeringState {
  bool free = false;
  double angle = 0;  // rad, front road-wheel angle
  double rate = 0;   // rad/s
};

// The pitch mode of one vehicle's sprung mass (WeightTransfer): q = I_pitch theta, kg m^2.
struct PitchState {
  double q = 0;
  double q_rate = 0;
  double transfer = 0;       // N, load moved from the rear axle to the front this step
  Vec2 joint_impulse{0, 0};  // N s, impulsive constraints' impulse on the vehicle this step
};

// The hitch of an articulated vehicle: body `tractor` and body `trailer` share a point.
struct HitchState {
  int tractor = 0;
  int trailer = 0;
  Vec2 tractor_point{0, 0};  // m, hitch in the tractor's axes
  Vec2 trailer_point{0, 0};  // m, hitch in the trailer's axes
  const Trailer* spec = nullptr;
  double stop_rate = 0;         // N m/rad, of the articulation stops
  double spring_stiffness = 0;  // N/m, EngineOptions::Hitch::Spring only
  double spring_damping = 0;    // N s/m
  // Per step (solve_joints).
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

// An impulsive constraint during the run.
struct ConstraintState {
  const ImpulsiveConstraint* spec = nullptr;
  int a = 0;
  int b = -1;  // -1: a point fixed in space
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

class Engine {
 public:
  Engine(const Scenario& scenario, StepObserver* observer, const EngineOptions& options);

  SimulationResult run();

 private:
  void prepare_trailers();
  void prepare_collisions();
  void prepare_constraints();
  void apply_due_changes(double t);
  double next_change_time(double t) const;
  void compute_tire_forces(double t, double dt);
  void record_impulses(double dt);
  void tire_forces(std::size_t i, double t, double dt);
  bool collision_forces(double t, std::string* failure);
  void account_collision_work(double dt);
  void update_steering_modes(double t);
  void update_constraint_windows(double t);
  void hitch_springs();
  void integrate(double dt);
  void solve_joints(double dt);
  // Adds a constraint's step impulse to the body's collision impulse; `acted`: the constraint
  // delivered a linear or angular impulse this step (which counts as contact).
  void record_joint_impulse(int body, const Vec2& impulse, bool acted);
  void update_steering(double dt);
  void update_pitch(double dt);
  void track_articulation(double t);
  bool check_numerics(double t, std::string* message) const;
  void update_rest(double t);
  // The rest criterion of one body's CG speed and yaw rate (simulation.rest).
  bool below_rest_thresholds(const VehicleState& state) const;
  // Holds a body still from time t on.
  void bring_to_rest(std::size_t body, double t);
  void wake(int vehicle);
  double choose_step(double t) const;
  void notify(double t, double dt) const;
  void finish(SimulationResult* result);
  bool all_at_rest() const {
    return std::all_of(at_rest_.begin(), at_rest_.end(), [](bool rest) { return rest; });
  }
  JointBody joint_body(int body);
  bool constraint_holds(int body) const;

  const Scenario& scenario_;
  StepObserver* observer_;
  EngineOptions options_;
  int vehicle_count_ = 0;
  std::vector<Vehicle> trailer_bodies_;  // the trailers described as vehicles
  std::vector<const Vehicle*> bodies_;   // vehicles, then trailers
  std::vector<int> owner_;               // per body: the vehicle it belongs to
  std::vector<int> trailer_body_;        // per vehicle: its trailer's body, or -1
  std::vector<TireSet> tires_;
  std::vector<VehicleState> states_;
  std::vector<VehicleState> previous_states_;  // at the start of the current step
  std::vector<std::array<WheelState, kWheelCount>> wheels_;
  std::vector<Vec2> force_;            // N, earth frame, sum of all forces on the vehicle this step
  std::vector<double> moment_;         // N m, about the CG, + clockwise
  std::vector<Vec2> collision_force_;  // N, the collision part of force_
  std::vector<double> collision_moment_;  // N m, the collision part of moment_
  std::vector<bool> at_rest_;
  std::vector<int> rest_group_;  // per body, update_rest's grouping (kept to avoid allocation)
  std::vector<VehicleOutcome> outcomes_;
  std::vector<SteeringState> steering_;  // per vehicle
  std::vector<PitchState> pitch_;        // per vehicle
  std::vector<HitchState> hitches_;
  std::vector<TrailerOutcome> trailer_outcomes_;  // per hitch
  std::vector<ConstraintState> constraints_;
  std::vector<ConstraintOutcome> constraint_outcomes_;
  std::vector<Periphery> peripheries_;
  std::vector<PairState> pairs_;
  std::vector<ContactInterval> contacts_;
  std::vector<std::string> warnings_;
  CollisionSettings collision_settings_;
  CollisionEnergy energy_;
  double energy_limit_ = 0;                                             // J
  double last_contact_end_ = -std::numeric_limits<double>::infinity();  // s
  bool contact_this_step_ = false;
  bool primary_over_ = false;  // the first collision event has ended (see run())
  bool any_constraint_open_ = false;
  // Which extensions the scenario uses: the plain model skips their per-step work.
  bool any_steering_ = false;
  bool any_weight_transfer_ = false;
  double previous_time_ = 0;  // s, start of the current step
  Phase phase_ = Phase::Trajectory;
};

// Position and velocity of a trailer at t = 0 from its vehicle's start state and the start
// articulation: the hitch points coincide, and the trailer turns at r - articulation rate.
VehicleState trailer_initial_state(const VehicleState& tractor, const Trailer& trailer,
                                   const StartState& start) {
  VehicleState state;
  state.heading = tractor.heading - start.articulation;
  state.yaw_rate = tractor.yaw_rate - start.articulation_rate;
  const Vec2 hitch =
      tractor.position + to_earth(std::cos(tractor.heading), std::sin(tractor.heading),
                                  {trailer.tractor_hitch_x, 0.0});
  const Vec2 hitch_velocity = tractor.velocity + tractor.yaw_rate * perp(hitch - tractor.position);
  state.position =
      hitch - to_earth(std::cos(state.heading), std::sin(state.heading), {trailer.hitch_x, 0.0});
  state.velocity = hitch_velocity + state.yaw_rate * perp(state.position - hitch);
  return state;
}

Engine::Engine(const Scenario& scenario, StepObserver* observer, const EngineOptions& options)
    : scenario_(scenario), observer_(observer), options_(options) {
  vehicle_count_ = static_cast<int>(scenario.vehicles.size());
  trailer_body_.assign(vehicle_count_, -1);
  int trailers = 0;
  for (const Vehicle& vehicle : scenario.vehicles) trailers += vehicle.trailer ? 1 : 0;
  trailer_bodies_.reserve(trailers);
  for (int i = 0; i < vehicle_count_; ++i) {
    bodies_.push_back(&scenario.vehicles[i]);
    owner_.push_back(i);
  }
  for (int i = 0; i < vehicle_count_; ++i) {
    if (!scenario.vehicles[i].trailer) continue;
    trailer_bodies_.push_back(trailer_body(scenario.vehicles[i]));
    trailer_body_[i] = static_cast<int>(bodies_.size());
    bodies_.push_back(&trailer_bodies_.back());
    owner_.push_back(i);
  }
  const std::size_t n = bodies_.size();
  tires_.reserve(n);
  for (int i = 0; i < vehicle_count_; ++i) {
    const Vehicle& vehicle = scenario.vehicles[i];
    tires_.push_back(vehicle.trailer ? prepare_tires(vehicle, hitch_load(*vehicle.trailer),
                                                     vehicle.trailer->tractor_hitch_x)
                                     : prepare_tires(vehicle));
  }
  for (std::size_t b = vehicle_count_; b < n; ++b) {
    tires_.push_back(prepare_trailer_tires(*bodies_[b]));
  }
  states_.resize(n);
  previous_states_.resize(n);
  wheels_.resize(n);
  force_.assign(n, Vec2::Zero());
  moment_.assign(n, 0.0);
  collision_force_.assign(n, Vec2::Zero());
  collision_moment_.assign(n, 0.0);
  at_rest_.assign(n, false);
  rest_group_.assign(n, 0);
  outcomes_.resize(n);
  steering_.resize(vehicle_count_);
  pitch_.resize(vehicle_count_);
  for (const Vehicle& vehicle : scenario.vehicles) {
    any_steering_ = any_steering_ || vehicle.steering.active();
    any_weight_transfer_ = any_weight_transfer_ || vehicle.weight_transfer.enabled;
  }
  for (std::size_t i = 0; i < n; ++i) {
    const int owner = owner_[i];
    states_[i] = i < static_cast<std::size_t>(vehicle_count_)
                     ? initial_state(scenario.start[i])
                     : trailer_initial_state(states_[owner], *scenario.vehicles[owner].trailer,
                                             scenario.start[owner]);
    outcomes_[i].id = bodies_[i]->id;
    energy_limit_ += kinetic_energy(*bodies_[i], states_[i]);
    if (bodies_[i]->fixed) {
      states_[i].velocity.setZero();
      states_[i].yaw_rate = 0.0;
    }
  }
  energy_limit_ = kRunawayEnergyFactor * energy_limit_ + kRunawayEnergyMargin;
  prepare_trailers();
  if (n > 1) prepare_collisions();
  prepare_constraints();
}

void Engine::prepare_trailers() {
  for (int i = 0; i < vehicle_count_; ++i) {
    if (trailer_body_[i] < 0) continue;
    const Trailer& trailer = *scenario_.vehicles[i].trailer;
    HitchState hitch;
    hitch.tractor = i;
    hitch.trailer = trailer_body_[i];
    hitch.tractor_point = {trailer.tractor_hitch_x, 0.0};
    hitch.trailer_point = {trailer.hitch_x, 0.0};
    hitch.spec = &trailer;
    hitch.stop_rate = trailer.stop_moment / (trailer.stop_end - trailer.stop_start);
    // The seed's spring coupling for its check: PIN = the heavier body's weight per inch (N/m),
    // CFW = 0.5 sqrt(PIN m) with m that body's mass.
    const double heavier = std::max(scenario_.vehicles[i].mass, trailer.mass);
    hitch.spring_stiffness = heavier * kGravity / 0.0254;
    hitch.spring_damping = 0.5 * std::sqrt(hitch.spring_stiffness * heavier);
    hitches_.push_back(hitch);
    TrailerOutcome outcome;
    outcome.vehicle = i;
    trailer_outcomes_.push_back(outcome);
  }
}

void Engine::prepare_collisions() {
  const int n = static_cast<int>(bodies_.size());
  collision_settings_.inter_vehicle_friction = scenario_.simulation.inter_vehicle_friction;
  collision_settings_.friction_full_speed = scenario_.simulation.inter_vehicle_friction_speed;
  peripheries_.reserve(n);
  for (int i = 0; i < n; ++i) {
    peripheries_.push_back(
        prepare_periphery(*bodies_[i], scenario_.simulation.vector_spacing, &warnings_));
  }
  for (int i = 0; i < n; ++i) {
    for (int j = i + 1; j < n; ++j) {
      const Vehicle& vi = *bodies_[i];
      const Vehicle& vj = *bodies_[j];
      if (vi.fixed && vj.fixed) continue;
      // No contact between a vehicle and its own trailer (as EDSMAC4; a jackknife is flagged).
      if (owner_[i] == owner_[j]) continue;
      PairState pair;
      const bool i_first = vj.fixed || (!vi.fixed && vi.mass <= vj.mass);
      pair.a = i_first ? i : j;
      pair.b = i_first ? j : i;
      pair.workspace.reserve(peripheries_[pair.a].count(), peripheries_[pair.b].count());
      pairs_.push_back(std::move(pair));
    }
  }
  contacts_.reserve(16);
}

void Engine::prepare_constraints() {
  for (const ImpulsiveConstraint& spec : scenario_.constraints) {
    ConstraintState state;
    state.spec = &spec;
    state.a = spec.vehicle;
    state.b = spec.other;
    constraints_.push_back(state);
    ConstraintOutcome outcome;
    outcome.name = spec.name;
    constraint_outcomes_.push_back(outcome);
  }
}

JointBody Engine::joint_body(int body) {
  JointBody joint;
  if (body < 0) return joint;  // ground
  VehicleState& state = states_[body];
  joint.position = &state.position;
  joint.heading = &state.heading;
  joint.velocity = &state.velocity;
  joint.yaw_rate = &state.yaw_rate;
  const Vehicle& vehicle = *bodies_[body];
  if (!vehicle.fixed && !at_rest_[body]) {
    joint.inverse_mass = 1.0 / vehicle.mass;
    joint.inverse_inertia = 1.0 / vehicle.yaw_inertia;
  }
  return joint;
}

void Engine::apply_due_changes(double t) {
  for (int i = 0; i < vehicle_count_; ++i) {
    const auto& changes = scenario_.vehicles[i].changes;
    TireSet& tires = tires_[i];
    while (tires.next_change < changes.size() &&
           changes[tires.next_change].time <= t + kTimeTolerance) {
      apply_change(changes[tires.next_change], &tires);
      ++tires.next_change;
    }
  }
}

double Engine::next_change_time(double t) const {
  double next = std::numeric_limits<double>::infinity();
  for (int i = 0; i < vehicle_count_; ++i) {
    const auto& changes = scenario_.vehicles[i].changes;
    if (tires_[i].next_change < changes.size()) {
      next = std::min(next, std::max(t, changes[tires_[i].next_change].time));
    }
  }
  // Impulsive constraint windows open and close on a step boundary.
  for (const ConstraintState& c : constraints_) {
    if (c.done) continue;
    if (c.open) {
      next = std::min(next, std::max(t, c.close_time));
    } else if (c.spec->start) {
      next = std::min(next, std::max(t, *c.spec->start));
    }
  }
  return next;
}

void Engine::tire_forces(std::size_t i, double t, double dt) {
  const Vehicle& vehicle = *bodies_[i];
  const VehicleState& state = states_[i];
  const TireSet& tires = tires_[i];
  const double cos_heading = std::cos(state.heading);
  const double sin_heading = std::sin(state.heading);
  // CG velocity in vehicle axes (u forward, v right).
  const double u = state.velocity.x() * cos_heading + state.velocity.y() * sin_heading;
  const double v = -state.velocity.x() * sin_heading + state.velocity.y() * cos_heading;
  const double r = state.yaw_rate;
  const bool is_vehicle = i < static_cast<std::size_t>(vehicle_count_);
  double front_steer = vehicle.controls.steer.empty() ? 0.0 : vehicle.controls.steer.at(t);
  if (any_steering_ && is_vehicle && steering_[i].free) front_steer = steering_[i].angle;
  // Weight transfer of the pitch mode: dW from the rear axle to the front, shared equally.
  const double half_transfer = any_weight_transfer_ && is_vehicle ? 0.5 * pitch_[i].transfer : 0.0;
  const double cos_front_steer = std::cos(front_steer);
  const double sin_front_steer = std::sin(front_steer);

  Vec2 body_force{0, 0};
  double moment = 0;
  for (int w = tires.first_wheel; w < kWheelCount; ++w) {
    const Vec2& offset = tires.offset[w];
    // Wheel-centre velocity from the full rigid-body motion (SMAC-87 TRAJ correction):
    // v_wheel = v_cg + omega x rho with omega = r along +z (down): (-r y, r x).
    double wheel_u = u;
    double wheel_v = v;
    if (!options_.cg_velocity_for_all_wheels) {
      wheel_u -= r * offset.y();
      wheel_v += r * offset.x();
    }
    const double steer = is_front(w) ? front_steer : 0.0;
    const double cs = is_front(w) ? cos_front_steer : 1.0;
    const double sn = is_front(w) ? sin_front_steer : 0.0;

    WheelState& wheel = wheels_[i][w];
    wheel.position = state.position + to_earth(cos_heading, sin_heading, offset);
    wheel.steer = steer;
    wheel.load = tires.load[w] + (is_front(w) ? half_transfer : -half_transfer);
    const double tire_speed = std::sqrt(wheel_u * wheel_u + wheel_v * wheel_v);
    wheel.friction = surface_friction(scenario_.surface, wheel.position) *
                     tires.friction_multiplier[w] *
                     std::max(0.0, 1.0 - scenario_.surface.speed_decrement * tire_speed);

    TireInput input;
    input.load = wheel.load;
    input.friction = wheel.friction;
    input.cornering_stiffness = tires.cornering_stiffness[w];
    const TimeTable& brake = vehicle.controls.brake[w];
    input.brake_fraction = brake.empty() ? 0.0 : std::clamp(brake.at(t), 0.0, 1.0);
    input.rolling_resistance = tires.rolling_resistance;
    input.longitudinal_velocity = wheel_u * cs + wheel_v * sn;
    input.lateral_velocity = -wheel_u * sn + wheel_v * cs;
    input.stopping_gain = tires.stopping_mass[w] / dt;
    const TireForce tire = tire_force(input);
    wheel.slip_angle = tire.slip_angle;
    wheel.longitudinal_force = tire.longitudinal;
    wheel.lateral_force = tire.lateral;

    // Wheel-plane force resolved into vehicle axes, and its moment about the CG
    // (M = x Fy - y Fx, clockwise positive).
    const double fx = tire.longitudinal * cs - tire.lateral * sn;
    const double fy = tire.longitudinal * sn + tire.lateral * cs;
    body_force += Vec2{fx, fy};
    moment += offset.x() * fy - offset.y() * fx;
  }
  force_[i] += to_earth(cos_heading, sin_heading, body_force);
  moment_[i] += moment;
}

// Collision forces of every pair whose outlines are close enough to touch during this step.
// Returns false (with a message) when vehicles without a structure overlap.
bool Engine::collision_forces(double t, std::string* failure) {
  contact_this_step_ = false;
  for (std::size_t i = 0; i < states_.size(); ++i) {
    collision_force_[i].setZero();
    collision_moment_[i] = 0.0;
  }
  for (PairState& pair : pairs_) {
    pair.in_contact = false;
    pair.force = PairForce{};
    Periphery& a = peripheries_[pair.a];
    Periphery& b = peripheries_[pair.b];
    const VehicleState& sa = states_[pair.a];
    const VehicleState& sb = states_[pair.b];
    // Two bodies that came to rest pressed together (or a body at rest against a fixed object)
    // are in static contact: the residual pressure between them is balanced by their tires and
    // moves neither, so the contact is over (update_rest).
    const bool static_contact = (at_rest_[pair.a] || bodies_[pair.a]->fixed) &&
                                (at_rest_[pair.b] || bodies_[pair.b]->fixed);
    if (static_contact ||
        outline_gap(a, sa.position, sa.heading, b, sb.position, sb.heading) > 0.0) {
      if (pair.interval >= 0 && contacts_[pair.interval].end < 0) {
        contacts_[pair.interval].end = t;  // the outlines have separated
      }
      continue;
    }
    const Vehicle& va = *bodies_[pair.a];
    const Vehicle& vb = *bodies_[pair.b];
    if ((!va.structure && !va.fixed) || (!vb.structure && !vb.fixed)) {
      std::ostringstream out;
      out << "vehicles " << va.id << " and " << vb.id << " touch at t = " << t << " s, but "
          << (!va.structure ? va.id : vb.id)
          << " has no structure (kv or crash3) to compute the collision with";
      *failure = out.str();
      return false;
    }
    const BodyPose pose_a{sa.position, sa.heading, sa.velocity, sa.yaw_rate};
    const BodyPose pose_b{sb.position, sb.heading, sb.velocity, sb.yaw_rate};
    pair.force = collide(collision_settings_, pose_a, &a, pose_b, &b, &pair.workspace);
    pair.in_contact = pair.force.contact;
    if (pair.in_contact) {
      contact_this_step_ = true;
      pair.touched = true;
      collision_force_[pair.a] += pair.force.force_on_a;
      collision_moment_[pair.a] += pair.force.moment_on_a;
      collision_force_[pair.b] -= pair.force.force_on_a;
      collision_moment_[pair.b] += pair.force.moment_on_b;
      // Contact bookkeeping: continue the open interval, bridge a short gap, or start anew.
      const bool bridge =
          pair.interval >= 0 &&
          (contacts_[pair.interval].end < 0 || t - contacts_[pair.interval].end <= kContactBridge);
      if (bridge) {
        contacts_[pair.interval].end = -1.0;
      } else {
        contacts_.push_back({pair.a, pair.b, t, -1.0});
        pair.interval = static_cast<int>(contacts_.size()) - 1;
      }
    } else if (pair.interval >= 0 && contacts_[pair.interval].end < 0) {
      contacts_[pair.interval].end = t;
    }
  }
  if (contact_this_step_) {
    for (std::size_t i = 0; i < states_.size(); ++i) {
      if (bodies_[i]->fixed || collision_force_[i].isZero(0.0)) continue;
      outcomes_[i].contact = true;
      if (at_rest_[i]) wake(owner_[i]);  // struck while at rest: it moves again
    }
  }
  return true;
}

void Engine::wake(int vehicle) {
  for (std::size_t i = 0; i < states_.size(); ++i) {
    if (owner_[i] != vehicle || !at_rest_[i]) continue;
    at_rest_[i] = false;
    outcomes_[i].at_rest = false;
  }
}

// The collision impulse of the step (tire forces excluded), in earth and in vehicle axes.
void Engine::record_impulses(double dt) {
  if (!contact_this_step_) return;
  for (std::size_t i = 0; i < states_.size(); ++i) {
    if (bodies_[i]->fixed || collision_force_[i].isZero(0.0)) continue;
    outcomes_[i].impulse += collision_force_[i] * dt;
    const double c = std::cos(states_[i].heading);
    const double s = std::sin(states_[i].heading);
    outcomes_[i].impulse_body += Vec2(c * collision_force_[i].x() + s * collision_force_[i].y(),
                                      -s * collision_force_[i].x() + c * collision_force_[i].y()) *
                                 dt;
  }
}

// Splits the work of the interface forces over the step into crush, restitution and friction.
// With the semi-implicit step the kinetic-energy change of a body under a force F at a point
// (held over the step) is exactly F . v_mid dt, where v_mid is the point's velocity from the
// mean of the start and end CG velocity and yaw rate; so this bookkeeping balances the
// kinetic energy lost to round-off.
void Engine::account_collision_work(double dt) {
  for (const PairState& pair : pairs_) {
    if (!pair.in_contact) continue;
    const VehicleState& a0 = previous_states_[pair.a];
    const VehicleState& a1 = states_[pair.a];
    const VehicleState& b0 = previous_states_[pair.b];
    const VehicleState& b1 = states_[pair.b];
    const BodyPose mean_a{a0.position, a0.heading, 0.5 * (a0.velocity + a1.velocity),
                          0.5 * (a0.yaw_rate + a1.yaw_rate)};
    const BodyPose mean_b{b0.position, b0.heading, 0.5 * (b0.velocity + b1.velocity),
                          0.5 * (b0.yaw_rate + b1.yaw_rate)};
    for (int i = 0; i < pair.force.point_count; ++i) {
      const ContactPoint& point = pair.workspace.points[i];
      const Vec2 relative =
          mean_a.point_velocity(point.position) - mean_b.point_velocity(point.position);
      const double normal_work = point.normal_force.dot(relative) * dt;
      if (normal_work < 0.0) {
        energy_.crush -= normal_work;
      } else {
        energy_.restitution += normal_work;
      }
      energy_.friction -= point.friction_force.dot(relative) * dt;
    }
  }
}

void Engine::compute_tire_forces(double t, double dt) {
  for (std::size_t i = 0; i < states_.size(); ++i) {
    force_[i].setZero();
    moment_[i] = 0.0;
    if (bodies_[i]->fixed) continue;
    // Wheels of a vehicle at rest are evaluated too, so that the records show its real contact
    // points and friction and zero force, not the stale forces of its last moving step (or, when
    // parked from the start, no wheel data at all). At rest the velocity is exactly zero, so
    // the tires give no force; the totals and wheel forces are cleared to make that explicit.
    tire_forces(i, t, dt);
    if (at_rest_[i]) {
      force_[i].setZero();
      moment_[i] = 0.0;
      for (WheelState& wheel : wheels_[i]) {
        wheel.slip_angle = 0.0;
        wheel.longitudinal_force = 0.0;
        wheel.lateral_force = 0.0;
      }
    }
  }
}

// The steer degree of freedom becomes free as its mode says (design note C2), at the angle the
// steer table gives at that moment and with zero rate.
void Engine::update_steering_modes(double t) {
  for (int i = 0; i < vehicle_count_; ++i) {
    const Vehicle& vehicle = scenario_.vehicles[i];
    SteeringState& steering = steering_[i];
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
        release = outcomes_[i].contact;
        break;
    }
    if (!release) continue;
    steering.free = true;
    steering.angle = table.empty() ? 0.0 : table.at(t);
    steering.rate = 0.0;
    outcomes_[i].steering_free_from = t;
  }
}

// Opens an impulsive constraint's window at its start time (or at the first contact of its
// two vehicles, or of its vehicle for a point fixed in space), recording the material points
// that coincide at that instant, and closes it at the end of the window.
void Engine::update_constraint_windows(double t) {
  any_constraint_open_ = false;
  for (std::size_t k = 0; k < constraints_.size(); ++k) {
    ConstraintState& c = constraints_[k];
    ConstraintOutcome& outcome = constraint_outcomes_[k];
    if (c.done) continue;
    if (c.open && t >= c.close_time - kTimeTolerance) {
      c.open = false;
      c.done = true;
      outcome.closed_at = t;
      continue;
    }
    if (!c.open) {
      bool due = false;
      if (c.spec->start) {
        due = t >= *c.spec->start - kTimeTolerance;
      } else {
        for (const PairState& pair : pairs_) {
          const bool has_a = pair.a == c.a || pair.b == c.a;
          const bool has_b = c.b < 0 || pair.a == c.b || pair.b == c.b;
          due = due || (pair.in_contact && has_a && has_b);
        }
      }
      if (!due) continue;
      c.open = true;
      c.close_time = t + c.spec->duration;
      c.linear_active = c.spec->max_impulse > 0;
      c.angular_active = c.spec->max_angular_impulse > 0;
      const JointBody a = joint_body(c.a);
      const Vec2 earth = body_point(a, c.spec->point);
      c.point_a = c.spec->point;
      if (c.b >= 0) {
        const VehicleState& sb = states_[c.b];
        const Vec2 rel = earth - sb.position;
        const double cb = std::cos(sb.heading);
        const double sn = std::sin(sb.heading);
        c.point_b = {cb * rel.x() + sn * rel.y(), -sn * rel.x() + cb * rel.y()};
        c.heading_offset = states_[c.a].heading - sb.heading;
        wake(owner_[c.b]);
      } else {
        c.point_b = earth;
        c.heading_offset = states_[c.a].heading;
      }
      wake(owner_[c.a]);
      outcome.opened = true;
      outcome.opened_at = t;
    }
    any_constraint_open_ = true;
  }
}

// The seed's spring coupling of the hitch (EngineOptions::Hitch::Spring): F = -k d - c d' on
// the tractor at the midpoint of the two hitch points, the negative on the trailer.
void Engine::hitch_springs() {
  for (const HitchState& hitch : hitches_) {
    const JointBody a = joint_body(hitch.tractor);
    const JointBody b = joint_body(hitch.trailer);
    const Vec2 pa = body_point(a, hitch.tractor_point);
    const Vec2 pb = body_point(b, hitch.trailer_point);
    const Vec2 mid = 0.5 * (pa + pb);
    const Vec2 gap_rate = point_velocity(a, pa) - point_velocity(b, pb);
    const Vec2 force = -hitch.spring_stiffness * (pa - pb) - hitch.spring_damping * gap_rate;
    force_[hitch.tractor] += force;
    moment_[hitch.tractor] += cross(mid - states_[hitch.tractor].position, force);
    force_[hitch.trailer] -= force;
    moment_[hitch.trailer] -= cross(mid - states_[hitch.trailer].position, force);
  }
}

// Semi-implicit (symplectic) Euler: velocities from the forces at the start of the step, then
// the joint impulses, then positions from the new velocities. One force evaluation per step,
// first-order accurate, and it conserves the linear and angular momentum of a pair of bodies
// exactly under equal and opposite forces (and impulses) applied at the same earth point (see
// core/engine.md).
void Engine::integrate(double dt) {
  // Without joints each body moves on at once (one pass, as the plain model always did).
  const bool joints = !hitches_.empty() || any_constraint_open_;
  for (std::size_t i = 0; i < states_.size(); ++i) {
    previous_states_[i] = states_[i];
    const Vehicle& vehicle = *bodies_[i];
    if (at_rest_[i] || vehicle.fixed) continue;
    VehicleState& state = states_[i];
    const Vec2 force = force_[i] + collision_force_[i];
    const double moment = moment_[i] + collision_moment_[i];
    state.velocity += force * (dt / vehicle.mass);
    state.yaw_rate += moment * (dt / vehicle.yaw_inertia);
    if (joints) continue;
    state.position += state.velocity * dt;
    state.heading += state.yaw_rate * dt;
    outcomes_[i].path_length += state.velocity.norm() * dt;
  }
  if (joints) {
    solve_joints(dt);
    for (std::size_t i = 0; i < states_.size(); ++i) {
      if (at_rest_[i] || bodies_[i]->fixed) continue;
      VehicleState& state = states_[i];
      state.position += state.velocity * dt;
      state.heading += state.yaw_rate * dt;
      outcomes_[i].path_length += state.velocity.norm() * dt;
    }
  }
  if (any_steering_) update_steering(dt);
  if (any_weight_transfer_) update_pitch(dt);
}

// The joints of the step as sequential impulses (joints.h): each hitch an exact point
// constraint (its drift corrected by a fraction kHitchDriftCorrection of the gap per step) and a
// Coulomb articulation friction; each open impulsive constraint a soft point and/or angular
// constraint. One pass is exact for a single joint; several joints are iterated.
void Engine::solve_joints(double dt) {
  constexpr double kHitchDriftCorrection = 0.5;  // of the hitch gap closed per step
  constexpr int kJointIterations = 12;
  int active = 0;
  for (const HitchState& hitch : hitches_) {
    active += options_.hitch == EngineOptions::Hitch::Constraint ? 1 : 0;
    active += hitch.spec->articulation_friction > 0 ? 1 : 0;
    const double gamma = states_[hitch.tractor].heading - states_[hitch.trailer].heading;
    active += std::abs(gamma) > hitch.spec->stop_start ? 1 : 0;
  }
  for (const ConstraintState& c : constraints_) {
    if (!c.open) continue;
    active += (c.linear_active ? 1 : 0) + (c.angular_active ? 1 : 0);
  }
  if (active == 0) return;
  const int iterations = active > 1 ? kJointIterations : 1;

  // Per-step joint data at the start-of-step positions (the positions do not move here).
  for (HitchState& hitch : hitches_) {
    const JointBody a = joint_body(hitch.tractor);
    const JointBody b = joint_body(hitch.trailer);
    const Vec2 pa = body_point(a, hitch.tractor_point);
    const Vec2 pb = body_point(b, hitch.trailer_point);
    hitch.step_point = 0.5 * (pa + pb);
    hitch.step_bias = (kHitchDriftCorrection / dt) * (pa - pb);
    const bool movable = a.movable() || b.movable();  // both at rest: nothing to solve
    hitch.step_mass_inverse =
        movable ? Eigen::Matrix2d(point_mass_matrix(a, b, hitch.step_point).inverse())
                : Eigen::Matrix2d::Zero();
    hitch.step_friction = 0.0;
    hitch.step_impulse.setZero();
    // Articulation stops (m-smac cards 22/23): beyond stop_start a moment rising linearly to
    // stop_moment at stop_end, and at the same rate beyond, pushes the articulation back. Solved
    // as an implicit one-sided torsional spring, stable for any trailer inertia.
    const double gamma = states_[hitch.tractor].heading - states_[hitch.trailer].heading;
    const double excess = std::abs(gamma) - hitch.spec->stop_start;
    hitch.step_stop = 0.0;
    hitch.step_stop_excess = excess > 0.0 ? std::copysign(excess, gamma) : 0.0;
    const Softness stop = spring_damper_softness(hitch.stop_rate, 0.0, dt);
    hitch.step_stop_gamma = stop.gamma;
    hitch.step_stop_bias_rate = stop.bias_rate;
  }
  for (ConstraintState& c : constraints_) {
    if (!c.open) continue;
    const JointBody a = joint_body(c.a);
    const JointBody b = joint_body(c.b);
    const Vec2 pa = body_point(a, c.point_a);
    const Vec2 pb = c.b >= 0 ? body_point(b, c.point_b) : c.point_b;
    c.step_point = 0.5 * (pa + pb);
    c.step_gap = pa - pb;
    const Softness linear = spring_damper_softness(c.spec->stiffness, c.spec->damping, dt);
    c.step_gamma = linear.gamma;
    c.step_bias = linear.bias_rate * c.step_gap;
    c.step_mass_inverse =
        (point_mass_matrix(a, b, c.step_point) + linear.gamma * Eigen::Matrix2d::Identity())
            .inverse();
    const Softness angular =
        spring_damper_softness(c.spec->angular_stiffness, c.spec->angular_damping, dt);
    const double heading_b = c.b >= 0 ? states_[c.b].heading : 0.0;
    c.step_angular_gamma = angular.gamma;
    c.step_angular_bias = angular.bias_rate * (states_[c.a].heading - heading_b - c.heading_offset);
    c.step_angular_mass = a.inverse_inertia + b.inverse_inertia + angular.gamma;
    c.step_impulse.setZero();
    c.step_angular = 0.0;
    // Relative velocities at the start of the step (before the forces too): the work booked as
    // P . (c_start + c_end) / 2 then closes the energy balance exactly together with the
    // collision work, which is booked with the start and end velocities as well
    // (account_collision_work).
    const auto start_velocity = [&](int body, const Vec2& p) -> Vec2 {
      if (body < 0) return Vec2::Zero();
      const VehicleState& s0 = previous_states_[body];
      return s0.velocity + s0.yaw_rate * perp(p - s0.position);
    };
    c.step_rate_before = start_velocity(c.a, c.step_point) - start_velocity(c.b, c.step_point);
    c.step_angular_rate_before =
        previous_states_[c.a].yaw_rate - (c.b >= 0 ? previous_states_[c.b].yaw_rate : 0.0);
  }

  for (int iteration = 0; iteration < iterations; ++iteration) {
    for (HitchState& hitch : hitches_) {
      const JointBody a = joint_body(hitch.tractor);
      const JointBody b = joint_body(hitch.trailer);
      const double friction = hitch.spec->articulation_friction;
      if (friction > 0 && (a.movable() || b.movable())) {
        // Coulomb: the angular impulse that stops the relative rotation, within +-NF dt.
        const double relative_rate = *a.yaw_rate - *b.yaw_rate;
        const double impulse = -relative_rate / (a.inverse_inertia + b.inverse_inertia);
        const double limit = friction * dt;
        const double total = std::clamp(hitch.step_friction + impulse, -limit, limit);
        apply_angular_impulse(a, b, total - hitch.step_friction);
        hitch.step_friction = total;
      }
      if (hitch.step_stop_excess != 0.0 && (a.movable() || b.movable())) {
        const double relative_rate = *a.yaw_rate - *b.yaw_rate;
        const double impulse =
            -(relative_rate + hitch.step_stop_bias_rate * hitch.step_stop_excess +
              hitch.step_stop_gamma * hitch.step_stop) /
            (a.inverse_inertia + b.inverse_inertia + hitch.step_stop_gamma);
        // A stop only pushes back: its accumulated impulse opposes the excess.
        double total = hitch.step_stop + impulse;
        total = hitch.step_stop_excess > 0.0 ? std::min(total, 0.0) : std::max(total, 0.0);
        apply_angular_impulse(a, b, total - hitch.step_stop);
        hitch.step_stop = total;
      }
      if (options_.hitch != EngineOptions::Hitch::Constraint || !(a.movable() || b.movable())) {
        continue;
      }
      const Vec2 pa = body_point(a, hitch.tractor_point);
      const Vec2 pb = body_point(b, hitch.trailer_point);
      const Vec2 gap_rate = point_velocity(a, pa) - point_velocity(b, pb);
      const Vec2 impulse = -hitch.step_mass_inverse * (gap_rate + hitch.step_bias);
      apply_point_impulse(a, b, hitch.step_point, impulse);
      hitch.step_impulse += impulse;
    }
    for (ConstraintState& c : constraints_) {
      if (!c.open) continue;
      const JointBody a = joint_body(c.a);
      const JointBody b = joint_body(c.b);
      if (c.linear_active) {
        const Vec2 pa = body_point(a, c.point_a);
        const Vec2 pb = c.b >= 0 ? body_point(b, c.point_b) : c.point_b;
        const Vec2 gap_rate = point_velocity(a, pa) - point_velocity(b, pb);
        const Vec2 impulse =
            -c.step_mass_inverse * (gap_rate + c.step_bias + c.step_gamma * c.step_impulse);
        apply_point_impulse(a, b, c.step_point, impulse);
        c.step_impulse += impulse;
      }
      if (c.angular_active) {
        const double rate = *a.yaw_rate - (c.b >= 0 ? *b.yaw_rate : 0.0);
        const double impulse =
            -(rate + c.step_angular_bias + c.step_angular_gamma * c.step_angular) /
            c.step_angular_mass;
        apply_angular_impulse(a, b, impulse);
        c.step_angular += impulse;
      }
    }
  }

  // Capacities: a constraint that would exceed its maximum impulse delivers what is left of it
  // (the excess of the step impulse is taken back, exactly, since velocities are linear in the
  // impulses) and then releases.
  for (std::size_t k = 0; k < constraints_.size(); ++k) {
    ConstraintState& c = constraints_[k];
    if (!c.open) continue;
    ConstraintOutcome& outcome = constraint_outcomes_[k];
    const JointBody a = joint_body(c.a);
    const JointBody b = joint_body(c.b);
    if (c.linear_active) {
      const double magnitude = c.step_impulse.norm();
      const double left = c.spec->max_impulse - outcome.linear_impulse;
      if (magnitude >= left) {
        const Vec2 excess = c.step_impulse * (1.0 - left / magnitude);
        apply_point_impulse(a, b, c.step_point, -excess);
        c.step_impulse -= excess;
        c.linear_active = false;
        outcome.released = true;
      }
      outcome.linear_impulse += c.step_impulse.norm();
    }
    if (c.angular_active) {
      const double magnitude = std::abs(c.step_angular);
      const double left = c.spec->max_angular_impulse - outcome.angular_impulse;
      if (magnitude >= left) {
        const double excess = c.step_angular * (1.0 - left / magnitude);
        apply_angular_impulse(a, b, -excess);
        c.step_angular -= excess;
        c.angular_active = false;
        outcome.released = true;
      }
      outcome.angular_impulse += std::abs(c.step_angular);
    }
    // Work of the step's impulses, from the relative velocities at the start and at the end.
    const Vec2 rate_after = point_velocity(a, c.step_point) - point_velocity(b, c.step_point);
    const double angular_rate_after = *a.yaw_rate - (c.b >= 0 ? *b.yaw_rate : 0.0);
    const double work = c.step_impulse.dot(0.5 * (c.step_rate_before + rate_after)) +
                        c.step_angular * 0.5 * (c.step_angular_rate_before + angular_rate_after);
    outcome.work += work;
    energy_.constraint -= work;
    // The constraint's impulse is part of the collision between the two vehicles: it counts in
    // their delta-V and PDOF.
    const bool acted = !c.step_impulse.isZero(0.0) || c.step_angular != 0.0;
    record_joint_impulse(c.a, c.step_impulse, acted);
    if (c.b >= 0) record_joint_impulse(c.b, -c.step_impulse, acted);
    if (!c.linear_active && !c.angular_active) {
      c.open = false;
      c.done = true;
      outcome.closed_at = previous_time_ + dt;
    }
  }
}

void Engine::record_joint_impulse(int body, const Vec2& impulse, bool acted) {
  if (!acted) return;
  outcomes_[body].impulse += impulse;
  const double c = std::cos(previous_states_[body].heading);
  const double s = std::sin(previous_states_[body].heading);
  outcomes_[body].impulse_body +=
      Vec2(c * impulse.x() + s * impulse.y(), -s * impulse.x() + c * impulse.y());
  outcomes_[body].contact = true;
  if (any_weight_transfer_ && body < vehicle_count_) pitch_[body].joint_impulse += impulse;
}

// The free steering (design note C2): I_s delta'' = -t_p (F_s,LF + F_s,RF) with Coulomb
// friction solved implicitly (the wheels stay put while the aligning torque is below the
// friction torque) and inelastic stops at +-max_angle.
void Engine::update_steering(double dt) {
  for (int i = 0; i < vehicle_count_; ++i) {
    SteeringState& steering = steering_[i];
    if (!steering.free || at_rest_[i]) continue;
    const SteeringSystem& system = scenario_.vehicles[i].steering;
    // The pneumatic trail lies behind the contact centre in the direction the wheel rolls, so
    // a wheel rolling backwards has it ahead: the torque of its side force changes sign.
    // The wheel's rolling velocity from the state its tire forces were computed with (the start
    // of the step): u_w = (u - r y_w) cos(delta) + (v + r x_w) sin(delta).
    const VehicleState& state = previous_states_[i];
    const double u = state.forward_velocity();
    const double v = state.lateral_velocity();
    double aligning = 0.0;
    for (const int w : {static_cast<int>(Wheel::LF), static_cast<int>(Wheel::RF)}) {
      const Vec2& offset = tires_[i].offset[w];
      const double steer = wheels_[i][w].steer;
      const double rolling_velocity = (u - state.yaw_rate * offset.y()) * std::cos(steer) +
                                      (v + state.yaw_rate * offset.x()) * std::sin(steer);
      const double rolling = rolling_velocity < 0.0 ? -1.0 : 1.0;
      aligning -= system.pneumatic_trail * rolling * wheels_[i][w].lateral_force;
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
void Engine::update_pitch(double dt) {
  for (int i = 0; i < vehicle_count_; ++i) {
    const Vehicle& vehicle = scenario_.vehicles[i];
    if (!vehicle.weight_transfer.enabled) continue;
    const WeightTransfer& model = vehicle.weight_transfer;
    PitchState& pitch = pitch_[i];
    const double heading = previous_states_[i].heading;
    // The collision force and an impulsive constraint's impulse of the step, as a force.
    const Vec2 force = collision_force_[i] + pitch.joint_impulse / dt;
    pitch.joint_impulse.setZero();
    const double longitudinal = force.x() * std::cos(heading) + force.y() * std::sin(heading);
    const double omega = 2.0 * kPi * model.frequency;
    const double drive = -longitudinal * model.arm;
    pitch.q_rate +=
        (drive - 2.0 * model.damping_ratio * omega * pitch.q_rate - omega * omega * pitch.q) * dt;
    pitch.q += pitch.q_rate * dt;
    const TireSet& tires = tires_[i];
    const double front = tires.load[0] + tires.load[1];
    const double rear = tires.load[2] + tires.load[3];
    const double transfer =
        (omega * omega * pitch.q + 2.0 * model.damping_ratio * omega * pitch.q_rate) /
        vehicle.geometry.wheelbase;
    pitch.transfer = std::clamp(transfer, -front, rear);  // no axle below zero load
  }
}

void Engine::track_articulation(double t) {
  for (std::size_t k = 0; k < hitches_.size(); ++k) {
    const HitchState& hitch = hitches_[k];
    TrailerOutcome& outcome = trailer_outcomes_[k];
    const double gamma = states_[hitch.tractor].heading - states_[hitch.trailer].heading;
    outcome.max_articulation = std::max(outcome.max_articulation, std::abs(gamma));
    const JointBody a = joint_body(hitch.tractor);
    const JointBody b = joint_body(hitch.trailer);
    const double gap =
        (body_point(a, hitch.tractor_point) - body_point(b, hitch.trailer_point)).norm();
    outcome.max_hitch_gap = std::max(outcome.max_hitch_gap, gap);
    if (!outcome.jackknifed && std::abs(gamma) > hitch.spec->jackknife_angle) {
      outcome.jackknifed = true;
      outcome.jackknife_time = t;
      std::ostringstream note;
      note << scenario_.vehicles[hitch.tractor].id << ": jackknife at t = " << t
           << " s (articulation " << gamma * kRadToDeg << " deg beyond the limit of "
           << hitch.spec->jackknife_angle * kRadToDeg
           << " deg); tractor-trailer contact is not modelled";
      warnings_.push_back(note.str());
    }
  }
}

// An open impulsive constraint keeps its vehicles awake.
bool Engine::constraint_holds(int body) const {
  for (const ConstraintState& c : constraints_) {
    if (c.open && (owner_[c.a] == owner_[body] || (c.b >= 0 && owner_[c.b] == owner_[body]))) {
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
void Engine::update_rest(double t) {
  const std::size_t n = states_.size();
  if (!contact_this_step_ && hitches_.empty() && constraints_.empty()) {
    // The plain model without contact: every body is its own group.
    for (std::size_t i = 0; i < n; ++i) {
      if (!at_rest_[i] && (bodies_[i]->fixed || below_rest_thresholds(states_[i]))) {
        bring_to_rest(i, t);
      }
    }
    return;
  }
  for (std::size_t i = 0; i < n; ++i) rest_group_[i] = owner_[i];
  bool merged = contact_this_step_;  // without contact the groups are the vehicles
  while (merged) {
    merged = false;
    for (const PairState& pair : pairs_) {
      if (!pair.in_contact) continue;
      const int low = std::min(rest_group_[pair.a], rest_group_[pair.b]);
      const int high = std::max(rest_group_[pair.a], rest_group_[pair.b]);
      if (low == high) continue;
      for (std::size_t i = 0; i < n; ++i) {
        if (rest_group_[i] == high) rest_group_[i] = low;
      }
      merged = true;
    }
  }
  for (std::size_t g = 0; g < n; ++g) {
    bool rest = true;
    bool any_moving = false;
    for (std::size_t i = 0; i < n; ++i) {
      if (rest_group_[i] != static_cast<int>(g) || at_rest_[i]) continue;
      any_moving = true;
      bool slow = below_rest_thresholds(states_[i]);
      if (slow && !collision_force_[i].isZero(0.0)) {
        // Pushed: at rest only when its tires can hold the contact force and moment without
        // sliding (a static equilibrium); a body passing through zero velocity at the height of
        // a collision, under more force than its tires can take, is not at rest.
        double grip = 0.0;         // N, friction force the tires can develop
        double grip_moment = 0.0;  // N m, friction moment about the CG
        for (int w = tires_[i].first_wheel; w < kWheelCount; ++w) {
          const double available = wheels_[i][w].friction * wheels_[i][w].load;
          grip += available;
          grip_moment += available * tires_[i].offset[w].norm();
        }
        slow = collision_force_[i].norm() <= grip && std::abs(collision_moment_[i]) <= grip_moment;
      }
      rest = rest && (bodies_[i]->fixed || slow);
    }
    if (!any_moving || !rest) continue;
    bool held = false;
    for (std::size_t i = 0; i < n && !constraints_.empty(); ++i) {
      held =
          held || (rest_group_[i] == static_cast<int>(g) && constraint_holds(static_cast<int>(i)));
    }
    if (held) continue;
    for (std::size_t i = 0; i < n; ++i) {
      if (rest_group_[i] == static_cast<int>(g) && !at_rest_[i]) bring_to_rest(i, t);
    }
  }
}

bool Engine::below_rest_thresholds(const VehicleState& state) const {
  const SimulationSettings& sim = scenario_.simulation;
  return state.speed() < sim.rest_speed && std::abs(state.yaw_rate) < sim.rest_yaw_rate;
}

void Engine::bring_to_rest(std::size_t body, double t) {
  at_rest_[body] = true;
  states_[body].velocity.setZero();
  states_[body].yaw_rate = 0.0;
  outcomes_[body].at_rest = true;
  outcomes_[body].rest_time = t;
}

// Phase-dependent step (SMAC's DTTRAJ / DTCOLL / DTCOLT): the collision step while any pair is
// in contact or close enough to touch within a trajectory step; the separation step for
// separation_window after a contact ends; the trajectory step otherwise.
double Engine::choose_step(double t) const {
  const SimulationSettings& sim = scenario_.simulation;
  // An open impulsive constraint acts at the collision step (SMAC-87: TSBEG switches to DTCOLL).
  if (any_constraint_open_) return sim.dt_collision;
  for (const PairState& pair : pairs_) {
    if (pair.in_contact) return sim.dt_collision;
    const VehicleState& sa = states_[pair.a];
    const VehicleState& sb = states_[pair.b];
    const Periphery& a = peripheries_[pair.a];
    const Periphery& b = peripheries_[pair.b];
    if (pair.touched) continue;
    // Approach: the outlines could meet within the next trajectory step (closing speed bounded
    // by the CG speeds and the yaw rates times the outline radii).
    const double radius_a = std::hypot(std::max(a.cg_to_front, a.cg_to_rear), a.half_width);
    const double radius_b = std::hypot(std::max(b.cg_to_front, b.cg_to_rear), b.half_width);
    const double closing = (sa.velocity - sb.velocity).norm() + std::abs(sa.yaw_rate) * radius_a +
                           std::abs(sb.yaw_rate) * radius_b;
    if (outline_gap(a, sa.position, sa.heading, b, sb.position, sb.heading) <
        closing * sim.dt_trajectory * 1.5)
      return sim.dt_collision;
  }
  if (t < last_contact_end_ + sim.separation_window - kTimeTolerance) return sim.dt_separation;
  return sim.dt_trajectory;
}

void Engine::notify(double t, double dt) const {
  if (observer_ == nullptr) return;
  StepRecord record;
  record.time = t;
  record.dt = dt;
  record.phase = phase_;
  record.states = &states_;
  record.wheels = &wheels_;
  record.at_rest = &at_rest_;
  record.collision_force = &collision_force_;
  record.collision_moment = &collision_moment_;
  record.peripheries = &peripheries_;
  record.contact = contact_this_step_;
  record.vehicle_count = vehicle_count_;
  record.trailer_body = &trailer_body_;
  observer_->record(record);
}

SimulationResult Engine::run() {
  const SimulationSettings& sim = scenario_.simulation;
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
  update_rest(t);
  while (true) {
    apply_due_changes(t);
    if (t >= sim.max_time - kTimeTolerance) break;
    // Contact first: a contact found now (a side-slap, say) gets the collision step at once.
    if (!pairs_.empty() && !collision_forces(t, &result.message)) {
      result.status = RunStatus::InvalidInput;
      result.end_time = t;
      return result;
    }
    if (!constraints_.empty()) update_constraint_windows(t);
    if (any_steering_) update_steering_modes(t);
    // The primary collision is over once no contact has begun for separation_window after
    // the last one ended; a later contact is a secondary collision (e.g. in the run-out).
    if (!primary_over_ && !contact_this_step_ &&
        t > last_contact_end_ + sim.separation_window + kTimeTolerance) {
      primary_over_ = std::isfinite(last_contact_end_);
    }
    // A contact that ended at the start of this step: record the separation state.
    if (was_in_contact && !contact_this_step_) {
      last_contact_end_ = t;
      for (std::size_t i = 0; i < states_.size(); ++i) {
        if (!outcomes_[i].contact) continue;
        outcomes_[i].last_contact = {true, t, states_[i]};
        if (!primary_over_) outcomes_[i].primary_separation = outcomes_[i].last_contact;
      }
    }
    const double nominal_dt = choose_step(t);
    if (nominal_dt != segment_dt) {
      segment_start = t;
      segment_steps = 0;
      segment_dt = nominal_dt;
    }
    const double event_time = std::min(next_change_time(t), sim.max_time);
    double dt = nominal_dt;
    bool truncated = false;
    if (event_time - t < nominal_dt - kTimeTolerance) {
      dt = event_time - t;
      truncated = true;
    }
    compute_tire_forces(t, dt);
    if (!hitches_.empty() && options_.hitch == EngineOptions::Hitch::Spring) hitch_springs();
    record_impulses(dt);
    was_in_contact = contact_this_step_;
    // Separation is the window after the end of a contact, whatever the step.
    const bool in_separation_window =
        t >= last_contact_end_ && t < last_contact_end_ + sim.separation_window - kTimeTolerance;
    phase_ = contact_this_step_     ? Phase::Collision
             : in_separation_window ? Phase::Separation
                                    : Phase::Trajectory;
    if (all_at_rest() && !contact_this_step_) break;
    notify(t, last_dt);
    previous_time_ = t;
    integrate(dt);
    if (contact_this_step_) account_collision_work(dt);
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
    if (!hitches_.empty()) track_articulation(t);
    if (!check_numerics(t, &result.message)) {
      result.status = RunStatus::NumericalFailure;
      result.end_time = t;
      return result;
    }
    update_rest(t);
  }

  // A contact still open at the end: separation is the end state.
  if (was_in_contact) {
    for (std::size_t i = 0; i < states_.size(); ++i) {
      if (!outcomes_[i].contact) continue;
      outcomes_[i].last_contact = {true, t, states_[i]};
      if (!primary_over_) outcomes_[i].primary_separation = outcomes_[i].last_contact;
    }
    warnings_.push_back("the vehicles were still in contact at the end of the run");
  }
  // Final record: the end state with the forces acting on it.
  if (observer_ != nullptr) {
    for (std::size_t i = 0; i < states_.size(); ++i) {
      collision_force_[i].setZero();
      collision_moment_[i] = 0.0;
    }
    contact_this_step_ = false;
    compute_tire_forces(t, last_dt > 0 ? last_dt : sim.dt_trajectory);
    notify(t, last_dt);
  }
  result.status = RunStatus::Completed;
  result.end_time = t;
  finish(&result);
  return result;
}

void Engine::finish(SimulationResult* result) {
  for (ContactInterval& contact : contacts_) {
    if (contact.end < 0) contact.end = result->end_time;
  }
  for (std::size_t i = 0; i < states_.size(); ++i) {
    VehicleOutcome& outcome = outcomes_[i];
    outcome.final_state = states_[i];
    if (!outcome.at_rest) outcome.rest_time = result->end_time;
    const Vehicle& vehicle = *bodies_[i];
    if (!vehicle.fixed && outcome.contact) {
      outcome.delta_v = outcome.impulse.norm() / vehicle.mass;
      // CRASH sense: the direction the force comes from, 0 = from ahead, + clockwise.
      outcome.pdof = std::atan2(-outcome.impulse_body.y(), -outcome.impulse_body.x());
    }
    if (!peripheries_.empty()) {
      for (int side = 0; side < 4; ++side) {
        outcome.crush[side] =
            summarise_side(peripheries_[i], static_cast<Side>(side), vehicle.geometry);
      }
    }
  }
  for (int i = 0; i < vehicle_count_; ++i) {
    const Vehicle& vehicle = scenario_.vehicles[i];
    const TimeTable& table = vehicle.controls.steer;
    outcomes_[i].final_steer =
        steering_[i].free ? steering_[i].angle : (table.empty() ? 0.0 : table.at(result->end_time));
  }
  for (std::size_t k = 0; k < hitches_.size(); ++k) {
    TrailerOutcome& trailer = trailer_outcomes_[k];
    trailer.body = outcomes_[hitches_[k].trailer];
    trailer.articulation =
        states_[hitches_[k].tractor].heading - states_[hitches_[k].trailer].heading;
  }
  for (std::size_t k = 0; k < constraints_.size(); ++k) {
    if (constraints_[k].open) constraint_outcomes_[k].closed_at = result->end_time;
  }
  result->vehicles.assign(outcomes_.begin(), outcomes_.begin() + vehicle_count_);
  result->trailers = trailer_outcomes_;
  result->constraints = constraint_outcomes_;
  result->contact = !contacts_.empty();
  result->contacts = contacts_;
  result->energy = energy_;
  result->peripheries = peripheries_;
  result->warnings = warnings_;
}

bool Engine::check_numerics(double t, std::string* message) const {
  double energy = 0;
  for (std::size_t i = 0; i < states_.size(); ++i) {
    const VehicleState& s = states_[i];
    const bool finite = std::isfinite(s.position.x()) && std::isfinite(s.position.y()) &&
                        std::isfinite(s.heading) && std::isfinite(s.velocity.x()) &&
                        std::isfinite(s.velocity.y()) && std::isfinite(s.yaw_rate);
    const bool runaway =
        finite && (s.speed() > kRunawaySpeed || std::abs(s.yaw_rate) > kRunawayYawRate);
    if (!finite || runaway) {
      std::ostringstream out;
      out << "vehicle " << bodies_[i]->id;
      if (!finite) {
        out << ": state is not a finite number at t = " << t << " s";
      } else {
        out << ": runaway at t = " << t << " s (speed " << s.speed() << " m/s, yaw rate "
            << s.yaw_rate * kRadToDeg << " deg/s)";
      }
      *message = out.str();
      return false;
    }
    energy += kinetic_energy(*bodies_[i], s);
  }
  if (energy > energy_limit_) {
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
  if (!problems.empty()) {
    SimulationResult result;
    result.status = RunStatus::InvalidInput;
    result.message = join_problems(problems);
    return result;
  }
  Engine engine(scenario, observer, options);
  return engine.run();
}

}  // namespace smacfit
