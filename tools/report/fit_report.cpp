#include "tools/report/fit_report.h"

#include <cmath>
#include <iomanip>
#include <sstream>

#include "core/crash3.h"
#include "core/limits.h"
#include "tools/case/case_summary.h"
#include "tools/case/input_text.h"
#include "tools/report/edr_report.h"
#include "tools/report/posterior_report.h"
#include "tools/report/quantity_text.h"
#include "tools/report/report_data.h"
#include "tools/report/results_json.h"
#include "tools/report/text_format.h"
#include "tools/report/warning_text.h"

namespace smacfit {

namespace {

// How close to its prior an unknown must stay to be "set by its prior" (fit_report.h).
constexpr double kPriorSdFraction = 0.10;
constexpr double kPriorMeanSds = 0.10;

using Json = nlohmann::json;

// ---- Quantities -----------------------------------------------------------------------------

// The sd of unknown i (SI), when the fit has one.
std::optional<double> sd_of(const FitSummary& summary, int i) {
  if (!summary.sd) return std::nullopt;
  return (*summary.sd)[static_cast<std::size_t>(i)];
}

// The decimals of unknown i: two significant digits of its sd, in its report unit.
int unknown_decimals(const FitReportInput& in, int i) {
  const Unknown& u = in.parameters.unknowns[static_cast<std::size_t>(i)];
  const std::optional<double> sd = sd_of(in.summary, i);
  return sd ? decimals_for(*sd * unknown_unit(u, in.units).scale) : 3;
}

// An SI value of unknown i as the report prints it, with its unit.
std::string unknown_text(const FitReportInput& in, int i, double si) {
  const ReportUnit unit =
      unknown_unit(in.parameters.unknowns[static_cast<std::size_t>(i)], in.units);
  return with_unit(si * unit.scale, unit, unknown_decimals(in, i));
}

// A given number (a bound) of unknown i, as written: one decimal beyond the value's at most,
// no trailing zeros.
std::string bound_text(const FitReportInput& in, int i, double si) {
  const ReportUnit unit =
      unknown_unit(in.parameters.unknowns[static_cast<std::size_t>(i)], in.units);
  return trimmed(si * unit.scale, unknown_decimals(in, i) + 1) +
         (unit.name.empty() ? "" : " " + unit.name);
}

std::string prior_text(const Unknown& u, UnitSystem system) {
  if (!u.prior) return "none";
  std::string text;
  if (u.prior->log_normal) {
    text =
        "log-normal, median " + trimmed(u.prior->mean, 4) + ", sd of ln " + trimmed(u.prior->sd, 4);
  } else {
    const ReportUnit unit = unknown_unit(u, system);
    const int decimals = decimals_for(u.prior->sd * unit.scale);
    text = "normal, " + with_unit(u.prior->mean * unit.scale, unit, decimals) + " ± " +
           with_unit(u.prior->sd * unit.scale, unit, decimals);
  }
  return u.nuisance ? text + " (nuisance)" : text;
}

// An SI value of `dimension` with two decimals, in `system`'s unit ("7.60 m/s", "17.00 mph").
std::string si_text(double si, Dimension dimension, UnitSystem system) {
  const ReportUnit unit = report_unit(dimension, system);
  return with_unit(si * unit.scale, unit, 2);
}

std::string speed_text(double speed, UnitSystem system) {
  return si_text(speed, Dimension::Speed, system);
}

// A separation state as the report prints it: direction, speed, yaw rate.
std::string separation_text(const SeparationState& s, UnitSystem system) {
  return fixed(s.direction() * kRadToDeg, 1) + " deg, " + speed_text(s.speed(), system) + ", " +
         fixed(s.state.yaw_rate * kRadToDeg, 1) + " deg/s";
}

std::string speed_or_na(const std::optional<double>& speed, UnitSystem system) {
  return speed ? speed_text(*speed, system) : std::string("n/a");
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

// ---- The verdict ----------------------------------------------------------------------------

void verdict_explanation(const FitSummary& summary, std::ostream& out) {
  const FitQuality fit_class = fit_quality(summary);
  if (fit_verdict(summary) == "suspiciously good") {
    out << "**Suspiciously good fit:** p > " << kSuspiciouslyGoodP
        << ": a chi-square this small happens by chance less than once in a thousand when the "
           "stated sigmas are right. The sigmas are likely too wide (or the evidence items not "
           "independent): the unknowns' sd then overstate the uncertainty, and the fit confirms "
           "less than its badge suggests. Review the sigmas before relying on the sd.\n\n";
  } else if (fit_class == FitQuality::Poor) {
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
}

void header_section(const FitReportInput& in, std::ostream& out) {
  const FitSummary& summary = in.summary;
  out << "# smacfit fit: " << in.case_file.scenario.name << "\n\n";
  out << "Case `" << printable(in.case_file.path) << "`\n\n";
  const std::string status = fit_status_name(summary.status);
  out << "**Status: " << status << "**";
  // The message is said once: only where it adds to the status.
  const std::string message = summary.message();
  if (!message.empty() && message != status) out << " (" << message << ")";
  const int dof = summary.degrees_of_freedom;
  out << ". Cost (chi-square) " << fixed(summary.cost, 3) << " over "
      << summary.best.residuals.size() << " residuals, " << dof
      << " degrees of freedom (measurements and priors less unknowns)";
  if (dof > 0) out << ", chi-square/dof " << fixed(summary.cost / dof, 2);
  out << ". p-value " << p_value_text(summary) << ": **fit " << fit_verdict(summary) << "**.\n\n";
  verdict_explanation(summary, out);
}

// ---- The headline ---------------------------------------------------------------------------

// The report's first line of results: one interval per fitted impact speed, and the method that
// made it.
std::string headline_speeds(const FitReportInput& in) {
  const FitSummary& summary = in.summary;
  std::string speeds;
  for (int i = 0; i < in.parameters.size(); ++i) {
    const Unknown& u = in.parameters.unknowns[static_cast<std::size_t>(i)];
    if (u.kind != UnknownKind::Speed) continue;
    speeds += (speeds.empty() ? "" : ", ") + u.name + " ";
    const std::optional<double> sd = sd_of(summary, i);
    const int decimals = unknown_decimals(in, i);
    const ReportUnit unit = unknown_unit(u, in.units);
    const double value = summary.values[static_cast<std::size_t>(i)] * unit.scale;
    speeds += sd ? fixed(value, decimals) + " ± " + with_unit(*sd * unit.scale, unit, decimals)
                 : with_unit(value, unit, 2) + " (no sd)";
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
std::string monte_carlo_disagreement(const FitReportInput& in) {
  const FitSummary& summary = in.summary;
  const MonteCarloSummary& mc = *in.mc;
  if (!summary.sd || mc.samples - mc.failed < 2) return "";
  std::string listed;
  for (int i = 0; i < in.parameters.size(); ++i) {
    const std::size_t k = static_cast<std::size_t>(i);
    const double interval = 2.0 * 1.645 * (*summary.sd)[k];
    const double band = mc.unknowns[k].p95 - mc.unknowns[k].p05;
    if (!(interval > 0) || std::abs(band / interval - 1.0) <= 0.25) continue;
    listed += (listed.empty() ? "" : ", ") + in.parameters.unknowns[k].name + " " +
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

void headline_section(const FitReportInput& in, std::ostream& out) {
  const std::optional<PosteriorSummary>& posterior = in.posterior;
  out << (posterior && posterior->ok
              ? posterior_headline(in.parameters, in.summary, *posterior, in.units)
              : headline_speeds(in));
  if (posterior && !posterior->ok) {
    out << "**Posterior not sampled:** " << posterior->message << ".\n\n";
  }
  if (in.mc) out << monte_carlo_disagreement(in);
  if (in.mc && in.mc->stopped > 0) {
    out << "**Monte Carlo stopped:** " << in.mc->stopped << " of " << in.mc->samples
        << " samples were stopped by the run's wall-clock limit (fit.max_wall_seconds) and are "
           "left out; the percentiles are of the "
        << in.mc->samples - in.mc->failed << " that finished.\n\n";
  }
  if (!in.summary.best.contact && in.summary.best.simulation.vehicles.size() > 1) {
    out << "**Warning:** at the best fit the vehicles do not touch.\n\n";
  }
}

// ---- Unknowns -------------------------------------------------------------------------------

bool unknown_set_by_prior(const FitReportInput& in, int i) {
  const std::optional<double> sd = sd_of(in.summary, i);
  return sd && set_by_prior(in.parameters.unknowns[static_cast<std::size_t>(i)],
                            in.summary.values[static_cast<std::size_t>(i)], *sd);
}

bool unknown_sd_set_by_range(const FitSummary& summary, int i) {
  return i < static_cast<int>(summary.sd_set_by_range.size()) &&
         summary.sd_set_by_range[static_cast<std::size_t>(i)];
}

// The note column of unknown i: what decides its value or its sd, besides the evidence.
std::string unknown_note(const FitReportInput& in, int i) {
  const std::size_t k = static_cast<std::size_t>(i);
  std::vector<std::string> notes;
  if (in.summary.at_bound[k])
    notes.push_back("**at a bound**: the evidence pushes beyond the range");
  if (unknown_sd_set_by_range(in.summary, i)) {
    notes.push_back("**sd set by the range**: the evidence leaves it free across min .. max");
  }
  if (unknown_set_by_prior(in, i)) {
    notes.push_back("**set by its prior, not by the evidence**: value and sd are the prior's");
  }
  if (in.mc) {
    const Percentiles& p = in.mc->unknowns[k];
    notes.push_back("Monte Carlo 5/50/95 %: " + unknown_text(in, i, p.p05) + " / " +
                    unknown_text(in, i, p.p50) + " / " + unknown_text(in, i, p.p95));
  }
  std::string text;
  for (const std::string& note : notes) text += (text.empty() ? "" : "; ") + note;
  return text;
}

void unknowns_section(const FitReportInput& in, std::ostream& out) {
  out << "## Unknowns\n\nThe sd of each unknown is its marginal sd with every other unknown "
         "and nuisance parameter free (covariance of the whole problem, priors included); each "
         "value is given to the decimal its sd supports.\n\n"
      << markdown_table_head({"unknown", "value", "sd", "min", "max", "prior", "note"});
  for (int i = 0; i < in.parameters.size(); ++i) {
    const std::size_t k = static_cast<std::size_t>(i);
    const Unknown& u = in.parameters.unknowns[k];
    const std::optional<double> sd = sd_of(in.summary, i);
    out << "| " << u.name << " | " << unknown_text(in, i, in.summary.values[k]) << " | "
        << (sd ? unknown_text(in, i, *sd) : std::string("n/a")) << " | "
        << bound_text(in, i, u.lower) << " | " << bound_text(in, i, u.upper) << " | "
        << prior_text(u, in.units) << " | " << unknown_note(in, i) << " |\n";
  }
}

// ---- Vehicles -------------------------------------------------------------------------------

void vehicle_row(const FitReportInput& in, const Scenario& fitted, std::size_t v,
                 std::ostream& out) {
  const VehicleOutcome& o = in.summary.best.simulation.vehicles[v];
  const int index = in.parameters.find(UnknownKind::Speed, static_cast<int>(v));
  const ReportUnit speed = report_unit(Dimension::Speed, in.units);
  const ReportUnit length = report_unit(Dimension::Length, in.units);
  out << "| " << o.id << " | " << speed_text(fitted.start[v].speed, in.units)
      << (index >= 0 ? " (fitted)" : " (given)") << " | " << speed_text(o.delta_v, in.units);
  if (in.mc && v < in.mc->delta_v.size()) {
    out << " (MC " << fixed(in.mc->delta_v[v].p05 * speed.scale, 2) << "-"
        << fixed(in.mc->delta_v[v].p95 * speed.scale, 2) << ")";
  }
  out << " | " << fixed(o.pdof * kRadToDeg, 1) << " deg | ";
  if (o.primary_separation.valid) {
    out << separation_text(o.primary_separation, in.units);
  } else {
    out << (o.contact ? "not in the primary collision" : "no contact");
  }
  out << " | " << fixed(o.final_state.position.x() * length.scale, 2) << ", "
      << fixed(o.final_state.position.y() * length.scale, 2) << " " << length.name << ", "
      << fixed(o.final_state.heading * kRadToDeg, 1) << " deg"
      << (o.at_rest ? "" : " (still moving)") << " |\n";
}

void vehicles_section(const FitReportInput& in, const Scenario& fitted, std::ostream& out) {
  out << "\n## Vehicles at the best fit\n\n"
      << markdown_table_head({"vehicle", "impact speed", "delta-V", "PDOF",
                              "primary separation (dir, speed, yaw rate)", "rest (x, y, heading)"});
  for (std::size_t v = 0; v < in.case_file.scenario.vehicles.size(); ++v) {
    vehicle_row(in, fitted, v, out);
  }
  bool later_contacts = false;
  for (const VehicleOutcome& o : in.summary.best.simulation.vehicles) {
    if (!last_contact_is_later(o)) continue;
    if (!later_contacts) {
      out << "\nThe separation is the primary one, the end of the primary collision, which the "
             "departure evidence is compared with. Later contacts (another collision, in the "
             "run-out):\n\n";
      later_contacts = true;
    }
    out << "- " << o.id << ": last contact ends at " << fixed(o.last_contact.time, 3)
        << " s: " << separation_text(o.last_contact, in.units) << " (dir, speed, yaw rate)\n";
  }
}

// ---- Residuals ------------------------------------------------------------------------------

void residuals_section(const FitReportInput& in, std::ostream& out) {
  out << "\n## Residuals: what fits and what does not\n\n"
         "Normalized = (simulated - measured) / sigma (a crush station's net of its profile's "
         "common offset, a departure's direction and speed net of the collision's impulse error, "
         "each shown in its own rows; a factor's prior ln(simulated / measured) / sigma); "
         "|normalized| > 2 is a poor match, > 3 a clear misfit. Each row in its unit, to the "
         "decimal its sigma supports; "
      << (in.units == UnitSystem::Us
              ? "crush stations in inches.\n\n"
              : "an EDR's delta-V and speeds in km/h, as the EDR plot and the recorder's own "
                "printout give them.\n\n")
      << markdown_table_head({"evidence", "component", "unit", "measured", "simulated", "sigma",
                              "normalized", "share of cost"});
  const double cost = in.summary.cost;
  for (const ResidualBlock& block : in.summary.best.blocks) {
    for (std::size_t c = 0; c < block.components.size(); ++c) {
      const ReportUnit unit = residual_unit(block, block.components[c], in.parameters, in.units);
      const int decimals = decimals_for(block.sigma[c] * unit.scale);
      const double r = block.normalized[c];
      const double share = cost > 0 ? 100.0 * r * r / cost : 0.0;
      const char* bold = std::abs(r) > 3 ? "**" : "";
      out << "| " << block.evidence << " | " << block.components[c] << " | "
          << (unit.name.empty() ? "-" : unit.name) << " | "
          << fixed(block.measured[c] * unit.scale, decimals) << " | "
          << fixed(block.simulated[c] * unit.scale, decimals) << " | "
          << fixed(block.sigma[c] * unit.scale, decimals) << " | " << bold << fixed(r, 2) << bold
          << " | " << fixed(share, 1) << " % |\n";
    }
  }
}

// ---- CRASH3 ---------------------------------------------------------------------------------

// How CRASH3 reached a vehicle's impact speed, as the report says it.
std::string impact_speed_method(const Crash3Result& r, const Crash3VehicleResult& v) {
  if (!v.impact_speed) return "";
  return r.method == Crash3Method::Momentum ? "momentum" : "separation velocity - damage delta-V";
}

std::string separation_words(const Crash3CaseAnalysis& a, const VehicleSeparation& sep) {
  const std::string& id = a.scenario.vehicles[static_cast<std::size_t>(sep.vehicle)].id;
  if (sep.source == SeparationSource::Departure) {
    return id + " from evidence.departure[" + std::to_string(sep.departure_evidence) + "]";
  }
  if (sep.source == SeparationSource::Trajectory && sep.trajectory) {
    return id + " by the trajectory analysis of evidence.rest[" +
           std::to_string(sep.trajectory->rest_evidence) + "]";
  }
  return id + " unknown (" + sep.reason + ")";
}

// The impact speed the search's CRASH3 start point gives the vehicle `id`, if any.
std::optional<double> seed_speed(const Crash3Seed& seed, const std::string& id) {
  for (const Crash3VehicleResult& v : seed.result.vehicles) {
    if (v.id == id) return v.impact_speed;
  }
  return std::nullopt;
}

// The search's CRASH3 start point, said where it is not the answer above: it uses the
// separation velocities of evidence.departure only (fit/crash3_seed.h).
std::string seed_words(const FitReportInput& in) {
  const Crash3Seed& seed = in.seed;
  bool same = seed.result.method == in.crash3.crash3.method && seed.refused.empty();
  std::string speeds;
  for (const Crash3VehicleResult& v : in.crash3.crash3.vehicles) {
    const std::optional<double> s = seed_speed(seed, v.id);
    same = same && s.has_value() == v.impact_speed.has_value() && (!s || *s == *v.impact_speed);
    if (s) speeds += (speeds.empty() ? "" : ", ") + v.id + " " + speed_or_na(s, in.units);
  }
  if (same) return "";
  std::string text =
      "\n**The search's CRASH3 start point differs:** it is CRASH3 with the "
      "separation velocities of evidence.departure only (fit/fit.md, \"Start "
      "points\"): method " +
      std::string(crash3_method_name(seed.result.method));
  text += speeds.empty() ? ", no impact speed, so no start point" : ", impact speeds " + speeds;
  if (!seed.refused.empty()) text += "; " + seed.refused;
  return text + ". It is only where the search began; the answer above is CRASH3's.\n";
}

void crash3_table(const FitReportInput& in, const Scenario& fitted, std::ostream& out) {
  const Crash3CaseAnalysis& a = in.crash3;
  out << markdown_table_head({"vehicle", "CRASH3 delta-V", "fit delta-V", "CRASH3 impact speed",
                              "fit impact speed", "difference"});
  for (std::size_t v = 0; v < a.crash3.vehicles.size(); ++v) {
    const Crash3VehicleResult& c = a.crash3.vehicles[v];
    const std::size_t k = static_cast<std::size_t>(a.case_vehicle[v]);
    const VehicleOutcome& o = in.summary.best.simulation.vehicles[k];
    const double fit_speed = fitted.start[k].speed;
    const UnitSystem units = in.units;
    out << "| " << c.id << " | " << speed_or_na(c.delta_v, units) << " | "
        << speed_text(o.delta_v, units) << " | " << speed_or_na(c.impact_speed, units)
        << (c.impact_speed ? " (" + impact_speed_method(a.crash3, c) + ")" : "") << " | "
        << speed_text(fit_speed, units) << " | "
        << (c.impact_speed ? speed_text(fit_speed - *c.impact_speed, units) : "") << " |\n";
  }
}

// The figures of `smacfit crash` past any road vehicle's speed, which make its answer no result
// (it exits 4; core/crash3.h crash3_figures_beyond_limit); none where it was not run.
std::vector<std::string> crash3_figures_refused(const Crash3CaseAnalysis& a) {
  return a.problems.empty() ? crash3_figures_beyond_limit(a.crash3) : std::vector<std::string>{};
}

void crash3_section(const FitReportInput& in, const Scenario& fitted, std::ostream& out) {
  const Crash3CaseAnalysis& a = in.crash3;
  out << "\n## CRASH3 estimate beside the fit\n\n";
  if (!a.problems.empty()) {
    out << "CRASH3 was not run: `smacfit crash` refuses this case:\n\n";
    for (const Diagnostic& d : in.case_file.diagnostics(a.problems)) {
      out << "- " << d.to_string() << "\n";
    }
    out << seed_words(in);
    return;
  }
  if (const std::vector<std::string> refused = crash3_figures_refused(a); !refused.empty()) {
    out << "CRASH3 gives no result: `smacfit crash` stops on this case (exit 4):\n\n";
    for (const std::string& why : refused) out << "- " << why << "\n";
    out << seed_words(in);
    return;
  }
  out << "`smacfit crash` on this case: method " << crash3_method_name(a.crash3.method)
      << " (damage, then linear momentum where the impact courses allow it); separation "
         "velocities ";
  for (std::size_t v = 0; v < a.separations.size(); ++v) {
    out << (v == 0 ? "" : "; ") << separation_words(a, a.separations[v]);
  }
  out << ".\n\n";
  crash3_table(in, fitted, out);
  for (const Problem& p : a.crash3.problems) out << "\n- CRASH3: " << p.to_string();
  for (const std::string& w : consistency_warning_texts(a.crash3, a.scenario, in.units)) {
    out << "\n- CRASH3 warning: " << w;
  }
  out << "\n" << seed_words(in);
}

// ---- Alternatives, notes, run record --------------------------------------------------------

void alternatives_section(const FitReportInput& in, std::ostream& out) {
  out << "\n## Alternative solutions\n\n";
  if (in.summary.alternatives.empty()) {
    out << "None: no other distinct minimum came within the threshold of the best (cost <= "
           "best + 4 + 0.5 x best).\n";
    return;
  }
  out << "Other distinct minima whose cost is close to the best (cost <= best + 4 + 0.5 x "
         "best): the evidence may admit them.\n\n";
  std::vector<std::string> columns = {"cost"};
  for (const Unknown& u : in.parameters.unknowns) columns.push_back(u.name);
  out << markdown_table_head(columns);
  for (const LocalMinimum& m : in.summary.alternatives) {
    out << "| " << fixed(m.cost, 3) << " |";
    for (int i = 0; i < in.parameters.size(); ++i) {
      out << " " << unknown_text(in, i, m.values[static_cast<std::size_t>(i)]) << " |";
    }
    out << "\n";
  }
}

std::vector<std::string> crash3_notes(const Crash3CaseAnalysis& a) {
  std::vector<std::string> notes = a.notes;
  notes.insert(notes.end(), a.crash3.notes.begin(), a.crash3.notes.end());
  for (const VehicleSeparation& s : a.separations) {
    notes.insert(notes.end(), s.notes.begin(), s.notes.end());
  }
  return notes;
}

void notes_section(const FitReportInput& in, const Scenario& fitted, std::ostream& out) {
  const SimulationResult& best = in.summary.best.simulation;
  const std::string extensions = describe_extension_results(in.case_file.scenario, best, in.units);
  if (!extensions.empty()) {
    out << "\n## SMAC-87 options at the best fit\n\n```\n" << extensions << "```\n";
  }
  out << "\n## Assumptions and notes\n\n";
  for (const std::string& note : in.summary.notes) out << "- " << note << "\n";
  for (const std::string& w : warning_texts(best.warnings, fitted, in.units)) {
    out << "- " << w << "\n";
  }
  for (const std::string& note : crash3_notes(in.crash3)) {
    out << "- " << (note.rfind("CRASH3", 0) == 0 ? "" : "CRASH3: ") << note << "\n";
  }
  out << "\n## Run record\n\n";
  for (const auto& [key, value] : in.run.items()) {
    out << "- " << key << ": " << value.dump() << "\n";
  }
}

// ---- JSON -----------------------------------------------------------------------------------

Json optional_json(const std::optional<double>& value, double scale = 1.0) {
  return value ? Json(*value * scale) : Json(nullptr);
}

Json unknown_json(const FitReportInput& in, int i) {
  const std::size_t k = static_cast<std::size_t>(i);
  const Unknown& u = in.parameters.unknowns[k];
  const FitSummary& summary = in.summary;
  const auto display = [&u](double si) { return si_to_display(u.dimension, si); };
  Json entry = {
      {"name", u.name},
      {"value", summary.values.empty() ? Json(nullptr) : Json(display(summary.values[k]))},
      {"sd", summary.sd ? Json(display((*summary.sd)[k])) : Json(nullptr)},
      {"sd_curvature",
       summary.sd_curvature ? Json(display((*summary.sd_curvature)[k])) : Json(nullptr)},
      {"min", display(u.lower)},
      {"max", display(u.upper)},
      // The unit of the values above: SI (angles in degrees), a braking deceleration in g.
      {"unit", u.kind == UnknownKind::BrakingDeceleration ? std::string("g")
                                                          : std::string(display_unit(u.dimension))},
      {"at_bound", summary.at_bound.empty() ? false : static_cast<bool>(summary.at_bound[k])},
      {"sd_set_by_range", unknown_sd_set_by_range(summary, i)},
      {"set_by_prior", !summary.values.empty() && unknown_set_by_prior(in, i)},
      {"nuisance", u.nuisance},
  };
  if (u.prior) {
    entry["prior"] =
        u.prior->log_normal
            ? Json{{"kind", "log-normal"}, {"median", u.prior->mean}, {"sd_ln", u.prior->sd}}
            : Json{{"kind", "normal"},
                   {"mean", display(u.prior->mean)},
                   {"sd", display(u.prior->sd)}};
  }
  if (in.mc) {
    entry["p05"] = display(in.mc->unknowns[k].p05);
    entry["p50"] = display(in.mc->unknowns[k].p50);
    entry["p95"] = display(in.mc->unknowns[k].p95);
  }
  return entry;
}

Json vehicles_json(const FitReportInput& in, const Scenario& fitted) {
  Json vehicles = Json::array();
  for (std::size_t v = 0; v < fitted.vehicles.size(); ++v) {
    const VehicleOutcome& o = in.summary.best.simulation.vehicles[v];
    Json entry = {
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
    if (in.mc && v < in.mc->delta_v.size()) {
      const Percentiles& p = in.mc->delta_v[v];
      entry["delta_v_range"] = {{"p05", p.p05}, {"p50", p.p50}, {"p95", p.p95}};
    }
    vehicles.push_back(entry);
  }
  add_vehicle_extensions(in.case_file.scenario, in.summary.best.simulation, &vehicles);
  return vehicles;
}

Json residuals_json(const FitSummary& summary) {
  Json residuals = Json::array();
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
  return residuals;
}

Json alternatives_json(const FitReportInput& in) {
  Json alternatives = Json::array();
  for (const LocalMinimum& m : in.summary.alternatives) {
    Json values = Json::array();
    for (int i = 0; i < in.parameters.size(); ++i) {
      const Unknown& u = in.parameters.unknowns[static_cast<std::size_t>(i)];
      values.push_back(
          {{"name", u.name},
           {"value", si_to_display(u.dimension, m.values[static_cast<std::size_t>(i)])}});
    }
    alternatives.push_back({{"cost", m.cost}, {"unknowns", values}, {"origin", m.origin}});
  }
  return alternatives;
}

// `crash3`: `smacfit crash`'s answer for the case (its method and per vehicle its numbers, the
// separation's source), the problems that stopped it, and the search's start point.
Json crash3_json(const FitReportInput& in) {
  const Crash3CaseAnalysis& a = in.crash3;
  const std::vector<std::string> refused = crash3_figures_refused(a);
  const bool answered = a.problems.empty() && refused.empty();
  Json vehicles = Json::array();
  for (std::size_t v = 0; v < a.crash3.vehicles.size() && answered; ++v) {
    const Crash3VehicleResult& c = a.crash3.vehicles[v];
    const std::string method = impact_speed_method(a.crash3, c);
    vehicles.push_back({{"id", c.id},
                        {"delta_v", optional_json(c.delta_v)},
                        {"pdof", optional_json(c.pdof, kRadToDeg)},
                        {"impact_speed", optional_json(c.impact_speed)},
                        {"impact_speed_method", method.empty() ? Json(nullptr) : Json(method)},
                        {"crush_energy", c.crush_energy},
                        {"separation_source", separation_source_name(a.separations[v].source)}});
  }
  Json problems = Json::array();
  for (const Diagnostic& d : in.case_file.diagnostics(a.problems))
    problems.push_back(d.to_string());
  for (const std::string& why : refused) problems.push_back(why);
  Json seed_vehicles = Json::array();
  for (const Crash3VehicleResult& c : in.seed.result.vehicles) {
    seed_vehicles.push_back({{"id", c.id}, {"impact_speed", optional_json(c.impact_speed)}});
  }
  Json seed = {{"method", crash3_method_name(in.seed.result.method)},
               {"vehicles", seed_vehicles},
               {"start_point", in.seed.values.has_value()}};
  if (!in.seed.refused.empty()) seed["refused"] = in.seed.refused;
  // The consistency checks CRASH3 failed, as `crash --json`'s `warnings` (SI text).
  const Json warnings =
      answered ? Json(consistency_warning_texts(a.crash3, a.scenario)) : Json::array();
  return {{"method", answered ? crash3_method_name(a.crash3.method) : "none"},
          {"vehicles", vehicles},
          {"warnings", warnings},
          {"problems", problems},
          {"seed", seed}};
}

}  // namespace

std::string fit_verdict(const FitSummary& summary) {
  const FitQuality quality = fit_quality(summary);
  if (quality == FitQuality::Good && summary.p_value && *summary.p_value > kSuspiciouslyGoodP) {
    return "suspiciously good";
  }
  return fit_quality_name(quality);
}

bool set_by_prior(const Unknown& unknown, double value, double sd) {
  if (!unknown.prior || !(unknown.prior->sd > 0)) return false;
  const Prior& prior = *unknown.prior;
  if (prior.log_normal) {
    if (!(value > 0) || !(prior.mean > 0)) return false;
    const double sd_ln = sd / value;
    return std::abs(sd_ln / prior.sd - 1.0) <= kPriorSdFraction &&
           std::abs(std::log(value / prior.mean)) <= kPriorMeanSds * prior.sd;
  }
  return std::abs(sd / prior.sd - 1.0) <= kPriorSdFraction &&
         std::abs(value - prior.mean) <= kPriorMeanSds * prior.sd;
}

std::string markdown_report(const FitReportInput& in) {
  std::ostringstream out;
  header_section(in, out);
  if (in.summary.status == FitStatus::Failed) return out.str();
  headline_section(in, out);
  unknowns_section(in, out);
  if (in.posterior && in.posterior->ok) {
    out << posterior_markdown(in.parameters, in.case_file.scenario, *in.posterior, in.units);
  }
  const Scenario fitted = apply_parameters(in.case_file.scenario, in.parameters, in.summary.values);
  vehicles_section(in, fitted, out);
  residuals_section(in, out);
  crash3_section(in, fitted, out);
  alternatives_section(in, out);
  notes_section(in, fitted, out);
  return out.str();
}

Json fit_json(const FitReportInput& in) {
  const FitSummary& summary = in.summary;
  const Scenario& scenario = in.case_file.scenario;
  // The unknowns the fit section lists (or the default speeds), as the contract has them; the
  // default nuisance parameters apart, in `nuisance_parameters` (same fields).
  Json unknowns = Json::array();
  Json nuisance = Json::array();
  for (int i = 0; i < in.parameters.size(); ++i) {
    (in.parameters.unknowns[static_cast<std::size_t>(i)].listed ? unknowns : nuisance)
        .push_back(unknown_json(in, i));
  }
  const bool best = summary.best.ok;
  const Scenario fitted =
      best ? apply_parameters(scenario, in.parameters, summary.values) : scenario;
  Json result = {
      {"format", "smacfit-result/1"},
      {"command", "fit"},
      {"status", fit_status_name(summary.status)},
      {"message", summary.message()},
      {"quality", fit_verdict(summary)},
      {"cost", summary.cost},
      {"degrees_of_freedom", summary.degrees_of_freedom},
      {"p_value", optional_json(summary.p_value)},
      {"unknowns", unknowns},
      {"nuisance_parameters", nuisance},
      {"vehicles", best ? vehicles_json(in, fitted) : Json::array()},
      {"residuals", best ? residuals_json(summary) : Json::array()},
      {"crash3", crash3_json(in)},
      {"alternatives", alternatives_json(in)},
      {"notes", summary.notes},
      {"run", in.run},
  };
  if (!summary.stopped_by.empty()) result["stopped_by"] = summary.stopped_by;
  if (in.mc) {
    result["monte_carlo"] = {
        {"samples", in.mc->samples}, {"failed", in.mc->failed}, {"stopped", in.mc->stopped}};
  }
  if (!scenario.evidence.edr.empty()) {
    result["edr"] = edr_json(scenario, in.parameters, summary);
  }
  if (best) {
    // Where the kinetic energy went at the best fit (J), as in `simulate --json`.
    const CollisionEnergy& energy = summary.best.simulation.energy;
    result["energy"] = {{"crush", energy.crush},
                        {"friction", energy.friction},
                        {"restitution", energy.restitution}};
    add_constraints(scenario, summary.best.simulation, &result);
  }
  return result;
}

}  // namespace smacfit
