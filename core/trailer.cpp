#include "core/trailer.h"

namespace smacfit {

// A trailer described as a vehicle so that the tire, periphery and crush code serves it too:
// its "front axle" is the hitch (no tires there), its rear axle the trailer axle, and its
// rear wheels LR, RR are the trailer's LT, RT.
Vehicle trailer_body(const Vehicle& vehicle) {
  const Trailer& trailer = *vehicle.trailer;
  Vehicle body;
  body.id = vehicle.id + " trailer";
  body.description = trailer.description;
  body.mass = trailer.mass;
  body.yaw_inertia = trailer.yaw_inertia;
  Geometry& g = body.geometry;
  g.length = trailer.length;
  g.width = trailer.width;
  g.cg_to_front = trailer.cg_to_front;
  g.wheelbase = trailer.hitch_x - trailer.axle_x;
  g.cg_to_front_axle = trailer.hitch_x;
  g.track_front = trailer.track;
  g.track_rear = trailer.track;
  for (int k = 0; k < 2; ++k) {
    const int w = k == 0 ? static_cast<int>(Wheel::LR) : static_cast<int>(Wheel::RR);
    body.tires.cornering_stiffness[w] = trailer.cornering_stiffness[k];
    body.tires.friction_multiplier[w] = trailer.friction_multiplier[k];
    body.controls.brake[w] = trailer.brake[k];
  }
  body.tires.rolling_resistance = vehicle.tires.rolling_resistance;  // the combination's tires
  body.structure = trailer.structure;
  return body;
}

// Vertical load (N) a trailer puts on the hitch: its weight times the share of the distance
// from the CG to the axle over the distance from the hitch to the axle.
double hitch_load(const Trailer& trailer) {
  return trailer.mass * kGravity * (-trailer.axle_x) / (trailer.hitch_x - trailer.axle_x);
}

}  // namespace smacfit
