// The text `smacfit simulate` prints: per vehicle whether it stopped, when, where, its heading
// and path length, with the run's warnings.
#pragma once

#include <string>

#include "core/simulate.h"
#include "tools/case/case_reader.h"

namespace smacfit {

std::string simulation_summary(const CaseFile& case_file, const SimulationResult& result);

}  // namespace smacfit
