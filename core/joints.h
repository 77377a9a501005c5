// Velocity-level joints between planar rigid bodies: the hitch of an articulated vehicle (an
// exact point constraint), the articulation friction (a Coulomb angular constraint), and the
// impulsive constraints between interlocked structures (soft point and angular constraints
// with an impulse capacity). Design note B9 and C1; core/extensions.md.
//
// Each joint is solved as an impulse within the semi-implicit step, after the forces have
// changed the velocities and before the positions move (sequential impulses, as in Box2D):
// the impulse acts on the two bodies equal and opposite at one earth point (or as equal and
// opposite couples), so the pair's linear and angular momentum are unchanged by it exactly.
//
// Frame: SAE plane (core/planar.h). For a yaw rate r (clockwise +, Z down) the velocity of a
// material point at arm q from the CG is v + r perp(q), and the moment of a force F at arm q is
// cross(q, F).
#pragma once

#include <Eigen/Core>
#include <Eigen/LU>

#include "core/planar.h"
#include "core/scenario.h"

namespace smacfit {

// A body as a joint sees it: its state (none for ground) and its inverse mass and inertia, 0 for
// ground, a fixed object or a body at rest. A joint changes the velocity and yaw rate of the
// state, never its position or heading.
struct JointBody {
  VehicleState* state = nullptr;
  double inverse_mass = 0;     // 1/kg
  double inverse_inertia = 0;  // 1/(kg m^2)
  bool movable() const { return inverse_mass > 0; }
};

// Earth position of a point given in body axes.
Vec2 body_point(const JointBody& body, const Vec2& local);

// Earth velocity of the material point at earth position p.
Vec2 point_velocity(const JointBody& body, const Vec2& p);

// Applies `impulse` (N s) at earth point p to `a` and its negative at p to `b`.
void apply_point_impulse(const JointBody& a, const JointBody& b, const Vec2& p,
                         const Vec2& impulse);

// Applies the angular impulse (N m s) to `a` and its negative to `b`.
void apply_angular_impulse(const JointBody& a, const JointBody& b, double impulse);

// Effective mass matrix K of a point joint at earth point p: the change of the relative
// velocity of the two material points at p per unit impulse (dc = K P).
Eigen::Matrix2d point_mass_matrix(const JointBody& a, const JointBody& b, const Vec2& p);

// Softness of a spring-damper joint integrated implicitly over a step (the "soft step" of
// Box2D, ODE's CFM/ERP): with stiffness k and damping c, the step impulse P satisfies
//   P = -(K + gamma I)^-1 (c_rel + bias_rate d),  gamma = 1 / (dt (c + dt k)),
//   bias_rate = k / (c + dt k),
// which is the backward-Euler step of F = -k d - c d' and is stable for any k, c >= 0.
// A rigid joint (k infinite) has gamma = 0; its drift correction uses bias_rate = beta / dt.
struct Softness {
  double gamma = 0;      // 1 / (N s / m), added to K's diagonal
  double bias_rate = 0;  // 1/s, multiplies the separation
};
Softness spring_damper_softness(double stiffness, double damping, double dt);

}  // namespace smacfit
