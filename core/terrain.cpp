#include "core/terrain.h"

#include "core/planar.h"

namespace smacfit {

namespace {

bool polygon_contains(const std::vector<Vec2>& polygon, const Vec2& point) {
  bool inside = false;
  const std::size_t n = polygon.size();
  for (std::size_t i = 0, j = n - 1; i < n; j = i++) {
    const Vec2& a = polygon[i];
    const Vec2& b = polygon[j];
    const bool straddles = (a.y() > point.y()) != (b.y() > point.y());
    if (straddles) {
      const double x_at_y = a.x() + (point.y() - a.y()) * (b.x() - a.x()) / (b.y() - a.y());
      if (point.x() < x_at_y) inside = !inside;
    }
  }
  return inside;
}

}  // namespace

bool zone_contains(const FrictionZone& zone, const Vec2& point) {
  if (zone.kind == FrictionZone::Kind::Polygon) return polygon_contains(zone.polygon, point);
  // Signed test (never |distance|): this avoids the mirror-image zone of the original SMAC
  // line-boundary logic (m-smac NoMirror).
  const double side = cross(zone.line_to - zone.line_from, point - zone.line_from);
  return zone.right_side ? side > 0.0 : side < 0.0;
}

double surface_friction(const Surface& surface, const Vec2& point) {
  for (const FrictionZone& zone : surface.zones) {
    if (zone_contains(zone, point)) return zone.friction;
  }
  return surface.friction;
}

}  // namespace smacfit
