#include "core/crush_summary.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "core/simulate.h"

namespace smacfit {

namespace {

// Residual crush above which a side counts as damaged in the crush summary, m.
constexpr double kDamageThreshold = 0.005;

}  // namespace

// Crush summary of one side of a periphery (case-format conventions for C1 and the offset).
SideCrush summarise_side(const Periphery& p, Side side, const Geometry& geometry) {
  SideCrush out;
  const bool across_front_or_rear = side == Side::Front || side == Side::Rear;
  double lo = std::numeric_limits<double>::infinity();
  double hi = -lo;
  for (int k = 0; k < p.count(); ++k) {
    if (p.vector_side[k] != side) continue;
    const double rho0 = p.undeformed[k];
    const Vec2 end = rho0 * p.direction[k];
    // Obliquity: cosine between the vector and the side's outward normal (face / rho0), to
    // measure crush perpendicular to the undeformed side as CRASH does.
    const double face = across_front_or_rear ? std::abs(end.x()) : std::abs(end.y());
    const double obliquity = face / rho0;
    out.max_crush = std::max(out.max_crush, (rho0 - p.deepest[k]) * obliquity);
    const double residual = p.residual_crush(k) * obliquity;
    out.max_residual = std::max(out.max_residual, residual);
    if (residual > kDamageThreshold) {
      const double along = across_front_or_rear ? end.y() : end.x();
      lo = std::min(lo, along);
      hi = std::max(hi, along);
    }
  }
  if (!(hi >= lo)) return out;
  out.damaged = true;
  out.width = hi - lo;
  const double centre = 0.5 * (lo + hi);
  // Left/right offsets are measured from the wheelbase midpoint, which lies (a - b)/2 ahead of
  // the CG.
  out.offset = across_front_or_rear
                   ? centre
                   : centre - 0.5 * (geometry.cg_to_front_axle - geometry.cg_to_rear_axle());
  if (out.width < kMinimumProfileWidth) return out;
  out.has_profile = true;
  // C1 at the case format's default end: the left end of a front or rear, the rear end of a
  // side. Each station is measured against the side's own deformed surface.
  const CrushEnd c1_end = default_c1_end(side);
  for (int i = 0; i < 6; ++i) {
    const double along =
        crush_position_along(side, c1_end, out.width, out.offset, geometry, out.width * i / 5.0);
    out.profile[i] = residual_crush_at(p, side, along);
  }
  return out;
}

}  // namespace smacfit
