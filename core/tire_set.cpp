#include "core/tire_set.h"

#include <algorithm>

#include "core/tire.h"

namespace smacfit {

namespace {

// Floor of the friction null band's scale (see set_stopping_band).
constexpr double kMinBandScale = 0.25;

}  // namespace

// Friction null band (TireInput::stopping_gain = stopping_mass / dt) of the tires from
// first_wheel on: no tire force may do more than remove its own contact velocity within one
// step. With the tire's share of the mass, m_i = Fz_i / g, the four capped forces together
// remove the CG velocity exactly (sum m_i = m; sum m_i x_i = sum m_i y_i = 0 for static loads),
// but they change the yaw rate by sum(m_i rho_i^2) / Iz times r, and that ratio exceeds 1 for
// most cars (about 1.4 for a mid-size car; above 2 for k = sqrt(Iz/m) below ~1.1 m): the yaw
// rate then jumps across zero at every step near rest and, above 2, chatters for ever above the
// rest threshold. Scaling all shares by min(1, Iz / sum(m_i rho_i^2)) keeps both the translation
// and the rotation from overshooting. The scale is floored at 1/4 (a radius of gyration below
// half the wheel distance from the CG, which no real vehicle has), so that an absurd inertia
// still diverges and is reported instead of being hidden behind an ever wider band.
void set_stopping_band(double yaw_inertia, TireSet* tires) {
  double rotational_mass = 0;  // kg m^2
  for (int w = tires->first_wheel; w < kWheelCount; ++w) {
    rotational_mass += tires->load[w] / kGravity * tires->offset[w].squaredNorm();
  }
  const double band_scale =
      rotational_mass > yaw_inertia ? std::max(kMinBandScale, yaw_inertia / rotational_mass) : 1.0;
  for (int w = tires->first_wheel; w < kWheelCount; ++w) {
    tires->stopping_mass[w] = tires->load[w] / kGravity * band_scale;
  }
}

// Tire data of a vehicle (or of a trailer described as a vehicle, see trailer_body()), with
// `hitch_load` (N) of a trailer resting on it at x = hitch_x in its axes.
TireSet prepare_tires(const Vehicle& vehicle, double hitch_load, double hitch_x) {
  const Geometry& g = vehicle.geometry;
  const double a = g.cg_to_front_axle;
  const double b = g.cg_to_rear_axle();
  TireSet tires;
  tires.offset[static_cast<int>(Wheel::LF)] = {a, -0.5 * g.track_front};
  tires.offset[static_cast<int>(Wheel::RF)] = {a, 0.5 * g.track_front};
  tires.offset[static_cast<int>(Wheel::LR)] = {-b, -0.5 * g.track_rear};
  tires.offset[static_cast<int>(Wheel::RR)] = {-b, 0.5 * g.track_rear};
  // Static loads by moments about the axles: the front axle carries (W b + N_h (x_h + b)) / L,
  // the rear axle (W a + N_h (a - x_h)) / L; each tire half of its axle (W b / 2L, W a / 2L
  // without a hitch load).
  const double weight = vehicle.mass * kGravity;
  const double front_axle = (weight * b + hitch_load * (hitch_x + b)) / g.wheelbase;
  const double rear_axle = (weight * a + hitch_load * (a - hitch_x)) / g.wheelbase;
  for (int w = 0; w < kWheelCount; ++w) {
    tires.load[w] = 0.5 * (is_front(w) ? front_axle : rear_axle);
    tires.cornering_stiffness[w] =
        vehicle.tires.cornering_stiffness[w].value_or(default_cornering_stiffness(tires.load[w]));
    tires.friction_multiplier[w] = vehicle.tires.friction_multiplier[w];
  }
  tires.rolling_resistance = vehicle.tires.rolling_resistance;
  set_stopping_band(vehicle.yaw_inertia, &tires);
  return tires;
}

// Tire data of a trailer: the axle carries W2 x_h / (x_h - x_axle), the hitch the rest.
TireSet prepare_trailer_tires(const Vehicle& trailer) {
  TireSet tires = prepare_tires(trailer);
  for (int w = 0; w < 2; ++w) {
    tires.load[w] = 0.0;
    tires.cornering_stiffness[w] = 0.0;
    tires.stopping_mass[w] = 0.0;
  }
  tires.first_wheel = 2;
  set_stopping_band(trailer.yaw_inertia, &tires);  // over the axle's two tires
  return tires;
}

void apply_change(const PropertyChange& change, TireSet* tires) {
  for (int w = 0; w < kWheelCount; ++w) {
    if (change.friction_multiplier[w])
      tires->friction_multiplier[w] = *change.friction_multiplier[w];
    if (change.cornering_stiffness[w])
      tires->cornering_stiffness[w] = *change.cornering_stiffness[w];
  }
  if (change.rolling_resistance) tires->rolling_resistance = *change.rolling_resistance;
}

}  // namespace smacfit
