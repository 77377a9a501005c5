// The system of units a case's text outputs are written in (cases/case-format.md, "Display
// units"): the command line's `--units`, else the case's `units`, else the system the case text
// mostly writes.
#pragma once

#include <optional>
#include <string>

#include "core/units.h"
#include "tools/case/case_reader.h"

namespace smacfit {

// Us when the case text writes more of its lengths in feet than in metres (plain numbers are
// metres and do not count), else Si. The scene diagram draws in feet on the same guess.
UnitSystem written_unit_system(const std::string& case_text);

// `chosen` (from --units) when set, else the case's `units`, else the written system of its
// text (Si for a case without text).
UnitSystem display_unit_system(const CaseFile& case_file,
                               std::optional<UnitSystem> chosen = std::nullopt);

}  // namespace smacfit
