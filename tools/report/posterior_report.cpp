#include "tools/report/posterior_report.h"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "core/units.h"
#include "tools/report/quantity_text.h"
#include "tools/report/text_format.h"

namespace smacfit {

namespace {

// Where the sd and the posterior's 68 % half-width ((q84 - q16) / 2) differ by more than this
// fraction, the report says so (fit/fit.md, "Posterior sampling").
constexpr double kDisagreementFraction = 0.25;

double shown(const Unknown& u, double si) { return si_to_display(u.dimension, si); }

// An unknown's value in its dimension's unit of `units` (m/s or mph, m or ft, deg); in SI as
// si_to_display gives it.
double shown(const Unknown& u, double si, UnitSystem units) {
  return units == UnitSystem::Si ? shown(u, si) : si * report_unit(u.dimension, units).scale;
}

std::string unit_suffix(Dimension dimension, UnitSystem units) {
  const std::string unit = report_unit(dimension, units).name;
  return unit.empty() ? "" : " " + unit;
}

nlohmann::json quantiles_json(const CoordinateSummary& s, const Unknown* u) {
  const auto value = [u](double si) { return u ? shown(*u, si) : si; };
  return {{"mean", value(s.mean)}, {"median", value(s.median)}, {"p05", value(s.q05)},
          {"p16", value(s.q16)},   {"p84", value(s.q84)},       {"p95", value(s.q95)}};
}

std::string status_words(const PosteriorSummary& posterior) {
  std::ostringstream text;
  text << posterior.walkers * (posterior.steps - posterior.burn_in) << " samples of "
       << posterior.walkers << " walkers";
  if (posterior.until_converged) text << ", run until converged";
  if (posterior.converged) {
    text << ", converged";
  } else {
    text << ", **not converged** (" << posterior.message << ")";
  }
  return text.str();
}

// A diagnostic figure, or null and its reason where it could not be estimated (a chain too
// short for its acceptance: ChainDiagnostics::tau_not_estimated).
void add_diagnostic(const std::string& key, double value, const std::string& not_estimated,
                    nlohmann::json* entry) {
  (*entry)[key] = not_estimated.empty() ? nlohmann::json(value) : nlohmann::json(nullptr);
  if (!not_estimated.empty()) (*entry)[key + "_not_estimated"] = not_estimated;
}

std::string diagnostic_text(double value, int decimals, const std::string& not_estimated) {
  return not_estimated.empty() ? fixed(value, decimals) : "not estimated: chain too short";
}

}  // namespace

nlohmann::json posterior_json(const ParameterSet& parameters, const Scenario& scenario,
                              const PosteriorSummary& posterior) {
  nlohmann::json unknowns = nlohmann::json::array();
  for (int i = 0; i < parameters.size() && i < static_cast<int>(posterior.unknowns.size()); ++i) {
    const Unknown& u = parameters.unknowns[i];
    nlohmann::json entry = quantiles_json(posterior.unknowns[i], &u);
    entry["name"] = u.name;
    entry["unit"] = std::string(display_unit(u.dimension));
    const ChainDiagnostics& d = posterior.diagnostics;
    add_diagnostic("tau", d.tau[i], d.tau_not_estimated[i], &entry);
    add_diagnostic("ess", d.ess[i], d.tau_not_estimated[i], &entry);
    add_diagnostic("split_rhat", d.split_rhat[i], d.split_rhat_not_estimated[i], &entry);
    unknowns.push_back(entry);
  }
  nlohmann::json delta_v = nlohmann::json::array();
  for (std::size_t v = 0; v < posterior.delta_v.size() && v < scenario.vehicles.size(); ++v) {
    nlohmann::json entry = quantiles_json(posterior.delta_v[v], nullptr);
    entry["vehicle"] = scenario.vehicles[v].id;
    delta_v.push_back(entry);
  }
  nlohmann::json basins = nlohmann::json::array();
  for (const PosteriorBasin& basin : posterior.basins) {
    basins.push_back({{"origin", basin.origin}, {"cost", basin.cost}, {"share", basin.share}});
  }
  return {{"samples", posterior.walkers * (posterior.steps - posterior.burn_in)},
          {"walkers", posterior.walkers},
          {"steps", posterior.steps},
          {"burn_in", posterior.burn_in},
          {"acceptance", posterior.acceptance},
          {"evaluations", posterior.evaluations},
          {"converged", posterior.converged},
          {"until_converged", posterior.until_converged},
          {"message", posterior.message},
          {"unknowns", unknowns},
          {"delta_v", delta_v},
          {"basins", basins}};
}

nlohmann::json posterior_draws_json(const ParameterSet& parameters,
                                    const PosteriorSummary& posterior) {
  const EnsembleChain& chain = posterior.chain;
  const int kept_steps = std::max(0, chain.steps - posterior.burn_in);
  const long kept = static_cast<long>(kept_steps) * chain.walkers;
  // The thinning step: the smallest that keeps at most kMaxPosteriorDraws draws.
  const long every = std::max(1L, (kept + kMaxPosteriorDraws - 1) / kMaxPosteriorDraws);
  nlohmann::json unknowns = nlohmann::json::array();
  for (int i = 0; i < parameters.size() && i < chain.dimension; ++i) {
    const Unknown& u = parameters.unknowns[i];
    if (u.kind != UnknownKind::Speed) continue;
    nlohmann::json values = nlohmann::json::array();
    for (long j = 0; j < kept; j += every) {
      const int step = posterior.burn_in + static_cast<int>(j / chain.walkers);
      const int walker = static_cast<int>(j % chain.walkers);
      // 0.1 mm/s: far below any speed's posterior width, and a short number on the page.
      values.push_back(std::round(si_to_display(u.dimension, chain.at(step, walker, i)) * 1e4) /
                       1e4);
    }
    unknowns.push_back(
        {{"name", u.name}, {"unit", std::string(display_unit(u.dimension))}, {"values", values}});
  }
  const long count = kept > 0 ? (kept + every - 1) / every : 0;
  return {{"every", every}, {"count", count}, {"kept", kept}, {"unknowns", unknowns}};
}

std::string posterior_markdown(const ParameterSet& parameters, const Scenario& scenario,
                               const PosteriorSummary& posterior, UnitSystem units) {
  std::ostringstream out;
  out << "\n## Posterior\n\nAn ensemble MCMC (affine-invariant stretch and differential-"
         "evolution moves) over every unknown, whose log-density is -1/2 x the chi-square above "
         "(priors included) inside the unknowns' ranges: "
      << status_words(posterior) << "; " << posterior.burn_in << " burn-in steps of "
      << posterior.steps << " discarded, acceptance " << fixed(posterior.acceptance, 2) << ", "
      << posterior.evaluations << " simulations (fit/fit.md, \"Posterior sampling\").\n\n"
      << markdown_table_head({"unknown", "median", "16-84 %", "5-95 %", "mean", "ESS",
                              "split-R-hat", "autocorrelation (steps)"});
  for (int i = 0; i < parameters.size() && i < static_cast<int>(posterior.unknowns.size()); ++i) {
    const Unknown& u = parameters.unknowns[i];
    const CoordinateSummary& s = posterior.unknowns[i];
    // In the report's unit of the unknown (ms, g, deg), to two significant digits of the
    // 68 % half-width.
    const ChainDiagnostics& d = posterior.diagnostics;
    const std::string& no_tau = d.tau_not_estimated[i];
    const ReportUnit unit = unknown_unit(u, units);
    const int decimals = decimals_for(0.5 * (s.q84 - s.q16) * unit.scale);
    const auto text = [&](double si) { return fixed(si * unit.scale, decimals); };
    out << "| " << u.name << " | " << with_unit(s.median * unit.scale, unit, decimals) << " | "
        << text(s.q16) << " .. " << text(s.q84) << " | " << text(s.q05) << " .. " << text(s.q95)
        << " | " << text(s.mean) << " | " << diagnostic_text(d.ess[i], 0, no_tau) << " | "
        << diagnostic_text(d.split_rhat[i], 4, d.split_rhat_not_estimated[i]) << " | "
        << diagnostic_text(d.tau[i], 1, no_tau) << " |\n";
  }
  out << "\n" << markdown_table_head({"vehicle", "delta-V median", "16-84 %", "5-95 %"});
  const ReportUnit speed = report_unit(Dimension::Speed, units);
  const auto speed_text = [&speed](double si) { return fixed(si * speed.scale, 2); };
  for (std::size_t v = 0; v < posterior.delta_v.size() && v < scenario.vehicles.size(); ++v) {
    const CoordinateSummary& s = posterior.delta_v[v];
    out << "| " << scenario.vehicles[v].id << " | " << speed_text(s.median) << " " << speed.name
        << " | " << speed_text(s.q16) << " .. " << speed_text(s.q84) << " | " << speed_text(s.q05)
        << " .. " << speed_text(s.q95) << " |\n";
  }
  if (posterior.basins.size() > 1) {
    out << "\nShare of the posterior nearest each minimum of the search:";
    for (const PosteriorBasin& basin : posterior.basins) {
      out << " " << basin.origin << " (chi-square " << fixed(basin.cost, 2) << ") "
          << fixed(100.0 * basin.share, 1) << " %;";
    }
    out << "\n";
  }
  return out.str();
}

std::string posterior_headline(const ParameterSet& parameters, const FitSummary& fit,
                               const PosteriorSummary& posterior, UnitSystem units) {
  const ReportUnit speed = report_unit(Dimension::Speed, units);
  const auto speed_text = [&speed](double si) { return fixed(si * speed.scale, 2); };
  std::string speeds;
  std::string differing;
  for (int i = 0; i < parameters.size() && i < static_cast<int>(posterior.unknowns.size()); ++i) {
    const Unknown& u = parameters.unknowns[i];
    const CoordinateSummary& s = posterior.unknowns[i];
    if (u.kind == UnknownKind::Speed) {
      speeds += (speeds.empty() ? "" : ", ") + u.name + " " + speed_text(s.median) + " " +
                speed.name + " (" + speed_text(s.q16) + " .. " + speed_text(s.q84) + ")";
    }
    const double half_width = 0.5 * (s.q84 - s.q16);
    if (fit.sd && half_width > 0 &&
        std::abs((*fit.sd)[i] / half_width - 1.0) > kDisagreementFraction) {
      differing += (differing.empty() ? "" : ", ") + u.name + " (sd " +
                   fixed(shown(u, (*fit.sd)[i], units), 3) + ", posterior " +
                   fixed(shown(u, half_width, units), 3) + unit_suffix(u.dimension, units) + ")";
    }
  }
  std::string text;
  if (!speeds.empty()) {
    text += "**Impact speeds:** " + speeds + " (posterior median and 16-84 % interval; " +
            status_words(posterior) + ").\n\n";
  }
  if (!differing.empty()) {
    text += "**The sd and the posterior differ** by more than 25 % for " + differing +
            ". The posterior is the headline: it follows the chi-square wherever it goes, while "
            "the sd is the curvature at the best fit widened by one profile point per side; on a "
            "cost that is skewed, flat or only piecewise smooth the two part (fit/fit.md, "
            "\"Posterior sampling\").\n\n";
  }
  return text;
}

}  // namespace smacfit
