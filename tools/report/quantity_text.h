// How the fit's reports write a quantity: each unknown and each residual in the unit a
// reconstructionist reads it in (deg, ms for an EDR's time zero, g for a deceleration, km/h for
// what an EDR records), at a precision its sigma supports (two significant digits of the
// sigma, the value to the same decimal), never "-0.00".
#pragma once

#include <string>

#include "core/units.h"
#include "fit/parameters.h"
#include "fit/residuals.h"

namespace smacfit {

// A unit as the reports print it and the factor from the value as the fit keeps it (SI, angles
// in rad for an unknown; SI, angles in degrees for a residual) to the value printed.
struct ReportUnit {
  std::string name;  // empty: a plain number (a factor, a friction coefficient)
  double scale = 1.0;
};

// A dimension's unit in `system` (core/units.h shown_unit): m, m/s, kg, N ... or ft, mph, lb, lbf.
ReportUnit report_unit(Dimension dimension, UnitSystem system);

// An unknown's unit: its dimension's unit in `system` (deg, deg/s, m or ft, m/s or mph, s), but
// an EDR's time zero in ms and a braking deceleration (kept in g) in g.
ReportUnit unknown_unit(const Unknown& u, UnitSystem system = UnitSystem::Si);

// The unit of one residual component of `block` (fit/residuals.h names them): m, deg, deg/s,
// m/s, N s for the impulse error; an EDR's delta-V and speeds in km/h, the unit of the EDR plot
// and of the recorder's own printout; a prior's row in its unknown's unit (a factor's none).
// In US units: ft (a crush station in in), mph (an EDR's too), lbf s.
ReportUnit residual_unit(const ResidualBlock& block, const std::string& component,
                         const ParameterSet& parameters, UnitSystem system = UnitSystem::Si);

// The decimals that show `sigma` to two significant digits (0 to 6; 3 without a usable sigma).
int decimals_for(double sigma);

// The shortest text of `value` with at most `decimals` decimals: trailing zeros dropped ("40",
// "0.15"), for given numbers such as an unknown's bounds.
std::string trimmed(double value, int decimals = 6);

// "17.74 m/s" or "0.56" (no unit): a value and its unit at the given decimals.
std::string with_unit(double value, const ReportUnit& unit, int decimals);

}  // namespace smacfit
