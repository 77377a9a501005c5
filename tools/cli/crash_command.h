// `smacfit crash` (CRASH3 closed-form reconstruction of a case) and `smacfit stiffness` (CRASH3
// A, B, G from one barrier test): argument handling and the calls. The analysis is
// core/crash3_case.h, its presentation tools/report/crash_report.h.
#pragma once

#include <iosfwd>
#include <string>
#include <vector>

#include "tools/cli/output_targets.h"

namespace smacfit {

struct CrashCommandOptions {
  std::string json_path;     // empty: no JSON file
  std::string html_path;     // empty: no HTML page
  double restitution = 0.0;  // e, 0 = classic CRASH3 (common velocity at maximum engagement)
  std::string units;         // --units si|us: the text report's system; empty: the case's
};

// `smacfit crash CASE [--json OUT] [--html OUT]`: exit status 0, or 2 for bad input (messages on
// `err`, each "file:line:column: field: problem", nothing written).
int run_crash_command(const std::string& case_path, const CrashCommandOptions& options,
                      std::ostream& out, std::ostream& err);

// The outputs of `crash`, each with its option (empty paths for those not given).
std::vector<NamedPath> crash_outputs(const CrashCommandOptions& options);

struct StiffnessCommandOptions {
  // Quantities as the user wrote them: "3000 lb", "30 mph", "20 in", or plain SI numbers.
  std::string mass;             // test mass
  std::string speed;            // barrier impact speed
  std::string crush;            // average residual crush
  std::string width;            // crush (damage) width
  std::string no_damage_speed;  // b0, required: no default
  std::string json_path;
  // --units si|us: the system the text leads with (the other in brackets); empty: the one most
  // of the quantities are written in.
  std::string units;
};

// `smacfit stiffness`: exit status 0, or 2 for bad input.
int run_stiffness_command(const StiffnessCommandOptions& options, std::ostream& out,
                          std::ostream& err);

}  // namespace smacfit
