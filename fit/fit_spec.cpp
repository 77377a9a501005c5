// The rules of a fit block (FitSpec::validate): the ranges the case format gives its settings,
// unknowns, uncertain inputs and model uncertainty, each problem at the case format's path.
#include "fit/fit_spec.h"

#include <charconv>
#include <cmath>
#include <cstdint>
#include <string>
#include <string_view>
#include <system_error>
#include <utility>

#include "core/limits.h"

namespace smacfit {

namespace {

// An SI value as the user reads it, with its unit ("20 m/s", "25 deg"); nan and inf bare.
std::string value_text(double value_si, Dimension dimension) {
  if (!std::isfinite(value_si)) return number_text(value_si);
  std::string text = number_text(si_to_display(dimension, value_si));
  const std::string_view unit = display_unit(dimension);
  if (!unit.empty()) text += " " + std::string(unit);
  return text;
}

// The problems of a fit block (its rules run once, when a case is read).
class Checks {
 public:
  // Unless `holds` of a finite value: "<requirement>, got <value>"; "must be finite" of one that
  // is no finite number.
  void require(bool holds, std::string field, const std::string& requirement, double value,
               Dimension dimension) {
    if (!std::isfinite(value)) {
      add(std::move(field), "must be finite, got " + value_text(value, dimension));
    } else if (!holds) {
      add(std::move(field), requirement + ", got " + value_text(value, dimension));
    }
  }

  void positive(const std::string& field, double value, Dimension dimension) {
    if (!(value > 0 && std::isfinite(value))) {
      require(value > 0, field, "must be > " + value_text(0, dimension), value, dimension);
    }
  }

  void non_negative(const std::string& field, double value, Dimension dimension) {
    if (!(value >= 0 && std::isfinite(value))) {
      require(value >= 0, field, "must be >= " + value_text(0, dimension), value, dimension);
    }
  }

  // A whole number within [low, high].
  void count_within(const std::string& field, std::int64_t value, std::int64_t low,
                    std::int64_t high) {
    if (value < low || value > high) {
      add(field, "must be between " + std::to_string(low) + " and " + std::to_string(high) +
                     ", got " + std::to_string(value));
    }
  }

  void add(std::string field, std::string message) {
    problems_.push_back({std::move(field), std::move(message)});
  }

  std::vector<Problem> take() { return std::move(problems_); }

 private:
  std::vector<Problem> problems_;
};

std::string indexed(std::string_view list, std::size_t index) {
  return std::string(list) + "[" + std::to_string(index) + "]";
}

// An unknown's bounds and prior, at `path` ("fit.unknowns[1]"). A prior on a speed needs its
// mean (judged once its sd is valid: else the sd's problem is the prior's).
void check_unknown(Checks& checks, const std::string& path, const UnknownSpec& unknown) {
  const Dimension dimension = unknown_dimension(unknown.kind);
  if (unknown.min && unknown.max && std::isfinite(*unknown.max) &&
      !(*unknown.min <= *unknown.max)) {
    checks.require(false, path + ".min",
                   "must be <= max (" + value_text(*unknown.max, dimension) + ")", *unknown.min,
                   dimension);
  }
  if (unknown.within) checks.positive(path + ".within", *unknown.within, dimension);
  if (!unknown.prior) return;
  const PriorSpec& prior = *unknown.prior;
  if (prior.mean && is_factor(unknown.kind)) {
    checks.positive(path + ".prior.mean", *prior.mean, dimension);
  }
  // At least a millionth of the SI unit, as the evidence's sigmas (core/limits.h): (value -
  // mean) / sd and its square must stay finite.
  if (!(prior.sd >= limits::kMinSigma && std::isfinite(prior.sd))) {
    checks.require(prior.sd >= limits::kMinSigma, path + ".prior.sd",
                   minimum_sigma_requirement(dimension), prior.sd, dimension);
  }
  if (unknown.kind == UnknownKind::Speed && !prior.mean && prior.sd >= limits::kMinSigma) {
    checks.add(path + ".prior",
               "a prior on a speed needs its mean: the start speed is the search's first guess, "
               "not a measurement (a measured speed is evidence.speed)");
  }
}

// An uncertain input, drawn uniformly from [min, max]: 0 <= min < max (at max, against min).
void check_uncertain(Checks& checks, const std::string& path, const UncertainInput& input) {
  constexpr Dimension kFactor = Dimension::Dimensionless;
  checks.require(true, path + ".min", "", input.min, kFactor);  // finite
  checks.require(true, path + ".max", "", input.max, kFactor);
  if (std::isfinite(input.min) && std::isfinite(input.max)) {
    if (!(input.max > input.min)) {
      checks.require(false, path + ".max", "must be > min (" + number_text(input.min) + ")",
                     input.max, kFactor);
    }
    checks.non_negative(path + ".min", input.min, kFactor);
  }
}

// The run's settings: starts, its guards and the posterior's samples and walkers.
void check_settings(Checks& checks, const FitSpec& spec) {
  if (spec.starts < 1) {
    checks.add("fit.starts", "must be >= 1, got " + std::to_string(spec.starts));
  } else if (spec.starts > limits::kMaxStarts) {
    checks.add("fit.starts", "must be at most " + std::to_string(limits::kMaxStarts) +
                                 " (each start is a local search), got " +
                                 std::to_string(spec.starts));
  }
  if (spec.max_wall_seconds) {
    const double wall = *spec.max_wall_seconds;
    if (!(wall > 0)) {
      checks.require(false, "fit.max_wall_seconds", "must be > 0 s", wall, Dimension::Time);
    } else if (!(wall >= limits::kMinFitWallSeconds && wall <= limits::kMaxFitWallSeconds)) {
      checks.add("fit.max_wall_seconds",
                 "must be between " + value_text(limits::kMinFitWallSeconds, Dimension::Time) +
                     " and " + value_text(limits::kMaxFitWallSeconds, Dimension::Time) + ", got " +
                     value_text(wall, Dimension::Time));
    }
  }
  if (spec.max_evaluations) {
    checks.count_within("fit.max_evaluations", *spec.max_evaluations, 1,
                        limits::kMaxFitEvaluations);
  }
  if (spec.posterior.samples) {
    checks.count_within("fit.posterior.samples", *spec.posterior.samples, 1,
                        limits::kMaxPosteriorSamples);
  }
  if (spec.posterior.walkers) {
    checks.count_within("fit.posterior.walkers", *spec.posterior.walkers,
                        limits::kMinPosteriorWalkers, limits::kMaxPosteriorWalkers);
  }
}

}  // namespace

std::optional<std::uint64_t> seed_from_text(std::string_view text) {
  // A whole number as the case's reader takes one (an int64 in decimal, all of the text), >= 0.
  std::int64_t value = 0;
  const char* end = text.data() + text.size();
  const auto [next, code] = std::from_chars(text.data(), end, value);
  if (text.empty() || code != std::errc() || next != end || value < 0) return std::nullopt;
  return static_cast<std::uint64_t>(value);
}

std::vector<Problem> FitSpec::validate() const {
  Checks checks;
  for (std::size_t i = 0; i < unknowns.size(); ++i) {
    check_unknown(checks, indexed("fit.unknowns", i), unknowns[i]);
  }
  for (std::size_t i = 0; i < uncertain.size(); ++i) {
    check_uncertain(checks, indexed("fit.uncertain", i), uncertain[i]);
  }
  check_settings(checks, *this);
  const ModelUncertaintySpec& model = model_uncertainty;
  checks.non_negative("fit.model_uncertainty.crush_offset", model.crush_offset_sd,
                      Dimension::Length);
  checks.non_negative("fit.model_uncertainty.crush_shape", model.crush_shape_fraction,
                      Dimension::Dimensionless);
  checks.non_negative("fit.model_uncertainty.impulse", model.impulse_fraction,
                      Dimension::Dimensionless);
  return checks.take();
}

}  // namespace smacfit
