#include "tools/case/case_rules.h"

#include <cmath>
#include <string>
#include <utility>

#include "core/collision.h"
#include "core/crash3_case.h"
#include "fit/parameters.h"
#include "fit/residuals.h"
#include "tools/case/input_text.h"

namespace smacfit {

namespace {

// The rules of the model (Scenario::validate, core/rules.cpp), which the reader's own checks
// normally meet first; each problem that is left is located at the field its path names, or at
// the deepest part of that path the file has (a value left at its default: its block).
void engine_problems(const CaseFile& case_file, std::vector<Diagnostic>* problems) {
  for (Problem& problem : case_file.scenario.validate()) {
    problems->push_back(case_file.diagnostic(problem.field, std::move(problem.message)));
  }
}

// The bodies at t = 0. No centre of gravity inside another body's outline (the start is first
// contact; `crash` applies that rule too, core/crash3_case.cpp). A vehicle without a structure
// cannot collide: the engine stops at the first contact. One that touches another body at t = 0
// can never run. Two bodies that both start at rest (or fixed) are in static contact and do not
// collide. Trailers are placed by the engine from the hitch and are not checked here.
void start_contact_problems(const CaseFile& case_file, std::vector<Diagnostic>* problems) {
  const Scenario& scenario = case_file.scenario;
  const std::size_t n = scenario.vehicles.size();
  if (n < 2 || scenario.start.size() != n) return;
  const SimulationSettings& sim = scenario.simulation;
  std::vector<Periphery> outlines;
  outlines.reserve(n);
  for (const Vehicle& vehicle : scenario.vehicles) {
    outlines.push_back(make_periphery(vehicle, sim.vector_spacing, {0.2, 0.2, 0.2, 0.2}));
  }
  const auto resting = [&](std::size_t i) {
    const StartState& s = scenario.start[i];
    return scenario.vehicles[i].fixed ||
           (std::abs(s.speed) < sim.rest_speed && std::abs(s.yaw_rate) < sim.rest_yaw_rate);
  };
  // A centre of gravity inside another body's outline is no first contact (core/scenario.h).
  for (Diagnostic& d : case_file.diagnostics(centres_inside_outlines(scenario))) {
    problems->push_back(std::move(d));
  }
  for (std::size_t i = 0; i < n; ++i) {
    for (std::size_t j = i + 1; j < n; ++j) {
      const Vehicle& a = scenario.vehicles[i];
      const Vehicle& b = scenario.vehicles[j];
      const bool a_soft = !a.structure && !a.fixed;
      const bool b_soft = !b.structure && !b.fixed;
      if (!a_soft && !b_soft) continue;
      if (a.fixed && b.fixed) continue;
      if (resting(i) && resting(j)) continue;
      const StartState& sa = scenario.start[i];
      const StartState& sb = scenario.start[j];
      if (outline_gap(outlines[i], {sa.x, sa.y}, sa.heading, outlines[j], {sb.x, sb.y},
                      sb.heading) > 0.0) {
        continue;
      }
      const std::size_t soft = a_soft ? i : j;
      const std::size_t other = a_soft ? j : i;
      problems->push_back(case_file.diagnostic(
          "start." + scenario.vehicles[soft].id,
          scenario.vehicles[soft].id + " touches " + scenario.vehicles[other].id +
              " at t = 0 but has no structure (kv or crash3) to compute the collision with; "
              "give it a structure, or start the vehicles apart"));
    }
  }
}

// What `fit` needs besides a case that simulates: unknowns with a range, and evidence to fit
// them against (the same rules the fitter applies: build_parameters and the residual count).
// Each problem of the unknowns is located at the entry of fit.unknowns its field names (`fit`
// for one no entry lists: a default speed or nuisance parameter).
void fit_problems(const CaseFile& case_file, std::vector<Diagnostic>* problems) {
  const Scenario& scenario = case_file.scenario;
  const FitSpec& spec = case_file.fit;
  std::vector<Problem> unknown_problems;
  const ParameterSet parameters = build_parameters(scenario, spec, &unknown_problems);
  for (Diagnostic& d : case_file.diagnostics(unknown_problems)) problems->push_back(std::move(d));
  if (parameters.size() == 0) {
    problems->push_back(case_file.diagnostic(
        spec.unknowns.empty() ? "vehicles" : "fit.unknowns",
        "nothing to fit: every body of the case is a fixed object and fit.unknowns lists none"));
    return;
  }
  const ResidualModel model(scenario, parameters);
  if (model.residual_count() == 0) {
    problems->push_back(case_file.diagnostic(
        "evidence",
        "nothing to fit against: the case has no evidence (rest positions, marks, "
        "crush, departures, delta-V or speeds) for the fit to match"));
  }
}

}  // namespace

std::vector<Diagnostic> case_problems(const CaseFile& case_file, CaseCommand command) {
  std::vector<Diagnostic> problems;
  switch (command) {
    case CaseCommand::Simulate:
      engine_problems(case_file, &problems);
      if (problems.empty()) start_contact_problems(case_file, &problems);
      break;
    case CaseCommand::Fit:
      problems = case_problems(case_file, CaseCommand::Simulate);
      fit_problems(case_file, &problems);
      break;
    case CaseCommand::Crash:
      problems = case_file.diagnostics(
          analyze_case_crash3(case_file.scenario, 0.0, /*checks_only=*/true).problems);
      break;
  }
  return problems;
}

bool report_command_problems(const CaseFile& case_file, CaseCommand command, std::ostream& err) {
  const std::vector<Diagnostic> problems = case_problems(case_file, command);
  if (problems.empty()) return true;
  for (const Diagnostic& d : problems) err << d.to_string() << '\n';
  err << "smacfit: " << problems.size() << " problem" << (problems.size() == 1 ? "" : "s") << " in "
      << printable(case_file.path) << "; nothing was written\n";
  return false;
}

}  // namespace smacfit
