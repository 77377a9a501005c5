#include "tools/report/result_checks.h"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <sstream>
#include <utility>

#include "core/limits.h"
#include "core/scenario.h"
#include "tools/report/posterior_report.h"

namespace smacfit {

namespace {

using nlohmann::json;

std::string number_text(double value) {
  std::ostringstream text;
  text << value;
  return text.str();
}

// Every value of the document, without recursion (the nesting is bounded at parse time, and a
// walk of its own keeps the stack flat all the same): lists not too long, numbers finite and
// not absurd. Only the first few problems are kept: one is enough to refuse the file.
void check_every_value(const json& root, std::vector<std::string>* problems) {
  constexpr std::size_t kKept = 10;
  std::vector<std::pair<const json*, std::string>> pending = {{&root, ""}};
  while (!pending.empty() && problems->size() < kKept) {
    auto [value, pointer] = std::move(pending.back());
    pending.pop_back();
    if (value->is_array()) {
      if (value->size() > kMaxResultListLength) {
        problems->push_back(pointer + ": a list of " + std::to_string(value->size()) +
                            " entries, more than the " + std::to_string(kMaxResultListLength) +
                            " a result may have");
        continue;
      }
      // Pushed last to first, so that the walk (and its problems) follow the document's order.
      for (std::size_t i = value->size(); i-- > 0;) {
        pending.emplace_back(&(*value)[i], pointer + "/" + std::to_string(i));
      }
    } else if (value->is_object()) {
      const std::size_t first = pending.size();
      for (const auto& [key, item] : value->items()) {
        pending.emplace_back(&item, pointer + "/" + key);
      }
      std::reverse(pending.begin() + static_cast<std::ptrdiff_t>(first), pending.end());
    } else if (value->is_number_float()) {
      const double number = value->get<double>();
      if (!std::isfinite(number) || std::abs(number) > kMaxResultMagnitude) {
        problems->push_back(pointer + ": " + number_text(number) +
                            " is not a number any smacfit result holds (at most " +
                            number_text(kMaxResultMagnitude) + " in magnitude)");
      }
    }
  }
}

const json& member(const json& object, const char* key) {
  static const json kNull;
  if (!object.is_object()) return kNull;
  const auto found = object.find(key);
  return found == object.end() ? kNull : *found;
}

double as_number(const json& value) { return value.is_number() ? value.get<double>() : 0.0; }

// The history: times in order within a run's limit, a positive interval, and every vehicle's
// series as long as the times (the drawing walks them together).
void check_history(const json& history, std::vector<std::string>* problems) {
  if (history.is_null()) return;
  const json& times = member(history, "t");
  if (!times.is_array()) {
    problems->push_back("/history/t: expected the list of the history's times");
    return;
  }
  double previous = 0;
  for (std::size_t i = 0; i < times.size(); ++i) {
    const double t = as_number(times[i]);
    if (!times[i].is_number() || t < 0 || t > limits::kMaxRunTime || t < previous) {
      problems->push_back("/history/t/" + std::to_string(i) +
                          ": the history's times must be numbers in order within 0 .. " +
                          number_text(limits::kMaxRunTime) + " s, got " + times[i].dump());
      return;
    }
    previous = t;
  }
  const json& interval = member(history, "interval");
  if (!interval.is_null() &&
      !(as_number(interval) > 0 && as_number(interval) <= limits::kMaxRunTime)) {
    problems->push_back("/history/interval: must be > 0 and at most " +
                        number_text(limits::kMaxRunTime) + " s, got " + interval.dump());
  }
  const json& vehicles = member(history, "vehicles");
  if (!vehicles.is_array()) return;
  for (std::size_t v = 0; v < vehicles.size(); ++v) {
    if (!vehicles[v].is_object()) continue;
    for (const auto& [key, series] : vehicles[v].items()) {
      if (series.is_array() && series.size() != times.size()) {
        problems->push_back("/history/vehicles/" + std::to_string(v) + "/" + key + ": " +
                            std::to_string(series.size()) + " values for " +
                            std::to_string(times.size()) + " times");
      }
    }
  }
}

// The posterior's draws (`posterior_draws`, tools/report/posterior_report.h): at most
// kMaxPosteriorDraws of them and one list per fitted speed, at most one per vehicle, each a list
// of `count` numbers (the corner plot pairs them point by point).
void check_posterior_draws(const json& draws, std::vector<std::string>* problems) {
  if (draws.is_null()) return;
  if (!draws.is_object()) {
    problems->push_back("/posterior_draws: expected an object {every, count, kept, unknowns}");
    return;
  }
  const json& count = member(draws, "count");
  if (!count.is_number_integer() || count.get<long>() < 0 ||
      count.get<long>() > kMaxPosteriorDraws) {
    problems->push_back("/posterior_draws/count: must be an integer within 0 .. " +
                        std::to_string(kMaxPosteriorDraws) + ", got " + count.dump());
    return;
  }
  const json& every = member(draws, "every");
  if (!every.is_number_integer() || every.get<long>() < 1) {
    problems->push_back("/posterior_draws/every: must be an integer >= 1, got " + every.dump());
  }
  const json& unknowns = member(draws, "unknowns");
  if (!unknowns.is_array() || unknowns.size() > limits::kMaxVehicles) {
    problems->push_back("/posterior_draws/unknowns: expected a list of at most " +
                        std::to_string(limits::kMaxVehicles) + " speeds (one per vehicle)");
    return;
  }
  for (std::size_t i = 0; i < unknowns.size() && problems->empty(); ++i) {
    const std::string pointer = "/posterior_draws/unknowns/" + std::to_string(i);
    const json& entry = unknowns[i];
    const json& values = member(entry, "values");
    if (!member(entry, "name").is_string() || !member(entry, "unit").is_string()) {
      problems->push_back(pointer + ": expected {name, unit, values} with a name and a unit");
    } else if (!values.is_array() || values.size() != count.get<std::size_t>()) {
      problems->push_back(
          pointer + "/values: expected a list of the " + count.dump() + " draws, got " +
          (values.is_array() ? std::to_string(values.size()) + " values" : values.dump()));
    } else {
      const auto bad =
          std::find_if(values.begin(), values.end(), [](const json& v) { return !v.is_number(); });
      if (bad != values.end()) {
        problems->push_back(pointer + "/values/" + std::to_string(bad - values.begin()) +
                            ": expected a number, got " + bad->dump());
      }
    }
  }
}

// Positions of the drawing: every number under `scene`, `history` and `outlines` that is a
// coordinate (a member x or y, or a point [x, y]) lies within kMaxResultPosition.
void check_positions(const json& root, std::vector<std::string>* problems) {
  std::vector<std::pair<const json*, std::string>> pending;
  for (const char* part : {"scene", "history", "outlines"}) {
    const json& value = member(root, part);
    if (!value.is_null()) pending.emplace_back(&value, std::string("/") + part);
  }
  const auto too_far = [](const json& value) {
    return value.is_number() && std::abs(value.get<double>()) > kMaxResultPosition;
  };
  while (!pending.empty() && problems->empty()) {
    auto [value, pointer] = std::move(pending.back());
    pending.pop_back();
    const bool point = value->is_array() && value->size() == 2 && (*value)[0].is_number();
    if (point && (too_far((*value)[0]) || too_far((*value)[1]))) {
      problems->push_back(pointer + ": the point " + value->dump() + " lies more than " +
                          number_text(kMaxResultPosition) + " m from the origin");
    } else if (value->is_array()) {
      for (std::size_t i = value->size(); i-- > 0;) {  // last first: the walk in document order
        pending.emplace_back(&(*value)[i], pointer + "/" + std::to_string(i));
      }
    } else if (value->is_object()) {
      const std::size_t first = pending.size();
      for (const auto& [key, item] : value->items()) {
        const bool coordinate = key == "x" || key == "y";
        if (coordinate && item.is_array()) {
          for (std::size_t i = 0; i < item.size() && problems->empty(); ++i) {
            if (too_far(item[i])) {
              problems->push_back(pointer + "/" + key + "/" + std::to_string(i) + ": " +
                                  item[i].dump() + " m lies more than " +
                                  number_text(kMaxResultPosition) + " m from the origin");
            }
          }
        } else if (coordinate && too_far(item)) {
          problems->push_back(pointer + "/" + key + ": " + item.dump() + " m lies more than " +
                              number_text(kMaxResultPosition) + " m from the origin");
        } else {
          pending.emplace_back(&item, pointer + "/" + key);
        }
      }
      std::reverse(pending.begin() + static_cast<std::ptrdiff_t>(first), pending.end());
    }
  }
}

// The outline of a body of the scene (`scene.vehicles[i]`, its `trailer`), which the drawing is
// scaled by: length, width and cg_to_front numbers a case could hold, by the case's own rule
// (Geometry::validate_outline, RuleSet::Case: length and width 0.01 m to 1000 m, the CG within
// the length). A width of 1e15 m made a drawing 1.4e15 m wide at 0 px per metre.
void check_outline(const json& body, const std::string& pointer,
                   std::vector<std::string>* problems) {
  Geometry outline;
  for (const auto& [key, value] :
       {std::pair{"length", &outline.length}, std::pair{"width", &outline.width},
        std::pair{"cg_to_front", &outline.cg_to_front}}) {
    const json& number = member(body, key);
    if (!number.is_number()) {
      problems->push_back(pointer + "/" + key + ": expected a length (m), got " + number.dump());
      return;
    }
    *value = number.get<double>();
  }
  for (const Problem& problem : outline.validate_outline(RuleSet::Case)) {
    problems->push_back(pointer + "/" + problem.field + ": " + problem.message);
  }
}

// The scene: its `length_unit` one of the documented ones (`m`, or `ft` in US display units;
// cases/case-format.md, "Results"), where it is given, and every body's outline (check_outline).
void check_scene(const json& scene, std::vector<std::string>* problems) {
  if (!scene.is_object()) return;
  if (scene.contains("length_unit")) {
    const json& unit = scene["length_unit"];
    if (!(unit == "m" || unit == "ft")) {
      problems->push_back("/scene/length_unit: must be \"m\" or \"ft\", got " + unit.dump());
    }
  }
  const json& vehicles = member(scene, "vehicles");
  if (!vehicles.is_array()) return;
  for (std::size_t i = 0; i < vehicles.size() && problems->empty(); ++i) {
    const std::string pointer = "/scene/vehicles/" + std::to_string(i);
    if (!vehicles[i].is_object()) {
      problems->push_back(pointer + ": expected a vehicle {id, length, width, ...}");
      return;
    }
    check_outline(vehicles[i], pointer, problems);
    const json& trailer = member(vehicles[i], "trailer");
    if (!trailer.is_null() && problems->empty()) {
      check_outline(trailer, pointer + "/trailer", problems);
    }
  }
}

}  // namespace

std::vector<std::string> result_problems(const json& result, const std::string& file_label) {
  std::vector<std::string> problems;
  check_every_value(result, &problems);
  if (problems.empty()) check_history(member(result, "history"), &problems);
  if (problems.empty()) check_posterior_draws(member(result, "posterior_draws"), &problems);
  if (problems.empty()) check_positions(result, &problems);
  if (problems.empty()) check_scene(member(result, "scene"), &problems);
  for (std::string& problem : problems) problem = file_label + ": " + problem;
  return problems;
}

ResultRead read_result_text(const std::string& text, const std::string& file_label) {
  ResultRead read;
  if (text.size() > kMaxResultBytes) {
    read.problems.push_back(file_label + ": the file has " + std::to_string(text.size()) +
                            " bytes, more than the " + std::to_string(kMaxResultBytes >> 20) +
                            " MiB a result may have");
    return read;
  }
  // The parser's callback sees the depth of every value before it is kept.
  bool too_deep = false;
  const json::parser_callback_t depth_guard = [&too_deep](int depth, json::parse_event_t, json&) {
    if (depth > kMaxResultDepth) too_deep = true;
    return !too_deep;
  };
  try {
    read.result = json::parse(text, depth_guard);
  } catch (const json::exception& error) {  // a syntax error, or a number beyond a double
    read.problems.push_back(file_label + ": not a JSON result: " + error.what());
    return read;
  }
  if (too_deep) {
    read.problems.push_back(file_label + ": nested more than " + std::to_string(kMaxResultDepth) +
                            " levels deep, which no smacfit result is");
    return read;
  }
  read.problems = result_problems(read.result, file_label);
  return read;
}

}  // namespace smacfit
