// The text `smacfit simulate` prints: per vehicle whether it stopped, when, where, its heading
// and path length, with the run's warnings.
#pragma once

#include <string>

#include "core/simulate.h"
#include "tools/case/case_reader.h"

namespace smacfit {

// Lengths, speeds and crush in `units` (SI: m, m/s, m; US: ft, mph, in); angles in degrees.
std::string simulation_summary(const CaseFile& case_file, const SimulationResult& result,
                               UnitSystem units = UnitSystem::Si);

}  // namespace smacfit
