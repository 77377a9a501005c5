// The summary of a case's fit block (tools/case/case_summary.h): the optimizer and its guards,
// the unknowns with their bounds, the model uncertainty and the priors the fit will use.
#include <cstddef>
#include <sstream>
#include <string>
#include <vector>

#include "core/problem.h"
#include "core/units.h"
#include "fit/fit_spec.h"
#include "fit/parameters.h"
#include "tools/case/case_summary_parts.h"

namespace smacfit::case_summary {

namespace {

void describe_unknowns(std::ostringstream& out, const Echo& e, const FitSpec& fit) {
  if (fit.unknowns.empty()) {
    out << "  unknowns: default (the start speed of every vehicle, 0 .. "
        << e.bound(60.0, Dimension::Speed) << ")\n";
  }
  for (std::size_t k = 0; k < fit.unknowns.size(); ++k) {
    const UnknownSpec& unknown = fit.unknowns[k];
    const Dimension dimension = unknown_dimension(unknown.kind);
    const std::string path = at("fit.unknowns", k) + ".";
    const auto bound = [&](double si, const char* key) {
      return e.bound(si, dimension, path + key);
    };
    out << "  unknown " << unknown.name << ":";
    if (unknown.min) out << " min " << bound(*unknown.min, "min");
    if (unknown.max) out << (unknown.min ? "," : "") << " max " << bound(*unknown.max, "max");
    if (unknown.within) {
      out << (unknown.min || unknown.max ? "," : "") << " within +-"
          << bound(*unknown.within, "within") << " of the start value";
    }
    if (unknown.prior) out << (unknown.min || unknown.max || unknown.within ? "," : "") << " prior";
    if (!unknown.min && !unknown.max && !unknown.within && !unknown.prior) {
      out << " no bounds given";
    }
    out << "\n";
  }
}

}  // namespace

void describe_fit(std::ostringstream& out, const Echo& e, const Scenario& scenario,
                  const FitSpec& fit) {
  out << "Fit: optimizer " << fit.optimizer << ", " << fit.starts << " start"
      << (fit.starts == 1 ? "" : "s") << ", random seed " << fit.random_seed << "\n";
  if (fit.max_wall_seconds) {
    out << "  the run stops after " << number(*fit.max_wall_seconds) << " s of wall-clock time\n";
  }
  if (fit.max_evaluations) {
    out << "  the run stops after " << *fit.max_evaluations << " evaluations\n";
  }
  describe_unknowns(out, e, fit);
  // What the fit will vary, with the default nuisance parameters and every prior as it will
  // be used (fit/fit.md).
  const ModelUncertaintySpec& model = fit.model_uncertainty;
  out << "  model uncertainty: nuisance " << (model.automatic ? "auto" : "none");
  for (const std::string& name : model.fixed) out << ", " << name << " fixed";
  out << "; crush model error: common offset sd " << e.crush(model.crush_offset_sd) << ", shape sd "
      << number(model.crush_shape_fraction) << " x the deepest crush; departure impulse error sd "
      << number(model.impulse_fraction) << " x the CRASH3 impulse\n";
  std::vector<Problem> problems;
  const ParameterSet parameters = build_parameters(scenario, fit, &problems);
  for (const Unknown& u : parameters.unknowns) {
    if (!u.prior) continue;
    const auto shown = [&](double si) { return e.bound(si, u.dimension); };
    out << "  prior " << u.name << ": "
        << (u.prior->log_normal ? "log-normal, median " + number(u.prior->mean) + ", sd of ln " +
                                      number(u.prior->sd)
                                : "normal, " + shown(u.prior->mean) + " +- " + shown(u.prior->sd))
        << ", range " << shown(u.lower) << " .. " << shown(u.upper)
        << (u.nuisance ? " (nuisance parameter)" : "") << "\n";
  }
}

}  // namespace smacfit::case_summary
