// The summary of a case's evidence (tools/case/case_summary.h): rest and intermediate
// positions, tire marks, crush, departures, delta-V and speed, event data recorders.
#include <cstddef>
#include <sstream>
#include <string>
#include <string_view>
#include <vector>

#include "core/scenario.h"
#include "core/units.h"
#include "tools/case/case_summary_parts.h"

namespace smacfit::case_summary {

namespace {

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

}  // namespace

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

}  // namespace smacfit::case_summary
