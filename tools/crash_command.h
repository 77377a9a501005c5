// `smacfit crash` (CRASH3 closed-form reconstruction of a case) and `smacfit stiffness` (CRASH3
// A, B, G from one barrier test): the computation, the EDCRASH-style text report and the
// `--json` result object. The physics is in core/crash3.h and core/trajectory_analysis.h; this
// file only prepares the case, checks the evidence, and presents the results.
#pragma once

#include <iosfwd>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "core/crash3.h"
#include "core/trajectory_analysis.h"
#include "tools/case_reader.h"

namespace smacfit {

struct CrashCommandOptions {
  std::string json_path;     // empty: no JSON file
  double restitution = 0.0;  // e, 0 = classic CRASH3 (common velocity at maximum engagement)
};

// The CRASH3 analysis of a case, before any printing.
struct CrashCaseAnalysis {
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
  std::vector<std::string> notes;  // the command's own notes (assumptions, fall-backs)
  // Input problems (each names its field, located). Non-empty: nothing else is valid.
  std::vector<Diagnostic> problems;
};

// Checks the crush evidence, estimates the separation velocities (departure evidence or
// trajectory analysis) and runs the CRASH3 analysis; with `checks_only`, only the checks. Pure:
// no I/O.
CrashCaseAnalysis analyze_case_crash3(const CaseFile& case_file, const CrashCommandOptions& options,
                                      bool checks_only = false);

// The problems that stop `smacfit crash` on this case (located), for `smacfit check`.
std::vector<Diagnostic> crash_input_problems(const CaseFile& case_file);

// The `--json` object of `smacfit crash` (SI, angles in degrees).
nlohmann::json crash_result_json(const CaseFile& case_file, const CrashCaseAnalysis& analysis);

// The EDCRASH-style text report.
std::string crash_report(const CaseFile& case_file, const CrashCaseAnalysis& analysis);

// `smacfit crash CASE [--json OUT]`: exit status 0, or 2 for bad input (messages on `err`, each
// "file:line:column: field: problem", nothing written).
int run_crash_command(const std::string& case_path, const CrashCommandOptions& options,
                      std::ostream& out, std::ostream& err);

struct StiffnessCommandOptions {
  // Quantities as the user wrote them: "3000 lb", "30 mph", "20 in", or plain SI numbers.
  std::string mass;             // test mass
  std::string speed;            // barrier impact speed
  std::string crush;            // average residual crush
  std::string width;            // crush (damage) width
  std::string no_damage_speed;  // b0, required: no default
  std::string json_path;
};

// `smacfit stiffness`: exit status 0, or 2 for bad input.
int run_stiffness_command(const StiffnessCommandOptions& options, std::ostream& out,
                          std::ostream& err);

}  // namespace smacfit
