// The tire data of one body as the engine uses it: wheel centres, static loads, cornering
// stiffness and friction per wheel, rolling resistance and the friction null band. Derived once
// from the Vehicle (or a trailer described as one, core/trailer.h) and updated by property
// changes (REREAD) during a run. The tire forces themselves are core/tire.h.
#pragma once

#include <array>
#include <cstddef>

#include "core/scenario.h"

namespace smacfit {

struct TireSet {
  std::array<Vec2, kWheelCount> offset;    // m, wheel centre in vehicle axes (x fwd, y right)
  std::array<double, kWheelCount> load{};  // N, static
  std::array<double, kWheelCount> cornering_stiffness{};  // N/rad
  std::array<double, kWheelCount> friction_multiplier{};
  double rolling_resistance = 0;
  std::array<double, kWheelCount> stopping_mass{};  // kg, friction null band (see prepare_tires)
  std::size_t next_change = 0;                      // index into Vehicle::changes
  int first_wheel = 0;  // 2 for a trailer: its "front axle" is the hitch and has no tires
};

// Sets the friction null band (stopping_mass) of the tires from first_wheel on for a body of
// this yaw inertia (kg m^2); see tire_set.cpp.
void set_stopping_band(double yaw_inertia, TireSet* tires);

// Tire data of a vehicle (or of a trailer described as a vehicle), with `hitch_load` (N) of a
// trailer resting on it at x = hitch_x (m) in its axes.
TireSet prepare_tires(const Vehicle& vehicle, double hitch_load = 0.0, double hitch_x = 0.0);

// Tire data of a trailer described as a vehicle (trailer_body): no tires at the hitch.
TireSet prepare_trailer_tires(const Vehicle& trailer);

// Applies a property change (REREAD) to the tires.
void apply_change(const PropertyChange& change, TireSet* tires);

}  // namespace smacfit
