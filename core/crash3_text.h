// The number formats of the CRASH3 messages, shared by core/crash3.cpp and
// core/crash3_damage.cpp. Internal to the estimator: not part of its interface.
#pragma once

#include <iomanip>
#include <sstream>
#include <string>

#include "core/scenario.h"

namespace smacfit::crash3_text {

// A number with a fixed count of decimals.
inline std::string fixed(double value, int decimals) {
  std::ostringstream out;
  out << std::fixed << std::setprecision(decimals) << value;
  return out.str();
}

// An angle given in radians, shown in degrees ("12.5 deg").
inline std::string degrees(double radians, int decimals = 1) {
  return fixed(radians * kRadToDeg, decimals) + " deg";
}

// The path of a crush item in the case: "evidence.crush[i]".
inline std::string crush_label(int evidence_index) {
  return "evidence.crush[" + std::to_string(evidence_index) + "]";
}

}  // namespace smacfit::crash3_text
