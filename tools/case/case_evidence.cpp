// The evidence block of a case (cases/case-format.md): rest and intermediate positions, tire
// marks, crush profiles, departures, delta-V and speed estimates, and event data recorders.
#include <algorithm>
#include <cctype>
#include <string>

#include "core/limits.h"
#include "tools/case/case_parser.h"

namespace smacfit::case_reading {

void CaseParser::read_evidence(const Field& field) {
  if (!expect_map(field, "a map {rest, positions, marks, crush, departure, delta_v, speed, edr}")) {
    return;
  }
  MapFields map(reporter_, field);
  Evidence& evidence = scenario_.evidence;
  for_each_item(map, "rest", [&](const Field& item) { read_rest(item, evidence.rest); });
  for_each_item(map, "positions", [&](const Field& item) { read_rest(item, evidence.positions); });
  for_each_item(map, "marks", [&](const Field& item) { read_mark(item); });
  for_each_item(map, "crush", [&](const Field& item) { read_crush(item); });
  for_each_item(map, "departure", [&](const Field& item) { read_departure(item); });
  for_each_item(map, "delta_v", [&](const Field& item) { read_scalar(item, evidence.delta_v); });
  for_each_item(map, "speed", [&](const Field& item) { read_scalar(item, evidence.speed); });
  for_each_item(map, "edr", [&](const Field& item) { read_edr(item); });
  map.finish();
}

// An event data recorder's download (evidence.edr; cases/case-format.md).
void CaseParser::read_edr(const Field& field) {
  std::vector<EdrEvidence>& items = scenario_.evidence.edr;
  const std::size_t index = items.size();
  EdrEvidence& item = items.emplace_back();
  item.vehicle = -1;
  if (!expect_item(field)) return;
  MapFields map(reporter_, field);
  const auto vehicle = read_vehicle_reference(map);
  if (vehicle) {
    item.vehicle = *vehicle;
    const auto vehicle_field = map.optional("vehicle");
    if (scenario_.vehicles[*vehicle].fixed) {
      error(*vehicle_field, "vehicle '" + scenario_.vehicles[*vehicle].id +
                                "' is a fixed object; it has no event data recorder");
    }
    for (std::size_t k = 0; k < index; ++k) {
      if (items[k].vehicle == *vehicle) {
        error(*vehicle_field, "vehicle '" + scenario_.vehicles[*vehicle].id +
                                  "' already has an edr item; give one per vehicle");
      }
    }
  }
  if (const auto module = map.optional("module")) {
    if (const auto point = read_point(*module)) item.module = *point;
  }
  if (const auto window = map.optional("time_zero")) read_edr_time_zero(*window, item);
  bool has_record = false;
  if (const auto delta_v = map.optional("delta_v")) has_record = read_edr_delta_v(*delta_v, item);
  if (const auto pre_crash = map.optional("pre_crash")) {
    read_pre_crash(*pre_crash, &item.pre_crash);
    has_record = true;
  }
  // The ranges of every value: EdrEvidence::validate (core/rules_evidence.cpp).
  if (const auto sigma = map.optional("sigma")) {
    if (expect_map(*sigma, "a map {speed, speed_scale}")) {
      MapFields sigmas(reporter_, *sigma);
      read_value(sigmas, "speed", Dimension::Speed, &item.speed_sigma);
      read_value(sigmas, "speed_scale", Dimension::Dimensionless, &item.speed_scale_sd);
      sigmas.finish();
    }
  }
  if (!has_record) error(field, "needs delta_v or pre_crash (or both)");
  map.finish();
}

// The window of the recorder's time zero (evidence.edr[].time_zero): {min, max}.
void CaseParser::read_edr_time_zero(const Field& window, EdrEvidence& item) {
  if (expect_map(window, "a map {min, max}")) {
    MapFields bounds(reporter_, window);
    read_value(bounds, "min", Dimension::Time, &item.time_zero_min);
    read_value(bounds, "max", Dimension::Time, &item.time_zero_max);
    bounds.finish();
  }
}

// The recorded delta-V pulse (evidence.edr[].delta_v); true when it is a map (a record).
bool CaseParser::read_edr_delta_v(const Field& delta_v, EdrEvidence& item) {
  if (expect_map(delta_v, "a map {longitudinal, lateral, sigma}")) {
    MapFields channels(reporter_, delta_v);
    if (const auto longitudinal = channels.required("longitudinal")) {
      item.longitudinal = read_table(*longitudinal, Dimension::Speed);
      if (longitudinal->node.IsSequence() && longitudinal->node.size() == 0) {
        error(*longitudinal, "needs at least 1 row [t, dv]");
      }
    }
    if (const auto lateral = channels.optional("lateral")) {
      item.lateral = read_table(*lateral, Dimension::Speed);
    }
    if (const auto sigma = channels.optional("sigma")) {
      if (expect_map(*sigma, "a map {fraction, floor}")) {
        MapFields sigmas(reporter_, *sigma);
        read_value(sigmas, "fraction", Dimension::Dimensionless, &item.delta_v_sigma_fraction);
        read_value(sigmas, "floor", Dimension::Speed, &item.delta_v_sigma_floor);
        sigmas.finish();
      }
    }
    channels.finish();
    return true;
  }
  return false;
}

// Service brake as an EDR report prints it: on/off (any case), or true/false.
std::optional<bool> CaseParser::read_on_off(const Field& field) {
  if (field.node.IsScalar()) {
    std::string text = field.node.Scalar();
    std::transform(text.begin(), text.end(), text.begin(),
                   [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
    if (text == "on" || text == "true") return true;
    if (text == "off" || text == "false") return false;
  }
  error(field, "expected on or off (or true, false), got " + node_kind(field.node));
  return std::nullopt;
}

// Pre-crash rows [t, speed, brake] with optional accelerator (fraction 0..1; null when not
// recorded) and steering (steering-wheel angle) columns (their ranges, and the order of the
// times: EdrEvidence::validate, core/rules_evidence.cpp). Every row is kept, a time or speed not
// read as kUnread, so that the rows keep the file's indices.
void CaseParser::read_pre_crash(const Field& field, std::vector<EdrPreCrashSample>* samples) {
  if (!expect_sequence(field, "a list of rows [t, speed, brake, accelerator, steering]")) return;
  if (!within_count(field, limits::kMaxTableRows, "rows")) return;
  if (field.node.size() == 0) error(field, "needs at least 1 row [t, speed, brake]");
  for (std::size_t i = 0; i < field.node.size(); ++i) {
    const Field row = element(field, i);
    EdrPreCrashSample& sample = samples->emplace_back();
    sample.time = kUnread;
    sample.speed = kUnread;
    if (!row.node.IsSequence() || row.node.size() < 3 || row.node.size() > 5) {
      error(row,
            "each row must be [t, speed, brake] with optional accelerator and steering, "
            "got " +
                node_kind(row.node));
      reporter_.unread(row.path);
      continue;
    }
    const auto time = read_quantity(element(row, 0), Dimension::Time);
    const auto speed = read_quantity(element(row, 1), Dimension::Speed);
    sample.time = time ? time->value : kUnread;
    sample.speed = speed ? speed->value : kUnread;
    sample.brake = read_on_off(element(row, 2)).value_or(false);
    if (row.node.size() >= 4 && !row.node[3].IsNull()) {
      if (const auto accelerator = read_quantity(element(row, 3), Dimension::Dimensionless)) {
        sample.accelerator = accelerator->value;
      }
    }
    if (row.node.size() == 5 && !row.node[4].IsNull()) {
      if (const auto steering = read_quantity(element(row, 4), Dimension::Angle)) {
        sample.steering = steering->value;
      }
    }
  }
}

// Each item of the list is kept, read or not, so that the items keep the file's indices (the
// model's rules name them by index); one that is not a map keeps its defaults and no vehicle.
void CaseParser::for_each_item(MapFields& map, std::string_view key,
                               const std::function<void(const Field&)>& read_item) {
  const auto list = map.optional(key);
  if (!list || !expect_sequence(*list, "a list of evidence items")) return;
  if (!within_count(*list, limits::kMaxListEntries, "evidence items")) return;
  for (std::size_t i = 0; i < list->node.size(); ++i) read_item(element(*list, i));
}

// An evidence item's map; false (reported) when it is none.
bool CaseParser::expect_item(const Field& field) {
  return expect_map(field, "an evidence item {vehicle, ...}");
}

void CaseParser::read_rest(const Field& field, std::vector<RestEvidence>& items) {
  RestEvidence& item = items.emplace_back();
  item.vehicle = -1;
  if (!expect_item(field)) return;
  MapFields map(reporter_, field);
  const auto vehicle = read_vehicle_reference(map);
  if (vehicle) item.vehicle = *vehicle;
  const auto x = required_quantity(map, "x", Dimension::Length);
  const auto y = required_quantity(map, "y", Dimension::Length);
  if (x) item.position.x() = x->value;
  if (y) item.position.y() = y->value;
  if (const auto heading = optional_quantity(map, "heading", Dimension::Angle)) {
    item.heading = heading->value;
  }
  // The item may be the vehicle's trailer (smacfit).
  if (const auto trailer = map.optional("trailer")) {
    if (const auto value = read_bool(*trailer)) {
      item.trailer = *value;
      if (item.trailer && vehicle && !scenario_.vehicles[*vehicle].trailer) {
        error(*trailer, "vehicle " + scenario_.vehicles[*vehicle].id + " has no trailer");
      }
    }
  }
  // The sigmas' ranges: RestEvidence::validate (core/rules_evidence.cpp).
  if (const auto sigma = map.optional("sigma")) {
    if (expect_map(*sigma, "a map {position, heading}")) {
      MapFields sigmas(reporter_, *sigma);
      read_value(sigmas, "position", Dimension::Length, &item.sigma_position);
      read_value(sigmas, "heading", Dimension::Angle, &item.sigma_heading);
      sigmas.finish();
    }
  }
  map.finish();
}

// A mark whose wheel is not read keeps the CG's (-1).
void CaseParser::read_mark(const Field& field) {
  MarkEvidence& item = scenario_.evidence.marks.emplace_back();
  item.vehicle = -1;
  if (!expect_item(field)) return;
  MapFields map(reporter_, field);
  const auto vehicle = read_vehicle_reference(map);
  if (vehicle) item.vehicle = *vehicle;
  if (const auto wheel = map.required("wheel")) {
    if (const auto name = read_text(*wheel)) {
      if (*name == "CG") {
        item.wheel = -1;
      } else if (const auto index = wheel_index(*name)) {
        item.wheel = *index;
      } else if (*name == "LT" || *name == "RT") {
        // A trailer's wheel: only for a vehicle with a trailer.
        if (vehicle && !scenario_.vehicles[*vehicle].trailer) {
          error(*wheel, "wheel '" + *name + "' is a trailer's; vehicle " +
                            scenario_.vehicles[*vehicle].id + " has no trailer");
        } else {
          item.wheel = *name == "LT" ? kTrailerWheelLT : kTrailerWheelRT;
        }
      } else {
        error(*wheel, "unknown wheel '" + *name + "'; expected LF, RF, LR, RR, LT, RT or CG");
      }
    }
  }
  if (const auto points = map.required("points")) {
    item.points = read_points(*points);
    if (points->node.IsSequence() && points->node.size() == 0) {
      error(*points, "needs at least 1 point");
    }
  }
  read_value(map, "sigma", Dimension::Length, &item.sigma);  // > 0: MarkEvidence::validate
  map.finish();
}

// A profile whose side is not read keeps the front.
void CaseParser::read_crush(const Field& field) {
  CrushEvidence& item = scenario_.evidence.crush.emplace_back();
  item.vehicle = -1;
  if (!expect_item(field)) return;
  MapFields map(reporter_, field);
  const auto vehicle = read_vehicle_reference(map);
  if (vehicle) item.vehicle = *vehicle;
  bool side_ok = false;
  if (const auto side = map.required("side")) {
    if (const auto name = read_text(*side)) {
      if (const auto parsed = side_from_name(*name)) {
        item.side = *parsed;
        side_ok = true;
      } else {
        error(*side, "unknown side '" + *name + "'; expected front, rear, left or right");
      }
    }
  }
  // The ranges of every value: CrushEvidence::validate (core/rules_evidence.cpp).
  read_required_value(map, "width", Dimension::Length, &item.width);
  if (const auto offset = optional_quantity(map, "offset", Dimension::Length)) {
    item.offset = offset->value;
  }
  std::optional<std::size_t> depth_count;
  if (const auto depths = map.required("depths")) {
    if (expect_sequence(*depths, "a list of crush depths [C1, ..., Cn]") &&
        within_count(*depths, limits::kMaxListEntries, "depths")) {
      depth_count = depths->node.size();
      // Each depth kept, one not read as kUnread, so that the depths keep the file's indices.
      for (std::size_t i = 0; i < depths->node.size(); ++i) {
        const auto depth = read_quantity(element(*depths, i), Dimension::Length);
        item.depths.push_back(depth ? depth->value : kUnread);
      }
      if (*depth_count < 2) {
        error(*depths, "needs at least 2 depths (C1..Cn), got " + std::to_string(*depth_count));
      }
    }
  }
  if (const auto c1_end = map.optional("c1_end")) read_c1_end(*c1_end, side_ok, item);
  if (const auto pdof = optional_quantity(map, "pdof", Dimension::Angle)) item.pdof = pdof->value;
  if (const auto stiffness = map.optional("stiffness")) {
    if (expect_sequence(*stiffness, "a list of zone stiffnesses [{A, B}, ...]") &&
        within_count(*stiffness, limits::kMaxListEntries, "zone stiffnesses")) {
      for (std::size_t i = 0; i < stiffness->node.size(); ++i) {
        item.zone_stiffness.push_back(read_crash3_stiffness(element(*stiffness, i)));
      }
      const std::size_t count = stiffness->node.size();
      if (depth_count && *depth_count >= 2 && count != *depth_count - 1) {
        error(*stiffness, "needs " + std::to_string(*depth_count - 1) +
                              " entries (one per zone between the " + std::to_string(*depth_count) +
                              " depths), got " + std::to_string(count));
      }
    }
  }
  read_value(map, "sigma", Dimension::Length, &item.sigma);
  map.finish();
}

// The end of the crushed side where C1 is measured: one of the side's two ends.
void CaseParser::read_c1_end(const Field& c1_end, bool side_ok, CrushEvidence& item) {
  if (const auto name = read_text(c1_end)) {
    const auto parsed = crush_end_from_name(*name);
    const std::string side_name(kSideNames[static_cast<std::size_t>(item.side)]);
    const bool across = item.side == Side::Front || item.side == Side::Rear;
    const std::string expected = !side_ok ? "left, right, rear or front"
                                 : across ? "left or right for a " + side_name + " profile"
                                          : "rear or front for a " + side_name + " profile";
    if (!parsed) {
      error(c1_end, "unknown end '" + *name + "'; expected " + expected);
    } else if (side_ok && !is_end_of(item.side, *parsed)) {
      error(c1_end, "'" + *name + "' is not an end of the " + side_name + "; expected " + expected);
    } else {
      item.c1_end = *parsed;
    }
  }
}

void CaseParser::read_departure(const Field& field) {
  DepartureEvidence& item = scenario_.evidence.departure.emplace_back();
  item.vehicle = -1;
  if (!expect_item(field)) return;
  MapFields map(reporter_, field);
  const auto vehicle = read_vehicle_reference(map);
  if (vehicle) item.vehicle = *vehicle;
  if (const auto direction = required_quantity(map, "direction", Dimension::Angle)) {
    item.direction = direction->value;
  }
  // The ranges: DepartureEvidence::validate (core/rules_evidence.cpp).
  if (const auto speed = map.optional("speed")) {
    const auto value = read_quantity(*speed, Dimension::Speed);
    item.speed = value ? value->value : kUnread;
  }
  if (const auto yaw_rate = optional_quantity(map, "yaw_rate", Dimension::AngularRate)) {
    item.yaw_rate = yaw_rate->value;
  }
  if (const auto sigma = map.optional("sigma")) {
    if (expect_map(*sigma, "a map {direction, speed, yaw_rate}")) {
      MapFields sigmas(reporter_, *sigma);
      read_value(sigmas, "direction", Dimension::Angle, &item.sigma_direction);
      read_value(sigmas, "speed", Dimension::Speed, &item.sigma_speed);
      read_value(sigmas, "yaw_rate", Dimension::AngularRate, &item.sigma_yaw_rate);
      sigmas.finish();
    }
  }
  map.finish();
}

void CaseParser::read_scalar(const Field& field, std::vector<ScalarEvidence>& items) {
  ScalarEvidence& item = items.emplace_back();
  item.vehicle = -1;
  if (!expect_item(field)) return;
  MapFields map(reporter_, field);
  const auto vehicle = read_vehicle_reference(map);
  if (vehicle) item.vehicle = *vehicle;
  // The ranges: ScalarEvidence::validate (core/rules_evidence.cpp).
  read_required_value(map, "value", Dimension::Speed, &item.value);
  read_value(map, "sigma", Dimension::Speed, &item.sigma);
  map.finish();
}

}  // namespace smacfit::case_reading
