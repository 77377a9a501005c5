#include "core/units.h"

#include <array>
#include <charconv>
#include <cmath>
#include <cstdlib>
#include <iomanip>
#include <sstream>
#include <system_error>
#include <utility>

namespace smacfit {

namespace {

// Exact definitions of the customary units (International Yard and Pound Agreement, 1959; NIST
// SP 811 appendix B) and of the standard acceleration of gravity (3rd CGPM, 1901).
constexpr double kPi = 3.14159265358979323846;
constexpr double kInch = 0.0254;                               // m, exact
constexpr double kFoot = 0.3048;                               // m, exact (12 in)
constexpr double kMile = 1609.344;                             // m, exact (5280 ft)
constexpr double kHour = 3600.0;                               // s
constexpr double kPoundMass = 0.45359237;                      // kg, exact
constexpr double kStandardGravity = 9.80665;                   // m/s^2, exact
constexpr double kPoundForce = kPoundMass * kStandardGravity;  // N, = 4.4482216152605 exact
constexpr double kDegree = kPi / 180.0;                        // rad

struct UnitEntry {
  Dimension dimension;
  std::string_view symbol;  // normalized spelling: single spaces, '*' written as ' '
  double factor;            // SI value of one unit
};

// Every accepted spelling. The first entry of a dimension is its SI unit. Spellings with '*'
// are normalized to spaces before the lookup (see normalize_unit), so "kg*m^2" finds "kg m^2".
constexpr std::array kUnits = {
    UnitEntry{Dimension::Length, "m", 1.0},
    UnitEntry{Dimension::Length, "cm", 0.01},
    UnitEntry{Dimension::Length, "mm", 0.001},
    UnitEntry{Dimension::Length, "km", 1000.0},
    UnitEntry{Dimension::Length, "in", kInch},
    UnitEntry{Dimension::Length, "ft", kFoot},

    UnitEntry{Dimension::Mass, "kg", 1.0},
    UnitEntry{Dimension::Mass, "g", 0.001},
    UnitEntry{Dimension::Mass, "lb", kPoundMass},
    UnitEntry{Dimension::Mass, "lbm", kPoundMass},
    UnitEntry{Dimension::Mass, "lbs", kPoundMass},  // the plural as US reports write it

    UnitEntry{Dimension::Time, "s", 1.0},
    UnitEntry{Dimension::Time, "ms", 0.001},

    UnitEntry{Dimension::Speed, "m/s", 1.0},
    UnitEntry{Dimension::Speed, "km/h", 1000.0 / kHour},
    UnitEntry{Dimension::Speed, "kph", 1000.0 / kHour},
    UnitEntry{Dimension::Speed, "mph", kMile / kHour},
    UnitEntry{Dimension::Speed, "mi/h", kMile / kHour},
    UnitEntry{Dimension::Speed, "ft/s", kFoot},
    UnitEntry{Dimension::Speed, "in/s", kInch},

    UnitEntry{Dimension::Force, "N", 1.0},
    UnitEntry{Dimension::Force, "kN", 1000.0},
    UnitEntry{Dimension::Force, "lbf", kPoundForce},
    UnitEntry{Dimension::Force, "lb", kPoundForce},
    UnitEntry{Dimension::Force, "lbs", kPoundForce},

    UnitEntry{Dimension::Angle, "rad", 1.0},
    UnitEntry{Dimension::Angle, "deg", kDegree},

    UnitEntry{Dimension::AngularRate, "rad/s", 1.0},
    UnitEntry{Dimension::AngularRate, "deg/s", kDegree},

    UnitEntry{Dimension::YawInertia, "kg m^2", 1.0},
    UnitEntry{Dimension::YawInertia, "kg m2", 1.0},
    // lbf s^2 ft (slug ft^2) and lbf s^2 in: force x time^2 x length = mass x length^2.
    UnitEntry{Dimension::YawInertia, "lb ft s^2", kPoundForce* kFoot},
    UnitEntry{Dimension::YawInertia, "lbf ft s^2", kPoundForce* kFoot},
    UnitEntry{Dimension::YawInertia, "lb s^2 ft", kPoundForce* kFoot},
    UnitEntry{Dimension::YawInertia, "lb in s^2", kPoundForce* kInch},
    UnitEntry{Dimension::YawInertia, "lbf in s^2", kPoundForce* kInch},
    UnitEntry{Dimension::YawInertia, "lb s^2 in", kPoundForce* kInch},

    UnitEntry{Dimension::CorneringStiffness, "N/rad", 1.0},
    UnitEntry{Dimension::CorneringStiffness, "N/deg", 1.0 / kDegree},
    UnitEntry{Dimension::CorneringStiffness, "lb/rad", kPoundForce},
    UnitEntry{Dimension::CorneringStiffness, "lbf/rad", kPoundForce},
    UnitEntry{Dimension::CorneringStiffness, "lb/deg", kPoundForce / kDegree},
    UnitEntry{Dimension::CorneringStiffness, "lbf/deg", kPoundForce / kDegree},

    UnitEntry{Dimension::ForcePerLength, "N/m", 1.0},
    UnitEntry{Dimension::ForcePerLength, "N/cm", 100.0},
    UnitEntry{Dimension::ForcePerLength, "N/mm", 1000.0},
    UnitEntry{Dimension::ForcePerLength, "kN/m", 1000.0},
    UnitEntry{Dimension::ForcePerLength, "lb/in", kPoundForce / kInch},
    UnitEntry{Dimension::ForcePerLength, "lbf/in", kPoundForce / kInch},

    UnitEntry{Dimension::ForcePerArea, "N/m^2", 1.0},
    UnitEntry{Dimension::ForcePerArea, "N/cm^2", 1.0e4},
    UnitEntry{Dimension::ForcePerArea, "N/mm^2", 1.0e6},
    UnitEntry{Dimension::ForcePerArea, "kN/m^2", 1000.0},
    UnitEntry{Dimension::ForcePerArea, "lb/in^2", kPoundForce / (kInch * kInch)},
    UnitEntry{Dimension::ForcePerArea, "lbf/in^2", kPoundForce / (kInch * kInch)},
    UnitEntry{Dimension::ForcePerArea, "psi", kPoundForce / (kInch * kInch)},

    UnitEntry{Dimension::InverseSpeed, "s/m", 1.0},
    UnitEntry{Dimension::InverseSpeed, "s/in", 1.0 / kInch},
    UnitEntry{Dimension::InverseSpeed, "s/ft", 1.0 / kFoot},

    UnitEntry{Dimension::InverseLength, "1/m", 1.0},
    UnitEntry{Dimension::InverseLength, "1/cm", 100.0},
    UnitEntry{Dimension::InverseLength, "1/in", 1.0 / kInch},

    UnitEntry{Dimension::InverseArea, "1/m^2", 1.0},
    UnitEntry{Dimension::InverseArea, "1/cm^2", 1.0e4},
    UnitEntry{Dimension::InverseArea, "1/in^2", 1.0 / (kInch * kInch)},

    UnitEntry{Dimension::Torque, "N m", 1.0},
    UnitEntry{Dimension::Torque, "Nm", 1.0},
    UnitEntry{Dimension::Torque, "kN m", 1000.0},
    UnitEntry{Dimension::Torque, "lb in", kPoundForce* kInch},
    UnitEntry{Dimension::Torque, "lbf in", kPoundForce* kInch},
    UnitEntry{Dimension::Torque, "lb ft", kPoundForce* kFoot},
    UnitEntry{Dimension::Torque, "lbf ft", kPoundForce* kFoot},

    UnitEntry{Dimension::Damping, "N s/m", 1.0},
    UnitEntry{Dimension::Damping, "kN s/m", 1000.0},
    UnitEntry{Dimension::Damping, "lb s/in", kPoundForce / kInch},
    UnitEntry{Dimension::Damping, "lbf s/in", kPoundForce / kInch},
    UnitEntry{Dimension::Damping, "lb s/ft", kPoundForce / kFoot},
    UnitEntry{Dimension::Damping, "lbf s/ft", kPoundForce / kFoot},

    UnitEntry{Dimension::RotationalStiffness, "N m/rad", 1.0},
    UnitEntry{Dimension::RotationalStiffness, "N m/deg", 1.0 / kDegree},
    UnitEntry{Dimension::RotationalStiffness, "kN m/rad", 1000.0},
    UnitEntry{Dimension::RotationalStiffness, "lb in/rad", kPoundForce* kInch},
    UnitEntry{Dimension::RotationalStiffness, "lbf in/rad", kPoundForce* kInch},
    UnitEntry{Dimension::RotationalStiffness, "lb ft/rad", kPoundForce* kFoot},
    UnitEntry{Dimension::RotationalStiffness, "lbf ft/rad", kPoundForce* kFoot},
    UnitEntry{Dimension::RotationalStiffness, "lb in/deg", kPoundForce* kInch / kDegree},

    UnitEntry{Dimension::RotationalDamping, "N m s/rad", 1.0},
    UnitEntry{Dimension::RotationalDamping, "lb in s/rad", kPoundForce* kInch},
    UnitEntry{Dimension::RotationalDamping, "lb ft s/rad", kPoundForce* kFoot},

    UnitEntry{Dimension::Impulse, "N s", 1.0},
    UnitEntry{Dimension::Impulse, "kN s", 1000.0},
    UnitEntry{Dimension::Impulse, "lb s", kPoundForce},
    UnitEntry{Dimension::Impulse, "lbf s", kPoundForce},

    UnitEntry{Dimension::AngularImpulse, "N m s", 1.0},
    UnitEntry{Dimension::AngularImpulse, "kN m s", 1000.0},
    UnitEntry{Dimension::AngularImpulse, "lb in s", kPoundForce* kInch},
    UnitEntry{Dimension::AngularImpulse, "lbf in s", kPoundForce* kInch},
    UnitEntry{Dimension::AngularImpulse, "lb ft s", kPoundForce* kFoot},
    UnitEntry{Dimension::AngularImpulse, "lbf ft s", kPoundForce* kFoot},

    UnitEntry{Dimension::Frequency, "Hz", 1.0},

    UnitEntry{Dimension::Energy, "J", 1.0},
    UnitEntry{Dimension::Energy, "kJ", 1000.0},
    UnitEntry{Dimension::Energy, "ft-lb", kFoot* kPoundForce},  // as US crash reports write it
    UnitEntry{Dimension::Energy, "ft lbf", kFoot* kPoundForce},
};

bool is_space(char c) { return c == ' ' || c == '\t' || c == '\n' || c == '\r'; }

std::string_view trim(std::string_view text) {
  while (!text.empty() && is_space(text.front())) text.remove_prefix(1);
  while (!text.empty() && is_space(text.back())) text.remove_suffix(1);
  return text;
}

// One space between words; '*' (and the middle dot U+00B7) count as a space.
std::string normalize_unit(std::string_view unit) {
  std::string normalized;
  bool pending_space = false;
  for (std::size_t i = 0; i < unit.size(); ++i) {
    const char c = unit[i];
    const bool middle_dot = c == '\xC2' && i + 1 < unit.size() && unit[i + 1] == '\xB7';
    if (is_space(c) || c == '*' || middle_dot) {
      if (middle_dot) ++i;
      pending_space = !normalized.empty();
      continue;
    }
    if (pending_space) normalized.push_back(' ');
    pending_space = false;
    normalized.push_back(c);
  }
  return normalized;
}

// The dimension a unit spelling belongs to, if it is known for any dimension.
std::optional<Dimension> any_dimension_of(std::string_view unit) {
  for (const UnitEntry& entry : kUnits) {
    if (entry.symbol == unit) return entry.dimension;
  }
  return std::nullopt;
}

std::string joined_units(Dimension dimension) {
  std::string list;
  for (std::string_view unit : accepted_units(dimension)) {
    if (!list.empty()) list += ", ";
    list += unit;
  }
  return list;
}

// Parses a number at the start of `text`; returns the number of characters used (0: none).
std::size_t parse_leading_number(std::string_view text, double* value) {
  std::size_t sign_length = 0;
  if (!text.empty() && text.front() == '+') sign_length = 1;
  const char* begin = text.data() + sign_length;
  const char* end = text.data() + text.size();
  if (begin != end && (*begin == '+' || *begin == '-') && sign_length == 1) return 0;
  const auto [ptr, ec] = std::from_chars(begin, end, *value, std::chars_format::general);
  if (ec == std::errc::result_out_of_range) {
    // A number beyond the range of a double ("1e400"): infinite, so that it is reported as
    // not finite; one below it ("1e-400") is what strtod makes of it (0 or subnormal).
    *value = std::strtod(std::string(begin, ptr).c_str(), nullptr);
  } else if (ec != std::errc()) {
    return 0;
  }
  return static_cast<std::size_t>(ptr - text.data());
}

// `text`, a number as a stream wrote it, without the sign of a value that shows as zero ("-0",
// "-0.00", "-0e+00").
std::string unsigned_zero(std::string text) {
  const std::size_t exponent = text.find_first_of("eE");
  const std::string_view mantissa = std::string_view(text).substr(0, exponent);
  if (!mantissa.empty() && mantissa.front() == '-' &&
      mantissa.find_first_not_of("-0.") == std::string_view::npos) {
    text.erase(0, 1);
  }
  return text;
}

}  // namespace

std::string number_text(double value) {
  std::ostringstream text;
  text << std::setprecision(6) << value;
  return unsigned_zero(text.str());
}

std::string fixed_text(double value, int decimals) {
  std::ostringstream text;
  text << std::fixed << std::setprecision(decimals) << value;
  return unsigned_zero(text.str());
}

std::string dimension_name(Dimension dimension) {
  switch (dimension) {
    case Dimension::Dimensionless:
      return "dimensionless number";
    case Dimension::Length:
      return "length (m)";
    case Dimension::Mass:
      return "mass (kg)";
    case Dimension::Time:
      return "time (s)";
    case Dimension::Speed:
      return "speed (m/s)";
    case Dimension::Force:
      return "force (N)";
    case Dimension::Angle:
      return "angle (rad; plain numbers are deg)";
    case Dimension::AngularRate:
      return "angular rate (rad/s; plain numbers are deg/s)";
    case Dimension::YawInertia:
      return "yaw inertia (kg m^2)";
    case Dimension::CorneringStiffness:
      return "cornering stiffness (N/rad)";
    case Dimension::ForcePerLength:
      return "force per length (N/m)";
    case Dimension::ForcePerArea:
      return "force per area (N/m^2)";
    case Dimension::InverseSpeed:
      return "inverse speed (s/m)";
    case Dimension::InverseLength:
      return "inverse length (1/m)";
    case Dimension::InverseArea:
      return "inverse area (1/m^2)";
    case Dimension::Torque:
      return "torque (N m)";
    case Dimension::Damping:
      return "damping (N s/m)";
    case Dimension::RotationalStiffness:
      return "rotational stiffness (N m/rad)";
    case Dimension::RotationalDamping:
      return "rotational damping (N m s/rad)";
    case Dimension::Impulse:
      return "impulse (N s)";
    case Dimension::AngularImpulse:
      return "angular impulse (N m s)";
    case Dimension::Frequency:
      return "frequency (Hz)";
    case Dimension::Energy:
      return "energy (J)";
  }
  return "unknown dimension";
}

std::string dimension_with_article(Dimension dimension) {
  const std::string name = dimension_name(dimension);
  const bool vowel =
      !name.empty() && std::string_view("aeiou").find(name[0]) != std::string_view::npos;
  return (vowel ? "an " : "a ") + name;
}

std::string_view display_unit(Dimension dimension) {
  switch (dimension) {
    case Dimension::Dimensionless:
      return "";
    case Dimension::Angle:
      return "deg";
    case Dimension::AngularRate:
      return "deg/s";
    default:
      break;
  }
  for (const UnitEntry& entry : kUnits) {
    if (entry.dimension == dimension) return entry.symbol;
  }
  return "";
}

std::optional<double> unit_factor(Dimension dimension, std::string_view unit) {
  const std::string normalized = normalize_unit(unit);
  for (const UnitEntry& entry : kUnits) {
    if (entry.dimension == dimension && entry.symbol == normalized) return entry.factor;
  }
  return std::nullopt;
}

std::vector<std::string_view> accepted_units(Dimension dimension) {
  std::vector<std::string_view> units;
  for (const UnitEntry& entry : kUnits) {
    if (entry.dimension == dimension) units.push_back(entry.symbol);
  }
  if (dimension == Dimension::YawInertia) units.insert(units.begin() + 1, "kg*m^2");
  if (dimension == Dimension::Torque) units.insert(units.begin() + 1, "N*m");
  return units;
}

double plain_to_si(Dimension dimension, double value) {
  if (dimension == Dimension::Angle || dimension == Dimension::AngularRate) {
    return value * kDegree;
  }
  return value;
}

double si_to_display(Dimension dimension, double value) {
  if (dimension == Dimension::Angle || dimension == Dimension::AngularRate) {
    return value / kDegree;
  }
  return value;
}

std::optional<UnitSystem> unit_system_named(std::string_view name) {
  if (name == "si") return UnitSystem::Si;
  if (name == "us") return UnitSystem::Us;
  return std::nullopt;
}

std::string_view unit_system_name(UnitSystem system) {
  return system == UnitSystem::Us ? "us" : "si";
}

ShownUnit shown_unit(Dimension dimension, UnitSystem system) {
  if (system == UnitSystem::Us) {
    // The units a US reconstruction report uses (SAE J224, EDCRASH): ft, mph, lb, lbf, lbf/in,
    // lbf/in^2; the factor is 1 / (SI value of one unit).
    switch (dimension) {
      case Dimension::Length:
        return {"ft", 1.0 / kFoot};
      case Dimension::Speed:
        return {"mph", kHour / kMile};
      case Dimension::Mass:
        return {"lb", 1.0 / kPoundMass};
      case Dimension::Force:
        return {"lbf", 1.0 / kPoundForce};
      case Dimension::ForcePerLength:
        return {"lbf/in", kInch / kPoundForce};
      case Dimension::ForcePerArea:
        return {"lbf/in^2", kInch * kInch / kPoundForce};
      case Dimension::Impulse:
        return {"lbf s", 1.0 / kPoundForce};
      case Dimension::Energy:
        return {"ft-lb", 1.0 / (kFoot * kPoundForce)};
      default:
        break;
    }
  }
  return {display_unit(dimension), si_to_display(dimension, 1.0)};
}

ShownUnit shown_crush_unit(UnitSystem system) {
  return system == UnitSystem::Us ? ShownUnit{"in", 1.0 / kInch} : ShownUnit{"m", 1.0};
}

QuantityResult parse_quantity(std::string_view text, Dimension dimension) {
  QuantityResult result;
  const auto fail = [&result](std::string message) {
    result.problem = Problem{"", std::move(message)};
    return result;
  };
  const std::string_view trimmed = trim(text);
  const std::string quoted = "'" + std::string(text) + "'";
  double number = 0;
  const std::size_t number_length = parse_leading_number(trimmed, &number);
  if (number_length == 0) {
    return fail(dimension == Dimension::Dimensionless
                    ? quoted + " is not a number"
                    : quoted + " does not start with a number; expected \"<number> <unit>\"");
  }
  if (!std::isfinite(number)) return fail(quoted + " is not a finite number");
  const std::string unit = normalize_unit(trimmed.substr(number_length));
  if (dimension == Dimension::Dimensionless) {
    if (!unit.empty()) {
      return fail(quoted + " has a unit, but this is a dimensionless number; write it plain");
    }
    result.value_si = number;
    return result;
  }
  if (unit.empty()) {
    return fail(quoted + " has no unit; expected " + dimension_with_article(dimension) +
                " in one of: " + joined_units(dimension));
  }
  if (const std::optional<double> factor = unit_factor(dimension, unit)) {
    const double value = number * *factor;
    // A huge number in a large unit can leave the range of a double ("1e308 lb/in^2").
    if (!std::isfinite(value)) {
      return fail(quoted + " is too large: in SI it is not a finite number");
    }
    result.value_si = value;
    return result;
  }
  std::string message = "unit '" + unit + "' does not fit " + dimension_with_article(dimension);
  if (const std::optional<Dimension> other = any_dimension_of(unit)) {
    message += " (it is a unit of " + dimension_name(*other) + ")";
  }
  return fail(message + "; accepted units: " + joined_units(dimension));
}

}  // namespace smacfit
