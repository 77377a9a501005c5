// One violated rule of a model input, the single error shape of the input checks (core/rules.cpp,
// FitOptions::validate): the field it concerns and what is wrong with it. Each struct of
// core/scenario.h validates itself with paths relative to itself ("wheelbase"); the struct that
// holds it prefixes them ("vehicles[1].geometry.wheelbase"), so that a Scenario's problems name
// the field as the case format spells its path. The case reader maps that path to the file's
// line and column (tools/case/case_rules.h); the engine refuses a scenario that has any.
#pragma once

#include <string>
#include <vector>

namespace smacfit {

struct Problem {
  std::string field;    // "vehicles[1].geometry.wheelbase", "simulation.dt.collision", "start"
  std::string message;  // "must be > 0 m, got -1 m"

  // "field: message", or the message alone when no field is named.
  std::string to_string() const { return field.empty() ? message : field + ": " + message; }
  bool operator==(const Problem&) const = default;
};

// The problems one after another, "field: message; field: message" (SimulationResult::message).
inline std::string join_problems(const std::vector<Problem>& problems) {
  std::string text;
  for (const Problem& problem : problems) {
    if (!text.empty()) text += "; ";
    text += problem.to_string();
  }
  return text;
}

}  // namespace smacfit
