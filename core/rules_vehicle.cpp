// The rules of a vehicle's inputs: the `validate()` of TimeTable, Geometry, TireProperties,
// Structure, Controls, PropertyChange, SteeringSystem, WeightTransfer, Trailer and Vehicle
// (core/scenario.h). The conventions of every rule (paths, NaN) are told in core/rules.cpp.
#include <array>
#include <cmath>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "core/limits.h"
#include "core/rule_checks.h"
#include "core/scenario.h"
#include "core/trailer.h"
#include "core/units.h"

namespace smacfit {

using rule_checks::crash3_values;
using rule_checks::indexed;
using rule_checks::kLength;
using rule_checks::Rules;
using rule_checks::stiffness_value;
using rule_checks::value_text;

namespace {

std::string wheel_field(std::string_view map, std::string_view wheel) {
  return std::string(map) + "." + std::string(wheel);
}

// A body's length that another may be compared with: > 0 and finite, and a case's within the
// limits of core/limits.h.
bool valid_body_length(const Rules& rules, double value) {
  if (!rules.of_a_case()) return value > 0 && std::isfinite(value);
  return value >= limits::kMinBodyLength && value <= limits::kMaxBodyLength;
}

// Tire values given per wheel (a vehicle's, a property change's or a trailer's, `wheels` naming
// them): friction multipliers finite and >= 0, cornering stiffnesses finite and > 0.
template <std::size_t N>
void tire_values(Rules& rules, const std::array<std::string_view, N>& wheels,
                 const std::array<std::optional<double>, N>& friction_multiplier,
                 const std::array<std::optional<double>, N>& cornering_stiffness) {
  for (std::size_t w = 0; w < N; ++w) {
    const std::optional<double>& mu = friction_multiplier[w];
    if (mu && !(*mu >= 0 && std::isfinite(*mu))) {
      rules.finite_and(*mu >= 0, wheel_field("friction_multiplier", wheels[w]), "must be >= 0", *mu,
                       Dimension::Dimensionless);
    }
    const std::optional<double>& c = cornering_stiffness[w];
    if (c && !(*c > 0 && std::isfinite(*c))) {
      rules.finite_and(*c > 0, wheel_field("cornering_stiffness", wheels[w]),
                       "must be > " + value_text(0, Dimension::CorneringStiffness), *c,
                       Dimension::CorneringStiffness);
    }
  }
}

// A brake table's rules at `map`.`wheel` ("brake.LF"): the table's own, and a case's brake
// fractions in [0, 1] at "[k][1]" (a run clamps them); a value that is not finite is the
// table's own problem. The path is built only for a problem.
void brake_table(Rules& rules, std::string_view map, std::string_view wheel,
                 const TimeTable& table) {
  Rules own;
  own.part("", table.validate());
  for (std::size_t k = 0; rules.of_a_case() && k < table.values.size(); ++k) {
    const double value = table.values[k];
    if (std::isfinite(value) && !(value >= 0 && value <= 1)) {
      own.require(false, indexed("", k) + "[1]", "must be in [0, 1]", value,
                  Dimension::Dimensionless);
    }
  }
  if (std::vector<Problem> inner = own.take(); !inner.empty()) {
    rules.part(wheel_field(map, wheel), std::move(inner));
  }
}

void check_rolling_resistance(Rules& rules, double value) {
  rules.require(value >= 0 && value < 1, "rolling_resistance", "must be >= 0 and < 1", value,
                Dimension::Dimensionless);
}

template <std::size_t N>
std::array<std::optional<double>, N> given(const std::array<double, N>& values) {
  std::array<std::optional<double>, N> out;
  for (std::size_t i = 0; i < N; ++i) out[i] = values[i];
  return out;
}

constexpr std::array<std::string_view, 2> kTrailerWheels = {"LT", "RT"};

// The axle loads of a vehicle towing `trailer`, front and rear, times its wheelbase (N m): its
// weight and the hitch load, by moments about the rear and the front axle.
std::pair<double, double> axle_moments(const Vehicle& vehicle, const Trailer& trailer) {
  const double a = vehicle.geometry.cg_to_front_axle;
  const double b = vehicle.geometry.cg_to_rear_axle();
  const double weight = vehicle.mass * kGravity;
  const double load = hitch_load(trailer);
  const double x = trailer.tractor_hitch_x;
  return {weight * b + load * (x + b), weight * a + load * (a - x)};
}

}  // namespace

std::vector<Problem> TimeTable::validate() const {
  Rules rules;
  if (times.size() != values.size()) {
    rules.add("", "has " + std::to_string(times.size()) + " times and " +
                      std::to_string(values.size()) + " values; each row is [t, value]");
    return rules.take();
  }
  for (std::size_t k = 0; k < times.size(); ++k) {
    if (!std::isfinite(times[k])) {
      rules.finite(indexed("", k) + "[0]", times[k], Dimension::Time);
    }
    if (!std::isfinite(values[k])) {
      rules.finite(indexed("", k) + "[1]", values[k], Dimension::Dimensionless);
    }
    // The lookup (at) finds a time's segment by bisection, which needs the order.
    if (k > 0 && times[k] < times[k - 1]) {
      rules.add(indexed("", k),
                "times must not decrease: t = " + value_text(times[k], Dimension::Time) +
                    " comes after t = " + value_text(times[k - 1], Dimension::Time));
    }
  }
  return rules.take();
}

std::vector<Problem> Geometry::validate_outline(RuleSet set) const {
  Rules rules(set);
  rules.body_length("length", length);
  rules.body_length("width", width);
  // Against the length only when it is valid (else its own problem says so).
  if (!valid_body_length(rules, length)) {
    rules.positive("cg_to_front", cg_to_front, Dimension::Length);
  } else if (!(cg_to_front > 0 && cg_to_front < length)) {
    rules.require(false, "cg_to_front",
                  "must be > 0 m and < length (" + value_text(length, Dimension::Length) + ")",
                  cg_to_front, Dimension::Length);
  }
  return rules.take();
}

namespace {

// The axles within the body, no negative overhang at either end: judged when the length, the
// wheelbase, the CG and the front axle are each valid.
void axles_within_body(Rules& rules, const Geometry& g) {
  const bool valid = valid_body_length(rules, g.length) && valid_body_length(rules, g.wheelbase) &&
                     g.wheelbase <= g.length && g.cg_to_front > 0 && g.cg_to_front < g.length &&
                     g.cg_to_front_axle > 0 && g.cg_to_front_axle < g.wheelbase;
  if (!valid) return;
  if (!(g.cg_to_front_axle <= g.cg_to_front)) {
    rules.require(false, "cg_to_front_axle",
                  "puts the front axle ahead of the front bumper: must be <= cg_to_front (" +
                      value_text(g.cg_to_front, kLength) + ")",
                  g.cg_to_front_axle, kLength);
  }
  if (g.cg_to_rear_axle() > g.cg_to_rear()) {
    rules.add("cg_to_front_axle", "puts the rear axle behind the rear bumper: CG to rear axle " +
                                      value_text(g.cg_to_rear_axle(), kLength) +
                                      " > CG to rear bumper " +
                                      value_text(g.cg_to_rear(), kLength));
  }
}

}  // namespace

std::vector<Problem> Geometry::validate(RuleSet set) const {
  Rules rules(set);
  rules.part("", validate_outline(set));
  rules.body_length("wheelbase", wheelbase);
  const bool wheelbase_valid = valid_body_length(rules, wheelbase);
  if (wheelbase_valid && valid_body_length(rules, length) && !(wheelbase <= length)) {
    rules.require(false, "wheelbase",
                  "must not exceed length (" + value_text(length, kLength) + ")", wheelbase,
                  kLength);
  }
  // Against the wheelbase only when it is valid (else its own problem says so).
  if (!wheelbase_valid) {
    rules.positive("cg_to_front_axle", cg_to_front_axle, kLength);
  } else if (!(cg_to_front_axle > 0 && cg_to_front_axle < wheelbase)) {
    rules.require(false, "cg_to_front_axle",
                  "must be > 0 m and < wheelbase (" + value_text(wheelbase, kLength) + ")",
                  cg_to_front_axle, kLength);
  }
  axles_within_body(rules, *this);
  rules.body_length("track_front", track_front);
  rules.body_length("track_rear", track_rear);
  return rules.take();
}

std::vector<Problem> TireProperties::validate() const {
  Rules rules;
  tire_values(rules, kWheelNames, given(friction_multiplier), cornering_stiffness);
  check_rolling_resistance(rules, rolling_resistance);
  return rules.take();
}

std::vector<Problem> Structure::validate(RuleSet set) const {
  Rules rules(set);
  for (std::size_t side = 0; side < kSideNames.size(); ++side) {
    const std::string_view name = kSideNames[side];
    if (const std::optional<double>& value = kv[side]) {
      stiffness_value(rules, wheel_field("kv", name), *value);
    }
    if (const std::optional<Crash3Stiffness>& stiffness = crash3[side]) {
      if (std::vector<Problem> inner = crash3_values(set, *stiffness); !inner.empty()) {
        rules.part(wheel_field("crash3", name), std::move(inner));
      }
    }
    if (const std::optional<double>& depth = matching_depth[side];
        depth && !(*depth > 0 && std::isfinite(*depth))) {
      rules.finite_positive(wheel_field("matching_depth", name), *depth, Dimension::Length);
    }
  }
  if (rules.of_a_case()) {
    rules.finite_and(restitution.c0 >= 0 && restitution.c0 <= 1, "restitution.c0",
                     "C(0) = c0 must be in [0, 1]", restitution.c0, Dimension::Dimensionless);
  } else {
    rules.finite("restitution.c0", restitution.c0, Dimension::Dimensionless);
  }
  rules.finite("restitution.c1", restitution.c1, Dimension::InverseLength);
  rules.finite("restitution.c2", restitution.c2, Dimension::InverseArea);
  return rules.take();
}

std::vector<Problem> Controls::validate(RuleSet set) const {
  Rules rules(set);
  if (std::vector<Problem> inner = steer.validate(); !inner.empty()) {
    rules.part("steer", std::move(inner));
  }
  for (int w = 0; w < kWheelCount; ++w) {
    brake_table(rules, "brake", kWheelNames[w], brake[w]);
  }
  return rules.take();
}

std::vector<Problem> PropertyChange::validate() const {
  Rules rules;
  if (!(time >= 0 && std::isfinite(time))) {
    rules.finite_and(time >= 0, "time", "must be >= " + value_text(0, Dimension::Time), time,
                     Dimension::Time);
  }
  Rules tires;
  tire_values(tires, kWheelNames, friction_multiplier, cornering_stiffness);
  if (rolling_resistance) check_rolling_resistance(tires, *rolling_resistance);
  rules.part("tires", tires.take());
  return rules.take();
}

std::vector<Problem> SteeringSystem::validate() const {
  Rules rules;
  if (!active()) return rules.take();
  rules.positive("inertia", inertia, Dimension::YawInertia);
  rules.non_negative("friction_torque", friction_torque, Dimension::Torque);
  const double max_stop = limits::kMaxSteeringAngleDeg * kDegToRad;
  if (!(max_angle > 0 && max_angle < max_stop)) {
    rules.require(false, "max_angle",
                  "must be > 0 deg and < " + value_text(max_stop, Dimension::Angle), max_angle,
                  Dimension::Angle);
  }
  if (!(pneumatic_trail >= 0 && pneumatic_trail < limits::kMaxPneumaticTrail)) {
    rules.require(
        false, "pneumatic_trail",
        "must be >= 0 m and < " + value_text(limits::kMaxPneumaticTrail, Dimension::Length),
        pneumatic_trail, Dimension::Length);
  }
  return rules.take();
}

std::vector<Problem> WeightTransfer::validate() const {
  Rules rules;
  if (!enabled) return rules.take();
  // Negative: the collision force acts above the CG (an underride).
  if (!(std::abs(arm) < limits::kMaxPitchArm)) {
    const std::string bound = value_text(limits::kMaxPitchArm, Dimension::Length);
    rules.require(false, "arm", "must be > -" + bound + " and < " + bound, arm, Dimension::Length);
  }
  rules.positive("frequency", frequency, Dimension::Frequency);
  rules.non_negative("damping_ratio", damping_ratio, Dimension::Dimensionless);
  return rules.take();
}

namespace {

// A trailer's body: mass, inertia, outline, and the axle behind its CG and under it.
void trailer_body(Rules& rules, const Trailer& t) {
  rules.positive_within("mass", t.mass, limits::kMinMass, limits::kMaxMass, Dimension::Mass);
  rules.positive_within("yaw_inertia", t.yaw_inertia, limits::kMinYawInertia,
                        limits::kMaxYawInertia, Dimension::YawInertia);
  rules.body_length("geometry.length", t.length);
  rules.body_length("geometry.width", t.width);
  const bool length_valid = valid_body_length(rules, t.length);
  if (!length_valid) {
    rules.positive("geometry.cg_to_front", t.cg_to_front, kLength);
  } else if (!(t.cg_to_front > 0 && t.cg_to_front < t.length)) {
    rules.require(false, "geometry.cg_to_front",
                  "must be > 0 m and < length (" + value_text(t.length, kLength) + ")",
                  t.cg_to_front, kLength);
  }
  rules.body_length("geometry.track", t.track);
  if (!(t.axle_x < 0 && std::isfinite(t.axle_x))) {
    rules.finite_and(t.axle_x < 0, "geometry.axle_x", "must be < 0 m (behind the trailer CG)",
                     t.axle_x, kLength);
  } else if (length_valid && t.cg_to_front > 0 && t.cg_to_front < t.length &&
             !(t.axle_x >= -t.cg_to_rear())) {
    rules.require(false, "geometry.axle_x",
                  "must lie under the trailer: at least -" + value_text(t.cg_to_rear(), kLength) +
                      " (its CG to its rear face)",
                  t.axle_x, kLength);
  }
}

// The hitch on the trailer's own scale: ahead of the axle and of the CG, and (a king-pin under the
// front, or a drawbar's eye ahead of it) within one trailer length of the front face.
void trailer_hitch(Rules& rules, const Trailer& t) {
  const bool axle_valid = t.axle_x < 0 && std::isfinite(t.axle_x);
  const bool ahead = t.hitch_x > 0 && (!axle_valid || t.hitch_x > t.axle_x);
  if (!(ahead && std::isfinite(t.hitch_x))) {
    const std::string requirement =
        axle_valid ? "must be > 0 m and > axle_x (" + value_text(t.axle_x, kLength) + ")"
                   : "must be > 0 m";
    rules.finite_and(ahead, "hitch.trailer_x", requirement, t.hitch_x, kLength);
  } else if (t.length > 0 && t.cg_to_front > 0 && !(t.hitch_x <= t.cg_to_front + t.length)) {
    rules.require(
        false, "hitch.trailer_x",
        "must be at most the CG's distance to the front face plus the trailer's length (" +
            value_text(t.cg_to_front + t.length, kLength) + ")",
        t.hitch_x, kLength);
  }
  rules.finite("hitch.x", t.tractor_hitch_x, kLength);
}

// The articulation: stops within a half turn, the second beyond the first (compared with the
// first when it is a number), the stop moment, friction and jackknife angle.
void trailer_articulation(Rules& rules, const Trailer& t) {
  constexpr Dimension kAngle = Dimension::Angle;
  const double half_turn = limits::kMaxArticulationStopDeg * kDegToRad;
  if (!(t.stop_start > 0 && t.stop_start < half_turn)) {
    rules.finite_and(false, "articulation.stops[0]",
                     "must be > 0 deg and < " + value_text(half_turn, kAngle), t.stop_start,
                     kAngle);
  }
  const bool start_read = !std::isnan(t.stop_start);
  const double after = start_read ? t.stop_start : 0.0;
  if (!(t.stop_end > after && t.stop_end <= half_turn)) {
    const std::string beyond =
        start_read ? "must be > the start (" + value_text(t.stop_start, kAngle) + ")"
                   : "must be > 0 deg";
    rules.finite_and(false, "articulation.stops[1]",
                     beyond + " and <= " + value_text(half_turn, kAngle), t.stop_end, kAngle);
  }
  rules.positive("articulation.stop_moment", t.stop_moment, Dimension::Torque);
  rules.non_negative("articulation.friction", t.articulation_friction, Dimension::Torque);
  if (!(t.jackknife_angle > 0 && std::isfinite(t.jackknife_angle))) {
    rules.finite_and(t.jackknife_angle > 0, "articulation.jackknife", "must be > 0 deg",
                     t.jackknife_angle, kAngle);
  }
}

}  // namespace

std::vector<Problem> Trailer::validate(RuleSet set) const {
  Rules rules(set);
  trailer_body(rules, *this);
  trailer_hitch(rules, *this);
  trailer_articulation(rules, *this);
  Rules tires;
  tire_values(tires, kTrailerWheels, given(friction_multiplier), cornering_stiffness);
  rules.part("tires", tires.take());
  for (std::size_t w = 0; w < brake.size(); ++w) {
    brake_table(rules, "controls.brake", kTrailerWheels[w], brake[w]);
  }
  if (structure) rules.part("structure", structure->validate(set));
  return rules.take();
}

namespace {

// The hitch on the towing vehicle: on it, or on a drawbar at most limits::kMaxHitchBehindRear
// behind its rear bumper (judged against a valid outline only); and its load must leave both of
// the vehicle's axles loaded (moments about the axles), judged only when the hitch and the axle
// lie on their sides of the trailer CG and the masses and the axles it weighs are valid (else
// their own problems say so).
void vehicle_hitch(Rules& rules, const Vehicle& vehicle, const Trailer& trailer) {
  const Geometry& g = vehicle.geometry;
  const double x = trailer.tractor_hitch_x;
  const double rearmost = -g.cg_to_rear() - limits::kMaxHitchBehindRear;
  const bool outlined =
      valid_body_length(rules, g.length) && g.cg_to_front > 0 && g.cg_to_front < g.length;
  if (rules.of_a_case() && outlined && std::isfinite(x) && !(x > rearmost && x < g.cg_to_front)) {
    rules.require(false, "trailer.hitch.x",
                  "must lie on the vehicle, at most " +
                      value_text(limits::kMaxHitchBehindRear, kLength) +
                      " behind its rear bumper: > " + value_text(rearmost, kLength) +
                      " and < cg_to_front (" + value_text(g.cg_to_front, kLength) + ")",
                  x, kLength);
    return;
  }
  const double a = g.cg_to_front_axle;
  const bool weighable =
      vehicle.mass > 0 && trailer.mass > 0 && a > 0 && a < g.wheelbase && std::isfinite(x);
  if (!(weighable && trailer.hitch_x > trailer.axle_x && trailer.axle_x < 0)) return;
  const auto [front, rear] = axle_moments(vehicle, trailer);
  if (!(front > 0) || !(rear > 0)) {
    const bool front_lifted = !(front > 0);
    rules.add("trailer.hitch.x",
              "the hitch at x = " + value_text(x, kLength) +
                  " lifts an axle of the vehicle off the road (the " +
                  (front_lifted ? "front" : "rear") + " axle would carry " +
                  value_text((front_lifted ? front : rear) / g.wheelbase, Dimension::Force) + ")");
  }
}

// A vehicle's property changes: each one's rules, and their order.
void vehicle_changes(Rules& rules, const std::vector<PropertyChange>& changes) {
  for (std::size_t k = 0; k < changes.size(); ++k) {
    rules.part_at("changes", k, changes[k].validate());
    // The engine applies the changes in list order (next_change), so an entry out of order
    // would be held back until the later one before it comes due.
    if (k > 0 && changes[k].time < changes[k - 1].time) {
      rules.add(
          indexed("changes", k) + ".time",
          "changes must be sorted by time: t = " + value_text(changes[k].time, Dimension::Time) +
              " comes after t = " + value_text(changes[k - 1].time, Dimension::Time));
    }
  }
}

}  // namespace

std::vector<Problem> Vehicle::validate(RuleSet set) const {
  Rules rules(set);
  if (fixed) {
    rules.part("geometry", geometry.validate_outline(set));
  } else {
    rules.positive_within("mass", mass, limits::kMinMass, limits::kMaxMass, Dimension::Mass);
    rules.positive_within("yaw_inertia", yaw_inertia, limits::kMinYawInertia,
                          limits::kMaxYawInertia, Dimension::YawInertia);
    rules.part("geometry", geometry.validate(set));
    rules.part("tires", tires.validate());
    rules.part("controls", controls.validate(set));
    vehicle_changes(rules, changes);
  }
  if (structure) rules.part("structure", structure->validate(set));
  rules.part("steering", steering.validate());
  rules.part("weight_transfer", weight_transfer.validate());
  if (!trailer) return rules.take();
  if (fixed) rules.add("trailer", "a fixed object cannot tow a trailer");
  rules.part("trailer", trailer->validate(set));
  vehicle_hitch(rules, *this, *trailer);
  return rules.take();
}

}  // namespace smacfit
