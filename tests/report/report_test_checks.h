// What the files of report_test share (tests/report/report_test.cpp,
// report_articulated_test.cpp, report_posterior_test.cpp): an SVG's elements by name and class,
// a vehicle's outlines at a state, a polygon's extent along a heading, and the test fixture.
#pragma once

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "core/scenario.h"
#include "tests/report/report_test_support.h"

namespace smacfit::testing {

inline const XmlElement* find_first(const XmlElement& root, const std::string& name,
                                    const std::string& css_class = "") {
  std::vector<const XmlElement*> found;
  root.collect(
      [&](const XmlElement& e) {
        return e.name == name && (css_class.empty() || e.has_class(css_class));
      },
      &found);
  return found.empty() ? nullptr : found.front();
}

inline std::vector<const XmlElement*> outlines(const XmlElement& root, const std::string& vehicle,
                                               const std::string& state) {
  std::vector<const XmlElement*> found;
  root.collect(
      [&](const XmlElement& e) {
        return e.name == "polygon" && e.has_class("outline") &&
               e.attribute("data-vehicle") == vehicle && e.attribute("data-state") == state;
      },
      &found);
  return found;
}

// Extent of a polygon along a direction given as a heading (deg, clockwise from +X).
inline double extent_along(const XmlElement& polygon, double heading_deg) {
  const double h = heading_deg * kDegToRad;
  double lo = 1e300;
  double hi = -1e300;
  for (const auto& [x, y] : svg_points(polygon)) {
    const double d = x * std::cos(h) + y * std::sin(h);
    lo = std::min(lo, d);
    hi = std::max(hi, d);
  }
  return hi - lo;
}

class ReportTest : public ReportTestDir {};

}  // namespace smacfit::testing
