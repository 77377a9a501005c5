// A readable summary of a case as the reader understood it, for `smacfit check`.
#pragma once

#include <string>

#include "core/simulate.h"
#include "tools/case/case_reader.h"

namespace smacfit {

// Multi-line text, one quantity per item with its unit: SI, angles in deg, angular rates in
// deg/s. Derived values (CG to rear bumper, CG to rear axle b) are shown as well, and tire
// properties left to the model's defaults say "default".
std::string describe_case(const CaseFile& case_file);

// The SMAC-87 options a run used and what they did (free steering, weight transfer, trailers,
// impulsive constraints with their form and magnitudes, which every presentation of results
// must state); empty when the case uses none.
std::string describe_extension_results(const Scenario& scenario, const SimulationResult& result);

}  // namespace smacfit
