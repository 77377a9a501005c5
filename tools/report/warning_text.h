// The engine's warnings (core/warning.h) as the text the user reads: the `--json` result's
// "warnings" (cases/case-format.md), the printed notes of `simulate` and the fit report.
#pragma once

#include <string>
#include <vector>

#include "core/scenario.h"
#include "core/warning.h"

namespace smacfit {

// The text of a warning, its bodies named by their ids in `scenario` (the scenario that was
// run), its numbers as number_text gives them and its angles in degrees.
std::string warning_text(const Warning& warning, const Scenario& scenario);

// The texts of the kept warnings, in the order they were raised.
std::vector<std::string> warning_texts(const Warnings& warnings, const Scenario& scenario);

}  // namespace smacfit
