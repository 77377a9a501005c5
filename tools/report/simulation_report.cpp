#include "tools/report/simulation_report.h"

#include <iomanip>
#include <sstream>

#include "tools/case/case_summary.h"
#include "tools/case/input_text.h"
#include "tools/report/results_json.h"
#include "tools/report/text_format.h"
#include "tools/report/warning_text.h"

namespace smacfit {

namespace {

// The units of the summary's columns.
struct SummaryUnits {
  ShownUnit length;
  ShownUnit speed;
  ShownUnit crush;
  explicit SummaryUnits(UnitSystem system)
      : length(shown_unit(Dimension::Length, system)),
        speed(shown_unit(Dimension::Speed, system)),
        crush(shown_crush_unit(system)) {}
};

// " (m)" with the column width kept: the SI headers are the widths of the columns.
std::string unit_header(const ShownUnit& unit, std::size_t si_width) {
  std::string text = " (" + std::string(unit.name) + ")";
  if (text.size() < si_width) text.append(si_width - text.size(), ' ');
  return text;
}

// The crush of every damaged side, two decimals.
void crush_table(std::ostream& out, const SimulationResult& result, const SummaryUnits& u) {
  const double k = u.crush.per_si;
  const std::string c = " (" + std::string(u.crush.name) + ")";
  out << "\nvehicle    side    max crush" << c << "  residual" << c << "  damaged width" << c
      << "  C1..C6" << c << "\n";
  for (const VehicleOutcome& v : result.vehicles) {
    for (int side = 0; side < 4; ++side) {
      const SideCrush& d = v.crush[side];
      if (!d.damaged) continue;
      out << std::left << std::setw(10) << v.id << ' ' << std::setw(6) << kSideNames[side]
          << std::right << std::setw(15) << fixed(d.max_crush * k, 2) << std::setw(14)
          << fixed(d.max_residual * k, 2) << std::setw(19) << fixed(d.width * k, 2) << "  ";
      if (d.has_profile) {
        for (double depth : d.profile) out << ' ' << fixed(depth * k, 2);
      } else {
        out << " none (damaged width below " << fixed(kMinimumProfileWidth * k, 2) << " "
            << u.crush.name << ")";
      }
      out << '\n';
    }
  }
}

// The contacts, each vehicle's delta-V and primary separation (and a later last contact), the
// crush and the collision energy (two decimals; times of contact three, energies none).
void contact_summary(std::ostream& out, const CaseFile& case_file, const SimulationResult& result,
                     const SummaryUnits& u) {
  const std::string speed = " (" + std::string(u.speed.name) + ")";
  out << "\nContacts:";
  for (const ContactInterval& c : result.contacts) {
    out << "  " << body_id(result, c.vehicle_a) << "-" << body_id(result, c.vehicle_b) << " "
        << fixed(c.start, 3) << " to " << fixed(c.end, 3) << " s;";
  }
  // The separation is the primary one (the end of the primary collision, which departure
  // evidence is compared with); the end of a later collision is listed under its own name.
  out << "\n\nvehicle    delta-V" << speed << "  PDOF (deg)  "
      << "primary separation: time (s)  speed" << speed << "  direction (deg)  yaw rate (deg/s)\n";
  auto print_state = [&out, &u](const SeparationState& s, int time_width) {
    out << std::setw(time_width) << fixed(s.time, 2) << std::setw(13)
        << fixed(s.speed() * u.speed.per_si, 2) << std::setw(17)
        << fixed(s.direction() * kRadToDeg, 2) << std::setw(18)
        << fixed(s.state.yaw_rate * kRadToDeg, 2) << '\n';
  };
  bool later_contacts = false;
  for (std::size_t i = 0; i < result.vehicles.size(); ++i) {
    const VehicleOutcome& v = result.vehicles[i];
    if (!v.contact || case_file.scenario.vehicles[i].fixed) continue;
    later_contacts = later_contacts || last_contact_is_later(v);
    out << std::left << std::setw(10) << v.id << std::right << std::setw(14)
        << fixed(v.delta_v * u.speed.per_si, 2) << std::setw(12) << fixed(v.pdof * kRadToDeg, 2);
    if (v.primary_separation.valid) {
      print_state(v.primary_separation, 30);
    } else {
      out << "  none (not in the primary collision)\n";
    }
  }
  if (later_contacts) {
    out << "\nvehicle    last contact (a later collision): time (s)  speed" << speed
        << "  direction (deg)  yaw rate (deg/s)\n";
    for (std::size_t i = 0; i < result.vehicles.size(); ++i) {
      const VehicleOutcome& v = result.vehicles[i];
      if (case_file.scenario.vehicles[i].fixed || !last_contact_is_later(v)) continue;
      out << std::left << std::setw(10) << v.id << std::right;
      print_state(v.last_contact, 43);
    }
  }
  crush_table(out, result, u);
  out << "\nCollision energy: " << fixed(result.energy.crush, 0) << " J absorbed in crush, "
      << fixed(result.energy.friction, 0) << " J by inter-vehicle friction, "
      << fixed(result.energy.restitution, 0) << " J returned by restitution\n";
}

}  // namespace

std::string simulation_summary(const CaseFile& case_file, const SimulationResult& result,
                               UnitSystem units) {
  const SummaryUnits u(units);
  const double k = u.length.per_si;
  const Scenario& scenario = case_file.scenario;
  std::ostringstream out;
  out << "smacfit simulate: " << scenario.name << " (" << printable(case_file.path) << ")\n";
  out << "Run ended at t = " << fixed(result.end_time, 2) << " s after " << result.steps
      << " steps (trajectory dt " << fixed(scenario.simulation.dt_trajectory, 2) << " s)\n\n";
  out << "vehicle    stopped  time (s)     X" << unit_header(u.length, 4) << "     Y"
      << unit_header(u.length, 4) << "  heading (deg)  path" << unit_header(u.length, 4) << "\n";
  for (const VehicleOutcome& v : result.vehicles) {
    const VehicleState& s = v.final_state;
    out << std::left << std::setw(10) << v.id << ' ' << std::setw(7) << (v.at_rest ? "yes" : "NO")
        << std::right << std::setw(10) << fixed(v.rest_time, 2) << std::setw(10)
        << fixed(s.position.x() * k, 2) << std::setw(10) << fixed(s.position.y() * k, 2)
        << std::setw(15) << fixed(s.heading * kRadToDeg, 2) << std::setw(10)
        << fixed(v.path_length * k, 2) << '\n';
  }
  if (result.contact) contact_summary(out, case_file, result, u);
  const std::string extensions = describe_extension_results(scenario, result, units);
  if (!extensions.empty()) out << "\nSMAC-87 options:\n" << extensions;
  for (const std::string& w : warning_texts(result.warnings, scenario, units))
    out << "Note: " << w << '\n';
  for (const VehicleOutcome& v : result.vehicles) {
    if (!v.at_rest) {
      out << "\nWarning: " << v.id
          << " was still moving at max_time = " << fixed(scenario.simulation.max_time, 2)
          << " s; its final state is not a rest position.\n";
    }
  }
  out << "\nHeadings are cumulative (not wrapped), clockwise from +X (SAE frame).\n";
  return out.str();
}

}  // namespace smacfit
