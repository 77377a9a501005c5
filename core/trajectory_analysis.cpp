// Impact-to-rest analysis by shooting with the trajectory engine (design note D8 steps 1-2).
// Tags [P] [D] [I] are the design note's provenance tags; "[ours]" marks our own choices, each
// with its reason (core/crash3.md lists them).
#include "core/trajectory_analysis.h"

#include <Eigen/Dense>
#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

#include "core/planar.h"
#include "core/units.h"

namespace smacfit {

namespace {

std::string degrees(double radians, int decimals = 1) {
  return fixed_text(radians * kRadToDeg, decimals) + " deg";
}

// Time over which a brake table is averaged to give the lock fraction of the straight-rollout
// seed [ours]: the seed needs one number per wheel; a run-out to rest from the speeds of
// interest lasts a few seconds, and the shooter then uses the table exactly as the case gives it.
constexpr double kBrakeAverageTime = 2.0;  // s
constexpr int kBrakeSamples = 41;

double mean_brake(const TimeTable& table) {
  if (table.empty()) return 0.0;
  double sum = 0;
  for (int k = 0; k < kBrakeSamples; ++k) {
    const double t = kBrakeAverageTime * static_cast<double>(k) / (kBrakeSamples - 1);
    sum += std::clamp(table.at(t), 0.0, 1.0);
  }
  return sum / kBrakeSamples;
}

// Drag factor of a straight rollout as the engine applies it (design note D8 [D], extended by
// us with the engine's rolling resistance so that a free-rolling car gets a non-zero seed):
// f = sum_i (Fz_i / W) [lambda_i mu TIRMU_i + (1 - lambda_i) c_rr].
double rollout_drag_factor(const Vehicle& vehicle, double friction) {
  const auto load = static_load_fractions(vehicle.geometry);
  double drag = 0;
  for (int i = 0; i < kWheelCount; ++i) {
    const auto k = static_cast<std::size_t>(i);
    const double lock = mean_brake(vehicle.controls.brake[k]);
    drag += load[k] * (lock * friction * vehicle.tires.friction_multiplier[k] +
                       (1.0 - lock) * vehicle.tires.rolling_resistance);
  }
  return drag;
}

// Trial separation state (the unknowns of the shooter).
struct Trial {
  double speed = 0;
  double direction = 0;
  double yaw_rate = 0;
};

// Runs the one-vehicle copy with a trial separation state.
class RunOut {
 public:
  RunOut(const Scenario& scenario, int vehicle, double run_time_limit) {
    single_.name = scenario.name;
    single_.surface = scenario.surface;
    single_.simulation = scenario.simulation;
    single_.simulation.max_time = run_time_limit;
    single_.vehicles = {scenario.vehicles[static_cast<std::size_t>(vehicle)]};
    single_.start = {scenario.start[static_cast<std::size_t>(vehicle)]};
  }

  TrajectoryRun run(const Trial& trial) {
    ++count_;
    StartState& start = single_.start[0];
    start.speed = trial.speed;
    start.sideslip = wrap_angle(trial.direction - start.heading);  // velocity vs heading
    start.yaw_rate = trial.yaw_rate;
    const SimulationResult result = simulate(single_);
    TrajectoryRun out;
    out.speed = trial.speed;
    out.direction = trial.direction;
    out.yaw_rate = trial.yaw_rate;
    if (result.status != RunStatus::Completed || result.vehicles.empty()) return out;
    const VehicleOutcome& outcome = result.vehicles[0];
    out.valid = outcome.at_rest;
    out.rest_position = outcome.final_state.position;
    out.rest_heading = outcome.final_state.heading;
    out.rest_time = outcome.rest_time;
    out.path_length = outcome.path_length;
    return out;
  }

  int count() const { return count_; }

 private:
  Scenario single_;
  int count_ = 0;
};

// The shooter's view of one problem: unknowns, residual scales and the evaluation.
class Shooter {
 public:
  Shooter(RunOut* run_out, const TrajectoryAnalysis& target, const TrajectoryOptions& options,
          double position_scale, double heading_scale)
      : run_out_(run_out),
        target_(target),
        options_(options),
        position_scale_(position_scale),
        heading_scale_(heading_scale),
        unknowns_(target.heading_known ? 3 : 2) {}

  // Tolerances of a run (EDCRASH fractions with our floors).
  double position_tolerance(const TrajectoryRun& run) const {
    const TrajectoryTolerances& tol = options_.tolerances;
    return std::max(tol.position_fraction * std::max(run.path_length, chord()), tol.min_position);
  }
  double heading_tolerance() const {
    const TrajectoryTolerances& tol = options_.tolerances;
    return std::max(tol.heading_fraction * std::abs(target_.rotation), tol.min_heading);
  }

  double position_miss(const TrajectoryRun& run) const {
    return (run.rest_position - target_.rest_position).norm();
  }
  double heading_miss(const TrajectoryRun& run) const {
    return run.rest_heading - target_.rest_heading;
  }

  // Within `fraction` of the tolerances.
  bool within(const TrajectoryRun& run, double fraction) const {
    if (!run.valid) return false;
    if (position_miss(run) > fraction * position_tolerance(run)) return false;
    return !target_.heading_known || std::abs(heading_miss(run)) <= fraction * heading_tolerance();
  }

  // Normalised residuals (the merit is their squared norm).
  Eigen::VectorXd residuals(const TrajectoryRun& run) const {
    Eigen::VectorXd r(unknowns_);
    r(0) = (run.rest_position.x() - target_.rest_position.x()) / position_scale_;
    r(1) = (run.rest_position.y() - target_.rest_position.y()) / position_scale_;
    if (target_.heading_known) r(2) = heading_miss(run) / heading_scale_;
    return r;
  }

  // Damped Gauss-Newton (Levenberg-Marquardt) from `start`; returns the best run found and adds
  // the iterations taken to *iterations.
  TrajectoryRun solve(const Trial& start, int* iterations) {
    Trial trial = clamp(start);
    TrajectoryRun current = run_out_->run(trial);
    if (!current.valid) return current;
    Eigen::VectorXd r = residuals(current);
    double lambda = 1e-3;  // damping, relative to diag(J^T J)
    for (int iteration = 0; iteration < options_.max_iterations; ++iteration) {
      if (within(current, options_.target_fraction)) break;
      Eigen::MatrixXd jacobian(unknowns_, unknowns_);
      if (!jacobian_at(trial, r, &jacobian)) break;
      const Eigen::MatrixXd normal = jacobian.transpose() * jacobian;
      const Eigen::VectorXd gradient = jacobian.transpose() * r;
      bool accepted = false;
      for (int attempt = 0; attempt < 10 && !accepted; ++attempt) {
        Eigen::MatrixXd damped = normal;
        for (int k = 0; k < unknowns_; ++k) damped(k, k) += lambda * normal(k, k) + 1e-12;
        const Eigen::VectorXd step = damped.ldlt().solve(-gradient);
        const Trial next = clamp(limited_step(trial, step));
        const TrajectoryRun candidate = run_out_->run(next);
        if (candidate.valid) {
          const Eigen::VectorXd r_next = residuals(candidate);
          if (r_next.squaredNorm() < r.squaredNorm()) {
            trial = next;
            current = candidate;
            r = r_next;
            lambda = std::max(lambda / 3.0, 1e-9);
            accepted = true;
            continue;
          }
        }
        lambda *= 4.0;
      }
      ++*iterations;
      if (!accepted) break;  // no step reduces the miss: a local minimum or a discontinuity
    }
    return current;
  }

  double merit(const TrajectoryRun& run) const {
    return run.valid ? residuals(run).squaredNorm() : std::numeric_limits<double>::infinity();
  }

 private:
  double chord() const { return (target_.rest_position - target_.start_position).norm(); }

  Trial clamp(Trial trial) const {
    trial.speed = std::clamp(trial.speed, 0.0, options_.max_speed);
    trial.yaw_rate = std::clamp(trial.yaw_rate, -options_.max_yaw_rate, options_.max_yaw_rate);
    if (!target_.heading_known) trial.yaw_rate = 0.0;
    return trial;
  }

  // Forward differences [ours]: steps of about 1 % (speed, yaw rate) and 0.5 deg (direction),
  // large against the engine's round-off and rest-detection granularity (below 1 mm at the
  // default steps) and small against the scale of the nonlinearity. A step whose run does not
  // come to rest is taken backwards instead.
  bool jacobian_at(const Trial& trial, const Eigen::VectorXd& r, Eigen::MatrixXd* jacobian) {
    const std::array<double, 3> steps = {std::max(0.01 * trial.speed, 0.02), 0.5 * kDegToRad,
                                         std::max(0.01 * std::abs(trial.yaw_rate), kDegToRad)};
    for (int k = 0; k < unknowns_; ++k) {
      bool done = false;
      for (double sign : {1.0, -1.0}) {
        const double h = sign * steps[static_cast<std::size_t>(k)];
        Trial perturbed = trial;
        if (k == 0) perturbed.speed += h;
        if (k == 1) perturbed.direction += h;
        if (k == 2) perturbed.yaw_rate += h;
        if (perturbed.speed < 0) continue;
        const TrajectoryRun run = run_out_->run(perturbed);
        if (!run.valid) continue;
        jacobian->col(k) = (residuals(run) - r) / h;
        done = true;
        break;
      }
      if (!done) return false;
    }
    return true;
  }

  // Trust limits of one step [ours]: at most half the speed (or 1 m/s), 30 deg of direction and
  // half the yaw rate (or 30 deg/s); the whole step is scaled so that its direction is kept.
  Trial limited_step(const Trial& trial, const Eigen::VectorXd& step) const {
    const std::array<double, 3> limits = {
        std::max(0.5 * trial.speed, 1.0), 30.0 * kDegToRad,
        std::max(0.5 * std::abs(trial.yaw_rate), 30.0 * kDegToRad)};
    double scale = 1.0;
    for (int k = 0; k < unknowns_; ++k) {
      const double size = std::abs(step(k));
      if (size > limits[static_cast<std::size_t>(k)]) {
        scale = std::min(scale, limits[static_cast<std::size_t>(k)] / size);
      }
    }
    Trial next = trial;
    next.speed += scale * step(0);
    next.direction += scale * step(1);
    if (unknowns_ == 3) next.yaw_rate += scale * step(2);
    return next;
  }

  RunOut* run_out_;
  const TrajectoryAnalysis& target_;
  const TrajectoryOptions& options_;
  double position_scale_;
  double heading_scale_;
  int unknowns_;
};

}  // namespace

SeparationVelocity TrajectoryAnalysis::separation() const {
  SeparationVelocity out;
  out.velocity = best.speed * Rotation(best.direction).forward();
  if (heading_known) out.yaw_rate = best.yaw_rate;
  return out;
}

namespace {

// The target of the shooting from the case: start (= separation, CRASH3) and measured rest
// position and heading; false (with the message) when the vehicle, its start state or the rest
// item does not exist or the vehicle is a fixed object.
bool set_target(const Scenario& scenario, int vehicle, int rest_index,
                const TrajectoryOptions& options, TrajectoryAnalysis& out) {
  const int vehicle_count = static_cast<int>(scenario.vehicles.size());
  if (vehicle < 0 || vehicle >= vehicle_count ||
      scenario.start.size() != scenario.vehicles.size() || rest_index < 0 ||
      rest_index >= static_cast<int>(scenario.evidence.rest.size())) {
    out.message = "no such vehicle, start state or rest evidence";
    return false;
  }
  const Vehicle& car = scenario.vehicles[static_cast<std::size_t>(vehicle)];
  if (car.fixed) {
    out.message = car.id + " is a fixed object: it does not move";
    return false;
  }
  const StartState& start = scenario.start[static_cast<std::size_t>(vehicle)];
  const RestEvidence& rest = scenario.evidence.rest[static_cast<std::size_t>(rest_index)];
  out.start_position = {start.x, start.y};
  out.start_heading = start.heading;
  out.rest_position = rest.position;
  out.heading_known = rest.heading.has_value();
  out.rest_heading = rest.heading.value_or(start.heading);
  out.rotation = out.rest_heading - out.start_heading;
  out.run_time_limit = std::max(scenario.simulation.max_time, options.minimum_run_time);
  const std::string label = "evidence.rest[" + std::to_string(rest_index) + "]";
  out.notes.push_back(car.id +
                      ": run-out simulated from the start position and heading (CRASH3: "
                      "separation position and heading = impact position and heading), alone "
                      "(no other vehicle), controls as in the case");
  if (!out.heading_known) {
    out.notes.push_back(car.id + ": " + label +
                        " gives no heading: straight rollout, separation yaw rate 0, only the "
                        "rest position is matched");
  }
  return true;
}

// Seed (D8 step 1): rotating skid with the upstream departure, or a straight rollout at the
// drag the engine will apply, braked wheels plus rolling resistance.
void seed_separation(const Scenario& scenario, const Vehicle& car, TrajectoryAnalysis& out) {
  SpinOutInput seed_input;
  seed_input.separation_position = out.start_position;
  seed_input.separation_heading = out.start_heading;
  seed_input.rest_position = out.rest_position;
  seed_input.rest_heading = out.rest_heading;
  seed_input.friction = scenario.surface.friction;
  seed_input.load_fraction = static_load_fractions(car.geometry);
  out.seed = estimate_spin_out(seed_input);
  if (!out.seed.rotating) {
    out.seed_drag_factor = rollout_drag_factor(car, scenario.surface.friction);
    out.seed.drag_factor = out.seed_drag_factor;
    out.seed.speed = rollout_speed(out.seed_drag_factor, out.seed.path_length);
    out.seed.yaw_rate = 0;
    out.seed.time_to_rest = out.seed.speed > 0 ? 2.0 * out.seed.path_length / out.seed.speed : 0;
    out.seed.velocity = out.seed.speed * Rotation(out.seed.departure_direction).forward();
  }
}

// Starting points [ours]: the seed; the seed departing along the chord to rest (no upstream
// angle); and the seed with speed and yaw rate scaled by 0.6 and 1.5. The spin-out seed is an
// approximation (constant decelerations ending together); these cover the usual ways it is
// wrong, in the spirit of EDCRASH's up-to-5 trajectory runs.
std::vector<Trial> starting_points(const SpinOutEstimate& spin_out) {
  const Trial seed{spin_out.speed, spin_out.departure_direction, spin_out.yaw_rate};
  std::vector<Trial> starts = {seed};
  if (spin_out.rotating) starts.push_back({seed.speed, spin_out.chord_direction, seed.yaw_rate});
  starts.push_back({0.6 * seed.speed, seed.direction, 0.6 * seed.yaw_rate});
  starts.push_back({1.5 * seed.speed + 0.5, seed.direction, 1.5 * seed.yaw_rate});
  return starts;
}

// The misses of the best run and whether it is within the tolerances; the message says by how
// much it is not, or that no run came to rest.
void judge_best_run(const Vehicle& car, const Shooter& shooter, TrajectoryAnalysis& out) {
  out.position_tolerance = shooter.position_tolerance(out.best);
  out.heading_tolerance = shooter.heading_tolerance();
  if (!out.best.valid) {
    out.message = "no trial run of " + car.id + " came to rest within " +
                  fixed_text(out.run_time_limit, 0) + " s";
    return;
  }
  out.position_miss = shooter.position_miss(out.best);
  out.heading_miss = out.heading_known ? shooter.heading_miss(out.best) : 0.0;
  out.converged = shooter.within(out.best, 1.0);
  if (!out.converged) {
    // The misses and their tolerances are the analysis's numbers (position_miss, ...): each
    // report writes them in its own units.
    out.message = out.heading_known
                      ? "best run misses the rest position or heading by more than the tolerance"
                      : "best run misses the rest position by more than the tolerance";
  }
}

}  // namespace

TrajectoryAnalysis analyze_trajectory(const Scenario& scenario, int vehicle, int rest_index,
                                      const TrajectoryOptions& options) {
  TrajectoryAnalysis out;
  out.vehicle = vehicle;
  out.rest_evidence = rest_index;
  if (!set_target(scenario, vehicle, rest_index, options, out)) return out;
  const Vehicle& car = scenario.vehicles[static_cast<std::size_t>(vehicle)];
  seed_separation(scenario, car, out);

  // ---- Shooting (D8 step 2). Residual scales: the tolerances at the seed's path length.
  const TrajectoryTolerances& tol = options.tolerances;
  const double position_scale =
      std::max(tol.position_fraction * out.seed.path_length, tol.min_position);
  const double heading_scale =
      std::max(tol.heading_fraction * std::abs(out.rotation), tol.min_heading);
  RunOut run_out(scenario, vehicle, out.run_time_limit);
  Shooter shooter(&run_out, out, options, position_scale, heading_scale);
  // The first start that reaches the target ends the search.
  bool have_best = false;
  for (const Trial& trial : starting_points(out.seed)) {
    ++out.starts;
    const TrajectoryRun run = shooter.solve(trial, &out.iterations);
    if (!have_best || shooter.merit(run) < shooter.merit(out.best)) {
      out.best = run;
      have_best = true;
    }
    if (shooter.within(out.best, options.target_fraction)) break;
  }
  out.simulations = run_out.count();
  judge_best_run(car, shooter, out);
  return out;
}

std::string_view separation_source_name(SeparationSource source) {
  switch (source) {
    case SeparationSource::Departure:
      return "departure";
    case SeparationSource::Trajectory:
      return "trajectory";
    case SeparationSource::None:
      return "none";
  }
  return "";
}

std::vector<VehicleSeparation> estimate_separations(const Scenario& scenario,
                                                    const TrajectoryOptions& options) {
  std::vector<VehicleSeparation> out;
  const Evidence& evidence = scenario.evidence;
  for (int v = 0; v < static_cast<int>(scenario.vehicles.size()); ++v) {
    VehicleSeparation entry;
    entry.vehicle = v;
    const Vehicle& car = scenario.vehicles[static_cast<std::size_t>(v)];
    // First departure and first rest item of the vehicle [ours: the case format allows several;
    // the others are mentioned, not combined].
    int departure = -1;
    int departure_count = 0;
    for (std::size_t k = 0; k < evidence.departure.size(); ++k) {
      if (evidence.departure[k].vehicle != v) continue;
      if (departure < 0) departure = static_cast<int>(k);
      ++departure_count;
    }
    int rest = -1;
    for (std::size_t k = 0; k < evidence.rest.size() && rest < 0; ++k) {
      // The vehicle's own rest (a trailer's rest item is not the vehicle's).
      if (evidence.rest[k].vehicle == v && !evidence.rest[k].trailer) rest = static_cast<int>(k);
    }
    entry.departure_evidence = departure;
    if (departure_count > 1) {
      entry.notes.push_back(car.id + ": " + std::to_string(departure_count) +
                            " departure items; evidence.departure[" + std::to_string(departure) +
                            "] used");
    }
    const DepartureEvidence* item =
        departure >= 0 ? &evidence.departure[static_cast<std::size_t>(departure)] : nullptr;
    if (car.fixed) {
      entry.reason = car.id + " is a fixed object";
    } else if (item != nullptr && item->speed) {
      entry.source = SeparationSource::Departure;
      SeparationVelocity state;
      state.velocity = *item->speed * Rotation(item->direction).forward();
      state.yaw_rate = item->yaw_rate;
      entry.separation = state;
      if (rest >= 0) {
        entry.notes.push_back(car.id + ": evidence.departure[" + std::to_string(departure) +
                              "] gives the speed; evidence.rest[" + std::to_string(rest) +
                              "] is not used for the separation velocity");
      }
    } else if (rest >= 0) {
      TrajectoryAnalysis analysis = analyze_trajectory(scenario, v, rest, options);
      if (analysis.converged) {
        entry.source = SeparationSource::Trajectory;
        entry.separation = analysis.separation();
        if (item != nullptr) {
          entry.notes.push_back(car.id + ": departure direction evidence " +
                                degrees(item->direction) + ", trajectory analysis " +
                                degrees(analysis.best.direction) + " (difference " +
                                degrees(wrap_angle(analysis.best.direction - item->direction)) +
                                ", sigma " + degrees(item->sigma_direction) + ")");
          if (item->yaw_rate) {
            entry.notes.push_back(car.id + ": departure yaw rate evidence " +
                                  fixed_text(*item->yaw_rate * kRadToDeg, 1) +
                                  " deg/s, trajectory analysis " +
                                  fixed_text(analysis.best.yaw_rate * kRadToDeg, 1) + " deg/s");
          }
        }
      } else {
        entry.reason = "trajectory analysis of evidence.rest[" + std::to_string(rest) +
                       "] did not converge: " + analysis.message;
      }
      entry.trajectory = std::move(analysis);
    } else if (item != nullptr) {
      entry.reason = car.id + ": evidence.departure[" + std::to_string(departure) +
                     "] gives a direction but no speed, and there is no rest position";
    } else {
      entry.reason = car.id + ": no departure speed and no rest position";
    }
    out.push_back(std::move(entry));
  }
  return out;
}

std::optional<std::vector<SeparationVelocity>> usable_separations(
    const std::vector<VehicleSeparation>& separations) {
  std::vector<SeparationVelocity> out;
  for (const VehicleSeparation& entry : separations) {
    if (!entry.separation) return std::nullopt;
    out.push_back(*entry.separation);
  }
  if (out.empty()) return std::nullopt;
  return out;
}

}  // namespace smacfit
