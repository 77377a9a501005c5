#include "core/limits.h"

#include <string>
#include <string_view>

#include "core/scenario.h"

namespace smacfit {

double quantity_limit(Dimension dimension) {
  switch (dimension) {
    case Dimension::Dimensionless:
      return 1.0e6;  // friction coefficients, multipliers, fractions, restitution c0
    case Dimension::Length:
      return 1.0e5;  // m: a scene 100 km across
    case Dimension::Mass:
      return limits::kMaxMass;
    case Dimension::Time:
      return 1.0e4;  // s: table times and changes; max_time has its own, narrower limit
    case Dimension::Speed:
      return 150.0;  // m/s (540 km/h); the engine calls 200 m/s a runaway
    case Dimension::Force:
      return 1.0e9;  // N
    case Dimension::Angle:
      return 3600.0 * kDegToRad;  // ten turns: headings are cumulative
    case Dimension::AngularRate:
      return 3600.0 * kDegToRad;  // 10 turns per second
    case Dimension::YawInertia:
      return limits::kMaxYawInertia;
    case Dimension::CorneringStiffness:
      return 1.0e8;  // N/rad
    case Dimension::ForcePerLength:
      return 1.0e9;  // N/m (CRASH3 A; a linear spring)
    case Dimension::ForcePerArea:
      return 1.0e10;  // N/m^2 (CRASH3 B, Kv)
    case Dimension::InverseSpeed:
      return 10.0;  // s/m
    case Dimension::InverseLength:
      return 1.0e4;  // 1/m
    case Dimension::InverseArea:
      return 1.0e8;  // 1/m^2
    case Dimension::Torque:
      return 1.0e9;  // N m
    case Dimension::Damping:
      return 1.0e9;  // N s/m
    case Dimension::RotationalStiffness:
      return 1.0e12;  // N m/rad
    case Dimension::RotationalDamping:
      return 1.0e12;  // N m s/rad
    case Dimension::Impulse:
      return 1.0e9;  // N s
    case Dimension::AngularImpulse:
      return 1.0e10;  // N m s
    case Dimension::Frequency:
      return 1.0e3;  // Hz
    case Dimension::Energy:
      return 1.0e9;  // J; no case field is an energy
  }
  return 1.0e6;
}

std::string minimum_sigma_requirement(Dimension dimension) {
  std::string text = "must be >= " + number_text(si_to_display(dimension, limits::kMinSigma));
  const std::string_view unit = display_unit(dimension);
  if (!unit.empty()) text += " " + std::string(unit);
  // The degrees' value is no round number: the SI one beside it.
  if (dimension == Dimension::Angle) text += " (1e-06 rad)";
  if (dimension == Dimension::AngularRate) text += " (1e-06 rad/s)";
  return text + ", a millionth of the SI unit: no measurement is finer";
}

}  // namespace smacfit
