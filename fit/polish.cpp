#include "fit/polish.h"

#include <algorithm>
#include <memory>

#include "fit/parallel_for.h"

namespace smacfit::fitting {

namespace {

// The problem owns its cost function.
ceres::Problem::Options owning() {
  ceres::Problem::Options options;
  options.cost_function_ownership = ceres::TAKE_OWNERSHIP;
  return options;
}

}  // namespace

bool SimulationCost::Evaluate(double const* const* parameters, double* residuals,
                              double** jacobians) const {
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

LeastSquaresProblem::LeastSquaresProblem(CostMemory* memory, const std::vector<double>& x0,
                                         int threads)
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
bool LeastSquaresProblem::solve(int iterations, std::string* report) {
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

LocalMinimum levenberg_marquardt(CostMemory* memory, const std::vector<double>& x0,
                                 int max_iterations, int threads, std::string* report) {
  const ParameterSet& set = memory->parameters();
  LeastSquaresProblem least_squares(memory, x0, threads);
  LocalMinimum minimum;
  minimum.converged = true;
  // A stopped run has no point to spend on Ceres, which would report the failed first
  // evaluation on stderr.
  if (max_iterations > 0 && !memory->stopped()) {
    minimum.converged = least_squares.solve(max_iterations, report);
  }
  minimum.values = least_squares.values(set);
  minimum.cost = memory->cost(minimum.values);
  return minimum;
}

}  // namespace smacfit::fitting
