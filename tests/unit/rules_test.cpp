// The rules of the model's inputs (core/rules.cpp), struct by struct: a valid value passes, and
// each rule, broken alone, gives one problem naming its field by the case format's path
// relative to the struct; a struct that holds another prefixes its part's paths, up to the
// Scenario, whose problems simulate() reports.
#include <gtest/gtest.h>

#include <limits>
#include <string>
#include <vector>

#include "core/problem.h"
#include "core/scenario.h"
#include "core/simulate.h"
#include "fit/fitter.h"
#include "tests/support/test_scenarios.h"

namespace smacfit {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();

std::string listed(const std::vector<Problem>& problems) {
  std::string text;
  for (const Problem& problem : problems) text += "\n  " + problem.to_string();
  return text.empty() ? " (none)" : text;
}

// Exactly one problem, at `field`, its message containing `message_part`.
::testing::AssertionResult only(const std::vector<Problem>& problems, const std::string& field,
                                const std::string& message_part = "") {
  if (problems.size() != 1 || problems[0].field != field ||
      problems[0].message.find(message_part) == std::string::npos) {
    return ::testing::AssertionFailure() << "expected one problem at " << field << " (\""
                                         << message_part << "\"), got" << listed(problems);
  }
  return ::testing::AssertionSuccess();
}

::testing::AssertionResult none(const std::vector<Problem>& problems) {
  if (problems.empty()) return ::testing::AssertionSuccess();
  return ::testing::AssertionFailure() << "expected no problem, got" << listed(problems);
}

// A problem at `field` among others.
::testing::AssertionResult has(const std::vector<Problem>& problems, const std::string& field) {
  for (const Problem& problem : problems) {
    if (problem.field == field) return ::testing::AssertionSuccess();
  }
  return ::testing::AssertionFailure() << "no problem at " << field << "; got" << listed(problems);
}

TEST(Problem, NamesItsFieldAndJoinsWithOthers) {
  EXPECT_EQ((Problem{"vehicles[0].mass", "must be > 0 kg, got 0 kg"}).to_string(),
            "vehicles[0].mass: must be > 0 kg, got 0 kg");
  EXPECT_EQ((Problem{"", "no field"}).to_string(), "no field");
  EXPECT_EQ(join_problems({{"a", "x"}, {"b", "y"}}), "a: x; b: y");
  EXPECT_EQ(join_problems({}), "");
}

TEST(TimeTableRules, RowsAreFiniteAndInOrder) {
  TimeTable table;
  EXPECT_TRUE(none(table.validate()));
  table.times = {0.0, 1.0, 1.0, 2.0};  // a step at t = 1 s is allowed
  table.values = {0.0, 0.5, 1.0, 1.0};
  EXPECT_TRUE(none(table.validate()));

  TimeTable t = table;
  t.values.pop_back();
  EXPECT_TRUE(only(t.validate(), "", "has 4 times and 3 values"));
  t = table;
  t.times[1] = kNaN;
  EXPECT_TRUE(only(t.validate(), "[1][0]", "must be finite, got nan"));
  t = table;
  t.values[0] = kInf;
  EXPECT_TRUE(only(t.validate(), "[0][1]", "must be finite"));
  t = table;
  t.times[3] = 0.5;
  EXPECT_TRUE(only(t.validate(), "[3]", "times must not decrease: t = 0.5 s comes after t = 1 s"));
}

TEST(GeometryRules, AVehiclesGeometry) {
  const Geometry valid = testing::mid_size_car().geometry;
  EXPECT_TRUE(none(valid.validate()));
  EXPECT_FALSE(none(Geometry{}.validate()));

  Geometry g = valid;
  g.length = 0;
  EXPECT_TRUE(only(g.validate(), "length", "must be > 0 m, got 0 m"));
  g = valid;
  g.width = kNaN;
  EXPECT_TRUE(only(g.validate(), "width", "must be > 0 m, got nan"));
  g = valid;
  g.wheelbase = -1;
  // The CG's position against a wheelbase that is itself wrong is not judged.
  EXPECT_TRUE(only(g.validate(), "wheelbase", "must be > 0 m, got -1 m"));
  g = valid;
  g.cg_to_front_axle = 2.7;
  EXPECT_TRUE(
      only(g.validate(), "cg_to_front_axle", "must be > 0 m and < wheelbase (2.7 m), got 2.7 m"));
  g = valid;
  g.cg_to_front_axle = 0;
  EXPECT_TRUE(only(g.validate(), "cg_to_front_axle", "must be > 0 m"));
  g = valid;
  g.track_front = 0;
  EXPECT_TRUE(only(g.validate(), "track_front"));
  g = valid;
  g.track_rear = -1.5;
  EXPECT_TRUE(only(g.validate(), "track_rear"));
}

// A case's limits of a body (core/limits.h, RuleSet::Case; a run takes any body > 0) and the
// outline's own order: the CG within the length, the wheelbase within the length and the axles
// within the body.
TEST(GeometryRules, WithinTheLimitsOfABodyAndInOrder) {
  const Geometry valid = testing::mid_size_car().geometry;  // 4.6 m, CG 2.1 m, a 1.2 m, L 2.7 m
  EXPECT_TRUE(none(valid.validate(RuleSet::Case)));
  Geometry g = valid;
  g.width = 1200;
  EXPECT_TRUE(none(g.validate()));
  EXPECT_TRUE(
      only(g.validate(RuleSet::Case), "width", "must be between 0.01 m and 1000 m, got 1200 m"));
  g = valid;
  g.track_front = 0.005;
  EXPECT_TRUE(only(g.validate(RuleSet::Case), "track_front", "must be between 0.01 m and 1000 m"));
  g = valid;
  g.cg_to_front = 4.6;
  EXPECT_TRUE(only(g.validate(), "cg_to_front", "must be > 0 m and < length (4.6 m), got 4.6 m"));
  g = valid;
  g.wheelbase = 4.8;  // longer than the body; the CG against it is not judged
  g.cg_to_front_axle = 1.2;
  EXPECT_TRUE(only(g.validate(), "wheelbase", "must not exceed length (4.6 m), got 4.8 m"));
  g = valid;
  g.cg_to_front_axle = 2.2;
  EXPECT_TRUE(only(g.validate(), "cg_to_front_axle",
                   "puts the front axle ahead of the front bumper: must be <= cg_to_front (2.1 m), "
                   "got 2.2 m"));
  g = valid;
  g.cg_to_front = 3.9;  // 0.7 m behind the CG to the rear bumper, 1.5 m to the rear axle
  EXPECT_TRUE(only(g.validate(), "cg_to_front_axle",
                   "puts the rear axle behind the rear bumper: CG to rear axle 1.5 m > CG to rear "
                   "bumper 0.7 m"));
  // A length that is no number: the CG is judged alone, the axles not against it.
  g = valid;
  g.length = kNaN;
  EXPECT_TRUE(only(g.validate(), "length", "must be > 0 m, got nan"));
}

TEST(GeometryRules, AFixedObjectsOutline) {
  const Geometry wall = testing::fixed_barrier("wall", 1.0, 6.0).geometry;
  EXPECT_TRUE(none(wall.validate_outline()));  // no wheelbase, no tracks
  EXPECT_FALSE(none(wall.validate()));
  Geometry g = wall;
  g.length = 0;
  EXPECT_TRUE(only(g.validate_outline(), "length"));
  g = wall;
  g.width = -6;
  EXPECT_TRUE(only(g.validate_outline(), "width"));
  g = wall;
  g.cg_to_front = -0.5;
  EXPECT_TRUE(only(g.validate_outline(), "cg_to_front", "must be > 0 m and < length (1 m)"));
}

TEST(TireRules, FrictionStiffnessAndRollingResistance) {
  const TireProperties valid;
  EXPECT_TRUE(none(valid.validate()));
  TireProperties t = valid;
  t.friction_multiplier[static_cast<int>(Wheel::RR)] = kNaN;
  EXPECT_TRUE(only(t.validate(), "friction_multiplier.RR", "must be finite, got nan"));
  t = valid;
  t.friction_multiplier[static_cast<int>(Wheel::LF)] = -0.1;
  EXPECT_TRUE(only(t.validate(), "friction_multiplier.LF", "got -0.1"));
  t = valid;
  t.cornering_stiffness[static_cast<int>(Wheel::LR)] = -1000.0;
  EXPECT_TRUE(only(t.validate(), "cornering_stiffness.LR", "must be > 0 N/rad, got -1000 N/rad"));
  t.cornering_stiffness[static_cast<int>(Wheel::LR)] = 0.0;  // no tire has none
  EXPECT_TRUE(only(t.validate(), "cornering_stiffness.LR", "must be > 0 N/rad, got 0 N/rad"));
  t = valid;
  t.rolling_resistance = 1.0;
  EXPECT_TRUE(only(t.validate(), "rolling_resistance", "must be >= 0 and < 1, got 1"));
  t = valid;
  t.rolling_resistance = -0.01;
  EXPECT_TRUE(only(t.validate(), "rolling_resistance"));
}

// A case's stiffnesses and restitution (RuleSet::Case), stricter than a run's: a fit's factor on
// them may carry them on past what a case may state.
TEST(StructureRules, ACasesStiffnessAndRestitutionWithinTheirLimits) {
  Structure valid;
  valid.kv.fill(7.0e5);
  valid.crash3[static_cast<int>(Side::Front)] = Crash3Stiffness{24600.0, 460000.0};
  EXPECT_TRUE(none(valid.validate(RuleSet::Case)));
  Structure s = valid;
  s.kv[static_cast<int>(Side::Rear)] = 0.5;
  EXPECT_TRUE(none(s.validate()));
  EXPECT_TRUE(only(s.validate(RuleSet::Case), "kv.rear",
                   "must be between 1 N/m^2 and 1e+10 N/m^2, got 0.5 N/m^2"));
  s = valid;
  s.crash3[static_cast<int>(Side::Front)]->B = 0;
  EXPECT_TRUE(only(s.validate(RuleSet::Case), "crash3.front.B", "must be > 0 N/m^2, got 0 N/m^2"));
  s = valid;
  s.restitution.c0 = 1.2;
  EXPECT_TRUE(none(s.validate()));
  EXPECT_TRUE(
      only(s.validate(RuleSet::Case), "restitution.c0", "C(0) = c0 must be in [0, 1], got 1.2"));
}

TEST(StructureRules, StiffnessMatchingDepthAndRestitution) {
  Structure valid;
  EXPECT_TRUE(none(valid.validate()));
  valid.kv.fill(7.0e5);
  valid.crash3[static_cast<int>(Side::Left)] = Crash3Stiffness{24600.0, 460000.0};
  valid.matching_depth.fill(0.25);
  EXPECT_TRUE(none(valid.validate()));

  Structure s = valid;
  s.kv[static_cast<int>(Side::Front)] = 0.0;
  EXPECT_TRUE(only(s.validate(), "kv.front", "must be finite and > 0 N/m^2, got 0 N/m^2"));
  s = valid;
  s.crash3[static_cast<int>(Side::Left)]->A = -1.0;
  EXPECT_TRUE(only(s.validate(), "crash3.left.A", "must be >= 0 N/m, got -1 N/m"));
  s = valid;
  s.crash3[static_cast<int>(Side::Left)]->B = 0.0;
  EXPECT_TRUE(only(s.validate(), "crash3.left.B", "must be finite and > 0 N/m^2"));
  s = valid;
  s.matching_depth[static_cast<int>(Side::Rear)] = kNaN;
  EXPECT_TRUE(only(s.validate(), "matching_depth.rear"));
  s = valid;
  s.restitution.c1 = kInf;
  EXPECT_TRUE(only(s.validate(), "restitution.c1", "must be finite"));
}

TEST(ControlsRules, EveryTableAtItsPath) {
  Vehicle car = testing::mid_size_car();
  testing::steer_constant(&car, 0.01);
  testing::brake_all(&car, 0.5);
  EXPECT_TRUE(none(car.controls.validate()));
  Controls c = car.controls;
  c.steer.values.clear();
  EXPECT_TRUE(only(c.validate(), "steer", "has 1 times and 0 values"));
  c = car.controls;
  c.brake[static_cast<int>(Wheel::RR)] = TimeTable{{0.0, 1.0, 0.5}, {0.0, 1.0, 1.0}};
  EXPECT_TRUE(only(c.validate(), "brake.RR[2]", "times must not decrease"));
  // A case's brake fractions within [0, 1] (a run clamps them: a fit's factor may pass 1).
  c = car.controls;
  c.brake[static_cast<int>(Wheel::LF)] = TimeTable{{0.0, 1.0}, {0.5, 1.2}};
  EXPECT_TRUE(none(c.validate()));
  EXPECT_TRUE(only(c.validate(RuleSet::Case), "brake.LF[1][1]", "must be in [0, 1], got 1.2"));
}

TEST(PropertyChangeRules, TimeAndTireValues) {
  PropertyChange valid;
  valid.time = 0.5;
  valid.friction_multiplier[static_cast<int>(Wheel::LF)] = 0.3;
  valid.rolling_resistance = 0.05;
  EXPECT_TRUE(none(valid.validate()));
  PropertyChange c = valid;
  c.time = kNaN;
  EXPECT_TRUE(only(c.validate(), "time", "must be finite"));
  c.time = -0.5;
  EXPECT_TRUE(only(c.validate(), "time", "must be >= 0 s, got -0.5 s"));
  c = valid;
  c.friction_multiplier[static_cast<int>(Wheel::LF)] = -1.0;
  EXPECT_TRUE(only(c.validate(), "tires.friction_multiplier.LF", "must be >= 0, got -1"));
  c = valid;
  c.cornering_stiffness[static_cast<int>(Wheel::RF)] = kNaN;
  EXPECT_TRUE(only(c.validate(), "tires.cornering_stiffness.RF"));
  c = valid;
  c.rolling_resistance = 2.0;
  EXPECT_TRUE(only(c.validate(), "tires.rolling_resistance", "must be >= 0 and < 1"));
}

TEST(SteeringRules, OnlyWhenActive) {
  SteeringSystem off;
  off.inertia = -1;  // not used while off
  EXPECT_TRUE(none(off.validate()));
  SteeringSystem valid;
  valid.mode = SteeringSystem::Mode::FromContact;
  EXPECT_TRUE(none(valid.validate()));
  SteeringSystem s = valid;
  s.inertia = 0;
  EXPECT_TRUE(only(s.validate(), "inertia", "must be > 0 kg m^2"));
  s = valid;
  s.friction_torque = -1;
  EXPECT_TRUE(only(s.validate(), "friction_torque", "must be >= 0 N m"));
  s = valid;
  s.max_angle = 0;
  EXPECT_TRUE(only(s.validate(), "max_angle", "must be > 0 deg and < 90 deg, got 0 deg"));
  s.max_angle = 90 * kDegToRad;  // the stops short of a right angle (core/limits.h)
  EXPECT_TRUE(only(s.validate(), "max_angle", "must be > 0 deg and < 90 deg, got 90 deg"));
  s = valid;
  s.pneumatic_trail = 0.3;
  EXPECT_TRUE(only(s.validate(), "pneumatic_trail", "must be >= 0 m and < 0.3 m, got 0.3 m"));
  s = valid;
  s.pneumatic_trail = kNaN;
  EXPECT_TRUE(only(s.validate(), "pneumatic_trail", "must be >= 0 m"));
}

TEST(WeightTransferRules, OnlyWhenEnabled) {
  WeightTransfer off;
  off.frequency = 0;
  EXPECT_TRUE(none(off.validate()));
  WeightTransfer valid;
  valid.enabled = true;
  EXPECT_TRUE(none(valid.validate()));
  WeightTransfer w = valid;
  w.frequency = 0;
  EXPECT_TRUE(only(w.validate(), "frequency", "must be > 0 Hz"));
  w = valid;
  w.damping_ratio = -0.1;
  EXPECT_TRUE(only(w.validate(), "damping_ratio", "must be >= 0, got -0.1"));
  w = valid;
  w.arm = -3;  // within the height of any vehicle, either side of the CG (core/limits.h)
  EXPECT_TRUE(only(w.validate(), "arm", "must be > -3 m and < 3 m, got -3 m"));
}

TEST(TrailerRules, EachFieldAtTheTrailerBlocksPath) {
  const Trailer valid = *testing::tractor_semitrailer().trailer;
  EXPECT_TRUE(none(valid.validate()));
  const auto broken = [&valid](auto edit) {
    Trailer t = valid;
    edit(t);
    return t.validate();
  };
  EXPECT_TRUE(only(broken([](Trailer& t) { t.mass = 0; }), "mass", "must be > 0 kg"));
  EXPECT_TRUE(only(broken([](Trailer& t) { t.yaw_inertia = -1; }), "yaw_inertia"));
  EXPECT_TRUE(only(broken([](Trailer& t) { t.length = 0; }), "geometry.length"));
  EXPECT_TRUE(only(broken([](Trailer& t) { t.width = 0; }), "geometry.width"));
  EXPECT_TRUE(only(broken([](Trailer& t) { t.track = 0; }), "geometry.track"));
  EXPECT_TRUE(only(broken([](Trailer& t) { t.axle_x = 0.5; }), "geometry.axle_x",
                   "must be < 0 m (behind the trailer CG), got 0.5 m"));
  EXPECT_TRUE(only(broken([](Trailer& t) { t.axle_x = -7.7; }), "geometry.axle_x",
                   "must lie under the trailer: at least -7.6 m (its CG to its rear face)"));
  EXPECT_TRUE(only(broken([](Trailer& t) { t.hitch_x = -1; }), "hitch.trailer_x",
                   "must be > 0 m and > axle_x (-5 m), got -1 m"));
  EXPECT_TRUE(
      only(broken([](Trailer& t) { t.hitch_x = kInf; }), "hitch.trailer_x", "must be finite"));
  // A case's limits (core/limits.h); a run takes a trailer past them.
  Trailer heavy = valid;
  heavy.mass = 2.0e6;
  EXPECT_TRUE(none(heavy.validate()));
  EXPECT_TRUE(only(heavy.validate(RuleSet::Case), "mass",
                   "must be between 1 kg and 1e+06 kg, got 2e+06 kg"));
  EXPECT_TRUE(only(broken([](Trailer& t) { t.cg_to_front = 15; }), "geometry.cg_to_front",
                   "must be > 0 m and < length (14.6 m), got 15 m"));
  Trailer narrow = valid;
  narrow.track = 0.001;
  EXPECT_TRUE(none(narrow.validate()));
  EXPECT_TRUE(only(narrow.validate(RuleSet::Case), "geometry.track",
                   "must be between 0.01 m and 1000 m, got 0.001 m"));
  EXPECT_TRUE(
      only(broken([](Trailer& t) { t.tractor_hitch_x = kNaN; }), "hitch.x", "must be finite"));
  EXPECT_TRUE(only(broken([](Trailer& t) { t.stop_start = 0; }), "articulation.stops[0]",
                   "must be > 0 deg"));
  EXPECT_TRUE(only(broken([](Trailer& t) { t.stop_end = 60 * kDegToRad; }), "articulation.stops[1]",
                   "must be > the start (70 deg) and <= 180 deg, got 60 deg"));
  // A start past the half turn, and the end compared with it as it is.
  const std::vector<Problem> folded = broken([](Trailer& t) { t.stop_start = 180 * kDegToRad; });
  EXPECT_EQ(folded.size(), 2u) << listed(folded);
  EXPECT_EQ(folded[0].to_string(),
            "articulation.stops[0]: must be > 0 deg and < 180 deg, got 180 deg");
  EXPECT_EQ(folded[1].to_string(),
            "articulation.stops[1]: must be > the start (180 deg) and <= 180 deg, got 80 deg");
  // A start that is no number is its own problem; the end is judged alone.
  const std::vector<Problem> unread_start = broken([](Trailer& t) {
    t.stop_start = kNaN;
    t.stop_end = 190 * kDegToRad;
  });
  EXPECT_EQ(unread_start.size(), 2u) << listed(unread_start);
  EXPECT_TRUE(has(unread_start, "articulation.stops[1]"));
  EXPECT_NE(listed(unread_start).find("must be > 0 deg and <= 180 deg, got 190 deg"),
            std::string::npos);
  EXPECT_TRUE(only(broken([](Trailer& t) { t.stop_moment = 0; }), "articulation.stop_moment"));
  EXPECT_TRUE(
      only(broken([](Trailer& t) { t.articulation_friction = -1; }), "articulation.friction"));
  EXPECT_TRUE(only(broken([](Trailer& t) { t.jackknife_angle = kInf; }), "articulation.jackknife"));
  EXPECT_TRUE(only(broken([](Trailer& t) { t.friction_multiplier[1] = -1; }),
                   "tires.friction_multiplier.RT"));
  EXPECT_TRUE(only(broken([](Trailer& t) { t.cornering_stiffness[0] = kNaN; }),
                   "tires.cornering_stiffness.LT"));
  EXPECT_TRUE(only(broken([](Trailer& t) {
                     t.brake[0] = TimeTable{{0.0}, {}};
                   }),
                   "controls.brake.LT"));
  EXPECT_TRUE(only(broken([](Trailer& t) {
                     t.structure = Structure{};
                     t.structure->kv[0] = -1;
                   }),
                   "structure.kv.front"));
}

TEST(VehicleRules, ItsOwnRulesAndItsPartsAtTheirPaths) {
  const Vehicle valid = testing::crash_car();
  EXPECT_TRUE(none(valid.validate()));
  const auto broken = [&valid](auto edit) {
    Vehicle v = valid;
    edit(v);
    return v.validate();
  };
  EXPECT_TRUE(only(broken([](Vehicle& v) { v.mass = 0; }), "mass", "must be > 0 kg, got 0 kg"));
  // A case's limits (core/limits.h); a run takes a vehicle past them.
  Vehicle light = valid;
  light.mass = 0.5;
  EXPECT_TRUE(none(light.validate()));
  EXPECT_TRUE(
      only(light.validate(RuleSet::Case), "mass", "must be between 1 kg and 1e+06 kg, got 0.5 kg"));
  light = valid;
  light.yaw_inertia = 2e9;
  EXPECT_TRUE(only(light.validate(RuleSet::Case), "yaw_inertia",
                   "must be between 0.01 kg m^2 and 1e+09 kg m^2"));
  EXPECT_TRUE(only(broken([](Vehicle& v) { v.yaw_inertia = kNaN; }), "yaw_inertia"));
  EXPECT_TRUE(only(broken([](Vehicle& v) { v.geometry.cg_to_front_axle = 3.0; }),
                   "geometry.cg_to_front_axle", "< wheelbase (2.7 m)"));
  EXPECT_TRUE(only(broken([](Vehicle& v) { v.tires.friction_multiplier[2] = kNaN; }),
                   "tires.friction_multiplier.LR"));
  EXPECT_TRUE(only(broken([](Vehicle& v) {
                     v.controls.steer = TimeTable{{0.0, kNaN}, {0, 0}};
                   }),
                   "controls.steer[1][0]"));
  EXPECT_TRUE(only(broken([](Vehicle& v) { v.structure->kv[3] = kNaN; }), "structure.kv.right"));
  EXPECT_TRUE(only(broken([](Vehicle& v) {
                     v.steering.mode = SteeringSystem::Mode::Free;
                     v.steering.inertia = 0;
                   }),
                   "steering.inertia"));
  EXPECT_TRUE(only(broken([](Vehicle& v) {
                     v.weight_transfer.enabled = true;
                     v.weight_transfer.damping_ratio = -1;
                   }),
                   "weight_transfer.damping_ratio"));

  // Property changes: each one's rules at its index, and their order.
  PropertyChange early;
  early.time = 0.3;
  PropertyChange late;
  late.time = 0.5;
  EXPECT_TRUE(none(broken([&](Vehicle& v) { v.changes = {early, late}; })));
  EXPECT_TRUE(only(broken([&](Vehicle& v) {
                     v.changes = {late, early};
                   }),
                   "changes[1].time",
                   "changes must be sorted by time: t = 0.3 s comes after t = 0.5 s"));
  PropertyChange bad = late;
  bad.rolling_resistance = -1;
  EXPECT_TRUE(only(broken([&](Vehicle& v) {
                     v.changes = {early, bad};
                   }),
                   "changes[1].tires.rolling_resistance"));
}

TEST(VehicleRules, ATrailerAndItsHitchLoad) {
  const Vehicle valid = testing::tractor_semitrailer();
  EXPECT_TRUE(none(valid.validate()));
  Vehicle v = valid;
  v.trailer->mass = 0;
  EXPECT_TRUE(has(v.validate(), "trailer.mass"));
  // Far behind the rear axle the trailer's load on the hitch lifts the tractor's front axle.
  v = valid;
  v.trailer->tractor_hitch_x = -5.8;
  EXPECT_TRUE(only(v.validate(), "trailer.hitch.x",
                   "the hitch at x = -5.8 m lifts an axle of the vehicle off the road (the front "
                   "axle would carry"));
  // A case's hitch on the vehicle, or at most 2 m behind its rear bumper (core/limits.h).
  v.trailer->tractor_hitch_x = -8.0;
  EXPECT_TRUE(only(v.validate(RuleSet::Case), "trailer.hitch.x",
                   "must lie on the vehicle, at most 2 m behind its rear bumper: > -6 m and < "
                   "cg_to_front (2 m), got -8 m"));
  // Weighed only with the masses it weighs valid: a tractor with no mass has that problem alone.
  v = valid;
  v.trailer->tractor_hitch_x = -5.8;
  v.mass = kNaN;
  EXPECT_TRUE(only(v.validate(), "mass", "must be > 0 kg, got nan"));
  v = valid;
  v.fixed = true;
  EXPECT_TRUE(has(v.validate(), "trailer"));
}

TEST(VehicleRules, AFixedObjectNeedsItsOutlineOnly) {
  const Vehicle wall = testing::fixed_barrier("wall", 1.0, 6.0);
  EXPECT_TRUE(none(wall.validate()));  // no mass, inertia, wheelbase or tracks
  Vehicle v = wall;
  v.geometry.width = 0;
  EXPECT_TRUE(only(v.validate(), "geometry.width"));
  v = wall;
  v.structure = Structure{};
  v.structure->kv.fill(-5.0);
  EXPECT_TRUE(has(v.validate(), "structure.kv.rear"));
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

TEST(EvidenceRules, EveryItemRefersToAVehicleItHas) {
  const std::vector<Vehicle> vehicles = {testing::crash_car("V1"),
                                         testing::fixed_barrier("wall", 1.0, 6.0)};
  Evidence valid;
  valid.rest = {RestEvidence{}};
  valid.marks = {MarkEvidence{0, static_cast<int>(Wheel::RR), {Vec2(0, 0)}, 0.2}};
  CrushEvidence profile;  // a valid profile of V1's front: its references are what is judged
  profile.width = 1.2;
  profile.depths = {0.1, 0.2};
  valid.crush = {profile};
  EdrEvidence edr;
  edr.vehicle = 0;
  valid.edr = {edr};
  EXPECT_TRUE(none(valid.validate(vehicles)));

  Evidence e = valid;
  e.rest[0].vehicle = 2;
  EXPECT_TRUE(only(e.validate(vehicles), "rest[0].vehicle", "refers to vehicle 2"));
  e = valid;
  e.positions = {RestEvidence{}};
  e.positions[0].trailer = true;
  EXPECT_TRUE(only(e.validate(vehicles), "positions[0].trailer", "V1 has no trailer"));
  e = valid;
  e.marks[0].wheel = 7;
  EXPECT_TRUE(only(e.validate(vehicles), "marks[0].wheel", "got 7"));
  e = valid;
  e.marks[0].wheel = kTrailerWheelLT;
  EXPECT_TRUE(only(e.validate(vehicles), "marks[0].wheel", "wheel 'LT' is a trailer's"));
  e = valid;
  e.crush[0].vehicle = -1;
  EXPECT_TRUE(only(e.validate(vehicles), "crush[0].vehicle"));
  e = valid;
  e.departure = {DepartureEvidence{}};
  e.departure[0].vehicle = 5;
  EXPECT_TRUE(only(e.validate(vehicles), "departure[0].vehicle"));
  e = valid;
  e.delta_v = {ScalarEvidence{3, 5.0, 1.0}};
  EXPECT_TRUE(only(e.validate(vehicles), "delta_v[0].vehicle"));
  e = valid;
  e.speed = {ScalarEvidence{-2, 5.0, 1.0}};
  EXPECT_TRUE(only(e.validate(vehicles), "speed[0].vehicle"));
  e = valid;
  e.edr.push_back(edr);
  EXPECT_TRUE(only(e.validate(vehicles), "edr[1].vehicle", "already has an edr item"));
  e = valid;
  e.edr[0].vehicle = 1;
  EXPECT_TRUE(only(e.validate(vehicles), "edr[0].vehicle", "is a fixed object"));
}

// Each item's own values, at its index: a run's sigmas > 0 and every value finite (a measurement
// with its noise may be below 0); a case's speeds and depths >= 0, a recorder's window and rows in
// order, its crush within the limits of core/limits.h.
TEST(EvidenceRules, EachItemsOwnValuesAtItsIndex) {
  const std::vector<Vehicle> vehicles = {testing::crash_car("V1")};
  Evidence valid;
  valid.rest = {RestEvidence{}};
  CrushEvidence profile;
  profile.width = 1.2;
  profile.depths = {0.1, 0.2, 0.15};
  profile.zone_stiffness = {Crash3Stiffness{3.0e4, 1.0e6}, Crash3Stiffness{3.0e4, 1.0e6}};
  valid.crush = {profile};
  valid.departure = {DepartureEvidence{}};
  valid.delta_v = {ScalarEvidence{0, 5.0, 1.0}};
  EdrEvidence edr;
  edr.pre_crash = {EdrPreCrashSample{-1.0, 12.0, false, 0.3, std::nullopt},
                   EdrPreCrashSample{-0.5, 11.0, true, std::nullopt, std::nullopt}};
  valid.edr = {edr};
  EXPECT_TRUE(none(valid.validate(vehicles, RuleSet::Case)));
  const auto broken = [&](auto edit, RuleSet set = RuleSet::Run) {
    Evidence e = valid;
    edit(e);
    return e.validate(vehicles, set);
  };
  EXPECT_TRUE(only(broken([](Evidence& e) { e.rest[0].sigma_heading = 0; }),
                   "rest[0].sigma.heading", "must be > 0 deg, got 0 deg"));
  constexpr RuleSet kCase = RuleSet::Case;
  EXPECT_TRUE(none(broken([](Evidence& e) { e.crush[0].depths[1] = -0.1; })));
  EXPECT_TRUE(only(broken([](Evidence& e) { e.crush[0].depths[1] = -0.1; }, kCase),
                   "crush[0].depths[1]", "must be >= 0 m, got -0.1 m"));
  EXPECT_TRUE(only(broken([](Evidence& e) { e.crush[0].depths[1] = kInf; }), "crush[0].depths[1]",
                   "must be finite"));
  EXPECT_TRUE(none(broken([](Evidence& e) { e.crush[0].depths[2] = 11; })));
  EXPECT_TRUE(only(broken([](Evidence& e) { e.crush[0].depths[2] = 11; }, kCase),
                   "crush[0].depths[2]", "must be <= 10 m, got 11 m"));
  EXPECT_TRUE(only(broken([](Evidence& e) { e.crush[0].width = 150; }, kCase), "crush[0].width",
                   "must be between 0.01 m and 100 m, got 150 m"));
  EXPECT_TRUE(only(broken([](Evidence& e) { e.crush[0].zone_stiffness[1].B = 0; }),
                   "crush[0].stiffness[1].B", "must be finite and > 0 N/m^2, got 0 N/m^2"));
  EXPECT_TRUE(only(broken([](Evidence& e) { e.departure[0].speed = -1.0; }, kCase),
                   "departure[0].speed", "must be >= 0 m/s, got -1 m/s"));
  EXPECT_TRUE(only(broken([](Evidence& e) { e.delta_v[0].sigma = kNaN; }), "delta_v[0].sigma",
                   "must be finite, got nan"));
  EXPECT_TRUE(only(broken([](Evidence& e) { e.edr[0].time_zero_min = 0.05; }, kCase),
                   "edr[0].time_zero.min", "must be <= max (0.02 s), got 0.05 s"));
  EXPECT_TRUE(only(broken([](Evidence& e) { e.edr[0].pre_crash[1].time = 0.5; }, kCase),
                   "edr[0].pre_crash[1][0]", "must be <= 0 s (before time zero), got 0.5 s"));
  EXPECT_TRUE(only(broken([](Evidence& e) { e.edr[0].pre_crash[1].time = -2.0; }, kCase),
                   "edr[0].pre_crash[1]",
                   "times must not decrease: t = -2 s comes after t = -1 s"));
  EXPECT_TRUE(only(broken([](Evidence& e) { e.edr[0].pre_crash[0].accelerator = 1.5; }, kCase),
                   "edr[0].pre_crash[0][3]", "must be a fraction 0 .. 1 of full pedal, got 1.5"));
  EXPECT_TRUE(only(broken([](Evidence& e) { e.edr[0].delta_v_sigma_floor = 0; }),
                   "edr[0].delta_v.sigma.floor", "must be > 0 m/s"));
}

TEST(ScenarioRules, EveryPartAtItsCaseFormatPath) {
  const Scenario valid = testing::two_body(testing::crash_car("V1"), testing::start_at(0, 0, 0, 10),
                                           testing::crash_car("V2"), testing::start_at(6, 0, 0, 0));
  EXPECT_TRUE(none(valid.validate()));
  const auto broken = [&valid](auto edit) {
    Scenario s = valid;
    edit(s);
    return s.validate();
  };
  EXPECT_TRUE(
      only(broken([](Scenario& s) { s.simulation.dt_collision = 0; }), "simulation.dt.collision"));
  EXPECT_TRUE(only(broken([](Scenario& s) { s.start.pop_back(); }), "start",
                   "one entry per vehicle is required: 2 vehicles, 1 start states"));
  EXPECT_TRUE(only(broken([](Scenario& s) { s.vehicles[1].geometry.wheelbase = 0; }),
                   "vehicles[1].geometry.wheelbase"));
  PropertyChange change;
  change.time = kNaN;
  EXPECT_TRUE(only(broken([&](Scenario& s) { s.vehicles[0].changes = {change}; }),
                   "vehicles[0].changes[0].time"));
  EXPECT_TRUE(only(broken([](Scenario& s) { s.surface.friction = -1; }), "surface.friction"));
  EXPECT_TRUE(only(broken([](Scenario& s) { s.start[1].speed = kNaN; }), "start.V2.speed",
                   "must be finite, got nan"));
  EXPECT_TRUE(only(broken([](Scenario& s) { s.start[0].yaw_rate = kInf; }), "start.V1.yaw_rate"));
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
  EXPECT_TRUE(only(broken([](Scenario& s) {
                     s.surface.zones = {testing::half_plane_zone(-0.1, {0, 0}, {1, 0}, true)};
                   }),
                   "surface.zones[0].friction"));
  RestEvidence rest;
  rest.vehicle = 4;
  EXPECT_TRUE(
      only(broken([&](Scenario& s) { s.evidence.rest = {rest}; }), "evidence.rest[0].vehicle"));
  EXPECT_TRUE(has(broken([](Scenario& s) {
                    s.vehicles.resize(21, testing::crash_car("V"));
                    s.start.resize(21);
                  }),
                  "vehicles"));

  ImpulsiveConstraint c;
  c.vehicle = 0;
  c.other = 1;
  c.duration = 0.1;
  c.stiffness = 5e6;
  c.max_impulse = 15000;
  EXPECT_TRUE(none(broken([&c](Scenario& s) { s.constraints = {c}; })));
  ImpulsiveConstraint same = c;
  same.other = 0;
  EXPECT_TRUE(only(broken([&](Scenario& s) {
                     s.constraints = {c, same};
                   }),
                   "constraints[1].between", "needs two different vehicles"));
  ImpulsiveConstraint long_window = c;
  long_window.duration = kInf;
  EXPECT_TRUE(
      only(broken([&](Scenario& s) { s.constraints = {long_window}; }), "constraints[0].duration"));
  // Its own rules whichever vehicles it joins.
  ImpulsiveConstraint unjoined = long_window;
  unjoined.vehicle = -1;
  const std::vector<Problem> problems = broken([&](Scenario& s) { s.constraints = {unjoined}; });
  EXPECT_EQ(problems.size(), 2u) << listed(problems);
  EXPECT_TRUE(has(problems, "constraints[0].between"));
  EXPECT_TRUE(has(problems, "constraints[0].duration"));
  EXPECT_TRUE(only(broken([&](Scenario& s) {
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
                   "fit.unknowns[0].prior.sd", "must be > 0 m/s, got -1 m/s"));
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
