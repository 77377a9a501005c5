#include "core/joints.h"

namespace smacfit {

Vec2 body_point(const JointBody& body, const Vec2& local) {
  return *body.position + Rotation(*body.heading).apply(local);
}

Vec2 point_velocity(const JointBody& body, const Vec2& p) {
  if (body.velocity == nullptr) return Vec2::Zero();
  return *body.velocity + *body.yaw_rate * perp(p - *body.position);
}

void apply_point_impulse(const JointBody& a, const JointBody& b, const Vec2& p,
                         const Vec2& impulse) {
  if (a.movable()) {
    *a.velocity += impulse * a.inverse_mass;
    *a.yaw_rate += cross(p - *a.position, impulse) * a.inverse_inertia;
  }
  if (b.movable()) {
    *b.velocity -= impulse * b.inverse_mass;
    *b.yaw_rate -= cross(p - *b.position, impulse) * b.inverse_inertia;
  }
}

void apply_angular_impulse(const JointBody& a, const JointBody& b, double impulse) {
  if (a.movable()) *a.yaw_rate += impulse * a.inverse_inertia;
  if (b.movable()) *b.yaw_rate -= impulse * b.inverse_inertia;
}

Eigen::Matrix2d point_mass_matrix(const JointBody& a, const JointBody& b, const Vec2& p) {
  Eigen::Matrix2d k = (a.inverse_mass + b.inverse_mass) * Eigen::Matrix2d::Identity();
  if (a.movable()) {
    const Vec2 n = perp(p - *a.position);
    k += a.inverse_inertia * n * n.transpose();
  }
  if (b.movable()) {
    const Vec2 n = perp(p - *b.position);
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
