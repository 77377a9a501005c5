#include "tools/cli/fit_run.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <utility>

#include "core/limits.h"
#include "fit/crash3_seed.h"
#include "fit/fitter.h"
#include "tools/case/case_rules.h"
#include "tools/case/case_summary.h"
#include "tools/case/input_text.h"
#include "tools/case/unit_system.h"
#include "tools/cli/cli_support.h"
#include "tools/report/fit_report.h"
#include "tools/report/posterior_report.h"
#include "tools/report/report_data.h"
#include "tools/report/results_json.h"
#include "tools/report/warning_text.h"

namespace smacfit {

namespace {

// The posterior the run samples: --posterior N (or FitRunOptions::posterior) over the case's
// fit.posterior, with the fit's seed unless fit.posterior gives its own; none when neither asks.
std::optional<PosteriorOptions> posterior_options(const FitSpec& spec, const FitRunOptions& run,
                                                  std::uint64_t fit_seed) {
  PosteriorOptions options;
  if (run.posterior_until_converged) {
    options.samples = limits::kMaxPosteriorSamples;
    options.until_converged = true;
  } else if (run.posterior > 0) {
    options.samples = run.posterior;
  } else {
    options.samples = spec.posterior.samples.value_or(0);
    options.until_converged = spec.posterior.until_converged;
  }
  if (options.samples <= 0) return std::nullopt;
  options.walkers =
      run.posterior_walkers > 0 ? run.posterior_walkers : spec.posterior.walkers.value_or(0);
  options.seed = spec.posterior.seed.value_or(fit_seed);
  options.threads = run.threads;
  options.cancel = run.cancel;
  return options;
}

// A fit without a result, nothing written: bad input (exit 2) when the fit refused its options
// (which plan_fit has checked before, so only a caller that skipped it sees this), otherwise
// every simulation of the search failed (README, exit 4).
FitRun failed_fit(const CaseFile& case_file, const FitSummary& summary) {
  FitRun run_result;
  const bool input = std::any_of(summary.problems.begin(), summary.problems.end(),
                                 [](const Problem& p) { return p.kind == ProblemKind::Input; });
  if (input) {
    run_result.exit_status = kExitBadInput;
    for (const Problem& problem : summary.problems) {
      run_result.errors.push_back(printable(case_file.path) + ": " + problem.to_string());
    }
    run_result.errors_closing = "smacfit: nothing was written";
    return run_result;
  }
  run_result.exit_status = kExitNumericalFailure;
  run_result.errors.push_back(printable(case_file.path) +
                              ": numerical failure: " + summary.message());
  run_result.errors_closing = "smacfit: the fit has no usable result; nothing was written";
  return run_result;
}

}  // namespace

FitPlan plan_fit(const CaseFile& case_file, const FitRunOptions& options) {
  FitPlan plan;
  const Scenario& scenario = case_file.scenario;
  const std::vector<Diagnostic> problems = case_problems(case_file, CaseCommand::Fit);
  if (!problems.empty()) {
    for (const Diagnostic& d : problems) plan.problems.push_back(d.to_string());
    plan.problems_closing = "smacfit: " + std::to_string(problems.size()) + " problem" +
                            (problems.size() == 1 ? "" : "s") + " in " + printable(case_file.path) +
                            "; nothing was written";
    return plan;
  }
  // The problems of the unknowns are those case_problems located above; the options' follow.
  std::vector<Problem> errors;
  plan.parameters = build_parameters(scenario, case_file.fit, &errors);
  FitOptions& fit_options = plan.fit_options;
  fit_options.optimizer = options.optimizer.empty() ? case_file.fit.optimizer : options.optimizer;
  fit_options.starts = case_file.fit.starts;
  fit_options.random_seed = options.random_seed.value_or(case_file.fit.random_seed);
  fit_options.threads = options.threads;
  fit_options.max_evaluations = case_file.fit.max_evaluations.value_or(0);
  fit_options.cancel = options.cancel;
  fit_options.max_wall_seconds = case_file.fit.max_wall_seconds.value_or(0.0);
  if (options.max_wall_seconds > 0 && (fit_options.max_wall_seconds == 0 ||
                                       options.max_wall_seconds < fit_options.max_wall_seconds)) {
    fit_options.max_wall_seconds = options.max_wall_seconds;
    fit_options.max_wall_seconds_source = options.max_wall_seconds_source;
  }
  for (Problem& problem : fit_options.validate()) errors.push_back(std::move(problem));
  if (plan.parameters.size() == 0) errors.push_back({"fit.unknowns", "nothing to fit"});
  if (options.monte_carlo < 0 || options.monte_carlo > limits::kMaxMonteCarloSamples) {
    errors.push_back({"--monte-carlo", "must be between 0 and " +
                                           std::to_string(limits::kMaxMonteCarloSamples) +
                                           " (each sample is a re-fit)"});
  }
  if (options.threads > limits::kMaxThreads) {
    errors.push_back({"--threads", "at most " + std::to_string(limits::kMaxThreads)});
  }
  if (options.posterior < 0 || options.posterior > limits::kMaxPosteriorSamples) {
    errors.push_back({"--posterior", "must be between 0 and " +
                                         std::to_string(limits::kMaxPosteriorSamples) +
                                         " (each sample is a simulation)"});
  }
  plan.posterior = posterior_options(case_file.fit, options, fit_options.random_seed);
  if (plan.posterior) {
    for (Problem& problem : plan.posterior->validate(plan.parameters.size())) {
      errors.push_back(std::move(problem));
    }
  }
  if (!errors.empty()) {
    for (const Problem& e : errors) {
      plan.problems.push_back(printable(case_file.path) + ": " + e.to_string());
    }
    plan.problems_closing = "smacfit: nothing was written";
    return plan;
  }
  plan.monte_carlo = options.monte_carlo;
  plan.threads = options.threads;
  plan.units = display_unit_system(case_file, options.units);
  plan.crash3 = crash3_seed(scenario, plan.parameters);
  add_crash3_seed(plan.crash3, &fit_options);
  plan.crash3_case = analyze_case_crash3(scenario, 0.0);
  plan.model.emplace(scenario, plan.parameters, residual_options(case_file.fit));
  return plan;
}

FitRun finish_fit(const CaseFile& case_file, const FitPlan& plan, const FitSummary& summary,
                  const std::optional<MonteCarloSummary>& mc, double wall_seconds, bool report_data,
                  const std::optional<PosteriorSummary>& posterior) {
  if (summary.status == FitStatus::Failed) return failed_fit(case_file, summary);
  FitRun run_result;
  nlohmann::json run = {{"version", program_version()},
                        {"input_sha256", case_file.sha256},
                        {"optimizer", plan.fit_options.optimizer},
                        {"random_seed", plan.fit_options.random_seed},
                        {"starts", plan.fit_options.starts},
                        {"monte_carlo", plan.monte_carlo},
                        {"evaluations", summary.evaluations},
                        {"threads", plan.threads},
                        {"wall_seconds", wall_seconds}};
  // The run's guards, where it had any (fit/fit.md, "Limits of a run").
  if (plan.fit_options.max_wall_seconds > 0) {
    run["max_wall_seconds"] = plan.fit_options.max_wall_seconds;
  }
  if (plan.fit_options.max_evaluations > 0) {
    run["max_evaluations"] = plan.fit_options.max_evaluations;
  }
  if (posterior) {
    // The samples asked for: a number, or "auto" for a run until converged.
    run["posterior"] = !plan.posterior                   ? nlohmann::json(0)
                       : plan.posterior->until_converged ? nlohmann::json("auto")
                                                         : nlohmann::json(plan.posterior->samples);
    run["posterior_evaluations"] = posterior->evaluations;
  }
  const FitReportInput report_input{
      case_file, plan.parameters, summary,   plan.crash3_case, plan.crash3, mc,
      run,       posterior,       plan.units};
  run_result.report = markdown_report(report_input);
  run_result.result = fit_json(report_input);
  if (posterior && posterior->ok) {
    run_result.result["posterior"] =
        posterior_json(plan.parameters, case_file.scenario, *posterior);
  }
  if (report_data) {
    add_fit_report_data(case_file, plan.parameters, summary, mc, &run_result.result, plan.units);
  }
  // The posterior's draws for the page's histograms and corner plot (report data, as the Monte
  // Carlo's values are).
  if (report_data && posterior && posterior->ok) {
    run_result.result["posterior_draws"] = posterior_draws_json(plan.parameters, *posterior);
  }
  const bool mc_stopped = mc && mc->stopped > 0;
  // A posterior that has not converged is no result to rely on: exit 3, as a fit that has not.
  const bool posterior_short = posterior && (!posterior->ok || !posterior->converged);
  run_result.exit_status = summary.status == FitStatus::Converged && !mc_stopped && !posterior_short
                               ? kExitOk
                               : kExitNotConverged;
  run_result.posterior = posterior;
  run_result.parameters = plan.parameters;
  return run_result;
}

FitRun run_fit(const CaseFile& case_file, const FitRunOptions& options,
               std::chrono::steady_clock::time_point started) {
  FitPlan plan = plan_fit(case_file, options);
  if (!plan.problems.empty()) {
    FitRun bad;
    bad.exit_status = kExitBadInput;
    bad.errors = plan.problems;
    bad.errors_closing = plan.problems_closing;
    return bad;
  }
  FitOptions search_options = plan.fit_options;
  if (options.progress) {
    search_options.progress = [&options](int d, int t) { options.progress("start", d, t); };
    // The stages after the starts: the refinement, the polish, the profiles of the uncertainty.
    search_options.stage_progress = options.progress;
  }
  const FitSummary summary = fit(*plan.model, search_options);
  std::optional<MonteCarloSummary> mc;
  // A fit that a guard stopped has no Monte Carlo: its samples would re-fit from a point that
  // is not the best fit, with no time left.
  if (plan.monte_carlo > 0 && summary.status != FitStatus::Failed && summary.stopped_by.empty()) {
    FitOptions mc_options = plan.fit_options;
    if (mc_options.max_wall_seconds > 0) {
      // What is left of the run's wall-clock limit.
      const double spent =
          std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
      mc_options.max_wall_seconds = std::max(1e-3, mc_options.max_wall_seconds - spent);
    }
    if (options.progress) {
      mc_options.progress = [&options](int d, int t) { options.progress("Monte Carlo", d, t); };
    }
    mc = monte_carlo(*plan.model, summary, plan.monte_carlo, case_file.fit.uncertain, mc_options);
  }
  std::optional<PosteriorSummary> posterior;
  if (plan.posterior && summary.status != FitStatus::Failed && summary.stopped_by.empty()) {
    PosteriorOptions posterior_options = *plan.posterior;
    if (options.progress) {
      posterior_options.progress = [&options](int d, int t) {
        options.progress("posterior", d, t);
      };
    }
    posterior = sample_posterior(*plan.model, summary, posterior_options);
  }
  const double wall =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
  return finish_fit(case_file, plan, summary, mc, wall, options.report_data, posterior);
}

}  // namespace smacfit
