// What the fitter may vary: the `fit` section of a case file, in SI units.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "core/units.h"

namespace smacfit {

// The quantities a fit may vary, as named in the case format.
enum class UnknownKind {
  Speed,                 // <vehicle>.speed
  Heading,               // <vehicle>.heading
  X,                     // <vehicle>.x
  Y,                     // <vehicle>.y
  Sideslip,              // <vehicle>.sideslip
  YawRate,               // <vehicle>.yaw_rate
  BrakeScale,            // <vehicle>.brake (scale of the vehicle's brake tables)
  Articulation,          // <vehicle>.articulation (a trailer's start articulation; ours)
  ArticulationRate,      // <vehicle>.articulation_rate (ours)
  SurfaceFriction,       // surface.friction
  InterVehicleFriction,  // inter_vehicle_friction
};

struct UnknownSpec {
  std::string name;  // as written, e.g. "V1.speed"
  UnknownKind kind = UnknownKind::Speed;
  int vehicle = -1;              // vehicle index for per-vehicle unknowns, else -1
  std::optional<double> min;     // SI, absolute
  std::optional<double> max;     // SI, absolute
  std::optional<double> within;  // SI, +- around the start value
};

// Dimension of the bounds of an unknown of this kind (for unit parsing).
Dimension unknown_dimension(UnknownKind kind);

// Splits "<vehicle>.<field>" or a global name into its kind; the vehicle id (if any) is returned
// in vehicle_id. nullopt when the name is not one of the case format's names.
std::optional<UnknownKind> parse_unknown_name(const std::string& name, std::string* vehicle_id);

// An input that is not fitted but uncertain: Monte Carlo draws it uniformly from [min, max].
struct UncertainInput {
  std::string name;  // surface.friction | inter_vehicle_friction | <vehicle>.stiffness
  enum class Kind {
    SurfaceFriction,
    InterVehicleFriction,
    StiffnessScale
  } kind = Kind::SurfaceFriction;
  int vehicle = -1;  // for <vehicle>.stiffness: a factor on all of its Kv, A and B
  double min = 0;
  double max = 0;
};

struct FitSpec {
  // Empty means the default: the start speed of every vehicle, 0 .. 60 m/s.
  std::vector<UnknownSpec> unknowns;
  std::string optimizer = "auto";
  int starts = 16;
  std::uint64_t random_seed = 1;
  std::vector<UncertainInput> uncertain;  // fit.uncertain (project extension)
};

}  // namespace smacfit
