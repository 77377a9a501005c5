// The road and the run of a case (cases/case-format.md): the surface and its friction zones,
// the start states, the impulsive constraints and the simulation settings.
#include <cmath>
#include <string>

#include "core/limits.h"
#include "tools/case/case_parser.h"

namespace smacfit::case_reading {

void CaseParser::read_surface(const Field& field) {
  if (!expect_map(field, "a map {friction, zones}")) return;
  MapFields map(reporter_, field);
  Surface& surface = scenario_.surface;
  // The ranges: Surface::validate and FrictionZone::validate (core/rules.cpp).
  read_value(map, "friction", Dimension::Dimensionless, &surface.friction);
  read_value(map, "friction_decrement", Dimension::InverseSpeed, &surface.speed_decrement);
  if (const auto zones = map.optional("zones")) {
    if (expect_sequence(*zones, "a list of zones")) {
      if (within_count(*zones, limits::kMaxZones, "zones")) {
        for (std::size_t i = 0; i < zones->node.size(); ++i) read_zone(element(*zones, i));
      }
    }
  }
  map.finish();
}

// Each zone is kept, read or not, so that the zones keep the file's indices.
void CaseParser::read_zone(const Field& field) {
  FrictionZone& zone = scenario_.surface.zones.emplace_back();
  if (!expect_map(field, "a zone {name, friction, polygon | half_plane}")) return;
  MapFields map(reporter_, field);
  if (const auto name = map.optional("name")) zone.name = read_text(*name).value_or("");
  if (const auto friction = required_quantity(map, "friction", Dimension::Dimensionless)) {
    zone.friction = friction->value;
  }
  const auto polygon = map.optional("polygon");
  const auto half_plane = map.optional("half_plane");
  if (polygon && half_plane) {
    error(*half_plane, "give either polygon or half_plane, not both");
  } else if (!polygon && !half_plane) {
    error(field, "needs either polygon or half_plane");
  }
  if (polygon) {
    zone.kind = FrictionZone::Kind::Polygon;
    const std::size_t written = polygon->node.IsSequence() ? polygon->node.size() : 0;
    zone.polygon = read_points(*polygon, limits::kMaxPolygonPoints);
    if (polygon->node.IsSequence() && written < 3) {
      error(*polygon, "needs at least 3 points, got " + std::to_string(written));
    }
  } else if (half_plane) {
    zone.kind = FrictionZone::Kind::HalfPlane;
    read_half_plane(*half_plane, zone);
  }
  map.finish();
}

void CaseParser::read_half_plane(const Field& field, FrictionZone& zone) {
  if (!expect_map(field, "a map {through: [[x, y], [x, y]], side: right | left}")) return;
  MapFields map(reporter_, field);
  if (const auto through = map.required("through")) {
    if (through->node.IsSequence() && through->node.size() == 2) {
      // Two distinct points: FrictionZone::validate (core/rules.cpp); one not read is kUnread.
      const Vec2 unread(kUnread, kUnread);
      zone.line_from = read_point(element(*through, 0)).value_or(unread);
      zone.line_to = read_point(element(*through, 1)).value_or(unread);
    } else {
      error(*through, "expected two points [[x, y], [x, y]], got " + node_kind(through->node));
      reporter_.unread(through->path);
    }
  }
  if (const auto side = map.required("side")) {
    if (const auto text = read_text(*side)) {
      if (*text == "right" || *text == "left") {
        zone.right_side = *text == "right";
      } else {
        error(*side, "unknown side '" + *text + "'; expected right or left");
      }
    }
  }
  map.finish();
}

void CaseParser::read_start(const Field& field) {
  if (!expect_map(field, "a map of vehicle id to start state")) return;
  MapFields map(reporter_, field);
  for (std::size_t i = 0; i < scenario_.vehicles.size(); ++i) {
    const std::string& id = scenario_.vehicles[i].id;
    if (id.empty()) continue;
    if (const auto state = map.optional(id)) {
      // A fixed object's speed and yaw rate 0: Scenario::validate (core/rules.cpp).
      read_start_state(*state, scenario_.vehicles[i], scenario_.start[i]);
    } else {
      reporter_.error(field.mark, join_path(field.path, id),
                      "no start state for vehicle '" + id + "'; every vehicle needs one");
    }
  }
  if (vehicles_listed_) map.finish("vehicle id");
}

void CaseParser::read_start_state(const Field& field, const Vehicle& vehicle, StartState& state) {
  if (!expect_map(field, "a map {x, y, heading, speed, sideslip, yaw_rate}")) return;
  MapFields map(reporter_, field);
  if (const auto x = optional_quantity(map, "x", Dimension::Length)) state.x = x->value;
  if (const auto y = optional_quantity(map, "y", Dimension::Length)) state.y = y->value;
  if (const auto heading = optional_quantity(map, "heading", Dimension::Angle)) {
    state.heading = heading->value;
  }
  // >= 0: StartState::validate (core/rules.cpp).
  read_value(map, "speed", Dimension::Speed, &state.speed);
  if (const auto sideslip = optional_quantity(map, "sideslip", Dimension::Angle)) {
    state.sideslip = sideslip->value;
  }
  if (const auto yaw_rate = optional_quantity(map, "yaw_rate", Dimension::AngularRate)) {
    state.yaw_rate = yaw_rate->value;
  }
  // Articulated vehicles: vehicle heading minus trailer heading, and its rate.
  const auto articulation = optional_quantity(map, "articulation", Dimension::Angle);
  const auto rate = optional_quantity(map, "articulation_rate", Dimension::AngularRate);
  for (const auto& quantity : {articulation, rate}) {
    if (quantity && !vehicle.trailer) {
      error(*quantity, "only for a vehicle with a trailer (vehicle '" + vehicle.id + "' has none)");
    }
  }
  if (articulation) state.articulation = articulation->value;
  if (rate) state.articulation_rate = rate->value;
  map.finish();
}

void CaseParser::read_constraints(const Field& field) {
  if (!expect_sequence(field, "a list of constraints")) return;
  if (!within_count(field, limits::kMaxConstraints, "constraints")) return;
  for (std::size_t i = 0; i < field.node.size(); ++i) read_constraint(element(field, i), i);
}

// Each constraint is kept, read or not, so that the constraints keep the file's indices; one
// whose bodies are not read joins none (vehicle -1).
void CaseParser::read_constraint(const Field& field, std::size_t index) {
  ImpulsiveConstraint& constraint = scenario_.constraints.emplace_back();
  constraint.vehicle = -1;
  constraint.name = "constraint " + std::to_string(index + 1);
  if (!expect_map(field, "a constraint {name, between, point, start, duration, linear, angular}")) {
    return;
  }
  MapFields map(reporter_, field);
  if (const auto name = map.optional("name")) {
    if (const auto text = read_text(*name)) constraint.name = *text;
  }
  if (const auto between = map.required("between")) {
    if (!read_between(*between, constraint)) reporter_.unread(between->path);
  }
  if (const auto point_field = map.required("point")) {
    if (const std::optional<Vec2> point = read_point(*point_field)) constraint.point = *point;
  }
  if (const auto start = map.optional("start")) {
    // "contact" (the default) leaves the start to the first contact.
    if (!(start->node.IsScalar() && start->node.Scalar() == "contact")) {
      const auto time = read_quantity(*start, Dimension::Time);
      constraint.start = time ? time->value : kUnread;
    }
  }
  // The ranges: ImpulsiveConstraint::validate (core/rules.cpp).
  read_required_value(map, "duration", Dimension::Time, &constraint.duration);
  const auto linear = map.optional("linear");
  const auto angular = map.optional("angular");
  if (!linear && !angular) error(field, "needs linear or angular (or both)");
  if (linear) {
    read_constraint_part(*linear,
                         {Dimension::ForcePerLength, Dimension::Damping, Dimension::Impulse},
                         &constraint.stiffness, &constraint.damping, &constraint.max_impulse);
  }
  if (angular) {
    read_constraint_part(
        *angular,
        {Dimension::RotationalStiffness, Dimension::RotationalDamping, Dimension::AngularImpulse},
        &constraint.angular_stiffness, &constraint.angular_damping,
        &constraint.max_angular_impulse);
  }
  map.finish();
}

// `between: [vehicle, vehicle]` or `[vehicle, ground]`; false when it is not usable.
bool CaseParser::read_between(const Field& field, ImpulsiveConstraint& constraint) {
  if (!field.node.IsSequence() || field.node.size() != 2) {
    error(field, "expected [vehicle, vehicle] or [vehicle, ground], got " + node_kind(field.node));
    return false;
  }
  std::array<std::optional<int>, 2> indices;  // -1: ground
  for (std::size_t i = 0; i < 2; ++i) {
    const Field item = element(field, i);
    const auto id = read_text(item);
    if (!id) continue;
    if (*id == "ground") {
      if (i == 0) {
        error(item, "ground may only be the second: [vehicle, ground]");
      } else {
        indices[i] = -1;
      }
      continue;
    }
    const int vehicle = scenario_.vehicle_index(*id);
    if (vehicle < 0) {
      if (vehicles_listed_) {
        error(item, "no vehicle '" + *id + "' in vehicles" + defined_vehicles());
      }
      continue;
    }
    if (i == 1 && indices[0] == vehicle) {
      error(item, "the same vehicle '" + *id +
                      "' twice; a constraint joins two vehicles, or a vehicle and ground");
      continue;
    }
    indices[i] = vehicle;
  }
  if (!indices[0] || !indices[1]) return false;
  constraint.vehicle = *indices[0];
  constraint.other = *indices[1];
  return true;
}

// A linear or angular part {stiffness, damping, max_impulse}: a spring and/or damper (one of
// them > 0) with a capacity.
void CaseParser::read_constraint_part(const Field& field, const PartDimensions& dimensions,
                                      double* stiffness, double* damping, double* max_impulse) {
  *max_impulse = kUnread;  // until read: the part is given, its capacity not yet known
  if (!expect_map(field, "a map {stiffness, damping, max_impulse}")) return;
  MapFields map(reporter_, field);
  // The ranges: ImpulsiveConstraint::validate (core/rules.cpp).
  const auto spring = optional_quantity(map, "stiffness", dimensions.stiffness);
  const auto damper = optional_quantity(map, "damping", dimensions.damping);
  if (spring) *stiffness = spring->value;
  if (damper) *damping = damper->value;
  // Both zero (given as 0 or left out); a value already reported is not reported again.
  const bool spring_zero = spring ? spring->value == 0 : !map.has("stiffness");
  const bool damper_zero = damper ? damper->value == 0 : !map.has("damping");
  if (spring_zero && damper_zero) error(field, "needs stiffness or damping (or both) > 0");
  read_required_value(map, "max_impulse", dimensions.max_impulse, max_impulse);
  map.finish();
}

// The ranges of every setting: SimulationSettings::validate (core/rules.cpp).
void CaseParser::read_simulation(const Field& field) {
  if (!expect_map(field, "a map {max_time, dt, inter_vehicle_friction, ...}")) return;
  MapFields map(reporter_, field);
  SimulationSettings& settings = scenario_.simulation;
  read_value(map, "max_time", Dimension::Time, &settings.max_time);
  if (const auto dt = map.optional("dt")) {
    if (expect_map(*dt, "a map {trajectory, collision, separation}")) {
      MapFields steps(reporter_, *dt);
      read_value(steps, "trajectory", Dimension::Time, &settings.dt_trajectory);
      read_value(steps, "collision", Dimension::Time, &settings.dt_collision);
      read_value(steps, "separation", Dimension::Time, &settings.dt_separation);
      steps.finish();
    }
  }
  read_value(map, "inter_vehicle_friction", Dimension::Dimensionless,
             &settings.inter_vehicle_friction);
  read_value(map, "inter_vehicle_friction_speed", Dimension::Speed,
             &settings.inter_vehicle_friction_speed);
  read_value(map, "vector_spacing", Dimension::Angle, &settings.vector_spacing);
  read_value(map, "separation_window", Dimension::Time, &settings.separation_window);
  if (const auto rest = map.optional("rest")) {
    if (expect_map(*rest, "a map {speed, yaw_rate}")) {
      MapFields thresholds(reporter_, *rest);
      read_value(thresholds, "speed", Dimension::Speed, &settings.rest_speed);
      read_value(thresholds, "yaw_rate", Dimension::AngularRate, &settings.rest_yaw_rate);
      thresholds.finish();
    }
  }
  map.finish();
}

}  // namespace smacfit::case_reading
