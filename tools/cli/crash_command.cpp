#include "tools/cli/crash_command.h"

#include <algorithm>
#include <array>
#include <charconv>
#include <cmath>
#include <fstream>
#include <iomanip>
#include <iterator>
#include <optional>
#include <ostream>
#include <sstream>
#include <string_view>
#include <tuple>
#include <utility>

#include "core/limits.h"
#include "core/stiffness.h"
#include "core/units.h"
#include "tools/case/input_text.h"
#include "tools/case/unit_system.h"
#include "tools/cli/cli_support.h"
#include "tools/cli/output_files.h"
#include "tools/report/crash_page.h"
#include "tools/report/crash_report.h"
#include "tools/report/results_json.h"
#include "tools/report/text_format.h"

namespace smacfit {

// ---- smacfit crash ------------------------------------------------------------------------

std::vector<NamedPath> crash_outputs(const CrashCommandOptions& options) {
  return {{"--json", options.json_path}, {"--html", options.html_path}};
}

int run_crash_command(const std::string& case_path, const CrashCommandOptions& options,
                      std::ostream& out, std::ostream& err) {
  const CaseReadResult read = read_case_file(case_path);
  if (!report_case_problems(read, case_path, err)) return kExitBadInput;
  if (!case_files_are_safe(read.case_file, crash_outputs(options), err)) return kExitBadInput;
  // The command line's rule (cli_support.h), for a caller that skipped it.
  if (const std::string problem =
          number_problem("--restitution", options.restitution, kRestitutionRange);
      !problem.empty()) {
    err << "smacfit: " << problem << "; nothing was written\n";
    return kExitBadInput;
  }
  const CaseFile& case_file = read.case_file;
  const Crash3CaseAnalysis analysis = analyze_case_crash3(case_file.scenario, options.restitution);
  if (!analysis.problems.empty()) {
    for (const Diagnostic& d : case_file.diagnostics(analysis.problems)) {
      err << d.to_string() << '\n';
    }
    err << "smacfit: " << analysis.problems.size() << " problem"
        << (analysis.problems.size() == 1 ? "" : "s") << " in " << printable(case_path)
        << " for the CRASH3 analysis; nothing was written\n";
    return kExitBadInput;
  }
  // An impact speed or delta-V past any road vehicle's is no result (exit 4, nothing written).
  const std::vector<std::string> beyond = crash3_figures_beyond_limit(analysis.crash3);
  if (!beyond.empty()) {
    for (const std::string& figure : beyond) {
      err << printable(case_path) << ": numerical failure: " << figure << '\n';
    }
    err << "smacfit: the CRASH3 analysis has no usable result; nothing was written\n";
    return kExitNumericalFailure;
  }
  OutputFiles outputs;
  if (!options.json_path.empty()) {
    outputs.add_json(options.json_path, crash_result_json(case_file, analysis), 2);
  }
  const UnitSystem units = display_unit_system(case_file, unit_system_named(options.units));
  if (!options.html_path.empty()) {
    outputs.add(options.html_path, crash_html(case_file, analysis, units));
  }
  outputs.set_stdout(crash_report(case_file, analysis, units));
  return outputs.commit(out, err);
}

// ---- smacfit stiffness --------------------------------------------------------------------

namespace {

// A command-line quantity: "<number> <unit>" (core/units.h), or a plain number in SI.
std::optional<double> cli_quantity(const std::string& option, const std::string& text,
                                   Dimension dimension, std::ostream& err) {
  double plain = 0;
  const char* begin = text.data();
  const char* end = text.data() + text.size();
  const auto [next, code] = std::from_chars(begin, end, plain);
  std::optional<double> value;
  if (code == std::errc() && next == end && std::isfinite(plain)) {
    value = plain_to_si(dimension, plain);
  } else {
    const QuantityResult parsed = parse_quantity(text, dimension);
    if (!parsed.value_si) {
      err << "smacfit: " << option << ": " << parsed.problem->message << '\n';
      return std::nullopt;
    }
    value = parsed.value_si;
  }
  // The limits of a case file's quantities (core/limits.h) hold here too.
  const double limit = quantity_limit(dimension);
  if (!(std::abs(*value) <= limit)) {
    err << "smacfit: " << option << ": out of range: " << dimension_with_article(dimension)
        << " may be at most " << limit << " " << display_unit(dimension) << " in magnitude, got "
        << text << '\n';
    return std::nullopt;
  }
  return value;
}

// The inputs of a barrier test, SI.
struct BarrierTest {
  double mass, speed, crush, width, b0;
};

// The test's stiffness and what is derived from it for the outputs.
struct StiffnessFigures {
  BarrierTestStiffness result;
  double kv = 0;           // N/m^2, at the test crush
  double check_speed = 0;  // m/s, the barrier-equivalent speed of the test crush
  double d0_ip = 0;        // sqrt(lb)
  double d1_ip = 0;        // sqrt(lb)/in
  double b1_ip = 0;        // mph/in
  const Crash3Stiffness& s() const { return result.stiffness; }
};

StiffnessFigures stiffness_figures(const BarrierTest& in, const BarrierTestStiffness& result) {
  StiffnessFigures f{result};
  const Crash3Stiffness& s = result.stiffness;
  f.kv = energy_equivalent_kv(s, in.crush);
  // Round trip: the barrier-equivalent speed of the test crush must be the test speed (D1).
  f.check_speed = barrier_equivalent_speed(s, in.mass, in.width, in.crush);
  const double inch = unit_factor(Dimension::Length, "in").value_or(1.0);
  const double pound = unit_factor(Dimension::Force, "lbf").value_or(1.0);
  f.d0_ip = result.d0 / std::sqrt(pound);
  f.d1_ip = result.d1 * inch / std::sqrt(pound);
  f.b1_ip = in_unit(result.speed_per_crush * inch, Dimension::Speed, "mph");
  return f;
}

nlohmann::json stiffness_json(const BarrierTest& in, const StiffnessFigures& f) {
  return {
      {"format", "smacfit-result/1"},
      {"command", "stiffness"},
      {"inputs",
       {{"mass", in.mass},
        {"speed", in.speed},
        {"average_crush", in.crush},
        {"width", in.width},
        {"no_damage_speed", in.b0}}},
      {"b0", f.result.no_damage_speed},
      {"b1", f.result.speed_per_crush},
      {"A", f.s().A},
      {"B", f.s().B},
      {"G", f.result.G},
      {"d0", f.result.d0},
      {"d1", f.result.d1},
      {"kv_at_test_crush", f.kv},
      {"inch_pound",
       {{"A_lb_per_in", in_unit(f.s().A, Dimension::ForcePerLength, "lb/in")},
        {"B_lb_per_in2", in_unit(f.s().B, Dimension::ForcePerArea, "lb/in^2")},
        {"G_lb", in_unit(f.result.G, Dimension::Force, "lbf")},
        {"d0_sqrt_lb", f.d0_ip},
        {"d1_sqrt_lb_per_in", f.d1_ip},
        {"b1_mph_per_in", f.b1_ip},
        {"kv_lb_per_in2", in_unit(f.kv, Dimension::ForcePerArea, "lb/in^2")}}},
      {"check", {{"barrier_equivalent_speed_at_test_crush", f.check_speed}}},
      {"run", {{"version", program_version()}}},
  };
}

// Whether an option's quantity is written in an inch-pound unit ("3000 lb", "29 mph", "20in").
bool inch_pound_written(const std::string& text) {
  static const std::array<std::string_view, 10> kUnits = {"lb", "lbs", "lbm",  "lbf",  "in",
                                                          "ft", "mph", "mi/h", "ft/s", "in/s"};
  const std::size_t at = text.find_first_not_of(" +-0123456789.eE");
  if (at == std::string::npos) return false;
  std::string unit = text.substr(at);
  unit.erase(unit.find_last_not_of(' ') + 1);
  return std::find(kUnits.begin(), kUnits.end(), unit) != kUnits.end();
}

// The system the output leads with: --units, else US when most of the five quantities are
// written in inch-pound units (a plain number is SI), as a case's text outputs follow the system
// the case mostly writes.
UnitSystem stiffness_units(const StiffnessCommandOptions& o) {
  if (const std::optional<UnitSystem> chosen = unit_system_named(o.units)) return *chosen;
  const std::array<const std::string*, 5> inputs = {&o.mass, &o.speed, &o.crush, &o.width,
                                                    &o.no_damage_speed};
  const auto us = std::count_if(inputs.begin(), inputs.end(),
                                [](const std::string* text) { return inch_pound_written(*text); });
  return 2 * us > static_cast<long>(inputs.size()) ? UnitSystem::Us : UnitSystem::Si;
}

// One figure in both systems: SI with inch-pound in brackets, or the other way round in US
// units.
class BothUnits {
 public:
  explicit BothUnits(UnitSystem units) : us_(units == UnitSystem::Us) {}
  std::string operator()(const std::string& si, const std::string& inch_pound) const {
    return us_ ? inch_pound + " [" + si + "]" : si + " [" + inch_pound + "]";
  }
  // A value given in SI, shown in `si_unit` and converted to `us_unit` (labelled `us_label`,
  // where the unit is written otherwise than it converts), each to its decimals.
  std::string operator()(double si, Dimension dimension, const std::string& si_unit,
                         int si_decimals, const std::string& us_unit, int us_decimals,
                         const std::string& us_label = "") const {
    return (*this)(fixed(si, si_decimals) + " " + si_unit,
                   fixed(in_unit(si, dimension, us_unit), us_decimals) + " " +
                       (us_label.empty() ? us_unit : us_label));
  }

 private:
  bool us_;
};

void stiffness_inputs_text(const BarrierTest& in, const BothUnits& both, std::ostream& text) {
  text << "Inputs\n";
  text << "  test mass m            " << both(in.mass, Dimension::Mass, "kg", 2, "lb", 1) << "\n";
  text << "  test speed V           " << both(in.speed, Dimension::Speed, "m/s", 4, "mph", 3)
       << "\n";
  text << "  average crush C        " << both(in.crush, Dimension::Length, "m", 4, "in", 3) << "\n";
  text << "  crush width L          " << both(in.width, Dimension::Length, "m", 4, "in", 3) << "\n";
  text << "  no-damage speed b0     " << both(in.b0, Dimension::Speed, "m/s", 4, "mph", 3)
       << " (chosen by the user)\n\n";
}

void stiffness_figures_text(const StiffnessFigures& f, const BothUnits& both, std::ostream& text) {
  text << "Campbell line\n";
  text << "  b1 = (V - b0) / C      "
       << both(fixed(f.result.speed_per_crush, 4) + " 1/s", fixed(f.b1_ip, 5) + " mph/in")
       << "\n\n";
  text << "Stiffness\n";
  text << "  A = m b0 b1 / L        "
       << both(f.s().A, Dimension::ForcePerLength, "N/m", 1, "lb/in", 3) << "\n";
  text << "  B = m b1^2 / L         "
       << both(f.s().B, Dimension::ForcePerArea, "N/m^2", 1, "lb/in^2", 4) << "\n";
  text << "  G = m b0^2 / (2L)      " << both(f.result.G, Dimension::Force, "N", 2, "lbf", 3, "lb")
       << "\n";
  text << "  d0 = A / sqrt(B)       "
       << both(fixed(f.result.d0, 4) + " N^0.5", fixed(f.d0_ip, 4) + " lb^0.5") << "\n";
  text << "  d1 = sqrt(B)           "
       << both(fixed(f.result.d1, 4) + " N^0.5/m", fixed(f.d1_ip, 5) + " lb^0.5/in") << "\n";
  text << "  Kv at C (equal energy) "
       << both(f.kv, Dimension::ForcePerArea, "N/m^2", 1, "lb/in^2", 3)
       << ", Kv = (A + B C)^2 / (B C^2)\n\n";
}

// The text report: SI first with inch-pound in brackets, or inch-pound first in US units.
std::string stiffness_text(const BarrierTest& in, const StiffnessFigures& f, UnitSystem units) {
  const BothUnits both(units);
  std::ostringstream text;
  text << "smacfit stiffness: CRASH3 A, B, G from one full-width barrier test (Campbell: "
          "V = b0 + b1 C; design note D1)\n\n";
  stiffness_inputs_text(in, both, text);
  stiffness_figures_text(f, both, text);
  text << "Check: barrier-equivalent speed of the test crush (A + B C) sqrt(L / (m B)) = "
       << both(f.check_speed, Dimension::Speed, "m/s", 4, "mph", 3) << "\n";
  text << "Inch-pound values use the standard pound-force (g = 9.80665 m/s^2 = 386.09 in/s^2); "
          "with SMAC's g = 386.4 in/s^2 (m = W/386.4) A, B and G come out 0.08 % lower.\n";
  return text.str();
}

// A problem of barrier_test_input_problems or barrier_test_result_problems as the command line
// names it: an input at its option ("--mass: must be between 1 kg and ..."), a figure of the
// test's with the options it comes from.
std::string barrier_test_problem_text(const Problem& problem) {
  if (problem.field == "mass") return "--mass: " + problem.message;
  if (problem.field == "width") return "--width: " + problem.message;
  if (problem.field == "average_crush") return "--crush: " + problem.message;
  const std::string figure = problem.field == "kv" ? "Kv at the test crush" : problem.field;
  return "the test's " + figure + ": " + problem.message +
         " (from --mass, --speed, --no-damage-speed, --crush and --width: a stiffness no case "
         "may hold, cases/case-format.md, \"Limits\")";
}

// Writes each problem of the test to `err` and a closing line; false when there are any.
bool barrier_test_acceptable(const std::vector<Problem>& problems, std::ostream& err) {
  for (const Problem& problem : problems) {
    err << "smacfit: " << barrier_test_problem_text(problem) << '\n';
  }
  if (!problems.empty()) err << "smacfit: nothing was written\n";
  return problems.empty();
}

}  // namespace

int run_stiffness_command(const StiffnessCommandOptions& options, std::ostream& out,
                          std::ostream& err) {
  const auto mass = cli_quantity("--mass", options.mass, Dimension::Mass, err);
  const auto speed = cli_quantity("--speed", options.speed, Dimension::Speed, err);
  const auto crush = cli_quantity("--crush", options.crush, Dimension::Length, err);
  const auto width = cli_quantity("--width", options.width, Dimension::Length, err);
  const auto b0 = cli_quantity("--no-damage-speed", options.no_damage_speed, Dimension::Speed, err);
  if (!mass || !speed || !crush || !width || !b0) {
    err << "smacfit: nothing was written\n";
    return kExitBadInput;
  }
  // The inputs by a case's rules first (a test mass of 1e-320 kg is no vehicle's), then the
  // test's own consistency, then what it gives by a case's rules.
  if (!barrier_test_acceptable(barrier_test_input_problems(*mass, *crush, *width), err)) {
    return kExitBadInput;
  }
  const BarrierTestStiffness result =
      stiffness_from_barrier_test(*mass, *speed, *crush, *width, *b0);
  if (!result.ok()) {
    err << "smacfit: " << result.problem->message << "; got mass " << fixed(*mass, 2)
        << " kg, speed " << fixed(*speed, 3) << " m/s, crush " << fixed(*crush, 4) << " m, width "
        << fixed(*width, 4) << " m, no-damage speed " << fixed(*b0, 3)
        << " m/s\nsmacfit: nothing was written\n";
    return kExitBadInput;
  }
  const BarrierTest test{*mass, *speed, *crush, *width, *b0};
  const StiffnessFigures figures = stiffness_figures(test, result);
  if (!barrier_test_acceptable(barrier_test_result_problems(result, figures.kv), err)) {
    return kExitBadInput;
  }
  OutputFiles outputs;
  if (!options.json_path.empty())
    outputs.add_json(options.json_path, stiffness_json(test, figures), 2);
  outputs.set_stdout(stiffness_text(test, figures, stiffness_units(options)));
  return outputs.commit(out, err);
}

}  // namespace smacfit
