// The CRASH3 closed-form estimate of a case as a start point for the fit: the speed unknowns
// set to CRASH3's impact speeds where it gives them (fit/fit.md, "Start points").
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "core/crash3.h"
#include "fit/fitter.h"
#include "fit/parameters.h"

namespace smacfit {

struct Crash3Seed {
  Crash3Result result;                        // the full estimate (for the report)
  std::optional<std::vector<double>> values;  // SI, clipped to the bounds; nullopt: no speed
  // Why an estimate that gives speeds is not a start (a negative impact speed: the momentum
  // solution failed; a speed past any road vehicle's), empty when it is one or gives none.
  std::string refused;
};

// CRASH3 from the case's crush evidence, with the separation velocities of evidence.departure
// (where it gives direction and speed for every vehicle); the case's start values with every
// speed unknown replaced by CRASH3's impact speed of its vehicle, when CRASH3 gives one. A
// negative or non-finite impact speed is no start (fit/fit.md, "Start points"), nor an estimate
// with an impact speed or delta-V past the case format's speed limit (crash3_figures_beyond_limit):
// it is said in `refused`, and the fit starts from its other points.
Crash3Seed crash3_seed(const Scenario& scenario, const ParameterSet& parameters);

// Adds the estimate to the fit's start points as "CRASH3 estimate" when it gives a speed;
// returns whether it did.
bool add_crash3_seed(const Crash3Seed& seed, FitOptions* options);

}  // namespace smacfit
