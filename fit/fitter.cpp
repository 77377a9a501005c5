#include "fit/fitter.h"

#include <ceres/ceres.h>

#include <algorithm>
#include <atomic>
#include <bit>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <map>
#include <memory>
#include <mutex>
#include <nlopt.hpp>
#include <random>
#include <sstream>
#include <thread>
#include <unsupported/Eigen/SpecialFunctions>

#include "fit/edr.h"
#include "fit/parallel_for.h"

namespace smacfit {

namespace {

// Cost given to a trial whose simulation failed numerically: far above any real chi-square,
// so the derivative-free searches move away from it.
constexpr double kFailedCost = 1e12;
// Finite-difference step of the Levenberg-Marquardt Jacobian, in units of each unknown's scale
// (0.05 m/s, 0.05 deg, 5 mm, ...): large enough to step over the simulation's small
// discontinuities (time-step quantisation, contact on/off of single vectors), small enough to
// resolve the cost's curvature (fit/fit.md).
constexpr double kJacobianStep = 0.05;
// Passes that widen the covariance's steps to half of each sd (see ceres_polish).
constexpr int kCovarianceStepPasses = 2;
// How far out the profile of the chi-square is taken, in covariance sd, its least rise counted,
// and the Levenberg-Marquardt iterations of each profile point (see widen_by_profile).
constexpr double kProfileReach = 2.0;
constexpr double kMinimumProfileRise = 0.25;
// A profile point this much below the best cost means the search stopped short: the fit goes on
// from it.
constexpr double kProfileLowerCost = 0.5;
constexpr int kProfileIterations = 4;
// How often the fit goes on from a profile point below the best (polish, covariance, profile
// again) before it takes what it has.
constexpr int kProfileRestarts = 2;

class Progress {
 public:
  Progress(const std::function<void(int, int)>& callback, int total)
      : callback_(callback), total_(total) {}
  void tick() {
    if (!callback_) return;
    std::lock_guard<std::mutex> lock(mutex_);
    callback_(++done_, total_);
  }

 private:
  const std::function<void(int, int)>& callback_;
  int total_;
  int done_ = 0;
  std::mutex mutex_;
};

// The unknowns' box mapped to the unit cube for the derivative-free searches.
struct UnknownBox {
  std::vector<double> lower;
  std::vector<double> upper;
  explicit UnknownBox(const ParameterSet& p) {
    for (const Unknown& u : p.unknowns) {
      lower.push_back(u.lower);
      upper.push_back(u.upper);
    }
  }
  std::vector<double> to_unit(const std::vector<double>& x) const {
    std::vector<double> z(x.size());
    for (std::size_t i = 0; i < x.size(); ++i) z[i] = (x[i] - lower[i]) / (upper[i] - lower[i]);
    return z;
  }
  std::vector<double> from_unit(const std::vector<double>& z) const {
    std::vector<double> x(z.size());
    for (std::size_t i = 0; i < z.size(); ++i) {
      x[i] = lower[i] + std::clamp(z[i], 0.0, 1.0) * (upper[i] - lower[i]);
    }
    return x;
  }
};

// The guards of FitOptions on a run (the wall clock, the evaluations asked for, a cancel flag).
// Once one has tripped, it stays tripped, and `reason` says which. Thread-safe.
class RunGuard {
 public:
  explicit RunGuard(const FitOptions& options)
      : start_(std::chrono::steady_clock::now()),
        max_wall_seconds_(options.max_wall_seconds),
        wall_source_(options.max_wall_seconds_source),
        max_evaluations_(options.max_evaluations),
        cancel_(options.cancel) {}

  // Checked before each new simulation, with the evaluations asked for so far.
  bool stops(long requests) {
    if (stopped_.load()) return true;
    std::string reason;
    if (cancel_ != nullptr && cancel_->load()) {
      reason = "the run was interrupted";
    } else if (max_evaluations_ > 0 && requests > max_evaluations_) {
      reason = "the run reached its limit of " + std::to_string(max_evaluations_) +
               " evaluations (fit.max_evaluations)";
    } else if (max_wall_seconds_ > 0 && elapsed_seconds() > max_wall_seconds_) {
      std::ostringstream text;
      text << "the run reached its limit of " << max_wall_seconds_ << " s of wall-clock time ("
           << wall_source_ << ")";
      reason = text.str();
    }
    if (reason.empty()) return false;
    const std::lock_guard<std::mutex> lock(mutex_);
    if (!stopped_.load()) {
      reason_ = std::move(reason);
      stopped_.store(true);
    }
    return true;
  }

  bool stopped() const { return stopped_.load(); }
  std::string reason() const {
    const std::lock_guard<std::mutex> lock(mutex_);
    return reason_;
  }

 private:
  double elapsed_seconds() const {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  }

  std::chrono::steady_clock::time_point start_;
  double max_wall_seconds_;
  std::string wall_source_;
  long max_evaluations_;
  const std::atomic<bool>* cancel_;
  std::atomic<bool> stopped_{false};
  mutable std::mutex mutex_;
  std::string reason_;
};

// The fit's access to the model: the cost and residuals of each point of the unknowns,
// simulated once. The stages come back to points they have seen (an NLopt search re-evaluates
// its final point, the one-sided differences of the covariance repeat the points of the central
// ones, a polish starts where the refinement ended: about one request in eight on RICSAC 1), and
// an evaluation is a pure function of the unknowns, so a repeat is answered from memory with the
// same bits. Thread-safe. `requests` counts every evaluation asked for, the figure the fit
// reports; which thread simulates a point first does not change any result.
class CostMemory {
 public:
  struct Point {
    bool ok = false;
    double cost = kFailedCost;  // chi-square; kFailedCost when the simulation failed
    std::vector<double> residuals;
  };

  CostMemory(const ResidualModel& model, RunGuard* guard) : model_(model), guard_(guard) {}

  const ResidualModel& model() const { return model_; }
  const ParameterSet& parameters() const { return model_.parameters(); }
  long requests() const { return requests_; }
  // A guard has stopped the run: no new point is simulated (RunGuard).
  bool stopped() const { return guard_ != nullptr && guard_->stopped(); }
  // Distinct points simulated.
  long simulations() {
    const std::lock_guard<std::mutex> lock(mutex_);
    return static_cast<long>(points_.size());
  }

  std::shared_ptr<const Point> evaluate(const std::vector<double>& x) {
    // Once a guard has stopped the run, nothing more is counted: the run's evaluations stay at
    // the figure that stopped it.
    const bool counted = guard_ == nullptr || !guard_->stopped();
    if (counted) ++requests_;
    // Keyed by the bit patterns: -0.0 and 0.0 are different inputs to the simulation.
    std::vector<std::uint64_t> key(x.size());
    for (std::size_t i = 0; i < x.size(); ++i) key[i] = std::bit_cast<std::uint64_t>(x[i]);
    {
      const std::lock_guard<std::mutex> lock(mutex_);
      const auto found = points_.find(key);
      if (found != points_.end()) return found->second;
    }
    // A point the guards stop is answered as a failed simulation, neither remembered nor counted:
    // the searches then run out their budgets at once.
    if (guard_ != nullptr && guard_->stops(requests_)) {
      if (counted) --requests_;
      return stopped_;
    }
    const Evaluation e = model_.evaluate(x);
    auto point = std::make_shared<Point>();
    point->ok = e.ok;
    if (e.ok) {
      point->cost = e.cost;
      point->residuals = e.residuals;
    }
    const std::lock_guard<std::mutex> lock(mutex_);
    // Two threads may have simulated the same point at once: both got the same bits.
    return points_.emplace(std::move(key), std::move(point)).first->second;
  }

  double cost(const std::vector<double>& x) { return evaluate(x)->cost; }

 private:
  const ResidualModel& model_;
  RunGuard* guard_;
  const std::shared_ptr<const Point> stopped_ = std::make_shared<const Point>();
  std::atomic<long> requests_{0};
  std::mutex mutex_;
  std::map<std::vector<std::uint64_t>, std::shared_ptr<const Point>> points_;
};

// Scrambled Halton points in the unit cube: the radical inverse in the first primes, shifted
// by a random vector (Cranley-Patterson rotation) drawn from the fit's seed.
std::vector<std::vector<double>> quasi_random_points(int count, int dimension, std::uint64_t seed) {
  static constexpr int kPrimes[] = {2, 3, 5, 7, 11, 13, 17, 19, 23, 29, 31, 37, 41, 43, 47, 53};
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> uniform(0.0, 1.0);
  std::vector<double> shift(dimension);
  for (double& s : shift) s = uniform(rng);
  std::vector<std::vector<double>> points;
  for (int i = 1; i <= count; ++i) {
    std::vector<double> z(dimension);
    for (int d = 0; d < dimension; ++d) {
      const int base = kPrimes[d % 16];
      double inverse = 0.0;
      double f = 1.0 / base;
      for (int k = i; k > 0; k /= base, f /= base) inverse += f * (k % base);
      z[d] = std::fmod(inverse + shift[d], 1.0);
    }
    points.push_back(z);
  }
  return points;
}

// The unknowns a search moves (`free`, indices into the parameter set); the others stay at
// their values in `base` (SI).
struct Subspace {
  std::vector<int> free;
  std::vector<double> base;
  std::vector<double> full(const UnknownBox& box, const std::vector<double>& z) const {
    std::vector<double> unit = box.to_unit(base);
    for (std::size_t k = 0; k < free.size(); ++k) unit[free[k]] = z[k];
    return box.from_unit(unit);
  }
  std::vector<double> reduced(const UnknownBox& box, const std::vector<double>& x) const {
    const std::vector<double> unit = box.to_unit(x);
    std::vector<double> z(free.size());
    for (std::size_t k = 0; k < free.size(); ++k) z[k] = std::clamp(unit[free[k]], 0.0, 1.0);
    return z;
  }
};

Subspace whole_space(const std::vector<double>& x) {
  Subspace space;
  space.base = x;
  for (std::size_t i = 0; i < x.size(); ++i) space.free.push_back(static_cast<int>(i));
  return space;
}

struct NloptContext {
  CostMemory* memory;
  const UnknownBox* box;
  const Subspace* space;
};

double nlopt_objective(const std::vector<double>& z, std::vector<double>& /*gradient*/,
                       void* data) {
  const auto* context = static_cast<const NloptContext*>(data);
  return context->memory->cost(context->space->full(*context->box, z));
}

// One NLopt search in the unit cube from `x0` (SI), moving the unknowns of `space` only.
LocalMinimum nlopt_search(CostMemory* memory, const UnknownBox& box, const Subspace& space,
                          nlopt::algorithm algorithm, const std::vector<double>& x0,
                          int max_evaluations, double x_tolerance, std::uint64_t seed) {
  const unsigned n = static_cast<unsigned>(space.free.size());
  Subspace from_x0 = space;
  from_x0.base = x0;
  NloptContext context{memory, &box, &from_x0};
  nlopt::opt opt(algorithm, n);
  opt.set_lower_bounds(std::vector<double>(n, 0.0));
  opt.set_upper_bounds(std::vector<double>(n, 1.0));
  opt.set_min_objective(nlopt_objective, &context);
  opt.set_maxeval(max_evaluations);
  opt.set_xtol_abs(x_tolerance);
  opt.set_ftol_abs(1e-7);
  if (std::string(opt.get_algorithm_name()).find("global") == std::string::npos) {
    opt.set_initial_step(std::vector<double>(n, 0.05));
  }
  nlopt::srand(seed);  // for the stochastic algorithms (thread-local state in NLopt)
  std::vector<double> z = from_x0.reduced(box, x0);
  double cost = kFailedCost;
  LocalMinimum result;
  try {
    const nlopt::result status = opt.optimize(z, cost);
    result.converged = status == nlopt::SUCCESS || status == nlopt::XTOL_REACHED ||
                       status == nlopt::FTOL_REACHED || status == nlopt::STOPVAL_REACHED;
  } catch (const nlopt::roundoff_limited&) {
    result.converged = true;  // as good as the floating point allows
  } catch (const std::exception&) {
    result.converged = false;
  }
  result.values = from_x0.full(box, z);
  result.cost = memory->cost(result.values);
  return result;
}

LocalMinimum nlopt_search(CostMemory* memory, const UnknownBox& box, nlopt::algorithm algorithm,
                          const std::vector<double>& x0, int max_evaluations, double x_tolerance,
                          std::uint64_t seed) {
  return nlopt_search(memory, box, whole_space(x0), algorithm, x0, max_evaluations, x_tolerance,
                      seed);
}

// How the Jacobian's differences are taken: central (the default), or one-sided (for the
// covariance, see ceres_polish).
enum class Differences { Central, Forward, Backward };

// The residual vector with a Jacobian by central differences at fixed steps in each unknown's
// scale (one-sided at a bound). Parameters are the unknowns divided by their scales.
class SimulationCost : public ceres::CostFunction {
 public:
  explicit SimulationCost(CostMemory* memory) : memory_(memory) {
    set_num_residuals(memory->model().residual_count());
    mutable_parameter_block_sizes()->push_back(memory->parameters().size());
  }

  void set_differences(Differences differences) { differences_ = differences; }
  // Finite-difference steps (SI, one per unknown) in place of kJacobianStep x scale.
  void set_steps(std::vector<double> steps) { steps_ = std::move(steps); }
  // Threads for the simulations of the Jacobian's differences.
  void set_threads(int threads) { threads_ = threads; }
  // An unknown the solver holds constant (a profile's, through a SubsetManifold): its column is
  // not differenced (the manifold takes no column of it) and left 0.
  void set_held(int held) { held_ = held; }

  bool Evaluate(double const* const* parameters, double* residuals,
                double** jacobians) const override {
    const ParameterSet& set = memory_->parameters();
    const int n = set.size();
    const int m = memory_->model().residual_count();
    std::vector<double> x(n);
    for (int i = 0; i < n; ++i) x[i] = parameters[0][i] * set.unknowns[i].scale;
    const std::shared_ptr<const CostMemory::Point> centre = memory_->evaluate(x);
    if (!centre->ok) return false;
    std::copy(centre->residuals.begin(), centre->residuals.end(), residuals);
    if (jacobians == nullptr || jacobians[0] == nullptr) return true;
    // The points of the differences: for each column but the held one, the point above x and
    // the one below (x itself where a bound, or a one-sided difference, cuts that side off).
    struct Side {
      int column;
      std::vector<double> at;
      std::shared_ptr<const CostMemory::Point> point;
    };
    std::vector<Side> sides;
    std::vector<double> span(n, 0.0);
    for (int i = 0; i < n; ++i) {
      if (i == held_) continue;
      const Unknown& u = set.unknowns[i];
      const double step = steps_.empty() ? kJacobianStep * u.scale : steps_[i];
      std::vector<double> plus = x;
      std::vector<double> minus = x;
      plus[i] = std::min(u.upper, x[i] + step);
      minus[i] = std::max(u.lower, x[i] - step);
      // One-sided differences on request, except where that side is cut off by a bound.
      if (differences_ == Differences::Forward && plus[i] > x[i]) minus[i] = x[i];
      if (differences_ == Differences::Backward && minus[i] < x[i]) plus[i] = x[i];
      span[i] = (plus[i] - minus[i]) / u.scale;
      const bool has_high = plus[i] > x[i];
      const bool has_low = minus[i] < x[i];
      sides.push_back({i, std::move(plus), has_high ? nullptr : centre});
      sides.push_back({i, std::move(minus), has_low ? nullptr : centre});
    }
    // Simulated in parallel, each into its own slot: the Jacobian does not depend on the
    // schedule.
    parallel_for(static_cast<int>(sides.size()), threads_, [&](int k) {
      if (!sides[k].point) sides[k].point = memory_->evaluate(sides[k].at);
    });
    for (int r = 0; r < m; ++r) {
      for (int i = 0; i < n; ++i) jacobians[0][r * n + i] = 0.0;  // the held column stays 0
    }
    bool all_simulated = true;
    for (std::size_t k = 0; k < sides.size(); k += 2) {
      const int i = sides[k].column;
      const CostMemory::Point& high = *sides[k].point;
      const CostMemory::Point& low = *sides[k + 1].point;
      if (!high.ok || !low.ok) {
        all_simulated = false;
        continue;
      }
      for (int r = 0; r < m; ++r) {
        jacobians[0][r * n + i] = (high.residuals[r] - low.residuals[r]) / span[i];
      }
    }
    return all_simulated;
  }

 private:
  CostMemory* memory_;
  Differences differences_ = Differences::Central;
  std::vector<double> steps_;
  int threads_ = 1;
  int held_ = -1;
};

// Covariance of the unknowns (SI) from Ceres at the parameter block y (scaled unknowns);
// nullopt when it cannot be computed (singular) or is not finite.
std::optional<std::vector<std::vector<double>>> covariance_at(ceres::Problem* problem, double* y,
                                                              const ParameterSet& set) {
  const int n = set.size();
  // Without residuals (no evidence: the case rules refuse it) there is no Jacobian to invert,
  // and where a simulation of the differences fails Ceres would invert one it could not
  // evaluate (and crash): the Jacobian is evaluated first.
  if (problem->NumResiduals() == 0) return std::nullopt;
  ceres::CRSMatrix jacobian;
  if (!problem->Evaluate(ceres::Problem::EvaluateOptions(), nullptr, nullptr, nullptr, &jacobian)) {
    return std::nullopt;
  }
  ceres::Covariance::Options covariance_options;
  covariance_options.algorithm_type = ceres::DENSE_SVD;
  covariance_options.num_threads = 1;
  ceres::Covariance covariance(covariance_options);
  std::vector<std::pair<const double*, const double*>> blocks = {{y, y}};
  if (!covariance.Compute(blocks, problem)) return std::nullopt;
  std::vector<double> c(static_cast<std::size_t>(n) * n);
  if (!covariance.GetCovarianceBlock(y, y, c.data())) return std::nullopt;
  std::vector<std::vector<double>> si(n, std::vector<double>(n));
  for (int i = 0; i < n; ++i) {
    for (int j = 0; j < n; ++j) {
      si[i][j] = c[i * n + j] * set.unknowns[i].scale * set.unknowns[j].scale;
      if (!std::isfinite(si[i][j])) return std::nullopt;
    }
  }
  return si;
}

struct PolishResult {
  LocalMinimum minimum;
  std::optional<std::vector<std::vector<double>>> covariance;  // SI
  std::string report;
};

// The unknowns as Ceres sees them (each divided by its scale), the residual vector of the
// simulation on them, and the bounds.
struct LeastSquaresProblem {
  std::vector<double> y;
  ceres::Problem problem;
  SimulationCost* cost;  // owned by the problem

  static ceres::Problem::Options owning() {
    ceres::Problem::Options options;
    options.cost_function_ownership = ceres::TAKE_OWNERSHIP;
    return options;
  }

  LeastSquaresProblem(CostMemory* memory, const std::vector<double>& x0, int threads)
      : problem(owning()), cost(new SimulationCost(memory)) {
    cost->set_threads(threads);
    const ParameterSet& set = memory->parameters();
    for (int i = 0; i < set.size(); ++i) y.push_back(x0[i] / set.unknowns[i].scale);
    problem.AddResidualBlock(cost, nullptr, y.data());
    for (int i = 0; i < set.size(); ++i) {
      problem.SetParameterLowerBound(y.data(), i, set.unknowns[i].lower / set.unknowns[i].scale);
      problem.SetParameterUpperBound(y.data(), i, set.unknowns[i].upper / set.unknowns[i].scale);
    }
  }

  // Levenberg-Marquardt for at most `iterations`; true when Ceres reports convergence.
  bool solve(int iterations, std::string* report = nullptr) {
    ceres::Solver::Options options;
    options.minimizer_type = ceres::TRUST_REGION;
    options.trust_region_strategy_type = ceres::LEVENBERG_MARQUARDT;
    options.linear_solver_type = ceres::DENSE_QR;
    options.max_num_iterations = iterations;
    // Ceres' own default: a step that lowers the cost by less than 1e-6 of itself ends the
    // search (RICSAC 1: a chi-square change of 2e-5, which no error bar sees). At 1e-8 the
    // solver crept along the cost's fine structure (RICSAC 1: the chi-square changes by up to
    // 0.3 between speeds 1 mm/s apart), and whether it stopped within its iteration budget
    // depended on round-off (the intersection worked example: 13 iterations, then more than 30
    // after a change of about 1e-8 m in the interface points).
    options.function_tolerance = 1e-6;
    // No line search along the step. With bounds Ceres would search each step with the
    // gradient at every trial point, and each of those is a whole Jacobian here (2n + 1
    // simulations): RICSAC 3's polish spent 906 evaluations on 8 iterations that all ended at
    // the start. Without it a step that does not pay is one simulation and shrinks the trust
    // region, as in plain Levenberg-Marquardt; the bounds still hold, as Ceres projects every
    // step onto them.
    options.max_num_line_search_step_size_iterations = 0;
    options.parameter_tolerance = 1e-7;
    options.logging_type = ceres::SILENT;
    options.minimizer_progress_to_stdout = false;
    options.num_threads = 1;
    ceres::Solver::Summary summary;
    ceres::Solve(options, &problem, &summary);
    if (report != nullptr) *report = summary.BriefReport();
    return summary.termination_type == ceres::CONVERGENCE;
  }

  std::vector<double> values(const ParameterSet& set) const {
    std::vector<double> x(y.size());
    for (std::size_t i = 0; i < y.size(); ++i) x[i] = y[i] * set.unknowns[i].scale;
    return set.clip(x);
  }
};

// Levenberg-Marquardt from `x0` (max_iterations = 0: no iterations, covariance only).
PolishResult ceres_polish(CostMemory* memory, const std::vector<double>& x0, int max_iterations,
                          int threads, bool with_covariance = true) {
  const ParameterSet& set = memory->parameters();
  const int n = set.size();
  LeastSquaresProblem least_squares(memory, x0, threads);
  ceres::Problem& problem = least_squares.problem;
  SimulationCost* cost = least_squares.cost;
  std::vector<double>& y = least_squares.y;
  PolishResult result;
  result.minimum.converged = true;
  // A stopped run has no point to spend on Ceres, which would report the failed first
  // evaluation on stderr.
  if (max_iterations > 0 && !memory->stopped()) {
    result.minimum.converged = least_squares.solve(max_iterations, &result.report);
  }
  result.minimum.values = least_squares.values(set);
  result.minimum.cost = memory->cost(result.minimum.values);
  if (!with_covariance) return result;

  // Covariance of the unknowns from the Jacobian at the optimum (residuals are already
  // divided by their sigmas, so it needs no further scaling).
  //
  // The cost is only piecewise smooth (contact modes switching on and off, time-step
  // quantisation), and a minimum often lies at the edge of one of its jumps. A central
  // difference across the jump measures the jump, not the slope, and gives too small an sd.
  // So the covariance is also computed from forward and from backward differences (4n more
  // simulations), and each unknown gets the largest of the three variances: the side without
  // a jump is the one that measures the trend. For a smooth cost the three agree.
  // Correlations are those of the central one. Found by the noisy round trips of
  // tests/fit/fit_test.cpp (a fit ending at such an edge with its error at 3.2 "sd"): over 88
  // fitted unknowns (5 synthetic cases x 8 noise draws) the RMS of error / sd was 1.25 with
  // central differences alone, 2 of them beyond 3 sd, and 1.08 with this, none beyond 3 sd.
  // The calibration study (tests/fit/calibration_test.cpp) measures the coverage as it is.
  //
  // The steps matter for the same reason. At the fixed small step the differences see the
  // cost's fine structure, whose local slopes are steeper than its trend, and the sd comes out
  // too small where the cost is flat but rough (a weakly determined speed). So the covariance
  // is taken again with each unknown's step at half its sd (never below the fixed step, never
  // beyond a quarter of its range), until the steps agree with the sd they give: the
  // differences then measure the curvature over the error bar itself (fit/fit.md). Found by
  // the calibration study, tests/fit/calibration_test.cpp.
  // No covariance where the simulation fails: Ceres would invert an unevaluated Jacobian.
  if (result.minimum.cost >= kFailedCost || memory->stopped()) return result;
  for (int i = 0; i < n; ++i) y[i] = result.minimum.values[i] / set.unknowns[i].scale;
  const auto covariance_with_steps =
      [&](const std::vector<double>& steps) -> std::optional<std::vector<std::vector<double>>> {
    cost->set_steps(steps);
    cost->set_differences(Differences::Central);
    const std::optional<std::vector<std::vector<double>>> central =
        covariance_at(&problem, y.data(), set);
    if (!central) return std::nullopt;
    std::vector<double> variance(n);
    for (int i = 0; i < n; ++i) variance[i] = (*central)[i][i];
    for (Differences side : {Differences::Forward, Differences::Backward}) {
      cost->set_differences(side);
      if (const auto one_sided = covariance_at(&problem, y.data(), set)) {
        for (int i = 0; i < n; ++i) variance[i] = std::max(variance[i], (*one_sided)[i][i]);
      }
    }
    cost->set_differences(Differences::Central);
    std::vector<std::vector<double>> c = *central;
    for (int i = 0; i < n; ++i) {
      for (int j = 0; j < n; ++j) {
        const double norm = std::sqrt((*central)[i][i] * (*central)[j][j]);
        c[i][j] = norm > 0 ? (*central)[i][j] / norm * std::sqrt(variance[i] * variance[j])
                           : (*central)[i][j];
      }
    }
    return c;
  };
  std::vector<double> steps(n);
  for (int i = 0; i < n; ++i) steps[i] = kJacobianStep * set.unknowns[i].scale;
  std::optional<std::vector<std::vector<double>>> covariance = covariance_with_steps(steps);
  for (int pass = 0; pass < kCovarianceStepPasses && covariance; ++pass) {
    bool changed = false;
    for (int i = 0; i < n; ++i) {
      const Unknown& u = set.unknowns[i];
      const double fixed = kJacobianStep * u.scale;
      const double wanted = std::clamp(0.5 * std::sqrt(std::max(0.0, (*covariance)[i][i])), fixed,
                                       std::max(fixed, 0.25 * (u.upper - u.lower)));
      changed = changed || std::abs(wanted - steps[i]) > 0.25 * steps[i];
      steps[i] = wanted;
    }
    if (!changed) break;
    if (auto wider = covariance_with_steps(steps)) covariance = wider;
  }
  cost->set_steps({});
  result.covariance = covariance;
  return result;
}

// One point of the profile of unknown `held`: the point and its chi-square, minimised over every
// other unknown (Levenberg-Marquardt from `x0`, at most `iterations`) with `held` fixed at `value`,
// the simulations of its differences on up to `threads` threads.
LocalMinimum profile_point(CostMemory* memory, std::vector<double> x0, int held, double value,
                           int iterations, int threads) {
  x0[held] = value;
  const ParameterSet& set = memory->parameters();
  if (set.size() == 1) return {x0, memory->cost(x0), false, "profile"};
  LeastSquaresProblem least_squares(memory, x0, threads);
  least_squares.problem.SetManifold(least_squares.y.data(),
                                    new ceres::SubsetManifold(set.size(), {held}));
  least_squares.cost->set_held(held);
  if (!memory->stopped()) least_squares.solve(iterations);
  std::vector<double> x = least_squares.values(set);
  x[held] = value;
  const double cost = memory->cost(x);
  return {std::move(x), cost, false, "profile of " + set.unknowns[held].name};
}

// The covariance's sd of the unknowns without a prior widened where the profile of the
// chi-square is flatter than its curvature at the optimum says (fit/fit.md, "Standard
// deviations"). For such an unknown, the profile is evaluated at kProfileReach covariance sd
// on either side, and where it has risen by less than 1 there, once more twice as far out; a
// side whose rise is Delta at distance `reach` gives sd' = reach / sqrt(Delta) (exact for a
// quadratic profile), the flatter side counts, and the sd becomes the larger of the two. Rows
// and columns of the covariance are scaled with it, so the correlations stay. A profile point
// below the best cost is said in `notes`: the search stopped short of the minimum there.
std::optional<LocalMinimum> widen_by_profile(CostMemory* memory, const LocalMinimum& best,
                                             int iterations, int threads,
                                             std::vector<std::vector<double>>* covariance,
                                             std::vector<std::string>* notes) {
  const ParameterSet& set = memory->parameters();
  const int n = set.size();
  std::vector<int> profiled;
  for (int i = 0; i < n; ++i) {
    if (!set.unknowns[i].prior && (*covariance)[i][i] > 0) profiled.push_back(i);
  }
  const int points = 2 * static_cast<int>(profiled.size());
  std::vector<double> side_sd(points, 0.0);
  std::vector<LocalMinimum> lowest(points, best);
  parallel_for(points, threads, [&](int k) {
    const int i = profiled[k / 2];
    const Unknown& u = set.unknowns[i];
    const double sd = std::sqrt((*covariance)[i][i]);
    const double direction = k % 2 == 0 ? -1.0 : 1.0;
    double reach_sds = kProfileReach;
    for (int attempt = 0; attempt < 2; ++attempt, reach_sds *= 2.0) {
      const double target =
          std::clamp(best.values[i] + direction * reach_sds * sd, u.lower, u.upper);
      const double reach = std::abs(target - best.values[i]);
      if (reach < 0.25 * sd) return;  // against a bound: nothing to measure on this side
      LocalMinimum point = profile_point(memory, best.values, i, target, iterations, threads);
      const double rise = point.cost - best.cost;
      if (point.cost < lowest[k].cost) lowest[k] = std::move(point);
      // A rise below kMinimumProfileRise (a profile this flat, or one below the best cost) gives
      // reach / sqrt(kMinimumProfileRise), the widest it says.
      side_sd[k] = std::max(side_sd[k], reach / std::sqrt(std::max(rise, kMinimumProfileRise)));
      if (rise >= 1.0 || target == u.lower || target == u.upper) break;
    }
  });
  for (std::size_t p = 0; p < profiled.size(); ++p) {
    const int i = profiled[p];
    const double sd = std::sqrt((*covariance)[i][i]);
    const double widened = std::max({sd, side_sd[2 * p], side_sd[2 * p + 1]});
    const double factor = widened / sd;
    for (int j = 0; j < n; ++j) {
      (*covariance)[i][j] *= factor;
      (*covariance)[j][i] *= factor;
    }
  }
  // The lowest point any profile found, when it lies below the best: the search stopped short
  // of the minimum there, and the fit goes on from it.
  std::optional<LocalMinimum> lower;
  for (std::size_t k = 0; k < lowest.size(); ++k) {
    if (lowest[k].cost < best.cost - kProfileLowerCost &&
        (!lower || lowest[k].cost < lower->cost)) {
      lower = lowest[k];
      const Unknown& u = set.unknowns[profiled[k / 2]];
      std::ostringstream note;
      note << "the profile of " << u.name << " found a cost of " << lowest[k].cost
           << " (below the best " << best.cost << ") at " << u.name << " = "
           << si_to_display(u.dimension, lowest[k].values[profiled[k / 2]]) << " "
           << display_unit(u.dimension)
           << ": the search had stopped short of the minimum, and the fit went on from there";
      notes->push_back(note.str());
    }
  }
  return lower;
}

// Two minima are distinct when some compared unknown differs by more than `fraction` of its
// range. Compared are the unknowns the global stage searches (`compared`, the indices of
// Subspace::free): two minima that differ only in their nuisance parameters are one solution,
// refined and not.
bool distinct(const std::vector<double>& a, const std::vector<double>& b, const UnknownBox& box,
              const std::vector<int>& compared, double fraction) {
  for (int i : compared) {
    if (std::abs(a[i] - b[i]) > fraction * (box.upper[i] - box.lower[i])) return true;
  }
  return false;
}

// Keeps the best of each group of minima that are not distinct, sorted by cost.
std::vector<LocalMinimum> distinct_minima(std::vector<LocalMinimum> all, const UnknownBox& box,
                                          const std::vector<int>& compared, double fraction) {
  std::stable_sort(all.begin(), all.end(),
                   [](const LocalMinimum& a, const LocalMinimum& b) { return a.cost < b.cost; });
  std::vector<LocalMinimum> kept;
  for (const LocalMinimum& m : all) {
    const bool is_new = std::all_of(kept.begin(), kept.end(), [&](const LocalMinimum& k) {
      return distinct(m.values, k.values, box, compared, fraction);
    });
    if (is_new) kept.push_back(m);
  }
  return kept;
}

std::optional<nlopt::algorithm> algorithm_by_name(const std::string& name) {
  static const std::pair<const char*, nlopt::algorithm> kAlgorithms[] = {
      {"LN_SBPLX", nlopt::LN_SBPLX},           {"LN_BOBYQA", nlopt::LN_BOBYQA},
      {"LN_NELDERMEAD", nlopt::LN_NELDERMEAD}, {"LN_COBYLA", nlopt::LN_COBYLA},
      {"GN_DIRECT_L", nlopt::GN_DIRECT_L},     {"GN_CRS2_LM", nlopt::GN_CRS2_LM},
      {"GN_ISRES", nlopt::GN_ISRES},           {"GN_ESCH", nlopt::GN_ESCH},
  };
  for (const auto& [n, a] : kAlgorithms) {
    if (name == n) return a;
  }
  return std::nullopt;
}

}  // namespace

std::vector<std::string> known_optimizers() {
  return {"auto",      "nlopt",       "ceres",      "LN_SBPLX", "LN_BOBYQA", "LN_NELDERMEAD",
          "LN_COBYLA", "GN_DIRECT_L", "GN_CRS2_LM", "GN_ISRES", "GN_ESCH"};
}

const char* fit_status_name(FitStatus status) {
  switch (status) {
    case FitStatus::Converged:
      return "converged";
    case FitStatus::NotConverged:
      return "not_converged";
    case FitStatus::Failed:
      return "failed";
  }
  return "failed";
}

std::optional<double> chi_square_p_value(double cost, int dof) {
  if (dof < 1 || !std::isfinite(cost)) return std::nullopt;
  return Eigen::numext::igammac(0.5 * dof, 0.5 * std::max(0.0, cost));
}

FitQuality fit_quality(const FitSummary& summary) {
  if (summary.status == FitStatus::Failed) return FitQuality::Failed;
  if (!summary.p_value) return FitQuality::Unassessed;
  if (*summary.p_value >= kGoodFitP) return FitQuality::Good;
  if (*summary.p_value >= kPoorFitP) return FitQuality::Questionable;
  return FitQuality::Poor;
}

const char* fit_quality_name(FitQuality quality) {
  switch (quality) {
    case FitQuality::Good:
      return "good";
    case FitQuality::Questionable:
      return "questionable";
    case FitQuality::Poor:
      return "poor";
    case FitQuality::Unassessed:
      return "unassessed";
    case FitQuality::Failed:
      return "failed";
  }
  return "failed";
}

std::vector<Problem> FitOptions::validate() const {
  std::vector<Problem> problems;
  const auto names = known_optimizers();
  if (std::find(names.begin(), names.end(), optimizer) == names.end()) {
    std::string list;
    for (const std::string& n : names) list += (list.empty() ? "" : ", ") + n;
    problems.push_back(
        {"fit.optimizer", "unknown optimizer '" + optimizer + "'; expected one of " + list});
  }
  if (starts < 0) problems.push_back({"fit.starts", "must be >= 0"});
  if (threads < 1) problems.push_back({"threads", "must be >= 1"});
  if (!(max_wall_seconds >= 0) || !std::isfinite(max_wall_seconds)) {
    problems.push_back({"fit.max_wall_seconds", "must be a finite number >= 0 s (0: no limit)"});
  }
  if (max_evaluations < 0) problems.push_back({"fit.max_evaluations", "must be >= 0 (0: none)"});
  if (seeds.size() != seed_names.size()) problems.push_back({"seeds", "one name per seed"});
  return problems;
}

namespace {

// No unknown is less certain than its range allows: where the evidence leaves it free across
// the whole range, its distribution there is the uniform one of the bounds, whose sd is
// (upper - lower) / sqrt(12). An sd beyond that (a heading's 20.1 deg on a +-10 deg window) is
// cut to it, its row and column of the covariance with it, and flagged as the range's.
void limit_to_ranges(const UnknownBox& box, std::vector<std::vector<double>>* covariance,
                     std::vector<bool>* set_by_range) {
  const std::size_t n = box.lower.size();
  set_by_range->assign(n, false);
  for (std::size_t i = 0; i < n; ++i) {
    const double sd = std::sqrt(std::max(0.0, (*covariance)[i][i]));
    const double uniform = (box.upper[i] - box.lower[i]) / std::sqrt(12.0);
    if (!(sd > uniform)) continue;
    (*set_by_range)[i] = true;
    const double factor = uniform / sd;
    for (std::size_t j = 0; j < n; ++j) {
      (*covariance)[i][j] *= factor;
      (*covariance)[j][i] *= factor;
    }
  }
}

// Stage 4 and 5 of the search from `best`: the Levenberg-Marquardt polish (optimizer auto; the
// single-stage choices take the covariance only), the covariance with its curvature sd, and the
// profile widening. Updates `best`, the covariance and the summary's notes and curvature sd;
// returns a profile point below the best, if one was found.
std::optional<LocalMinimum> polish_and_measure(
    CostMemory* memory, const FitOptions& options, LocalMinimum* best,
    std::optional<std::vector<std::vector<double>>>* covariance, FitSummary* summary) {
  const int n = memory->parameters().size();
  const bool polish = options.optimizer == "auto";
  const PolishResult polished =
      ceres_polish(memory, best->values, polish ? options.polish_iterations : 0, options.threads);
  if (polish) {
    summary->notes.push_back("Ceres Levenberg-Marquardt polish: " + polished.report);
    if (polished.minimum.cost <= best->cost) {
      best->values = polished.minimum.values;
      best->cost = polished.minimum.cost;
      best->converged = best->converged || polished.minimum.converged;
    }
  }
  *covariance = polished.covariance;
  if (!*covariance) return std::nullopt;
  std::vector<double> curvature(n);
  for (int i = 0; i < n; ++i) curvature[i] = std::sqrt(std::max(0.0, (**covariance)[i][i]));
  summary->sd_curvature = curvature;
  return widen_by_profile(memory, *best, kProfileIterations, options.threads, &**covariance,
                          &summary->notes);
}

// A fit that a guard (RunGuard) stopped: not converged, and without the uncertainty, which the
// stopped stages could not finish.
void mark_stopped(const std::string& reason, FitSummary* summary) {
  summary->status = FitStatus::NotConverged;
  summary->stopped_by = reason;
  summary->message = "stopped before converging: " + reason +
                     "; the values are the best point found before it, without an sd";
  summary->sd.reset();
  summary->sd_curvature.reset();
  summary->covariance.reset();
}

// A run that its guards stopped before the search had a point that simulated: the case's
// start values `start`, evaluated once, reported as the best point found.
FitSummary stopped_before_search(const ResidualModel& model, const std::vector<double>& start,
                                 const std::string& reason) {
  FitSummary summary;
  summary.values = start;
  summary.best = model.evaluate(start);
  summary.evaluations = 1;
  summary.simulations = 1;
  summary.degrees_of_freedom = model.measurement_count() - model.parameters().size();
  summary.at_bound.assign(start.size(), false);
  if (!summary.best.ok) {
    summary.status = FitStatus::Failed;
    summary.message =
        reason + ", and the simulation at the case's start values failed: " + summary.best.failure;
    return summary;
  }
  summary.cost = summary.best.cost;
  summary.p_value = chi_square_p_value(summary.cost, summary.degrees_of_freedom);
  summary.minima.push_back({start, summary.cost, false, "case start values"});
  mark_stopped(reason, &summary);
  return summary;
}

}  // namespace

FitSummary fit(const ResidualModel& model, const FitOptions& options) {
  FitSummary summary;
  const std::vector<Problem> problems = options.validate();
  if (!problems.empty()) {
    summary.message = problems.front().to_string();
    return summary;
  }
  const ParameterSet& set = model.parameters();
  const int n = set.size();
  const UnknownBox box(set);
  RunGuard guard(options);
  CostMemory memory(model, &guard);
  // Evaluations run outside the memory (the full results at the end), counted with its requests.
  long full_evaluations = 0;
  summary.degrees_of_freedom = model.measurement_count() - n;

  // The global stage searches the unknowns without a prior; those with one (the nuisance
  // parameters, a configuration known to within its prior) stay at their prior means there
  // and are fitted from the refinement on.
  std::vector<double> nominal = set.start_values();
  Subspace search;
  for (int i = 0; i < n; ++i) {
    if (set.unknowns[i].prior) {
      nominal[i] =
          std::clamp(set.unknowns[i].prior->mean, set.unknowns[i].lower, set.unknowns[i].upper);
    } else {
      search.free.push_back(i);
    }
  }
  search.base = nominal;
  if (search.free.empty()) search = whole_space(nominal);
  const int searched = static_cast<int>(search.free.size());

  // Start points: the seeds, the case's own values, then quasi-random points.
  std::vector<LocalMinimum> starts;
  for (std::size_t i = 0; i < options.seeds.size(); ++i) {
    starts.push_back({set.clip(options.seeds[i]), 0, false, options.seed_names[i]});
  }
  starts.push_back({nominal, 0, false, "case start values"});
  for (const auto& z : quasi_random_points(options.starts, searched, options.random_seed)) {
    starts.push_back({search.full(box, z), 0, false, "quasi-random start"});
  }
  const int start_count = static_cast<int>(starts.size());
  const auto start_seed = [&](int i) { return options.random_seed * 1000003ULL + i; };

  // Where the simulation fails at every start point (vehicles overlapping at the start, say),
  // the searches would spend their whole budget on failures: the fit ends here.
  std::vector<char> start_failed(start_count, 0);
  parallel_for(start_count, options.threads,
               [&](int i) { start_failed[i] = memory.cost(starts[i].values) >= kFailedCost; });
  if (guard.stopped()) return stopped_before_search(model, nominal, guard.reason());
  if (std::all_of(start_failed.begin(), start_failed.end(), [](char f) { return f != 0; })) {
    ++full_evaluations;
    const Evaluation first = model.evaluate(starts.front().values);
    summary.status = FitStatus::Failed;
    summary.message = "the simulation failed at every start point (" + first.failure + ")";
    summary.evaluations = memory.requests() + full_evaluations;
    summary.simulations = memory.simulations() + full_evaluations;
    return summary;
  }

  std::vector<LocalMinimum> found(start_count);
  std::optional<std::vector<std::vector<double>>> covariance;
  const std::optional<nlopt::algorithm> single_algorithm = algorithm_by_name(options.optimizer);
  Progress progress(options.progress, start_count);

  if (options.optimizer == "ceres") {
    // Levenberg-Marquardt alone from every start.
    parallel_for(start_count, options.threads, [&](int i) {
      found[i] = ceres_polish(&memory, starts[i].values, options.polish_iterations * 2, 1).minimum;
      found[i].origin = starts[i].origin;
      progress.tick();
    });
    summary.notes.push_back("Ceres Levenberg-Marquardt from every start");
  } else if (single_algorithm) {
    parallel_for(start_count, options.threads, [&](int i) {
      found[i] = nlopt_search(&memory, box, *single_algorithm, starts[i].values,
                              options.refine_evaluations_per_unknown * n, 1e-5, start_seed(i));
      found[i].origin = starts[i].origin;
      progress.tick();
    });
    summary.notes.push_back("NLopt " + options.optimizer + " from every start");
  } else {
    // Global stage: a short derivative-free local search (Subplex) from every start, in the
    // unknowns of the event.
    parallel_for(start_count, options.threads, [&](int i) {
      found[i] =
          nlopt_search(&memory, box, search, nlopt::LN_SBPLX, starts[i].values,
                       options.global_evaluations_per_unknown * searched, 1e-3, start_seed(i));
      found[i].origin = starts[i].origin;
      progress.tick();
    });
    std::vector<LocalMinimum> basins =
        distinct_minima(found, box, search.free, options.distinct_fraction);
    const int refine = std::min<int>(options.basins, static_cast<int>(basins.size()));
    std::vector<LocalMinimum> refined(refine);
    parallel_for(refine, options.threads, [&](int i) {
      refined[i] = nlopt_search(&memory, box, nlopt::LN_SBPLX, basins[i].values,
                                options.refine_evaluations_per_unknown * n, 1e-6,
                                start_seed(start_count + i));
      refined[i].origin = basins[i].origin;
      if (refined[i].cost > basins[i].cost) refined[i] = basins[i];
    });
    std::ostringstream note;
    note << "NLopt Subplex from " << start_count << " starts";
    if (searched < n) {
      note << " over the " << searched << " unknowns without a prior (the " << n - searched
           << " with a prior at their prior means)";
    }
    note << ", " << refine << " distinct basins refined over all " << n << " unknowns";
    summary.notes.push_back(note.str());
    found.insert(found.end(), refined.begin(), refined.end());
  }

  std::vector<LocalMinimum> minima =
      distinct_minima(found, box, search.free, options.distinct_fraction);
  if ((minima.empty() || minima.front().cost >= kFailedCost) && guard.stopped()) {
    return stopped_before_search(model, nominal, guard.reason());
  }
  if (minima.empty() || minima.front().cost >= kFailedCost) {
    summary.status = FitStatus::Failed;
    summary.message = "every simulation of the search failed numerically";
    summary.evaluations = memory.requests() + full_evaluations;
    summary.simulations = memory.simulations() + full_evaluations;
    return summary;
  }
  LocalMinimum best = minima.front();
  // Polish and uncertainty; where a profile finds a lower cost, the fit goes on from that point
  // (fit/fit.md, the search, step 5), at most kProfileRestarts times.
  std::optional<LocalMinimum> lower;
  for (int round = 0; round <= kProfileRestarts; ++round) {
    if (lower) best = *lower;
    lower = polish_and_measure(&memory, options, &best, &covariance, &summary);
    minima.front() = best;
    if (!lower) break;
  }

  summary.values = best.values;
  summary.cost = best.cost;
  summary.p_value = chi_square_p_value(best.cost, summary.degrees_of_freedom);
  summary.minima = minima;
  for (std::size_t i = 1; i < minima.size(); ++i) {
    if (minima[i].cost <=
        best.cost + options.alternative_margin + options.alternative_fraction * best.cost) {
      summary.alternatives.push_back(minima[i]);
    }
  }
  summary.at_bound.resize(n);
  for (int i = 0; i < n; ++i) {
    const double tolerance = 1e-6 * (box.upper[i] - box.lower[i]);
    summary.at_bound[i] =
        best.values[i] <= box.lower[i] + tolerance || best.values[i] >= box.upper[i] - tolerance;
  }
  if (covariance) {
    limit_to_ranges(box, &*covariance, &summary.sd_set_by_range);
    summary.covariance = covariance;
    std::vector<double> sd(n);
    for (int i = 0; i < n; ++i) sd[i] = std::sqrt(std::max(0.0, (*covariance)[i][i]));
    summary.sd = sd;
  }
  ++full_evaluations;
  summary.best = model.evaluate(best.values);
  summary.evaluations = memory.requests() + full_evaluations;
  summary.simulations = memory.simulations() + full_evaluations;
  if (!summary.best.ok) {
    summary.status = FitStatus::Failed;
    summary.message = "the simulation at the best fit failed: " + summary.best.failure;
  } else if (best.converged) {
    summary.status = FitStatus::Converged;
    summary.message = "converged";
  } else {
    summary.status = FitStatus::NotConverged;
    summary.message = "the search stopped at its evaluation budget before converging";
  }
  if (guard.stopped() && summary.best.ok) mark_stopped(guard.reason(), &summary);
  return summary;
}

namespace {

// A copy of the scenario with every measured value perturbed by a normal draw of its sigma; a
// crush profile also by the model error the metric assumes for it (one common offset and a
// shape error per station, ResidualOptions), so that the spread is that of the chi-square.
Scenario perturbed_evidence(const Scenario& base, const ResidualOptions& model_error,
                            std::mt19937_64& rng) {
  Scenario s = base;
  std::normal_distribution<double> normal(0.0, 1.0);
  auto jitter = [&](double value, double sigma) { return value + sigma * normal(rng); };
  for (RestEvidence& r : s.evidence.rest) {
    r.position = {jitter(r.position.x(), r.sigma_position),
                  jitter(r.position.y(), r.sigma_position)};
    if (r.heading) r.heading = jitter(*r.heading, r.sigma_heading);
  }
  for (PositionEvidence& p : s.evidence.positions) {
    p.position = {jitter(p.position.x(), p.sigma_position),
                  jitter(p.position.y(), p.sigma_position)};
    if (p.heading) p.heading = jitter(*p.heading, p.sigma_heading);
  }
  for (MarkEvidence& m : s.evidence.marks) {
    for (Vec2& point : m.points) point = {jitter(point.x(), m.sigma), jitter(point.y(), m.sigma)};
  }
  for (CrushEvidence& c : s.evidence.crush) {
    const double deepest = *std::max_element(c.depths.begin(), c.depths.end());
    const double offset = model_error.crush_offset_sd * normal(rng);
    const double shape = model_error.crush_shape_fraction * std::max(0.0, deepest);
    for (double& d : c.depths) {
      d = std::max(0.0, jitter(d + offset, std::hypot(c.sigma, shape)));
    }
  }
  for (DepartureEvidence& d : s.evidence.departure) {
    d.direction = jitter(d.direction, d.sigma_direction);
    if (d.speed) d.speed = std::max(0.0, jitter(*d.speed, d.sigma_speed));
    if (d.yaw_rate) d.yaw_rate = jitter(*d.yaw_rate, d.sigma_yaw_rate);
  }
  for (ScalarEvidence& e : s.evidence.delta_v) e.value = std::max(0.0, jitter(e.value, e.sigma));
  for (ScalarEvidence& e : s.evidence.speed) e.value = std::max(0.0, jitter(e.value, e.sigma));
  perturb_edr(&s.evidence.edr, rng);
  return s;
}

void apply_uncertain(const UncertainInput& input, double value, Scenario* s) {
  switch (input.kind) {
    case UncertainInput::Kind::SurfaceFriction:
      s->surface.friction = value;
      break;
    case UncertainInput::Kind::InterVehicleFriction:
      s->simulation.inter_vehicle_friction = value;
      break;
    case UncertainInput::Kind::StiffnessScale:
      if (auto& structure = s->vehicles[input.vehicle].structure) {
        scale_stiffness(&*structure, value);
      }
      break;
  }
}

Percentiles percentiles(std::vector<double> values) {
  Percentiles p;
  if (values.empty()) return p;
  std::sort(values.begin(), values.end());
  // Linear interpolation between order statistics (type 7 of Hyndman & Fan).
  auto at = [&](double q) {
    const double position = q * static_cast<double>(values.size() - 1);
    const std::size_t k = static_cast<std::size_t>(std::floor(position));
    const double w = position - static_cast<double>(k);
    return k + 1 < values.size() ? values[k] + w * (values[k + 1] - values[k]) : values[k];
  };
  p.p05 = at(0.05);
  p.p50 = at(0.50);
  p.p95 = at(0.95);
  return p;
}

}  // namespace

std::vector<MonteCarloSample> monte_carlo_samples(const ResidualModel& model,
                                                  const std::vector<double>& best_values, int first,
                                                  int count,
                                                  const std::vector<UncertainInput>& uncertain,
                                                  const FitOptions& options) {
  const std::size_t vehicles = model.base().vehicles.size();
  std::vector<MonteCarloSample> samples(static_cast<std::size_t>(std::max(0, count)));
  Progress progress(options.progress, count);
  FitOptions guards = options;
  guards.max_evaluations = 0;  // a budget of the search; each re-fit has its own
  RunGuard guard(guards);
  parallel_for(count, options.threads, [&](int k) {
    const int s = first + k;
    // Each sample has its own generator, seeded from the fit's seed and its index, so the
    // draws depend neither on the thread schedule nor on how the samples are split up.
    std::mt19937_64 rng(options.random_seed * 7919ULL +
                        104729ULL * static_cast<std::uint64_t>(s + 1));
    Scenario sample = perturbed_evidence(model.base(), model.options(), rng);
    for (const UncertainInput& input : uncertain) {
      std::uniform_real_distribution<double> range(input.min, input.max);
      apply_uncertain(input, range(rng), &sample);
    }
    // The priors are measurements too (of the model's inputs): each sample draws their means
    // from them, as it draws the evidence from its sigmas.
    ParameterSet sample_parameters = model.parameters();
    std::normal_distribution<double> normal(0.0, 1.0);
    for (Unknown& u : sample_parameters.unknowns) {
      if (!u.prior) continue;
      const double draw = u.prior->sd * normal(rng);
      u.prior->mean = u.prior->log_normal ? u.prior->mean * std::exp(draw) : u.prior->mean + draw;
    }
    const ResidualModel sample_model(sample, sample_parameters, model.options());
    CostMemory memory(sample_model, &guard);
    // The re-fit is Levenberg-Marquardt from the best fit: it solves the perturbed problem's
    // linearisation and follows it, so on a near-linear cost it lands on the perturbed
    // evidence's own minimum (tests/cli/fit_cli_test.cpp, FitMonteCarlo). A derivative-free
    // search from the best fit (Subplex, until this was measured) stays where it starts on a
    // piecewise-smooth cost: the intersection worked example's 5-95 % bands were 0.13-0.6 of
    // 2 x 1.645 sd with it, 0.24-0.88 with this, at a fifth of the cost.
    LocalMinimum refit =
        ceres_polish(&memory, best_values, options.polish_iterations, 1, false).minimum;
    const Evaluation e = sample_model.evaluate(refit.values);
    MonteCarloSample& out = samples[static_cast<std::size_t>(k)];
    out.stopped = guard.stopped();
    if (e.ok && refit.cost < kFailedCost && !out.stopped) {
      out.ok = true;
      out.values = refit.values;
      for (std::size_t v = 0; v < vehicles; ++v) {
        out.delta_v.push_back(e.simulation.vehicles[v].delta_v);
      }
    }
    progress.tick();
  });
  return samples;
}

MonteCarloSummary combine_monte_carlo(const std::vector<MonteCarloSample>& samples, int unknowns,
                                      std::size_t vehicles) {
  MonteCarloSummary out;
  out.samples = static_cast<int>(samples.size());
  std::vector<std::vector<double>> per_unknown(static_cast<std::size_t>(std::max(0, unknowns)));
  std::vector<std::vector<double>> per_vehicle(vehicles);
  for (const MonteCarloSample& sample : samples) {
    if (!sample.ok) {
      ++out.failed;
      if (sample.stopped) ++out.stopped;
      continue;
    }
    out.values.push_back(sample.values);
    for (std::size_t i = 0; i < per_unknown.size(); ++i) {
      per_unknown[i].push_back(sample.values[i]);
    }
    for (std::size_t v = 0; v < vehicles; ++v) per_vehicle[v].push_back(sample.delta_v[v]);
  }
  for (auto& u : per_unknown) out.unknowns.push_back(percentiles(u));
  for (auto& v : per_vehicle) out.delta_v.push_back(percentiles(v));
  return out;
}

MonteCarloSummary monte_carlo(const ResidualModel& model, const FitSummary& best, int samples,
                              const std::vector<UncertainInput>& uncertain,
                              const FitOptions& options) {
  return combine_monte_carlo(
      monte_carlo_samples(model, best.values, 0, samples, uncertain, options),
      model.parameters().size(), model.base().vehicles.size());
}

}  // namespace smacfit
