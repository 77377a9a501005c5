// The SMAC collision model: each vehicle is a rigid mass inside a crushable periphery described
// by radial vectors from its CG; where two peripheries overlap, the interface is found along
// the vectors of both vehicles so that the two contact pressures are equal (Kv1 d1 = Kv2 d2),
// the vectors shorten plastically, and equal and opposite forces act at the interface points
// (design note B1-B5; core/collision.md).
//
// The periphery state (deepest crush of every vector) is the collision model's "state" in the
// model/state split; everything else here is a pure function of it and the vehicle states
// (VehicleState, planar.h).
#pragma once

#include <array>
#include <vector>

#include "core/planar.h"
#include "core/scenario.h"

namespace smacfit {

// Settings of the collision model (from the case's simulation block).
struct CollisionSettings {
  double inter_vehicle_friction = 0.55;  // Coulomb coefficient between the two structures
  // Relative sliding speed at which inter-vehicle friction reaches its full value; below it the
  // friction force falls linearly to zero (null band; m-smac ZETAV, 5-20 in/s recommended).
  double friction_full_speed = 0.25;  // m/s (about 10 in/s)
  double interface_tolerance = 1e-7;  // m, accuracy of each interface point on its ray
};

// Restitution fraction C(delta) = clamp(c0 - c1 delta + c2 delta^2, 0, 1), zero beyond the
// parabola's vertex delta = c1 / (2 c2).
double restitution_fraction(const Restitution& restitution, double max_crush);

// The crushable periphery of one vehicle in its own axes (x forward, y right).
struct Periphery {
  double cg_to_front = 0;      // m
  double cg_to_rear = 0;       // m
  double half_width = 0;       // m
  std::array<double, 4> kv{};  // N/m^2 per Side
  Restitution restitution;
  bool rigid = false;  // a fixed barrier: does not deform

  double spacing = 0;               // rad
  std::vector<double> undeformed;   // m, rho0 of each vector k at bearing k * spacing
  std::vector<Vec2> direction;      // unit vector of each vector k in vehicle axes
  std::vector<Side> vector_side;    // the side each vector k lands on
  std::vector<double> stiffness;    // N/m^2, Kv x obliquity of each vector k (see pressure_law)
  std::vector<double> deepest;      // m, shortest length reached (plastic crush)
  std::vector<double> free_length;  // m, surface position when unloaded (after restitution)

  int count() const { return static_cast<int>(undeformed.size()); }
  // Bearing of vector k in vehicle axes (rad, clockwise from +x).
  double bearing(int k) const { return spacing * k; }
  // Undeformed radius of the outline at any bearing (exact for the rectangle).
  double undeformed_radius(double bearing) const;
  // Side of the outline hit at this bearing.
  Side side_at(double bearing) const;
  // Free (unloaded) surface radius at a bearing, interpolated between vectors.
  double free_radius(double bearing) const;
  // Residual crush of vector k (m): undeformed minus free length.
  double residual_crush(int k) const { return undeformed[k] - free_length[k]; }
  // Records that vector k has been pushed to length s (plastic shortening, restitution update).
  void crush_to(int k, double s);
};

// Builds the periphery of a vehicle from its geometry and structure. `matching_depth` is the
// crush depth (m) at which Kv is matched to CRASH3 A, B for sides given only by those.
Periphery make_periphery(const Vehicle& vehicle, double spacing,
                         const std::array<double, 4>& matching_depth);

// Pressure (force per unit width, N/m) of a periphery along bearing `bearing` when its
// surface is pushed to radius s: loading on Kv (rho0 - s) below the deepest point reached,
// unloading on a line from the deepest point to the free surface (bilinear, ours: the energy
// returned per unit width is 1/2 Kv dmax^2 C, so the coefficient of restitution is sqrt(C)),
// zero beyond the free surface.
double contact_pressure(const Periphery& periphery, double bearing, double s);

// One interface point of a contact.
struct ContactPoint {
  Vec2 position{0, 0};        // m, earth
  Vec2 normal_force{0, 0};    // N, on vehicle a of the pair (b gets the negative)
  Vec2 friction_force{0, 0};  // N, on vehicle a
  double pressure = 0;        // N/m
};

// Total collision force on vehicle `a` of the pair from vehicle `b` during one step; `b` receives
// the negative at the same points.
struct PairForce {
  bool contact = false;
  Vec2 force_on_a{0, 0};   // N, earth frame
  double moment_on_a = 0;  // N m about a's CG, clockwise +
  double moment_on_b = 0;  // N m about b's CG
  int point_count = 0;     // interface points in `points`
};

// Reusable buffers of one sweep (the rays of one vehicle into the other).
struct SweepBuffers {
  std::vector<double> ray_length;      // interface position on each ray (m), < 0: none
  std::vector<double> tip_depth;       // how far each ray's free tip reaches into the other (m)
  std::vector<double> previous_root;   // the ray's interface position last step (warm start)
  std::vector<double> previous_shift;  // how far it moved in that step (m)
  std::vector<double> previous_slope;  // mismatch slope across its last bracket (N/m per m)
  std::vector<Vec2> ray_point;         // earth position of the interface point
  int first = 0;                       // the rays visited this step: first .. first + span - 1
  int span = 0;
  void reserve(int vectors);
};

// Reusable buffers so that the collision step does not allocate; kept per vehicle pair across
// steps.
struct CollisionWorkspace {
  SweepBuffers a;                    // rays of a into b
  SweepBuffers b;                    // rays of b into a
  std::vector<ContactPoint> points;  // interface points of both sweeps, forces on a
  void reserve(int vectors_a, int vectors_b);
};

// Computes the interface between the peripheries of a and b for their current states (found
// along the vectors of both, the force being the mean of the two estimates), the forces
// (pressure normal to the local interface plus Coulomb friction), and shortens the vectors of
// both peripheries plastically.
PairForce collide(const CollisionSettings& settings, const VehicleState& state_a, Periphery* a,
                  const VehicleState& state_b, Periphery* b, CollisionWorkspace* workspace);

// Lower bound on the distance (m) between the undeformed outline rectangles of two peripheries
// at the given CG positions and headings (separating-axis test); <= 0 when they overlap.
double outline_gap(const Periphery& a, const Vec2& position_a, double heading_a, const Periphery& b,
                   const Vec2& position_b, double heading_b);

// Outline of a periphery (free surface of every vector) in earth axes for a body's position and
// heading (in its own axes for the default state).
std::vector<Vec2> outline_points(const Periphery& periphery, const VehicleState& state);

// Residual crush depth (m) of the periphery, measured perpendicular to the undeformed side at a
// position along it (for front/rear, `along` is y, + right; for left/right, x, + forward), to
// the side's own deformed surface: the free surface of that side's vectors only, so that a
// station on a crushed corner does not read the adjacent side. Beyond the end of the side's
// deformed surface (drawn in by radial crush at a corner) it is the crush of the side's vector
// at that end. Never more than the side's deepest residual crush.
double residual_crush_at(const Periphery& periphery, Side side, double along);

}  // namespace smacfit
