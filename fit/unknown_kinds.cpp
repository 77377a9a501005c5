#include "fit/unknown_kinds.h"

#include <array>

#include "core/scenario.h"
#include "fit/edr.h"
#include "fit/parameters.h"

namespace smacfit {

namespace {

// A field of a vehicle's start state, read and set.
template <double StartState::*field>
double start_value(const Scenario& scenario, int vehicle) {
  return scenario.start[vehicle].*field;
}
template <double StartState::*field>
void set_start(Scenario* scenario, int vehicle, double value) {
  scenario->start[vehicle].*field = value;
}

double one(const Scenario& /*scenario*/, int /*vehicle*/) { return 1.0; }
double zero(const Scenario& /*scenario*/, int /*vehicle*/) { return 0.0; }

void reset_brake_tables(const Scenario& base, int vehicle, Scenario* target) {
  const Vehicle& from = base.vehicles[vehicle];
  Vehicle& to = target->vehicles[vehicle];
  to.controls.brake = from.controls.brake;
  if (from.trailer) to.trailer->brake = from.trailer->brake;
}

void reset_steer_table(const Scenario& base, int vehicle, Scenario* target) {
  target->vehicles[vehicle].controls.steer = base.vehicles[vehicle].controls.steer;
}

void reset_structure(const Scenario& base, int vehicle, Scenario* target) {
  if (base.vehicles[vehicle].structure) {
    *target->vehicles[vehicle].structure = *base.vehicles[vehicle].structure;
  }
}

void reset_every_structure(const Scenario& base, int /*vehicle*/, Scenario* target) {
  for (std::size_t v = 0; v < base.vehicles.size(); ++v) {
    const Vehicle& from = base.vehicles[v];
    Vehicle& to = target->vehicles[v];
    if (from.structure) *to.structure = *from.structure;
    if (from.trailer && from.trailer->structure) {
      *to.trailer->structure = *from.trailer->structure;
    }
  }
}

void scale_brake_tables(Scenario* scenario, int vehicle, double factor) {
  for (TimeTable& table : scenario->vehicles[vehicle].controls.brake) {
    for (double& value : table.values) value *= factor;
  }
}

void apply_stiffness(Scenario* scenario, int vehicle, double factor) {
  if (auto& structure = scenario->vehicles[vehicle].structure) scale_stiffness(&*structure, factor);
}

void apply_restitution(Scenario* scenario, int /*vehicle*/, double factor) {
  for (Vehicle& vehicle : scenario->vehicles) {
    for (Structure* structure :
         {vehicle.structure ? &*vehicle.structure : nullptr,
          vehicle.trailer && vehicle.trailer->structure ? &*vehicle.trailer->structure : nullptr}) {
      if (structure != nullptr) scale_restitution(structure, factor);
    }
  }
}

constexpr double kDeg = kDegToRad;

// The table, in the order of UnknownKind. Scales and default ranges: fit/fit.md, "What is
// varied"; default priors: "Priors and nuisance parameters" and "EDR evidence".
constexpr std::array<UnknownKindInfo, 20> kKinds = {{
    {.kind = UnknownKind::Speed,
     .name = "speed",
     .per_vehicle = true,
     .dimension = Dimension::Speed,
     .scale = 1.0,
     .bounds = DefaultBounds::Absolute,
     .lower = 0.0,
     .upper = 60.0,
     .model_part = ModelPart::StartStates,
     .case_value = start_value<&StartState::speed>,
     .apply = set_start<&StartState::speed>},
    {.kind = UnknownKind::Heading,
     .name = "heading",
     .per_vehicle = true,
     .dimension = Dimension::Angle,
     .scale = 1.0 * kDeg,
     .half_width = 10.0 * kDeg,
     .model_part = ModelPart::StartStates,
     .case_value = start_value<&StartState::heading>,
     .apply = set_start<&StartState::heading>},
    {.kind = UnknownKind::X,
     .name = "x",
     .per_vehicle = true,
     .dimension = Dimension::Length,
     .scale = 0.1,
     .half_width = 1.0,
     .model_part = ModelPart::StartStates,
     .case_value = start_value<&StartState::x>,
     .apply = set_start<&StartState::x>},
    {.kind = UnknownKind::Y,
     .name = "y",
     .per_vehicle = true,
     .dimension = Dimension::Length,
     .scale = 0.1,
     .half_width = 1.0,
     .model_part = ModelPart::StartStates,
     .case_value = start_value<&StartState::y>,
     .apply = set_start<&StartState::y>},
    {.kind = UnknownKind::Sideslip,
     .name = "sideslip",
     .per_vehicle = true,
     .dimension = Dimension::Angle,
     .scale = 1.0 * kDeg,
     .half_width = 20.0 * kDeg,
     .model_part = ModelPart::StartStates,
     .case_value = start_value<&StartState::sideslip>,
     .apply = set_start<&StartState::sideslip>},
    {.kind = UnknownKind::YawRate,
     .name = "yaw_rate",
     .per_vehicle = true,
     .dimension = Dimension::AngularRate,
     .scale = 5.0 * kDeg,
     .half_width = 90.0 * kDeg,
     .model_part = ModelPart::StartStates,
     .case_value = start_value<&StartState::yaw_rate>,
     .apply = set_start<&StartState::yaw_rate>},
    {.kind = UnknownKind::BrakeScale,
     .name = "brake",
     .per_vehicle = true,
     .dimension = Dimension::Dimensionless,
     .scale = 0.05,
     .bounds = DefaultBounds::Absolute,
     .lower = 0.0,
     .upper = 1.0,
     .case_value = one,
     .apply = scale_brake_tables,
     .reset = reset_brake_tables},
    {.kind = UnknownKind::Articulation,
     .name = "articulation",
     .per_vehicle = true,
     .dimension = Dimension::Angle,
     .scale = 1.0 * kDeg,
     .half_width = 20.0 * kDeg,
     .model_part = ModelPart::StartStates,
     .case_value = start_value<&StartState::articulation>,
     .apply = set_start<&StartState::articulation>},
    {.kind = UnknownKind::ArticulationRate,
     .name = "articulation_rate",
     .per_vehicle = true,
     .dimension = Dimension::AngularRate,
     .scale = 2.0 * kDeg,
     .half_width = 30.0 * kDeg,
     .model_part = ModelPart::StartStates,
     .case_value = start_value<&StartState::articulation_rate>,
     .apply = set_start<&StartState::articulation_rate>},
    {.kind = UnknownKind::SurfaceFriction,
     .name = "surface.friction",
     .dimension = Dimension::Dimensionless,
     .scale = 0.02,
     .bounds = DefaultBounds::Absolute,
     .lower = 0.1,
     .upper = 1.2,
     .bounds_with_prior = std::pair{kMinSurfaceFriction, kMaxSurfaceFriction},
     .model_input = true,
     .moves = kMovesRunOut,
     .case_value = [](const Scenario& s, int) { return s.surface.friction; },
     .default_prior_sd = [](const Scenario& s,
                            int) { return kSurfaceFrictionRelativeSd * s.surface.friction; },
     .apply = [](Scenario* s, int, double value) { s->surface.friction = value; }},
    {.kind = UnknownKind::InterVehicleFriction,
     .name = "inter_vehicle_friction",
     .dimension = Dimension::Dimensionless,
     .scale = 0.02,
     .bounds = DefaultBounds::Absolute,
     .lower = 0.0,
     .upper = 1.0,
     .model_input = true,
     .model_part = ModelPart::Collisions,
     .moves = kMovesCrush | kMovesImpact | kMovesRunOut,
     .decides_regime = true,
     .case_value = [](const Scenario& s, int) { return s.simulation.inter_vehicle_friction; },
     .default_prior_sd = [](const Scenario&, int) { return kInterVehicleFrictionSd; },
     .apply = [](Scenario* s, int, double value) { s->simulation.inter_vehicle_friction = value; }},
    {.kind = UnknownKind::StiffnessScale,
     .name = "stiffness",
     .per_vehicle = true,
     .dimension = Dimension::Dimensionless,
     .scale = 0.05,
     .bounds = DefaultBounds::Absolute,
     .lower = 0.2,
     .upper = 5.0,
     .factor = true,
     .model_input = true,
     .model_part = ModelPart::Collisions,
     .moves = kMovesCrush | kMovesImpact | kMovesRunOut,
     .case_value = one,
     .default_prior_sd = [](const Scenario&, int) { return kStiffnessLogSd; },
     .apply = apply_stiffness,
     .reset = reset_structure},
    {.kind = UnknownKind::RestitutionScale,
     .name = "restitution",
     .dimension = Dimension::Dimensionless,
     .scale = 0.05,
     .bounds = DefaultBounds::Absolute,
     .lower = 0.2,
     .upper = 5.0,
     .factor = true,
     .model_input = true,
     .model_part = ModelPart::Collisions,
     .moves = kMovesCrush | kMovesImpact | kMovesRunOut,
     .decides_regime = true,
     .case_value = one,
     .default_prior_sd = [](const Scenario&, int) { return kRestitutionLogSd; },
     .apply = apply_restitution,
     .reset = reset_every_structure},
    {.kind = UnknownKind::BrakeTime,
     .name = "brake_time",
     .per_vehicle = true,
     .dimension = Dimension::Time,
     .scale = 0.02,
     .half_width = 1.0,  // +- 1 s around the tables as written
     .model_part = ModelPart::TrailerBodies,
     .case_value = zero,
     .apply = [](Scenario* s, int v, double shift) { shift_brake_tables(&s->vehicles[v], shift); },
     .reset = reset_brake_tables},
    {.kind = UnknownKind::SteerScale,
     .name = "steer",
     .per_vehicle = true,
     .dimension = Dimension::Dimensionless,
     .scale = 0.05,
     .bounds = DefaultBounds::Absolute,
     .lower = 0.0,
     .upper = 3.0,
     .case_value = one,
     .apply =
         [](Scenario* s, int v, double factor) {
           for (double& value : s->vehicles[v].controls.steer.values) value *= factor;
         },
     .reset = reset_steer_table},
    {.kind = UnknownKind::SteerTime,
     .name = "steer_time",
     .per_vehicle = true,
     .dimension = Dimension::Time,
     .scale = 0.02,
     .half_width = 1.0,
     .case_value = zero,
     .apply = [](Scenario* s, int v,
                 double shift) { shift_table(&s->vehicles[v].controls.steer, shift); },
     .reset = reset_steer_table},
    {.kind = UnknownKind::EdrTimeZero,
     .name = "edr_time_zero",
     .per_vehicle = true,
     .dimension = Dimension::Time,
     .scale = 0.001,
     .bounds = DefaultBounds::EdrWindow,
     .edr_nuisance = true,
     .case_value = zero},
    {.kind = UnknownKind::EdrScale,
     .name = "edr_scale",
     .per_vehicle = true,
     .dimension = Dimension::Dimensionless,
     .scale = 0.02,
     .bounds = DefaultBounds::Absolute,
     .lower = 0.2,
     .upper = 5.0,
     .factor = true,
     .model_input = true,
     .edr_nuisance = true,
     .case_value = one,
     .default_prior_sd = [](const Scenario&, int) { return kEdrScaleLogSd; }},
    {.kind = UnknownKind::EdrSpeedScale,
     .name = "edr_speed_scale",
     .per_vehicle = true,
     .dimension = Dimension::Dimensionless,
     .scale = 0.02,
     .bounds = DefaultBounds::Absolute,
     .lower = 0.2,
     .upper = 5.0,
     .factor = true,
     .model_input = true,
     .edr_nuisance = true,
     .case_value = one,
     .default_prior_sd = [](const Scenario& s,
                            int v) { return speed_scale_log_sd(*edr_of(s, v)); }},
    {.kind = UnknownKind::BrakingDeceleration,
     .name = "braking_deceleration",
     .per_vehicle = true,
     .dimension = Dimension::Dimensionless,
     .scale = 0.02,
     .bounds = DefaultBounds::UpToFriction,
     .lower = kMinBrakingDeceleration,
     .edr_nuisance = true,
     .case_value = [](const Scenario& s,
                      int) { return kBrakingDecelerationFraction * s.surface.friction; },
     .default_prior_sd = [](const Scenario& s,
                            int) { return kBrakingDecelerationRelativeSd * s.surface.friction; }},
}};

constexpr bool in_enum_order() {
  for (std::size_t i = 0; i < kKinds.size(); ++i) {
    if (static_cast<std::size_t>(kKinds[i].kind) != i) return false;
  }
  return true;
}
static_assert(in_enum_order(), "kKinds is indexed by UnknownKind");

}  // namespace

std::span<const UnknownKindInfo> unknown_kinds() { return kKinds; }

const UnknownKindInfo& unknown_kind(UnknownKind kind) {
  return kKinds[static_cast<std::size_t>(kind)];
}

std::optional<UnknownKind> parse_unknown_name(const std::string& name, std::string* vehicle_id) {
  if (vehicle_id != nullptr) vehicle_id->clear();
  for (const UnknownKindInfo& info : kKinds) {
    if (!info.per_vehicle && name == info.name) return info.kind;
  }
  // "<vehicle>.<field>": the field follows the last dot, so vehicle ids may contain dots.
  const std::size_t dot = name.rfind('.');
  if (dot == std::string::npos || dot == 0) return std::nullopt;
  const std::string_view field = std::string_view(name).substr(dot + 1);
  for (const UnknownKindInfo& info : kKinds) {
    if (info.per_vehicle && field == info.name) {
      if (vehicle_id != nullptr) *vehicle_id = name.substr(0, dot);
      return info.kind;
    }
  }
  return std::nullopt;
}

std::string unknown_names_text() {
  std::string text;
  for (const UnknownKindInfo& info : kKinds) {
    if (!info.per_vehicle) continue;
    text += (text.empty() ? "<vehicle>." : ", .") + std::string(info.name);
  }
  std::string last;
  for (const UnknownKindInfo& info : kKinds) {
    if (info.per_vehicle) continue;
    if (!last.empty()) text += ", " + last;
    last = info.name;
  }
  return text + " or " + last;
}

void apply_unknown(UnknownKind kind, int vehicle, double value, Scenario* scenario) {
  if (const auto apply = unknown_kind(kind).apply) apply(scenario, vehicle, value);
}

Dimension unknown_dimension(UnknownKind kind) { return unknown_kind(kind).dimension; }
bool is_factor(UnknownKind kind) { return unknown_kind(kind).factor; }
bool is_edr_nuisance(UnknownKind kind) { return unknown_kind(kind).edr_nuisance; }
bool is_model_input(UnknownKind kind) { return unknown_kind(kind).model_input; }

}  // namespace smacfit
