// The fit block of a case (cases/case-format.md; project extensions in fit/fit.md): the
// unknowns and their priors, the optimizer and its starts, uncertain inputs, the model
// uncertainty, the guards of a run and the posterior sampling.
#include <algorithm>
#include <limits>
#include <string>

#include "core/limits.h"
#include "fit/fitter.h"
#include "tools/case/case_parser.h"

namespace smacfit::case_reading {

// fit.uncertain (project extension): inputs Monte Carlo draws uniformly from [min, max] (its
// range: FitSpec::validate, fit/fit_spec.cpp). Each input is kept, read or not, so that the
// inputs keep the file's indices; one whose name is not read has no vehicle.
void CaseParser::read_uncertain(const Field& item) {
  UncertainInput& input = fit_.uncertain.emplace_back();
  if (!expect_map(item, "an uncertain input {name, min, max}")) return;
  MapFields map(reporter_, item);
  const auto name_field = map.required("name");
  if (name_field) {
    if (const auto name = read_text(*name_field)) {
      input.name = *name;
      const std::size_t dot = name->rfind('.');
      if (*name == "surface.friction") {
        input.kind = UnknownKind::SurfaceFriction;
      } else if (*name == "inter_vehicle_friction") {
        input.kind = UnknownKind::InterVehicleFriction;
      } else if (dot != std::string::npos && name->substr(dot + 1) == "stiffness") {
        input.kind = UnknownKind::StiffnessScale;
        input.vehicle = scenario_.vehicle_index(name->substr(0, dot));
        if (input.vehicle < 0 && vehicles_listed_) {
          error(*name_field, "no vehicle '" + name->substr(0, dot) + "' in the case");
        }
      } else {
        error(*name_field, "unknown uncertain input '" + *name +
                               "'; expected surface.friction, inter_vehicle_friction or "
                               "<vehicle>.stiffness (a factor on its Kv, A and B)");
      }
    }
  }
  read_required_value(map, "min", Dimension::Dimensionless, &input.min);
  read_required_value(map, "max", Dimension::Dimensionless, &input.max);
  map.finish();
}

void CaseParser::read_fit(const Field& field) {
  if (!expect_map(field,
                  "a map {unknowns, optimizer, starts, random_seed, uncertain, "
                  "model_uncertainty, max_wall_seconds, max_evaluations, posterior}"))
    return;
  MapFields map(reporter_, field);
  if (const auto unknowns = map.optional("unknowns")) {
    if (expect_sequence(*unknowns, "a list of unknowns [{name, min, max, within}, ...]") &&
        within_count(*unknowns, limits::kMaxListEntries, "unknowns")) {
      // Each unknown kept, read or not, so that the unknowns keep the file's indices.
      std::map<std::string, std::string> seen;  // name -> path of its first entry
      for (std::size_t i = 0; i < unknowns->node.size(); ++i) {
        const Field item = element(*unknowns, i);
        UnknownSpec& unknown = fit_.unknowns.emplace_back();
        if (!expect_map(item, "an unknown {name, min, max, within, prior}")) continue;
        read_unknown(item, seen, unknown);
      }
    }
  }
  if (const auto optimizer = map.optional("optimizer")) {
    if (const auto name = read_text(*optimizer)) {
      const std::vector<std::string> known = known_optimizers();
      if (std::find(known.begin(), known.end(), *name) == known.end()) {
        std::string list;
        for (const std::string& k : known) list += (list.empty() ? "" : ", ") + k;
        error(*optimizer, "unknown optimizer '" + *name + "'; expected one of " + list);
      } else {
        fit_.optimizer = *name;
      }
    }
  }
  // The ranges of the settings: FitSpec::validate (fit/fit_spec.cpp).
  if (const auto starts = map.optional("starts")) {
    if (const auto count = read_integer(*starts)) fit_.starts = saturated_int(*count);
  }
  if (const auto uncertain = map.optional("uncertain")) {
    if (expect_sequence(*uncertain, "a list of uncertain inputs [{name, min, max}, ...]") &&
        within_count(*uncertain, limits::kMaxListEntries, "uncertain inputs")) {
      for (std::size_t i = 0; i < uncertain->node.size(); ++i)
        read_uncertain(element(*uncertain, i));
    }
  }
  if (const auto seed = map.optional("random_seed")) {
    if (const auto value = read_seed(*seed)) fit_.random_seed = *value;
  }
  if (const auto model = map.optional("model_uncertainty")) read_model_uncertainty(*model);
  read_run_guards(map);
  if (const auto posterior = map.optional("posterior")) read_posterior(*posterior);
  map.finish();
}

// fit.posterior (project extension, fit/fit.md "Posterior sampling"): {samples, walkers, seed};
// `samples: auto` runs until the chain has converged.
void CaseParser::read_posterior(const Field& field) {
  if (!expect_map(field, "a map {samples, walkers, seed}")) return;
  MapFields map(reporter_, field);
  // The ranges: FitSpec::validate (fit/fit_spec.cpp).
  if (const auto samples = map.required("samples")) {
    if (samples->node.Scalar() == "auto") {
      fit_.posterior.samples = limits::kMaxPosteriorSamples;
      fit_.posterior.until_converged = true;
    } else if (const auto count = read_integer(*samples)) {
      fit_.posterior.samples = saturated_int(*count);
    }
  }
  if (const auto walkers = map.optional("walkers")) {
    if (const auto count = read_integer(*walkers)) fit_.posterior.walkers = saturated_int(*count);
  }
  if (const auto seed = map.optional("seed")) {
    if (const auto value = read_seed(*seed)) fit_.posterior.seed = *value;
  }
  map.finish();
}

// fit.max_wall_seconds and fit.max_evaluations (project extension): guards on the run, not
// settings of its result (fit/fit.md, "Limits of a run").
// Their ranges: FitSpec::validate (fit/fit_spec.cpp).
void CaseParser::read_run_guards(MapFields& map) {
  if (map.has("max_wall_seconds")) {
    double wall = 0;
    read_value(map, "max_wall_seconds", Dimension::Time, &wall);
    fit_.max_wall_seconds = wall;
  }
  if (const auto evaluations = map.optional("max_evaluations")) {
    if (const auto count = read_integer(*evaluations)) fit_.max_evaluations = *count;
  }
}

// fit.model_uncertainty (project extension, fit/fit.md): the default nuisance parameters
// and the crush model error.
void CaseParser::read_model_uncertainty(const Field& field) {
  if (!expect_map(field, "a map {nuisance, fixed, crush_offset, crush_shape, impulse}")) return;
  MapFields map(reporter_, field);
  ModelUncertaintySpec& spec = fit_.model_uncertainty;
  if (const auto nuisance = map.optional("nuisance")) {
    if (const auto text = read_text(*nuisance)) {
      if (*text == "auto" || *text == "none") {
        spec.automatic = *text == "auto";
      } else {
        error(*nuisance, "expected auto or none, got '" + *text + "'");
      }
    }
  }
  if (const auto fixed = map.optional("fixed")) {
    if (expect_sequence(*fixed, "a list of nuisance parameter names") &&
        within_count(*fixed, limits::kMaxListEntries, "names")) {
      for (std::size_t i = 0; i < fixed->node.size(); ++i) {
        const Field item = element(*fixed, i);
        const auto name = read_text(item);
        if (!name) continue;
        std::string vehicle_id;
        const auto kind = parse_unknown_name(*name, &vehicle_id);
        if (!kind || !(is_model_input(*kind) || is_edr_nuisance(*kind))) {
          error(item, "'" + *name +
                          "' is not a nuisance parameter; expected <vehicle>.stiffness, "
                          "restitution, inter_vehicle_friction, surface.friction, "
                          "<vehicle>.edr_time_zero, .edr_scale, .edr_speed_scale or "
                          ".braking_deceleration");
        } else if (!vehicle_id.empty() && vehicles_listed_ &&
                   scenario_.vehicle_index(vehicle_id) < 0) {
          error(item, "no vehicle '" + vehicle_id + "' in vehicles" + defined_vehicles());
        } else {
          spec.fixed.push_back(*name);
        }
      }
    }
  }
  // >= 0: FitSpec::validate (fit/fit_spec.cpp).
  read_value(map, "crush_offset", Dimension::Length, &spec.crush_offset_sd);
  read_value(map, "crush_shape", Dimension::Dimensionless, &spec.crush_shape_fraction);
  read_value(map, "impulse", Dimension::Dimensionless, &spec.impulse_fraction);
  map.finish();
}

// An unknown's prior {mean, sd} (project extension): mean in the unknown's units (default the
// case's own value; for a factor the median, default 1), sd > 0 (for a factor, of ln); their
// ranges: FitSpec::validate (fit/fit_spec.cpp). A mean written but not readable is kUnread,
// not missing.
std::optional<PriorSpec> CaseParser::read_prior(const Field& field, UnknownKind kind) {
  if (!expect_map(field, "a prior {mean, sd}")) return std::nullopt;
  MapFields map(reporter_, field);
  const Dimension dimension = unknown_dimension(kind);
  PriorSpec prior;
  if (map.has("mean")) {
    double mean = 0;
    read_value(map, "mean", dimension, &mean);
    prior.mean = mean;
  }
  read_required_value(map, "sd", dimension, &prior.sd);
  map.finish();
  return prior;
}

// The vehicle an unknown of a vehicle names (-1 when the case has no such vehicle), and what the
// kind needs of it (a trailer, a structure, a recorder).
void CaseParser::read_unknown_vehicle(const Field& name_field, const std::string& vehicle_id,
                                      UnknownKind kind, UnknownSpec& unknown) {
  unknown.vehicle = scenario_.vehicle_index(vehicle_id);
  const bool articulation =
      kind == UnknownKind::Articulation || kind == UnknownKind::ArticulationRate;
  if (unknown.vehicle >= 0 && articulation && !scenario_.vehicles[unknown.vehicle].trailer) {
    error(name_field,
          "'" + unknown.name + "' needs a vehicle with a trailer; " + vehicle_id + " has none");
  }
  if (unknown.vehicle >= 0 && kind == UnknownKind::StiffnessScale &&
      !scenario_.vehicles[unknown.vehicle].structure) {
    error(name_field,
          "'" + unknown.name + "' needs a vehicle with a structure; " + vehicle_id + " has none");
  }
  if (unknown.vehicle >= 0 && is_edr_nuisance(kind) &&
      std::none_of(scenario_.evidence.edr.begin(), scenario_.evidence.edr.end(),
                   [&](const EdrEvidence& edr) { return edr.vehicle == unknown.vehicle; })) {
    error(name_field, "'" + unknown.name + "' needs an evidence.edr item of " + vehicle_id);
  }
  if (unknown.vehicle < 0 && vehicles_listed_) {
    error(name_field, "no vehicle '" + vehicle_id + "' in vehicles" + defined_vehicles());
  }
}

void CaseParser::read_unknown(const Field& field, std::map<std::string, std::string>& seen,
                              UnknownSpec& unknown) {
  MapFields map(reporter_, field);
  std::optional<UnknownKind> kind;
  if (const auto name_field = map.required("name")) {
    if (const auto name = read_text(*name_field)) {
      unknown.name = *name;
      std::string vehicle_id;
      kind = parse_unknown_name(*name, &vehicle_id);
      if (!kind) {
        error(*name_field,
              "unknown fit parameter '" + *name + "'; expected " + unknown_names_text());
      } else if (!vehicle_id.empty()) {
        read_unknown_vehicle(*name_field, vehicle_id, *kind, unknown);
      }
      if (kind) {
        const auto [earlier, inserted] = seen.emplace(*name, field.path);
        if (!inserted) error(*name_field, "already listed as " + earlier->second);
      }
    }
  }
  if (!kind) {
    // Without a kind the units of the bounds are unknown; claim the keys, read nothing.
    map.optional("min");
    map.optional("max");
    map.optional("within");
    map.optional("prior");
    map.finish();
    return;
  }
  // The ranges, of min against max too, and the prior's: FitSpec::validate (fit/fit_spec.cpp).
  unknown.kind = *kind;
  const Dimension dimension = unknown_dimension(*kind);
  for (const auto& [key, target] : {std::pair{"min", &unknown.min}, std::pair{"max", &unknown.max},
                                    std::pair{"within", &unknown.within}}) {
    if (map.has(key)) {
      double value = 0;
      read_value(map, key, dimension, &value);
      *target = value;
    }
  }
  if (const auto prior = map.optional("prior")) unknown.prior = read_prior(*prior, *kind);
  map.finish();
}

}  // namespace smacfit::case_reading
