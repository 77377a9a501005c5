// What the fitter may vary: the `fit` section of a case file, in SI units.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "core/problem.h"
#include "core/units.h"
#include "fit/unknown_kinds.h"

namespace smacfit {

// A prior on an unknown: a residual (value - mean) / sd that enters the same chi-square as the
// evidence (fit/fit.md, "Priors and nuisance parameters"). For a factor (is_factor) the prior
// is log-normal: the residual is ln(value / mean) / sd, sd being that of ln(value).
struct PriorSpec {
  std::optional<double> mean;  // SI; default: the case's own value (1 for a factor)
  double sd = 0;               // SI (log units for a factor), > 0
};

struct UnknownSpec {
  std::string name;  // as written, e.g. "V1.speed"
  UnknownKind kind = UnknownKind::Speed;
  int vehicle = -1;              // vehicle index for per-vehicle unknowns, else -1
  std::optional<double> min;     // SI, absolute
  std::optional<double> max;     // SI, absolute
  std::optional<double> within;  // SI, +- around the start value
  std::optional<PriorSpec> prior;
};

// An input that is not fitted but uncertain: Monte Carlo draws it uniformly from [min, max].
struct UncertainInput {
  std::string name;  // surface.friction | inter_vehicle_friction | <vehicle>.stiffness
  // One of those three kinds; applied as the fit applies an unknown of it (apply_unknown).
  UnknownKind kind = UnknownKind::SurfaceFriction;
  int vehicle = -1;  // for <vehicle>.stiffness: a factor on all of its Kv, A and B
  double min = 0;
  double max = 0;
};

// How the fit accounts for the uncertainty of the model's own inputs (fit/fit.md).
struct ModelUncertaintySpec {
  // auto: the default nuisance parameters (stiffness of every vehicle with crush evidence,
  // restitution, inter-vehicle friction, and surface friction where there is trajectory
  // evidence) are fitted with their default priors unless `fixed` names them or `unknowns`
  // lists them with a prior of its own; none: only what `unknowns` lists.
  bool automatic = true;
  std::vector<std::string> fixed;  // nuisance parameters held at their nominal values
  // Crush model error beyond the stiffness (fit/fit.md, "Crush evidence"): an error common to
  // all stations of a profile (sd, m) and an independent shape error per station, as a
  // fraction of the profile's deepest measured crush.
  double crush_offset_sd = 0.05;
  double crush_shape_fraction = 0.15;
  // Collision-model error of the departure evidence (fit/fit.md, "Departure evidence"): the sd
  // of the error in the impulse the two vehicles exchange, as a fraction of its CRASH3 estimate.
  double impulse_fraction = 0.15;
};

// fit.posterior (project extension, fit/fit.md "Posterior sampling"): the posterior sampled
// after the fit.
struct PosteriorSpec {
  std::optional<int> samples;  // kept samples; unset: not sampled (unless --posterior asks)
  // `samples: auto`: run until converged, at most limits::kMaxPosteriorSamples kept samples.
  bool until_converged = false;
  std::optional<int> walkers;         // unset: the default
  std::optional<std::uint64_t> seed;  // default: fit.random_seed
};

// The largest seed (fit.random_seed, fit.posterior.seed): 2^63 - 1, the largest whole number a
// case's reader takes.
inline constexpr std::uint64_t kMaxRandomSeed = 9223372036854775807u;

// A seed written as text, the one rule of fit.random_seed, fit.posterior.seed, a manifest's
// `seed=` and `--seed`: a whole number in decimal digits (no "+", no "0x"), 0 to kMaxRandomSeed;
// nullopt for any other text ("-1", "18446744073709551616", "0x10", "1e3", "").
std::optional<std::uint64_t> seed_from_text(std::string_view text);

struct FitSpec {
  // Empty means the default: the start speed of every vehicle, 0 .. 60 m/s.
  std::vector<UnknownSpec> unknowns;
  ModelUncertaintySpec model_uncertainty;
  std::string optimizer = "auto";
  int starts = 16;
  std::uint64_t random_seed = 1;
  std::vector<UncertainInput> uncertain;  // fit.uncertain (project extension)
  // Guards on the run (FitOptions, fit/fit.md "Limits of a run"); unset is none.
  std::optional<double> max_wall_seconds;  // s
  std::optional<long> max_evaluations;
  PosteriorSpec posterior;

  // The fit block's own rules, at the case format's paths ("fit.starts",
  // "fit.unknowns[1].prior.sd", "fit.uncertain[0].max"): starts, the guards of a run and the
  // posterior's samples and walkers within their limits (core/limits.h); each unknown's min <=
  // max, a within > 0, a prior's sd > 0 (and a factor's mean > 0; a speed's prior with a mean);
  // each uncertain input over 0 <= min < max; the model uncertainty's sds >= 0. Every value is
  // finite. (The unknowns' names, vehicles and what they need of the case are the reader's; the
  // ranges build_parameters makes of them are its own.)
  std::vector<Problem> validate() const;
};

}  // namespace smacfit
