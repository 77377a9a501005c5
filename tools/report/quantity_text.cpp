#include "tools/report/quantity_text.h"

#include <algorithm>
#include <cmath>

#include "core/units.h"
#include "tools/report/text_format.h"

namespace smacfit {

namespace {

constexpr double kKmhPerMs = 3.6;

bool starts_with(const std::string& text, const std::string& prefix) {
  return text.rfind(prefix, 0) == 0;
}

// The residual rows of a prior: "prior NAME", in the unknown's unit (the blocks keep angles in
// degrees, so an angle's scale is 1 here).
ReportUnit prior_unit(const std::string& name, const std::string& component,
                      const ParameterSet& parameters, UnitSystem system) {
  if (component != "value") return {};
  for (const Unknown& u : parameters.unknowns) {
    if (u.name != name) continue;
    ReportUnit unit = unknown_unit(u, system);
    if (u.dimension == Dimension::Angle || u.dimension == Dimension::AngularRate) unit.scale = 1.0;
    return unit;
  }
  return {};
}

}  // namespace

ReportUnit report_unit(Dimension dimension, UnitSystem system) {
  const ShownUnit shown = shown_unit(dimension, system);
  return {std::string(shown.name), shown.per_si};
}

ReportUnit unknown_unit(const Unknown& u, UnitSystem system) {
  if (u.kind == UnknownKind::EdrTimeZero) return {"ms", 1000.0};
  if (u.kind == UnknownKind::BrakingDeceleration) return {"g", 1.0};
  return report_unit(u.dimension, system);
}

ReportUnit residual_unit(const ResidualBlock& block, const std::string& component,
                         const ParameterSet& parameters, UnitSystem system) {
  const std::string& evidence = block.evidence;
  if (starts_with(evidence, "prior ")) {
    return prior_unit(evidence.substr(6), component, parameters, system);
  }
  const bool us = system == UnitSystem::Us;
  if (starts_with(evidence, "edr ")) {
    return us ? report_unit(Dimension::Speed, system) : ReportUnit{"km/h", kKmhPerMs};
  }
  if (component == "heading" || component == "direction") return {"deg", 1.0};
  if (component == "yaw rate") return {"deg/s", 1.0};
  if (starts_with(component, "impulse error")) return report_unit(Dimension::Impulse, system);
  if (component == "speed" || component == "delta_v" || component == "still moving (speed)") {
    return report_unit(Dimension::Speed, system);
  }
  // Crush stations and the profile's common offset: inches in US units, as crush is measured.
  if (us && starts_with(evidence, "crush ")) {
    const ShownUnit crush = shown_crush_unit(system);
    return {std::string(crush.name), crush.per_si};
  }
  // Positions, distances, mark points, the outline gap.
  return report_unit(Dimension::Length, system);
}

int decimals_for(double sigma) {
  if (!std::isfinite(sigma) || !(std::abs(sigma) > 0)) return 3;
  const int decimals = 1 - static_cast<int>(std::floor(std::log10(std::abs(sigma))));
  return std::clamp(decimals, 0, 6);
}

std::string trimmed(double value, int decimals) {
  std::string text = fixed(value, decimals);
  if (text.find('.') == std::string::npos) return text;
  text.erase(text.find_last_not_of('0') + 1);
  if (text.back() == '.') text.pop_back();
  return text == "-0" ? "0" : text;
}

std::string with_unit(double value, const ReportUnit& unit, int decimals) {
  return fixed(value, decimals) + (unit.name.empty() ? "" : " " + unit.name);
}

}  // namespace smacfit
