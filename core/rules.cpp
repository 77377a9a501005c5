// The rules of the model's inputs, once: the `validate()` of each struct of core/scenario.h.
//
// Each returns the problems of its own fields, named by their path relative to the struct as
// the case format spells it ("wheelbase", "dt.collision", "articulation.stops[1]"); a struct
// that holds another prefixes its part's paths ("geometry.wheelbase"), up to the Scenario
// ("vehicles[1].geometry.wheelbase"). simulate() refuses a scenario with any problem; the case
// reader locates each problem in the file by its path (tools/case/case_rules.cpp).
//
// The conditions are written as !(value > 0) and the like, so that a NaN fails them.
//
// This file holds the rules of the road (FrictionZone, Surface), the constraints, the simulation
// settings, the start states and the Scenario; a vehicle's are in core/rules_vehicle.cpp, the
// evidence's in core/rules_evidence.cpp, the checks they are written with in core/rule_checks.h.
#include <algorithm>
#include <cmath>
#include <sstream>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "core/limits.h"
#include "core/planar.h"
#include "core/rule_checks.h"
#include "core/scenario.h"
#include "core/units.h"

namespace smacfit {

using rule_checks::indexed;
using rule_checks::Rules;
using rule_checks::value_text;

std::vector<Problem> FrictionZone::validate() const {
  Rules rules;
  rules.finite_non_negative("friction", friction, Dimension::Dimensionless);
  // A half plane's line needs a direction (a point that is no number is its own problem).
  if (kind == Kind::HalfPlane && line_from == line_to) {
    rules.add("half_plane.through", "the two points must differ, got (" +
                                        number_text(line_from.x()) + ", " +
                                        number_text(line_from.y()) + ") twice");
  }
  return rules.take();
}

std::vector<Problem> Surface::validate() const {
  Rules rules;
  rules.finite_non_negative("friction", friction, Dimension::Dimensionless);
  rules.finite_non_negative("friction_decrement", speed_decrement, Dimension::InverseSpeed);
  for (std::size_t k = 0; k < zones.size(); ++k) rules.part_at("zones", k, zones[k].validate());
  return rules.take();
}

std::vector<Problem> ImpulsiveConstraint::validate(RuleSet set) const {
  Rules rules(set);
  if (!(duration > 0 && std::isfinite(duration))) {
    rules.finite_and(duration > 0, "duration", "must be > " + value_text(0, Dimension::Time),
                     duration, Dimension::Time);
  }
  if (start && !(*start >= 0 && std::isfinite(*start))) {
    rules.finite_and(*start >= 0, "start", "must be >= " + value_text(0, Dimension::Time), *start,
                     Dimension::Time);
  }
  // A part with a capacity but neither spring nor damper would hold rigidly.
  if (max_impulse > 0 && !(stiffness > 0 || damping > 0)) {
    rules.add("linear", "needs stiffness or damping (or both) > 0");
  }
  if (max_angular_impulse > 0 && !(angular_stiffness > 0 || angular_damping > 0)) {
    rules.add("angular", "needs stiffness or damping (or both) > 0");
  }
  // A capacity, finite; a case's > 0 for a part with a spring or a damper, which would release
  // at once (a run takes it for no part). A capacity that is no number, or a case's part without
  // one, is its own problem, not the want of a part.
  const bool sprung = stiffness > 0 || damping > 0;
  const bool angular_sprung = angular_stiffness > 0 || angular_damping > 0;
  const auto capacity = [&rules](std::string_view field, double value, bool held,
                                 Dimension dimension) {
    if (held && rules.of_a_case() && !(value > 0)) {
      rules.positive(field, value, dimension);
    } else {
      rules.finite(field, value, dimension);
    }
  };
  capacity("linear.max_impulse", max_impulse, sprung, Dimension::Impulse);
  capacity("angular.max_impulse", max_angular_impulse, angular_sprung, Dimension::AngularImpulse);
  const bool case_part = rules.of_a_case() && (sprung || angular_sprung);
  if (!(max_impulse > 0) && !(max_angular_impulse > 0) && !std::isnan(max_impulse) &&
      !std::isnan(max_angular_impulse) && !case_part) {
    rules.add("", "needs a linear or an angular part (with a max_impulse > 0)");
  }
  rules.non_negative("linear.stiffness", stiffness, Dimension::ForcePerLength);
  rules.non_negative("linear.damping", damping, Dimension::Damping);
  rules.non_negative("angular.stiffness", angular_stiffness, Dimension::RotationalStiffness);
  rules.non_negative("angular.damping", angular_damping, Dimension::RotationalDamping);
  return rules.take();
}

std::vector<Problem> SimulationSettings::validate() const {
  Rules rules;
  rules.finite_positive("max_time", max_time, Dimension::Time);
  rules.finite_positive("dt.trajectory", dt_trajectory, Dimension::Time);
  rules.finite_positive("dt.collision", dt_collision, Dimension::Time);
  rules.finite_positive("dt.separation", dt_separation, Dimension::Time);
  // The limits that bound a run's time and memory (core/limits.h). A field already reported
  // as not positive is not reported again.
  const auto within = [&rules](double value, double low, double high, std::string_view field) {
    if (value > 0 && std::isfinite(value) && !(value >= low && value <= high)) {
      std::ostringstream message;
      message << "must be >= " << low << " s and <= " << high << " s, got " << value << " s";
      rules.add(std::string(field), message.str());
    }
  };
  within(max_time, 0, limits::kMaxRunTime, "max_time");
  within(dt_trajectory, limits::kMinTimeStep, limits::kMaxTimeStep, "dt.trajectory");
  within(dt_collision, limits::kMinTimeStep, limits::kMaxTimeStep, "dt.collision");
  within(dt_separation, limits::kMinTimeStep, limits::kMaxTimeStep, "dt.separation");
  const double smallest_step = std::min({dt_trajectory, dt_collision, dt_separation});
  if (max_time > 0 && smallest_step > 0 && std::isfinite(max_time) &&
      max_time <= limits::kMaxRunTime && smallest_step >= limits::kMinTimeStep &&
      max_time / smallest_step > limits::kMaxSteps) {
    std::ostringstream message;
    message << "a run of " << max_time << " s at the smallest time step (" << smallest_step
            << " s) may take " << max_time / smallest_step << " steps, more than the limit of "
            << limits::kMaxSteps << "; shorten max_time or lengthen the steps";
    rules.add("max_time", message.str());
  }
  rules.finite_positive("rest.speed", rest_speed, Dimension::Speed);
  rules.finite_positive("rest.yaw_rate", rest_yaw_rate, Dimension::AngularRate);
  rules.non_negative("separation_window", separation_window, Dimension::Time);
  rules.non_negative("inter_vehicle_friction", inter_vehicle_friction, Dimension::Dimensionless);
  // The friction's null band divides the sliding speed.
  rules.finite_positive("inter_vehicle_friction_speed", inter_vehicle_friction_speed,
                        Dimension::Speed);
  // The periphery's radial vectors go once round the body at this spacing.
  const double vectors = 2.0 * kPi / vector_spacing;
  rules.require(vector_spacing >= 0.1 * kDegToRad && vector_spacing <= 5.0 * kDegToRad &&
                    std::abs(vectors - std::round(vectors)) < 1e-6,
                "vector_spacing",
                "must be between 0.1 and 5 deg and divide 360 deg into a whole number of vectors",
                vector_spacing, Dimension::Angle);
  return rules.take();
}
std::vector<Problem> StartState::validate(RuleSet set) const {
  Rules rules(set);
  rules.finite("x", x, Dimension::Length);
  rules.finite("y", y, Dimension::Length);
  rules.finite("heading", heading, Dimension::Angle);
  if (rules.of_a_case() && std::isfinite(speed) && !(speed >= 0)) {
    rules.require(false, "speed", "must be >= " + value_text(0, Dimension::Speed), speed,
                  Dimension::Speed);
  }
  rules.finite("speed", speed, Dimension::Speed);
  rules.finite("sideslip", sideslip, Dimension::Angle);
  rules.finite("yaw_rate", yaw_rate, Dimension::AngularRate);
  rules.finite("articulation", articulation, Dimension::Angle);
  rules.finite("articulation_rate", articulation_rate, Dimension::AngularRate);
  return rules.take();
}

namespace {

// A case's run takes at least one step: a max_time shorter than the smallest time step
// (5e-324 s is > 0) would end the run before its first step, and a fit of it would "converge"
// on nothing. Judged once the steps meet their own limits.
void takes_a_step(Rules& rules, const SimulationSettings& sim) {
  const std::pair<double, std::string_view> steps[] = {{sim.dt_trajectory, "dt.trajectory"},
                                                       {sim.dt_collision, "dt.collision"},
                                                       {sim.dt_separation, "dt.separation"}};
  const auto* smallest = &steps[0];
  for (const auto& step : steps) {
    if (!(step.first >= limits::kMinTimeStep && step.first <= limits::kMaxTimeStep)) return;
    if (step.first < smallest->first) smallest = &step;
  }
  if (sim.max_time > 0 && !(sim.max_time >= smallest->first)) {
    rules.require(false, "simulation.max_time",
                  "must be at least one time step (the smallest, " + std::string(smallest->second) +
                      ": " + value_text(smallest->first, Dimension::Time) + ")",
                  sim.max_time, Dimension::Time);
  }
}

}  // namespace

std::vector<Problem> Scenario::validate(RuleSet set) const {
  Rules rules(set);
  rules.part("simulation", simulation.validate());
  if (rules.of_a_case()) takes_a_step(rules, simulation);
  if (vehicles.size() > limits::kMaxVehicles) {
    rules.add("vehicles", "at most " + std::to_string(limits::kMaxVehicles) +
                              " vehicles and objects (every pair is checked for contact), got " +
                              std::to_string(vehicles.size()));
  }
  if (start.size() != vehicles.size()) {
    rules.add("start", "one entry per vehicle is required: " + std::to_string(vehicles.size()) +
                           " vehicles, " + std::to_string(start.size()) + " start states");
  }
  for (std::size_t i = 0; i < vehicles.size(); ++i) {
    rules.part_at("vehicles", i, vehicles[i].validate(set));
  }
  // The start states, at the case format's "start.<vehicle id>".
  for (std::size_t i = 0; i < start.size() && i < vehicles.size(); ++i) {
    std::vector<Problem> problems = start[i].validate(set);
    if (!problems.empty()) rules.part("start." + vehicles[i].id, std::move(problems));
    // A case's fixed object does not move (a run ignores its start's speed and yaw rate).
    const StartState& s = start[i];
    const bool moving = (std::isfinite(s.speed) && s.speed != 0.0) ||
                        (std::isfinite(s.yaw_rate) && s.yaw_rate != 0.0);
    if (rules.of_a_case() && vehicles[i].fixed && moving) {
      rules.add("start." + vehicles[i].id, "vehicle '" + vehicles[i].id +
                                               "' is a fixed object: its speed and yaw_rate "
                                               "must be 0");
    }
  }
  const int vehicle_count = static_cast<int>(vehicles.size());
  // Each constraint's own rules, whichever vehicles it joins.
  for (std::size_t k = 0; k < constraints.size(); ++k) {
    const ImpulsiveConstraint& c = constraints[k];
    if (c.vehicle < 0 || c.vehicle >= vehicle_count || c.other >= vehicle_count ||
        c.other == c.vehicle || c.other < -1) {
      rules.add(indexed("constraints", k) + ".between",
                "needs two different vehicles (or a vehicle and the ground)");
    } else if (vehicles[c.vehicle].fixed) {
      rules.add(indexed("constraints", k) + ".between",
                "the first body cannot be fixed (" + vehicles[c.vehicle].id +
                    " is a fixed object); name the moving vehicle first");
    }
    rules.part_at("constraints", k, c.validate(set));
  }
  rules.part("surface", surface.validate());
  rules.part("evidence", evidence.validate(vehicles, set));
  return rules.take();
}

// A centre of gravity inside another body's outline at t = 0 is no first contact: the collision
// model (radial vectors from each CG meeting at an interface) cannot represent it, and the run
// either blows up or crawls through a thousand steps of deep interpenetration; CRASH3 takes the
// start for the impact configuration, and its positions for where the run-outs to rest begin.
std::vector<Problem> centres_inside_outlines(const Scenario& scenario) {
  Rules rules;
  const std::size_t n = scenario.vehicles.size();
  if (n < 2 || scenario.start.size() != n) return rules.take();
  for (std::size_t i = 0; i < n; ++i) {
    for (std::size_t j = 0; j < n; ++j) {
      if (i == j || (scenario.vehicles[i].fixed && scenario.vehicles[j].fixed)) continue;
      const Geometry& g = scenario.vehicles[j].geometry;
      const StartState& inner = scenario.start[i];
      const StartState& outer = scenario.start[j];
      // The inner CG in the outer body's axes: x forward, y to the right.
      const Vec2 centre =
          Rotation(outer.heading).apply_inverse(Vec2(inner.x - outer.x, inner.y - outer.y));
      if (centre.x() < g.cg_to_front && centre.x() > -g.cg_to_rear() &&
          std::abs(centre.y()) < 0.5 * g.width) {
        rules.add("start." + scenario.vehicles[i].id,
                  "the centre of gravity of " + scenario.vehicles[i].id +
                      " is inside the outline of " + scenario.vehicles[j].id +
                      " at t = 0; the start must be first contact (the outlines touching, or "
                      "overlapping a little)");
      }
    }
  }
  return rules.take();
}

}  // namespace smacfit
