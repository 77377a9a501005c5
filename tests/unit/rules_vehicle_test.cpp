// The rules of a vehicle's inputs (core/rules_vehicle.cpp), struct by struct: time tables,
// geometry, tires, structure, controls, property changes, steering, weight transfer, the trailer
// and the vehicle, which prefixes its parts' paths; in the executable of rules_test.cpp.
// Each rule, broken alone, gives one problem naming its field by the case format's path relative
// to the struct; a valid value passes. The checks the three files share:
// tests/support/rules_test_support.h.
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "core/problem.h"
#include "core/scenario.h"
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

}  // namespace
}  // namespace smacfit
