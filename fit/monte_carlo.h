// The Monte Carlo uncertainty of a fit (fit/fit.md, "Monte Carlo"): re-fits with the evidence
// perturbed by its sigmas, the priors' means drawn from them and declared uncertain inputs drawn
// from their ranges, each from the best fit, on the threads. Declared through fit/fitter.h.
#pragma once

#include <cstddef>
#include <vector>

#include "fit/fit_spec.h"

namespace smacfit {

class ResidualModel;
struct FitOptions;
struct FitSummary;

struct Percentiles {
  double p05 = 0;
  double p50 = 0;
  double p95 = 0;
};

struct MonteCarloSummary {
  int samples = 0;
  int failed = 0;                           // samples whose re-fit failed (left out)
  int stopped = 0;                          // of which stopped by the run's guards
  std::vector<Percentiles> unknowns;        // per unknown, SI
  std::vector<Percentiles> delta_v;         // per vehicle, m/s
  std::vector<std::vector<double>> values;  // per sample, SI (for histograms)
};

MonteCarloSummary monte_carlo(const ResidualModel& model, const FitSummary& best, int samples,
                              const std::vector<UncertainInput>& uncertain,
                              const FitOptions& options);

// The same run split up, for spreading the samples over processes or machines: sample i
// (0-based) draws its evidence from a generator seeded from options.random_seed and i alone,
// and re-fits from `best_values`, so any split gives the samples of one monte_carlo() run.
struct MonteCarloSample {
  bool ok = false;              // the re-fit succeeded (a failed one is counted, left out)
  std::vector<double> values;   // SI, per unknown
  std::vector<double> delta_v;  // m/s, per vehicle
  bool stopped = false;         // the run's guards stopped it (FitOptions::max_wall_seconds)
};
// Samples [first, first + count), in index order. The wall-clock guard of `options` (from this
// call's start) stops the samples still running; those are failed and stopped.

std::vector<MonteCarloSample> monte_carlo_samples(const ResidualModel& model,
                                                  const std::vector<double>& best_values, int first,
                                                  int count,
                                                  const std::vector<UncertainInput>& uncertain,
                                                  const FitOptions& options);
// The summary of samples 0 .. N-1 given in index order: monte_carlo() = this of all of them.
MonteCarloSummary combine_monte_carlo(const std::vector<MonteCarloSample>& samples, int unknowns,
                                      std::size_t vehicles);

}  // namespace smacfit
