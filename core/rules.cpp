// The rules of the model's inputs, once: the `validate()` of each struct of core/scenario.h.
//
// Each returns the problems of its own fields, named by their path relative to the struct as
// the case format spells it ("wheelbase", "dt.collision", "articulation.stops[1]"); a struct
// that holds another prefixes its part's paths ("geometry.wheelbase"), up to the Scenario
// ("vehicles[1].geometry.wheelbase"). simulate() refuses a scenario with any problem; the case
// reader locates each problem in the file by its path (tools/case/case_rules.cpp).
//
// The conditions are written as !(value > 0) and the like, so that a NaN fails them.
#include <algorithm>
#include <cmath>
#include <sstream>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "core/limits.h"
#include "core/scenario.h"
#include "core/trailer.h"
#include "core/units.h"

namespace smacfit {

namespace {

constexpr Dimension kLength = Dimension::Length;

// An SI value as the user reads it, with its unit ("2.7 m", "25 deg"); nan and inf bare.
std::string value_text(double value_si, Dimension dimension) {
  if (!std::isfinite(value_si)) return number_text(value_si);
  std::string text = number_text(si_to_display(dimension, value_si));
  const std::string_view unit = display_unit(dimension);
  if (!unit.empty()) {
    text += ' ';
    text += unit;
  }
  return text;
}

// `path` under `prefix`: "geometry" + "wheelbase" is "geometry.wheelbase", "changes" + "[2]"
// is "changes[2]", and a problem of the part itself (no path) is at the prefix.
std::string joined_path(std::string_view prefix, const std::string& path) {
  if (path.empty()) return std::string(prefix);
  if (prefix.empty()) return path;
  std::string joined(prefix);
  if (path.front() != '[') joined += '.';
  return joined + path;
}

std::string indexed(std::string_view list, std::size_t index) {
  return std::string(list) + "[" + std::to_string(index) + "]";
}

// The problems of one struct. Nothing is built (no string, no allocation) while the rules hold:
// simulate() runs them before every run, thousands of times in a fit.
class Rules {
 public:
  explicit Rules(RuleSet set = RuleSet::Run) : set_(set) {}

  // The rules of a case (RuleSet::Case): the limits of what a case may state, besides a run's.
  bool of_a_case() const { return set_ == RuleSet::Case; }

  void add(std::string field, std::string message) {
    problems_.push_back({std::move(field), std::move(message)});
  }

  // Unless `holds`: "<requirement>, got <value>".
  void require(bool holds, std::string_view field, std::string_view requirement, double value,
               Dimension dimension) {
    if (!holds) {
      add(std::string(field), std::string(requirement) + ", got " + value_text(value, dimension));
    }
  }

  void positive(std::string_view field, double value, Dimension dimension) {
    if (!(value > 0)) {
      require(false, field, "must be > " + value_text(0, dimension), value, dimension);
    }
  }

  void non_negative(std::string_view field, double value, Dimension dimension) {
    if (!(value >= 0)) {
      require(false, field, "must be >= " + value_text(0, dimension), value, dimension);
    }
  }

  void finite_positive(std::string_view field, double value, Dimension dimension) {
    if (!(value > 0 && std::isfinite(value))) {
      require(false, field, "must be finite and > " + value_text(0, dimension), value, dimension);
    }
  }

  void finite_non_negative(std::string_view field, double value, Dimension dimension) {
    if (!(value >= 0 && std::isfinite(value))) {
      require(false, field, "must be finite and >= " + value_text(0, dimension), value, dimension);
    }
  }

  void finite(std::string_view field, double value, Dimension dimension) {
    if (!std::isfinite(value)) require(false, field, "must be finite", value, dimension);
  }

  // A finite value, and unless `holds` of it: "<requirement>, got <value>".
  void finite_and(bool holds, std::string_view field, std::string_view requirement, double value,
                  Dimension dimension) {
    if (!std::isfinite(value)) {
      require(false, field, "must be finite", value, dimension);
    } else {
      require(holds, field, requirement, value, dimension);
    }
  }

  // Finite and > 0 ("must be > 0 m", or "must be finite" for a value that is no finite number).
  void positive_finite(std::string_view field, double value, Dimension dimension) {
    if (!(value > 0 && std::isfinite(value))) {
      finite_and(value > 0, field, "must be > " + value_text(0, dimension), value, dimension);
    }
  }

  // Finite and >= 0, told as positive_finite is.
  void non_negative_finite(std::string_view field, double value, Dimension dimension) {
    if (!(value >= 0 && std::isfinite(value))) {
      finite_and(value >= 0, field, "must be >= " + value_text(0, dimension), value, dimension);
    }
  }

  // A case's value finite and >= 0; a run's finite (a measurement with its noise may be below 0).
  void case_non_negative(std::string_view field, double value, Dimension dimension) {
    if (of_a_case()) {
      non_negative_finite(field, value, dimension);
    } else {
      finite(field, value, dimension);
    }
  }

  // > 0, and a case's within [low, high] (core/limits.h): a value outside is not any real
  // vehicle's, and would take the arithmetic out of the finite range.
  void positive_within(std::string_view field, double value, double low, double high,
                       Dimension dimension) {
    if (!(value > 0)) {
      positive(field, value, dimension);
    } else if (of_a_case() && !(value >= low && value <= high)) {
      require(
          false, field,
          "must be between " + value_text(low, dimension) + " and " + value_text(high, dimension),
          value, dimension);
    }
  }

  void body_length(std::string_view field, double value) {
    positive_within(field, value, limits::kMinBodyLength, limits::kMaxBodyLength,
                    Dimension::Length);
  }

  // The problems of a part, at their paths under `prefix`.
  void part(std::string_view prefix, std::vector<Problem> inner) {
    for (Problem& problem : inner) {
      problem.field = joined_path(prefix, problem.field);
      problems_.push_back(std::move(problem));
    }
  }

  // The same for the part at `list[index]`, its path built only when it has problems.
  void part_at(std::string_view list, std::size_t index, std::vector<Problem> inner) {
    if (!inner.empty()) part(indexed(list, index), std::move(inner));
  }

  std::vector<Problem> take() { return std::move(problems_); }

 private:
  RuleSet set_;
  std::vector<Problem> problems_;
};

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

// CRASH3 B or SMAC Kv at `field`: finite and > 0; a case's also within the limits of a stiffness.
void stiffness_value(Rules& rules, std::string_view field, double value) {
  constexpr Dimension kPerArea = Dimension::ForcePerArea;
  if (rules.of_a_case()) {
    rules.positive_within(field, value, limits::kMinStiffness, quantity_limit(kPerArea), kPerArea);
  } else if (!(value > 0 && std::isfinite(value))) {
    rules.finite_positive(field, value, kPerArea);
  }
}

// CRASH3 A, B of a side or a zone: A finite and >= 0, B as stiffness_value; at "A", "B".
std::vector<Problem> crash3_values(RuleSet set, const Crash3Stiffness& stiffness) {
  Rules rules(set);
  if (!(stiffness.A >= 0 && std::isfinite(stiffness.A))) {
    rules.finite_and(stiffness.A >= 0, "A",
                     "must be >= " + value_text(0, Dimension::ForcePerLength), stiffness.A,
                     Dimension::ForcePerLength);
  }
  stiffness_value(rules, "B", stiffness.B);
  return rules.take();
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

std::vector<Problem> FrictionZone::validate() const {
  Rules rules;
  rules.finite_non_negative("friction", friction, Dimension::Dimensionless);
  // A half plane's line needs a direction (a point that is no number is its own problem).
  if (kind == Kind::HalfPlane && line_from == line_to) {
    rules.add("half_plane.through", "the two points must differ, got (" +
                                        number_text(line_from.x()) + ", " +
                                        number_text(line_from.y()) + ") twice");
  }
  return rules.take();
}

std::vector<Problem> Surface::validate() const {
  Rules rules;
  rules.finite_non_negative("friction", friction, Dimension::Dimensionless);
  rules.finite_non_negative("friction_decrement", speed_decrement, Dimension::InverseSpeed);
  for (std::size_t k = 0; k < zones.size(); ++k) rules.part_at("zones", k, zones[k].validate());
  return rules.take();
}

std::vector<Problem> ImpulsiveConstraint::validate(RuleSet set) const {
  Rules rules(set);
  if (!(duration > 0 && std::isfinite(duration))) {
    rules.finite_and(duration > 0, "duration", "must be > " + value_text(0, Dimension::Time),
                     duration, Dimension::Time);
  }
  if (start && !(*start >= 0 && std::isfinite(*start))) {
    rules.finite_and(*start >= 0, "start", "must be >= " + value_text(0, Dimension::Time), *start,
                     Dimension::Time);
  }
  // A part with a capacity but neither spring nor damper would hold rigidly.
  if (max_impulse > 0 && !(stiffness > 0 || damping > 0)) {
    rules.add("linear", "needs stiffness or damping (or both) > 0");
  }
  if (max_angular_impulse > 0 && !(angular_stiffness > 0 || angular_damping > 0)) {
    rules.add("angular", "needs stiffness or damping (or both) > 0");
  }
  // A capacity, finite; a case's > 0 for a part with a spring or a damper, which would release
  // at once (a run takes it for no part). A capacity that is no number, or a case's part without
  // one, is its own problem, not the want of a part.
  const bool sprung = stiffness > 0 || damping > 0;
  const bool angular_sprung = angular_stiffness > 0 || angular_damping > 0;
  const auto capacity = [&rules](std::string_view field, double value, bool held,
                                 Dimension dimension) {
    if (held && rules.of_a_case() && !(value > 0)) {
      rules.positive(field, value, dimension);
    } else {
      rules.finite(field, value, dimension);
    }
  };
  capacity("linear.max_impulse", max_impulse, sprung, Dimension::Impulse);
  capacity("angular.max_impulse", max_angular_impulse, angular_sprung, Dimension::AngularImpulse);
  const bool case_part = rules.of_a_case() && (sprung || angular_sprung);
  if (!(max_impulse > 0) && !(max_angular_impulse > 0) && !std::isnan(max_impulse) &&
      !std::isnan(max_angular_impulse) && !case_part) {
    rules.add("", "needs a linear or an angular part (with a max_impulse > 0)");
  }
  rules.non_negative("linear.stiffness", stiffness, Dimension::ForcePerLength);
  rules.non_negative("linear.damping", damping, Dimension::Damping);
  rules.non_negative("angular.stiffness", angular_stiffness, Dimension::RotationalStiffness);
  rules.non_negative("angular.damping", angular_damping, Dimension::RotationalDamping);
  return rules.take();
}

std::vector<Problem> SimulationSettings::validate() const {
  Rules rules;
  rules.finite_positive("max_time", max_time, Dimension::Time);
  rules.finite_positive("dt.trajectory", dt_trajectory, Dimension::Time);
  rules.finite_positive("dt.collision", dt_collision, Dimension::Time);
  rules.finite_positive("dt.separation", dt_separation, Dimension::Time);
  // The limits that bound a run's time and memory (core/limits.h). A field already reported
  // as not positive is not reported again.
  const auto within = [&rules](double value, double low, double high, std::string_view field) {
    if (value > 0 && std::isfinite(value) && !(value >= low && value <= high)) {
      std::ostringstream message;
      message << "must be >= " << low << " s and <= " << high << " s, got " << value << " s";
      rules.add(std::string(field), message.str());
    }
  };
  within(max_time, 0, limits::kMaxRunTime, "max_time");
  within(dt_trajectory, limits::kMinTimeStep, limits::kMaxTimeStep, "dt.trajectory");
  within(dt_collision, limits::kMinTimeStep, limits::kMaxTimeStep, "dt.collision");
  within(dt_separation, limits::kMinTimeStep, limits::kMaxTimeStep, "dt.separation");
  const double smallest_step = std::min({dt_trajectory, dt_collision, dt_separation});
  if (max_time > 0 && smallest_step > 0 && std::isfinite(max_time) &&
      max_time <= limits::kMaxRunTime && smallest_step >= limits::kMinTimeStep &&
      max_time / smallest_step > limits::kMaxSteps) {
    std::ostringstream message;
    message << "a run of " << max_time << " s at the smallest time step (" << smallest_step
            << " s) may take " << max_time / smallest_step << " steps, more than the limit of "
            << limits::kMaxSteps << "; shorten max_time or lengthen the steps";
    rules.add("max_time", message.str());
  }
  rules.finite_positive("rest.speed", rest_speed, Dimension::Speed);
  rules.finite_positive("rest.yaw_rate", rest_yaw_rate, Dimension::AngularRate);
  rules.non_negative("separation_window", separation_window, Dimension::Time);
  rules.non_negative("inter_vehicle_friction", inter_vehicle_friction, Dimension::Dimensionless);
  // The friction's null band divides the sliding speed.
  rules.finite_positive("inter_vehicle_friction_speed", inter_vehicle_friction_speed,
                        Dimension::Speed);
  // The periphery's radial vectors go once round the body at this spacing.
  const double vectors = 2.0 * kPi / vector_spacing;
  rules.require(vector_spacing >= 0.1 * kDegToRad && vector_spacing <= 5.0 * kDegToRad &&
                    std::abs(vectors - std::round(vectors)) < 1e-6,
                "vector_spacing",
                "must be between 0.1 and 5 deg and divide 360 deg into a whole number of vectors",
                vector_spacing, Dimension::Angle);
  return rules.take();
}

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
    const bool outlined = body.width > 0 && body.cg_to_front > 0 && body.cg_to_rear() > 0;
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

// Each item's own rules, at its index in `list`.
template <class Item>
void items_own(Rules& rules, std::string_view list, const std::vector<Item>& items, RuleSet set) {
  for (std::size_t k = 0; k < items.size(); ++k) rules.part_at(list, k, items[k].validate(set));
}

}  // namespace

std::vector<Problem> RestEvidence::validate(RuleSet set) const {
  Rules rules(set);
  rules.positive_finite("sigma.position", sigma_position, Dimension::Length);
  rules.positive_finite("sigma.heading", sigma_heading, Dimension::Angle);
  return rules.take();
}

std::vector<Problem> MarkEvidence::validate(RuleSet set) const {
  Rules rules(set);
  rules.positive_finite("sigma", sigma, Dimension::Length);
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
  rules.positive_finite("sigma", sigma, kLength);
  return rules.take();
}

std::vector<Problem> DepartureEvidence::validate(RuleSet set) const {
  Rules rules(set);
  if (speed) rules.case_non_negative("speed", *speed, Dimension::Speed);
  rules.positive_finite("sigma.direction", sigma_direction, Dimension::Angle);
  rules.positive_finite("sigma.speed", sigma_speed, Dimension::Speed);
  rules.positive_finite("sigma.yaw_rate", sigma_yaw_rate, Dimension::AngularRate);
  return rules.take();
}

std::vector<Problem> ScalarEvidence::validate(RuleSet set) const {
  Rules rules(set);
  rules.case_non_negative("value", value, Dimension::Speed);
  rules.positive_finite("sigma", sigma, Dimension::Speed);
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
  rules.positive_finite("sigma.speed", speed_sigma, Dimension::Speed);
  rules.positive_finite("sigma.speed_scale", speed_scale_sd, Dimension::Dimensionless);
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
  rules.positive_finite("delta_v.sigma.floor", delta_v_sigma_floor, Dimension::Speed);
  pre_crash_rows(rules, pre_crash);
  return rules.take();
}

std::vector<Problem> Evidence::validate(const std::vector<Vehicle>& vehicles, RuleSet set) const {
  Rules rules(set);
  validate_located(rules, vehicles, "rest", rest);
  validate_located(rules, vehicles, "positions", positions);
  validate_marks(rules, vehicles, marks);
  for (std::size_t k = 0; k < crush.size(); ++k) {
    moving_vehicle_of(rules, vehicles, "crush", k, crush[k].vehicle);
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

std::vector<Problem> StartState::validate(RuleSet set) const {
  Rules rules(set);
  rules.finite("x", x, Dimension::Length);
  rules.finite("y", y, Dimension::Length);
  rules.finite("heading", heading, Dimension::Angle);
  if (rules.of_a_case() && std::isfinite(speed) && !(speed >= 0)) {
    rules.require(false, "speed", "must be >= " + value_text(0, Dimension::Speed), speed,
                  Dimension::Speed);
  }
  rules.finite("speed", speed, Dimension::Speed);
  rules.finite("sideslip", sideslip, Dimension::Angle);
  rules.finite("yaw_rate", yaw_rate, Dimension::AngularRate);
  rules.finite("articulation", articulation, Dimension::Angle);
  rules.finite("articulation_rate", articulation_rate, Dimension::AngularRate);
  return rules.take();
}

std::vector<Problem> Scenario::validate(RuleSet set) const {
  Rules rules(set);
  rules.part("simulation", simulation.validate());
  if (vehicles.size() > limits::kMaxVehicles) {
    rules.add("vehicles", "at most " + std::to_string(limits::kMaxVehicles) +
                              " vehicles and objects (every pair is checked for contact), got " +
                              std::to_string(vehicles.size()));
  }
  if (start.size() != vehicles.size()) {
    rules.add("start", "one entry per vehicle is required: " + std::to_string(vehicles.size()) +
                           " vehicles, " + std::to_string(start.size()) + " start states");
  }
  for (std::size_t i = 0; i < vehicles.size(); ++i) {
    rules.part_at("vehicles", i, vehicles[i].validate(set));
  }
  // The start states, at the case format's "start.<vehicle id>".
  for (std::size_t i = 0; i < start.size() && i < vehicles.size(); ++i) {
    std::vector<Problem> problems = start[i].validate(set);
    if (!problems.empty()) rules.part("start." + vehicles[i].id, std::move(problems));
    // A case's fixed object does not move (a run ignores its start's speed and yaw rate).
    const StartState& s = start[i];
    const bool moving = (std::isfinite(s.speed) && s.speed != 0.0) ||
                        (std::isfinite(s.yaw_rate) && s.yaw_rate != 0.0);
    if (rules.of_a_case() && vehicles[i].fixed && moving) {
      rules.add("start." + vehicles[i].id, "vehicle '" + vehicles[i].id +
                                               "' is a fixed object: its speed and yaw_rate "
                                               "must be 0");
    }
  }
  const int vehicle_count = static_cast<int>(vehicles.size());
  // Each constraint's own rules, whichever vehicles it joins.
  for (std::size_t k = 0; k < constraints.size(); ++k) {
    const ImpulsiveConstraint& c = constraints[k];
    if (c.vehicle < 0 || c.vehicle >= vehicle_count || c.other >= vehicle_count ||
        c.other == c.vehicle || c.other < -1) {
      rules.add(indexed("constraints", k) + ".between",
                "needs two different vehicles (or a vehicle and the ground)");
    } else if (vehicles[c.vehicle].fixed) {
      rules.add(indexed("constraints", k) + ".between",
                "the first body cannot be fixed (" + vehicles[c.vehicle].id +
                    " is a fixed object); name the moving vehicle first");
    }
    rules.part_at("constraints", k, c.validate(set));
  }
  rules.part("surface", surface.validate());
  rules.part("evidence", evidence.validate(vehicles, set));
  return rules.take();
}

}  // namespace smacfit
