// An articulated vehicle's trailer as a body of its own (SMAC-87 tractor-semitrailer option;
// core/extensions.md): described as a vehicle so that the tire, periphery and crush code serves
// it too, and the load it puts on the hitch.
#pragma once

#include "core/scenario.h"

namespace smacfit {

// The trailer of `vehicle` (which must have one) as a vehicle: its "front axle" is the hitch
// (no tires there), its rear axle the trailer axle, its rear wheels LR, RR the trailer's LT, RT.
Vehicle trailer_body(const Vehicle& vehicle);

// Vertical load (N) the trailer puts on the hitch.
double hitch_load(const Trailer& trailer);

}  // namespace smacfit
