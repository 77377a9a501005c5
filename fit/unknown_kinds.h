// The kinds of unknown a fit may vary, in one table (fit/fit.md, "What is varied"): per kind its
// name in the case file, its dimension, its scale and default range, its default prior where it
// is a default nuisance parameter, how it is read from and written into a Scenario, and which
// parts of a run's model it changes. The case reader, the parameter set, the Monte Carlo draws
// of fit.uncertain and the reports all look kinds up here.
#pragma once

#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <utility>

#include "core/units.h"

namespace smacfit {

struct Scenario;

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
  StiffnessScale,        // <vehicle>.stiffness: a factor on all of its Kv, A and B (ours)
  RestitutionScale,      // restitution: a factor on every vehicle's restitution parabola (ours)
  BrakeTime,             // <vehicle>.brake_time: a shift (s) of the brake tables' times (ours)
  SteerScale,            // <vehicle>.steer: a factor on the steer table's angles (ours)
  SteerTime,             // <vehicle>.steer_time: a shift (s) of the steer table's times (ours)
  // The event data recorder's nuisance parameters (fit/fit.md, "EDR evidence"); they change the
  // comparison with the record, not the simulation:
  EdrTimeZero,          // <vehicle>.edr_time_zero: recorder time zero minus first contact (s)
  EdrScale,             // <vehicle>.edr_scale: the recorder's gain on its delta-V pulse
  EdrSpeedScale,        // <vehicle>.edr_speed_scale: its calibration factor on pre-crash speeds
  BrakingDeceleration,  // <vehicle>.braking_deceleration: before contact, brake on (in g)
};

// The default bounds of an unknown whose fit section gives neither min/max nor within (ours,
// fit/fit.md): wide enough for any passenger-car reconstruction, narrow enough that the
// optimiser's box is not mostly unphysical.
enum class DefaultBounds {
  AroundStart,  // the case's own value +- half_width
  Absolute,     // [lower, upper], the kind's natural limits
  EdrWindow,    // the vehicle's EDR record's time_zero window
  UpToFriction  // [lower, max(lower, the road friction)]: no tyre brakes harder than mu g
};

// The parts of a run's model (core/sim_model.h, ModelRefresh) an unknown of the kind changes.
enum class ModelPart {
  None,           // read by the run from the scenario, or compared with the record only
  StartStates,    // the bodies' start states
  TrailerBodies,  // a trailer's brake tables move with its vehicle's
  Collisions      // structures, restitution, the inter-vehicle friction
};

// The evidence (core/scenario.h, Evidence) whose simulated values a model input moves, as a set
// of these bits: a model input with a default prior is a default nuisance parameter of every
// case with evidence it moves (fit/fit.md, "Priors and nuisance parameters").
enum EvidenceMoved : unsigned {
  kMovesNoEvidence = 0,
  kMovesCrush = 1u << 0,   // the residual crush profiles
  kMovesImpact = 1u << 1,  // departures, delta-V, EDR records: the collision's impulse and pulse
  kMovesRunOut = 1u << 2,  // rest, positions, marks: the motion after the collision to rest
};

struct UnknownKindInfo {
  UnknownKind kind;
  // In the case file: the field after "<vehicle>." for a per-vehicle kind, else the whole name.
  std::string_view name;
  bool per_vehicle = false;
  Dimension dimension;  // of its value, bounds and prior (units of the case file and reports)
  // Typical size of a meaningful change (SI): scales the problem for the optimisers and sets
  // the finite-difference steps (fit/fit.md, the table of "What is varied").
  double scale;
  DefaultBounds bounds = DefaultBounds::AroundStart;
  double half_width = 0;  // SI, for AroundStart
  double lower = 0;       // SI, for Absolute and UpToFriction
  double upper = 0;       // SI, for Absolute
  // The bounds of an unknown with a prior and no bounds of its own, before the prior's reach
  // narrows them, where they differ from the default ones (a road friction keeps only its
  // physical limits, so that a measured friction outside 0.1 .. 1.2 stays inside).
  std::optional<std::pair<double, double>> bounds_with_prior = std::nullopt;
  // A dimensionless factor on a model input (stiffness, restitution, a recorder's gain): its
  // prior is log-normal and its nominal value is 1.
  bool factor = false;
  // An input of the model rather than of the event (a friction or a factor): with a prior it
  // is a nuisance parameter.
  bool model_input = false;
  // It changes only the comparison with an EDR record, not the simulation.
  bool edr_nuisance = false;
  ModelPart model_part = ModelPart::None;
  // The evidence it moves, as a default nuisance parameter (EvidenceMoved bits).
  unsigned moves = kMovesNoEvidence;
  // It decides the collision's regime (the structures locked together or sliding along each
  // other, as in a sideswipe): with a prior, half of the global stage's quasi-random starts draw
  // it from its prior instead of holding it at the prior's mean (fit/fit.md, the search).
  bool decides_regime = false;
  // The case's own value (the start of the search, the default mean of a prior), SI.
  double (*case_value)(const Scenario& scenario, int vehicle) = nullptr;
  // The sd of its default prior as a default nuisance parameter (fit/fit.md, "Priors and
  // nuisance parameters"); nullptr: not one, or uniform over its range.
  double (*default_prior_sd)(const Scenario& scenario, int vehicle) = nullptr;
  // Writes `value` (SI) into the scenario; nullptr: compared with the record only
  // (fit/edr.cpp).
  void (*apply)(Scenario* scenario, int vehicle, double value) = nullptr;
  // Resets the fields `apply` changes by scaling or shifting them to their values in `base`;
  // nullptr: `apply` sets its field outright.
  void (*reset)(const Scenario& base, int vehicle, Scenario* target) = nullptr;
};

// Every kind, in the order of UnknownKind.
std::span<const UnknownKindInfo> unknown_kinds();
// The entry of one kind.
const UnknownKindInfo& unknown_kind(UnknownKind kind);

// Splits "<vehicle>.<field>" or a global name into its kind; the vehicle id (if any) is returned
// in vehicle_id. nullopt when the name is not one of the case format's names.
std::optional<UnknownKind> parse_unknown_name(const std::string& name, std::string* vehicle_id);
// The names the case format accepts, for a message: "<vehicle>.speed, .heading, ... or
// restitution".
std::string unknown_names_text();

// Sets an unknown of this kind (of `vehicle`, -1 for a global one) to `value` (SI) in
// `scenario`: the one place a kind is applied, for the fit's unknowns and the inputs Monte Carlo
// draws alike.
void apply_unknown(UnknownKind kind, int vehicle, double value, Scenario* scenario);

// Shorthands of the table's columns.
Dimension unknown_dimension(UnknownKind kind);
bool is_factor(UnknownKind kind);
bool is_edr_nuisance(UnknownKind kind);
bool is_model_input(UnknownKind kind);

}  // namespace smacfit
