// The number formats of the CRASH3 messages, shared by core/crash3.cpp and
// core/crash3_damage.cpp. Internal to the estimator: not part of its interface.
#pragma once

#include <string>

#include "core/scenario.h"
#include "core/units.h"

namespace smacfit::crash3_text {

// A number with a fixed count of decimals, never "-0.00" (core/units.h fixed_text).
inline std::string fixed(double value, int decimals) { return fixed_text(value, decimals); }

// An angle given in radians, shown in degrees ("12.5 deg").
inline std::string degrees(double radians, int decimals = 1) {
  return fixed(radians * kRadToDeg, decimals) + " deg";
}

// The path of a crush item in the case: "evidence.crush[i]".
inline std::string crush_label(int evidence_index) {
  return "evidence.crush[" + std::to_string(evidence_index) + "]";
}

}  // namespace smacfit::crash3_text
