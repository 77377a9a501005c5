// The summary of a case as read (tools/case/case_summary.h): the case as a whole, its road,
// start, constraints, simulation settings and site; its vehicles, evidence and fit block are
// told by case_summary_vehicles.cpp, case_summary_evidence.cpp and case_summary_fit.cpp, with
// the pieces of tools/case/case_summary_parts.h. Also a run's extension results.
#include "tools/case/case_summary.h"

#include <cstddef>
#include <sstream>
#include <string>
#include <string_view>
#include <vector>

#include "core/units.h"
#include "tools/case/case_summary_parts.h"
#include "tools/case/input_text.h"

namespace smacfit {

namespace {

using case_summary::at;
using case_summary::describe_evidence;
using case_summary::describe_fit;
using case_summary::describe_vehicle;
using case_summary::Echo;
using case_summary::number;
using case_summary::seconds;
using case_summary::vehicle_id;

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
