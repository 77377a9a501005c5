// The summary of a case's vehicles and fixed objects (tools/case/case_summary.h): mass,
// geometry, tires, structure, controls, property changes, free steering, weight transfer and
// the trailer, each value as the case writes it.
#include <array>
#include <cstddef>
#include <optional>
#include <sstream>
#include <string>
#include <string_view>
#include <vector>

#include "core/scenario.h"
#include "core/trailer.h"
#include "core/units.h"
#include "tools/case/case_summary_parts.h"

namespace smacfit::case_summary {

namespace {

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

}  // namespace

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

}  // namespace smacfit::case_summary
