// Tire forces: a saturating side-force function combined with the circumferential (braking,
// rolling-resistance) force through a friction circle, after the EDSMAC form of the SMAC tire
// (HVE EDSMAC/EDSMAC4 calculation-method manuals; design note A3).
//
// Pure functions of the tire's parameters and kinematics; no state.
#pragma once

namespace smacfit {

// Non-dimensional side-force function of the normalised slip beta = C_alpha * alpha / F_s,max:
//   f(beta) = beta - beta|beta|/3 + beta^3/27   for |beta| < 3,   sgn(beta) beyond.
// f(0) = 0, f'(0) = 1 (cornering stiffness at small slip), f(3) = 1, f'(3) = 0 (smooth
// saturation at the friction limit). Fiala form as used by EDSMAC.
double side_force_function(double beta);

// Default cornering stiffness of a passenger-car tire: 0.165 of the tire load per degree
// (Calspan "Extended Tire Testing", Tapia 1983, quoted by the m-smac input manual: 16-17 % of
// the load per degree). Returns N/rad for a load in N.
double default_cornering_stiffness(double tire_load);

struct TireInput {
  double load = 0;                   // N, vertical tire load Fz
  double friction = 0;               // tire-road friction coefficient at the contact point
  double cornering_stiffness = 0;    // N/rad
  double brake_fraction = 0;         // 0..1, braking force as a fraction of available friction
  double rolling_resistance = 0;     // fraction of the load
  double longitudinal_velocity = 0;  // m/s, wheel-centre velocity along the wheel heading
  double lateral_velocity = 0;       // m/s, across the wheel, + to the wheel's right
  // Friction null band (ours, see core/engine.md): no friction force may exceed the force that
  // would bring its own sliding velocity component to zero within one step. This is
  // stopping_gain * |velocity component|, with stopping_gain = (tire share of mass) / dt, kg/s.
  double stopping_gain = 0;
};

struct TireForce {
  double longitudinal = 0;  // N, along the wheel heading (+ forward)
  double lateral = 0;       // N, across the wheel (+ to the wheel's right)
  double slip_angle = 0;    // rad, atan2(lateral velocity, |longitudinal velocity|)
  double available = 0;     // N, friction-limited force mu * Fz
};

TireForce tire_force(const TireInput& input);

}  // namespace smacfit
