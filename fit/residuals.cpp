#include "fit/residuals.h"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>
#include <mutex>
#include <utility>

#include "core/crash3.h"
#include "core/structure.h"
#include "fit/edr.h"

namespace smacfit {

namespace {

// Records what the residuals need from a run: the CG path and heading of every vehicle, the
// paths of the wheels that have marks, and the closest approach of the outlines.
class PathRecorder : public StepObserver {
 public:
  // Wheels: 0..3 the vehicle's, kTrailerWheelLT/RT its trailer's.
  static constexpr int kMarkWheels = 6;
  PathRecorder(std::size_t vehicles, std::vector<std::array<bool, kMarkWheels>> wheels_needed)
      : cg_(vehicles),
        heading_(vehicles),
        trailer_cg_(vehicles),
        trailer_heading_(vehicles),
        wheels_(vehicles),
        wheels_needed_(std::move(wheels_needed)),
        gap_state_(vehicles) {}

  void record(const StepRecord& step) override {
    // Per-body arrays: the vehicles first, then the trailers (StepRecord).
    const auto& states = *step.states;
    const std::size_t vehicles = static_cast<std::size_t>(step.vehicle_count);
    for (std::size_t i = 0; i < vehicles; ++i) {
      cg_[i].push_back(states[i].position);
      heading_[i].push_back(states[i].heading);
      const int trailer = (*step.trailer_body)[i];
      if (trailer >= 0) {
        trailer_cg_[i].push_back(states[trailer].position);
        trailer_heading_[i].push_back(states[trailer].heading);
      }
      for (int w = 0; w < kMarkWheels; ++w) {
        if (!wheels_needed_[i][w]) continue;
        // A trailer's LT, RT are the LR, RR wheels of its body.
        const int body = w < kWheelCount ? static_cast<int>(i) : (*step.trailer_body)[i];
        const int wheel = w < kWheelCount ? w : w - 2;
        wheels_[i][w].push_back((*step.wheels)[body][wheel].position);
      }
    }
    if (step.peripheries != nullptr && step.peripheries->size() == states.size() &&
        states.size() >= 2) {
      // The closest approach of any two bodies that can collide (a trailer with its own
      // vehicle cannot).
      const auto owner = [&](std::size_t body) -> std::size_t {
        for (std::size_t v = 0; v < vehicles; ++v) {
          if ((*step.trailer_body)[v] == static_cast<int>(body)) return v;
        }
        return body;
      };
      const auto& p = *step.peripheries;
      for (std::size_t i = 0; i < states.size(); ++i) {
        for (std::size_t j = i + 1; j < states.size(); ++j) {
          if (owner(i) == owner(j)) continue;
          const double gap = outline_gap(p[i], states[i].position, states[i].heading, p[j],
                                         states[j].position, states[j].heading);
          if (gap < min_gap_) {
            min_gap_ = gap;
            gap_state_.assign(states.begin(), states.begin() + static_cast<long>(vehicles));
            gap_time_ = step.time;
          }
        }
      }
    }
  }

  std::vector<std::vector<Vec2>> cg_;
  std::vector<std::vector<double>> heading_;
  std::vector<std::vector<Vec2>> trailer_cg_;  // per vehicle with a trailer: its path
  std::vector<std::vector<double>> trailer_heading_;
  std::vector<std::array<std::vector<Vec2>, kMarkWheels>> wheels_;
  std::vector<std::array<bool, kMarkWheels>> wheels_needed_;
  double min_gap_ = std::numeric_limits<double>::infinity();
  std::vector<VehicleState> gap_state_;
  double gap_time_ = 0;
};

struct Closest {
  double distance = std::numeric_limits<double>::infinity();
  std::size_t segment = 0;
  double fraction = 0;  // along the segment
};

// Closest approach of a polyline to a point.
Closest closest_on_path(const std::vector<Vec2>& path, const Vec2& point) {
  Closest best;
  if (path.empty()) return best;
  if (path.size() == 1) {
    best.distance = (path[0] - point).norm();
    return best;
  }
  for (std::size_t i = 0; i + 1 < path.size(); ++i) {
    const Vec2 segment = path[i + 1] - path[i];
    const double length2 = segment.squaredNorm();
    const double t =
        length2 > 0 ? std::clamp((point - path[i]).dot(segment) / length2, 0.0, 1.0) : 0.0;
    const double d = (path[i] + t * segment - point).norm();
    if (d < best.distance) best = {d, i, t};
  }
  return best;
}

double wrap_degrees(double angle) {
  double a = std::fmod(angle + 180.0, 360.0);
  if (a < 0) a += 360.0;
  return a - 180.0;
}

// Appends one component to a block; `counted`: it counts in the degrees of freedom.
void add(ResidualBlock* block, const std::string& component, double measured, double simulated,
         double sigma, bool counted = true) {
  block->components.push_back(component);
  block->measured.push_back(measured);
  block->simulated.push_back(simulated);
  block->sigma.push_back(sigma);
  block->normalized.push_back((simulated - measured) / sigma);
  block->counted.push_back(counted);
}

// The crush residuals of one profile with its model error (fit/fit.md, "Crush evidence").
// Station k's error is e_k = o + s_k: o common to the profile, sd `offset_sd`; s_k independent,
// variance d_k = sigma^2 + (shape_fraction * deepest measured)^2. The chi-square of the profile,
// r^T (D + offset_sd^2 1 1^T)^-1 r with r = simulated - measured, equals the minimum over o of
//   sum_k (r_k - o)^2 / d_k + o^2 / offset_sd^2,
// reached at o_hat = (sum_k r_k / d_k) / (1 / offset_sd^2 + sum_k 1 / d_k). So the block lists
// each station (measured and simulated as they are, sigma sqrt(d_k)) with its residual net of
// the common offset, (r_k - o_hat) / sqrt(d_k), and the offset itself, o_hat / offset_sd: the
// squares add up to the generalised chi-square, the offset row is estimated from the stations and
// does not count as a degree of freedom.
void add_crush_residuals(ResidualBlock* block, const std::vector<double>& measured,
                         const std::vector<double>& simulated, double sigma, double offset_sd,
                         double shape_fraction) {
  const double deepest = *std::max_element(measured.begin(), measured.end());
  const double shape = shape_fraction * std::max(0.0, deepest);
  const double variance = sigma * sigma + shape * shape;
  double offset = 0.0;
  if (offset_sd > 0) {
    double weighted = 0.0;
    double weights = 1.0 / (offset_sd * offset_sd);
    for (std::size_t k = 0; k < measured.size(); ++k) {
      weighted += (simulated[k] - measured[k]) / variance;
      weights += 1.0 / variance;
    }
    offset = weighted / weights;
  }
  const double station_sd = std::sqrt(variance);
  for (std::size_t k = 0; k < measured.size(); ++k) {
    // The station's own share of the misfit, net of the profile's common offset.
    add(block, "C" + std::to_string(k + 1), measured[k], simulated[k], station_sd);
    block->normalized.back() = (simulated[k] - measured[k] - offset) / station_sd;
  }
  if (offset_sd > 0) add(block, "common offset", 0.0, offset, offset_sd, false);
}

// Position along the damaged side (vehicle axes, the coordinate residual_crush_at takes) of
// crush station i of a measured profile, with the case format's conventions for C1 (its
// c1_end, by default the left end of a front or rear, the rear end of a side) and D.
double station_position(const CrushEvidence& crush, const Geometry& geometry, std::size_t i) {
  return crush_station_along(crush, geometry, i);
}

// The departure residuals of the two vehicles of a collision with the collision model's error
// in the impulse they exchange (fit/fit.md, "Departure evidence"). An impulse error dJ (earth
// frame, N s, on the second vehicle; the first gets -dJ) changes vehicle i's separation velocity
// by s_i dJ / m_i (s_1 = -1, s_2 = +1): its speed by e_i . dv and its direction by
// n_i . dv / speed_i (rad), e_i the unit vector of the measured direction, n_i its normal. With
// the direction and speed components r_k, sigma_k of both blocks and a_k their sensitivity to dJ,
// the chi-square r^T (S + sd^2 A A^T)^-1 r (S = diag sigma_k^2) equals the minimum over dJ of
//   sum_k (r_k - a_k . dJ)^2 / sigma_k^2 + |dJ|^2 / sd^2,
// reached at dJ_hat = (I / sd^2 + sum_k a_k a_k^T / sigma_k^2)^-1 sum_k a_k r_k / sigma_k^2, as
// for the crush profile's common offset. So the direction and speed rows are replaced by their
// residuals net of dJ_hat, and `exchange` lists dJ_hat / sd per axis (estimated from the rows:
// not counted as degrees of freedom). The sensitivities use the measured direction and speed,
// so the covariance is that of the evidence, the same at every trial.
void add_exchange_residuals(const std::array<ResidualBlock*, 2>& blocks,
                            const std::array<const DepartureEvidence*, 2>& departures,
                            const std::array<double, 2>& masses, double impulse_sd,
                            ResidualBlock* exchange) {
  struct Row {
    ResidualBlock* block;
    std::size_t component;
    Eigen::Vector2d sensitivity;  // d(residual in its unit) / d(impulse, N s)
  };
  std::vector<Row> rows;
  for (int i = 0; i < 2; ++i) {
    const DepartureEvidence& d = *departures[i];
    const double sign = i == 0 ? -1.0 : 1.0;
    const Eigen::Vector2d along(std::cos(d.direction), std::sin(d.direction));
    const Eigen::Vector2d normal(-along.y(), along.x());
    // Block components in order: direction (deg), speed (m/s), then the yaw rate (not exchanged).
    const double speed = std::max(*d.speed, 0.1);  // m/s, below it a direction has no meaning
    rows.push_back({blocks[i], 0, sign / masses[i] / speed * kRadToDeg * normal});
    rows.push_back({blocks[i], 1, sign / masses[i] * along});
  }
  Eigen::Matrix2d normal_matrix = Eigen::Matrix2d::Identity() / (impulse_sd * impulse_sd);
  Eigen::Vector2d weighted = Eigen::Vector2d::Zero();
  for (const Row& row : rows) {
    const double sigma = row.block->sigma[row.component];
    const double residual =
        row.block->simulated[row.component] - row.block->measured[row.component];
    normal_matrix += row.sensitivity * row.sensitivity.transpose() / (sigma * sigma);
    weighted += row.sensitivity * residual / (sigma * sigma);
  }
  const Eigen::Vector2d impulse_error = normal_matrix.ldlt().solve(weighted);
  for (const Row& row : rows) {
    const double residual =
        row.block->simulated[row.component] - row.block->measured[row.component];
    row.block->normalized[row.component] =
        (residual - row.sensitivity.dot(impulse_error)) / row.block->sigma[row.component];
  }
  add(exchange, "impulse error x", 0.0, impulse_error.x(), impulse_sd, false);
  add(exchange, "impulse error y", 0.0, impulse_error.y(), impulse_sd, false);
}

// The sd (N s per earth axis) of the collision model's error in the impulse exchanged between
// the two vehicles of `scenario`: `fraction` of CRASH3's estimate of that impulse, from the
// momentum solution of the measured departures where the impact courses allow it, from the crush
// energy otherwise; 0 when CRASH3 gives neither.
double exchange_impulse_sd(const Scenario& scenario, double fraction) {
  if (fraction <= 0) return 0.0;
  const Crash3Result crash3 = analyze_crash3(scenario, separation_from_departure(scenario));
  double impulse = 0.0;
  if (crash3.momentum && !crash3.momentum->singular) {
    impulse = scenario.vehicles[0].mass * crash3.momentum->vehicles[0].delta_v;
  } else if (crash3.damage_delta_v && !crash3.damage_delta_v->barrier) {
    impulse = crash3.damage_delta_v->impulse;
  }
  return std::isfinite(impulse) ? fraction * impulse : 0.0;
}

// The rest blocks: the final state of the body each item names (the vehicle, or its trailer).
void add_rest_blocks(const std::vector<RestEvidence>& rest, const Scenario& scenario,
                     const SimulationResult& simulation, std::vector<ResidualBlock>* blocks) {
  auto body_of = [&](const RestEvidence& r) -> const VehicleOutcome& {
    if (r.trailer) {
      for (const TrailerOutcome& t : simulation.trailers) {
        if (t.vehicle == r.vehicle) return t.body;
      }
    }
    return simulation.vehicles[r.vehicle];
  };
  for (const RestEvidence& r : rest) {
    ResidualBlock block;
    block.evidence = "rest " + scenario.vehicles[r.vehicle].id + (r.trailer ? " trailer" : "");
    const VehicleOutcome& v = body_of(r);
    add(&block, "x", r.position.x(), v.final_state.position.x(), r.sigma_position);
    add(&block, "y", r.position.y(), v.final_state.position.y(), r.sigma_position);
    if (r.heading) {
      add(&block, "heading", *r.heading * kRadToDeg, v.final_state.heading * kRadToDeg,
          r.sigma_heading * kRadToDeg);
    }
    // A vehicle still moving at max_time: its final speed is a penalty (0 when at rest).
    add(&block, "still moving (speed)", 0.0, v.at_rest ? 0.0 : v.final_state.speed(),
        kMovingSpeedSigma, false);
    blocks->push_back(block);
  }
}

// The position blocks: the closest approach of the CG path (the vehicle's or its trailer's) to
// each point, and the heading interpolated there.
void add_position_blocks(const std::vector<PositionEvidence>& positions, const Scenario& scenario,
                         const PathRecorder& recorder, std::vector<ResidualBlock>* blocks) {
  for (const PositionEvidence& p : positions) {
    ResidualBlock block;
    block.evidence = "position " + scenario.vehicles[p.vehicle].id + (p.trailer ? " trailer" : "");
    const std::vector<Vec2>& path =
        p.trailer ? recorder.trailer_cg_[p.vehicle] : recorder.cg_[p.vehicle];
    const Closest closest = closest_on_path(path, p.position);
    add(&block, "distance", 0.0, closest.distance, p.sigma_position);
    if (p.heading) {
      const auto& headings =
          p.trailer ? recorder.trailer_heading_[p.vehicle] : recorder.heading_[p.vehicle];
      double heading = headings.empty() ? 0.0 : headings[closest.segment];
      if (closest.segment + 1 < headings.size()) {
        heading += closest.fraction * (headings[closest.segment + 1] - headings[closest.segment]);
      }
      add(&block, "heading", *p.heading * kRadToDeg, heading * kRadToDeg,
          p.sigma_heading * kRadToDeg);
    }
    blocks->push_back(block);
  }
}

// The mark blocks: the distance of each point from the path of the named wheel (or the CG).
void add_mark_blocks(const std::vector<MarkEvidence>& marks, const Scenario& scenario,
                     const PathRecorder& recorder, std::vector<ResidualBlock>* blocks) {
  for (const MarkEvidence& m : marks) {
    ResidualBlock block;
    const std::string wheel(mark_wheel_name(m.wheel));
    block.evidence = "mark " + scenario.vehicles[m.vehicle].id + " " + wheel;
    const std::vector<Vec2>& path =
        m.wheel >= 0 ? recorder.wheels_[m.vehicle][m.wheel] : recorder.cg_[m.vehicle];
    for (std::size_t i = 0; i < m.points.size(); ++i) {
      add(&block, "point " + std::to_string(i + 1), 0.0,
          closest_on_path(path, m.points[i]).distance, m.sigma);
    }
    blocks->push_back(block);
  }
}

// The crush blocks: the residual crush of the deformed outline at each measured station, with
// the profile's model error (add_crush_residuals).
void add_crush_blocks(const std::vector<CrushEvidence>& crush, const Scenario& scenario,
                      const SimulationResult& simulation, const ResidualOptions& options,
                      std::vector<ResidualBlock>* blocks) {
  for (const CrushEvidence& c : crush) {
    ResidualBlock block;
    block.evidence = "crush " + scenario.vehicles[c.vehicle].id + " " +
                     std::string(kSideNames[static_cast<int>(c.side)]);
    const Vehicle& vehicle = scenario.vehicles[c.vehicle];
    const bool has_periphery = static_cast<std::size_t>(c.vehicle) < simulation.peripheries.size();
    std::vector<double> simulated(c.depths.size(), 0.0);
    for (std::size_t i = 0; i < c.depths.size() && has_periphery; ++i) {
      simulated[i] = residual_crush_at(simulation.peripheries[c.vehicle], c.side,
                                       station_position(c, vehicle.geometry, i));
    }
    add_crush_residuals(&block, c.depths, simulated, c.sigma, options.crush_offset_sd,
                        options.crush_shape_fraction);
    blocks->push_back(block);
  }
}

// The departure blocks: direction, speed and yaw rate of the primary separation state.
void add_departure_blocks(const std::vector<DepartureEvidence>& departures,
                          const Scenario& scenario, const SimulationResult& simulation,
                          const PathRecorder& recorder, std::vector<ResidualBlock>* blocks) {
  const auto& vehicles = simulation.vehicles;
  for (const DepartureEvidence& d : departures) {
    ResidualBlock block;
    block.evidence = "departure " + scenario.vehicles[d.vehicle].id;
    // Without contact there is no separation: the state at the closest approach stands in, so
    // the residual stays defined and continuous as the trial moves toward contact.
    const SeparationState& separation = vehicles[d.vehicle].primary_separation;
    const VehicleState& state =
        separation.valid ? separation.state : recorder.gap_state_[d.vehicle];
    // A pair that ends the run locked together at rest: the way it last went (fit/fit.md, "Cars
    // that never separate").
    const double direction =
        (separation.valid ? separation.direction()
                          : std::atan2(state.velocity.y(), state.velocity.x())) *
        kRadToDeg;
    const double measured = d.direction * kRadToDeg;
    add(&block, "direction", measured, measured + wrap_degrees(direction - measured),
        d.sigma_direction * kRadToDeg);
    if (d.speed) add(&block, "speed", *d.speed, state.speed(), d.sigma_speed);
    if (d.yaw_rate) {
      add(&block, "yaw rate", *d.yaw_rate * kRadToDeg, state.yaw_rate * kRadToDeg,
          d.sigma_yaw_rate * kRadToDeg);
    }
    blocks->push_back(block);
  }
}

// The delta-V blocks (|collision impulse| / mass) and the speed blocks (the start speed).
void add_scalar_blocks(const Evidence& evidence, const Scenario& scenario,
                       const SimulationResult& simulation, std::vector<ResidualBlock>* blocks) {
  for (const ScalarEvidence& dv : evidence.delta_v) {
    ResidualBlock block;
    block.evidence = "delta_v " + scenario.vehicles[dv.vehicle].id;
    add(&block, "delta_v", dv.value, simulation.vehicles[dv.vehicle].delta_v, dv.sigma);
    blocks->push_back(block);
  }
  for (const ScalarEvidence& sp : evidence.speed) {
    ResidualBlock block;
    block.evidence = "speed " + scenario.vehicles[sp.vehicle].id;
    add(&block, "speed", sp.value, scenario.start[sp.vehicle].speed, sp.sigma);
    blocks->push_back(block);
  }
}

// The priors, after the evidence: value against prior mean, in the prior's own sd (for a
// factor the normalized residual is ln(value / mean) / sd).
void add_prior_blocks(const ParameterSet& parameters, const std::vector<double>& values,
                      std::vector<ResidualBlock>* blocks) {
  for (int i = 0; i < parameters.size(); ++i) {
    const Unknown& u = parameters.unknowns[i];
    if (!u.prior) continue;
    ResidualBlock block;
    block.evidence = "prior " + u.name;
    // Angles as everywhere in the blocks, in degrees; a factor's sd is that of its logarithm.
    const bool angular = u.dimension == Dimension::Angle || u.dimension == Dimension::AngularRate;
    const double unit = angular ? kRadToDeg : 1.0;
    add(&block, u.prior->log_normal ? "factor (sd of ln)" : "value", u.prior->mean * unit,
        values[i] * unit, u.prior->sd * unit);
    block.normalized.back() = u.prior->residual(values[i]);
    blocks->push_back(block);
  }
}

// The residual vector and the chi-square of the blocks. A residual that is not a finite number
// (evidence far beyond anything the simulation can reach) makes the point unusable, and the
// failure says which evidence.
void sum_residuals(int residual_count, Evaluation* out) {
  out->residuals.reserve(residual_count);
  for (const ResidualBlock& block : out->blocks) {
    out->residuals.insert(out->residuals.end(), block.normalized.begin(), block.normalized.end());
  }
  out->cost = 0;
  for (double r : out->residuals) out->cost += r * r;
  if (!std::isfinite(out->cost)) {
    out->ok = false;
    std::string failure = "the cost is not a finite number";
    for (const ResidualBlock& block : out->blocks) {
      const bool finite = std::all_of(block.normalized.begin(), block.normalized.end(),
                                      [](double r) { return std::isfinite(r * r); });
      if (!finite) {
        failure = "the residual of " + block.evidence + " is not a finite number";
        break;
      }
    }
    out->problems.push_back({"", std::move(failure), ProblemKind::NumericalFailure});
  }
}

}  // namespace

ResidualOptions residual_options(const FitSpec& spec) {
  ResidualOptions options;
  options.crush_offset_sd = spec.model_uncertainty.crush_offset_sd;
  options.crush_shape_fraction = spec.model_uncertainty.crush_shape_fraction;
  options.impulse_fraction = spec.model_uncertainty.impulse_fraction;
  return options;
}

double ResidualBlock::cost() const {
  double sum = 0;
  for (double r : normalized) sum += r * r;
  return sum;
}

// Models no evaluation is using. A model leaves the pool for one evaluation and comes back
// after it, so each is used by one thread at a time; which model an evaluation gets does not
// change its result (refresh_model re-derives everything the unknowns change).
class ResidualModel::ModelPool {
 public:
  std::unique_ptr<SimModel> take() {
    const std::lock_guard<std::mutex> lock(mutex_);
    if (idle_.empty()) return nullptr;
    std::unique_ptr<SimModel> model = std::move(idle_.back());
    idle_.pop_back();
    return model;
  }
  void give_back(std::unique_ptr<SimModel> model) {
    const std::lock_guard<std::mutex> lock(mutex_);
    idle_.push_back(std::move(model));
  }

  // A model lent to one evaluation, given back when the evaluation ends, whichever way.
  class Lease {
   public:
    Lease(ModelPool* pool, std::unique_ptr<SimModel> model)
        : pool_(pool), model_(std::move(model)) {}
    Lease(const Lease&) = delete;
    Lease& operator=(const Lease&) = delete;
    ~Lease() { pool_->give_back(std::move(model_)); }
    const SimModel& model() const { return *model_; }

   private:
    ModelPool* pool_;
    std::unique_ptr<SimModel> model_;
  };

 private:
  std::mutex mutex_;
  std::vector<std::unique_ptr<SimModel>> idle_;
};

ResidualModel::ResidualModel(Scenario base, ParameterSet parameters, ResidualOptions options)
    : base_(std::move(base)),
      parameters_(std::move(parameters)),
      options_(options),
      models_(std::make_shared<ModelPool>()),
      model_parts_(model_parts(parameters_)) {
  // The stiffness matched to the evidence once, as the case reader does (a scenario built in
  // code arrives unmatched): every evaluation, Monte Carlo draws included, then runs one model.
  resolve_matching_depths(&base_);
  const Evidence& e = base_.evidence;
  // Measurements (counted in the degrees of freedom) and the other residuals: the still-moving
  // penalty of each rest item, a crush profile's common offset, the contact penalty.
  int measurements = 0;
  int others = 0;
  for (const RestEvidence& r : e.rest) {
    measurements += 2 + (r.heading ? 1 : 0);
    others += 1;
  }
  for (const PositionEvidence& p : e.positions) measurements += 1 + (p.heading ? 1 : 0);
  for (const MarkEvidence& m : e.marks) measurements += static_cast<int>(m.points.size());
  for (const CrushEvidence& c : e.crush) {
    measurements += static_cast<int>(c.depths.size());
    others += options_.crush_offset_sd > 0 ? 1 : 0;
  }
  for (const DepartureEvidence& d : e.departure) {
    measurements += 1 + (d.speed ? 1 : 0) + (d.yaw_rate ? 1 : 0);
  }
  // The impulse error shared by the departures of a two-vehicle collision: one departure with a
  // speed for each vehicle, neither articulated (a trailer takes its share of the impulse).
  if (base_.vehicles.size() == 2 && !base_.vehicles[0].trailer && !base_.vehicles[1].trailer) {
    for (std::size_t i = 0; i < e.departure.size(); ++i) {
      const DepartureEvidence& d = e.departure[i];
      if (!d.speed) continue;
      int& slot = exchange_departures_[static_cast<std::size_t>(d.vehicle)];
      slot = slot < 0 ? static_cast<int>(i) : slot;
    }
    if (exchange_departures_[0] >= 0 && exchange_departures_[1] >= 0) {
      exchange_impulse_sd_ = exchange_impulse_sd(base_, options_.impulse_fraction);
    }
  }
  if (exchange_impulse_sd_ > 0) others += 2;
  measurements += static_cast<int>(e.delta_v.size() + e.speed.size());
  measurements += edr_residual_count(e);
  measurements += parameters_.prior_count();
  needs_contact_ = !e.crush.empty() || !e.departure.empty() || !e.delta_v.empty() || !e.edr.empty();
  int movable = 0;
  for (const Vehicle& v : base_.vehicles) movable += v.fixed ? 0 : 1;
  needs_contact_ = needs_contact_ && base_.vehicles.size() >= 2 && movable >= 1;
  if (needs_contact_) others += 1;
  measurement_count_ = measurements;
  residual_count_ = measurements + others;
}

Evaluation ResidualModel::evaluate(const std::vector<double>& values) const {
  return evaluate_with(base_, values);
}

Evaluation ResidualModel::evaluate_with(const Scenario& evidence_source,
                                        const std::vector<double>& values) const {
  Evaluation out;
  // A model of the base with the unknowns set: a kept one refreshed, or the first one built.
  // One whose scenario breaks the rules is not run (as simulate(scenario)) and not kept.
  std::unique_ptr<SimModel> model = models_->take();
  std::vector<Problem> problems;
  if (model) {
    apply_parameters(base_, parameters_, values, &model->scenario);
    problems = model->scenario.validate();
    if (problems.empty()) refresh_model(model.get(), model_parts_);
  } else {
    Scenario scenario = apply_parameters(base_, parameters_, values);
    problems = scenario.validate();
    if (problems.empty()) model = std::make_unique<SimModel>(make_model(scenario));
  }
  if (!problems.empty()) {
    out.simulation = invalid_input(problems);
    out.ok = false;
    out.problems = out.simulation.problems;
    return out;
  }
  const ModelPool::Lease lease(models_.get(), std::move(model));
  const Scenario& scenario = lease.model().scenario;
  const Evidence& evidence = evidence_source.evidence;

  std::vector<std::array<bool, PathRecorder::kMarkWheels>> wheels_needed(scenario.vehicles.size());
  for (auto& needed : wheels_needed) needed.fill(false);
  for (const MarkEvidence& m : evidence.marks) {
    if (m.wheel >= 0) wheels_needed[m.vehicle][m.wheel] = true;
  }
  PathRecorder recorder(scenario.vehicles.size(), wheels_needed);
  EdrRecorder edr_recorder(evidence.edr, edr_time_zeros(evidence, parameters_, values));
  TeeObserver observers(&recorder, &edr_recorder);
  out.simulation = simulate(lease.model(), &observers);
  edr_recorder.finish();
  if (out.simulation.status != RunStatus::Completed) {
    out.ok = false;
    out.problems = out.simulation.problems;
    return out;
  }
  out.ok = true;
  out.contact = out.simulation.contact;
  add_rest_blocks(evidence.rest, scenario, out.simulation, &out.blocks);
  add_position_blocks(evidence.positions, scenario, recorder, &out.blocks);
  add_mark_blocks(evidence.marks, scenario, recorder, &out.blocks);
  add_crush_blocks(evidence.crush, scenario, out.simulation, options_, &out.blocks);
  const std::size_t first_departure_block = out.blocks.size();
  add_departure_blocks(evidence.departure, scenario, out.simulation, recorder, &out.blocks);
  if (exchange_impulse_sd_ > 0) {
    ResidualBlock exchange;
    exchange.evidence = "departure impulse exchange";
    const auto first = static_cast<std::size_t>(exchange_departures_[0]);
    const auto second = static_cast<std::size_t>(exchange_departures_[1]);
    add_exchange_residuals(
        {&out.blocks[first_departure_block + first], &out.blocks[first_departure_block + second]},
        {&evidence.departure[first], &evidence.departure[second]},
        {scenario.vehicles[0].mass, scenario.vehicles[1].mass}, exchange_impulse_sd_, &exchange);
    out.blocks.push_back(exchange);
  }
  add_scalar_blocks(evidence, scenario, out.simulation, &out.blocks);
  add_edr_blocks(scenario, evidence, parameters_, values, edr_recorder, &out.blocks);
  if (needs_contact_) {
    ResidualBlock block;
    block.evidence = "contact";
    const double gap = out.contact ? 0.0 : std::max(0.0, recorder.min_gap_);
    add(&block, "outline gap", 0.0, std::isfinite(gap) ? gap : 100.0, kContactGapSigma, false);
    out.blocks.push_back(block);
  }
  add_prior_blocks(parameters_, values, &out.blocks);
  sum_residuals(residual_count_, &out);
  return out;
}

}  // namespace smacfit
