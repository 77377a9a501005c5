// A vehicle's crushable structure as the engine builds it: the periphery of radial vectors
// with each side's Kv, matched to CRASH3 A, B where only those are given (core/collision.md).
#pragma once

#include <array>

#include "core/collision.h"
#include "core/scenario.h"
#include "core/warning.h"

namespace smacfit {

// Crush depth at which Kv is matched to CRASH3 A, B when the case has no crush measurement of
// that side (ours; core/collision.md), m.
inline constexpr double kDefaultMatchingDepth = 0.25;

// Crush depth (m) at which each side's Kv of `vehicle` (its index in the scenario) is matched to
// CRASH3 A, B: the mean measured crush of that side in the scenario's evidence, else
// kDefaultMatchingDepth.
std::array<double, 4> matching_depths(const Scenario& scenario, int vehicle);

// Sets every vehicle's unset Structure::matching_depth from matching_depths(): done once, when
// the case is read, so that the stiffness is a fixed input of the model. A fit's Monte Carlo
// perturbs the evidence, not the stiffness it was matched with.
void resolve_matching_depths(Scenario* scenario);

// The periphery of body `body`, with a warning per side whose stiffness was not given as Kv: how
// it was obtained (WarningKind::StiffnessFromCrash3, StiffnessFromMean).
Periphery prepare_periphery(const Vehicle& vehicle, int body, double vector_spacing,
                            Warnings* warnings);

}  // namespace smacfit
