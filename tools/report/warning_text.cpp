#include "tools/report/warning_text.h"

#include "core/trailer.h"
#include "core/units.h"
#include "tools/report/text_format.h"

namespace smacfit {

namespace {

// The id of a body of the scenario's run: the vehicles first, then the trailers of articulated
// vehicles in the order of their vehicles (SimModel::bodies); "?" for no such body.
std::string body_id(const Scenario& scenario, int body) {
  const int vehicles = static_cast<int>(scenario.vehicles.size());
  if (body >= 0 && body < vehicles) return scenario.vehicles[body].id;
  int trailer_body_index = vehicles;
  for (const Vehicle& vehicle : scenario.vehicles) {
    if (!vehicle.trailer) continue;
    if (trailer_body_index == body) return trailer_body(vehicle).id;
    ++trailer_body_index;
  }
  return "?";
}

std::string side_name(int side) {
  return side >= 0 && side < static_cast<int>(kSideNames.size()) ? std::string(kSideNames[side])
                                                                 : std::string("?");
}

// "1.03421e+06 N/m^2"; in US units "150 lbf/in^2 [1.03421e+06 N/m^2]".
std::string quantity_text(double si, const ShownUnit& us, const char* si_unit, UnitSystem units) {
  const std::string text = number_text(si) + " " + si_unit;
  if (units == UnitSystem::Si) return text;
  return number_text(si * us.per_si) + " " + std::string(us.name) + " [" + text + "]";
}

// ---- CRASH3 consistency checks -------------------------------------------------------------

// A check's SI unit as its text gives it, and at what precision: the EDCRASH-style display units
// of `crash` (m/s to 0.01, kJ and kN to 0.1); the US unit (shown_unit) at the precision that is
// at least as fine: mph to 0.01, ft-lb and lbf to 1.
struct CheckUnit {
  const char* name;
  double si_per_unit;  // the SI value of one unit
  int decimals;
  int us_decimals;
};

CheckUnit check_unit(Dimension dimension) {
  switch (dimension) {
    case Dimension::Energy:
      return {"kJ", 1000.0, 1, 0};
    case Dimension::Force:
      return {"kN", 1000.0, 1, 0};
    default:
      return {"m/s", 1.0, 2, 2};  // Speed: a delta-V
  }
}

// An angle in degrees, in both systems: "-30.0 deg".
std::string degrees_text(double radians, int decimals = 1) {
  return fixed(radians * kRadToDeg, decimals) + " deg";
}

// "4.50 m/s"; in US units "10.07 mph [4.50 m/s]". An angle in degrees in both.
std::string check_quantity(double si, Dimension dimension, UnitSystem units) {
  if (dimension == Dimension::Angle) return degrees_text(si);
  const CheckUnit unit = check_unit(dimension);
  const std::string text = fixed(si / unit.si_per_unit, unit.decimals) + " " + unit.name;
  if (units == UnitSystem::Si) return text;
  const ShownUnit us = shown_unit(dimension, units);
  return fixed(si * us.per_si, unit.us_decimals) + " " + std::string(us.name) + " [" + text + "]";
}

std::string signed_percent(double fraction) {
  return (fraction >= 0 ? "+" : "") + fixed(100.0 * fraction, 1) + " %";
}

std::string percent_limit(double fraction) { return fixed(100.0 * fraction, 0) + " %"; }

// The vehicle's id in the analysed scenario, "vehicle N" for one without, "?" for no such one.
std::string check_vehicle(const Scenario& scenario, int vehicle) {
  if (vehicle < 0 || vehicle >= static_cast<int>(scenario.vehicles.size())) return "?";
  const std::string& id = scenario.vehicles[static_cast<std::size_t>(vehicle)].id;
  return id.empty() ? "vehicle " + std::to_string(vehicle) : id;
}

}  // namespace

std::string warning_text(const Warning& warning, const Scenario& scenario, UnitSystem units) {
  const std::string stiffness =
      quantity_text(warning.stiffness, shown_unit(Dimension::ForcePerArea, units), "N/m^2", units);
  switch (warning.kind) {
    case WarningKind::StiffnessFromCrash3:
      return body_id(scenario, warning.body) + " " + side_name(warning.side) +
             ": Kv = " + stiffness + " derived from CRASH3 A, B by equal energy at a crush of " +
             quantity_text(warning.crush_depth, shown_crush_unit(units), "m", units);
    case WarningKind::StiffnessFromMean:
      return body_id(scenario, warning.body) + " " + side_name(warning.side) +
             ": no stiffness given; uses the mean Kv of the given sides, " + stiffness;
    case WarningKind::Jackknife:
      return body_id(scenario, warning.body) + ": jackknife at t = " + number_text(warning.time) +
             " s (articulation " + number_text(warning.articulation * kRadToDeg) +
             " deg beyond the limit of " + number_text(warning.articulation_limit * kRadToDeg) +
             " deg); tractor-trailer contact is not modelled";
    case WarningKind::ContactAtEnd:
      return "the vehicles were still in contact at the end of the run";
  }
  return "?";
}

std::vector<std::string> warning_texts(const Warnings& warnings, const Scenario& scenario,
                                       UnitSystem units) {
  std::vector<std::string> texts;
  texts.reserve(warnings.kept.size());
  for (const Warning& warning : warnings.kept) {
    texts.push_back(warning_text(warning, scenario, units));
  }
  return texts;
}

std::string consistency_check_text(const ConsistencyCheck& check, const Scenario& scenario,
                                   UnitSystem units) {
  const auto quantity = [&](double si) { return check_quantity(si, check.dimension, units); };
  const std::string vehicle = check_vehicle(scenario, check.vehicle);
  if (check.name == "delta_v") {
    return vehicle + ": damage delta-V " + quantity(check.value) + " vs momentum " +
           quantity(check.reference) + ": " + signed_percent(check.deviation) + " (limit +-" +
           percent_limit(check.limit) + ")";
  }
  if (check.name == "pdof") {
    return vehicle + ": damage PDOF " + quantity(check.value) + " vs momentum " +
           quantity(check.reference) + ": " + degrees_text(check.deviation) + " (limit +-" +
           degrees_text(check.limit, 0) + ")";
  }
  if (check.name == "energy") {
    // No loss at all (reference 0) has no deviation to give: the kinematics are not physical.
    return "crush energy " + quantity(check.value) + " vs kinetic-energy loss " +
           quantity(check.reference) + ": " +
           (check.reference > 0 ? signed_percent(check.deviation) : std::string("no loss")) +
           " (limit +-" + percent_limit(check.limit) + ")";
  }
  if (check.name == "force") {
    return "crush forces " + quantity(check.value) + " and " + quantity(check.reference) +
           " differ by " + percent_limit(check.deviation) + " of the smaller (limit " +
           percent_limit(check.limit) + ")";
  }
  if (check.name == "pdof_relation") {
    return "PDOF1 + heading1 = " + quantity(check.value) +
           ", PDOF2 + heading2 + 180 = " + quantity(check.reference) + ": " +
           degrees_text(check.deviation) + " (limit +-" + degrees_text(check.limit, 0) + ")";
  }
  return check.name + ": ?";
}

std::vector<std::string> consistency_warning_texts(const Crash3Result& result,
                                                   const Scenario& scenario, UnitSystem units) {
  std::vector<std::string> texts;
  texts.reserve(result.warnings.size());
  for (const ConsistencyCheck& check : result.warnings) {
    texts.push_back(consistency_check_text(check, scenario, units));
  }
  return texts;
}

}  // namespace smacfit
