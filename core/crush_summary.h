// The crush summary of one side of a periphery at the end of a run, as CRASH measures it:
// damaged width, offset and the residual profile C1..C6 (case-format conventions for C1 and D).
#pragma once

#include "core/collision.h"
#include "core/scenario.h"

namespace smacfit {

struct SideCrush;

// Crush summary of `side` of periphery `p` of a vehicle of this geometry.
SideCrush summarise_side(const Periphery& p, Side side, const Geometry& geometry);

}  // namespace smacfit
