#include "core/scenario.h"

#include <algorithm>

namespace smacfit {

namespace {
constexpr double kInch = 0.0254;  // m
}  // namespace

double TimeTable::at(double t) const {
  if (times.empty()) return 0.0;
  if (t < times.front()) return values.front();
  if (t >= times.back()) return values.back();
  // First entry with time > t; the segment is [k-1, k]. Entries at equal times make a step:
  // upper_bound skips all of them, so the later value holds from that time on.
  const auto upper = std::upper_bound(times.begin(), times.end(), t);
  const auto k = static_cast<std::size_t>(upper - times.begin());
  const double t0 = times[k - 1];
  const double t1 = times[k];
  const double w = (t - t0) / (t1 - t0);
  return values[k - 1] + w * (values[k] - values[k - 1]);
}

// The three restitution sets recommended by the m-smac input manual (card 14), given there in
// inch units; EDSMAC and EDSMAC4 use the same "normal" set as their default.
Restitution Restitution::normal() {
  return {0.04606, 1.7547e-3 / kInch, 1.6711e-5 / (kInch * kInch)};
}
Restitution Restitution::plastic() { return {5.0e-5, 0.10 / kInch, 50.0 / (kInch * kInch)}; }
Restitution Restitution::elastic() { return {1.000, 2.0e-5 / kInch, 1.0e-10 / (kInch * kInch)}; }

CrushEnd default_c1_end(Side side) {
  return side == Side::Front || side == Side::Rear ? CrushEnd::Left : CrushEnd::Rear;
}

bool is_end_of(Side side, CrushEnd end) {
  const bool across = side == Side::Front || side == Side::Rear;
  return across == (end == CrushEnd::Left || end == CrushEnd::Right);
}

double crush_position_along(Side side, CrushEnd c1_end, double width, double offset,
                            const Geometry& geometry, double from_c1) {
  const bool across = side == Side::Front || side == Side::Rear;
  const double wheelbase_mid =
      geometry.wheelbase > 0 ? geometry.cg_to_front_axle - 0.5 * geometry.wheelbase : 0.0;
  const double centre = across ? offset : wheelbase_mid + offset;
  // C1 at the high end of the coordinate (the right end, y > 0; the front end, x > 0) or at
  // the low end (left, rear).
  const bool c1_at_high_end = c1_end == CrushEnd::Right || c1_end == CrushEnd::Front;
  const double from_centre = from_c1 - 0.5 * width;
  return c1_at_high_end ? centre - from_centre : centre + from_centre;
}

double crush_station_along(const CrushEvidence& crush, const Geometry& geometry, std::size_t i) {
  const std::size_t n = crush.depths.size();
  const double spacing = n > 1 ? crush.width / static_cast<double>(n - 1) : 0.0;
  return crush_position_along(crush.side, crush.c1(), crush.width, crush.offset, geometry,
                              static_cast<double>(i) * spacing);
}

int Scenario::vehicle_index(std::string_view id) const {
  for (std::size_t i = 0; i < vehicles.size(); ++i) {
    if (vehicles[i].id == id) return static_cast<int>(i);
  }
  return -1;
}

}  // namespace smacfit
