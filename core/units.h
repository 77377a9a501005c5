// Physical quantities written as "<number> <unit>" (e.g. "35 mph", "624 N/cm") and their
// conversion to SI. Plain numbers are SI, except angles (degrees) and angular rates (deg/s),
// as the case format says.
#pragma once

#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "core/problem.h"

namespace smacfit {

// The dimension a case-file field expects.
enum class Dimension {
  Dimensionless,        // friction coefficients, fractions
  Length,               // m
  Mass,                 // kg
  Time,                 // s
  Speed,                // m/s
  Force,                // N
  Angle,                // rad (plain numbers: deg)
  AngularRate,          // rad/s (plain numbers: deg/s)
  YawInertia,           // kg m^2
  CorneringStiffness,   // N/rad
  ForcePerLength,       // N/m  (CRASH3 A)
  ForcePerArea,         // N/m^2 (CRASH3 B, SMAC Kv)
  InverseSpeed,         // s/m (friction decrement with speed)
  InverseLength,        // 1/m (restitution c1)
  InverseArea,          // 1/m^2 (restitution c2)
  Torque,               // N m (steering friction, articulation moments)
  Damping,              // N s/m (linear damper of a constraint)
  RotationalStiffness,  // N m/rad (torsional spring of a constraint)
  RotationalDamping,    // N m s/rad (torsional damper of a constraint)
  Impulse,              // N s (linear capacity of a constraint)
  AngularImpulse,       // N m s (angular capacity of a constraint)
  Frequency,            // Hz (pitch natural frequency of the weight transfer)
  Energy,               // J (CRASH3 crush energy, kinetic-energy loss; no case field has one)
};

// Human-readable name of the dimension with its SI unit, e.g. "length (m)".
std::string dimension_name(Dimension dimension);

// A number as the messages and summaries print it: 6 significant digits ("2.8", "1.2e+06"); a
// negative zero without its sign ("0").
std::string number_text(double value);

// A number with a fixed count of decimals, as every text, Markdown and HTML output prints one
// (fixed_text(8.8049, 2) = "8.80"): a value that rounds to zero is written without a sign
// ("0.00", never "-0.00"), as the sign of a figure too small to show says nothing a reader could
// use. The JSON keeps the number itself.
std::string fixed_text(double value, int decimals);

// The same with its indefinite article, e.g. "a length (m)", "an impulse (N s)".
std::string dimension_with_article(Dimension dimension);

// The SI unit symbol used when printing, e.g. "m/s"; "deg" for angles, "" for dimensionless.
std::string_view display_unit(Dimension dimension);

// Factor that turns a value in `unit` into SI for `dimension`, or nullopt if the unit is not
// known for that dimension.
std::optional<double> unit_factor(Dimension dimension, std::string_view unit);

// The units accepted for a dimension, for error messages.
std::vector<std::string_view> accepted_units(Dimension dimension);

// Converts a plain number (no unit) to SI: identity except Angle (deg -> rad) and AngularRate
// (deg/s -> rad/s).
double plain_to_si(Dimension dimension, double value);

// Converts an SI value to the number a user reads: identity except angles and angular rates,
// which come out in degrees and deg/s.
double si_to_display(Dimension dimension, double value);

// The system of units the text outputs are written in (JSON is always SI): SI (m, m/s, kg, N) or
// US customary (ft, mph, lb, lbf). Angles are in degrees in both.
enum class UnitSystem { Si, Us };

// "si" -> Si, "us" -> Us, anything else nullopt (the case key `units` and `--units`).
std::optional<UnitSystem> unit_system_named(std::string_view name);
std::string_view unit_system_name(UnitSystem system);

// A unit a value is shown in: its symbol and the factor from the SI value to the number shown.
struct ShownUnit {
  std::string_view name;  // "" for a dimensionless number
  double per_si = 1.0;
};

// The unit a dimension is shown in: SI as display_unit (deg for angles); US: ft, mph, lb, lbf,
// lbf/in, lbf/in^2, lbf s, ft-lb; the other dimensions as in SI.
ShownUnit shown_unit(Dimension dimension, UnitSystem system);

// A crush depth's unit: m in SI, in (inches, as crush is measured) in US.
ShownUnit shown_crush_unit(UnitSystem system);

struct QuantityResult {
  std::optional<double> value_si;  // set on success
  // Set on failure, e.g. "unit 'kg' does not fit a speed ...": an Input problem without a field,
  // which the caller names (the case's field, the command line's option).
  std::optional<Problem> problem;
};

// Parses "<number> <unit>" (one or more spaces; the unit may also follow the number directly,
// as in "35mph") for the given dimension.
QuantityResult parse_quantity(std::string_view text, Dimension dimension);

}  // namespace smacfit
