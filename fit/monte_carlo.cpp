#include "fit/monte_carlo.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <random>

#include "fit/cost_memory.h"
#include "fit/edr.h"
#include "fit/parallel_for.h"
#include "fit/polish.h"

namespace smacfit {

using fitting::CostMemory;
using fitting::kFailedCost;
using fitting::Progress;
using fitting::RunGuard;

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
      apply_unknown(input.kind, input.vehicle, range(rng), &sample);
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
    const LocalMinimum refit =
        fitting::levenberg_marquardt(&memory, best_values, options.polish_iterations, 1);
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
