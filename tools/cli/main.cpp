// The `smacfit` command line: each command's options bound by its add_* function, the parsed
// command dispatched to its file (tools/cli/*_command.h). Exit status: 0 success, 2 bad input
// (case file or command line), 3 fit not converged, 4 numerical failure (NaN or runaway), 1 an
// unexpected internal error.
#include <CLI/CLI.hpp>
#include <algorithm>
#include <cstdint>
#include <functional>
#include <iostream>
#include <optional>
#include <string>
#include <vector>

#include "tools/case/input_text.h"
#include "tools/cli/batch_command.h"
#include "tools/cli/check_command.h"
#include "tools/cli/cli_support.h"
#include "tools/cli/crash_command.h"
#include "tools/cli/fit_command.h"
#include "tools/cli/output_files.h"
#include "tools/cli/report_command.h"
#include "tools/cli/simulate_command.h"
#include "tools/report/finite_guard.h"
#include "tools/report/results_json.h"

namespace smacfit {
namespace {

// Refuses, before anything is run or written: an output option given an empty path, an output
// that cannot be written (prepare_outputs: a folder, a FIFO that no process reads; it opens the
// streams the command will write through), and one that would destroy an input or another
// output (output_path_problems). Each problem on stderr, and false.
bool outputs_are_safe(const CLI::App& app, const std::string& command,
                      const std::vector<NamedPath>& inputs, std::vector<NamedPath> outputs) {
  const CLI::App* parsed = app.get_subcommand(command);
  std::vector<std::string> problems;
  for (const NamedPath& output : outputs) {
    if (output.path.empty() && parsed->count(output.option) > 0) {
      problems.push_back(output.option + ": an empty path; give the file to write");
    }
  }
  std::erase_if(outputs, [](const NamedPath& output) { return output.path.empty(); });
  for (std::string& problem : prepare_outputs(outputs)) problems.push_back(std::move(problem));
  for (std::string& problem : output_path_problems(inputs, outputs)) {
    problems.push_back(std::move(problem));
  }
  for (const std::string& problem : problems) std::cerr << "smacfit: " << problem << '\n';
  if (!problems.empty()) std::cerr << "smacfit: nothing was run or written\n";
  return problems.empty();
}

// A first word that is no command and no option: "unknown command 'fitt' (did you mean
// 'fit'?)" with the commands, instead of CLI11's "A subcommand is required"; false then.
bool command_is_known(int argc, char** argv, const std::vector<std::string>& commands) {
  if (argc < 2 || argv[1][0] == '-') return true;
  const std::string word = argv[1];
  if (std::find(commands.begin(), commands.end(), word) != commands.end()) return true;
  std::string closest;
  std::size_t closest_distance = 3;
  std::string list;
  for (const std::string& command : commands) {
    list += (list.empty() ? "" : ", ") + command;
    if (const std::size_t distance = edit_distance(word, command); distance < closest_distance) {
      closest_distance = distance;
      closest = command;
    }
  }
  std::cerr << "smacfit: unknown command '" << printable(word) << "'"
            << (closest.empty() ? "" : " (did you mean '" + closest + "'?)")
            << "; the commands are " << list << " (smacfit --help)\n";
  return false;
}

// Reads one value of an option from the text the command line gives (tools/cli/cli_support.h):
// the problem, or empty when the option takes it.
using ReadValue = std::function<std::string(const std::string& text)>;

// An option (or a positional argument) whose every value `read` takes: a value it does not take
// ends the parse with its problem ("--threads 0: must be 1 to 256"; exit 2, nothing run).
CLI::Option* add_read_option(CLI::App* command, const std::string& name, const ReadValue& read,
                             const std::string& description, const std::string& type_name) {
  const auto callback = [read](const CLI::results_t& results) {
    for (const std::string& text : results) {
      const std::string problem = read(text);
      if (!problem.empty()) throw CLI::ValidationError(problem);
    }
    return true;
  };
  return command->add_option(name, callback, description)->type_name(type_name);
}

// A text option or argument (a name, an input path): any text but an empty one.
CLI::Option* add_text_option(CLI::App* command, const std::string& name, std::string* value,
                             const std::string& description, const std::string& type_name) {
  return add_read_option(
      command, name,
      [name, value](const std::string& text) { return read_text_option(name, text, value); },
      description, type_name);
}

CLI::Option* add_whole_number_option(CLI::App* command, const std::string& name, int* value,
                                     WholeNumberRange range, const std::string& description) {
  return add_read_option(
      command, name,
      [name, value, range](const std::string& text) {
        return read_whole_number_option(name, text, range, value);
      },
      description, "N");
}

CLI::Option* add_number_option(CLI::App* command, const std::string& name, double* value,
                               const NumberRange& range, const std::string& description,
                               const std::string& type_name) {
  return add_read_option(
      command, name,
      [name, value, range](const std::string& text) {
        return read_number_option(name, text, range, value);
      },
      description, type_name);
}

// --seed: what fit.random_seed takes, no more (fit/fit_spec.h seed_from_text).
template <typename Seed>
void add_seed_option(CLI::App* command, std::optional<Seed>* seed, const std::string& description) {
  add_read_option(
      command, "--seed",
      [seed](const std::string& text) {
        std::uint64_t value = 0;
        std::string problem = read_seed_option("--seed", text, &value);
        if (problem.empty()) *seed = static_cast<Seed>(value);
        return problem;
      },
      description, "SEED");
}

// The case file of check, simulate, fit and crash.
void add_case_argument(CLI::App* command, std::string* case_path) {
  add_text_option(command, "CASE", case_path, "Case file (.yaml or .json)", "FILE")->required();
}

// --units si|us: the system of units of what the command prints, its text and Markdown reports,
// its HTML page and its diagram (cases/case-format.md, "Display units"); without it the case's.
// The JSON stays SI.
void add_units_option(CLI::App* command, std::string* units,
                      const std::string& description =
                          "Units of what is printed and of the Markdown, HTML and SVG outputs: si "
                          "or us (ft, in, mph, lb, lbf, g); default: the case's `units`, else the "
                          "system the case mostly writes. JSON stays SI") {
  add_read_option(
      command, "--units",
      [units](const std::string& text) {
        return read_choice_option("--units", text, {"si", "us"}, units);
      },
      description, "si|us");
}

void add_check(CLI::App& app, std::string* case_path, std::string* json_path, std::string* units) {
  CLI::App* command = app.add_subcommand(
      "check", "Validate a case file and print what was read, with units (exit 2 on problems)");
  add_case_argument(command, case_path);
  command->add_option("--json", *json_path,
                      "Write the case as read (SI, angles in degrees) with what would stop "
                      "`crash` and `fit` (format smacfit-result/1) to this file");
  add_units_option(command, units);
}

void add_simulate(CLI::App& app, SimulateCommandOptions* options) {
  CLI::App* command = app.add_subcommand(
      "simulate",
      "Run the SMAC simulation from the case's start state to rest (or simulation.max_time) and "
      "print rest position, heading, time to rest and path length per vehicle");
  add_case_argument(command, &options->case_path);
  command->add_option("--json", options->json_path,
                      "Write the result object (format smacfit-result/1) to this file");
  command->add_option("--trace", options->trace_path,
                      "Write the time history (CSV: t, X, Y, heading, u, v, r per vehicle; "
                      "steer, slip, forces and friction per wheel; collision force, "
                      "moment and crush per vehicle; contact flag) to this file");
  command->add_option("--outline", options->outline_path,
                      "Write the deformed outlines at separation and at rest (JSON, earth "
                      "axes) to this file, for diagrams");
  command->add_option("--svg", options->svg_path,
                      "Write the scene diagram (SVG, to scale, SAE frame) to this file");
  command->add_option("--html", options->html_path,
                      "Write the report (one self-contained HTML page: scene with a time "
                      "slider, time histories, results) to this file");
  add_units_option(command, &options->units);
}

// --posterior N|auto: `auto`, or a whole number of kept samples.
std::string read_posterior_option(const std::string& text, FitCommandOptions* options) {
  options->posterior_until_converged = text == "auto";
  if (options->posterior_until_converged) {
    options->posterior = 0;
    return "";
  }
  if (read_whole_number_option("--posterior", text, kPosteriorRange, &options->posterior).empty()) {
    return "";
  }
  return option_problem(
      "--posterior", text,
      "must be auto or a whole number from 0 to " + std::to_string(kPosteriorRange.high));
}

void add_fit(CLI::App& app, FitCommandOptions* options) {
  CLI::App* command = app.add_subcommand(
      "fit",
      "Find the unknowns (by default the impact speeds) for which the simulation best matches "
      "the evidence; print and write the best fit with its uncertainty, the residual of every "
      "evidence item, the CRASH3 estimate beside it and alternative solutions. Exit 0 when "
      "converged, 3 when not (results still written)");
  add_case_argument(command, &options->case_path);
  command->add_option("--json", options->json_path,
                      "Write the result object (format smacfit-result/1) to this file");
  command->add_option("--report", options->report_path,
                      "Write the report (Markdown, as printed) to this file");
  command->add_option("--svg", options->svg_path,
                      "Write the scene diagram of the best fit (SVG, to scale, SAE frame, "
                      "alternatives faintly) to this file");
  command->add_option("--html", options->html_path,
                      "Write the report (one self-contained HTML page: scene with a time slider, "
                      "time histories, unknowns, residuals, CRASH3) to this file");
  add_units_option(command, &options->units);
  add_whole_number_option(command, "--monte-carlo", &options->monte_carlo, kMonteCarloRange,
                          "Re-fit N times with the evidence perturbed by its sigmas (and "
                          "fit.uncertain inputs drawn from their ranges); report 5/50/95 % "
                          "percentiles (0 to 10000)");
  add_whole_number_option(command, "--threads", &options->threads, kThreadsRange,
                          "Run starts and Monte Carlo samples on N threads (results identical "
                          "for any N; 1 to 256)");
  add_text_option(command, "--optimizer", &options->optimizer,
                  "Override fit.optimizer: auto, nlopt, ceres or an NLopt algorithm name", "NAME");
  add_read_option(
      command, "--posterior",
      [options](const std::string& text) { return read_posterior_option(text, options); },
      "Sample the posterior of every unknown after the fit (ensemble MCMC), N kept samples "
      "(0 to 1000000), or `auto`: until the chain has converged; its median and 16-84 % "
      "interval become the headline (overrides fit.posterior.samples)",
      "N|auto");
  add_seed_option(command, &options->random_seed,
                  "Replace the case's fit.random_seed, a whole number from 0 to 2^63 - 1 (the "
                  "starts, the Monte Carlo draws and the posterior's walkers follow from it)");
  command->add_option("--chain", options->chain_path,
                      "Write the posterior's kept samples to this file (CSV: step, walker, the "
                      "unknowns in SI, log-density)");
}

void add_crash(CLI::App& app, std::string* case_path, CrashCommandOptions* options) {
  CLI::App* command = app.add_subcommand(
      "crash",
      "CRASH3 closed-form reconstruction (EDCRASH-style report): crush energy, force, impulse "
      "centre, delta-V and PDOF from evidence.crush; separation velocities from "
      "evidence.departure or a trajectory analysis of evidence.rest; impact speeds by linear "
      "momentum where the impact courses allow it; consistency checks");
  add_case_argument(command, case_path);
  command->add_option("--json", options->json_path,
                      "Write the result object (format smacfit-result/1) to this file");
  command->add_option("--html", options->html_path,
                      "Write the report as one self-contained HTML page to this file");
  add_units_option(command, &options->units);
  add_number_option(command, "--restitution", &options->restitution, kRestitutionRange,
                    "Coefficient of restitution e (0 <= e < 1) applied to the damage "
                    "delta-V as (1 + e) (default 0: classic CRASH3, common velocity)",
                    "E");
}

void add_stiffness(CLI::App& app, StiffnessCommandOptions* options) {
  CLI::App* command = app.add_subcommand(
      "stiffness",
      "CRASH3 stiffness A, B, G (and d0, d1, Kv at the test crush) of a surface from one "
      "full-width barrier test; quantities take units (\"3000 lb\", \"30 mph\", \"20 in\") "
      "or are plain SI numbers");
  add_text_option(command, "--mass", &options->mass, "Test mass (1 kg to 10^6 kg)", "MASS")
      ->required();
  add_text_option(command, "--speed", &options->speed, "Barrier impact speed", "SPEED")->required();
  add_text_option(command, "--crush", &options->crush,
                  "Average residual crush, e.g. (C1 + 2 C2 + ... + 2 C5 + C6) / 10", "LENGTH")
      ->required();
  add_text_option(command, "--width", &options->width, "Crush (damage) width", "LENGTH")
      ->required();
  add_text_option(command, "--no-damage-speed", &options->no_damage_speed,
                  "b0, the highest impact speed that leaves no residual crush. "
                  "Required, no default: 5 mph is customary for fronts in the CRASH "
                  "literature (not verified against a primary source), but the value "
                  "must be chosen by the user for the surface tested",
                  "SPEED")
      ->required();
  command->add_option("--json", options->json_path,
                      "Write the result object (format smacfit-result/1) to this file");
  add_units_option(command, &options->units,
                   "Units the printed figures lead with, the other system in brackets: si or us "
                   "(lb, in, mph, lbf/in); default: the system most of the quantities are "
                   "written in. JSON stays SI");
}

void add_batch(CLI::App& app, BatchCommandOptions* options) {
  CLI::App* command = app.add_subcommand(
      "batch",
      "Fit many cases into one output directory: per case its --json result, Markdown report "
      "and HTML page, and a summary (summary.csv, summary.json, index.html). A case that "
      "fails is recorded with its error and the batch goes on; a case whose result is there "
      "with the same input hash is kept. Exit 0 when every case converged (tools/cli/batch.md)");
  add_read_option(
      command, "INPUT",
      [options](const std::string& text) {
        std::string input;
        std::string problem = read_text_option("INPUT", text, &input);
        if (problem.empty()) options->inputs.push_back(input);
        return problem;
      },
      "Directories (their .yaml, .yml and .json files), glob patterns (quoted) or case files",
      "PATH")
      ->expected(CLI::detail::expected_max_vector_size);
  add_text_option(command, "--manifest", &options->manifest_path,
                  "A file listing cases, one a line: PATH [name=NAME] [monte_carlo=N] "
                  "[optimizer=NAME] [seed=N]",
                  "FILE");
  command->add_option("--out", options->output_dir, "Output directory")->required();
  add_whole_number_option(
      command, "--jobs", &options->jobs, kThreadsRange,
      "Fit N cases at once (results identical for any N, summary in input order; 1 to 256)");
  add_whole_number_option(command, "--threads", &options->threads, kThreadsRange,
                          "Threads of each case's fit (1 to 256)");
  add_whole_number_option(
      command, "--monte-carlo", &options->monte_carlo, kMonteCarloRange,
      "Monte Carlo samples of every case (0 to 10000; a manifest line may set its own)");
  add_text_option(command, "--optimizer", &options->optimizer,
                  "Override every case's fit.optimizer", "NAME");
  add_number_option(command, "--timeout", &options->timeout_seconds, kTimeoutRange,
                    "Wall-clock limit of each case's fit (0.001 to 604800 s, 0 for none); a case "
                    "that reaches it is recorded as not converged, its results written, and the "
                    "batch goes on",
                    "SECONDS");
  add_units_option(command, &options->units);
  add_seed_option(command, &options->random_seed,
                  "Replace every case's fit.random_seed, a whole number from 0 to 2^63 - 1 (a "
                  "manifest line's seed= wins)");
  command->add_flag("--rerun", options->rerun,
                    "Fit every case again, even one whose result is there");
}

void add_report(CLI::App& app, ReportCommandOptions* options) {
  CLI::App* command = app.add_subcommand(
      "report",
      "Redraw a saved --json result of simulate or fit as a scene diagram and an HTML report, "
      "without re-running");
  add_text_option(command, "RESULT", &options->result_path,
                  "Result file (--json of simulate or fit)", "FILE")
      ->required();
  command->add_option("--html", options->html_path, "Write the HTML report to this file");
  command->add_option("--svg", options->svg_path, "Write the scene diagram to this file");
  add_units_option(command, &options->units,
                   "Units of the diagram and the page: si or us (ft, in, mph, lb, lbf); "
                   "default: the result's own (its scene.length_unit, the case's display units)");
}

// Every command's options, bound to the command line by the add_* functions.
struct CommandLine {
  std::string case_path;  // check, crash
  std::string check_json_path;
  std::string check_units;
  SimulateCommandOptions simulate;
  FitCommandOptions fit;
  CrashCommandOptions crash;
  StiffnessCommandOptions stiffness;
  BatchCommandOptions batch;
  ReportCommandOptions report;
};

// Runs the command that was parsed, after refusing any output that would destroy an input.
int dispatch(const CLI::App& app, const CommandLine& c) {
  const auto parsed = [&app](const char* name) { return app.got_subcommand(name); };
  const auto safe = [&app](const char* command, const std::vector<NamedPath>& inputs,
                           const std::vector<NamedPath>& outputs) {
    return outputs_are_safe(app, command, inputs, outputs);
  };
  if (parsed("check")) {
    if (!safe("check", {{"CASE", c.case_path}}, check_outputs(c.check_json_path))) {
      return kExitBadInput;
    }
    return run_check_command(c.case_path, c.check_json_path, c.check_units);
  }
  if (parsed("crash")) {
    if (!safe("crash", {{"CASE", c.case_path}}, crash_outputs(c.crash))) return kExitBadInput;
    return run_crash_command(c.case_path, c.crash, std::cout, std::cerr);
  }
  if (parsed("stiffness")) {
    if (!safe("stiffness", {}, {{"--json", c.stiffness.json_path}})) return kExitBadInput;
    return run_stiffness_command(c.stiffness, std::cout, std::cerr);
  }
  if (parsed("fit")) {
    if (!safe("fit", {{"CASE", c.fit.case_path}}, fit_outputs(c.fit))) return kExitBadInput;
    return run_fit_command(c.fit);
  }
  if (parsed("batch")) return run_batch_command(c.batch, std::cout, std::cerr);
  if (parsed("report")) {
    if (!safe("report", {{"RESULT", c.report.result_path}},
              {{"--html", c.report.html_path}, {"--svg", c.report.svg_path}})) {
      return kExitBadInput;
    }
    return run_report_command(c.report, std::cout, std::cerr);
  }
  if (parsed("simulate")) {
    if (!safe("simulate", {{"CASE", c.simulate.case_path}}, simulate_outputs(c.simulate))) {
      return kExitBadInput;
    }
    return run_simulate_command(c.simulate);
  }
  return kExitBadInput;
}

int run(int argc, char** argv) {
  CLI::App app{
      "smacfit: SMAC-style reconstruction of highway collisions.\n"
      "Reads a case file (YAML or JSON; see cases/case-format.md): `fit` finds the impact speeds\n"
      "that best explain the evidence, `simulate` runs the vehicles from their start state to\n"
      "rest, `crash` gives the CRASH3 estimate."};
  app.require_subcommand(1);
  app.set_version_flag("--version", program_version());
  // Every problem of the command line as every other message: "smacfit: " and the problem.
  app.failure_message([](const CLI::App*, const CLI::Error& e) {
    return "smacfit: " + std::string(e.what()) +
           "\nsmacfit: nothing was run or written (--help lists the options)\n";
  });
  CommandLine c;
  add_check(app, &c.case_path, &c.check_json_path, &c.check_units);
  add_simulate(app, &c.simulate);
  add_fit(app, &c.fit);
  add_crash(app, &c.case_path, &c.crash);
  add_stiffness(app, &c.stiffness);
  add_batch(app, &c.batch);
  add_report(app, &c.report);

  std::vector<std::string> commands;
  for (const CLI::App* command : app.get_subcommands({})) commands.push_back(command->get_name());
  if (!command_is_known(argc, argv, commands)) return kExitBadInput;
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForVersion& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    app.exit(e);
    return kExitBadInput;
  }

  return dispatch(app, c);
}

}  // namespace
}  // namespace smacfit

int main(int argc, char** argv) {
  smacfit::install_finite_guard();
  smacfit::install_output_signal_handlers();
  try {
    return smacfit::run(argc, argv);
  } catch (const std::exception& e) {
    std::cerr << "smacfit: internal error: " << e.what() << '\n';
    return smacfit::kExitInternalError;
  }
}
