// Planar rigid-body kinematics, written once for the whole engine: the frame, the rotation
// between vehicle and earth axes (like Box2D's b2Rot), the velocity of a material point, the
// moment of a force, and the state of a body.
//
// Frame: SAE, as in SMAC and CRASH3. Earth X and Y lie in the road plane and Z points down, so
// seen from above Y is 90 deg clockwise from X. Vehicle (body) axes: x forward, y to the right,
// z down. A heading psi is the angle from earth X to the vehicle's x axis, positive clockwise
// seen from above; yaw rates and moments about z are positive clockwise too.
//
// With c = cos(psi), s = sin(psi), a vector v in vehicle axes is, in earth axes,
//   R(psi) v = (c v_x - s v_y, s v_x + c v_y)                          (Rotation::apply)
// and an earth vector w is, in vehicle axes,
//   R(psi)^T w = (c w_x + s w_y, -s w_x + c w_y)                       (Rotation::apply_inverse).
// For a yaw rate r (about +z) the velocity of a material point at arm q from the CG is
// v + r perp(q), perp(q) = (-q_y, q_x), and the moment of a force F at arm q is
// cross(q, F) = q_x F_y - q_y F_x.
//
// Results are reproduced bit for bit (the build forbids fused multiply-add contraction), so each
// function is the one expression the engine computes; rewriting one (another order of the
// products or sums) changes the results in the last bits.
#pragma once

#include <Eigen/Core>
#include <cmath>

namespace smacfit {

using Vec2 = Eigen::Vector2d;

// The rotation by an angle (rad, clockwise seen from above), held as its cosine and sine.
struct Rotation {
  double cosine = 1.0;  // the identity by default
  double sine = 0.0;

  Rotation() = default;
  explicit Rotation(double angle) : cosine(std::cos(angle)), sine(std::sin(angle)) {}

  // Vehicle axes -> earth axes, for a rotation by the vehicle's heading.
  Vec2 apply(const Vec2& v) const {
    return {cosine * v.x() - sine * v.y(), sine * v.x() + cosine * v.y()};
  }
  // Earth axes -> vehicle axes.
  Vec2 apply_inverse(const Vec2& v) const {
    return {cosine * v.x() + sine * v.y(), -sine * v.x() + cosine * v.y()};
  }
  // The rotated x axis: the vehicle's forward unit vector in earth axes, or the unit vector at
  // the angle.
  Vec2 forward() const { return {cosine, sine}; }
  // The rotated y axis: the vehicle's rightward unit vector in earth axes.
  Vec2 right() const { return {-sine, cosine}; }
};

// The vector turned by 90 deg clockwise seen from above: the velocity of a point at arm q per
// unit yaw rate.
inline Vec2 perp(const Vec2& q) { return {-q.y(), q.x()}; }

// z component of a x b (> 0 when b is clockwise from a): the moment of a force b at arm a.
inline double cross(const Vec2& a, const Vec2& b) { return a.x() * b.y() - a.y() * b.x(); }

// The planar state of a rigid body (a vehicle, a trailer, a fixed object): the one state the
// engine integrates, the collision model and the joints read, and the results report.
struct VehicleState {
  Vec2 position{0, 0};  // m, earth X, Y of the CG
  double heading = 0;   // rad, cumulative (never wrapped)
  Vec2 velocity{0, 0};  // m/s, earth-frame CG velocity
  double yaw_rate = 0;  // rad/s, + clockwise seen from above

  // Velocity in vehicle axes: u forward, v to the right (m/s).
  double forward_velocity() const { return Rotation(heading).apply_inverse(velocity).x(); }
  double lateral_velocity() const { return Rotation(heading).apply_inverse(velocity).y(); }
  double speed() const { return velocity.norm(); }
  // Earth velocity (m/s) of the material point at earth position p: v + r perp(p - CG).
  Vec2 point_velocity(const Vec2& p) const { return velocity + yaw_rate * perp(p - position); }
};

}  // namespace smacfit
