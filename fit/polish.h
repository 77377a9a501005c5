// Stage 4 of the fit (fit/fit.md, "The search"): the Levenberg-Marquardt polish with Ceres on
// the residual vector, with a Jacobian of the simulation's own finite differences. The residual
// function and the least-squares problem are shared with the covariance and the profiles
// (fit/uncertainty.h). Internal to fit/.
#pragma once

#include <ceres/ceres.h>

#include <string>
#include <vector>

#include "fit/cost_memory.h"

namespace smacfit::fitting {

// Finite-difference step of the Levenberg-Marquardt Jacobian, in units of each unknown's scale
// (0.05 m/s, 0.05 deg, 5 mm, ...): large enough to step over the simulation's small
// discontinuities (time-step quantisation, contact on/off of single vectors), small enough to
// resolve the cost's curvature (fit/fit.md).
inline constexpr double kJacobianStep = 0.05;

// How the Jacobian's differences are taken: central (the default), or one-sided (for the
// covariance, see covariance_at_minimum).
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
                double** jacobians) const override;

 private:
  CostMemory* memory_;
  Differences differences_ = Differences::Central;
  std::vector<double> steps_;
  int threads_ = 1;
  int held_ = -1;
};

// The unknowns as Ceres sees them (each divided by its scale), the residual vector of the
// simulation on them, and the bounds.
struct LeastSquaresProblem {
  std::vector<double> y;
  ceres::Problem problem;
  SimulationCost* cost;  // owned by the problem

  LeastSquaresProblem(CostMemory* memory, const std::vector<double>& x0, int threads);

  // Levenberg-Marquardt for at most `iterations`; true when Ceres reports convergence.
  bool solve(int iterations, std::string* report = nullptr);

  std::vector<double> values(const ParameterSet& set) const {
    std::vector<double> x(y.size());
    for (std::size_t i = 0; i < y.size(); ++i) x[i] = y[i] * set.unknowns[i].scale;
    return set.clip(x);
  }
};

// Levenberg-Marquardt from `x0` for at most `max_iterations` (0: none, the point is `x0` in the
// solver's units, clipped), the simulations of the Jacobian's differences on up to `threads`
// threads. `report` receives Ceres' brief report of the iterations.
LocalMinimum levenberg_marquardt(CostMemory* memory, const std::vector<double>& x0,
                                 int max_iterations, int threads, std::string* report = nullptr);

}  // namespace smacfit::fitting
