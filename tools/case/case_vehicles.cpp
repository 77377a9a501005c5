// The vehicles block of a case (cases/case-format.md): each vehicle or fixed object, its
// geometry, tires, structure, controls, property changes, steering, weight transfer and trailer.
#include <algorithm>
#include <cmath>
#include <string>

#include "core/limits.h"
#include "tools/case/case_parser.h"

namespace smacfit::case_reading {

// A map keyed by wheel (`wheels`: a vehicle's kWheelNames or a trailer's kTrailerWheelNames;
// and `front`/`rear` or `all` where allowed); group keys are applied first, wheel keys
// override them whatever their order in the file. A wheel's value from a group key is the
// group key's in the file (alias): the rules' problems of "...LF" are told at "...front".
template <class T, std::size_t N, class ReadValue>
std::array<std::optional<T>, N> CaseParser::read_per_wheel(
    const Field& field, const std::array<std::string_view, N>& wheels, WheelGroups groups,
    ReadValue read_value) {
  static_assert(N <= static_cast<std::size_t>(kWheelCount));
  std::array<std::optional<T>, N> values{};
  const std::string wheel_map = "wheels {" + wheel_list(wheels) + "}";
  std::string expected = "a map of " + wheel_map;
  if (groups == WheelGroups::Axles) expected = "a map {front, rear} or of " + wheel_map;
  if (groups == WheelGroups::All) expected = "a map {all} or of " + wheel_map;
  if (!expect_map(field, expected)) return values;
  MapFields map(reporter_, field);
  std::array<std::string_view, N> sources = wheels;  // the key each wheel's value is read from
  if (groups == WheelGroups::All) {
    if (const auto all = map.optional("all")) {
      if (const std::optional<T> value = read_value(*all)) values.fill(value);
      sources.fill("all");
    }
  }
  if (groups == WheelGroups::Axles) {
    for (const bool front : {true, false}) {
      if (const auto axle = map.optional(front ? "front" : "rear")) {
        const std::optional<T> value = read_value(*axle);
        for (std::size_t wheel = 0; wheel < N; ++wheel) {
          if (is_front(static_cast<int>(wheel)) != front) continue;
          if (value) values[wheel] = value;
          sources[wheel] = front ? "front" : "rear";
        }
      }
    }
  }
  for (std::size_t wheel = 0; wheel < N; ++wheel) {
    if (const auto specific = map.optional(wheels[wheel])) {
      if (const std::optional<T> value = read_value(*specific)) values[wheel] = value;
      sources[wheel] = wheels[wheel];
    }
    alias(join_path(field.path, wheels[wheel]), join_path(field.path, sources[wheel]));
  }
  map.finish("wheel");
  return values;
}

// One wheel's value (its range is the rules': TireProperties::validate and the like).
std::optional<double> CaseParser::read_wheel_quantity(const Field& field, Dimension dimension) {
  const auto quantity = read_quantity(field, dimension);
  if (!quantity) return std::nullopt;
  return quantity->value;
}

template <std::size_t N>
std::array<std::optional<double>, N> CaseParser::read_wheel_quantities(
    const Field& field, WheelGroups groups, Dimension dimension,
    const std::array<std::string_view, N>& wheels) {
  return read_per_wheel<double>(field, wheels, groups,
                                [&](const Field& value_field) -> std::optional<double> {
                                  return read_wheel_quantity(value_field, dimension);
                                });
}

void CaseParser::read_vehicles(const Field& field) {
  if (!expect_sequence(field, "a list of vehicles")) return;
  vehicles_listed_ = true;
  if (field.node.size() == 0) error(field, "needs at least one vehicle");
  if (field.node.size() > limits::kMaxVehicles) {
    error(field, "at most " + std::to_string(limits::kMaxVehicles) +
                     " vehicles and objects (every pair is checked for contact), got " +
                     std::to_string(field.node.size()));
    return;
  }
  for (std::size_t i = 0; i < field.node.size(); ++i) {
    Vehicle vehicle;
    read_vehicle(element(field, i), vehicle);
    scenario_.vehicles.push_back(std::move(vehicle));
  }
}

void CaseParser::read_vehicle(const Field& field, Vehicle& vehicle) {
  if (!expect_map(field, "a vehicle {id, mass, yaw_inertia, geometry, ...}")) return;
  MapFields map(reporter_, field);
  if (const auto id_field = map.required("id")) {
    if (const auto id = read_text(*id_field)) {
      const int earlier = scenario_.vehicle_index(*id);
      if (id->empty()) {
        error(*id_field, "must not be empty");
      } else if (earlier >= 0) {
        error(*id_field, "duplicate vehicle id '" + *id + "' (also vehicles[" +
                             std::to_string(earlier) + "])");
      } else {
        vehicle.id = *id;
      }
    }
  }
  if (const auto description = map.optional("description")) {
    vehicle.description = read_text(*description).value_or("");
  }
  if (const auto fixed = map.optional("fixed")) vehicle.fixed = read_bool(*fixed).value_or(false);
  if (vehicle.fixed) {
    read_fixed_object(map, vehicle);
    return;
  }
  // The ranges of every value: Vehicle::validate and its parts' (core/rules_vehicle.cpp).
  read_required_value(map, "mass", Dimension::Mass, &vehicle.mass);
  read_required_value(map, "yaw_inertia", Dimension::YawInertia, &vehicle.yaw_inertia);
  if (const auto geometry = map.required("geometry")) read_geometry(*geometry, vehicle.geometry);
  if (const auto tires = map.optional("tires")) read_tires(*tires, vehicle.tires);
  if (const auto structure = map.optional("structure")) {
    vehicle.structure = read_structure(*structure);
  }
  if (const auto controls = map.optional("controls")) read_controls(*controls, vehicle.controls);
  if (const auto changes = map.optional("changes")) read_changes(*changes, vehicle.changes);
  if (const auto steering = map.optional("steering")) read_steering(*steering, vehicle.steering);
  if (const auto transfer = map.optional("weight_transfer")) {
    read_weight_transfer(*transfer, vehicle.weight_transfer);
  }
  if (const auto trailer = map.optional("trailer")) vehicle.trailer = read_trailer(*trailer);
  map.finish();
}

// A fixed object (barrier, wall, pole): immovable, so no mass, inertia, tires or controls;
// its outline is a rectangle (length along its x axis, width), the CG taken at its centre
// unless cg_to_front is given; without a structure it is rigid.
void CaseParser::read_fixed_object(MapFields& map, Vehicle& vehicle) {
  for (const char* key : {"mass", "yaw_inertia", "tires", "controls", "changes", "steering",
                          "weight_transfer", "trailer"}) {
    if (const auto field = map.optional(key)) {
      error(*field, "a fixed object (fixed: true) is immovable and takes no " + std::string(key));
    }
  }
  if (const auto geometry = map.required("geometry")) {
    if (expect_map(*geometry, "a map {length, width, cg_to_front}")) {
      // The ranges: Geometry::validate_outline (core/rules_vehicle.cpp).
      MapFields fields(reporter_, *geometry);
      Geometry& outline = vehicle.geometry;
      read_required_value(fields, "length", Dimension::Length, &outline.length);
      read_required_value(fields, "width", Dimension::Length, &outline.width);
      // Not given: half the length, not the file's (a problem of it is the length's).
      outline.cg_to_front = 0.5 * outline.length;
      if (!fields.has("cg_to_front")) reporter_.unread(join_path(geometry->path, "cg_to_front"));
      read_value(fields, "cg_to_front", Dimension::Length, &outline.cg_to_front);
      fields.finish();
    }
  }
  if (const auto structure = map.optional("structure")) {
    vehicle.structure = read_structure(*structure);
  }
  map.finish();
}

// The ranges, of each value and of each against the others: Geometry::validate
// (core/rules_vehicle.cpp).
void CaseParser::read_geometry(const Field& field, Geometry& geometry) {
  if (!expect_map(field,
                  "a map {length, width, cg_to_front, wheelbase, cg_to_front_axle, "
                  "track}")) {
    return;
  }
  constexpr Dimension kLength = Dimension::Length;
  MapFields map(reporter_, field);
  read_required_value(map, "length", kLength, &geometry.length);
  read_required_value(map, "width", kLength, &geometry.width);
  read_required_value(map, "cg_to_front", kLength, &geometry.cg_to_front);
  read_required_value(map, "wheelbase", kLength, &geometry.wheelbase);
  read_required_value(map, "cg_to_front_axle", kLength, &geometry.cg_to_front_axle);
  read_tracks(map, field, geometry);
  map.finish();
}

// `track`, or `track_front` and `track_rear`: one of the two is required.
void CaseParser::read_tracks(MapFields& map, const Field& field, Geometry& geometry) {
  constexpr Dimension kLength = Dimension::Length;
  const auto track = map.optional("track");
  const auto track_front = map.optional("track_front");
  const auto track_rear = map.optional("track_rear");
  if (track) {
    if (track_front || track_rear) {
      error(*track, "give either track or track_front and track_rear, not both");
    }
    // Both tracks from one value: the rules' problems of either are told at it.
    alias(join_path(field.path, "track_front"), track->path);
    alias(join_path(field.path, "track_rear"), track->path);
    const auto value = read_quantity(*track, kLength);
    geometry.track_front = value ? value->value : kUnread;
    geometry.track_rear = geometry.track_front;
  } else if (!track_front && !track_rear) {
    const std::string track_path = join_path(field.path, "track");
    reporter_.error(field.mark, track_path,
                    "required field is missing (or give track_front and track_rear)");
    alias(join_path(field.path, "track_front"), track_path);
    alias(join_path(field.path, "track_rear"), track_path);
    reporter_.unread(track_path);
  } else {
    const auto read_track = [&](const std::optional<Field>& value_field, std::string_view key,
                                double* target) {
      if (!value_field) {
        reporter_.error(field.mark, join_path(field.path, key), "required field is missing");
        reporter_.unread(join_path(field.path, key));
      } else {
        const auto value = read_quantity(*value_field, kLength);
        *target = value ? value->value : kUnread;
      }
    };
    read_track(track_front, "track_front", &geometry.track_front);
    read_track(track_rear, "track_rear", &geometry.track_rear);
  }
}

void CaseParser::read_tires(const Field& field, TireProperties& tires) {
  if (!expect_map(field, "a map {cornering_stiffness, friction_multiplier, rolling_resistance}")) {
    return;
  }
  MapFields map(reporter_, field);
  // The ranges: TireProperties::validate (core/rules_vehicle.cpp).
  if (const auto stiffness = map.optional("cornering_stiffness")) {
    tires.cornering_stiffness =
        read_wheel_quantities(*stiffness, WheelGroups::Axles, Dimension::CorneringStiffness);
  }
  if (const auto multiplier = map.optional("friction_multiplier")) {
    const auto values =
        read_wheel_quantities(*multiplier, WheelGroups::None, Dimension::Dimensionless);
    for (std::size_t wheel = 0; wheel < kWheelCount; ++wheel) {
      if (values[wheel]) tires.friction_multiplier[wheel] = *values[wheel];
    }
  }
  read_value(map, "rolling_resistance", Dimension::Dimensionless, &tires.rolling_resistance);
  map.finish();
}

std::optional<Structure> CaseParser::read_structure(const Field& field) {
  if (!expect_map(field, "a map {kv, crash3, restitution}")) return std::nullopt;
  MapFields map(reporter_, field);
  Structure structure;
  const auto kv = map.optional("kv");
  const auto crash3 = map.optional("crash3");
  if (!kv && !crash3) error(field, "needs kv or crash3 (or both)");
  // The ranges: Structure::validate (core/rules_vehicle.cpp).
  if (kv) {
    if (kv->node.IsMap()) {
      MapFields sides(reporter_, *kv);
      for (std::size_t side = 0; side < kSideNames.size(); ++side) {
        if (const auto value =
                optional_quantity(sides, kSideNames[side], Dimension::ForcePerArea)) {
          structure.kv[side] = value->value;
        }
      }
      sides.finish("side");
    } else {
      // One value for every side: the rules' problems of each side are told at it.
      for (const std::string_view side : kSideNames) alias(join_path(kv->path, side), kv->path);
      if (const auto value = read_quantity(*kv, Dimension::ForcePerArea)) {
        structure.kv.fill(value->value);
      }
    }
  }
  if (crash3 && expect_map(*crash3, "a map of sides {front, rear, left, right}")) {
    MapFields sides(reporter_, *crash3);
    for (std::size_t side = 0; side < kSideNames.size(); ++side) {
      if (const auto side_field = sides.optional(kSideNames[side])) {
        structure.crash3[side] = read_crash3_stiffness(*side_field);
      }
    }
    sides.finish("side");
  }
  if (const auto restitution = map.optional("restitution")) {
    read_restitution(*restitution, structure.restitution);
  }
  map.finish();
  return structure;
}

// CRASH3 {A, B}, a value not read as kUnread (their ranges: Structure::validate,
// core/rules_vehicle.cpp, and CrushEvidence::validate, core/rules_evidence.cpp).
Crash3Stiffness CaseParser::read_crash3_stiffness(const Field& field) {
  Crash3Stiffness stiffness{kUnread, kUnread};
  if (!expect_map(field, "a map {A, B}")) return stiffness;
  MapFields map(reporter_, field);
  read_required_value(map, "A", Dimension::ForcePerLength, &stiffness.A);
  read_required_value(map, "B", Dimension::ForcePerArea, &stiffness.B);
  map.finish();
  return stiffness;
}

void CaseParser::read_restitution(const Field& field, Restitution& restitution) {
  if (field.node.IsScalar()) {
    const std::string& name = field.node.Scalar();
    if (name == "normal") {
      restitution = Restitution::normal();
    } else if (name == "plastic") {
      restitution = Restitution::plastic();
    } else if (name == "elastic") {
      restitution = Restitution::elastic();
    } else {
      error(field, "must be normal, plastic, elastic or {c0, c1, c2}, got '" + name + "'");
    }
    return;
  }
  if (!expect_map(field, "normal, plastic, elastic or a map {c0, c1, c2}")) return;
  MapFields map(reporter_, field);
  restitution = Restitution{};
  // In [0, 1]: Structure::validate (core/rules_vehicle.cpp).
  read_required_value(map, "c0", Dimension::Dimensionless, &restitution.c0);
  if (const auto c1 = optional_quantity(map, "c1", Dimension::InverseLength)) {
    restitution.c1 = c1->value;
  }
  if (const auto c2 = optional_quantity(map, "c2", Dimension::InverseArea)) {
    restitution.c2 = c2->value;
  }
  map.finish();
}

void CaseParser::read_controls(const Field& field, Controls& controls) {
  if (!expect_map(field, "a map {steer, brake}")) return;
  MapFields map(reporter_, field);
  if (const auto steer = map.optional("steer"))
    controls.steer = read_table(*steer, Dimension::Angle);
  if (const auto brake = map.optional("brake")) {
    const auto tables = read_brake_tables(*brake, kWheelNames);
    for (std::size_t wheel = 0; wheel < kWheelCount; ++wheel) {
      if (tables[wheel]) controls.brake[wheel] = *tables[wheel];
    }
  }
  map.finish();
}

// Brake tables [[t, fraction], ...] per wheel key or `all` (fractions in [0, 1]:
// Controls::validate, core/rules_vehicle.cpp).
template <std::size_t N>
std::array<std::optional<TimeTable>, N> CaseParser::read_brake_tables(
    const Field& field, const std::array<std::string_view, N>& wheels) {
  return read_per_wheel<TimeTable>(field, wheels, WheelGroups::All,
                                   [&](const Field& table_field) -> std::optional<TimeTable> {
                                     return read_table(table_field, Dimension::Dimensionless);
                                   });
}

// The changes in time order, as the engine applies them (each one kept, read or not; a time not
// read is 0); the file may list them in any order, and the rules name each change by its index
// in the file (reorder).
void CaseParser::read_changes(const Field& field, std::vector<PropertyChange>& changes) {
  if (!expect_sequence(field, "a list of changes [{time, tires}, ...]")) return;
  if (!within_count(field, limits::kMaxListEntries, "changes")) return;
  std::vector<PropertyChange> listed(field.node.size());
  for (std::size_t i = 0; i < field.node.size(); ++i) {
    const Field item = element(field, i);
    if (!expect_map(item, "a change {time, tires}")) continue;
    MapFields map(reporter_, item);
    PropertyChange& change = listed[i];
    // >= 0: PropertyChange::validate (core/rules_vehicle.cpp).
    if (const auto time = required_quantity(map, "time", Dimension::Time))
      change.time = time->value;
    if (const auto tires = map.optional("tires")) read_tire_change(*tires, change);
    map.finish();
  }
  std::vector<std::size_t> order(listed.size());
  for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
  std::stable_sort(order.begin(), order.end(), [&listed](std::size_t a, std::size_t b) {
    return listed[a].time < listed[b].time;
  });
  for (std::size_t k = 0; k < order.size(); ++k) {
    reorder(index_path(field.path, k), index_path(field.path, order[k]));
    changes.push_back(listed[order[k]]);
  }
}

void CaseParser::read_tire_change(const Field& field, PropertyChange& change) {
  if (!expect_map(field, "a map {friction_multiplier, cornering_stiffness, rolling_resistance}")) {
    return;
  }
  MapFields map(reporter_, field);
  // The ranges: PropertyChange::validate (core/rules_vehicle.cpp).
  if (const auto multiplier = map.optional("friction_multiplier")) {
    change.friction_multiplier =
        read_wheel_quantities(*multiplier, WheelGroups::None, Dimension::Dimensionless);
  }
  if (const auto stiffness = map.optional("cornering_stiffness")) {
    change.cornering_stiffness =
        read_wheel_quantities(*stiffness, WheelGroups::Axles, Dimension::CorneringStiffness);
  }
  if (const auto rolling = optional_quantity(map, "rolling_resistance", Dimension::Dimensionless)) {
    change.rolling_resistance = rolling->value;
  }
  map.finish();
}

void CaseParser::read_steering(const Field& field, SteeringSystem& steering) {
  if (!expect_map(field, "a map {mode, inertia, friction_torque, max_angle, pneumatic_trail}")) {
    return;
  }
  MapFields map(reporter_, field);
  if (const auto mode = map.required("mode")) {
    if (const auto text = read_text(*mode)) {
      if (*text == "off") {
        steering.mode = SteeringSystem::Mode::Off;
      } else if (*text == "free") {
        steering.mode = SteeringSystem::Mode::Free;
      } else if (*text == "after_table") {
        steering.mode = SteeringSystem::Mode::AfterTable;
      } else if (*text == "from_contact") {
        steering.mode = SteeringSystem::Mode::FromContact;
      } else {
        error(*mode,
              "unknown mode '" + *text + "'; expected off, free, after_table or from_contact");
      }
    }
  }
  // The ranges: SteeringSystem::validate (core/rules_vehicle.cpp).
  read_value(map, "inertia", Dimension::YawInertia, &steering.inertia);
  read_value(map, "friction_torque", Dimension::Torque, &steering.friction_torque);
  read_value(map, "max_angle", Dimension::Angle, &steering.max_angle);
  read_value(map, "pneumatic_trail", Dimension::Length, &steering.pneumatic_trail);
  map.finish();
}

// The block's presence enables the transfer unless it says `enabled: false`.
void CaseParser::read_weight_transfer(const Field& field, WeightTransfer& transfer) {
  if (!expect_map(field, "a map {enabled, arm, frequency, damping_ratio}")) return;
  MapFields map(reporter_, field);
  transfer.enabled = true;
  if (const auto enabled = map.optional("enabled")) {
    transfer.enabled = read_bool(*enabled).value_or(true);
  }
  // The ranges: WeightTransfer::validate (core/rules_vehicle.cpp). A negative arm: the collision
  // force acts above the CG (an underride), pitching the other way.
  read_value(map, "arm", Dimension::Length, &transfer.arm);
  read_value(map, "frequency", Dimension::Frequency, &transfer.frequency);
  read_value(map, "damping_ratio", Dimension::Dimensionless, &transfer.damping_ratio);
  map.finish();
}

// The ranges of every value, and the hitch on the towing vehicle: Trailer::validate and
// Vehicle::validate (core/rules_vehicle.cpp).
std::optional<Trailer> CaseParser::read_trailer(const Field& field) {
  if (!expect_map(field,
                  "a trailer {mass, yaw_inertia, geometry, hitch, tires, controls, "
                  "articulation, structure}")) {
    return std::nullopt;
  }
  MapFields map(reporter_, field);
  Trailer trailer;
  if (const auto description = map.optional("description")) {
    trailer.description = read_text(*description).value_or("");
  }
  read_required_value(map, "mass", Dimension::Mass, &trailer.mass);
  read_required_value(map, "yaw_inertia", Dimension::YawInertia, &trailer.yaw_inertia);
  if (const auto trailer_geometry = map.required("geometry")) {
    read_trailer_geometry(*trailer_geometry, trailer);
  }
  if (const auto hitch = map.required("hitch")) read_hitch(*hitch, trailer);
  if (const auto tires = map.optional("tires")) read_trailer_tires(*tires, trailer);
  if (const auto controls = map.optional("controls")) read_trailer_controls(*controls, trailer);
  if (const auto articulation = map.optional("articulation")) {
    read_articulation(*articulation, trailer);
  }
  if (const auto structure = map.optional("structure")) {
    trailer.structure = read_structure(*structure);
  }
  map.finish();
  return trailer;
}

void CaseParser::read_trailer_geometry(const Field& field, Trailer& trailer) {
  if (!expect_map(field, "a map {length, width, cg_to_front, axle_x, track}")) return;
  constexpr Dimension kLength = Dimension::Length;
  MapFields map(reporter_, field);
  read_required_value(map, "length", kLength, &trailer.length);
  read_required_value(map, "width", kLength, &trailer.width);
  read_required_value(map, "cg_to_front", kLength, &trailer.cg_to_front);
  read_required_value(map, "axle_x", kLength, &trailer.axle_x);
  read_required_value(map, "track", kLength, &trailer.track);
  map.finish();
}

void CaseParser::read_hitch(const Field& field, Trailer& trailer) {
  if (!expect_map(field, "a map {x, trailer_x}")) return;
  MapFields map(reporter_, field);
  read_required_value(map, "x", Dimension::Length, &trailer.tractor_hitch_x);
  read_required_value(map, "trailer_x", Dimension::Length, &trailer.hitch_x);
  map.finish();
}

// A trailer wheel quantity: one value for both wheels, or a map {LT, RT} or {all}.
std::array<std::optional<double>, 2> CaseParser::read_trailer_wheel_quantities(
    const Field& field, Dimension dimension) {
  if (field.node.IsMap()) {
    return read_wheel_quantities(field, WheelGroups::All, dimension, kTrailerWheelNames);
  }
  if (!field.node.IsScalar()) {
    error(field, "expected one value for both wheels, or a map {all} or of wheels {" +
                     wheel_list(kTrailerWheelNames) + "}; got " + node_kind(field.node));
    return {};
  }
  // One value for both wheels: the rules' problems of either are told at it.
  for (const std::string_view wheel : kTrailerWheelNames) {
    alias(join_path(field.path, wheel), field.path);
  }
  const std::optional<double> value = read_wheel_quantity(field, dimension);
  return {value, value};
}

void CaseParser::read_trailer_tires(const Field& field, Trailer& trailer) {
  if (!expect_map(field, "a map {cornering_stiffness, friction_multiplier}")) return;
  MapFields map(reporter_, field);
  if (const auto stiffness = map.optional("cornering_stiffness")) {
    trailer.cornering_stiffness =
        read_trailer_wheel_quantities(*stiffness, Dimension::CorneringStiffness);
  }
  if (const auto multiplier = map.optional("friction_multiplier")) {
    const auto values = read_trailer_wheel_quantities(*multiplier, Dimension::Dimensionless);
    for (std::size_t wheel = 0; wheel < values.size(); ++wheel) {
      if (values[wheel]) trailer.friction_multiplier[wheel] = *values[wheel];
    }
  }
  map.finish();
}

void CaseParser::read_trailer_controls(const Field& field, Trailer& trailer) {
  if (!expect_map(field, "a map {brake}")) return;
  MapFields map(reporter_, field);
  if (const auto brake = map.optional("brake")) {
    const auto tables = read_brake_tables(*brake, kTrailerWheelNames);
    for (std::size_t wheel = 0; wheel < tables.size(); ++wheel) {
      if (tables[wheel]) trailer.brake[wheel] = *tables[wheel];
    }
  }
  map.finish();
}

// The ranges, of the stops against each other too: Trailer::validate (core/rules_vehicle.cpp).
void CaseParser::read_articulation(const Field& field, Trailer& trailer) {
  if (!expect_map(field, "a map {friction, stops, stop_moment, jackknife}")) return;
  MapFields map(reporter_, field);
  read_value(map, "friction", Dimension::Torque, &trailer.articulation_friction);
  if (const auto stops = map.optional("stops")) {
    if (stops->node.IsSequence() && stops->node.size() == 2) {
      const auto start = read_quantity(element(*stops, 0), Dimension::Angle);
      const auto end = read_quantity(element(*stops, 1), Dimension::Angle);
      trailer.stop_start = start ? start->value : kUnread;
      trailer.stop_end = end ? end->value : kUnread;
    } else {
      error(*stops,
            "expected [start, end] (angles where the stop moment begins and reaches "
            "stop_moment), got " +
                node_kind(stops->node));
      reporter_.unread(stops->path);
    }
  }
  read_value(map, "stop_moment", Dimension::Torque, &trailer.stop_moment);
  read_value(map, "jackknife", Dimension::Angle, &trailer.jackknife_angle);
  map.finish();
}

}  // namespace smacfit::case_reading
