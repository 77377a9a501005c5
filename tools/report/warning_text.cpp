#include "tools/report/warning_text.h"

#include "core/trailer.h"
#include "core/units.h"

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

}  // namespace

std::string warning_text(const Warning& warning, const Scenario& scenario) {
  switch (warning.kind) {
    case WarningKind::StiffnessFromCrash3:
      return body_id(scenario, warning.body) + " " + side_name(warning.side) +
             ": Kv = " + number_text(warning.stiffness) +
             " N/m^2 derived from CRASH3 A, B by equal energy at a crush of " +
             number_text(warning.crush_depth) + " m";
    case WarningKind::StiffnessFromMean:
      return body_id(scenario, warning.body) + " " + side_name(warning.side) +
             ": no stiffness given; uses the mean Kv of the given sides, " +
             number_text(warning.stiffness) + " N/m^2";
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

std::vector<std::string> warning_texts(const Warnings& warnings, const Scenario& scenario) {
  std::vector<std::string> texts;
  texts.reserve(warnings.kept.size());
  for (const Warning& warning : warnings.kept) texts.push_back(warning_text(warning, scenario));
  return texts;
}

}  // namespace smacfit
