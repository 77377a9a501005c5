// The engine's warnings (core/warning.h) and the CRASH3 consistency checks (core/crash3.h) as
// the text the user reads: the `--json` result's "warnings" (cases/case-format.md), the printed
// notes of `simulate`, the fit report, and `crash`'s consistency checks.
#pragma once

#include <string>
#include <vector>

#include "core/crash3.h"
#include "core/scenario.h"
#include "core/units.h"
#include "core/warning.h"

namespace smacfit {

// The text of a warning, its bodies named by their ids in `scenario` (the scenario that was
// run), its numbers as number_text gives them and its angles in degrees. In SI (the JSON's
// "warnings"), or in US units for the text reports of a case shown in them: the stiffness in
// lbf/in^2 and the crush in inches, each with its SI value beside.
std::string warning_text(const Warning& warning, const Scenario& scenario,
                         UnitSystem units = UnitSystem::Si);

// The texts of the kept warnings, in the order they were raised.
std::vector<std::string> warning_texts(const Warnings& warnings, const Scenario& scenario,
                                       UnitSystem units = UnitSystem::Si);

// The text of a CRASH3 consistency check, its vehicle named by its id in `scenario` (the scenario
// analysed, Crash3CaseAnalysis::scenario), its angles in degrees. In SI (`crash --json`'s
// `checks[].message` and `warnings`): delta-V in m/s, energies in kJ, forces in kN; in US units
// for the text reports of a case shown in them: mph, ft-lb and lbf, each with its SI value
// beside ("10.07 mph [4.50 m/s]"). The deviations and limits are fractions (%) or angles in both.
std::string consistency_check_text(const ConsistencyCheck& check, const Scenario& scenario,
                                   UnitSystem units = UnitSystem::Si);

// The texts of the failed checks (Crash3Result::warnings), in the order they were made.
std::vector<std::string> consistency_warning_texts(const Crash3Result& result,
                                                   const Scenario& scenario,
                                                   UnitSystem units = UnitSystem::Si);

}  // namespace smacfit
