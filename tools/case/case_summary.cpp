#include "tools/case/case_summary.h"

#include <array>
#include <iomanip>
#include <optional>
#include <sstream>
#include <string_view>
#include <utility>
#include <vector>

#include "core/units.h"
#include "fit/parameters.h"
#include "tools/case/case_document.h"
#include "tools/case/input_text.h"

namespace smacfit {

namespace {

std::string number(double value) { return number_text(value); }

// An SI value as read: angles in deg, with its SI unit ("4.5 m", "30 deg", "0.75").
std::string si_text(double si, Dimension dimension) {
  const std::string unit(display_unit(dimension));
  const bool angle = dimension == Dimension::Angle || dimension == Dimension::AngularRate;
  return number(angle ? si * kRadToDeg : si) + (unit.empty() ? "" : " " + unit);
}

// An unknown's bound as read: in its display unit (deg for angles, as si_to_display gives it).
std::string bound_text(Dimension dimension, double value_si) {
  const std::string_view unit = display_unit(dimension);
  return number(si_to_display(dimension, value_si)) + (unit.empty() ? "" : " ") + std::string(unit);
}

// How the summary writes a quantity. Without a document (the `summary` of `check --json`, the
// run's texts) it is SI as read. `check`'s echo (cases/case-format.md, "Display units") writes a
// value the case gives with a unit other than its SI one as written, with the SI value beside
// ("4478 lb [2031.2 kg]"), and a plain number or a derived value in the display system: SI, or
// in US units the US value with the SI value beside ("14.7638 ft [4.5 m]").
class Echo {
 public:
  Echo() = default;
  Echo(const CaseDocument* document, UnitSystem units) : document_(document), units_(units) {}

  // `si` of `dimension`, as the case writes it at `field` (a path as the reader names fields;
  // empty for a derived value).
  std::string operator()(double si, Dimension dimension, const std::string& field = "") const {
    return shown(si, dimension, shown_unit(dimension, units_), field, si_text(si, dimension));
  }
  // A crush depth or width: in inches in US units.
  std::string crush(double si, const std::string& field = "") const {
    return shown(si, Dimension::Length, shown_crush_unit(units_), field,
                 si_text(si, Dimension::Length));
  }
  // An unknown's bound or prior, as read in its display unit (bound_text).
  std::string bound(double si, Dimension dimension, const std::string& field = "") const;
  // "(x, y) m", the coordinates read from `x_field` and `y_field`.
  std::string point(const Vec2& p, const std::string& x_field = "",
                    const std::string& y_field = "") const {
    return coordinates({p}, {{x_field, y_field}});
  }
  // "(x, y), (x, y) m" of a list of points [[x, y], ...] read from `field`.
  // `separator` between the points: ", " or " -> " (a line's two points).
  std::string points(const std::vector<Vec2>& list, const std::string& field = "",
                     const std::string& separator = ", ") const;
  // Crush depths "d1, d2, ... m" (inches in US units) read from the list at `field`.
  std::string depths(const std::vector<double>& list, const std::string& field) const;
  // `a` when the case has a value there, else `b` (a field with two spellings).
  std::string either(const std::string& a, const std::string& b) const {
    return document_ && document_->find(a).IsDefined() ? a : b;
  }

 private:
  // The text at `field` when the case writes it with a unit other than the SI one.
  std::optional<std::string> written(const std::string& field, Dimension dimension) const;
  // `as_read` is the value's SI text.
  std::string shown(double si, Dimension dimension, const ShownUnit& unit, const std::string& field,
                    const std::string& as_read) const;
  // Points, each coordinate read from its pair of `fields`: as written with the list as read
  // beside when any is written with a unit, else in the display system.
  std::string coordinates(const std::vector<Vec2>& list,
                          const std::vector<std::pair<std::string, std::string>>& fields,
                          const std::string& separator = ", ") const;

  const CaseDocument* document_ = nullptr;
  UnitSystem units_ = UnitSystem::Si;
};

std::optional<std::string> Echo::written(const std::string& field, Dimension dimension) const {
  if (!document_ || field.empty()) return std::nullopt;
  const DocumentNode node = document_->find(field);
  if (!node.IsScalar()) return std::nullopt;
  const std::string text = node.Scalar();
  const std::size_t begin = text.find_first_not_of(' ');
  if (begin == std::string::npos) return std::nullopt;
  const std::string trimmed = text.substr(begin, text.find_last_not_of(' ') - begin + 1);
  const std::size_t unit_at = trimmed.find_first_not_of("+-0123456789.eE");
  if (unit_at == std::string::npos || unit_at == 0) return std::nullopt;  // a plain number
  const std::size_t unit_begin = trimmed.find_first_not_of(' ', unit_at);
  const std::string unit = unit_begin == std::string::npos ? "" : trimmed.substr(unit_begin);
  if (unit.empty() || unit_factor(dimension, unit) == 1.0) return std::nullopt;  // SI as written
  return trimmed;
}

std::string Echo::shown(double si, Dimension dimension, const ShownUnit& unit,
                        const std::string& field, const std::string& as_read) const {
  if (const std::optional<std::string> text = written(field, dimension)) {
    return *text + " [" + as_read + "]";
  }
  if (unit.name == display_unit(dimension)) return as_read;
  return number(si * unit.per_si) + " " + std::string(unit.name) + " [" + as_read + "]";
}

std::string Echo::coordinates(const std::vector<Vec2>& list,
                              const std::vector<std::pair<std::string, std::string>>& fields,
                              const std::string& separator) const {
  const ShownUnit unit = shown_unit(Dimension::Length, units_);
  const std::string si_unit(display_unit(Dimension::Length));
  const auto coordinate = [&](double si, const std::string& field) {
    const std::optional<std::string> text = written(field, Dimension::Length);
    return text ? *text : number(si) + " " + si_unit;
  };
  std::string as_read;
  std::string as_written;
  std::string in_unit;
  bool any_written = false;
  for (std::size_t i = 0; i < list.size(); ++i) {
    const auto& [x_field, y_field] = fields[i];
    any_written = any_written || written(x_field, Dimension::Length).has_value() ||
                  written(y_field, Dimension::Length).has_value();
    const std::string next = i == 0 ? "(" : separator + "(";
    as_read += next + number(list[i].x()) + ", " + number(list[i].y()) + ")";
    as_written +=
        next + coordinate(list[i].x(), x_field) + ", " + coordinate(list[i].y(), y_field) + ")";
    in_unit +=
        next + number(list[i].x() * unit.per_si) + ", " + number(list[i].y() * unit.per_si) + ")";
  }
  const std::string read = as_read + " " + si_unit;
  if (any_written) return as_written + " [" + read + "]";
  if (unit.name == si_unit) return read;
  return in_unit + " " + std::string(unit.name) + " [" + read + "]";
}

std::string Echo::points(const std::vector<Vec2>& list, const std::string& field,
                         const std::string& separator) const {
  std::vector<std::pair<std::string, std::string>> fields;
  for (std::size_t i = 0; i < list.size(); ++i) {
    const std::string at = field.empty() ? "" : field + "[" + std::to_string(i) + "]";
    fields.emplace_back(at.empty() ? "" : at + "[0]", at.empty() ? "" : at + "[1]");
  }
  return coordinates(list, fields, separator);
}

std::string Echo::bound(double si, Dimension dimension, const std::string& field) const {
  return shown(si, dimension, shown_unit(dimension, units_), field, bound_text(dimension, si));
}

std::string Echo::depths(const std::vector<double>& list, const std::string& field) const {
  const ShownUnit unit = shown_crush_unit(units_);
  const std::string si_unit(display_unit(Dimension::Length));
  std::string as_read;
  std::string as_written;
  std::string in_unit;
  bool any_written = false;
  for (std::size_t i = 0; i < list.size(); ++i) {
    const std::string next = i == 0 ? "" : ", ";
    const std::optional<std::string> text =
        written(field + "[" + std::to_string(i) + "]", Dimension::Length);
    any_written = any_written || text.has_value();
    as_read += next + number(list[i]);
    as_written += next + (text ? *text : number(list[i]) + " " + si_unit);
    in_unit += next + number(list[i] * unit.per_si);
  }
  const std::string read = as_read + " " + si_unit;
  if (any_written) return as_written + " [" + read + "]";
  if (unit.name == si_unit) return read;
  return in_unit + " " + std::string(unit.name) + " [" + read + "]";
}

std::string seconds(double time) { return number(time) + " s"; }

std::string vehicle_id(const Scenario& scenario, int index) {
  if (index < 0 || index >= static_cast<int>(scenario.vehicles.size())) return "?";
  return scenario.vehicles[static_cast<std::size_t>(index)].id;
}

std::string at(const std::string& path, std::size_t index) {
  return path + "[" + std::to_string(index) + "]";
}

// "t 0 s: 0, t 0.4 s: 12" with each value shown by `value_text`.
template <class ValueText>
std::string table(const TimeTable& values, ValueText value_text) {
  std::string text;
  for (std::size_t i = 0; i < values.times.size(); ++i) {
    if (i > 0) text += ", ";
    text += seconds(values.times[i]) + ": " + value_text(values.values[i]);
  }
  return text;
}

bool same_table(const TimeTable& a, const TimeTable& b) {
  return a.times == b.times && a.values == b.values;
}

// The trailer's wheels, as the case names them.
constexpr std::array<std::string_view, 2> kTrailerWheelNames = {"LT", "RT"};

// " LF 40000 N/rad, RF default, ...": cornering stiffnesses per wheel.
template <std::size_t N>
std::string stiffness_per_wheel(const std::array<std::optional<double>, N>& values,
                                const std::array<std::string_view, N>& wheels) {
  std::string text;
  for (std::size_t wheel = 0; wheel < N; ++wheel) {
    text += std::string(wheel > 0 ? "," : "") + " " + std::string(wheels[wheel]) + " ";
    text += values[wheel] ? number(*values[wheel]) + " N/rad" : std::string("default");
  }
  return text;
}

// " LF 1, RF 1, ...": a dimensionless value per wheel.
template <std::size_t N>
std::string number_per_wheel(const std::array<double, N>& values,
                             const std::array<std::string_view, N>& wheels) {
  std::string text;
  for (std::size_t wheel = 0; wheel < N; ++wheel) {
    text += std::string(wheel > 0 ? "," : "") + " " + std::string(wheels[wheel]) + " " +
            number(values[wheel]);
  }
  return text;
}

void describe_tires(std::ostringstream& out, const TireProperties& tires) {
  out << "    tires (LF, RF, LR, RR):\n      cornering stiffness:"
      << stiffness_per_wheel(tires.cornering_stiffness, kWheelNames)
      << "\n      friction multiplier:" << number_per_wheel(tires.friction_multiplier, kWheelNames)
      << "\n      rolling resistance: " << number(tires.rolling_resistance)
      << " of the tire load\n";
}

// `indent` is that of the structure line: a vehicle's, or deeper for its trailer's; `path` the
// structure's field.
void describe_structure(std::ostringstream& out, const Echo& e,
                        const std::optional<Structure>& structure, const std::string& path,
                        const std::string& indent = "    ") {
  if (!structure) {
    out << indent << "structure: none given (no crush stiffness)\n";
    return;
  }
  out << indent << "structure:\n";
  for (std::size_t side = 0; side < kSideNames.size(); ++side) {
    const auto& kv = structure->kv[side];
    const auto& crash3 = structure->crash3[side];
    if (!kv && !crash3) continue;
    const std::string name(kSideNames[side]);
    out << indent << "  " << name << ":";
    if (kv) {
      out << " kv "
          << e(*kv, Dimension::ForcePerArea, e.either(path + ".kv." + name, path + ".kv"));
    } else {
      out << " kv derived from CRASH3";
    }
    if (crash3) {
      const std::string at = path + ".crash3." + name;
      out << ", CRASH3 A " << e(crash3->A, Dimension::ForcePerLength, at + ".A") << ", B "
          << e(crash3->B, Dimension::ForcePerArea, at + ".B") << ", G "
          << e(crash3->G(), Dimension::Force);
    }
    out << "\n";
  }
  const Restitution& restitution = structure->restitution;
  const std::string at = path + ".restitution";
  out << indent << "  restitution C = c0 - c1 d + c2 d^2: c0 " << number(restitution.c0) << ", c1 "
      << e(restitution.c1, Dimension::InverseLength, at + ".c1") << ", c2 "
      << e(restitution.c2, Dimension::InverseArea, at + ".c2") << "\n";
}

template <std::size_t N>
bool any_table(const std::array<TimeTable, N>& tables) {
  bool any = false;
  for (const TimeTable& t : tables) any = any || !t.empty();
  return any;
}

// One line for all wheels when their tables agree, else one per wheel with a table.
template <std::size_t N>
void describe_brakes(std::ostringstream& out, const std::array<TimeTable, N>& brakes,
                     const std::array<std::string_view, N>& wheels, const std::string& indent) {
  const auto fraction = [](double value) { return number(value); };
  bool all_same = true;
  for (const TimeTable& brake : brakes) all_same = all_same && same_table(brake, brakes[0]);
  if (all_same) {
    out << indent
        << "brake (fraction of available friction), all wheels: " << table(brakes[0], fraction)
        << "\n";
    return;
  }
  for (std::size_t wheel = 0; wheel < N; ++wheel) {
    if (brakes[wheel].empty()) continue;
    out << indent << "brake (fraction of available friction), " << wheels[wheel] << ": "
        << table(brakes[wheel], fraction) << "\n";
  }
}

void describe_controls(std::ostringstream& out, const Controls& controls) {
  const auto degree_value = [](double radians) { return si_text(radians, Dimension::Angle); };
  const bool any_brake = any_table(controls.brake);
  if (controls.steer.empty() && !any_brake) {
    out << "    controls: none (free rolling, wheels straight)\n";
    return;
  }
  out << "    controls:\n";
  if (!controls.steer.empty()) {
    out << "      steer (front road-wheel angle): " << table(controls.steer, degree_value) << "\n";
  }
  if (any_brake) describe_brakes(out, controls.brake, kWheelNames, "      ");
}

// Shown only when the steering is free at some time (mode off: the steer table alone).
void describe_steering(std::ostringstream& out, const Echo& e, const SteeringSystem& steering,
                       const std::string& path) {
  if (!steering.active()) return;
  out << "    steering: ";
  switch (steering.mode) {
    case SteeringSystem::Mode::Free:
      out << "free from t = 0 (free)";
      break;
    case SteeringSystem::Mode::AfterTable:
      out << "the steer table, free after its last entry (after_table)";
      break;
    case SteeringSystem::Mode::FromContact:
      out << "the steer table, free from the first contact (from_contact)";
      break;
    case SteeringSystem::Mode::Off:
      break;
  }
  out << "\n      inertia " << e(steering.inertia, Dimension::YawInertia, path + ".inertia")
      << ", friction torque "
      << e(steering.friction_torque, Dimension::Torque, path + ".friction_torque")
      << ", stops at +-" << e(steering.max_angle, Dimension::Angle, path + ".max_angle")
      << ", pneumatic trail "
      << e(steering.pneumatic_trail, Dimension::Length, path + ".pneumatic_trail") << "\n";
}

void describe_weight_transfer(std::ostringstream& out, const Echo& e,
                              const WeightTransfer& transfer, const std::string& path) {
  if (!transfer.enabled) return;
  out << "    weight transfer (pitch): arm " << e(transfer.arm, Dimension::Length, path + ".arm")
      << " (CG above the collision force), natural frequency "
      << e(transfer.frequency, Dimension::Frequency, path + ".frequency") << ", damping ratio "
      << number(transfer.damping_ratio) << "\n";
}

void describe_trailer_body(std::ostringstream& out, const Echo& e, const Trailer& trailer,
                           const std::string& path) {
  const std::string g = path + ".geometry.";
  out << "\n      mass " << e(trailer.mass, Dimension::Mass, path + ".mass") << ", yaw inertia "
      << e(trailer.yaw_inertia, Dimension::YawInertia, path + ".yaw_inertia") << "\n";
  out << "      geometry: length " << e(trailer.length, Dimension::Length, g + "length")
      << ", width " << e(trailer.width, Dimension::Length, g + "width") << ", CG to front "
      << e(trailer.cg_to_front, Dimension::Length, g + "cg_to_front") << ", CG to rear "
      << e(trailer.cg_to_rear(), Dimension::Length) << "\n                axle x "
      << e(trailer.axle_x, Dimension::Length, g + "axle_x") << ", track "
      << e(trailer.track, Dimension::Length, g + "track") << "\n";
  out << "      hitch: x " << e(trailer.tractor_hitch_x, Dimension::Length, path + ".hitch.x")
      << " in the vehicle axes, "
      << e(trailer.hitch_x, Dimension::Length, path + ".hitch.trailer_x")
      << " in the trailer axes\n";
  // Static equilibrium of the trailer on its hitch and axle.
  const double span = trailer.hitch_x - trailer.axle_x;
  if (span > 0) {
    const double weight = trailer.mass * kGravity;
    const double axle_load = weight * trailer.hitch_x / span;
    out << "      static loads: trailer axle " << e(axle_load, Dimension::Force) << ", hitch "
        << e(weight - axle_load, Dimension::Force) << " (of the trailer's weight "
        << e(weight, Dimension::Force) << ")\n";
  }
}

void describe_trailer(std::ostringstream& out, const Echo& e, const Trailer& trailer,
                      const std::string& path) {
  out << "    trailer";
  if (!trailer.description.empty()) out << " - " << trailer.description;
  describe_trailer_body(out, e, trailer, path);
  out << "      tires (LT, RT):\n        cornering stiffness:"
      << stiffness_per_wheel(trailer.cornering_stiffness, kTrailerWheelNames)
      << "\n        friction multiplier:"
      << number_per_wheel(trailer.friction_multiplier, kTrailerWheelNames) << "\n";
  if (any_table(trailer.brake)) {
    describe_brakes(out, trailer.brake, kTrailerWheelNames, "      ");
  }
  const std::string a = path + ".articulation.";
  out << "      articulation: friction "
      << e(trailer.articulation_friction, Dimension::Torque, a + "friction")
      << "; stop moment from 0 at " << e(trailer.stop_start, Dimension::Angle, a + "stops[0]")
      << " to " << e(trailer.stop_moment, Dimension::Torque, a + "stop_moment") << " at "
      << e(trailer.stop_end, Dimension::Angle, a + "stops[1]") << "; jackknife beyond "
      << e(trailer.jackknife_angle, Dimension::Angle, a + "jackknife") << "\n";
  describe_structure(out, e, trailer.structure, path + ".structure", "      ");
}

void describe_changes(std::ostringstream& out, const std::vector<PropertyChange>& changes) {
  for (const PropertyChange& change : changes) {
    out << "    change at " << seconds(change.time) << ":";
    bool first = true;
    const auto separator = [&first]() {
      const char* text = first ? " " : "; ";
      first = false;
      return text;
    };
    for (std::size_t wheel = 0; wheel < kWheelCount; ++wheel) {
      if (change.friction_multiplier[wheel]) {
        out << separator() << kWheelNames[wheel] << " friction multiplier "
            << number(*change.friction_multiplier[wheel]);
      }
      if (change.cornering_stiffness[wheel]) {
        out << separator() << kWheelNames[wheel] << " cornering stiffness "
            << number(*change.cornering_stiffness[wheel]) << " N/rad";
      }
    }
    if (change.rolling_resistance) {
      out << separator() << "rolling resistance " << number(*change.rolling_resistance);
    }
    if (first) out << " nothing";
    out << "\n";
  }
}

void describe_fixed_object(std::ostringstream& out, const Echo& e, const Vehicle& vehicle,
                           const std::string& path) {
  const Geometry& g = vehicle.geometry;
  const std::string at = path + ".geometry.";
  out << "\n    fixed object (infinite mass, never moves): length "
      << e(g.length, Dimension::Length, at + "length") << ", width "
      << e(g.width, Dimension::Length, at + "width") << ", reference point "
      << e(g.cg_to_front, Dimension::Length, at + "cg_to_front") << " behind its front face\n";
  if (vehicle.structure) {
    describe_structure(out, e, vehicle.structure, path + ".structure");
  } else {
    out << "    structure: rigid\n";
  }
}

void describe_geometry(std::ostringstream& out, const Echo& e, const Geometry& g,
                       const std::string& path) {
  const std::string at = path + ".geometry.";
  const auto length = [&](double si, const std::string& field = "") {
    return e(si, Dimension::Length, field);
  };
  out << "    geometry: length " << length(g.length, at + "length") << ", width "
      << length(g.width, at + "width") << ", CG to front "
      << length(g.cg_to_front, at + "cg_to_front") << ", CG to rear " << length(g.cg_to_rear())
      << "\n              wheelbase " << length(g.wheelbase, at + "wheelbase")
      << ", a (CG to front axle) " << length(g.cg_to_front_axle, at + "cg_to_front_axle")
      << ", b (CG to rear axle) " << length(g.cg_to_rear_axle()) << "\n              track front "
      << length(g.track_front, e.either(at + "track_front", at + "track")) << ", rear "
      << length(g.track_rear, e.either(at + "track_rear", at + "track")) << "\n";
}

void describe_vehicle(std::ostringstream& out, const Echo& e, const Vehicle& vehicle,
                      std::size_t index) {
  const std::string path = at("vehicles", index);
  out << "  " << vehicle.id;
  if (!vehicle.description.empty()) out << " - " << vehicle.description;
  if (vehicle.fixed) return describe_fixed_object(out, e, vehicle, path);
  out << "\n    mass " << e(vehicle.mass, Dimension::Mass, path + ".mass") << ", yaw inertia "
      << e(vehicle.yaw_inertia, Dimension::YawInertia, path + ".yaw_inertia") << "\n";
  describe_geometry(out, e, vehicle.geometry, path);
  describe_tires(out, vehicle.tires);
  describe_structure(out, e, vehicle.structure, path + ".structure");
  describe_controls(out, vehicle.controls);
  describe_changes(out, vehicle.changes);
  describe_steering(out, e, vehicle.steering, path + ".steering");
  describe_weight_transfer(out, e, vehicle.weight_transfer, path + ".weight_transfer");
  if (vehicle.trailer) describe_trailer(out, e, *vehicle.trailer, path + ".trailer");
}

void describe_surface(std::ostringstream& out, const Echo& e, const Surface& surface) {
  out << "Surface: friction " << number(surface.friction);
  if (surface.speed_decrement != 0) {
    out << ", decreasing with speed by "
        << e(surface.speed_decrement, Dimension::InverseSpeed, "surface.friction_decrement");
  }
  out << "\n";
  for (std::size_t i = 0; i < surface.zones.size(); ++i) {
    const FrictionZone& zone = surface.zones[i];
    const std::string path = at("surface.zones", i);
    out << "  zone " << i + 1;
    if (!zone.name.empty()) out << " \"" << zone.name << "\"";
    out << ": friction " << number(zone.friction) << ", ";
    if (zone.kind == FrictionZone::Kind::Polygon) {
      out << "polygon " << e.points(zone.polygon, path + ".polygon");
    } else {
      const std::string through = path + ".half_plane.through";
      out << "half plane " << (zone.right_side ? "right" : "left") << " of the line "
          << e.points({zone.line_from, zone.line_to}, through, " -> ");
    }
    out << "\n";
  }
}

void describe_start(std::ostringstream& out, const Echo& e, const Scenario& scenario) {
  out << "Start (t = 0):\n";
  for (std::size_t i = 0; i < scenario.start.size() && i < scenario.vehicles.size(); ++i) {
    const StartState& s = scenario.start[i];
    const std::string path = "start." + scenario.vehicles[i].id + ".";
    out << "  " << scenario.vehicles[i].id << ": x " << e(s.x, Dimension::Length, path + "x")
        << ", y " << e(s.y, Dimension::Length, path + "y") << ", heading "
        << e(s.heading, Dimension::Angle, path + "heading") << ", speed "
        << e(s.speed, Dimension::Speed, path + "speed") << ", sideslip "
        << e(s.sideslip, Dimension::Angle, path + "sideslip") << ", yaw rate "
        << e(s.yaw_rate, Dimension::AngularRate, path + "yaw_rate");
    if (scenario.vehicles[i].trailer) {
      out << ", articulation " << e(s.articulation, Dimension::Angle, path + "articulation")
          << ", articulation rate "
          << e(s.articulation_rate, Dimension::AngularRate, path + "articulation_rate");
    }
    out << "\n";
  }
}

void describe_constraint_parts(std::ostringstream& out, const Echo& e, const ImpulsiveConstraint& c,
                               const std::string& path) {
  if (c.max_impulse > 0) {
    const std::string at = path + ".linear.";
    out << "    linear: stiffness " << e(c.stiffness, Dimension::ForcePerLength, at + "stiffness")
        << ", damping " << e(c.damping, Dimension::Damping, at + "damping") << ", releases beyond "
        << e(c.max_impulse, Dimension::Impulse, at + "max_impulse") << "\n";
  }
  if (c.max_angular_impulse > 0) {
    const std::string at = path + ".angular.";
    out << "    angular: stiffness "
        << e(c.angular_stiffness, Dimension::RotationalStiffness, at + "stiffness") << ", damping "
        << e(c.angular_damping, Dimension::RotationalDamping, at + "damping")
        << ", releases beyond "
        << e(c.max_angular_impulse, Dimension::AngularImpulse, at + "max_impulse") << "\n";
  }
}

// Shown only when the case has constraints.
void describe_constraints(std::ostringstream& out, const Echo& e, const Scenario& scenario) {
  if (scenario.constraints.empty()) return;
  out << "Constraints:\n";
  for (std::size_t k = 0; k < scenario.constraints.size(); ++k) {
    const ImpulsiveConstraint& c = scenario.constraints[k];
    const std::string path = at("constraints", k);
    const std::string first = vehicle_id(scenario, c.vehicle);
    out << "  \"" << c.name << "\": " << first << " to "
        << (c.other < 0 ? std::string("ground") : vehicle_id(scenario, c.other)) << " at "
        << e.point(c.point, path + ".point[0]", path + ".point[1]") << " in " << first
        << "'s axes, "
        << (c.start ? "from " + e(*c.start, Dimension::Time, path + ".start")
                    : std::string("from the first contact"))
        << " for " << e(c.duration, Dimension::Time, path + ".duration") << "\n";
    describe_constraint_parts(out, e, c, path);
  }
}

void describe_simulation(std::ostringstream& out, const Echo& e,
                         const SimulationSettings& settings) {
  const auto time = [&](double si, const std::string& field) {
    return e(si, Dimension::Time, "simulation." + field);
  };
  out << "Simulation: max time " << time(settings.max_time, "max_time") << "; dt trajectory "
      << time(settings.dt_trajectory, "dt.trajectory") << ", collision "
      << time(settings.dt_collision, "dt.collision") << ", separation "
      << time(settings.dt_separation, "dt.separation") << " (for "
      << time(settings.separation_window, "separation_window") << " after contact)"
      << "\n  inter-vehicle friction " << number(settings.inter_vehicle_friction)
      << " (full above a sliding speed of "
      << e(settings.inter_vehicle_friction_speed, Dimension::Speed,
           "simulation.inter_vehicle_friction_speed")
      << "); radial vectors every "
      << e(settings.vector_spacing, Dimension::Angle, "simulation.vector_spacing")
      << "; at rest below " << e(settings.rest_speed, Dimension::Speed, "simulation.rest.speed")
      << " and " << e(settings.rest_yaw_rate, Dimension::AngularRate, "simulation.rest.yaw_rate")
      << "\n";
}

void describe_positions(std::ostringstream& out, const Echo& e, const Scenario& scenario,
                        const std::vector<RestEvidence>& items, const std::string& path,
                        std::string_view label) {
  for (std::size_t k = 0; k < items.size(); ++k) {
    const RestEvidence& item = items[k];
    const std::string field = at(path, k) + ".";
    out << "  " << label << " " << vehicle_id(scenario, item.vehicle)
        << (item.trailer ? " trailer" : "") << ": "
        << e.point(item.position, field + "x", field + "y");
    if (item.heading) out << ", heading " << e(*item.heading, Dimension::Angle, field + "heading");
    out << " (sigma " << e(item.sigma_position, Dimension::Length, field + "sigma.position");
    if (item.heading) {
      out << ", " << e(item.sigma_heading, Dimension::Angle, field + "sigma.heading");
    }
    out << ")\n";
  }
}

void describe_crush(std::ostringstream& out, const Echo& e, const Scenario& scenario,
                    const CrushEvidence& crush, const std::string& path) {
  out << "  crush " << vehicle_id(scenario, crush.vehicle) << " "
      << kSideNames[static_cast<std::size_t>(crush.side)] << ": width "
      << e.crush(crush.width, path + ".width") << ", offset "
      << e.crush(crush.offset, path + ".offset") << ", depths "
      << e.depths(crush.depths, path + ".depths") << ", C1 at the "
      << kCrushEndNames[static_cast<std::size_t>(crush.c1())] << " end"
      << (crush.c1_end ? "" : " (the default)");
  if (crush.pdof) out << ", PDOF " << e(*crush.pdof, Dimension::Angle, path + ".pdof");
  out << " (sigma " << e.crush(crush.sigma, path + ".sigma") << ")\n";
  for (std::size_t i = 0; i < crush.zone_stiffness.size(); ++i) {
    const std::string zone = at(path + ".stiffness", i);
    out << "    zone " << i + 1 << ": A "
        << e(crush.zone_stiffness[i].A, Dimension::ForcePerLength, zone + ".A") << ", B "
        << e(crush.zone_stiffness[i].B, Dimension::ForcePerArea, zone + ".B") << "\n";
  }
}

void describe_departure(std::ostringstream& out, const Echo& e, const Scenario& scenario,
                        const DepartureEvidence& departure, const std::string& path) {
  const std::string f = path + ".";
  out << "  departure " << vehicle_id(scenario, departure.vehicle) << ": direction "
      << e(departure.direction, Dimension::Angle, f + "direction");
  if (departure.speed) out << ", speed " << e(*departure.speed, Dimension::Speed, f + "speed");
  if (departure.yaw_rate) {
    out << ", yaw rate " << e(*departure.yaw_rate, Dimension::AngularRate, f + "yaw_rate");
  }
  out << " (sigma " << e(departure.sigma_direction, Dimension::Angle, f + "sigma.direction");
  if (departure.speed) {
    out << ", " << e(departure.sigma_speed, Dimension::Speed, f + "sigma.speed");
  }
  if (departure.yaw_rate) {
    out << ", " << e(departure.sigma_yaw_rate, Dimension::AngularRate, f + "sigma.yaw_rate");
  }
  out << ")\n";
}

void describe_scalars(std::ostringstream& out, const Echo& e, const Scenario& scenario,
                      const std::vector<ScalarEvidence>& items, const std::string& path,
                      const std::string& label) {
  for (std::size_t k = 0; k < items.size(); ++k) {
    const std::string f = at(path, k) + ".";
    out << "  " << label << vehicle_id(scenario, items[k].vehicle) << ": "
        << e(items[k].value, Dimension::Speed, f + "value") << " (sigma "
        << e(items[k].sigma, Dimension::Speed, f + "sigma") << ")\n";
  }
}

void describe_edr(std::ostringstream& out, const Echo& e, const Scenario& scenario,
                  const EdrEvidence& edr, const std::string& path) {
  out << "  edr " << vehicle_id(scenario, edr.vehicle) << ": module at "
      << e.point(edr.module, path + ".module[0]", path + ".module[1]") << "; delta-V "
      << edr.longitudinal.times.size() << " longitudinal and " << edr.lateral.times.size()
      << " lateral samples (sigma " << number(edr.delta_v_sigma_fraction) << " of |dv|, at least "
      << e(edr.delta_v_sigma_floor, Dimension::Speed) << "); " << edr.pre_crash.size()
      << " pre-crash samples (sigma " << e(edr.speed_sigma, Dimension::Speed) << ", calibration sd "
      << number(edr.speed_scale_sd) << "); time zero " << number(edr.time_zero_min) << " .. "
      << number(edr.time_zero_max) << " s after first contact\n";
}

void describe_evidence(std::ostringstream& out, const Echo& e, const Scenario& scenario) {
  const Evidence& evidence = scenario.evidence;
  const bool empty = evidence.rest.empty() && evidence.positions.empty() &&
                     evidence.marks.empty() && evidence.crush.empty() &&
                     evidence.departure.empty() && evidence.delta_v.empty() &&
                     evidence.speed.empty() && evidence.edr.empty();
  if (empty) {
    out << "Evidence: none\n";
    return;
  }
  out << "Evidence:\n";
  describe_positions(out, e, scenario, evidence.rest, "evidence.rest", "rest");
  describe_positions(out, e, scenario, evidence.positions, "evidence.positions", "position");
  for (std::size_t k = 0; k < evidence.marks.size(); ++k) {
    const MarkEvidence& mark = evidence.marks[k];
    const std::string path = at("evidence.marks", k);
    out << "  mark " << vehicle_id(scenario, mark.vehicle) << " " << mark_wheel_name(mark.wheel)
        << ": " << e.points(mark.points, path + ".points") << " (sigma "
        << e(mark.sigma, Dimension::Length, path + ".sigma") << ")\n";
  }
  for (std::size_t k = 0; k < evidence.crush.size(); ++k) {
    describe_crush(out, e, scenario, evidence.crush[k], at("evidence.crush", k));
  }
  for (std::size_t k = 0; k < evidence.departure.size(); ++k) {
    describe_departure(out, e, scenario, evidence.departure[k], at("evidence.departure", k));
  }
  describe_scalars(out, e, scenario, evidence.delta_v, "evidence.delta_v", "delta-V ");
  describe_scalars(out, e, scenario, evidence.speed, "evidence.speed", "speed at t = 0 ");
  for (std::size_t k = 0; k < evidence.edr.size(); ++k) {
    describe_edr(out, e, scenario, evidence.edr[k], at("evidence.edr", k));
  }
}

void describe_unknowns(std::ostringstream& out, const Echo& e, const FitSpec& fit) {
  if (fit.unknowns.empty()) {
    out << "  unknowns: default (the start speed of every vehicle, 0 .. "
        << e.bound(60.0, Dimension::Speed) << ")\n";
  }
  for (std::size_t k = 0; k < fit.unknowns.size(); ++k) {
    const UnknownSpec& unknown = fit.unknowns[k];
    const Dimension dimension = unknown_dimension(unknown.kind);
    const std::string path = at("fit.unknowns", k) + ".";
    const auto bound = [&](double si, const char* key) {
      return e.bound(si, dimension, path + key);
    };
    out << "  unknown " << unknown.name << ":";
    if (unknown.min) out << " min " << bound(*unknown.min, "min");
    if (unknown.max) out << (unknown.min ? "," : "") << " max " << bound(*unknown.max, "max");
    if (unknown.within) {
      out << (unknown.min || unknown.max ? "," : "") << " within +-"
          << bound(*unknown.within, "within") << " of the start value";
    }
    if (unknown.prior) out << (unknown.min || unknown.max || unknown.within ? "," : "") << " prior";
    if (!unknown.min && !unknown.max && !unknown.within && !unknown.prior) {
      out << " no bounds given";
    }
    out << "\n";
  }
}

void describe_fit(std::ostringstream& out, const Echo& e, const Scenario& scenario,
                  const FitSpec& fit) {
  out << "Fit: optimizer " << fit.optimizer << ", " << fit.starts << " start"
      << (fit.starts == 1 ? "" : "s") << ", random seed " << fit.random_seed << "\n";
  if (fit.max_wall_seconds) {
    out << "  the run stops after " << number(*fit.max_wall_seconds) << " s of wall-clock time\n";
  }
  if (fit.max_evaluations) {
    out << "  the run stops after " << *fit.max_evaluations << " evaluations\n";
  }
  describe_unknowns(out, e, fit);
  // What the fit will vary, with the default nuisance parameters and every prior as it will
  // be used (fit/fit.md).
  const ModelUncertaintySpec& model = fit.model_uncertainty;
  out << "  model uncertainty: nuisance " << (model.automatic ? "auto" : "none");
  for (const std::string& name : model.fixed) out << ", " << name << " fixed";
  out << "; crush model error: common offset sd " << e.crush(model.crush_offset_sd) << ", shape sd "
      << number(model.crush_shape_fraction) << " x the deepest crush; departure impulse error sd "
      << number(model.impulse_fraction) << " x the CRASH3 impulse\n";
  std::vector<Problem> problems;
  const ParameterSet parameters = build_parameters(scenario, fit, &problems);
  for (const Unknown& u : parameters.unknowns) {
    if (!u.prior) continue;
    const auto shown = [&](double si) { return e.bound(si, u.dimension); };
    out << "  prior " << u.name << ": "
        << (u.prior->log_normal ? "log-normal, median " + number(u.prior->mean) + ", sd of ln " +
                                      number(u.prior->sd)
                                : "normal, " + shown(u.prior->mean) + " +- " + shown(u.prior->sd))
        << ", range " << shown(u.lower) << " .. " << shown(u.upper)
        << (u.nuisance ? " (nuisance parameter)" : "") << "\n";
  }
}

std::string_view steering_mode_name(SteeringSystem::Mode mode) {
  switch (mode) {
    case SteeringSystem::Mode::Off:
      return "off";
    case SteeringSystem::Mode::Free:
      return "free";
    case SteeringSystem::Mode::AfterTable:
      return "after_table";
    case SteeringSystem::Mode::FromContact:
      return "from_contact";
  }
  return "?";
}

void describe_vehicle_extensions(std::ostringstream& out, const Echo& e, const Vehicle& vehicle,
                                 const VehicleOutcome& outcome) {
  if (vehicle.steering.active()) {
    const SteeringSystem& st = vehicle.steering;
    out << vehicle.id << " steering (" << steering_mode_name(st.mode) << "; inertia "
        << e(st.inertia, Dimension::YawInertia) << ", friction "
        << e(st.friction_torque, Dimension::Torque) << ", stops +-"
        << e(st.max_angle, Dimension::Angle) << ", trail "
        << e(st.pneumatic_trail, Dimension::Length) << "): "
        << (outcome.steering_free_from >= 0 ? "free from " + seconds(outcome.steering_free_from)
                                            : std::string("never free"))
        << ", final road-wheel angle " << e(outcome.final_steer, Dimension::Angle) << "\n";
  }
  if (vehicle.weight_transfer.enabled) {
    const WeightTransfer& w = vehicle.weight_transfer;
    out << vehicle.id << " weight transfer after impact: pitch mode " << number(w.frequency)
        << " Hz, damping ratio " << number(w.damping_ratio) << ", force line "
        << e(w.arm, Dimension::Length) << " below the CG\n";
  }
}

void describe_trailer_outcome(std::ostringstream& out, const Echo& e,
                              const TrailerOutcome& trailer) {
  const VehicleState& s = trailer.body.final_state;
  const auto angle = [&e](double radians) { return e(radians, Dimension::Angle); };
  out << trailer.body.id << ": " << (trailer.body.at_rest ? "at rest" : "still moving") << " at "
      << e.point(s.position) << ", heading " << angle(s.heading) << "; articulation "
      << angle(trailer.articulation) << " (largest " << angle(trailer.max_articulation)
      << "), hitch gap at most " << e(trailer.max_hitch_gap, Dimension::Length);
  if (trailer.jackknifed) out << "; JACKKNIFE at " << seconds(trailer.jackknife_time);
  if (trailer.body.contact) {
    out << "; struck: delta-V " << e(trailer.body.delta_v, Dimension::Speed) << ", PDOF "
        << angle(trailer.body.pdof);
  }
  out << "\n";
}

// The road geometry of the diagram, when the case has one: what it holds and where it came from.
void describe_site(std::ostringstream& out, const SiteGeometry& site) {
  if (site.empty()) return;
  out << "Site (drawn under the vehicles, not simulated): " << site.lines.size()
      << (site.lines.size() == 1 ? " line, " : " lines, ") << site.polygons.size()
      << (site.polygons.size() == 1 ? " polygon, " : " polygons, ") << site.point_count()
      << " points\n";
  if (site.survey) {
    out << "  survey: " << printable(site.survey->path) << " (" << site.survey->points
        << " points, sha256 " << site.survey->sha256 << ")\n";
  }
}

std::string describe_case(const CaseFile& case_file, const Echo& e) {
  const Scenario& scenario = case_file.scenario;
  std::ostringstream out;
  out << "Case: " << scenario.name << "\n";
  if (!case_file.path.empty()) out << "  file: " << printable(case_file.path) << "\n";
  if (!case_file.sha256.empty()) out << "  sha256: " << case_file.sha256 << "\n";
  if (!scenario.notes.empty()) {
    const std::size_t end = scenario.notes.find_last_not_of(" \n");
    out << "  notes: " << scenario.notes.substr(0, end + 1) << "\n";
  }
  describe_surface(out, e, scenario.surface);
  describe_site(out, case_file.site);
  out << "Vehicles (" << scenario.vehicles.size() << "):\n";
  for (std::size_t i = 0; i < scenario.vehicles.size(); ++i) {
    describe_vehicle(out, e, scenario.vehicles[i], i);
  }
  describe_start(out, e, scenario);
  describe_simulation(out, e, scenario.simulation);
  describe_constraints(out, e, scenario);
  describe_evidence(out, e, scenario);
  describe_fit(out, e, scenario, case_file.fit);
  return out.str();
}

}  // namespace

std::string describe_extension_results(const Scenario& scenario, const SimulationResult& result,
                                       UnitSystem units) {
  const Echo e(nullptr, units);
  std::ostringstream out;
  for (std::size_t i = 0; i < scenario.vehicles.size() && i < result.vehicles.size(); ++i) {
    describe_vehicle_extensions(out, e, scenario.vehicles[i], result.vehicles[i]);
  }
  for (const TrailerOutcome& trailer : result.trailers) describe_trailer_outcome(out, e, trailer);
  if (!scenario.constraints.empty()) {
    describe_constraints(out, e, scenario);
    for (std::size_t k = 0; k < result.constraints.size(); ++k) {
      const ConstraintOutcome& c = result.constraints[k];
      out << "  \"" << c.name << "\" acted: ";
      if (!c.opened) {
        out << "never opened\n";
        continue;
      }
      out << "open " << seconds(c.opened_at) << " to " << seconds(c.closed_at)
          << (c.released ? " (released: capacity used up)" : "") << "; delivered "
          << e(c.linear_impulse, Dimension::Impulse) << " linear, "
          << e(c.angular_impulse, Dimension::AngularImpulse) << " angular; work " << number(c.work)
          << " J\n";
    }
  }
  return out.str();
}

std::string describe_case(const CaseFile& case_file) { return describe_case(case_file, Echo()); }

std::string describe_case(const CaseFile& case_file, UnitSystem units) {
  return describe_case(case_file, Echo(case_file.document.get(), units));
}

}  // namespace smacfit
