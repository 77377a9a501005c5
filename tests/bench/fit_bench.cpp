// Speed of the automatic fit (the `smacfit fit` issue). Targets: RICSAC 1 with its two unknown
// speeds (crush + departure evidence, CRASH3 seed, the case's fit settings) in under 5 s on 2
// threads; a six-unknown variant (both speeds, both headings, V2's x and y) in under 30 s.
// Each fit runs once per repetition (a fit takes seconds); the counters give the simulations
// run, their rate, and the fitted values, so a speed-up that changes the answer shows.
// Run: build/bench/fit_bench
#include <benchmark/benchmark.h>

#include <algorithm>
#include <chrono>
#include <string>
#include <vector>

#include "fit/crash3_seed.h"
#include "fit/fitter.h"
#include "fit/posterior.h"
#include "tools/case/case_reader.h"

namespace smacfit {
namespace {

CaseFile ricsac1() {
  CaseReadResult read = read_case_file(std::string(SMACFIT_SOURCE_DIR) + "/cases/ricsac-01.yaml");
  if (!read.ok()) std::abort();
  return read.case_file;
}

UnknownSpec unknown(const Scenario& s, const std::string& name, UnknownKind kind,
                    const std::string& vehicle, std::optional<double> within = std::nullopt) {
  UnknownSpec u;
  u.name = vehicle + "." + name;
  u.kind = kind;
  u.vehicle = s.vehicle_index(vehicle);
  u.within = within;
  return u;
}

// The fit's options as the command sets them: the case's fit settings, the CRASH3 seed, 2 threads.
FitOptions command_fit_options(const Scenario& scenario, const FitSpec& spec,
                               const ParameterSet& parameters) {
  FitOptions options;
  options.optimizer = spec.optimizer;
  options.starts = spec.starts;
  options.random_seed = spec.random_seed;
  options.threads = 2;
  add_crash3_seed(crash3_seed(scenario, parameters), &options);
  return options;
}

// The fit as the command runs it: the case's fit settings, the CRASH3 seed, 2 threads.
void run_fit(benchmark::State& state, const CaseFile& case_file, const FitSpec& spec) {
  std::vector<Problem> problems;
  const ParameterSet parameters = build_parameters(case_file.scenario, spec, &problems);
  if (!problems.empty()) {
    const std::string problem = problems.front().to_string();
    state.SkipWithError(problem.c_str());
    return;
  }
  const FitOptions options = command_fit_options(case_file.scenario, spec, parameters);
  const ResidualModel model(case_file.scenario, parameters, residual_options(spec));
  FitSummary summary;
  double seconds = 0;
  for (auto _ : state) {
    const auto start = std::chrono::steady_clock::now();
    summary = fit(model, options);
    seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    // Not DoNotOptimize(summary.cost): with this compiler and Google Benchmark its "+r" asm on
    // a double lvalue left garbage in summary.cost (6.9e-310).
    benchmark::ClobberMemory();
  }
  state.counters["evaluations"] = static_cast<double>(summary.evaluations);
  state.counters["simulations"] = static_cast<double>(summary.simulations);
  state.counters["sims_per_s"] = static_cast<double>(summary.simulations) / seconds;
  state.counters["chi_square"] = summary.cost;
  state.counters["V1_speed"] = summary.values.empty() ? 0.0 : summary.values[0];
  state.counters["V2_speed"] = summary.values.size() < 2 ? 0.0 : summary.values[1];
  state.counters["converged"] = summary.status == FitStatus::Converged ? 1.0 : 0.0;
}

// RICSAC 1 as the case file gives it: both start speeds and the default nuisance parameters
// (both stiffness factors, restitution, inter-vehicle friction).
void BM_FitRicsac1TwoSpeeds(benchmark::State& state) {
  const CaseFile case_file = ricsac1();
  run_fit(state, case_file, case_file.fit);
}
BENCHMARK(BM_FitRicsac1TwoSpeeds)->Unit(benchmark::kSecond)->Iterations(1)->UseRealTime();

// The same with the model given exactly (model_uncertainty.nuisance: none): the two speeds
// alone, as before the nuisance parameters.
void BM_FitRicsac1TwoSpeedsNoNuisance(benchmark::State& state) {
  const CaseFile case_file = ricsac1();
  FitSpec spec = case_file.fit;
  spec.model_uncertainty.automatic = false;
  run_fit(state, case_file, spec);
}
BENCHMARK(BM_FitRicsac1TwoSpeedsNoNuisance)->Unit(benchmark::kSecond)->Iterations(1)->UseRealTime();

// Six unknowns: both speeds, both headings (+-5 deg) and V2's impact position (+-0.3 m).
void BM_FitRicsac1SixUnknowns(benchmark::State& state) {
  const CaseFile case_file = ricsac1();
  const Scenario& s = case_file.scenario;
  FitSpec spec = case_file.fit;
  spec.unknowns = {unknown(s, "speed", UnknownKind::Speed, "V1"),
                   unknown(s, "speed", UnknownKind::Speed, "V2"),
                   unknown(s, "heading", UnknownKind::Heading, "V1", 5.0 * kDegToRad),
                   unknown(s, "heading", UnknownKind::Heading, "V2", 5.0 * kDegToRad),
                   unknown(s, "x", UnknownKind::X, "V2", 0.3),
                   unknown(s, "y", UnknownKind::Y, "V2", 0.3)};
  run_fit(state, case_file, spec);
}
BENCHMARK(BM_FitRicsac1SixUnknowns)->Unit(benchmark::kSecond)->Iterations(1)->UseRealTime();

// The posterior of RICSAC 1's six unknowns (both speeds, both stiffness factors, restitution,
// inter-vehicle friction) after its fit, on 2 threads, sampled to convergence (ESS >= 400 and
// split-R-hat <= 1.01 for every unknown): the target is 90 s (issue "One honest uncertainty").
// The time is the sampler's alone; the counters give the simulations and the figures of
// convergence.
void BM_PosteriorRicsac1SixUnknowns(benchmark::State& state) {
  const CaseFile case_file = ricsac1();
  std::vector<Problem> problems;
  const ParameterSet parameters = build_parameters(case_file.scenario, case_file.fit, &problems);
  const ResidualModel model(case_file.scenario, parameters, residual_options(case_file.fit));
  FitOptions options;
  options.starts = case_file.fit.starts;
  options.random_seed = case_file.fit.random_seed;
  options.threads = 2;
  add_crash3_seed(crash3_seed(case_file.scenario, parameters), &options);
  const FitSummary summary = fit(model, options);
  PosteriorOptions posterior_options;
  posterior_options.samples = static_cast<int>(state.range(0));
  posterior_options.threads = 2;
  PosteriorSummary posterior;
  for (auto _ : state) {
    posterior = sample_posterior(model, summary, posterior_options);
    benchmark::ClobberMemory();
  }
  double lowest_ess = 1e300;
  double highest_rhat = 0;
  for (std::size_t i = 0; i < posterior.diagnostics.ess.size(); ++i) {
    lowest_ess = std::min(lowest_ess, posterior.diagnostics.ess[i]);
    highest_rhat = std::max(highest_rhat, posterior.diagnostics.split_rhat[i]);
  }
  state.counters["simulations"] = static_cast<double>(posterior.evaluations);
  state.counters["lowest_ess"] = lowest_ess;
  state.counters["highest_rhat"] = highest_rhat;
  state.counters["converged"] = posterior.converged ? 1.0 : 0.0;
  state.counters["V1_median"] = posterior.unknowns.empty() ? 0.0 : posterior.unknowns[0].median;
}
BENCHMARK(BM_PosteriorRicsac1SixUnknowns)
    ->Arg(30000)
    ->Unit(benchmark::kSecond)
    ->Iterations(1)
    ->UseRealTime();

// `--posterior auto` on each bundled fit case (issue target: converged, ESS >= 400 and split-R-hat
// <= 1.01 for every unknown, in <= 90 s on 2 threads): the fit as the command runs it, then the
// posterior sampled until converged, timed alone. Counters: the simulations and kept samples it
// took, whether it converged, and the fit's own seconds.
const std::vector<std::string>& bundled_fit_cases() {
  static const std::vector<std::string> cases = {"ricsac-01", "ricsac-03", "ricsac-08",
                                                 "intersection-synthetic", "edr-synthetic"};
  return cases;
}

void BM_PosteriorUntilConverged(benchmark::State& state) {
  const std::string& name = bundled_fit_cases()[static_cast<std::size_t>(state.range(0))];
  state.SetLabel(name);
  CaseReadResult read =
      read_case_file(std::string(SMACFIT_SOURCE_DIR) + "/cases/" + name + ".yaml");
  if (!read.ok()) std::abort();
  const CaseFile& case_file = read.case_file;
  std::vector<Problem> problems;
  const ParameterSet parameters = build_parameters(case_file.scenario, case_file.fit, &problems);
  const ResidualModel model(case_file.scenario, parameters, residual_options(case_file.fit));
  const FitOptions options = command_fit_options(case_file.scenario, case_file.fit, parameters);
  const auto fit_start = std::chrono::steady_clock::now();
  const FitSummary summary = fit(model, options);
  const double fit_seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - fit_start).count();
  PosteriorOptions posterior_options;
  posterior_options.until_converged = true;
  posterior_options.samples = 1000000;
  posterior_options.seed = case_file.fit.random_seed;
  posterior_options.threads = 2;
  PosteriorSummary posterior;
  for (auto _ : state) {
    posterior = sample_posterior(model, summary, posterior_options);
    benchmark::ClobberMemory();
  }
  state.counters["simulations"] = static_cast<double>(posterior.evaluations);
  state.counters["kept_samples"] =
      static_cast<double>(posterior.walkers) * (posterior.steps - posterior.burn_in);
  state.counters["converged"] = posterior.converged ? 1.0 : 0.0;
  state.counters["lowest_ess"] =
      *std::min_element(posterior.diagnostics.ess.begin(), posterior.diagnostics.ess.end());
  state.counters["fit_seconds"] = fit_seconds;
}
BENCHMARK(BM_PosteriorUntilConverged)
    ->DenseRange(0, 4)
    ->Unit(benchmark::kSecond)
    ->Iterations(1)
    ->UseRealTime();

// One evaluation of the RICSAC 1 residuals at the measured speeds (the unit the fit's cost is
// made of).
void BM_EvaluateRicsac1(benchmark::State& state) {
  const CaseFile case_file = ricsac1();
  std::vector<Problem> problems;
  const ParameterSet parameters = build_parameters(case_file.scenario, case_file.fit, &problems);
  const ResidualModel model(case_file.scenario, parameters, residual_options(case_file.fit));
  // The measured speeds, every nuisance parameter at its nominal value.
  std::vector<double> measured = parameters.start_values();
  measured[parameters.find(UnknownKind::Speed, 0)] = 8.8;
  measured[parameters.find(UnknownKind::Speed, 1)] = 8.8;
  for (auto _ : state) {
    const Evaluation e = model.evaluate(measured);
    benchmark::DoNotOptimize(e.cost);
  }
}
BENCHMARK(BM_EvaluateRicsac1)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace smacfit

BENCHMARK_MAIN();
