// A vehicle's crushable structure as the engine builds it: the periphery of radial vectors
// with each side's Kv, matched to CRASH3 A, B where only those are given (core/collision.md).
#pragma once

#include <array>
#include <string>
#include <vector>

#include "core/collision.h"
#include "core/scenario.h"

namespace smacfit {

// Crush depth (m) at which each side's Kv of `vehicle` (its index in the scenario) is matched to
// CRASH3 A, B.
std::array<double, 4> matching_depths(const Scenario& scenario, int vehicle);

// The periphery of a vehicle, with a note per side on how its stiffness was obtained.
// `evidence_index` is the vehicle's index in the scenario for its crush evidence, -1 for none.
Periphery prepare_periphery(const Scenario& scenario, const Vehicle& vehicle, int evidence_index,
                            std::vector<std::string>* notes);

}  // namespace smacfit
