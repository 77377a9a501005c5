#include "tools/report/results_json.h"

#include "tools/report/warning_text.h"

namespace smacfit {

#ifndef SMACFIT_VERSION
#define SMACFIT_VERSION "unknown"
#endif

const char* program_version() { return SMACFIT_VERSION; }

const std::string& body_id(const SimulationResult& result, int body) {
  static const std::string kUnknown = "?";
  const int vehicles = static_cast<int>(result.vehicles.size());
  if (body >= 0 && body < vehicles) return result.vehicles[body].id;
  // The trailer bodies follow the vehicles in the order of their vehicles, as result.trailers.
  const int trailer = body - vehicles;
  if (trailer >= 0 && trailer < static_cast<int>(result.trailers.size())) {
    return result.trailers[trailer].body.id;
  }
  return kUnknown;
}

namespace {

nlohmann::json vector_json(const Vec2& v) { return nlohmann::json::array({v.x(), v.y()}); }

nlohmann::json separation_json(const SeparationState& separation, bool with_pose) {
  nlohmann::json entry = {{"time", separation.time},
                          {"speed", separation.speed()},
                          {"direction", separation.direction() * kRadToDeg},
                          {"yaw_rate", separation.state.yaw_rate * kRadToDeg}};
  if (with_pose) {
    entry["x"] = separation.state.position.x();
    entry["y"] = separation.state.position.y();
    entry["heading"] = separation.state.heading * kRadToDeg;
  }
  return entry;
}

nlohmann::json crush_json(const VehicleOutcome& outcome) {
  nlohmann::json crush = nlohmann::json::object();
  for (int side = 0; side < 4; ++side) {
    const SideCrush& c = outcome.crush[side];
    if (c.max_crush <= 0.0) continue;
    nlohmann::json entry = {{"max", c.max_crush}, {"residual_max", c.max_residual}};
    if (c.has_profile) {
      entry["profile"] = {
          {"width", c.width},
          {"offset", c.offset},
          {"depths", nlohmann::json(std::vector<double>(c.profile.begin(), c.profile.end()))}};
    }
    crush[std::string(kSideNames[side])] = entry;
  }
  return crush;
}

// The result fields of one body (a vehicle or a trailer): rest, path, and if it touched
// anything its separation, delta-V, PDOF, impulse and crush.
nlohmann::json body_json(const VehicleOutcome& outcome) {
  const VehicleState& s = outcome.final_state;
  nlohmann::json body = {
      {"id", outcome.id},
      {"at_rest", outcome.at_rest},
      {"rest",
       {{"x", s.position.x()},
        {"y", s.position.y()},
        {"heading", s.heading * kRadToDeg},
        {"time", outcome.rest_time}}},
      {"path_length", outcome.path_length},
  };
  if (outcome.contact) {
    add_separations(outcome, true, &body);
    body["delta_v"] = outcome.delta_v;
    body["pdof"] = outcome.pdof * kRadToDeg;
    body["impulse"] = vector_json(outcome.impulse);
    body["crush"] = crush_json(outcome);
  }
  return body;
}

nlohmann::json trailer_json(const TrailerOutcome& trailer) {
  nlohmann::json entry = body_json(trailer.body);
  entry["articulation"] = trailer.articulation * kRadToDeg;
  entry["max_articulation"] = trailer.max_articulation * kRadToDeg;
  entry["jackknifed"] = trailer.jackknifed;
  if (trailer.jackknifed) entry["jackknife_time"] = trailer.jackknife_time;
  entry["max_hitch_gap"] = trailer.max_hitch_gap;
  return entry;
}

// A constraint as the case defined it (its form and magnitudes, which every presentation of
// results must state) and what it delivered.
nlohmann::json constraint_json(const Scenario& scenario, const ImpulsiveConstraint& spec,
                               const ConstraintOutcome& c) {
  auto time = [&](double t) { return c.opened ? nlohmann::json(t) : nlohmann::json(nullptr); };
  nlohmann::json entry = {
      {"name", c.name},
      {"between",
       {scenario.vehicles[spec.vehicle].id,
        spec.other >= 0 ? scenario.vehicles[spec.other].id : std::string("ground")}},
      {"point", vector_json(spec.point)},
      {"start", spec.start ? nlohmann::json(*spec.start) : nlohmann::json("contact")},
      {"duration", spec.duration},
      {"opened", c.opened},
      {"opened_at", time(c.opened_at)},
      {"closed_at", time(c.closed_at)},
      {"released", c.released},
      {"linear_impulse", c.linear_impulse},
      {"angular_impulse", c.angular_impulse},
      {"work", c.work}};
  if (spec.max_impulse > 0) {
    entry["linear"] = {{"stiffness", spec.stiffness},
                       {"damping", spec.damping},
                       {"max_impulse", spec.max_impulse}};
  }
  if (spec.max_angular_impulse > 0) {
    entry["angular"] = {{"stiffness", spec.angular_stiffness},
                        {"damping", spec.angular_damping},
                        {"max_impulse", spec.max_angular_impulse}};
  }
  return entry;
}

nlohmann::json points_json(const std::vector<Vec2>& points) {
  nlohmann::json list = nlohmann::json::array();
  for (const Vec2& p : points) list.push_back(vector_json(p));
  return list;
}

// The outline object of one body: undeformed in its own axes, deformed at separation and rest.
void add_outline(const Periphery& periphery, const VehicleOutcome& outcome, nlohmann::json* body) {
  Periphery undeformed = periphery;
  undeformed.free_length = undeformed.undeformed;
  (*body)["undeformed_vehicle_axes"] = points_json(outline_points(undeformed, VehicleState{}));
  auto at = [&](const VehicleState& s, double time) {
    return nlohmann::json{{"time", time},
                          {"x", s.position.x()},
                          {"y", s.position.y()},
                          {"heading", s.heading * kRadToDeg},
                          {"points", points_json(outline_points(periphery, s))}};
  };
  if (outcome.primary_separation.valid) {
    (*body)["separation"] = at(outcome.primary_separation.state, outcome.primary_separation.time);
  }
  (*body)["rest"] = at(outcome.final_state, outcome.rest_time);
}

}  // namespace

void add_separations(const VehicleOutcome& outcome, bool with_pose, nlohmann::json* body) {
  if (outcome.primary_separation.valid) {
    (*body)["separation"] = separation_json(outcome.primary_separation, with_pose);
  }
  if (outcome.last_contact.valid) {
    (*body)["last_contact"] = separation_json(outcome.last_contact, with_pose);
  }
}

bool last_contact_is_later(const VehicleOutcome& outcome) {
  return outcome.last_contact.valid &&
         (!outcome.primary_separation.valid ||
          outcome.last_contact.time > outcome.primary_separation.time);
}

nlohmann::json simulation_result_json(const CaseFile& case_file, const SimulationResult& result) {
  const Scenario& scenario = case_file.scenario;
  nlohmann::json vehicles = nlohmann::json::array();
  for (const VehicleOutcome& outcome : result.vehicles) vehicles.push_back(body_json(outcome));
  add_vehicle_extensions(scenario, result, &vehicles);
  nlohmann::json contacts = nlohmann::json::array();
  for (const ContactInterval& c : result.contacts) {
    contacts.push_back({{"vehicles", {body_id(result, c.vehicle_a), body_id(result, c.vehicle_b)}},
                        {"start", c.start},
                        {"end", c.end}});
  }
  nlohmann::json energy = {{"crush", result.energy.crush},
                           {"friction", result.energy.friction},
                           {"restitution", result.energy.restitution}};
  nlohmann::json json = {
      {"format", "smacfit-result/1"},
      {"command", "simulate"},
      {"contact", result.contact},
      {"contacts", contacts},
      {"energy", energy},
      {"vehicles", vehicles},
      {"warnings", warning_texts(result.warnings, scenario)},
      {"run",
       {{"version", program_version()},
        {"input_sha256", case_file.sha256},
        {"end_time", result.end_time},
        {"steps", result.steps}}},
  };
  add_constraints(scenario, result, &json);
  return json;
}

void add_vehicle_extensions(const Scenario& scenario, const SimulationResult& result,
                            nlohmann::json* vehicles) {
  for (std::size_t i = 0; i < result.vehicles.size() && i < vehicles->size(); ++i) {
    const VehicleOutcome& outcome = result.vehicles[i];
    if (i < scenario.vehicles.size() && scenario.vehicles[i].steering.active()) {
      (*vehicles)[i]["steering"] = {
          {"free_from", outcome.steering_free_from >= 0 ? nlohmann::json(outcome.steering_free_from)
                                                        : nlohmann::json(nullptr)},
          {"final_angle", outcome.final_steer * kRadToDeg}};
    }
  }
  for (const TrailerOutcome& trailer : result.trailers) {
    if (trailer.vehicle >= 0 && trailer.vehicle < static_cast<int>(vehicles->size())) {
      (*vehicles)[trailer.vehicle]["trailer"] = trailer_json(trailer);
    }
  }
}

void add_constraints(const Scenario& scenario, const SimulationResult& result,
                     nlohmann::json* json) {
  if (scenario.constraints.empty()) return;
  (*json)["energy"]["constraint"] = result.energy.constraint;
  nlohmann::json constraints = nlohmann::json::array();
  for (std::size_t k = 0; k < result.constraints.size() && k < scenario.constraints.size(); ++k) {
    constraints.push_back(
        constraint_json(scenario, scenario.constraints[k], result.constraints[k]));
  }
  (*json)["constraints"] = constraints;
}

nlohmann::json outline_json(const SimulationResult& result) {
  const std::size_t vehicle_count = result.vehicles.size();
  nlohmann::json vehicles = nlohmann::json::array();
  for (std::size_t i = 0; i < vehicle_count; ++i) {
    const VehicleOutcome& outcome = result.vehicles[i];
    nlohmann::json vehicle = {{"id", outcome.id}};
    if (i < result.peripheries.size()) add_outline(result.peripheries[i], outcome, &vehicle);
    vehicles.push_back(vehicle);
  }
  for (std::size_t k = 0; k < result.trailers.size(); ++k) {
    const TrailerOutcome& trailer = result.trailers[k];
    if (trailer.vehicle < 0 || trailer.vehicle >= static_cast<int>(vehicle_count)) continue;
    nlohmann::json body = {{"id", trailer.body.id}};
    const std::size_t index = vehicle_count + k;
    if (index < result.peripheries.size())
      add_outline(result.peripheries[index], trailer.body, &body);
    vehicles[trailer.vehicle]["trailer"] = body;
  }
  return {{"format", "smacfit-outline/1"}, {"frame", "SAE earth axes, m"}, {"vehicles", vehicles}};
}

}  // namespace smacfit
