// The rules of the model's inputs (core/rules.cpp), struct by struct: the road, the constraints,
// the simulation settings and the Scenario, which prefixes its parts' paths and whose problems
// simulate() reports; the fitter's options and the fit block answer in the same shape. A
// vehicle's rules are tested in rules_vehicle_test.cpp, the evidence's in
// rules_evidence_test.cpp (one executable).
// Each rule, broken alone, gives one problem naming its field by the case format's path relative
// to the struct; a valid value passes. The checks the three files share:
// tests/support/rules_test_support.h.
#include <gtest/gtest.h>

#include <vector>

#include "core/problem.h"
#include "core/scenario.h"
#include "core/simulate.h"
#include "fit/fitter.h"
#include "tests/support/rules_test_support.h"
#include "tests/support/test_scenarios.h"

namespace smacfit {
namespace {

using testing::has;
using testing::kInf;
using testing::kNaN;
using testing::listed;
using testing::none;
using testing::only;

TEST(Problem, NamesItsFieldAndJoinsWithOthers) {
  EXPECT_EQ((Problem{"vehicles[0].mass", "must be > 0 kg, got 0 kg"}).to_string(),
            "vehicles[0].mass: must be > 0 kg, got 0 kg");
  EXPECT_EQ((Problem{"", "no field"}).to_string(), "no field");
  EXPECT_EQ(join_problems({{"a", "x"}, {"b", "y"}}), "a: x; b: y");
  EXPECT_EQ(join_problems({}), "");
}

TEST(SurfaceRules, FrictionDecrementAndZones) {
  Surface valid;
  valid.zones = {testing::half_plane_zone(0.4, {0, 0}, {1, 0}, true),
                 testing::half_plane_zone(0.5, {0, 0}, {0, 1}, true)};
  EXPECT_TRUE(none(valid.validate()));
  EXPECT_TRUE(none(valid.zones[0].validate()));
  Surface s = valid;
  s.friction = kNaN;
  EXPECT_TRUE(only(s.validate(), "friction", "must be finite and >= 0, got nan"));
  s = valid;
  s.speed_decrement = -0.001;
  // The case format's name of the field.
  EXPECT_TRUE(only(s.validate(), "friction_decrement", "must be finite and >= 0 s/m"));
  s = valid;
  s.zones[1].friction = -0.2;
  EXPECT_TRUE(only(s.validate(), "zones[1].friction", "got -0.2"));
  s = valid;
  s.zones[0].line_to = s.zones[0].line_from;  // a half plane's line needs a direction
  EXPECT_TRUE(only(s.validate(), "zones[0].half_plane.through",
                   "the two points must differ, got (0, 0) twice"));
}

TEST(ConstraintRules, ItsPartsAndWindow) {
  ImpulsiveConstraint valid;
  valid.vehicle = 0;
  valid.other = 1;
  valid.duration = 0.1;
  valid.stiffness = 5e6;
  valid.max_impulse = 15000;
  EXPECT_TRUE(none(valid.validate()));
  const auto broken = [&valid](auto edit) {
    ImpulsiveConstraint c = valid;
    edit(c);
    return c.validate();
  };
  EXPECT_TRUE(only(broken([](ImpulsiveConstraint& c) { c.duration = 0; }), "duration",
                   "must be > 0 s, got 0 s"));
  EXPECT_TRUE(only(broken([](ImpulsiveConstraint& c) { c.duration = kInf; }), "duration",
                   "must be finite, got inf"));
  EXPECT_TRUE(only(broken([](ImpulsiveConstraint& c) { c.start = kNaN; }), "start",
                   "must be finite, got nan"));
  EXPECT_TRUE(only(broken([](ImpulsiveConstraint& c) { c.start = -0.02; }), "start",
                   "must be >= 0 s, got -0.02 s"));
  // A case's part with a spring but no capacity is the capacity's problem; a run takes it for
  // no part.
  ImpulsiveConstraint uncapped = valid;
  uncapped.max_impulse = 0;
  EXPECT_TRUE(
      only(uncapped.validate(RuleSet::Case), "linear.max_impulse", "must be > 0 N s, got 0 N s"));
  EXPECT_TRUE(only(uncapped.validate(), "", "needs a linear or an angular part"));
  EXPECT_TRUE(only(broken([](ImpulsiveConstraint& c) { c.stiffness = 0; }), "linear",
                   "needs stiffness or damping (or both) > 0"));
  EXPECT_TRUE(only(broken([](ImpulsiveConstraint& c) { c.max_angular_impulse = 100; }), "angular",
                   "needs stiffness or damping (or both) > 0"));
  EXPECT_TRUE(only(broken([](ImpulsiveConstraint& c) { c.max_impulse = 0; }), "",
                   "needs a linear or an angular part"));
  // A capacity that is no number is its own problem, not the want of a part.
  EXPECT_TRUE(only(broken([](ImpulsiveConstraint& c) { c.max_impulse = kNaN; }),
                   "linear.max_impulse", "must be finite, got nan"));
  EXPECT_TRUE(only(broken([](ImpulsiveConstraint& c) { c.damping = -1; }), "linear.damping",
                   "must be >= 0 N s/m"));
  EXPECT_TRUE(has(broken([](ImpulsiveConstraint& c) {
                    c.max_angular_impulse = 100;
                    c.angular_stiffness = -1;
                  }),
                  "angular.stiffness"));
  EXPECT_TRUE(has(broken([](ImpulsiveConstraint& c) {
                    c.max_angular_impulse = 100;
                    c.angular_damping = -1;
                  }),
                  "angular.damping"));
}

TEST(SimulationSettingsRules, StepsTimesAndThresholds) {
  const SimulationSettings valid;
  EXPECT_TRUE(none(valid.validate()));
  const auto broken = [&valid](auto edit) {
    SimulationSettings s = valid;
    edit(s);
    return s.validate();
  };
  using S = SimulationSettings;
  EXPECT_TRUE(only(broken([](S& s) { s.max_time = -1; }), "max_time",
                   "must be finite and > 0 s, got -1 s"));
  EXPECT_TRUE(only(broken([](S& s) { s.dt_trajectory = 0; }), "dt.trajectory"));
  EXPECT_TRUE(only(broken([](S& s) { s.dt_collision = kNaN; }), "dt.collision"));
  EXPECT_TRUE(only(broken([](S& s) { s.dt_separation = 1.0; }), "dt.separation",
                   "must be >= 1e-05 s and <= 0.1 s, got 1 s"));
  EXPECT_TRUE(
      only(broken([](S& s) { s.max_time = 4000; }), "max_time", "must be >= 0 s and <= 3600 s"));
  EXPECT_TRUE(only(broken([](S& s) {
                     s.max_time = 500;
                     s.dt_collision = 1e-4;
                   }),
                   "max_time", "a run of 500 s at the smallest time step"));
  EXPECT_TRUE(only(broken([](S& s) { s.rest_speed = 0; }), "rest.speed", "m/s"));
  EXPECT_TRUE(only(broken([](S& s) { s.rest_yaw_rate = -kDegToRad; }), "rest.yaw_rate",
                   "must be finite and > 0 deg/s, got -1 deg/s"));
  EXPECT_TRUE(only(broken([](S& s) { s.separation_window = -0.1; }), "separation_window"));
  EXPECT_TRUE(only(broken([](S& s) { s.inter_vehicle_friction = -0.5; }), "inter_vehicle_friction",
                   "must be >= 0, got -0.5"));
  EXPECT_TRUE(only(broken([](S& s) { s.inter_vehicle_friction_speed = 0; }),
                   "inter_vehicle_friction_speed"));
  EXPECT_TRUE(only(broken([](S& s) { s.vector_spacing = 0.7 * kDegToRad; }), "vector_spacing",
                   "whole number of vectors, got 0.7 deg"));
}

// Two cars 6 m apart, V1 at 10 m/s: a scenario every rule accepts.
Scenario two_valid_cars() {
  return testing::two_body(testing::crash_car("V1"), testing::start_at(0, 0, 0, 10),
                           testing::crash_car("V2"), testing::start_at(6, 0, 0, 0));
}

// The problems of two_valid_cars() changed by `edit`.
template <typename Edit>
std::vector<Problem> problems_after(Edit edit) {
  Scenario s = two_valid_cars();
  edit(s);
  return s.validate();
}

TEST(ScenarioRules, EveryPartAtItsCaseFormatPath) {
  EXPECT_TRUE(none(two_valid_cars().validate()));
  EXPECT_TRUE(only(problems_after([](Scenario& s) { s.simulation.dt_collision = 0; }),
                   "simulation.dt.collision"));
  EXPECT_TRUE(only(problems_after([](Scenario& s) { s.start.pop_back(); }), "start",
                   "one entry per vehicle is required: 2 vehicles, 1 start states"));
  EXPECT_TRUE(only(problems_after([](Scenario& s) { s.vehicles[1].geometry.wheelbase = 0; }),
                   "vehicles[1].geometry.wheelbase"));
  PropertyChange change;
  change.time = kNaN;
  EXPECT_TRUE(only(problems_after([&](Scenario& s) { s.vehicles[0].changes = {change}; }),
                   "vehicles[0].changes[0].time"));
  EXPECT_TRUE(
      only(problems_after([](Scenario& s) { s.surface.friction = -1; }), "surface.friction"));
  EXPECT_TRUE(only(problems_after([](Scenario& s) { s.start[1].speed = kNaN; }), "start.V2.speed",
                   "must be finite, got nan"));
  EXPECT_TRUE(
      only(problems_after([](Scenario& s) { s.start[0].yaw_rate = kInf; }), "start.V1.yaw_rate"));
  EXPECT_TRUE(only(problems_after([](Scenario& s) {
                     s.surface.zones = {testing::half_plane_zone(-0.1, {0, 0}, {1, 0}, true)};
                   }),
                   "surface.zones[0].friction"));
  RestEvidence rest;
  rest.vehicle = 4;
  EXPECT_TRUE(only(problems_after([&](Scenario& s) { s.evidence.rest = {rest}; }),
                   "evidence.rest[0].vehicle"));
  EXPECT_TRUE(has(problems_after([](Scenario& s) {
                    s.vehicles.resize(21, testing::crash_car("V"));
                    s.start.resize(21);
                  }),
                  "vehicles"));
}

TEST(ScenarioRules, ACasesFixedObjectsStandAndItsStartSpeedsAreNotNegative) {
  const Scenario valid = two_valid_cars();
  // A case's fixed object does not move.
  Scenario moving_wall = valid;
  moving_wall.vehicles[1] = testing::fixed_barrier("wall", 1.0, 6.0);
  moving_wall.start[1].yaw_rate = 0.1;
  EXPECT_TRUE(none(moving_wall.validate()));
  EXPECT_TRUE(only(moving_wall.validate(RuleSet::Case), "start.wall",
                   "vehicle 'wall' is a fixed object: its speed and yaw_rate must be 0"));
  moving_wall.start[1].yaw_rate = 0;
  EXPECT_TRUE(none(moving_wall.validate(RuleSet::Case)));
  // A case's start speed >= 0; a run (a fit exploring a speed's range) takes one below.
  Scenario backwards = valid;
  backwards.start[1].speed = -1;
  EXPECT_TRUE(none(backwards.validate()));
  EXPECT_TRUE(
      only(backwards.validate(RuleSet::Case), "start.V2.speed", "must be >= 0 m/s, got -1 m/s"));
}

// A case's run takes at least one step: a max_time > 0 but shorter than the smallest time step
// ended the run before its first, and a fit of it "converged". A run (the engine's tests) may
// be as short as it likes.
TEST(ScenarioRules, ACasesRunIsAtLeastOneTimeStepLong) {
  Scenario valid = two_valid_cars();
  valid.simulation.max_time = valid.simulation.dt_collision;  // 0.001 s, the smallest step
  EXPECT_TRUE(none(valid.validate(RuleSet::Case)));
  Scenario instant = valid;
  instant.simulation.max_time = 5e-324;
  EXPECT_TRUE(none(instant.validate()));
  EXPECT_TRUE(only(instant.validate(RuleSet::Case), "simulation.max_time",
                   "must be at least one time step (the smallest, dt.collision: 0.001 s), got "
                   "4.94066e-324 s"));
  instant.simulation.max_time = 0.004;
  instant.simulation.dt_collision = 0.01;  // the separation step is now the smallest
  EXPECT_TRUE(only(instant.validate(RuleSet::Case), "simulation.max_time",
                   "(the smallest, dt.separation: 0.005 s), got 0.004 s"));
  // A step outside its own limits is its own problem, not max_time's.
  instant.simulation.dt_separation = 0;
  EXPECT_TRUE(only(instant.validate(RuleSet::Case), "simulation.dt.separation"));
}

TEST(ScenarioRules, AConstraintJoinsTwoBodiesForAFiniteWindow) {
  ImpulsiveConstraint c;
  c.vehicle = 0;
  c.other = 1;
  c.duration = 0.1;
  c.stiffness = 5e6;
  c.max_impulse = 15000;
  EXPECT_TRUE(none(problems_after([&c](Scenario& s) { s.constraints = {c}; })));
  ImpulsiveConstraint same = c;
  same.other = 0;
  EXPECT_TRUE(only(problems_after([&](Scenario& s) {
                     s.constraints = {c, same};
                   }),
                   "constraints[1].between", "needs two different vehicles"));
  ImpulsiveConstraint long_window = c;
  long_window.duration = kInf;
  EXPECT_TRUE(only(problems_after([&](Scenario& s) { s.constraints = {long_window}; }),
                   "constraints[0].duration"));
  // Its own rules whichever vehicles it joins.
  ImpulsiveConstraint unjoined = long_window;
  unjoined.vehicle = -1;
  const std::vector<Problem> problems =
      problems_after([&](Scenario& s) { s.constraints = {unjoined}; });
  EXPECT_EQ(problems.size(), 2u) << listed(problems);
  EXPECT_TRUE(has(problems, "constraints[0].between"));
  EXPECT_TRUE(has(problems, "constraints[0].duration"));
  EXPECT_TRUE(only(problems_after([&](Scenario& s) {
                     s.vehicles[0] = testing::fixed_barrier("wall", 1.0, 6.0);
                     s.start[0] = StartState{};
                     s.constraints = {c};
                   }),
                   "constraints[0].between", "the first body cannot be fixed"));
}

// simulate() runs every rule first and refuses the scenario, naming each problem's field.
TEST(ScenarioRules, SimulateRefusesAScenarioWithProblems) {
  Scenario s = testing::single_vehicle(testing::mid_size_car(), 10.0);
  s.vehicles[0].geometry.cg_to_front_axle = 2.7;
  s.surface.speed_decrement = kNaN;
  const SimulationResult result = simulate(s);
  EXPECT_EQ(result.status, RunStatus::InvalidInput);
  EXPECT_EQ(result.steps, 0);
  EXPECT_TRUE(result.vehicles.empty());
  EXPECT_EQ(result.message(),
            "vehicles[0].geometry.cg_to_front_axle: must be > 0 m and < wheelbase (2.7 m), got "
            "2.7 m; surface.friction_decrement: must be finite and >= 0 s/m, got nan");
}

// The fitter's options have the same error shape.
TEST(FitOptionsRules, SameShapeAsTheModels) {
  FitOptions valid;
  EXPECT_TRUE(none(valid.validate()));
  FitOptions o = valid;
  o.optimizer = "simplex";
  EXPECT_TRUE(only(o.validate(), "fit.optimizer", "unknown optimizer 'simplex'"));
  o = valid;
  o.starts = -1;
  EXPECT_TRUE(only(o.validate(), "fit.starts", "must be >= 0"));
  o = valid;
  o.threads = 0;
  EXPECT_TRUE(only(o.validate(), "threads"));
  o = valid;
  o.seeds = {{1.0}};
  EXPECT_TRUE(only(o.validate(), "seeds", "one name per seed"));
}

// The fit block's rules (fit/fit_spec.cpp), in the same shape, at the case format's paths.
TEST(FitSpecRules, SettingsUnknownsAndUncertainInputs) {
  FitSpec valid;
  UnknownSpec speed;
  speed.name = "V1.speed";
  speed.min = 0.0;
  speed.max = 30.0;
  speed.prior = PriorSpec{10.0, 2.0};
  UnknownSpec stiffness;
  stiffness.name = "V1.stiffness";
  stiffness.kind = UnknownKind::StiffnessScale;
  stiffness.prior = PriorSpec{1.0, 0.3};
  valid.unknowns = {speed, stiffness};
  valid.uncertain = {
      UncertainInput{"surface.friction", UnknownKind::SurfaceFriction, -1, 0.6, 0.8}};
  EXPECT_TRUE(none(valid.validate()));
  const auto broken = [&valid](auto edit) {
    FitSpec s = valid;
    edit(s);
    return s.validate();
  };
  EXPECT_TRUE(only(broken([](FitSpec& s) { s.starts = 0; }), "fit.starts", "must be >= 1, got 0"));
  EXPECT_TRUE(only(broken([](FitSpec& s) { s.starts = 1001; }), "fit.starts",
                   "must be at most 1000 (each start is a local search), got 1001"));
  EXPECT_TRUE(only(broken([](FitSpec& s) { s.max_evaluations = 0; }), "fit.max_evaluations",
                   "must be between 1 and 10000000, got 0"));
  EXPECT_TRUE(only(broken([](FitSpec& s) { s.max_wall_seconds = 1e-4; }), "fit.max_wall_seconds",
                   "must be between 0.001 s and 604800 s, got 0.0001 s"));
  EXPECT_TRUE(only(broken([](FitSpec& s) { s.posterior.samples = 0; }), "fit.posterior.samples",
                   "must be between 1 and 1000000, got 0"));
  EXPECT_TRUE(only(broken([](FitSpec& s) { s.posterior.walkers = 1; }), "fit.posterior.walkers",
                   "must be between 2 and 10000, got 1"));
  EXPECT_TRUE(only(broken([](FitSpec& s) { s.unknowns[0].min = 40.0; }), "fit.unknowns[0].min",
                   "must be <= max (30 m/s), got 40 m/s"));
  EXPECT_TRUE(only(broken([](FitSpec& s) { s.unknowns[0].within = 0.0; }), "fit.unknowns[0].within",
                   "must be > 0 m/s, got 0 m/s"));
  EXPECT_TRUE(only(broken([](FitSpec& s) { s.unknowns[0].prior->sd = -1.0; }),
                   "fit.unknowns[0].prior.sd",
                   "must be >= 1e-06 m/s, a millionth of the SI unit: no measurement is finer, "
                   "got -1 m/s"));
  // An sd > 0 but below a millionth of its unit: (value - mean) / sd, squared, would overflow.
  EXPECT_TRUE(only(broken([](FitSpec& s) { s.unknowns[0].prior->sd = 5e-324; }),
                   "fit.unknowns[0].prior.sd", "must be >= 1e-06 m/s"));
  EXPECT_TRUE(only(broken([](FitSpec& s) { s.unknowns[1].prior->sd = 1e-7; }),
                   "fit.unknowns[1].prior.sd", "must be >= 1e-06, a millionth"));
  EXPECT_TRUE(none(broken([](FitSpec& s) { s.unknowns[0].prior->sd = 1e-6; })));
  EXPECT_TRUE(only(broken([](FitSpec& s) { s.unknowns[0].prior->mean.reset(); }),
                   "fit.unknowns[0].prior", "a prior on a speed needs its mean"));
  EXPECT_TRUE(only(broken([](FitSpec& s) { s.unknowns[1].prior->mean = 0.0; }),
                   "fit.unknowns[1].prior.mean", "must be > 0, got 0"));
  EXPECT_TRUE(only(broken([](FitSpec& s) { s.uncertain[0].max = 0.5; }), "fit.uncertain[0].max",
                   "must be > min (0.6), got 0.5"));
  EXPECT_TRUE(only(broken([](FitSpec& s) { s.uncertain[0].min = kNaN; }), "fit.uncertain[0].min",
                   "must be finite, got nan"));
  EXPECT_TRUE(only(broken([](FitSpec& s) { s.model_uncertainty.crush_offset_sd = -0.01; }),
                   "fit.model_uncertainty.crush_offset", "must be >= 0 m, got -0.01 m"));
}

}  // namespace
}  // namespace smacfit
