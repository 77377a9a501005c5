#include "tools/report/crash_report.h"

#include <cmath>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include "core/stiffness.h"
#include "core/units.h"
#include "tools/case/input_text.h"
#include "tools/report/results_json.h"
#include "tools/report/text_format.h"
#include "tools/report/warning_text.h"

namespace smacfit {

namespace {

// ---- Formatting ---------------------------------------------------------------------------

// The system the report being written leads with (crash_report sets it for its own thread): SI
// with inch-pound in brackets, or US with SI in brackets. A thread's, so that reports written at
// once on several threads (batch, Python) do not mix.
thread_local UnitSystem t_units = UnitSystem::Si;

bool us() { return t_units == UnitSystem::Us; }

// "a [b]": the leading system's text first.
std::string both(const std::string& si, const std::string& us_text) {
  return us() ? us_text + " [" + si + "]" : si + " [" + us_text + "]";
}

std::string signed_fixed(double value, int decimals) {
  return (value >= 0 ? "+" : "") + fixed(value, decimals);
}

double foot_pounds(double joules) {
  return joules / (unit_factor(Dimension::Length, "ft").value_or(1.0) *
                   unit_factor(Dimension::Force, "lbf").value_or(1.0));
}

std::string deg(double radians, int decimals = 1) {
  return fixed(radians * kRadToDeg, decimals) + " deg";
}

std::string deg_per_s(double radians_per_second, int decimals = 1) {
  return fixed(radians_per_second * kRadToDeg, decimals) + " deg/s";
}

// "8.95 m/s (32.2 km/h, 20.0 mph)"; US: "20.0 mph (8.95 m/s, 32.2 km/h)"
std::string speed_text(double meters_per_second) {
  if (us()) {
    return fixed(in_unit(meters_per_second, Dimension::Speed, "mph"), 1) + " mph (" +
           fixed(meters_per_second, 2) + " m/s, " +
           fixed(in_unit(meters_per_second, Dimension::Speed, "km/h"), 1) + " km/h)";
  }
  return fixed(meters_per_second, 2) + " m/s (" +
         fixed(in_unit(meters_per_second, Dimension::Speed, "km/h"), 1) + " km/h, " +
         fixed(in_unit(meters_per_second, Dimension::Speed, "mph"), 1) + " mph)";
}

// A crush depth or width: m [in].
std::string length_text(double meters, int decimals = 3) {
  return both(fixed(meters, decimals) + " m",
              fixed(in_unit(meters, Dimension::Length, "in"), 1) + " in");
}

// Crush depths as a list in one unit: "m: 0.100 0.140 ..." or "in: 3.9 5.5 ...".
std::string depth_list(const std::vector<double>& depths, const std::string& unit) {
  std::string text = unit + ":";
  for (double depth : depths) {
    text +=
        " " + (unit == "m" ? fixed(depth, 3) : fixed(in_unit(depth, Dimension::Length, unit), 1));
  }
  return text;
}

// A signed crush offset or position on the vehicle: m [in].
std::string signed_length_text(double meters) {
  return both(signed_fixed(meters, 3) + " m",
              signed_fixed(in_unit(meters, Dimension::Length, "in"), 1) + " in");
}

// A table's figures, in the column's unit of the report's system: an energy in kJ or ft-lb, a
// speed or velocity component in m/s or mph.
std::string energy_figure(double joules) {
  return us() ? fixed(in_unit(joules, Dimension::Energy, "ft-lb"), 0) : fixed(joules / 1000.0, 2);
}

std::string speed_figure(double meters_per_second) {
  return fixed(us() ? in_unit(meters_per_second, Dimension::Speed, "mph") : meters_per_second, 2);
}

// A distance on the road (a rest position, a path, a miss): m [ft].
std::string distance_text(double meters, int decimals) {
  return both(fixed(meters, decimals) + " m",
              fixed(in_unit(meters, Dimension::Length, "ft"), decimals) + " ft");
}

std::string energy_text(double joules) {
  return both(fixed(joules / 1000.0, 2) + " kJ", fixed(foot_pounds(joules), 0) + " ft-lb");
}

std::string force_text(double newtons) {
  return both(fixed(newtons / 1000.0, 2) + " kN",
              fixed(in_unit(newtons, Dimension::Force, "lbf"), 0) + " lb");
}

std::string mass_text(double kilograms) {
  return both(fixed(kilograms, 1) + " kg",
              fixed(in_unit(kilograms, Dimension::Mass, "lb"), 0) + " lb");
}

std::string stiffness_text(const Crash3Stiffness& s) {
  return "A " +
         both(fixed(s.A, 0) + " N/m",
              fixed(in_unit(s.A, Dimension::ForcePerLength, "lb/in"), 2) + " lb/in") +
         ", B " +
         both(fixed(s.B, 0) + " N/m^2",
              fixed(in_unit(s.B, Dimension::ForcePerArea, "lb/in^2"), 3) + " lb/in^2") +
         ", G " +
         both(fixed(s.G(), 1) + " N", fixed(in_unit(s.G(), Dimension::Force, "lbf"), 1) + " lb");
}

nlohmann::json optional_number(const std::optional<double>& value, double scale = 1.0) {
  return value ? nlohmann::json(*value * scale) : nlohmann::json(nullptr);
}

nlohmann::json xy_json(const Vec2& v) { return {{"x", v.x()}, {"y", v.y()}}; }

std::string crush_label(int index) { return "evidence.crush[" + std::to_string(index) + "]"; }

// ---- Restitution convention name ----------------------------------------------------------

std::string_view convention_name(RestitutionConvention convention) {
  switch (convention) {
    case RestitutionConvention::EnergyAtMaximumEngagement:
      return "energy_at_maximum_engagement";
    case RestitutionConvention::DissipatedEnergy:
      return "dissipated_energy";
  }
  return "";
}

}  // namespace

// ---- JSON ---------------------------------------------------------------------------------

namespace {

nlohmann::json trajectory_json(const TrajectoryAnalysis& t) {
  return {
      {"rest_evidence", t.rest_evidence},
      {"heading_known", t.heading_known},
      {"converged", t.converged},
      {"message", t.message},
      {"iterations", t.iterations},
      {"simulations", t.simulations},
      {"starts", t.starts},
      {"seed",
       {{"rotating", t.seed.rotating},
        {"speed", t.seed.speed},
        {"direction", t.seed.departure_direction * kRadToDeg},
        {"yaw_rate", t.seed.yaw_rate * kRadToDeg},
        {"path_length", t.seed.path_length},
        {"drag_factor", t.seed.drag_factor},
        {"upstream_angle", t.seed.upstream_angle * kRadToDeg}}},
      {"result",
       {{"speed", t.best.speed},
        {"direction", t.best.direction * kRadToDeg},
        {"yaw_rate", t.best.yaw_rate * kRadToDeg},
        {"rest",
         {{"x", t.best.rest_position.x()},
          {"y", t.best.rest_position.y()},
          {"heading", t.best.rest_heading * kRadToDeg},
          {"time", t.best.rest_time}}},
        {"path_length", t.best.path_length}}},
      {"miss",
       {{"position", t.position_miss},
        {"position_tolerance", t.position_tolerance},
        {"heading", t.heading_known ? nlohmann::json(t.heading_miss * kRadToDeg) : nullptr},
        {"heading_tolerance", t.heading_tolerance * kRadToDeg}}},
      {"notes", t.notes},
  };
}

nlohmann::json damage_json(const DamageAnalysis& d, int case_index, const Scenario& scenario,
                           const CrushEvidence& crush) {
  nlohmann::json zones = nlohmann::json::array();
  for (const CrushZone& z : d.zones) {
    zones.push_back({{"width", z.width},
                     {"depth_start", z.depth_start},
                     {"depth_end", z.depth_end},
                     {"A", z.stiffness.A},
                     {"B", z.stiffness.B},
                     {"G", z.G},
                     {"energy", z.energy},
                     {"normal_force", z.normal_force}});
  }
  return {
      {"evidence", crush_label(case_index)},
      {"vehicle", scenario.vehicles[static_cast<std::size_t>(d.vehicle)].id},
      {"side", kSideNames[static_cast<std::size_t>(d.side)]},
      {"width", crush.width},
      {"offset", crush.offset},
      {"depths", crush.depths},
      {"c1_end", kCrushEndNames[static_cast<std::size_t>(crush.c1())]},
      {"average_crush", d.average_crush},
      {"pdof", d.pdof * kRadToDeg},
      {"pdof_source", pdof_source_name(d.pdof_source)},
      {"side_normal", d.side_normal * kRadToDeg},
      {"alpha", d.alpha * kRadToDeg},
      {"energy_factor", d.energy_factor},
      {"energy_factor_capped", d.energy_factor_capped},
      {"force_factor", d.force_factor},
      {"zone_energy", d.zone_energy},
      {"crush_energy", d.crush_energy},
      {"normal_force", d.normal_force},
      {"crush_force", d.crush_force},
      {"impulse_centre", xy_json(d.impulse_centre)},
      {"centre_along_width", d.centre_along_width},
      {"centre_depth", d.centre_depth},
      {"moment_arm", d.moment_arm},
      {"signed_moment_arm", d.signed_moment_arm},
      {"radius_of_gyration_squared", d.radius_of_gyration_sq},
      {"gamma", d.gamma},
      {"effective_mass", d.effective_mass},
      {"zones", zones},
  };
}

// How the impact speed of a vehicle was obtained, or null.
nlohmann::json impact_speed_method(const Crash3Result& r, const Crash3VehicleResult& v) {
  if (!v.impact_speed) return nullptr;
  if (r.method == Crash3Method::Momentum) return "momentum";
  return "separation_minus_damage_delta_v";
}

// Where a vehicle's separation came from, and the separation itself (or why there is none).
nlohmann::json separation_json(const VehicleSeparation& sep) {
  nlohmann::json separation = {{"source", separation_source_name(sep.source)}};
  if (sep.separation) {
    const Vec2& velocity = sep.separation->velocity;
    separation["speed"] = velocity.norm();
    separation["direction"] = std::atan2(velocity.y(), velocity.x()) * kRadToDeg;
    separation["velocity"] = xy_json(velocity);
    separation["yaw_rate"] = optional_number(sep.separation->yaw_rate, kRadToDeg);
  } else {
    separation["reason"] = sep.reason;
  }
  separation["departure_evidence"] =
      sep.departure_evidence >= 0 ? nlohmann::json(sep.departure_evidence) : nullptr;
  separation["trajectory"] = sep.trajectory ? trajectory_json(*sep.trajectory) : nullptr;
  return separation;
}

// Vehicle v's CRASH3 result: delta-V, PDOF and impact speed, by damage and by momentum.
nlohmann::json crash_vehicle_json(const Crash3CaseAnalysis& a, std::size_t v) {
  const Crash3Result& r = a.crash3;
  const Crash3VehicleResult& vr = r.vehicles[v];
  nlohmann::json damage_items = nlohmann::json::array();
  for (int item : vr.damage_items) {
    damage_items.push_back(crush_label(a.case_crush[static_cast<std::size_t>(item)]));
  }
  const StartState& start = a.scenario.start[v];
  return {
      {"id", vr.id},
      {"crush_energy", vr.crush_energy},
      {"delta_v", optional_number(vr.delta_v)},
      {"pdof", optional_number(vr.pdof, kRadToDeg)},
      {"impact_speed", optional_number(vr.impact_speed)},
      {"impact_speed_method", impact_speed_method(r, vr)},
      {"impact_velocity", vr.impact_velocity ? xy_json(*vr.impact_velocity) : nullptr},
      {"impact_heading", start.heading * kRadToDeg},
      {"impact_course", (start.heading + start.sideslip) * kRadToDeg},
      {"crush_items", damage_items},
      {"crush_force", optional_number(vr.crush_force)},
      {"gamma", vr.gamma},
      {"pdof_source", vr.pdof_source ? nlohmann::json(pdof_source_name(*vr.pdof_source)) : nullptr},
      {"delta_v_damage", optional_number(vr.delta_v_damage)},
      {"pdof_damage", optional_number(vr.pdof_damage, kRadToDeg)},
      {"delta_v_damage_components",
       vr.delta_v_damage_vehicle ? xy_json(*vr.delta_v_damage_vehicle) : nullptr},
      {"yaw_rate_change_damage", optional_number(vr.yaw_rate_change_damage, kRadToDeg)},
      {"delta_v_momentum", optional_number(vr.delta_v_momentum)},
      {"pdof_momentum", optional_number(vr.pdof_momentum, kRadToDeg)},
      {"separation", separation_json(a.separations[v])},
  };
}

// The damage method's common solution (energy, reduced mass, impulse), or null.
nlohmann::json damage_solution_json(const Crash3Result& r) {
  if (!r.damage_delta_v) return nullptr;
  const DamageDeltaV& d = *r.damage_delta_v;
  return {{"barrier", d.barrier},
          {"total_energy", d.total_energy},
          {"reduced_mass", d.reduced_mass},
          {"impulse_common", d.impulse_common},
          {"restitution_factor", d.restitution_factor},
          {"impulse", d.impulse}};
}

// The momentum method's solution, or null.
nlohmann::json momentum_json(const Crash3Result& r) {
  if (!r.momentum) return nullptr;
  return {{"singular", r.momentum->singular},
          {"course_difference", r.momentum->course_difference * kRadToDeg},
          {"message", r.momentum->message},
          {"total_momentum", xy_json(r.momentum->total_momentum)},
          {"kinetic_energy_loss", r.momentum->singular
                                      ? nlohmann::json(nullptr)
                                      : nlohmann::json(r.momentum->kinetic_energy_loss)}};
}

// A consistency check, its angles in degrees, its message in SI.
nlohmann::json check_json(const ConsistencyCheck& c, const Scenario& scenario) {
  const bool angle = c.name == "pdof" || c.name == "pdof_relation";
  const double scale = angle ? kRadToDeg : 1.0;
  return nlohmann::json{{"name", c.name},
                        {"vehicle", c.vehicle},
                        {"value", c.value * scale},
                        {"reference", c.reference * scale},
                        {"deviation", c.deviation * scale},
                        {"limit", c.limit * scale},
                        {"passed", c.passed},
                        {"message", consistency_check_text(c, scenario)}};
}

}  // namespace

nlohmann::json crash_result_json(const CaseFile& case_file, const Crash3CaseAnalysis& a) {
  const Crash3Result& r = a.crash3;
  const Scenario& scenario = a.scenario;
  nlohmann::json vehicles = nlohmann::json::array();
  for (std::size_t v = 0; v < r.vehicles.size(); ++v) vehicles.push_back(crash_vehicle_json(a, v));
  nlohmann::json damage = nlohmann::json::array();
  for (std::size_t k = 0; k < r.damage.size(); ++k) {
    damage.push_back(
        damage_json(r.damage[k], a.case_crush[k], scenario, scenario.evidence.crush[k]));
  }
  const nlohmann::json damage_solution = damage_solution_json(r);
  const nlohmann::json momentum = momentum_json(r);
  nlohmann::json checks = nlohmann::json::array();
  for (const ConsistencyCheck& c : r.checks) checks.push_back(check_json(c, scenario));
  const nlohmann::json warnings = consistency_warning_texts(r, scenario);
  std::vector<std::string> notes = a.notes;
  for (const std::string& note : r.notes) notes.push_back(note);
  for (const VehicleSeparation& s : a.separations) {
    for (const std::string& note : s.notes) notes.push_back(note);
  }
  return {
      {"format", "smacfit-result/1"},
      {"command", "crash"},
      {"method", crash3_method_name(r.method)},
      {"barrier", r.barrier},
      {"fixed_objects", a.fixed_objects},
      {"restitution",
       {{"coefficient", a.options.restitution.coefficient},
        {"convention", convention_name(a.options.restitution.convention)}}},
      {"collinear_tolerance", a.options.collinear_tolerance * kRadToDeg},
      {"vehicles", vehicles},
      {"damage", damage},
      {"damage_solution", damage_solution},
      {"momentum", momentum},
      {"total_crush_energy", r.total_crush_energy},
      {"kinetic_energy_loss", optional_number(r.kinetic_energy_loss)},
      {"checks", checks},
      {"warnings", warnings},
      {"notes", notes},
      {"run", {{"version", program_version()}, {"input_sha256", case_file.sha256}}},
  };
}

// ---- Text report --------------------------------------------------------------------------

namespace {

void report_inputs(std::ostringstream& out, const Crash3CaseAnalysis& a) {
  const Scenario& s = a.scenario;
  out << "INPUTS\n";
  for (std::size_t v = 0; v < s.vehicles.size(); ++v) {
    const Vehicle& car = s.vehicles[v];
    const StartState& start = s.start[v];
    const Geometry& g = car.geometry;
    out << "  Vehicle " << car.id << (car.description.empty() ? "" : ": " + car.description)
        << "\n";
    const double k_squared = car.yaw_inertia / car.mass;  // m^2
    const double feet_per_metre = in_unit(1.0, Dimension::Length, "ft");
    out << "    mass " << mass_text(car.mass) << ", yaw inertia "
        << both(fixed(car.yaw_inertia, 1) + " kg m^2",
                fixed(in_unit(car.yaw_inertia, Dimension::YawInertia, "lb ft s^2"), 0) +
                    " lb ft s^2")
        << ", k^2 = Iz/m "
        << both(fixed(k_squared, 3) + " m^2",
                fixed(k_squared * feet_per_metre * feet_per_metre, 2) + " ft^2")
        << "\n";
    out << "    length " << length_text(g.length) << ", width " << length_text(g.width)
        << ", CG to front " << length_text(g.cg_to_front) << ", CG to rear "
        << length_text(g.cg_to_rear()) << ", wheelbase " << length_text(g.wheelbase)
        << ", CG to front axle " << length_text(g.cg_to_front_axle) << "\n";
    out << "    at impact (start): X " << distance_text(start.x, 2) << ", Y "
        << distance_text(start.y, 2) << ", heading " << deg(start.heading)
        << ", course (heading + sideslip) " << deg(start.heading + start.sideslip) << ", yaw rate "
        << deg_per_s(start.yaw_rate) << "\n";
    if (car.structure) {
      for (std::size_t side = 0; side < kSideNames.size(); ++side) {
        const auto& stiffness = car.structure->crash3[side];
        if (stiffness) {
          out << "    stiffness " << kSideNames[side] << ": " << stiffness_text(*stiffness) << "\n";
        }
      }
    }
  }
  out << "  Crush profiles\n";
  for (std::size_t k = 0; k < s.evidence.crush.size(); ++k) {
    const CrushEvidence& c = s.evidence.crush[k];
    const DamageAnalysis& d = a.crash3.damage[k];
    out << "    " << crush_label(a.case_crush[k]) << ": "
        << s.vehicles[static_cast<std::size_t>(c.vehicle)].id << " "
        << kSideNames[static_cast<std::size_t>(c.side)] << ", width L " << length_text(c.width)
        << ", offset D " << signed_length_text(c.offset) << "\n";
    out << "      C1..C" << c.depths.size() << " (C1 at the "
        << kCrushEndNames[static_cast<std::size_t>(c.c1())]
        << " end): " << both(depth_list(c.depths, "m"), depth_list(c.depths, "in")) << "   average "
        << length_text(d.average_crush) << "\n";
    out << "      stiffness: "
        << (c.zone_stiffness.empty()
                ? "the vehicle's " + std::string(kSideNames[static_cast<std::size_t>(c.side)]) +
                      " values"
                : "per zone (this item)")
        << "\n";
    out << "      PDOF " << deg(d.pdof) << " (" << pdof_source_name(d.pdof_source)
        << "), side normal " << deg(d.side_normal, 0) << ", alpha = PDOF - normal " << deg(d.alpha)
        << "\n";
  }
}

// The zones of one crush profile (design note D2): the CRASH3 worksheet, in the report's units
// (in, lb/in, lb/in^2, lb, ft-lb in US; m, N/m, N/m^2, N, J in SI).
void report_zones(std::ostringstream& out, const DamageAnalysis& d) {
  const bool in_us = us();
  const auto column = [&](double si, Dimension dimension, const char* us_unit, int si_decimals,
                          int us_decimals) {
    return in_us ? fixed(in_unit(si, dimension, us_unit), us_decimals) : fixed(si, si_decimals);
  };
  out << (in_us ? "    zone width(in)  C_i(in) C_i+1(in)  A(lb/in) B(lb/in^2)   G(lb) "
                  "energy(ft-lb) force(lb)\n"
                : "    zone  width(m)  C_i(m)  C_i+1(m)    A(N/m)  B(N/m^2)     G(N)  energy(J)  "
                  "force(N)\n");
  for (std::size_t z = 0; z < d.zones.size(); ++z) {
    const CrushZone& zone = d.zones[z];
    out << "    " << std::setw(4) << z + 1 << std::setw(10)
        << column(zone.width, Dimension::Length, "in", 3, 1) << std::setw(in_us ? 9 : 8)
        << column(zone.depth_start, Dimension::Length, "in", 3, 1) << std::setw(10)
        << column(zone.depth_end, Dimension::Length, "in", 3, 1) << std::setw(10)
        << column(zone.stiffness.A, Dimension::ForcePerLength, "lb/in", 0, 1)
        << std::setw(in_us ? 11 : 10)
        << column(zone.stiffness.B, Dimension::ForcePerArea, "lb/in^2", 0, 2)
        << std::setw(in_us ? 8 : 9) << column(zone.G, Dimension::Force, "lbf", 0, 0)
        << std::setw(in_us ? 14 : 11) << column(zone.energy, Dimension::Energy, "ft-lb", 0, 0)
        << std::setw(10) << column(zone.normal_force, Dimension::Force, "lbf", 0, 0) << "\n";
  }
}

void report_damage(std::ostringstream& out, const Crash3CaseAnalysis& a) {
  const Scenario& s = a.scenario;
  out << "\nDAMAGE ANALYSIS (design note D2-D4)\n";
  for (std::size_t k = 0; k < a.crash3.damage.size(); ++k) {
    const DamageAnalysis& d = a.crash3.damage[k];
    out << "  " << crush_label(a.case_crush[k]) << ": "
        << s.vehicles[static_cast<std::size_t>(d.vehicle)].id << " "
        << kSideNames[static_cast<std::size_t>(d.side)] << "\n";
    report_zones(out, d);
    out << "    crush energy   " << energy_text(d.crush_energy) << " = zones "
        << energy_text(d.zone_energy) << " x (1 + tan^2 alpha) " << fixed(d.energy_factor, 3)
        << (d.energy_factor_capped ? " (capped)" : "") << "\n";
    out << "    crush force    " << force_text(d.crush_force) << " = normal "
        << force_text(d.normal_force) << " x 1/cos(alpha) " << fixed(d.force_factor, 3) << "\n";
    out << "    impulse centre x " << signed_length_text(d.impulse_centre.x()) << ", y "
        << signed_length_text(d.impulse_centre.y()) << " (vehicle axes, from the CG); "
        << length_text(d.centre_along_width) << " from C1 along the width, "
        << length_text(d.centre_depth) << " deep\n";
    out << "    moment arm h   " << length_text(d.moment_arm) << " (signed "
        << signed_length_text(d.signed_moment_arm)
        << ", + yaws clockwise); gamma = k^2/(k^2 + h^2) " << fixed(d.gamma, 3)
        << ", effective mass " << mass_text(d.effective_mass) << "\n";
  }
  const Crash3Result& r = a.crash3;
  if (!r.damage_delta_v) {
    out << "  no damage solution (see the notes)\n";
    return;
  }
  const DamageDeltaV& dv = *r.damage_delta_v;
  out << "\nDAMAGE SOLUTION (" << (dv.barrier ? "barrier" : "two vehicles")
      << ", common velocity at maximum engagement; restitution factor "
      << fixed(dv.restitution_factor, 3) << ")\n";
  out << "  total crush energy " << energy_text(dv.total_energy) << ", reduced effective mass "
      << mass_text(dv.reduced_mass) << ", impulse "
      << both(fixed(dv.impulse, 0) + " N s",
              fixed(in_unit(dv.impulse, Dimension::Impulse, "lb s"), 0) + " lb s")
      << "\n";
  out << (us() ? "  vehicle crush energy(ft-lb)   delta-V                        dVx(mph)  "
                 "dVy(mph)    "
               : "  vehicle   crush energy(kJ)   delta-V                        dVx(m/s)  dVy(m/s) "
                 "   ")
      << "PDOF(deg)  yaw change(deg/s)\n";
  for (std::size_t v = 0; v < r.vehicles.size(); ++v) {
    const Crash3VehicleResult& vr = r.vehicles[v];
    if (!vr.delta_v_damage) continue;
    out << "  " << std::left << std::setw(10) << vr.id << std::right << std::setw(16)
        << energy_figure(vr.crush_energy) << "   " << std::left << std::setw(30)
        << speed_text(*vr.delta_v_damage) << std::right << std::setw(9)
        << speed_figure(vr.delta_v_damage_vehicle->x()) << std::setw(10)
        << speed_figure(vr.delta_v_damage_vehicle->y()) << std::setw(13)
        << fixed(*vr.pdof_damage * kRadToDeg, 1) << std::setw(19)
        << fixed(vr.yaw_rate_change_damage.value_or(0.0) * kRadToDeg, 1) << "\n";
  }
}

void report_separation(std::ostringstream& out, const Crash3CaseAnalysis& a) {
  out << "\nSEPARATION VELOCITIES (earth frame)\n";
  for (const VehicleSeparation& sep : a.separations) {
    const std::string& id = a.scenario.vehicles[static_cast<std::size_t>(sep.vehicle)].id;
    out << "  " << id << ": ";
    if (sep.source == SeparationSource::Departure) {
      const Vec2& vel = sep.separation->velocity;
      out << "from evidence.departure[" << sep.departure_evidence << "]: speed "
          << speed_text(vel.norm()) << ", direction " << deg(std::atan2(vel.y(), vel.x()))
          << ", yaw rate "
          << (sep.separation->yaw_rate ? deg_per_s(*sep.separation->yaw_rate)
                                       : std::string("not given"))
          << "\n";
    } else if (sep.trajectory) {
      const TrajectoryAnalysis& t = *sep.trajectory;
      out << "trajectory analysis of evidence.rest[" << t.rest_evidence << "] (rest X "
          << distance_text(t.rest_position.x(), 2) << ", Y "
          << distance_text(t.rest_position.y(), 2)
          << (t.heading_known ? ", heading " + deg(t.rest_heading) : std::string(", no heading"))
          << "; rotation " << deg(t.rotation) << ")\n";
      out << "      seed (" << (t.seed.rotating ? "rotating skid, mu " : "straight rollout, f ")
          << fixed(t.seed.drag_factor, 3) << ", path " << distance_text(t.seed.path_length, 2)
          << ", upstream angle " << deg(t.seed.upstream_angle) << "): " << speed_text(t.seed.speed)
          << " at " << deg(t.seed.departure_direction) << ", " << deg_per_s(t.seed.yaw_rate)
          << "\n";
      out << "      shot:  " << speed_text(t.best.speed) << " at " << deg(t.best.direction) << ", "
          << deg_per_s(t.best.yaw_rate) << "; " << t.iterations << " iterations, " << t.simulations
          << " runs, " << t.starts << " start" << (t.starts == 1 ? "" : "s") << "\n";
      out << "      miss:  position " << distance_text(t.position_miss, 3) << " (tolerance "
          << distance_text(t.position_tolerance, 3) << " = max(10 % of the path "
          << distance_text(t.best.path_length, 2) << ", " << distance_text(0.10, 2) << "))";
      if (t.heading_known) {
        out << ", heading " << deg(t.heading_miss, 2) << " (tolerance " << deg(t.heading_tolerance)
            << ")";
      }
      out << "\n      " << (t.converged ? "converged" : "NOT CONVERGED: " + t.message) << "\n";
    } else {
      out << "none: " << sep.reason << "\n";
    }
  }
}

void report_impact(std::ostringstream& out, const Crash3CaseAnalysis& a) {
  const Crash3Result& r = a.crash3;
  out << "\nIMPACT SPEEDS\n";
  if (r.method == Crash3Method::Momentum) {
    const MomentumSolution& m = *r.momentum;
    out << "  linear momentum (D7): impact courses " << fixed(m.course_difference * kRadToDeg, 1)
        << " deg apart; separation momentum P = (" << fixed(m.total_momentum.x(), 0) << ", "
        << fixed(m.total_momentum.y(), 0) << ") N s\n";
  } else if (r.barrier) {
    out << "  not by linear momentum: barrier impact (the fixed object takes any momentum)\n";
  } else if (r.momentum && r.momentum->singular) {
    out << "  not by linear momentum (10 deg rule): " << r.momentum->message << "\n";
  } else {
    out << "  not by linear momentum: the separation velocities are not all known (see "
           "SEPARATION)\n";
  }
  bool any = false;
  for (const Crash3VehicleResult& vr : r.vehicles) {
    if (!vr.impact_speed) continue;
    any = true;
    const Vec2& v = *vr.impact_velocity;
    out << "  " << std::left << std::setw(8) << vr.id << std::right << " impact speed "
        << speed_text(*vr.impact_speed) << " along " << deg(std::atan2(v.y(), v.x()))
        << (r.method == Crash3Method::Momentum ? " (momentum)"
                                               : " (separation velocity - damage delta-V)")
        << "\n";
    if (vr.delta_v_momentum) {
      out << "           momentum delta-V " << speed_text(*vr.delta_v_momentum) << ", PDOF "
          << deg(*vr.pdof_momentum) << "\n";
    }
  }
  if (!any) out << "  impact speeds unknown: the damage gives delta-V only\n";
  if (r.kinetic_energy_loss) {
    out << "  kinetic-energy loss " << energy_text(*r.kinetic_energy_loss) << " vs crush energy "
        << energy_text(r.total_crush_energy) << "\n";
  }
}

void report_summary(std::ostringstream& out, const Crash3CaseAnalysis& a) {
  const Crash3Result& r = a.crash3;
  out << "\nRESULT (method: " << crash3_method_name(r.method) << ")\n";
  out << (us() ? "  vehicle crush energy(ft-lb)  delta-V(mph)"
               : "  vehicle   crush energy(kJ)  delta-V(m/s)")
      << "  PDOF(deg)  impact speed\n";
  for (const Crash3VehicleResult& vr : r.vehicles) {
    out << "  " << std::left << std::setw(10) << vr.id << std::right << std::setw(16)
        << energy_figure(vr.crush_energy) << std::setw(14)
        << (vr.delta_v ? speed_figure(*vr.delta_v) : std::string("-")) << std::setw(11)
        << (vr.pdof ? fixed(*vr.pdof * kRadToDeg, 1) : std::string("-")) << "  "
        << (vr.impact_speed ? speed_text(*vr.impact_speed) : std::string("unknown")) << "\n";
  }
}

void report_checks_and_notes(std::ostringstream& out, const Crash3CaseAnalysis& a) {
  const Crash3Result& r = a.crash3;
  out << "\nCONSISTENCY CHECKS (EDCRASH ranges: delta-V +-10 %, PDOF +-10 deg, energy +-50 %, "
         "force +-100 %)\n";
  if (r.checks.empty()) out << "  none could be made\n";
  for (const ConsistencyCheck& c : r.checks) {
    out << "  " << (c.passed ? "ok       " : "WARNING  ")
        << consistency_check_text(c, a.scenario, t_units) << "\n";
  }
  out << "\nNOTES AND ASSUMPTIONS\n";
  for (const std::string& note : a.notes) out << "  - " << note << "\n";
  for (const std::string& note : r.notes) out << "  - " << note << "\n";
  for (const VehicleSeparation& sep : a.separations) {
    for (const std::string& note : sep.notes) out << "  - " << note << "\n";
    if (sep.trajectory) {
      for (const std::string& note : sep.trajectory->notes) out << "  - " << note << "\n";
    }
  }
}

}  // namespace

std::string crash_report(const CaseFile& case_file, const Crash3CaseAnalysis& a, UnitSystem units) {
  // The helpers above read the system from t_units; restored on the way out.
  struct UnitsScope {
    UnitSystem saved;
    explicit UnitsScope(UnitSystem system) : saved(t_units) { t_units = system; }
    ~UnitsScope() { t_units = saved; }
    UnitsScope(const UnitsScope&) = delete;
    UnitsScope& operator=(const UnitsScope&) = delete;
  } scope(units);
  std::ostringstream out;
  out << "smacfit crash: " << a.scenario.name << " (" << printable(case_file.path) << ")\n";
  out << "CRASH3 closed-form reconstruction: damage (crush energy), linear momentum, "
         "trajectory analysis\n";
  out << (us() ? "US customary units (speeds, masses, dimensions, positions, crush, energy, "
                 "forces, stiffness), SI in brackets"
               : "SI units, inch-pound in brackets")
      << "; angles in deg; SAE frame (headings clockwise from "
         "+X, vehicle x forward, y right); PDOF = direction the force comes from\n\n";
  report_inputs(out, a);
  report_damage(out, a);
  report_separation(out, a);
  report_impact(out, a);
  report_summary(out, a);
  report_checks_and_notes(out, a);
  return out.str();
}

}  // namespace smacfit
