// The checks the rules of the model's inputs are written with (core/rules.cpp,
// core/rules_vehicle.cpp, core/rules_evidence.cpp, and core/stiffness.cpp's barrier test, held to
// a case's rules): `Rules`, which gathers the problems of one struct at their paths, and the
// small helpers that build a problem's text and path. Internal to core/ (namespace
// smacfit::rule_checks): nothing outside those files includes it.
//
// The conditions are written as !(value > 0) and the like, so that a NaN fails them.
#pragma once

#include <cmath>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "core/limits.h"
#include "core/scenario.h"
#include "core/units.h"

namespace smacfit::rule_checks {

inline constexpr Dimension kLength = Dimension::Length;

// An SI value as the user reads it, with its unit ("2.7 m", "25 deg"); nan and inf bare.
inline std::string value_text(double value_si, Dimension dimension) {
  if (!std::isfinite(value_si)) return number_text(value_si);
  std::string text = number_text(si_to_display(dimension, value_si));
  const std::string_view unit = display_unit(dimension);
  if (!unit.empty()) {
    text += ' ';
    text += unit;
  }
  return text;
}

// `path` under `prefix`: "geometry" + "wheelbase" is "geometry.wheelbase", "changes" + "[2]"
// is "changes[2]", and a problem of the part itself (no path) is at the prefix.
inline std::string joined_path(std::string_view prefix, const std::string& path) {
  if (path.empty()) return std::string(prefix);
  if (prefix.empty()) return path;
  std::string joined(prefix);
  if (path.front() != '[') joined += '.';
  return joined + path;
}

inline std::string indexed(std::string_view list, std::size_t index) {
  return std::string(list) + "[" + std::to_string(index) + "]";
}

// The problems of one struct. Nothing is built (no string, no allocation) while the rules hold:
// simulate() runs them before every run, thousands of times in a fit.
class Rules {
 public:
  explicit Rules(RuleSet set = RuleSet::Run) : set_(set) {}

  // The rules of a case (RuleSet::Case): the limits of what a case may state, besides a run's.
  bool of_a_case() const { return set_ == RuleSet::Case; }

  void add(std::string field, std::string message) {
    problems_.push_back({std::move(field), std::move(message)});
  }

  // Unless `holds`: "<requirement>, got <value>".
  void require(bool holds, std::string_view field, std::string_view requirement, double value,
               Dimension dimension) {
    if (!holds) {
      add(std::string(field), std::string(requirement) + ", got " + value_text(value, dimension));
    }
  }

  void positive(std::string_view field, double value, Dimension dimension) {
    if (!(value > 0)) {
      require(false, field, "must be > " + value_text(0, dimension), value, dimension);
    }
  }

  void non_negative(std::string_view field, double value, Dimension dimension) {
    if (!(value >= 0)) {
      require(false, field, "must be >= " + value_text(0, dimension), value, dimension);
    }
  }

  void finite_positive(std::string_view field, double value, Dimension dimension) {
    if (!(value > 0 && std::isfinite(value))) {
      require(false, field, "must be finite and > " + value_text(0, dimension), value, dimension);
    }
  }

  void finite_non_negative(std::string_view field, double value, Dimension dimension) {
    if (!(value >= 0 && std::isfinite(value))) {
      require(false, field, "must be finite and >= " + value_text(0, dimension), value, dimension);
    }
  }

  void finite(std::string_view field, double value, Dimension dimension) {
    if (!std::isfinite(value)) require(false, field, "must be finite", value, dimension);
  }

  // A finite value, and unless `holds` of it: "<requirement>, got <value>".
  void finite_and(bool holds, std::string_view field, std::string_view requirement, double value,
                  Dimension dimension) {
    if (!std::isfinite(value)) {
      require(false, field, "must be finite", value, dimension);
    } else {
      require(holds, field, requirement, value, dimension);
    }
  }

  // Finite and > 0 ("must be > 0 m", or "must be finite" for a value that is no finite number).
  void positive_finite(std::string_view field, double value, Dimension dimension) {
    if (!(value > 0 && std::isfinite(value))) {
      finite_and(value > 0, field, "must be > " + value_text(0, dimension), value, dimension);
    }
  }

  // Finite and >= 0, told as positive_finite is.
  void non_negative_finite(std::string_view field, double value, Dimension dimension) {
    if (!(value >= 0 && std::isfinite(value))) {
      finite_and(value >= 0, field, "must be >= " + value_text(0, dimension), value, dimension);
    }
  }

  // A case's value finite and >= 0; a run's finite (a measurement with its noise may be below 0).
  void case_non_negative(std::string_view field, double value, Dimension dimension) {
    if (of_a_case()) {
      non_negative_finite(field, value, dimension);
    } else {
      finite(field, value, dimension);
    }
  }

  // > 0, and a case's within [low, high] (core/limits.h): a value outside is not any real
  // vehicle's, and would take the arithmetic out of the finite range.
  void positive_within(std::string_view field, double value, double low, double high,
                       Dimension dimension) {
    if (!(value > 0)) {
      positive(field, value, dimension);
    } else if (of_a_case() && !(value >= low && value <= high)) {
      require(
          false, field,
          "must be between " + value_text(low, dimension) + " and " + value_text(high, dimension),
          value, dimension);
    }
  }

  // A sigma of the evidence: a run's finite and > 0; a case's finite and at least
  // limits::kMinSigma (a smaller one overflows the fit's squared residuals).
  void sigma(std::string_view field, double value, Dimension dimension) {
    if (!of_a_case()) {
      positive_finite(field, value, dimension);
    } else if (!(value >= limits::kMinSigma && std::isfinite(value))) {
      finite_and(value >= limits::kMinSigma, field, minimum_sigma_requirement(dimension), value,
                 dimension);
    }
  }

  void body_length(std::string_view field, double value) {
    positive_within(field, value, limits::kMinBodyLength, limits::kMaxBodyLength,
                    Dimension::Length);
  }

  // The problems of a part, at their paths under `prefix`.
  void part(std::string_view prefix, std::vector<Problem> inner) {
    for (Problem& problem : inner) {
      problem.field = joined_path(prefix, problem.field);
      problems_.push_back(std::move(problem));
    }
  }

  // The same for the part at `list[index]`, its path built only when it has problems.
  void part_at(std::string_view list, std::size_t index, std::vector<Problem> inner) {
    if (!inner.empty()) part(indexed(list, index), std::move(inner));
  }

  std::vector<Problem> take() { return std::move(problems_); }

 private:
  RuleSet set_;
  std::vector<Problem> problems_;
};

// CRASH3 B or SMAC Kv at `field`: finite and > 0; a case's also within the limits of a stiffness.
inline void stiffness_value(Rules& rules, std::string_view field, double value) {
  constexpr Dimension kPerArea = Dimension::ForcePerArea;
  if (rules.of_a_case()) {
    rules.positive_within(field, value, limits::kMinStiffness, quantity_limit(kPerArea), kPerArea);
  } else if (!(value > 0 && std::isfinite(value))) {
    rules.finite_positive(field, value, kPerArea);
  }
}

// CRASH3 A, B of a side or a zone: A finite and >= 0, B as stiffness_value; at "A", "B".
inline std::vector<Problem> crash3_values(RuleSet set, const Crash3Stiffness& stiffness) {
  Rules rules(set);
  if (!(stiffness.A >= 0 && std::isfinite(stiffness.A))) {
    rules.finite_and(stiffness.A >= 0, "A",
                     "must be >= " + value_text(0, Dimension::ForcePerLength), stiffness.A,
                     Dimension::ForcePerLength);
  }
  stiffness_value(rules, "B", stiffness.B);
  return rules.take();
}

}  // namespace smacfit::rule_checks
