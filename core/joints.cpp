#include "core/joints.h"

namespace smacfit {

Vec2 body_point(const JointBody& body, const Vec2& local) {
  return body.state->position + Rotation(body.state->heading).apply(local);
}

Vec2 point_velocity(const JointBody& body, const Vec2& p) {
  if (body.state == nullptr) return Vec2::Zero();
  return body.state->point_velocity(p);
}

void apply_point_impulse(const JointBody& a, const JointBody& b, const Vec2& p,
                         const Vec2& impulse) {
  if (a.movable()) {
    a.state->velocity += impulse * a.inverse_mass;
    a.state->yaw_rate += cross(p - a.state->position, impulse) * a.inverse_inertia;
  }
  if (b.movable()) {
    b.state->velocity -= impulse * b.inverse_mass;
    b.state->yaw_rate -= cross(p - b.state->position, impulse) * b.inverse_inertia;
  }
}

void apply_angular_impulse(const JointBody& a, const JointBody& b, double impulse) {
  if (a.movable()) a.state->yaw_rate += impulse * a.inverse_inertia;
  if (b.movable()) b.state->yaw_rate -= impulse * b.inverse_inertia;
}

Eigen::Matrix2d point_mass_matrix(const JointBody& a, const JointBody& b, const Vec2& p) {
  Eigen::Matrix2d k = (a.inverse_mass + b.inverse_mass) * Eigen::Matrix2d::Identity();
  if (a.movable()) {
    const Vec2 n = perp(p - a.state->position);
    k += a.inverse_inertia * n * n.transpose();
  }
  if (b.movable()) {
    const Vec2 n = perp(p - b.state->position);
    k += b.inverse_inertia * n * n.transpose();
  }
  return k;
}

Softness spring_damper_softness(double stiffness, double damping, double dt) {
  const double resistance = damping + dt * stiffness;  // N s/m
  if (!(resistance > 0)) return {};
  return {1.0 / (dt * resistance), stiffness / resistance};
}

}  // namespace smacfit
