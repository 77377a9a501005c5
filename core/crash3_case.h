// The CRASH3 analysis of a whole case, as `smacfit crash` runs it and as the fit's report quotes
// it: the case's moving vehicles (a fixed object is a barrier), its crush evidence checked for
// what CRASH3 needs, the separation velocities from departure evidence or the trajectory
// analysis of the rest positions, and CRASH3 itself (crash3.h). Every message names the case's
// own items ("evidence.crush[2]"), though the fixed objects are taken out. Pure: no I/O.
#pragma once

#include <string>
#include <vector>

#include "core/crash3.h"
#include "core/problem.h"
#include "core/scenario.h"
#include "core/trajectory_analysis.h"

namespace smacfit {

struct Crash3CaseAnalysis {
  // The scenario analysed: the case's scenario without fixed objects (a fixed object makes the
  // analysis a barrier impact of the remaining vehicle) and without their evidence items.
  Scenario scenario;
  std::vector<int> case_vehicle;           // per analysed vehicle, its index in the case
  std::vector<int> case_crush;             // per analysed crush item, its index in evidence.crush
  std::vector<std::string> fixed_objects;  // ids of the fixed objects taken out
  Crash3Options options;
  TrajectoryOptions trajectory_options;
  std::vector<VehicleSeparation> separations;  // one per analysed vehicle
  Crash3Result crash3;
  std::vector<std::string> notes;  // the analysis's own notes (assumptions, fall-backs)
  // Input problems, each naming its field in the case. Non-empty: nothing else is valid.
  std::vector<Problem> problems;
};

// Checks the crush evidence, estimates the separation velocities (departure evidence or
// trajectory analysis) and runs the CRASH3 analysis with restitution `restitution` (0: classic
// CRASH3, common velocity at maximum engagement); with `checks_only`, only the checks.
Crash3CaseAnalysis analyze_case_crash3(const Scenario& case_scenario, double restitution,
                                       bool checks_only = false);

}  // namespace smacfit
