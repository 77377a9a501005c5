#include "tools/fit_command.h"

#include <unistd.h>

#include <chrono>
#include <cmath>
#include <iomanip>
#include <iostream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "core/crash3.h"
#include "core/limits.h"
#include "fit/crash3_seed.h"
#include "fit/fitter.h"
#include "tools/case_reader.h"
#include "tools/case_rules.h"
#include "tools/case_summary.h"
#include "tools/cli_support.h"
#include "tools/edr_report.h"
#include "tools/output_files.h"
#include "tools/posterior_report.h"
#include "tools/report_command.h"
#include "tools/report_data.h"
#include "tools/results_json.h"
#include "tools/warning_text.h"

namespace smacfit {

namespace {

// Value of an unknown as the user reads it (angles in degrees) with its unit.
std::string with_unit(const Unknown& u, double si, int digits = 3) {
  const std::string unit(display_unit(u.dimension));
  return fixed(si_to_display(u.dimension, si), digits) + (unit.empty() ? "" : " " + unit);
}

// A separation state as the report prints it: direction, speed, yaw rate.
std::string separation_text(const SeparationState& s) {
  return fixed(s.direction() * kRadToDeg, 1) + " deg, " + fixed(s.speed(), 2) + " m/s, " +
         fixed(s.state.yaw_rate * kRadToDeg, 1) + " deg/s";
}

const char* quality(const FitSummary& summary) { return fit_quality_name(fit_quality(summary)); }

// The report's first line of results: one interval per fitted impact speed, and the method that
// made it.
std::string headline_speeds(const ParameterSet& parameters, const FitSummary& summary) {
  std::string speeds;
  for (int i = 0; i < parameters.size(); ++i) {
    const Unknown& u = parameters.unknowns[i];
    if (u.kind != UnknownKind::Speed) continue;
    speeds += (speeds.empty() ? "" : ", ") + u.name + " " + fixed(summary.values[i], 2);
    speeds += summary.sd ? " ± " + fixed((*summary.sd)[i], 2) + " m/s" : " m/s (no sd)";
  }
  if (speeds.empty()) return "";
  const std::string method =
      summary.sd ? "1 sd: the marginal sd of the whole problem's covariance, widened where the "
                   "chi-square's profile is flatter; fit/fit.md, the search, step 5"
                 : "without an sd: " + (summary.stopped_by.empty()
                                            ? std::string("the covariance could not be computed")
                                            : "the run was stopped (" + summary.stopped_by + ")");
  return "**Impact speeds:** " + speeds + " (" + method + ").\n\n";
}

// Where the Monte Carlo 5-95 % band and the sd's 90 % interval (2 x 1.645 sd) differ by more
// than 25 %, the report says so and why (fit/fit.md, "Monte Carlo").
std::string monte_carlo_disagreement(const ParameterSet& parameters, const FitSummary& summary,
                                     const MonteCarloSummary& mc) {
  if (!summary.sd || mc.samples - mc.failed < 2) return "";
  std::string listed;
  for (int i = 0; i < parameters.size(); ++i) {
    const double interval = 2.0 * 1.645 * (*summary.sd)[i];
    const double band = mc.unknowns[i].p95 - mc.unknowns[i].p05;
    if (!(interval > 0) || std::abs(band / interval - 1.0) <= 0.25) continue;
    listed += (listed.empty() ? "" : ", ") + parameters.unknowns[i].name + " " +
              fixed(band / interval, 2) + "×";
  }
  if (listed.empty()) return "";
  return "**Monte Carlo and sd differ:** the Monte Carlo 5–95 % band is not the sd's 90 % "
         "interval (2 × 1.645 sd) for " +
         listed +
         ". The sd is the headline uncertainty. Each Monte Carlo re-fit searches locally from "
         "the best fit (Levenberg-Marquardt) on a cost that is only piecewise smooth, so it can "
         "stay nearer the best fit than the evidence allows (a narrower band) or be thrown into "
         "another basin (a wider one); fit/fit.md, \"Monte Carlo\".\n\n";
}

std::string p_value_text(const FitSummary& summary) {
  if (!summary.p_value) return "n/a";
  std::ostringstream out;
  if (*summary.p_value < 1e-4) {
    out << std::scientific << std::setprecision(1) << *summary.p_value;
  } else {
    out << std::fixed << std::setprecision(4) << *summary.p_value;
  }
  return out.str();
}

std::string markdown_report(const CaseFile& case_file, const ParameterSet& parameters,
                            const FitSummary& summary, const Crash3Seed& crash3,
                            const std::optional<MonteCarloSummary>& mc, const nlohmann::json& run,
                            const std::optional<PosteriorSummary>& posterior) {
  const Scenario& scenario = case_file.scenario;
  std::ostringstream out;
  out << "# smacfit fit: " << scenario.name << "\n\n";
  out << "Case `" << printable(case_file.path) << "`\n\n";
  const int dof = summary.degrees_of_freedom;
  out << "**Status: " << fit_status_name(summary.status) << "** (" << summary.message << "). ";
  out << "Cost (chi-square) " << fixed(summary.cost, 3) << " over " << summary.best.residuals.size()
      << " residuals, " << dof << " degrees of freedom (measurements and priors less unknowns)";
  if (dof > 0) out << ", chi-square/dof " << fixed(summary.cost / dof, 2);
  out << ". p-value " << p_value_text(summary) << ": **fit " << quality(summary) << "**.\n\n";
  const FitQuality fit_class = fit_quality(summary);
  if (fit_class == FitQuality::Poor) {
    out << "**Poor fit:** the best simulation does not match the evidence within its stated "
           "uncertainty (p < "
        << kPoorFitP
        << "). Look at the residual table for the evidence that is not matched; the unknowns "
           "below are the best compromise, not a confirmed reconstruction, and their sd "
           "understate the error.\n\n";
  } else if (fit_class == FitQuality::Questionable) {
    out << "**Questionable fit:** a chi-square this large or larger happens by chance with "
           "probability below "
        << kGoodFitP
        << " when model and evidence agree. Look at the residual table for the largest "
           "terms before relying on the sd.\n\n";
  } else if (fit_class == FitQuality::Unassessed) {
    out << "**Fit quality not assessable:** there are no more measurements than unknowns.\n\n";
  }
  if (summary.status == FitStatus::Failed) return out.str();
  out << (posterior && posterior->ok ? posterior_headline(parameters, summary, *posterior)
                                     : headline_speeds(parameters, summary));
  if (posterior && !posterior->ok) {
    out << "**Posterior not sampled:** " << posterior->message << ".\n\n";
  }
  if (mc) out << monte_carlo_disagreement(parameters, summary, *mc);
  if (mc && mc->stopped > 0) {
    out << "**Monte Carlo stopped:** " << mc->stopped << " of " << mc->samples
        << " samples were stopped by the run's wall-clock limit (fit.max_wall_seconds) and are "
           "left out; the percentiles are of the "
        << mc->samples - mc->failed << " that finished.\n\n";
  }
  if (!summary.best.contact && summary.best.simulation.vehicles.size() > 1) {
    out << "**Warning:** at the best fit the vehicles do not touch.\n\n";
  }

  out << "## Unknowns\n\nThe sd of each unknown is its marginal sd with every other unknown "
         "and nuisance parameter free (covariance of the whole problem, priors included).\n\n"
      << markdown_table_head({"unknown", "value", "sd", "min", "max", "prior", "note"});
  for (int i = 0; i < parameters.size(); ++i) {
    const Unknown& u = parameters.unknowns[i];
    std::string prior = "none";
    if (u.prior) {
      prior = u.prior->log_normal
                  ? "log-normal, median " + fixed(u.prior->mean, 3) + ", sd of ln " +
                        fixed(u.prior->sd, 2)
                  : "normal, " + with_unit(u, u.prior->mean) + " +- " + with_unit(u, u.prior->sd);
      if (u.nuisance) prior += " (nuisance)";
    }
    out << "| " << u.name << " | " << with_unit(u, summary.values[i]) << " | "
        << (summary.sd ? with_unit(u, (*summary.sd)[i]) : std::string("n/a")) << " | "
        << with_unit(u, u.lower, 2) << " | " << with_unit(u, u.upper, 2) << " | " << prior << " | "
        << (summary.at_bound[i] ? "**at a bound**: the evidence pushes beyond the range" : "");
    const bool set_by_range =
        i < static_cast<int>(summary.sd_set_by_range.size()) && summary.sd_set_by_range[i];
    if (set_by_range) {
      out << (summary.at_bound[i] ? "; " : "")
          << "**sd set by the range**: the evidence leaves it free across min .. max";
    }
    if (mc) {
      const Percentiles& p = mc->unknowns[i];
      out << (summary.at_bound[i] || set_by_range ? "; " : "")
          << "Monte Carlo 5/50/95 %: " << fixed(si_to_display(u.dimension, p.p05), 3) << " / "
          << fixed(si_to_display(u.dimension, p.p50), 3) << " / "
          << fixed(si_to_display(u.dimension, p.p95), 3);
    }
    out << " |\n";
  }

  if (posterior && posterior->ok) out << posterior_markdown(parameters, scenario, *posterior);

  out << "\n## Vehicles at the best fit\n\n"
      << markdown_table_head({"vehicle", "impact speed", "delta-V", "PDOF",
                              "primary separation (dir, speed, yaw rate)", "rest (x, y, heading)"});
  const Scenario fitted = apply_parameters(scenario, parameters, summary.values);
  for (std::size_t v = 0; v < scenario.vehicles.size(); ++v) {
    const VehicleOutcome& o = summary.best.simulation.vehicles[v];
    out << "| " << o.id << " | " << fixed(fitted.start[v].speed, 2) << " m/s";
    const int index = parameters.find(UnknownKind::Speed, static_cast<int>(v));
    out << (index >= 0 ? " (fitted)" : " (given)");
    out << " | " << fixed(o.delta_v, 2) << " m/s";
    if (mc && v < mc->delta_v.size()) {
      out << " (MC " << fixed(mc->delta_v[v].p05, 2) << "-" << fixed(mc->delta_v[v].p95, 2) << ")";
    }
    out << " | " << fixed(o.pdof * kRadToDeg, 1) << " deg | ";
    if (o.primary_separation.valid) {
      out << separation_text(o.primary_separation);
    } else {
      out << (o.contact ? "not in the primary collision" : "no contact");
    }
    out << " | " << fixed(o.final_state.position.x(), 2) << ", "
        << fixed(o.final_state.position.y(), 2) << " m, "
        << fixed(o.final_state.heading * kRadToDeg, 1) << " deg"
        << (o.at_rest ? "" : " (still moving)") << " |\n";
  }
  bool later_contacts = false;
  for (const VehicleOutcome& o : summary.best.simulation.vehicles) {
    if (!last_contact_is_later(o)) continue;
    if (!later_contacts) {
      out << "\nThe separation is the primary one, the end of the primary collision, which the "
             "departure evidence is compared with. Later contacts (another collision, in the "
             "run-out):\n\n";
      later_contacts = true;
    }
    out << "- " << o.id << ": last contact ends at " << fixed(o.last_contact.time, 3)
        << " s: " << separation_text(o.last_contact) << " (dir, speed, yaw rate)\n";
  }

  out << "\n## Residuals: what fits and what does not\n\n"
         "Normalized = (simulated - measured) / sigma (a crush station's net of its profile's "
         "common offset, a departure's direction and speed net of the collision's impulse error, "
         "each shown in its own rows; a factor's prior ln(simulated / measured) / sigma); "
         "|normalized| > 2 is a poor match, "
         "> 3 a clear misfit. Angles in degrees, lengths in m, speeds in m/s.\n\n"
      << markdown_table_head({"evidence", "component", "measured", "simulated", "sigma",
                              "normalized", "share of cost"});
  for (const ResidualBlock& block : summary.best.blocks) {
    for (std::size_t c = 0; c < block.components.size(); ++c) {
      const double r = block.normalized[c];
      const double share = summary.cost > 0 ? 100.0 * r * r / summary.cost : 0.0;
      out << "| " << block.evidence << " | " << block.components[c] << " | "
          << fixed(block.measured[c], 3) << " | " << fixed(block.simulated[c], 3) << " | "
          << fixed(block.sigma[c], 3) << " | " << (std::abs(r) > 3 ? "**" : "") << fixed(r, 2)
          << (std::abs(r) > 3 ? "**" : "") << " | " << fixed(share, 1) << " % |\n";
    }
  }

  out << "\n## CRASH3 estimate beside the fit\n\n";
  out << "Method: " << crash3_method_name(crash3.result.method) << ".\n\n";
  out << markdown_table_head({"vehicle", "CRASH3 delta-V", "fit delta-V", "CRASH3 impact speed",
                              "fit impact speed", "difference"});
  for (std::size_t v = 0; v < crash3.result.vehicles.size(); ++v) {
    const Crash3VehicleResult& c = crash3.result.vehicles[v];
    const VehicleOutcome& o = summary.best.simulation.vehicles[v];
    out << "| " << c.id << " | " << (c.delta_v ? fixed(*c.delta_v, 2) + " m/s" : "n/a") << " | "
        << fixed(o.delta_v, 2) << " m/s | "
        << (c.impact_speed ? fixed(*c.impact_speed, 2) + " m/s" : "n/a") << " | "
        << fixed(fitted.start[v].speed, 2) << " m/s | "
        << (c.impact_speed ? fixed(fitted.start[v].speed - *c.impact_speed, 2) + " m/s"
                           : std::string(""))
        << " |\n";
  }
  for (const std::string& e : crash3.result.errors) out << "\n- CRASH3: " << e;
  if (!crash3.refused.empty()) out << "\n- CRASH3: " << crash3.refused;
  for (const ConsistencyCheck& w : crash3.result.warnings)
    out << "\n- CRASH3 warning: " << w.message;
  out << "\n";

  out << "\n## Alternative solutions\n\n";
  if (summary.alternatives.empty()) {
    out << "None: no other distinct minimum came within the threshold of the best (cost <= "
           "best + 4 + 0.5 x best).\n";
  } else {
    out << "Other distinct minima whose cost is close to the best (cost <= best + 4 + 0.5 x "
           "best): the evidence may admit them.\n\n";
    std::vector<std::string> columns = {"cost"};
    for (const Unknown& u : parameters.unknowns) columns.push_back(u.name);
    out << markdown_table_head(columns);
    for (const LocalMinimum& m : summary.alternatives) {
      out << "| " << fixed(m.cost, 3) << " |";
      for (int i = 0; i < parameters.size(); ++i) {
        out << " " << with_unit(parameters.unknowns[i], m.values[i]) << " |";
      }
      out << "\n";
    }
  }

  const std::string extensions = describe_extension_results(scenario, summary.best.simulation);
  if (!extensions.empty()) {
    out << "\n## SMAC-87 options at the best fit\n\n```\n" << extensions << "```\n";
  }
  out << "\n## Assumptions and notes\n\n";
  for (const std::string& note : summary.notes) out << "- " << note << "\n";
  for (const std::string& w : warning_texts(summary.best.simulation.warnings, fitted))
    out << "- " << w << "\n";
  for (const std::string& note : crash3.result.notes) out << "- CRASH3: " << note << "\n";

  out << "\n## Run record\n\n";
  for (const auto& [key, value] : run.items()) out << "- " << key << ": " << value.dump() << "\n";
  return out.str();
}

nlohmann::json fit_json(const CaseFile& case_file, const ParameterSet& parameters,
                        const FitSummary& summary, const Crash3Seed& crash3,
                        const std::optional<MonteCarloSummary>& mc, const nlohmann::json& run) {
  const Scenario& scenario = case_file.scenario;
  auto display = [&](int i, double si) {
    return si_to_display(parameters.unknowns[i].dimension, si);
  };
  // The unknowns the fit section lists (or the default speeds), as the contract has them; the
  // default nuisance parameters apart, in `nuisance_parameters` (same fields).
  nlohmann::json unknowns = nlohmann::json::array();
  nlohmann::json nuisance = nlohmann::json::array();
  for (int i = 0; i < parameters.size(); ++i) {
    const Unknown& u = parameters.unknowns[i];
    nlohmann::json entry = {
        {"name", u.name},
        {"value", summary.values.empty() ? nlohmann::json(nullptr)
                                         : nlohmann::json(display(i, summary.values[i]))},
        {"sd", summary.sd ? nlohmann::json(display(i, (*summary.sd)[i])) : nlohmann::json(nullptr)},
        {"sd_curvature", summary.sd_curvature
                             ? nlohmann::json(display(i, (*summary.sd_curvature)[i]))
                             : nlohmann::json(nullptr)},
        {"min", display(i, u.lower)},
        {"max", display(i, u.upper)},
        {"unit", std::string(display_unit(u.dimension))},
        {"at_bound", summary.at_bound.empty() ? false : static_cast<bool>(summary.at_bound[i])},
        {"sd_set_by_range", i < static_cast<int>(summary.sd_set_by_range.size()) &&
                                static_cast<bool>(summary.sd_set_by_range[i])},
        {"nuisance", u.nuisance},
    };
    if (u.prior) {
      entry["prior"] = u.prior->log_normal ? nlohmann::json{{"kind", "log-normal"},
                                                            {"median", u.prior->mean},
                                                            {"sd_ln", u.prior->sd}}
                                           : nlohmann::json{{"kind", "normal"},
                                                            {"mean", display(i, u.prior->mean)},
                                                            {"sd", display(i, u.prior->sd)}};
    }
    if (mc) {
      entry["p05"] = display(i, mc->unknowns[i].p05);
      entry["p50"] = display(i, mc->unknowns[i].p50);
      entry["p95"] = display(i, mc->unknowns[i].p95);
    }
    (u.listed ? unknowns : nuisance).push_back(entry);
  }
  nlohmann::json vehicles = nlohmann::json::array();
  nlohmann::json residuals = nlohmann::json::array();
  nlohmann::json alternatives = nlohmann::json::array();
  if (summary.best.ok) {
    const Scenario fitted = apply_parameters(scenario, parameters, summary.values);
    for (std::size_t v = 0; v < fitted.vehicles.size(); ++v) {
      const VehicleOutcome& o = summary.best.simulation.vehicles[v];
      nlohmann::json entry = {
          {"id", o.id},
          {"impact_speed", fitted.start[v].speed},
          {"delta_v", o.delta_v},
          {"pdof", o.pdof * kRadToDeg},
          {"at_rest", o.at_rest},
          {"rest",
           {{"x", o.final_state.position.x()},
            {"y", o.final_state.position.y()},
            {"heading", o.final_state.heading * kRadToDeg}}},
      };
      add_separations(o, false, &entry);
      if (mc && v < mc->delta_v.size()) {
        entry["delta_v_range"] = {
            {"p05", mc->delta_v[v].p05}, {"p50", mc->delta_v[v].p50}, {"p95", mc->delta_v[v].p95}};
      }
      vehicles.push_back(entry);
    }
    add_vehicle_extensions(scenario, summary.best.simulation, &vehicles);
    for (const ResidualBlock& block : summary.best.blocks) {
      residuals.push_back({{"evidence", block.evidence},
                           {"components", block.components},
                           {"measured", block.measured},
                           {"simulated", block.simulated},
                           {"sigma", block.sigma},
                           {"normalized", block.normalized},
                           {"cost", block.cost()}});
      // A time series (EDR evidence): the record's time of each component.
      if (!block.times.empty()) residuals.back()["times"] = block.times;
    }
  }
  for (const LocalMinimum& m : summary.alternatives) {
    nlohmann::json values = nlohmann::json::array();
    for (int i = 0; i < parameters.size(); ++i) {
      values.push_back({{"name", parameters.unknowns[i].name}, {"value", display(i, m.values[i])}});
    }
    alternatives.push_back({{"cost", m.cost}, {"unknowns", values}, {"origin", m.origin}});
  }
  nlohmann::json crash3_vehicles = nlohmann::json::array();
  for (const Crash3VehicleResult& c : crash3.result.vehicles) {
    crash3_vehicles.push_back(
        {{"id", c.id},
         {"delta_v", c.delta_v ? nlohmann::json(*c.delta_v) : nlohmann::json(nullptr)},
         {"pdof", c.pdof ? nlohmann::json(*c.pdof * kRadToDeg) : nlohmann::json(nullptr)},
         {"impact_speed",
          c.impact_speed ? nlohmann::json(*c.impact_speed) : nlohmann::json(nullptr)},
         {"crush_energy", c.crush_energy}});
  }
  nlohmann::json result = {
      {"format", "smacfit-result/1"},
      {"command", "fit"},
      {"status", fit_status_name(summary.status)},
      {"message", summary.message},
      {"quality", quality(summary)},
      {"cost", summary.cost},
      {"degrees_of_freedom", summary.degrees_of_freedom},
      {"p_value", summary.p_value ? nlohmann::json(*summary.p_value) : nlohmann::json(nullptr)},
      {"unknowns", unknowns},
      {"nuisance_parameters", nuisance},
      {"vehicles", vehicles},
      {"residuals", residuals},
      {"crash3",
       {{"method", std::string(crash3_method_name(crash3.result.method))},
        {"vehicles", crash3_vehicles}}},
      {"alternatives", alternatives},
      {"notes", summary.notes},
      {"run", run},
  };
  if (!summary.stopped_by.empty()) result["stopped_by"] = summary.stopped_by;
  if (mc) {
    result["monte_carlo"] = {
        {"samples", mc->samples}, {"failed", mc->failed}, {"stopped", mc->stopped}};
  }
  if (!scenario.evidence.edr.empty()) result["edr"] = edr_json(scenario, parameters, summary);
  if (summary.best.ok) {
    // Where the kinetic energy went at the best fit (J), as in `simulate --json`.
    const CollisionEnergy& energy = summary.best.simulation.energy;
    result["energy"] = {{"crush", energy.crush},
                        {"friction", energy.friction},
                        {"restitution", energy.restitution}};
    add_constraints(scenario, summary.best.simulation, &result);
  }
  return result;
}

void show_progress(const char* stage, int done, int total) {
  std::cerr << "\rsmacfit fit: " << stage << " " << done << "/" << total << std::flush;
  if (done == total) std::cerr << "\n";
}

}  // namespace

// The posterior the run samples: --posterior N (or FitRunOptions::posterior) over the case's
// fit.posterior, with the fit's seed unless fit.posterior gives its own; none when neither asks.
std::optional<PosteriorOptions> posterior_options(const FitSpec& spec, const FitRunOptions& run,
                                                  std::uint64_t fit_seed) {
  const int samples = run.posterior > 0 ? run.posterior : spec.posterior.samples;
  if (samples <= 0) return std::nullopt;
  PosteriorOptions options;
  options.samples = samples;
  options.walkers = run.posterior_walkers > 0 ? run.posterior_walkers : spec.posterior.walkers;
  options.seed = spec.posterior.seed.value_or(fit_seed);
  options.threads = run.threads;
  options.cancel = run.cancel;
  return options;
}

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
  std::vector<std::string> errors;
  plan.parameters = build_parameters(scenario, case_file.fit, &errors);
  FitOptions& fit_options = plan.fit_options;
  fit_options.optimizer = options.optimizer.empty() ? case_file.fit.optimizer : options.optimizer;
  fit_options.starts = case_file.fit.starts;
  fit_options.random_seed = options.random_seed.value_or(case_file.fit.random_seed);
  fit_options.threads = options.threads;
  fit_options.max_evaluations = case_file.fit.max_evaluations;
  fit_options.cancel = options.cancel;
  fit_options.max_wall_seconds = case_file.fit.max_wall_seconds;
  if (options.max_wall_seconds > 0 && (fit_options.max_wall_seconds == 0 ||
                                       options.max_wall_seconds < fit_options.max_wall_seconds)) {
    fit_options.max_wall_seconds = options.max_wall_seconds;
    fit_options.max_wall_seconds_source = options.max_wall_seconds_source;
  }
  for (const Problem& problem : fit_options.validate()) errors.push_back(problem.to_string());
  if (plan.parameters.size() == 0) errors.push_back("fit.unknowns: nothing to fit");
  if (options.monte_carlo < 0 || options.monte_carlo > limits::kMaxMonteCarloSamples) {
    errors.push_back("--monte-carlo: must be between 0 and " +
                     std::to_string(limits::kMaxMonteCarloSamples) + " (each sample is a re-fit)");
  }
  if (options.threads > limits::kMaxThreads) {
    errors.push_back("--threads: at most " + std::to_string(limits::kMaxThreads));
  }
  if (options.posterior < 0 || options.posterior > limits::kMaxPosteriorSamples) {
    errors.push_back("--posterior: must be between 0 and " +
                     std::to_string(limits::kMaxPosteriorSamples) +
                     " (each sample is a simulation)");
  }
  plan.posterior = posterior_options(case_file.fit, options, fit_options.random_seed);
  if (plan.posterior) {
    for (const Problem& problem : plan.posterior->validate(plan.parameters.size())) {
      errors.push_back(problem.to_string());
    }
  }
  if (!errors.empty()) {
    for (const std::string& e : errors)
      plan.problems.push_back(printable(case_file.path) + ": " + e);
    plan.problems_closing = "smacfit: nothing was written";
    return plan;
  }
  plan.monte_carlo = options.monte_carlo;
  plan.threads = options.threads;
  plan.crash3 = crash3_seed(scenario, plan.parameters);
  add_crash3_seed(plan.crash3, &fit_options);
  plan.model.emplace(scenario, plan.parameters, residual_options(case_file.fit));
  return plan;
}

FitRun finish_fit(const CaseFile& case_file, const FitPlan& plan, const FitSummary& summary,
                  const std::optional<MonteCarloSummary>& mc, double wall_seconds, bool report_data,
                  const std::optional<PosteriorSummary>& posterior) {
  FitRun run_result;
  // Every simulation of the search failed: there is no result (README, exit 4).
  if (summary.status == FitStatus::Failed) {
    run_result.exit_status = kExitNumericalFailure;
    run_result.errors.push_back(printable(case_file.path) +
                                ": numerical failure: " + summary.message);
    run_result.errors_closing = "smacfit: the fit has no usable result; nothing was written";
    return run_result;
  }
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
    run["posterior"] = plan.posterior ? plan.posterior->samples : 0;
    run["posterior_evaluations"] = posterior->evaluations;
  }
  run_result.report =
      markdown_report(case_file, plan.parameters, summary, plan.crash3, mc, run, posterior);
  run_result.result = fit_json(case_file, plan.parameters, summary, plan.crash3, mc, run);
  if (posterior && posterior->ok) {
    run_result.result["posterior"] =
        posterior_json(plan.parameters, case_file.scenario, *posterior);
  }
  if (report_data) add_fit_report_data(case_file, plan.parameters, summary, mc, &run_result.result);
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

int run_fit_command(const FitCommandOptions& options) {
  const auto started = std::chrono::steady_clock::now();
  CaseReadResult read = read_case_file(options.case_path);
  if (!report_case_problems(read, options.case_path, std::cerr)) return kExitBadInput;
  const CaseFile& case_file = read.case_file;
  if (!options.chain_path.empty() && options.posterior == 0 &&
      case_file.fit.posterior.samples == 0) {
    std::cerr << "smacfit: --chain: no posterior to write; give --posterior N (or fit.posterior "
                 "in the case); nothing was run or written\n";
    return kExitBadInput;
  }

  FitRunOptions run_options;
  run_options.monte_carlo = options.monte_carlo;
  run_options.threads = options.threads;
  run_options.optimizer = options.optimizer;
  run_options.posterior = options.posterior;
  run_options.random_seed = options.random_seed;
  // Only the files drawn from the result object need its report data; the printed report and
  // --report do not.
  run_options.report_data =
      !options.json_path.empty() || !options.svg_path.empty() || !options.html_path.empty();
  if (isatty(STDERR_FILENO) != 0) run_options.progress = show_progress;
  const FitRun run = run_fit(case_file, run_options, started);
  if (run.exit_status == kExitBadInput || run.exit_status == kExitNumericalFailure) {
    for (const std::string& e : run.errors) std::cerr << e << '\n';
    std::cerr << run.errors_closing << '\n';
    return run.exit_status;
  }
  OutputFiles outputs;
  if (!options.json_path.empty()) outputs.add_json(options.json_path, run.result, 2);
  add_figure_outputs(run.result, options.svg_path, options.html_path, &outputs);
  if (!options.report_path.empty()) outputs.add(options.report_path, run.report);
  if (!options.chain_path.empty()) {
    if (!run.posterior || !run.posterior->ok) {
      std::cerr << "smacfit: --chain: the posterior could not be sampled ("
                << (run.posterior ? run.posterior->message : std::string("the fit stopped"))
                << "); nothing was written\n";
      return kExitNotConverged;
    }
    outputs.add(options.chain_path, posterior_chain_csv(*run.posterior, run.parameters));
  }
  outputs.set_stdout(run.report);
  const int status = outputs.commit(std::cout, std::cerr);
  if (status != kExitOk) return status;
  return run.exit_status;
}

}  // namespace smacfit
