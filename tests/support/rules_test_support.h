// What the tests of the model's rules share (tests/unit/rules_test.cpp, rules_vehicle_test.cpp,
// rules_evidence_test.cpp): NaN and infinity, and the assertions on a list of problems (exactly
// one at a field, none, one at a field among others).
#pragma once

#include <gtest/gtest.h>

#include <limits>
#include <string>
#include <vector>

#include "core/problem.h"

namespace smacfit::testing {

inline constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
inline constexpr double kInf = std::numeric_limits<double>::infinity();

inline std::string listed(const std::vector<Problem>& problems) {
  std::string text;
  for (const Problem& problem : problems) text += "\n  " + problem.to_string();
  return text.empty() ? " (none)" : text;
}

// Exactly one problem, at `field`, its message containing `message_part`.
inline ::testing::AssertionResult only(const std::vector<Problem>& problems,
                                       const std::string& field,
                                       const std::string& message_part = "") {
  if (problems.size() != 1 || problems[0].field != field ||
      problems[0].message.find(message_part) == std::string::npos) {
    return ::testing::AssertionFailure() << "expected one problem at " << field << " (\""
                                         << message_part << "\"), got" << listed(problems);
  }
  return ::testing::AssertionSuccess();
}

inline ::testing::AssertionResult none(const std::vector<Problem>& problems) {
  if (problems.empty()) return ::testing::AssertionSuccess();
  return ::testing::AssertionFailure() << "expected no problem, got" << listed(problems);
}

// A problem at `field` among others.
inline ::testing::AssertionResult has(const std::vector<Problem>& problems,
                                      const std::string& field) {
  for (const Problem& problem : problems) {
    if (problem.field == field) return ::testing::AssertionSuccess();
  }
  return ::testing::AssertionFailure() << "no problem at " << field << "; got" << listed(problems);
}

}  // namespace smacfit::testing
