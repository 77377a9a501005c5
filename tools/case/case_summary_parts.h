// The pieces the summary of a case (tools/case/case_summary.h) is written with, shared by its
// files: case_summary.cpp (the case as a whole, the road, the start, the constraints, the
// simulation settings, the site, a run's extension results), case_summary_vehicles.cpp,
// case_summary_evidence.cpp, case_summary_fit.cpp, and case_summary_echo.cpp (how a value is
// written). Internal to tools/case (namespace smacfit::case_summary): nothing else includes it.
#pragma once

#include <cstddef>
#include <optional>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include "core/scenario.h"
#include "core/units.h"
#include "fit/fit_spec.h"
#include "tools/case/case_document.h"

namespace smacfit::case_summary {

inline std::string number(double value) { return number_text(value); }

// An SI value as read: angles in deg, with its SI unit ("4.5 m", "30 deg", "0.75").
inline std::string si_text(double si, Dimension dimension) {
  const std::string unit(display_unit(dimension));
  const bool angle = dimension == Dimension::Angle || dimension == Dimension::AngularRate;
  return number(angle ? si * kRadToDeg : si) + (unit.empty() ? "" : " " + unit);
}

// How the summary writes a quantity. Without a document (the `summary` of `check --json`, the
// run's texts) it is SI as read. `check`'s echo (cases/case-format.md, "Display units") writes a
// value the case gives with a unit other than its SI one as written, with the SI value beside
// ("4478 lb [2031.2 kg]"), and a plain number or a derived value in the display system: SI, or
// in US units the US value with the SI value beside ("14.7638 ft [4.5 m]").
class Echo {
 public:
  Echo() = default;
  Echo(const CaseDocument* document, UnitSystem units) : document_(document), units_(units) {}

  // `si` of `dimension`, as the case writes it at `field` (a path as the reader names fields;
  // empty for a derived value).
  std::string operator()(double si, Dimension dimension, const std::string& field = "") const {
    return shown(si, dimension, shown_unit(dimension, units_), field, si_text(si, dimension));
  }
  // A crush depth or width: in inches in US units.
  std::string crush(double si, const std::string& field = "") const {
    return shown(si, Dimension::Length, shown_crush_unit(units_), field,
                 si_text(si, Dimension::Length));
  }
  // An unknown's bound or prior, as read in its display unit (bound_text).
  std::string bound(double si, Dimension dimension, const std::string& field = "") const;
  // "(x, y) m", the coordinates read from `x_field` and `y_field`.
  std::string point(const Vec2& p, const std::string& x_field = "",
                    const std::string& y_field = "") const {
    return coordinates({p}, {{x_field, y_field}});
  }
  // "(x, y), (x, y) m" of a list of points [[x, y], ...] read from `field`.
  // `separator` between the points: ", " or " -> " (a line's two points).
  std::string points(const std::vector<Vec2>& list, const std::string& field = "",
                     const std::string& separator = ", ") const;
  // Crush depths "d1, d2, ... m" (inches in US units) read from the list at `field`.
  std::string depths(const std::vector<double>& list, const std::string& field) const;
  // `a` when the case has a value there, else `b` (a field with two spellings).
  std::string either(const std::string& a, const std::string& b) const {
    return document_ && document_->find(a).IsDefined() ? a : b;
  }

 private:
  // The text at `field` when the case writes it with a unit other than the SI one.
  std::optional<std::string> written(const std::string& field, Dimension dimension) const;
  // `as_read` is the value's SI text.
  std::string shown(double si, Dimension dimension, const ShownUnit& unit, const std::string& field,
                    const std::string& as_read) const;
  // Points, each coordinate read from its pair of `fields`: as written with the list as read
  // beside when any is written with a unit, else in the display system.
  std::string coordinates(const std::vector<Vec2>& list,
                          const std::vector<std::pair<std::string, std::string>>& fields,
                          const std::string& separator = ", ") const;

  const CaseDocument* document_ = nullptr;
  UnitSystem units_ = UnitSystem::Si;
};

inline std::string seconds(double time) { return number(time) + " s"; }

inline std::string vehicle_id(const Scenario& scenario, int index) {
  if (index < 0 || index >= static_cast<int>(scenario.vehicles.size())) return "?";
  return scenario.vehicles[static_cast<std::size_t>(index)].id;
}

inline std::string at(const std::string& path, std::size_t index) {
  return path + "[" + std::to_string(index) + "]";
}

// A vehicle or fixed object of the case: its values, with `vehicles[index]` the path of its
// fields (case_summary_vehicles.cpp).
void describe_vehicle(std::ostringstream& out, const Echo& e, const Vehicle& vehicle,
                      std::size_t index);

// The evidence block, item by item, or "Evidence: none" (case_summary_evidence.cpp).
void describe_evidence(std::ostringstream& out, const Echo& e, const Scenario& scenario);

// The fit block: the optimizer and its guards, the unknowns, the model uncertainty and every
// prior as the fit will use it (case_summary_fit.cpp).
void describe_fit(std::ostringstream& out, const Echo& e, const Scenario& scenario,
                  const FitSpec& fit);

}  // namespace smacfit::case_summary
