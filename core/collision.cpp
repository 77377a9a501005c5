#include "core/collision.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "core/planar.h"
#include "core/stiffness.h"

namespace smacfit {

namespace {

// Stiffness used for a rigid (fixed) barrier: 1e10 N/m^2 is about 10^4 times a passenger car's
// Kv, so the barrier's share of the crush is of the order of 1e-4 of the vehicle's.
constexpr double kRigidKv = 1e10;

double wrap_bearing(double bearing) {
  // fmod(x, 2 pi) is exactly x for |x| < 2 pi, so the common case (bearings from atan2) skips
  // the library call with a bit-identical result (speed; collision_bench).
  double wrapped = std::abs(bearing) < 2.0 * kPi ? bearing : std::fmod(bearing, 2.0 * kPi);
  if (wrapped < 0) wrapped += 2.0 * kPi;
  return wrapped;
}

// Undeformed radius of the rectangle along `toward` (vehicle axes; any length, given as
// `length` > 0), and the side it lands on: the nearest of the front (x = XF), rear (x = -XR) and
// side (|y| = YS) lines. For a unit direction and length 1 this is end / |dx| or YS / |dy|; for
// a point it needs no normalised direction first (speed: the division by the point's distance
// is off the chain of the interface search).
double rectangle_radius(const Periphery& p, const Vec2& toward, double length, Side* side) {
  // The ray leaves through an end (front or rear) when |dx| / end distance exceeds
  // |dy| / half width, i.e. when it reaches the end line first; compared without dividing.
  const double dx = toward.x();
  const double ady = std::abs(toward.y());
  const double end = dx >= 0.0 ? p.cg_to_front : p.cg_to_rear;
  const double adx = std::abs(dx);
  Side best_side;
  double radius;
  if (adx * p.half_width >= ady * end) {
    best_side = dx >= 0.0 ? Side::Front : Side::Rear;
    radius = adx > 1e-12 * length ? end * length / adx : std::numeric_limits<double>::infinity();
  } else {
    best_side = toward.y() > 0.0 ? Side::Right : Side::Left;
    radius = p.half_width * length / ady;
  }
  if (side != nullptr) *side = best_side;
  return radius;
}

double rectangle_radius(const Periphery& p, const Vec2& direction, Side* side) {
  return rectangle_radius(p, direction, 1.0, side);
}

// Index k of a vector reduced to [0, n), for k in [0, 2n): a bearing in [0, 2 pi] divided by
// the spacing is at most n, because the rules make the spacing divide 2 pi (core/rules.cpp).
// The same as k % n there, without an integer division in every interface point (speed, about
// 1 % of a RICSAC 1 evaluation; fit_bench BM_EvaluateRicsac1).
int wrap_vector(int k, int n) { return k >= n ? k - n : k; }

// Interpolation of per-vector crush quantities at an arbitrary bearing.
struct BearingSample {
  int k0 = 0;
  int k1 = 0;
  double weight = 0;  // of k1
};

BearingSample sample_at(const Periphery& p, double bearing) {
  const double position = wrap_bearing(bearing) / p.spacing;
  const double floor_position = std::floor(position);
  BearingSample s;
  s.k0 = wrap_vector(static_cast<int>(floor_position), p.count());
  s.k1 = wrap_vector(s.k0 + 1, p.count());
  s.weight = position - floor_position;
  return s;
}

// The pressure law of contact_pressure() for given undeformed, deepest and free radii.
//
// Kv is force per unit of the structure's ORIGINAL width per unit of crush measured
// perpendicular to the undeformed side (the definitions of CRASH's A and B, of Kv from a
// barrier test, and of measured crush profiles). A radial vector stands for a column of the
// side: its crush perpendicular to the side is the radial crush times the obliquity
// c = face distance / rho0 (the cosine between the vector and the side's normal), and its
// width shrinks from rho0 dpsi to s dpsi as it is pushed in. Per unit of the interface width its
// pressure is therefore Kv * c * (rho0 - s) * rho0 / s (ours; core/collision.md).
// `kv_face` is Kv * c * rho0, which is Kv times the face distance (N/m).
double pressure_law(double kv_face, double undeformed, double deepest, double free, double s) {
  if (s >= free) return 0.0;
  const double scale = kv_face / std::max(s, 0.05 * undeformed);
  if (s <= deepest) return scale * (undeformed - s);  // loading, on the virgin line
  // Unloading / reloading between the deepest point and the free surface.
  const double max_crush = undeformed - deepest;
  return scale * max_crush * (free - s) / (free - deepest);
}

// State of a periphery at a point given in its own vehicle axes.
struct PointState {
  double radius = 0;      // m, distance of the point from the CG
  double undeformed = 0;  // m
  double deepest = 0;     // m
  double free = 0;        // m
  Side side = Side::Front;
};

// A cheap estimate of atan2(y, x) in [0, 2 pi), good to about 4e-3 rad: enough to pick the
// vector next to a direction within a few vectors (the choice is corrected below, and the
// exact atan2 is the fallback).
double approximate_bearing(double y, double x) {
  const double ax = std::abs(x);
  const double ay = std::abs(y);
  const double t = std::min(ax, ay) / std::max(std::max(ax, ay), 1e-300);
  // atan(t) on [0, 1], error < 4e-3 rad (Rajan et al., IEEE Signal Proc. Mag. 2006).
  double angle = t * (0.25 * kPi + 0.273 * (1.0 - t));
  if (ay > ax) angle = 0.5 * kPi - angle;
  if (x < 0) angle = kPi - angle;
  if (y < 0) angle = 2.0 * kPi - angle;
  return angle;
}

// The two vectors either side of the direction of `toward` (of length `length` > 0) and the
// interpolation weight of the second: the angle from the first vector, from the cross and dot
// products (exact; the angle is below one spacing, so atan of the ratio is a short series). The
// first guess of the vector is a cheap bearing; the corrections settle it.
BearingSample sample_at(const Periphery& p, const Vec2& toward, double length) {
  const int n = p.count();
  const double inverse_length = 1.0 / length;
  BearingSample s;
  s.k0 = wrap_vector(static_cast<int>(approximate_bearing(toward.y(), toward.x()) / p.spacing), n);
  for (int correction = 0; correction < 3; ++correction) {
    const Vec2& d0 = p.direction[s.k0];
    const double sine = cross(d0, toward) * inverse_length;
    if (sine < 0.0 || d0.dot(toward) <= 0.0) {
      s.k0 = s.k0 == 0 ? n - 1 : s.k0 - 1;
      continue;
    }
    // The angle from vector k0 (below one spacing, <= 5 deg) from its sine: the arcsine series,
    // error below 1e-10 rad at 5 deg.
    const double s2 = sine * sine;
    const double angle = sine * (1.0 + s2 * (1.0 / 6.0 + s2 * (3.0 / 40.0 + s2 * (5.0 / 112.0))));
    if (angle >= p.spacing) {
      s.k0 = wrap_vector(s.k0 + 1, n);
      continue;
    }
    s.k1 = wrap_vector(s.k0 + 1, n);
    s.weight = angle / p.spacing;
    return s;
  }
  return sample_at(p, std::atan2(toward.y(), toward.x()));
}

// The periphery at a point given in its own vehicle axes. Computed from the point itself, not
// from its normalised direction, so that the divisions by its distance run beside the rest
// instead of before it (speed: the interface search is most of a collision step).
PointState point_state(const Periphery& p, const Vec2& rel) {
  PointState st;
  st.radius = rel.norm();
  const bool at_cg = !(st.radius > 0.0);
  const Vec2 toward = at_cg ? Vec2(1.0, 0.0) : rel;
  const double length = at_cg ? 1.0 : st.radius;
  st.undeformed = rectangle_radius(p, toward, length, &st.side);
  // Interpolate the crush (not the radii), so an undeformed outline is exactly the rectangle,
  // corners included.
  const BearingSample s = sample_at(p, toward, length);
  double max_crush = p.undeformed[s.k0] - p.deepest[s.k0];
  max_crush += s.weight * (p.undeformed[s.k1] - p.deepest[s.k1] - max_crush);
  double free_crush = p.undeformed[s.k0] - p.free_length[s.k0];
  free_crush += s.weight * (p.undeformed[s.k1] - p.free_length[s.k1] - free_crush);
  st.deepest = st.undeformed - max_crush;
  st.free = st.undeformed - free_crush;
  return st;
}

// Distance from the CG to the undeformed side (m).
double face_distance(const Periphery& p, Side side) {
  switch (side) {
    case Side::Front:
      return p.cg_to_front;
    case Side::Rear:
      return p.cg_to_rear;
    case Side::Left:
    case Side::Right:
      return p.half_width;
  }
  return p.half_width;
}

double pressure_at(const Periphery& p, const PointState& st) {
  const double kv = p.rigid ? kRigidKv : p.kv[static_cast<int>(st.side)];
  return pressure_law(kv * face_distance(p, st.side), st.undeformed, st.deepest, st.free,
                      st.radius);
}

// Pressure of the sweep periphery on its own vector k at radius s.
double ray_pressure(const Periphery& p, int k, double s) {
  return pressure_law(p.stiffness[k] * p.undeformed[k], p.undeformed[k], p.deepest[k],
                      p.free_length[k], s);
}

}  // namespace

double restitution_fraction(const Restitution& restitution, double max_crush) {
  if (restitution.c2 > 0 && max_crush >= restitution.c1 / (2.0 * restitution.c2)) return 0.0;
  const double c =
      restitution.c0 - restitution.c1 * max_crush + restitution.c2 * max_crush * max_crush;
  return std::clamp(c, 0.0, 1.0);
}

double Periphery::undeformed_radius(double bearing_rad) const {
  return rectangle_radius(*this, Rotation(bearing_rad).forward(), nullptr);
}

Side Periphery::side_at(double bearing_rad) const {
  Side side = Side::Front;
  rectangle_radius(*this, Rotation(bearing_rad).forward(), &side);
  return side;
}

double Periphery::free_radius(double bearing_rad) const {
  const BearingSample s = sample_at(*this, bearing_rad);
  const double crush =
      (undeformed[s.k0] - free_length[s.k0]) +
      s.weight * ((undeformed[s.k1] - free_length[s.k1]) - (undeformed[s.k0] - free_length[s.k0]));
  return undeformed_radius(bearing_rad) - crush;
}

double contact_pressure(const Periphery& periphery, double bearing, double s) {
  const Vec2 rel = s * Rotation(bearing).forward();
  PointState state = point_state(periphery, rel);
  state.radius = s;
  return pressure_at(periphery, state);
}

void Periphery::crush_to(int k, double s) {
  if (rigid || s >= deepest[k]) return;
  deepest[k] = std::max(0.0, s);
  const double max_crush = undeformed[k] - deepest[k];
  free_length[k] = deepest[k] + restitution_fraction(restitution, max_crush) * max_crush;
}

Periphery make_periphery(const Vehicle& vehicle, double spacing,
                         const std::array<double, 4>& matching_depth) {
  Periphery p;
  p.cg_to_front = vehicle.geometry.cg_to_front;
  p.cg_to_rear = vehicle.geometry.cg_to_rear();
  p.half_width = 0.5 * vehicle.geometry.width;
  p.spacing = spacing;
  p.rigid = !vehicle.structure;  // a fixed object without a structure (or no structure at all)
  if (vehicle.structure) {
    const Structure& structure = *vehicle.structure;
    p.restitution = structure.restitution;
    double given_sum = 0.0;
    int given = 0;
    for (int side = 0; side < 4; ++side) {
      if (structure.kv[side]) {
        p.kv[side] = *structure.kv[side];
      } else if (structure.crash3[side]) {
        // Equal energy at the matching depth (design note B6).
        p.kv[side] = energy_equivalent_kv(*structure.crash3[side], matching_depth[side]);
      }
      if (p.kv[side] > 0) {
        given_sum += p.kv[side];
        ++given;
      }
    }
    // A side with neither kv nor crash3 takes the mean of the given sides (EDSMAC's one
    // stiffness everywhere, made visible in the run's notes).
    for (double& kv : p.kv) {
      if (!(kv > 0) && given > 0) kv = given_sum / given;
    }
  }
  const int count = static_cast<int>(std::lround(2.0 * kPi / spacing));
  p.undeformed.resize(count);
  p.direction.resize(count);
  p.vector_side.resize(count);
  p.stiffness.resize(count);
  for (int k = 0; k < count; ++k) {
    p.direction[k] = Rotation(p.bearing(k)).forward();
    p.undeformed[k] = rectangle_radius(p, p.direction[k], &p.vector_side[k]);
    const double kv = p.rigid ? kRigidKv : p.kv[static_cast<int>(p.vector_side[k])];
    p.stiffness[k] = kv * face_distance(p, p.vector_side[k]) / p.undeformed[k];
  }
  p.deepest = p.undeformed;
  p.free_length = p.undeformed;
  return p;
}

void SweepBuffers::reserve(int vectors) {
  ray_length.assign(vectors, -1.0);
  tip_depth.assign(vectors, 0.0);
  previous_root.assign(vectors, -1.0);
  previous_shift.assign(vectors, 0.0);
  previous_slope.assign(vectors, 0.0);
  ray_point.assign(vectors, Vec2::Zero());
}

void CollisionWorkspace::reserve(int vectors_a, int vectors_b) {
  a.reserve(vectors_a);
  b.reserve(vectors_b);
  points.resize(vectors_a + vectors_b);
}

namespace {

// The sweeper's vectors that can reach the other vehicle. A vector in contact has its free
// tip inside the other's free outline; both free outlines lie inside their undeformed
// rectangles, so the tip lies in the intersection of the two rectangles. The candidates are the
// vectors whose bearings span that intersection polygon as seen from the sweeper's CG (all of
// them when the polygon contains the CG), widened by one vector spacing on each side so that the
// first vector out of contact at each edge is visited too. span = 0 when the rectangles do not
// intersect.
void candidate_range(const Periphery& s, const VehicleState& ps, const Rotation& sweeper_axes,
                     const Periphery& o, const VehicleState& po, const Rotation& other_axes,
                     int* first, int* span) {
  const int n = s.count();
  // The sweeper's rectangle in its own axes, clipped by the other's four sides
  // (Sutherland-Hodgman); the other's axes are (cos, sin) of the relative heading.
  std::array<Vec2, 12> polygon = {
      Vec2(s.cg_to_front, -s.half_width), Vec2(s.cg_to_front, s.half_width),
      Vec2(-s.cg_to_rear, s.half_width), Vec2(-s.cg_to_rear, -s.half_width)};
  int count = 4;
  const Vec2 o_centre = sweeper_axes.apply_inverse(po.position - ps.position);
  const Vec2 o_forward = sweeper_axes.apply_inverse(other_axes.forward());
  const Vec2 o_right = perp(o_forward);
  // Half-planes a . p <= limit that bound the other's rectangle.
  const std::array<std::pair<Vec2, double>, 4> sides = {
      std::pair<Vec2, double>{o_forward, o_forward.dot(o_centre) + o.cg_to_front},
      {-o_forward, -o_forward.dot(o_centre) + o.cg_to_rear},
      {o_right, o_right.dot(o_centre) + o.half_width},
      {-o_right, -o_right.dot(o_centre) + o.half_width}};
  for (const auto& [normal, limit] : sides) {
    std::array<Vec2, 12> clipped{};
    int kept = 0;
    for (int i = 0; i < count && kept < 11; ++i) {
      const Vec2& a = polygon[i];
      const Vec2& b = polygon[(i + 1) % count];
      const double da = normal.dot(a) - limit;
      const double db = normal.dot(b) - limit;
      if (da <= 0.0) clipped[kept++] = a;
      if ((da < 0.0) != (db < 0.0) && da != db) clipped[kept++] = a + (da / (da - db)) * (b - a);
    }
    polygon = clipped;
    count = kept;
    if (count == 0) {
      *first = 0;
      *span = 0;
      return;
    }
  }
  // Angular extent of the polygon about the sweeper's CG (the origin), relative to its first
  // vertex; a polygon around the origin needs every vector.
  *first = 0;
  *span = n;
  const double reference = std::atan2(polygon[0].y(), polygon[0].x());
  double low = 0.0;
  double high = 0.0;
  for (int i = 0; i < count; ++i) {
    if (polygon[i].squaredNorm() < 1e-18) return;
    const double relative =
        std::remainder(std::atan2(polygon[i].y(), polygon[i].x()) - reference, 2.0 * kPi);
    low = std::min(low, relative);
    high = std::max(high, relative);
  }
  bool contains_origin = true;
  for (int i = 0; i < count; ++i) {
    const Vec2& a = polygon[i];
    const Vec2& b = polygon[(i + 1) % count];
    if (a.x() * b.y() - a.y() * b.x() < 0.0) contains_origin = false;
  }
  if (contains_origin || high - low >= kPi) return;
  *first = static_cast<int>(std::floor((reference + low) / s.spacing)) - 1;
  *span = std::min(n, static_cast<int>(std::ceil((high - low) / s.spacing)) + 3);
}

// The two bodies of one sweep: the rays of the sweeper `s` into the other periphery `o`.
struct SweepPair {
  const CollisionSettings& settings;
  const VehicleState& ps;
  const Periphery& s;
  const VehicleState& po;
  const Periphery& o;
  Rotation sweeper_axes;
  Rotation other_axes;
};

// Index k of a ray reduced to [0, n) for any k.
int ray_index(int k, int n) { return ((k % n) + n) % n; }

// The pressure mismatch along ray k (earth direction e) at radius r from the sweeper's CG:
// h(r) = p_s(r) - p_o(P(r)), P(r) = C_s + r e_k. The interface is its root (Kv1 d1 = Kv2 d2).
struct RayMismatch {
  const SweepPair& pair;
  int k;
  Vec2 e;
  double operator()(double r) const {
    const Vec2 rel = pair.other_axes.apply_inverse(pair.ps.position + r * e - pair.po.position);
    return ray_pressure(pair.s, k, r) - pressure_at(pair.o, point_state(pair.o, rel));
  }
};

// A bracket of the root: h_low > 0 at r_low, h_high <= 0 at r_high when it brackets.
struct RootBracket {
  double r_low = 0.0;
  double h_low = 0.0;
  double r_high = 0.0;
  double h_high = 0.0;
};

// Warm start: a narrow bracket around the previous step's root (the interface moves little per
// step). True when it brackets the root.
bool bracket_near_previous_root(const RayMismatch& mismatch, double r_free, double tolerance,
                                const SweepBuffers& buffers, int k, RootBracket* bracket) {
  // Extrapolate the root's motion over the last step. The predicted root is one end of the
  // bracket; the other is sought on the side its sign points to: first 1.25 Newton steps
  // from the prediction, with the slope the ray's mismatch had across its last bracket (the
  // slope changes little from step to step, so the bracket is barely wider than the
  // prediction's error and the false position from it nearly exact: 18 % fewer pressure
  // evaluations on RICSAC 1 than starting at the next attempt, at the same tolerance);
  // then within half the root's last motion (at least 0.2 mm), then within four times as
  // much.
  const double predicted =
      std::clamp(buffers.previous_root[k] + buffers.previous_shift[k], 0.0, r_free);
  const double h_predicted = mismatch(predicted);
  const double slope = buffers.previous_slope[k];
  const double newton_width =
      slope < 0.0 ? std::max(0.1 * tolerance, 1.25 * std::abs(h_predicted / slope)) : -1.0;
  const double width = std::max(2e-4, 0.5 * std::abs(buffers.previous_shift[k]));
  const std::array<double, 3> reaches = {newton_width, width, 4.0 * width};
  bool bracketed = false;
  for (int attempt = newton_width > 0.0 ? 0 : 1; attempt < 3 && !bracketed; ++attempt) {
    const double reach = reaches[attempt];
    if (h_predicted > 0.0) {
      bracket->r_low = predicted;
      bracket->h_low = h_predicted;
      bracket->r_high = std::min(r_free, predicted + reach);
      bracket->h_high = mismatch(bracket->r_high);
    } else {
      bracket->r_high = predicted;
      bracket->h_high = h_predicted;
      bracket->r_low = std::max(0.0, predicted - reach);
      bracket->h_low = mismatch(bracket->r_low);
    }
    bracketed = bracket->h_low > 0.0 && bracket->h_high <= 0.0 && bracket->r_low < bracket->r_high;
  }
  return bracketed;
}

// Cold start: h <= 0 at the free tip (only o pushes); inward from it by twice the tip's depth
// (plus 1 cm), doubling the reach until h > 0 or the CG is reached.
RootBracket bracket_from_free_tip(const RayMismatch& mismatch, double r_free, double tip_depth) {
  RootBracket bracket;
  bracket.r_high = r_free;
  bracket.h_high = mismatch(bracket.r_high);
  double reach = 2.0 * tip_depth + 0.01;
  bracket.r_low = std::max(0.0, r_free - reach);
  bracket.h_low = mismatch(bracket.r_low);
  while (bracket.h_low <= 0.0 && bracket.r_low > 0.0) {
    reach *= 2.0;
    bracket.r_low = std::max(0.0, r_free - reach);
    bracket.h_low = mismatch(bracket.r_low);
  }
  return bracket;
}

// Illinois (modified false position): superlinear and always bracketed. Stops when the
// bracket, or the change of the estimate, is below the tolerance.
double illinois_root(const RayMismatch& mismatch, double tolerance, RootBracket b) {
  double root = b.r_low;
  int retained_side = 0;
  double last_estimate = std::numeric_limits<double>::infinity();
  for (int iteration = 0; iteration < 60; ++iteration) {
    root = b.r_high - b.h_high * (b.r_high - b.r_low) / (b.h_high - b.h_low);
    if (b.r_high - b.r_low < tolerance || std::abs(root - last_estimate) < 0.1 * tolerance) {
      break;
    }
    last_estimate = root;
    const double h_root = mismatch(root);
    if (h_root == 0.0) break;
    if ((h_root > 0.0) == (b.h_low > 0.0)) {
      b.r_low = root;
      b.h_low = h_root;
      if (retained_side == -1) b.h_high *= 0.5;
      retained_side = -1;
    } else {
      b.r_high = root;
      b.h_high = h_root;
      if (retained_side == 1) b.h_low *= 0.5;
      retained_side = 1;
    }
  }
  return root;
}

// The interface point on ray k when the ray reaches into o: the root of the pressure mismatch
// between the CG and the free tip. Sets the ray's length (< 0: no contact), tip depth and
// warm-start data.
void find_ray_interface(const SweepPair& pair, int k, SweepBuffers* buffers) {
  const Periphery& s = pair.s;
  const Periphery& o = pair.o;
  buffers->ray_length[k] = -1.0;
  const Vec2 e = pair.sweeper_axes.apply(s.direction[k]);
  const double r_free = s.free_length[k];
  const Vec2 tip_rel =
      pair.other_axes.apply_inverse(pair.ps.position + r_free * e - pair.po.position);
  // Cheap test first: a tip outside o's undeformed rectangle is outside its free outline.
  const double tip_radius = tip_rel.norm();
  if (tip_rel.x() > o.cg_to_front || tip_rel.x() < -o.cg_to_rear ||
      std::abs(tip_rel.y()) > o.half_width) {
    const Vec2 unit = tip_radius > 0 ? Vec2(tip_rel / tip_radius) : Vec2(1.0, 0.0);
    buffers->tip_depth[k] = rectangle_radius(o, unit, nullptr) - tip_radius;  // < 0: outside
    buffers->previous_root[k] = -1.0;
    return;
  }
  const PointState tip = point_state(o, tip_rel);
  buffers->tip_depth[k] = tip.free - tip.radius;  // how far s's free surface reaches into o (m)
  if (buffers->tip_depth[k] <= 0.0) {
    buffers->previous_root[k] = -1.0;
    return;
  }
  const RayMismatch mismatch{pair, k, e};
  const double tolerance = pair.settings.interface_tolerance;
  RootBracket bracket;
  bracket.r_high = r_free;
  const bool bracketed =
      buffers->previous_root[k] >= 0.0 &&
      bracket_near_previous_root(mismatch, r_free, tolerance, *buffers, k, &bracket);
  if (!bracketed) bracket = bracket_from_free_tip(mismatch, r_free, buffers->tip_depth[k]);
  // The mismatch's slope across the bracket, before the Illinois steps scale its ends: the
  // next step's first bracket (bracket_near_previous_root).
  buffers->previous_slope[k] = bracket.r_high > bracket.r_low ? (bracket.h_high - bracket.h_low) /
                                                                    (bracket.r_high - bracket.r_low)
                                                              : 0.0;
  const double root =
      bracket.h_low > 0.0 ? illinois_root(mismatch, tolerance, bracket) : bracket.r_low;
  buffers->ray_length[k] = root;
  buffers->previous_shift[k] =
      buffers->previous_root[k] >= 0.0 ? root - buffers->previous_root[k] : 0.0;
  buffers->previous_root[k] = root;
  buffers->ray_point[k] = pair.ps.position + root * e;
}

// Coulomb friction on s at an interface point against the relative sliding velocity (the part
// of the relative velocity along the interface), ramped up to full over the null band.
Vec2 interface_friction(const CollisionSettings& settings, const Vec2& relative, const Vec2& normal,
                        double normal_force) {
  const Vec2 sliding = relative - relative.dot(normal) * normal;
  const double sliding_speed = sliding.norm();
  Vec2 friction{0, 0};
  if (sliding_speed > 0.0) {
    const double coefficient = settings.inter_vehicle_friction *
                               std::min(1.0, sliding_speed / settings.friction_full_speed);
    friction = -(coefficient * normal_force / sliding_speed) * sliding;
  }
  return friction;
}

// Forces at the interface points: pressure x width along the normal of the local interface,
// plus Coulomb friction against the relative sliding velocity. Each point carries half of the
// interface segments to its neighbours; at the edge of a contact region, the contact extends
// beyond the last ray to where the overlap ends, located by linear interpolation of the tip
// depth between the last ray in contact and the first one out of contact (ours; without it a
// contact is short by up to one vector spacing at each edge). Returns how many points.
int interface_forces(const SweepPair& pair, const SweepBuffers& buffers, ContactPoint* out) {
  const Periphery& s = pair.s;
  const int n = s.count();
  const int first = buffers.first;
  const int span = buffers.span;
  const std::vector<double>& ray_length = buffers.ray_length;
  const std::vector<double>& tip_depth = buffers.tip_depth;
  const bool wraps = span == n;
  auto neighbour = [&](int step, int offset) {
    const int other = step + offset;
    if (!wraps && (other < 0 || other >= span)) return -1;
    return ray_index(first + other, n);
  };
  auto edge_extension = [&](int k, int outside) {
    if (outside < 0) return 0.0;
    const double fraction = tip_depth[k] / (tip_depth[k] - tip_depth[outside]);
    return fraction * ray_length[k] * s.spacing;
  };
  int count = 0;
  for (int step = 0; step < span; ++step) {
    const int k = ray_index(first + step, n);
    if (ray_length[k] < 0.0) continue;
    const int previous_k = neighbour(step, -1);
    const int next_k = neighbour(step, +1);
    const bool has_previous = previous_k >= 0 && ray_length[previous_k] >= 0.0;
    const bool has_next = next_k >= 0 && ray_length[next_k] >= 0.0;
    const Vec2& here = buffers.ray_point[k];
    const Vec2& previous = has_previous ? buffers.ray_point[previous_k] : here;
    const Vec2& next = has_next ? buffers.ray_point[next_k] : here;
    const double width =
        (has_previous ? 0.5 * (here - previous).norm() : edge_extension(k, previous_k)) +
        (has_next ? 0.5 * (next - here).norm() : edge_extension(k, next_k));
    const double pressure = ray_pressure(s, k, ray_length[k]);
    if (width <= 0.0 || pressure <= 0.0) continue;

    const Vec2 ray = pair.sweeper_axes.apply(s.direction[k]);
    // Local interface tangent from the neighbours; a lone point takes the normal of its ray.
    const Vec2 tangent = next - previous;
    Vec2 normal = tangent.norm() > 0.0 ? perp(tangent).normalized() : Vec2(-ray);
    if (normal.dot(ray) > 0.0) normal = -normal;  // push s back toward its own CG

    const double normal_force = pressure * width;
    const Vec2 relative = pair.ps.point_velocity(here) - pair.po.point_velocity(here);
    ContactPoint& point = out[count++];
    point.position = here;
    point.normal_force = normal_force * normal;
    point.friction_force = interface_friction(pair.settings, relative, normal, normal_force);
    point.pressure = pressure;
  }
  return count;
}

// One sweep: the interface points along the rays of periphery `s` into periphery `o`, with
// the force each point exerts ON `s` (normal pressure x width plus Coulomb friction). Writes
// the points to `out` and returns how many. Does not change either periphery.
int sweep(const CollisionSettings& settings, const VehicleState& ps, const Periphery& s,
          const VehicleState& po, const Periphery& o, SweepBuffers* buffers, ContactPoint* out) {
  const SweepPair pair{settings, ps, s, po, o, Rotation(ps.heading), Rotation(po.heading)};
  candidate_range(s, ps, pair.sweeper_axes, o, po, pair.other_axes, &buffers->first,
                  &buffers->span);
  const int n = s.count();
  for (int step = 0; step < buffers->span; ++step) {
    find_ray_interface(pair, ray_index(buffers->first + step, n), buffers);
  }
  return interface_forces(pair, *buffers, out);
}

void apply_crush(const SweepBuffers& buffers, Periphery* p) {
  const int n = p->count();
  for (int step = 0; step < buffers.span; ++step) {
    const int k = ((buffers.first + step) % n + n) % n;
    if (buffers.ray_length[k] >= 0.0) p->crush_to(k, buffers.ray_length[k]);
  }
}

}  // namespace

// Symmetric SMAC interface (ours): the interface is found twice, along a's vectors into b and
// along b's vectors into a, and the force is the mean of the two estimates, applied at the
// points where each was found, equal and opposite on the two vehicles. Each periphery crushes
// along its own vectors. Results therefore do not depend on which vehicle is listed first, and
// a narrow object (a pole) is seen by its own vectors even when it falls between the car's.
PairForce collide(const CollisionSettings& settings, const VehicleState& state_a, Periphery* a,
                  const VehicleState& state_b, Periphery* b, CollisionWorkspace* workspace) {
  PairForce result;
  const double distance = (state_b.position - state_a.position).norm();
  const double radius_a = std::hypot(std::max(a->cg_to_front, a->cg_to_rear), a->half_width);
  const double radius_b = std::hypot(std::max(b->cg_to_front, b->cg_to_rear), b->half_width);
  if (distance >= radius_a + radius_b) return result;  // circumscribed circles apart

  ContactPoint* points = workspace->points.data();
  const int from_a = sweep(settings, state_a, *a, state_b, *b, &workspace->a, points);
  const int from_b = sweep(settings, state_b, *b, state_a, *a, &workspace->b, points + from_a);
  // Half of each estimate, as forces on a: a's sweep found forces on a, b's sweep on b.
  for (int i = 0; i < from_a + from_b; ++i) {
    ContactPoint& point = points[i];
    const double share = i < from_a ? 0.5 : -0.5;
    point.normal_force *= share;
    point.friction_force *= share;
    const Vec2 total = point.normal_force + point.friction_force;
    result.force_on_a += total;
    result.moment_on_a += cross(point.position - state_a.position, total);
    result.moment_on_b += cross(point.position - state_b.position, -total);
  }
  result.point_count = from_a + from_b;
  result.contact = result.point_count > 0;
  apply_crush(workspace->a, a);
  apply_crush(workspace->b, b);
  return result;
}

double outline_gap(const Periphery& a, const Vec2& position_a, double heading_a, const Periphery& b,
                   const Vec2& position_b, double heading_b) {
  const Rotation rotation_a(heading_a);
  const Rotation rotation_b(heading_b);
  const Vec2 axes[4] = {rotation_a.forward(), rotation_a.right(), rotation_b.forward(),
                        rotation_b.right()};
  auto extent = [](const Periphery& p, const Vec2& position, const Rotation& rotation,
                   const Vec2& axis, double* lo, double* hi) {
    const double centre = position.dot(axis);
    const double f = rotation.forward().dot(axis);
    const double r = rotation.right().dot(axis);
    const double along_lo = std::min(p.cg_to_front * f, -p.cg_to_rear * f);
    const double along_hi = std::max(p.cg_to_front * f, -p.cg_to_rear * f);
    *lo = centre + along_lo - p.half_width * std::abs(r);
    *hi = centre + along_hi + p.half_width * std::abs(r);
  };
  double gap = -std::numeric_limits<double>::infinity();
  for (const Vec2& axis : axes) {
    double a_lo = 0, a_hi = 0, b_lo = 0, b_hi = 0;
    extent(a, position_a, rotation_a, axis, &a_lo, &a_hi);
    extent(b, position_b, rotation_b, axis, &b_lo, &b_hi);
    gap = std::max(gap, std::max(b_lo - a_hi, a_lo - b_hi));
  }
  return gap;
}

std::vector<Vec2> outline_points(const Periphery& periphery, const VehicleState& state) {
  std::vector<Vec2> points;
  points.reserve(periphery.count());
  const Rotation rotation(state.heading);
  for (int k = 0; k < periphery.count(); ++k) {
    const Vec2 body = periphery.free_length[k] * periphery.direction[k];
    points.push_back(state.position + rotation.apply(body));
  }
  return points;
}

double residual_crush_at(const Periphery& periphery, Side side, double along) {
  // Crush is measured as CRASH measures it: along the side's normal at the station, from the
  // undeformed side to the side's OWN deformed surface, the free surface of its vectors joined
  // in bearing order (vehicle axes). Only segments between two vectors of the side count: at a
  // crushed corner the adjacent side's surface lies behind the station and is not this side's
  // crush. Coordinates: u along the side's line, w the outward distance from the CG.
  auto along_of = [side](const Vec2& p) {
    return (side == Side::Front || side == Side::Rear) ? p.y() : p.x();
  };
  auto outward_of = [side](const Vec2& p) {
    switch (side) {
      case Side::Front:
        return p.x();
      case Side::Rear:
        return -p.x();
      case Side::Right:
        return p.y();
      case Side::Left:
        return -p.y();
    }
    return 0.0;
  };
  const int n = periphery.count();
  double surface = 0.0;
  bool crossed = false;
  // Radial crush draws a side's surface toward the CG, so near a crushed corner a station can
  // lie beyond the end of the side's deformed surface; there the surface of the side's vector
  // nearest the station (its end) stands for it.
  double nearest_distance = std::numeric_limits<double>::infinity();
  double nearest_surface = 0.0;
  for (int k = 0; k < n; ++k) {
    if (periphery.vector_side[k] != side) continue;
    const Vec2 p0 = periphery.free_length[k] * periphery.direction[k];
    const double u0 = along_of(p0);
    const double w0 = outward_of(p0);
    if (std::abs(u0 - along) < nearest_distance) {
      nearest_distance = std::abs(u0 - along);
      nearest_surface = w0;
    }
    const int k1 = (k + 1) % n;
    if (periphery.vector_side[k1] != side) continue;
    const Vec2 p1 = periphery.free_length[k1] * periphery.direction[k1];
    const double u1 = along_of(p1);
    if ((u0 - along) * (u1 - along) > 0.0 || u0 == u1) continue;
    // Where the surface folds back on itself, the outermost crossing is what a measurement from
    // outside meets first.
    const double w = w0 + (along - u0) / (u1 - u0) * (outward_of(p1) - w0);
    if (!crossed || w > surface) {
      surface = w;
      crossed = true;
    }
  }
  if (!crossed) {
    if (!std::isfinite(nearest_distance)) return 0.0;  // the outline has no vector on this side
    surface = nearest_surface;
  }
  double face = 0.0;
  switch (side) {
    case Side::Front:
      face = periphery.cg_to_front;
      break;
    case Side::Rear:
      face = periphery.cg_to_rear;
      break;
    case Side::Left:
    case Side::Right:
      face = periphery.half_width;
      break;
  }
  return std::max(0.0, face - surface);
}

}  // namespace smacfit
