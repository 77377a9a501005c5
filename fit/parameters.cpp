#include "fit/parameters.h"

#include <algorithm>
#include <cmath>
#include <sstream>

namespace smacfit {

namespace {

// Default search ranges where the fit section gives neither min/max nor within (ours,
// docs/fit.md): wide enough for any passenger-car reconstruction, narrow enough that the
// optimiser's box is not mostly unphysical.
struct DefaultRange {
  double half_width;  // +- around the start value, SI
  double scale;       // SI
};

DefaultRange default_range(UnknownKind kind) {
  switch (kind) {
    case UnknownKind::Speed:
      return {0.0, 1.0};  // absolute 0 .. 60 m/s, see below
    case UnknownKind::Heading:
      return {10.0 * kDegToRad, 1.0 * kDegToRad};
    case UnknownKind::X:
    case UnknownKind::Y:
      return {1.0, 0.1};
    case UnknownKind::Sideslip:
      return {20.0 * kDegToRad, 1.0 * kDegToRad};
    case UnknownKind::YawRate:
      return {90.0 * kDegToRad, 5.0 * kDegToRad};
    case UnknownKind::Articulation:
      return {20.0 * kDegToRad, 1.0 * kDegToRad};
    case UnknownKind::ArticulationRate:
      return {30.0 * kDegToRad, 2.0 * kDegToRad};
    case UnknownKind::BrakeScale:
      return {0.0, 0.05};  // absolute 0 .. 1
    case UnknownKind::SurfaceFriction:
      return {0.0, 0.02};  // absolute 0.1 .. 1.2
    case UnknownKind::InterVehicleFriction:
      return {0.0, 0.02};  // absolute 0 .. 1
  }
  return {1.0, 1.0};
}

double current_value(const Scenario& scenario, const UnknownSpec& spec) {
  const StartState* start = spec.vehicle >= 0 ? &scenario.start[spec.vehicle] : nullptr;
  switch (spec.kind) {
    case UnknownKind::Speed:
      return start->speed;
    case UnknownKind::Heading:
      return start->heading;
    case UnknownKind::X:
      return start->x;
    case UnknownKind::Y:
      return start->y;
    case UnknownKind::Sideslip:
      return start->sideslip;
    case UnknownKind::YawRate:
      return start->yaw_rate;
    case UnknownKind::Articulation:
      return start->articulation;
    case UnknownKind::ArticulationRate:
      return start->articulation_rate;
    case UnknownKind::BrakeScale:
      return 1.0;
    case UnknownKind::SurfaceFriction:
      return scenario.surface.friction;
    case UnknownKind::InterVehicleFriction:
      return scenario.simulation.inter_vehicle_friction;
  }
  return 0.0;
}

}  // namespace

std::vector<double> ParameterSet::start_values() const {
  std::vector<double> values;
  values.reserve(unknowns.size());
  for (const Unknown& u : unknowns) values.push_back(u.start);
  return clip(values);
}

std::vector<double> ParameterSet::clip(std::vector<double> values) const {
  for (std::size_t i = 0; i < values.size(); ++i) {
    values[i] = std::clamp(values[i], unknowns[i].lower, unknowns[i].upper);
  }
  return values;
}

int ParameterSet::find(UnknownKind kind, int vehicle) const {
  for (std::size_t i = 0; i < unknowns.size(); ++i) {
    if (unknowns[i].kind == kind && unknowns[i].vehicle == vehicle) return static_cast<int>(i);
  }
  return -1;
}

ParameterSet build_parameters(const Scenario& scenario, const FitSpec& spec,
                              std::vector<std::string>* errors) {
  std::vector<UnknownSpec> specs = spec.unknowns;
  if (specs.empty()) {
    for (std::size_t i = 0; i < scenario.vehicles.size(); ++i) {
      if (scenario.vehicles[i].fixed) continue;
      UnknownSpec speed;
      speed.name = scenario.vehicles[i].id + ".speed";
      speed.kind = UnknownKind::Speed;
      speed.vehicle = static_cast<int>(i);
      specs.push_back(speed);
    }
  }
  ParameterSet set;
  for (const UnknownSpec& s : specs) {
    Unknown u;
    u.name = s.name;
    u.kind = s.kind;
    u.vehicle = s.vehicle;
    u.dimension = unknown_dimension(s.kind);
    u.start = current_value(scenario, s);
    const DefaultRange range = default_range(s.kind);
    u.scale = range.scale;
    // Absolute defaults for the kinds that have natural limits; +- half_width otherwise.
    switch (s.kind) {
      case UnknownKind::Speed:
        u.lower = 0.0;
        u.upper = 60.0;
        break;
      case UnknownKind::BrakeScale:
        u.lower = 0.0;
        u.upper = 1.0;
        break;
      case UnknownKind::SurfaceFriction:
        u.lower = 0.1;
        u.upper = 1.2;
        break;
      case UnknownKind::InterVehicleFriction:
        u.lower = 0.0;
        u.upper = 1.0;
        break;
      default:
        u.lower = u.start - range.half_width;
        u.upper = u.start + range.half_width;
        break;
    }
    if (s.within) {
      u.lower = u.start - *s.within;
      u.upper = u.start + *s.within;
    }
    if (s.min) u.lower = *s.min;
    if (s.max) u.upper = *s.max;
    if (!(u.upper > u.lower)) {
      std::ostringstream out;
      out << "fit.unknowns " << u.name << ": empty range (" << u.lower << " .. " << u.upper << " "
          << display_unit(u.dimension) << " in SI)";
      errors->push_back(out.str());
    }
    set.unknowns.push_back(u);
  }
  return set;
}

Scenario apply_parameters(const Scenario& base, const ParameterSet& parameters,
                          const std::vector<double>& values) {
  Scenario scenario = base;
  for (int i = 0; i < parameters.size(); ++i) {
    const Unknown& u = parameters.unknowns[i];
    const double x = values[i];
    StartState* start = u.vehicle >= 0 ? &scenario.start[u.vehicle] : nullptr;
    switch (u.kind) {
      case UnknownKind::Speed:
        start->speed = x;
        break;
      case UnknownKind::Heading:
        start->heading = x;
        break;
      case UnknownKind::X:
        start->x = x;
        break;
      case UnknownKind::Y:
        start->y = x;
        break;
      case UnknownKind::Sideslip:
        start->sideslip = x;
        break;
      case UnknownKind::YawRate:
        start->yaw_rate = x;
        break;
      case UnknownKind::Articulation:
        start->articulation = x;
        break;
      case UnknownKind::ArticulationRate:
        start->articulation_rate = x;
        break;
      case UnknownKind::BrakeScale:
        for (TimeTable& table : scenario.vehicles[u.vehicle].controls.brake) {
          for (double& value : table.values) value *= x;
        }
        break;
      case UnknownKind::SurfaceFriction:
        scenario.surface.friction = x;
        break;
      case UnknownKind::InterVehicleFriction:
        scenario.simulation.inter_vehicle_friction = x;
        break;
    }
  }
  return scenario;
}

}  // namespace smacfit
