// The presentation of a case's CRASH3 analysis (core/crash3_case.h): the `--json` object of
// `smacfit crash` (SI, angles in degrees) and its EDCRASH-style text report, SI with
// inch-pound units in brackets.
#pragma once

#include <nlohmann/json.hpp>
#include <string>

#include "core/crash3_case.h"
#include "tools/case/case_reader.h"

namespace smacfit {

// The `--json` object of `smacfit crash` (SI, angles in degrees).
nlohmann::json crash_result_json(const CaseFile& case_file, const Crash3CaseAnalysis& analysis);

// The EDCRASH-style text report.
// `units`: the system that leads (US: US units first, SI in brackets; SI the other way round).
std::string crash_report(const CaseFile& case_file, const Crash3CaseAnalysis& analysis,
                         UnitSystem units = UnitSystem::Si);

}  // namespace smacfit
