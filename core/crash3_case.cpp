#include "core/crash3_case.h"

#include <cmath>
#include <optional>
#include <regex>

#include "core/crash3_text.h"

namespace smacfit {

namespace {

using crash3_text::crush_label;
using crash3_text::degrees;
using crash3_text::fixed;

// Per item of the analysed scenario, its index in the case.
struct IndexMaps {
  std::vector<int> crush;
  std::vector<int> rest;
  std::vector<int> departure;
};

// Rewrites "evidence.crush[j]" (and rest, departure) of the analysed scenario into the case's
// indices, so that every message names the item as the user wrote it.
std::string relabel(const std::string& text, const IndexMaps& maps) {
  static const std::regex kItem(R"(evidence\.(crush|rest|departure)\[(\d+)\])");
  std::string out;
  auto last = text.cbegin();
  for (std::sregex_iterator it(text.begin(), text.end(), kItem), end; it != end; ++it) {
    const std::smatch& match = *it;
    out.append(last, match[0].first);
    const std::string kind = match[1].str();
    const std::size_t index = std::stoul(match[2].str());
    const std::vector<int>& map =
        kind == "crush" ? maps.crush : (kind == "rest" ? maps.rest : maps.departure);
    const int mapped = index < map.size() ? map[index] : static_cast<int>(index);
    out += "evidence." + kind + "[" + std::to_string(mapped) + "]";
    last = match[0].second;
  }
  out.append(last, text.cend());
  return out;
}

void relabel_all(std::vector<std::string>* texts, const IndexMaps& maps) {
  for (std::string& text : *texts) text = relabel(text, maps);
}

// Evidence items of `list` whose vehicle moves, renumbered to the analysed vehicles; `kept`
// receives each kept item's index in the case.
// Whether case vehicle `vehicle` is analysed (moves): `reduced` maps each to its analysed index,
// -1 for a fixed object.
bool moves(int vehicle, const std::vector<int>& reduced) {
  return vehicle >= 0 && vehicle < static_cast<int>(reduced.size()) &&
         reduced[static_cast<std::size_t>(vehicle)] >= 0;
}

template <typename Item>
std::vector<Item> moving_items(const std::vector<Item>& list, const std::vector<int>& reduced,
                               std::vector<int>* kept) {
  std::vector<Item> items;
  for (std::size_t k = 0; k < list.size(); ++k) {
    Item item = list[k];
    if (!moves(item.vehicle, reduced)) continue;
    item.vehicle = reduced[static_cast<std::size_t>(item.vehicle)];
    kept->push_back(static_cast<int>(k));
    items.push_back(item);
  }
  return items;
}

// The analysed scenario: the case's moving vehicles and their evidence; a fixed object is the
// barrier of a one-vehicle CRASH3 analysis, its crush not used (CRASH3 takes a barrier as rigid).
IndexMaps reduce_to_moving_vehicles(const Scenario& source, Crash3CaseAnalysis* out) {
  Scenario& scenario = out->scenario;
  scenario.name = source.name;
  scenario.notes = source.notes;
  scenario.surface = source.surface;
  scenario.simulation = source.simulation;
  std::vector<int> reduced_vehicle(source.vehicles.size(), -1);
  for (std::size_t v = 0; v < source.vehicles.size(); ++v) {
    if (source.vehicles[v].fixed) {
      out->fixed_objects.push_back(source.vehicles[v].id);
      continue;
    }
    reduced_vehicle[v] = static_cast<int>(scenario.vehicles.size());
    out->case_vehicle.push_back(static_cast<int>(v));
    scenario.vehicles.push_back(source.vehicles[v]);
    scenario.start.push_back(source.start[v]);
  }
  IndexMaps maps;
  for (std::size_t k = 0; k < source.evidence.crush.size(); ++k) {
    const CrushEvidence& item = source.evidence.crush[k];
    if (!moves(item.vehicle, reduced_vehicle)) {
      out->notes.push_back(crush_label(static_cast<int>(k)) + ": crush of the fixed object " +
                           source.vehicles[static_cast<std::size_t>(item.vehicle)].id +
                           " not used (CRASH3 takes a barrier as rigid)");
    }
  }
  scenario.evidence.crush = moving_items(source.evidence.crush, reduced_vehicle, &maps.crush);
  scenario.evidence.rest = moving_items(source.evidence.rest, reduced_vehicle, &maps.rest);
  scenario.evidence.departure =
      moving_items(source.evidence.departure, reduced_vehicle, &maps.departure);
  out->case_crush = maps.crush;
  return maps;
}

// A crush item CRASH3 cannot use: no stiffness for the damaged side, or a PDOF that cannot
// crush that side (more than 90 deg from its inward normal).
void check_crush_item(const CrushEvidence& item, int case_index, int case_vehicle,
                      const Vehicle& vehicle, std::vector<Problem>* problems) {
  const std::string side{kSideNames[static_cast<std::size_t>(item.side)]};
  const std::string side_words =
      item.side == Side::Left || item.side == Side::Right ? side + " side" : side;
  const bool has_side_stiffness =
      vehicle.structure && vehicle.structure->crash3[static_cast<std::size_t>(item.side)];
  if (item.zone_stiffness.empty() && !has_side_stiffness) {
    problems->push_back(
        {crush_label(case_index), "the " + side_words + " of " + vehicle.id +
                                      " is damaged but has no CRASH3 stiffness: give vehicles[" +
                                      std::to_string(case_vehicle) + "].structure.crash3." + side +
                                      " {A, B} or this item's stiffness per zone"});
  }
  if (!item.pdof) return;
  const double normal = side_normal_pdof(item.side);
  const double alpha = wrap_angle(*item.pdof - normal);
  if (std::abs(alpha) < 0.5 * kPi) return;
  problems->push_back({crush_label(case_index) + ".pdof",
                       "PDOF " + degrees(*item.pdof) + " is " + degrees(std::abs(alpha)) +
                           " from the inward normal of the " + side + " (" + degrees(normal, 0) +
                           "); a force can crush this side only from within 90 deg of its "
                           "normal, i.e. a PDOF strictly between " +
                           degrees(wrap_angle(normal - 0.5 * kPi), 0) + " and " +
                           degrees(wrap_angle(normal + 0.5 * kPi), 0)});
}

// What CRASH3 needs of the case: one or two moving vehicles, crush evidence on a moving one,
// each crush item usable, and a start that is first contact (the impact configuration: no
// centre of gravity inside another body's outline).
void check_inputs(const Scenario& source, const IndexMaps& maps, Crash3CaseAnalysis* out) {
  const Scenario& scenario = out->scenario;
  const std::size_t moving = scenario.vehicles.size();
  if (moving < 1 || moving > 2) {
    out->problems.push_back({"vehicles",
                             "CRASH3 analyses one or two moving vehicles (a fixed object is a "
                             "barrier), got " +
                                 std::to_string(moving)});
  }
  if (source.evidence.crush.empty()) {
    out->problems.push_back(
        {"evidence.crush",
         "no crush evidence: the CRASH3 damage analysis needs at least one measured crush "
         "profile (evidence.crush: vehicle, side, width, offset, depths)"});
  } else if (scenario.evidence.crush.empty()) {
    out->problems.push_back({"evidence.crush",
                             "no crush evidence on a moving vehicle (only on fixed objects, "
                             "which CRASH3 takes as rigid)"});
  }
  for (std::size_t j = 0; j < scenario.evidence.crush.size(); ++j) {
    const CrushEvidence& item = scenario.evidence.crush[j];
    const auto vehicle = static_cast<std::size_t>(item.vehicle);
    check_crush_item(item, maps.crush[j], out->case_vehicle[vehicle], scenario.vehicles[vehicle],
                     &out->problems);
  }
  for (Problem& problem : centres_inside_outlines(source)) out->problems.push_back(problem);
}

// A problem of the analysed scenario in the case's own item numbering.
Problem relabel(const Problem& problem, const IndexMaps& maps) {
  return {relabel(problem.field, maps), relabel(problem.message, maps), problem.kind};
}

// CRASH3's own problems as problems of the case: an evidence item's at its field; one of the
// analysis's arguments ("vehicles", "start", "separation" of the scenario without its fixed
// objects, not the case's) with that name in its message, at no field.
void add_crash3_problems(const IndexMaps& maps, Crash3CaseAnalysis* out) {
  for (const Problem& problem : out->crash3.problems) {
    const Problem relabelled = relabel(problem, maps);
    if (relabelled.field.rfind("evidence.", 0) == 0) {
      out->problems.push_back(relabelled);
    } else {
      out->problems.push_back({"", relabelled.to_string()});
    }
  }
}

// The analysis's notes: the CRASH3 assumptions and where the impact speeds come from.
void add_assumption_notes(double restitution, bool have_separations, Crash3CaseAnalysis* out) {
  out->notes.push_back(
      "CRASH3 assumptions (design note D4): common velocity of the impulse centres at maximum "
      "engagement (no sideswipe), tire forces negligible during the impact, one PDOF per "
      "vehicle, separation position and heading = impact position and heading");
  out->notes.push_back(
      "impact course angles = start heading + sideslip of each vehicle; the case's start speeds "
      "are not used by this command");
  out->notes.push_back(
      "restitution e = " + fixed(restitution, 2) +
      (restitution == 0.0
           ? " (classic CRASH3: the damage delta-V is the approach phase, common velocity)"
           : ", convention: A and B fitted with E = m V^2 / 2, dV_total = (1 + e) dV (D5)"));
  if (!out->fixed_objects.empty()) {
    std::string ids;
    for (const std::string& id : out->fixed_objects) ids += (ids.empty() ? "" : ", ") + id;
    out->notes.push_back("fixed object " + ids + ": barrier impact (m2 -> infinity, D4)");
  }
  if (out->crash3.barrier) {
    out->notes.push_back(
        "one moving vehicle: barrier solution; no linear-momentum solution (the barrier takes "
        "any momentum)");
  }
  if (have_separations) return;
  for (const VehicleSeparation& s : out->separations) {
    if (!s.separation) {
      out->notes.push_back("no separation velocity for " +
                           out->scenario.vehicles[static_cast<std::size_t>(s.vehicle)].id + ": " +
                           s.reason + "; impact speeds unknown (damage gives delta-V only)");
    }
  }
}

// Every message and evidence index of the analysis in the case's own item numbering.
void relabel_to_case(const IndexMaps& maps, Crash3CaseAnalysis* out) {
  relabel_all(&out->crash3.notes, maps);
  for (DamageAnalysis& damage : out->crash3.damage) {
    relabel_all(&damage.notes, maps);
    for (Problem& problem : damage.problems) problem = relabel(problem, maps);
  }
  for (VehicleSeparation& s : out->separations) {
    s.reason = relabel(s.reason, maps);
    relabel_all(&s.notes, maps);
    if (s.departure_evidence >= 0) {
      s.departure_evidence = maps.departure[static_cast<std::size_t>(s.departure_evidence)];
    }
    if (!s.trajectory) continue;
    relabel_all(&s.trajectory->notes, maps);
    s.trajectory->message = relabel(s.trajectory->message, maps);
    if (s.trajectory->rest_evidence >= 0) {
      s.trajectory->rest_evidence =
          maps.rest[static_cast<std::size_t>(s.trajectory->rest_evidence)];
    }
  }
}

}  // namespace

Crash3CaseAnalysis analyze_case_crash3(const Scenario& case_scenario, double restitution,
                                       bool checks_only) {
  Crash3CaseAnalysis out;
  out.options.restitution.coefficient = restitution;
  out.options.restitution.convention = RestitutionConvention::EnergyAtMaximumEngagement;
  const IndexMaps maps = reduce_to_moving_vehicles(case_scenario, &out);
  check_inputs(case_scenario, maps, &out);
  if (!out.problems.empty() || checks_only) return out;

  // Separation velocities: departure evidence, else the trajectory analysis of the rest.
  out.separations = estimate_separations(out.scenario, out.trajectory_options);
  const std::optional<std::vector<SeparationVelocity>> separation =
      usable_separations(out.separations);
  out.crash3 = analyze_crash3(out.scenario, separation, out.options);
  add_crash3_problems(maps, &out);
  add_assumption_notes(restitution, separation.has_value(), &out);
  relabel_to_case(maps, &out);
  return out;
}

}  // namespace smacfit
