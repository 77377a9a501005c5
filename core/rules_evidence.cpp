// The rules of the evidence: the `validate()` of each evidence item (RestEvidence,
// MarkEvidence, CrushEvidence, DepartureEvidence, ScalarEvidence, EdrEvidence) and of Evidence,
// which checks the vehicle each item refers to (core/scenario.h). The conventions of every rule
// (paths, NaN) are told in core/rules.cpp.
#include <algorithm>
#include <cmath>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "core/limits.h"
#include "core/rule_checks.h"
#include "core/scenario.h"
#include "core/units.h"

namespace smacfit {

using rule_checks::crash3_values;
using rule_checks::indexed;
using rule_checks::kLength;
using rule_checks::Rules;
using rule_checks::value_text;

namespace {

// The vehicle an evidence item refers to, or nullptr (reported) when there is none of that
// index.
const Vehicle* vehicle_of(Rules& rules, const std::vector<Vehicle>& vehicles, std::string_view list,
                          std::size_t k, int vehicle) {
  const std::size_t count = vehicles.size();
  if (vehicle >= 0 && static_cast<std::size_t>(vehicle) < count) return &vehicles[vehicle];
  rules.add(indexed(list, k) + ".vehicle", "refers to vehicle " + std::to_string(vehicle) +
                                               "; the vehicles are 0 .. " +
                                               std::to_string(static_cast<long>(count) - 1));
  return nullptr;
}

// A fixed object never moves and has no mass to change speed: no evidence of where it came
// to rest, of its marks, its departure, its delta-V or its speed; nor of its crush, which
// CRASH3 could not turn into a delta-V (a barrier's crush is the vehicle's). The moving vehicle
// an item refers to, or nullptr (reported).
const Vehicle* moving_vehicle_of(Rules& rules, const std::vector<Vehicle>& vehicles,
                                 std::string_view list, std::size_t k, int index) {
  const Vehicle* vehicle = vehicle_of(rules, vehicles, list, k, index);
  if (vehicle && vehicle->fixed) {
    rules.add(indexed(list, k) + ".vehicle",
              "'" + vehicle->id +
                  "' is a fixed object, which never moves; evidence of this kind "
                  "belongs to a moving vehicle");
    return nullptr;
  }
  return vehicle;
}

// Rest positions and intermediate positions: of a moving vehicle, a trailer's only when the
// vehicle has one.
void validate_located(Rules& rules, const std::vector<Vehicle>& vehicles, std::string_view list,
                      const std::vector<RestEvidence>& items) {
  for (std::size_t k = 0; k < items.size(); ++k) {
    const Vehicle* vehicle = moving_vehicle_of(rules, vehicles, list, k, items[k].vehicle);
    if (vehicle && items[k].trailer && !vehicle->trailer) {
      rules.add(indexed(list, k) + ".trailer", "vehicle " + vehicle->id + " has no trailer");
    }
  }
}

// Tire marks: of a moving vehicle, by one of its wheels (a trailer's only when it has one) or
// its CG.
void validate_marks(Rules& rules, const std::vector<Vehicle>& vehicles,
                    const std::vector<MarkEvidence>& marks) {
  for (std::size_t k = 0; k < marks.size(); ++k) {
    const Vehicle* vehicle = moving_vehicle_of(rules, vehicles, "marks", k, marks[k].vehicle);
    const int wheel = marks[k].wheel;
    if (wheel < -1 || wheel > kTrailerWheelRT) {
      rules.add(indexed("marks", k) + ".wheel",
                "must be a wheel LF, RF, LR, RR, LT, RT or the CG (index 0 .. 5, or -1), got " +
                    std::to_string(wheel));
    } else if (vehicle && wheel >= kTrailerWheelLT && !vehicle->trailer) {
      rules.add(indexed("marks", k) + ".wheel", "wheel '" + std::string(mark_wheel_name(wheel)) +
                                                    "' is a trailer's; vehicle " + vehicle->id +
                                                    " has no trailer");
    }
  }
}

// Whether a vehicle's outline is one to judge a point or a profile against: positive, finite
// lengths with the CG inside them. Where it is not, the outline's own problems say so, and a
// comparison with it (a NaN width, say) would only add a message about nothing.
bool has_outline(const Geometry& body) {
  return body.width > 0 && body.cg_to_front > 0 && body.cg_to_rear() > 0 &&
         std::isfinite(body.length) && std::isfinite(body.width);
}

// Event data recorders: one per moving vehicle, the module inside the vehicle's outline.
void validate_edr(Rules& rules, const std::vector<Vehicle>& vehicles,
                  const std::vector<EdrEvidence>& edr) {
  for (std::size_t k = 0; k < edr.size(); ++k) {
    const Vehicle* vehicle = vehicle_of(rules, vehicles, "edr", k, edr[k].vehicle);
    if (!vehicle) continue;
    if (vehicle->fixed) {
      rules.add(indexed("edr", k) + ".vehicle",
                "vehicle '" + vehicle->id + "' is a fixed object; it has no event data recorder");
    }
    // The recorder sits inside the vehicle: its offset from the CG within the outline (judged
    // against a valid outline only; else the outline's own problems say so).
    const Geometry& body = vehicle->geometry;
    const Vec2 module = edr[k].module;
    const bool outlined = has_outline(body);
    const bool inside = module.x() <= body.cg_to_front && module.x() >= -body.cg_to_rear() &&
                        std::abs(module.y()) <= 0.5 * body.width;
    if (!vehicle->fixed && outlined && !inside) {
      rules.add(indexed("edr", k) + ".module",
                "the module at (" + value_text(module.x(), Dimension::Length) + ", " +
                    value_text(module.y(), Dimension::Length) + ") from the CG lies outside " +
                    vehicle->id + "'s outline (x from -" +
                    value_text(body.cg_to_rear(), Dimension::Length) + " to " +
                    value_text(body.cg_to_front, Dimension::Length) + ", |y| up to " +
                    value_text(0.5 * body.width, Dimension::Length) + ")");
    }
    const auto same = [&](const EdrEvidence& earlier) { return earlier.vehicle == edr[k].vehicle; };
    if (std::any_of(edr.begin(), edr.begin() + static_cast<long>(k), same)) {
      rules.add(indexed("edr", k) + ".vehicle",
                "vehicle '" + vehicle->id + "' already has an edr item; give one per vehicle");
    }
  }
}

// The words for a damaged side in a message: "V1's front", "V1's left side".
std::string side_of(const Vehicle& vehicle, Side side) {
  const std::string name(kSideNames[static_cast<std::size_t>(side)]);
  const bool across = side == Side::Front || side == Side::Rear;
  return vehicle.id + "'s " + name + (across ? "" : " side");
}

// A case's crush profile on its vehicle (judged against a valid outline, and for the values
// that meet their own limits; else those problems say what is wrong): damage wraps a corner a
// little, not metres. Its width at most the damaged side's length (the width for the front and
// rear, the length for a side) and a tenth more; its centre (the offset D) on that side, at most
// the same tenth beyond either end; each depth less than the vehicle across that side (its
// length behind the front or the rear, its width behind a side).
void crush_fits_vehicle(Rules& rules, const Vehicle& vehicle, const CrushEvidence& crush,
                        std::size_t k) {
  const Geometry& body = vehicle.geometry;
  if (!has_outline(body)) return;
  const bool across = crush.side == Side::Front || crush.side == Side::Rear;
  const double side_length = across ? body.width : body.length;
  const double depth_limit = across ? body.length : body.width;
  const double wrap = limits::kCrushWrapFraction * side_length;
  const std::string item = indexed("crush", k);
  const std::string side = side_of(vehicle, crush.side);
  const bool width_valid =
      crush.width >= limits::kMinBodyLength && crush.width <= limits::kMaxCrushWidth;
  if (width_valid && !(crush.width <= side_length + wrap)) {
    rules.require(false, item + ".width",
                  "must be at most " + value_text(side_length + wrap, kLength) +
                      ", the length of " + side + " (" + value_text(side_length, kLength) +
                      ") and a tenth more (damage wraps a corner a little, not metres)",
                  crush.width, kLength);
  }
  // The side's ends in the offset's own axis: y across the front or rear; x from the wheelbase
  // midpoint along a side (crush_position_along).
  const double centre_at_zero = crush_position_along(crush.side, crush.c1(), 0.0, 0.0, body, 0.0);
  const double low = (across ? -0.5 * body.width : -body.cg_to_rear()) - wrap - centre_at_zero;
  const double high = (across ? 0.5 * body.width : body.cg_to_front) + wrap - centre_at_zero;
  if (std::isfinite(crush.offset) && !(crush.offset >= low && crush.offset <= high)) {
    rules.require(false, item + ".offset",
                  "must put the damage centre on " + side +
                      ", at most a tenth of its length "
                      "beyond either end: between " +
                      value_text(low, kLength) + " and " + value_text(high, kLength),
                  crush.offset, kLength);
  }
  for (std::size_t i = 0; i < crush.depths.size(); ++i) {
    const double depth = crush.depths[i];
    if (depth >= 0 && depth <= limits::kMaxCrushDepth && !(depth < depth_limit)) {
      rules.require(false, item + ".depths[" + std::to_string(i) + "]",
                    "must be less than " + vehicle.id + "'s " + (across ? "length" : "width") +
                        ", " + value_text(depth_limit, kLength) + " (the vehicle across " + side +
                        ")",
                    depth, kLength);
    }
  }
}

// Each item's own rules, at its index in `list`.
template <class Item>
void items_own(Rules& rules, std::string_view list, const std::vector<Item>& items, RuleSet set) {
  for (std::size_t k = 0; k < items.size(); ++k) rules.part_at(list, k, items[k].validate(set));
}

}  // namespace

std::vector<Problem> RestEvidence::validate(RuleSet set) const {
  Rules rules(set);
  rules.sigma("sigma.position", sigma_position, Dimension::Length);
  rules.sigma("sigma.heading", sigma_heading, Dimension::Angle);
  return rules.take();
}

std::vector<Problem> MarkEvidence::validate(RuleSet set) const {
  Rules rules(set);
  rules.sigma("sigma", sigma, Dimension::Length);
  return rules.take();
}

std::vector<Problem> CrushEvidence::validate(RuleSet set) const {
  Rules rules(set);
  if (rules.of_a_case()) {
    rules.positive_within("width", width, limits::kMinBodyLength, limits::kMaxCrushWidth, kLength);
  } else {
    rules.finite("width", width, kLength);
  }
  // A run's depths finite (a measurement with its noise may be below 0); a case's 0 to 10 m.
  for (std::size_t i = 0; i < depths.size(); ++i) {
    const double depth = depths[i];
    if (!std::isfinite(depth)) {
      rules.finite(indexed("depths", i), depth, kLength);
    } else if (rules.of_a_case() && !(depth >= 0)) {
      rules.require(false, indexed("depths", i), "must be >= 0 m", depth, kLength);
    } else if (rules.of_a_case() && !(depth <= limits::kMaxCrushDepth)) {
      rules.require(false, indexed("depths", i),
                    "must be <= " + value_text(limits::kMaxCrushDepth, kLength), depth, kLength);
    }
  }
  for (std::size_t i = 0; i < zone_stiffness.size(); ++i) {
    rules.part_at("stiffness", i, crash3_values(set, zone_stiffness[i]));
  }
  rules.sigma("sigma", sigma, kLength);
  return rules.take();
}

std::vector<Problem> DepartureEvidence::validate(RuleSet set) const {
  Rules rules(set);
  if (speed) rules.case_non_negative("speed", *speed, Dimension::Speed);
  rules.sigma("sigma.direction", sigma_direction, Dimension::Angle);
  rules.sigma("sigma.speed", sigma_speed, Dimension::Speed);
  rules.sigma("sigma.yaw_rate", sigma_yaw_rate, Dimension::AngularRate);
  return rules.take();
}

std::vector<Problem> ScalarEvidence::validate(RuleSet set) const {
  Rules rules(set);
  rules.case_non_negative("value", value, Dimension::Speed);
  rules.sigma("sigma", sigma, Dimension::Speed);
  return rules.take();
}

namespace {

// A pre-crash record's rows: each time <= 0 (before the recorder's time zero) and not before
// the one before it (among the rows whose times are valid), each speed >= 0, an accelerator a
// fraction of full pedal.
void pre_crash_rows(Rules& rules, const std::vector<EdrPreCrashSample>& rows) {
  const bool of_a_case = rules.of_a_case();
  const EdrPreCrashSample* previous = nullptr;
  for (std::size_t k = 0; k < rows.size(); ++k) {
    const EdrPreCrashSample& row = rows[k];
    if (!(std::isfinite(row.time) && (row.time <= 0 || !of_a_case))) {
      rules.finite_and(row.time <= 0, indexed("pre_crash", k) + "[0]",
                       "must be <= 0 s (before time zero)", row.time, Dimension::Time);
    } else if (of_a_case) {
      if (previous != nullptr && row.time < previous->time) {
        rules.add(indexed("pre_crash", k),
                  "times must not decrease: t = " + value_text(row.time, Dimension::Time) +
                      " comes after t = " + value_text(previous->time, Dimension::Time));
      }
      previous = &row;
    }
    if (!(std::isfinite(row.speed) && (row.speed >= 0 || !of_a_case))) {
      rules.case_non_negative(indexed("pre_crash", k) + "[1]", row.speed, Dimension::Speed);
    }
    const std::optional<double>& pedal = row.accelerator;
    if (pedal && !(std::isfinite(*pedal) && ((*pedal >= 0 && *pedal <= 1) || !of_a_case))) {
      rules.finite_and(false, indexed("pre_crash", k) + "[3]",
                       "must be a fraction 0 .. 1 of full pedal", *pedal, Dimension::Dimensionless);
    }
  }
}

}  // namespace

std::vector<Problem> EdrEvidence::validate(RuleSet set) const {
  Rules rules(set);
  rules.sigma("sigma.speed", speed_sigma, Dimension::Speed);
  rules.sigma("sigma.speed_scale", speed_scale_sd, Dimension::Dimensionless);
  rules.finite("time_zero.max", time_zero_max, Dimension::Time);
  if (rules.of_a_case() && std::isfinite(time_zero_max) && !(time_zero_min <= time_zero_max)) {
    rules.finite_and(false, "time_zero.min",
                     "must be <= max (" + value_text(time_zero_max, Dimension::Time) + ")",
                     time_zero_min, Dimension::Time);
  } else {
    rules.finite("time_zero.min", time_zero_min, Dimension::Time);
  }
  // 0 allowed: the pulse's +-10 % is carried by the recorder's gain (fit/fit.md).
  rules.case_non_negative("delta_v.sigma.fraction", delta_v_sigma_fraction,
                          Dimension::Dimensionless);
  rules.sigma("delta_v.sigma.floor", delta_v_sigma_floor, Dimension::Speed);
  pre_crash_rows(rules, pre_crash);
  return rules.take();
}

std::vector<Problem> Evidence::validate(const std::vector<Vehicle>& vehicles, RuleSet set) const {
  Rules rules(set);
  validate_located(rules, vehicles, "rest", rest);
  validate_located(rules, vehicles, "positions", positions);
  validate_marks(rules, vehicles, marks);
  for (std::size_t k = 0; k < crush.size(); ++k) {
    const Vehicle* vehicle = moving_vehicle_of(rules, vehicles, "crush", k, crush[k].vehicle);
    if (vehicle && rules.of_a_case()) crush_fits_vehicle(rules, *vehicle, crush[k], k);
  }
  for (std::size_t k = 0; k < departure.size(); ++k) {
    moving_vehicle_of(rules, vehicles, "departure", k, departure[k].vehicle);
  }
  for (std::size_t k = 0; k < delta_v.size(); ++k) {
    moving_vehicle_of(rules, vehicles, "delta_v", k, delta_v[k].vehicle);
  }
  for (std::size_t k = 0; k < speed.size(); ++k) {
    moving_vehicle_of(rules, vehicles, "speed", k, speed[k].vehicle);
  }
  validate_edr(rules, vehicles, edr);
  items_own(rules, "rest", rest, set);
  items_own(rules, "positions", positions, set);
  items_own(rules, "marks", marks, set);
  items_own(rules, "crush", crush, set);
  items_own(rules, "departure", departure, set);
  items_own(rules, "delta_v", delta_v, set);
  items_own(rules, "speed", speed, set);
  items_own(rules, "edr", edr, set);
  return rules.take();
}

}  // namespace smacfit
