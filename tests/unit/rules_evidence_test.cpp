// The rules of the evidence (core/rules_evidence.cpp): every item refers to a vehicle the case
// has (a moving one where it must), and each item's own values at its index; in the executable
// of rules_test.cpp.
// Each rule, broken alone, gives one problem naming its field by the case format's path relative
// to the struct; a valid value passes. The checks the three files share:
// tests/support/rules_test_support.h.
#include <gtest/gtest.h>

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
using testing::none;
using testing::only;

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

// A case's every sigma is at least a millionth of its SI unit (limits::kMinSigma): one > 0 but
// smaller (5e-324) passed `check` and made every residual of the fit overflow, unlocated. A run's
// need only be > 0.
TEST(EvidenceRules, ACasesSigmasAreAtLeastAMillionthOfTheirUnit) {
  const std::vector<Vehicle> vehicles = {testing::crash_car("V1")};
  Evidence valid;
  valid.rest = {RestEvidence{}};
  valid.marks = {MarkEvidence{0, static_cast<int>(Wheel::RR), {Vec2(0, 0)}, 0.2}};
  CrushEvidence profile;
  profile.width = 1.2;
  profile.depths = {0.1, 0.2};
  valid.crush = {profile};
  valid.departure = {DepartureEvidence{}};
  valid.delta_v = {ScalarEvidence{0, 5.0, 1.0}};
  valid.edr = {EdrEvidence{}};
  EXPECT_TRUE(none(valid.validate(vehicles, RuleSet::Case)));
  struct Sigma {
    double* (*at)(Evidence&);
    const char* field;
    const char* requirement;
  };
  const Sigma sigmas[] = {
      {[](Evidence& e) { return &e.rest[0].sigma_position; }, "rest[0].sigma.position",
       "must be >= 1e-06 m, a millionth of the SI unit: no measurement is finer, got "},
      {[](Evidence& e) { return &e.rest[0].sigma_heading; }, "rest[0].sigma.heading",
       "must be >= 5.72958e-05 deg (1e-06 rad), a millionth of the SI unit"},
      {[](Evidence& e) { return &e.marks[0].sigma; }, "marks[0].sigma", "must be >= 1e-06 m"},
      {[](Evidence& e) { return &e.crush[0].sigma; }, "crush[0].sigma", "must be >= 1e-06 m"},
      {[](Evidence& e) { return &e.departure[0].sigma_direction; }, "departure[0].sigma.direction",
       "must be >= 5.72958e-05 deg (1e-06 rad)"},
      {[](Evidence& e) { return &e.departure[0].sigma_speed; }, "departure[0].sigma.speed",
       "must be >= 1e-06 m/s"},
      {[](Evidence& e) { return &e.departure[0].sigma_yaw_rate; }, "departure[0].sigma.yaw_rate",
       "must be >= 5.72958e-05 deg/s (1e-06 rad/s)"},
      {[](Evidence& e) { return &e.delta_v[0].sigma; }, "delta_v[0].sigma", "must be >= 1e-06 m/s"},
      {[](Evidence& e) { return &e.edr[0].speed_sigma; }, "edr[0].sigma.speed",
       "must be >= 1e-06 m/s"},
      {[](Evidence& e) { return &e.edr[0].speed_scale_sd; }, "edr[0].sigma.speed_scale",
       "must be >= 1e-06, a millionth"},
      {[](Evidence& e) { return &e.edr[0].delta_v_sigma_floor; }, "edr[0].delta_v.sigma.floor",
       "must be >= 1e-06 m/s"},
  };
  for (const Sigma& sigma : sigmas) {
    for (const double tiny : {5e-324, 1e-320, 9.9e-7}) {
      Evidence e = valid;
      *sigma.at(e) = tiny;
      EXPECT_TRUE(none(e.validate(vehicles))) << sigma.field << " = " << tiny;
      EXPECT_TRUE(only(e.validate(vehicles, RuleSet::Case), sigma.field, sigma.requirement))
          << tiny;
    }
    Evidence e = valid;
    *sigma.at(e) = 1e-6;
    EXPECT_TRUE(none(e.validate(vehicles, RuleSet::Case))) << sigma.field;
    *sigma.at(e) = 0;
    EXPECT_TRUE(only(e.validate(vehicles, RuleSet::Case), sigma.field, sigma.requirement));
    *sigma.at(e) = kNaN;
    EXPECT_TRUE(only(e.validate(vehicles, RuleSet::Case), sigma.field, "must be finite"));
  }
}

// A case's crush profile fits its vehicle: a width at most the damaged side's length and a
// tenth more, its centre on that side (a tenth beyond an end at most), each depth less than the
// vehicle across that side. A 20 m crush of a 1.8 m front, a damage centre 50 m off the car and
// a depth past the whole car all passed. crash_car: length 4.6 m, width 1.8 m, CG 2.1 m behind
// the front, the wheelbase midpoint 0.15 m behind the CG (a = 1.2 m, wheelbase 2.7 m).
TEST(EvidenceRules, ACasesCrushProfileFitsItsVehicle) {
  const std::vector<Vehicle> vehicles = {testing::crash_car("V1")};
  Evidence front;
  CrushEvidence profile;
  profile.side = Side::Front;
  profile.width = 1.97;  // within the front's 1.8 m and a tenth
  profile.offset = 0.0;
  profile.depths = {0.1, 0.5, 1.5};
  front.crush = {profile};
  EXPECT_TRUE(none(front.validate(vehicles, RuleSet::Case)));
  const auto broken = [&](Side side, auto edit) {
    Evidence e = front;
    e.crush[0].side = side;
    edit(e.crush[0]);
    return e.validate(vehicles, RuleSet::Case);
  };
  EXPECT_TRUE(only(broken(Side::Front, [](CrushEvidence& c) { c.width = 20; }), "crush[0].width",
                   "must be at most 1.98 m, the length of V1's front (1.8 m) and a tenth more"));
  EXPECT_TRUE(only(broken(Side::Rear, [](CrushEvidence& c) { c.width = 2.0; }), "crush[0].width",
                   "the length of V1's rear (1.8 m)"));
  EXPECT_TRUE(none(broken(Side::Left, [](CrushEvidence& c) { c.width = 5.05; })));
  EXPECT_TRUE(only(broken(Side::Left, [](CrushEvidence& c) { c.width = 5.1; }), "crush[0].width",
                   "must be at most 5.06 m, the length of V1's left side (4.6 m)"));
  // The centre: front and rear across the width (|y| <= 0.9 + 0.18 m); a side along the length
  // from the wheelbase midpoint (x from -2.5 - 0.46 to 2.1 + 0.46 m from the CG).
  EXPECT_TRUE(none(broken(Side::Front, [](CrushEvidence& c) { c.offset = -1.07; })));
  EXPECT_TRUE(only(broken(Side::Front, [](CrushEvidence& c) { c.offset = 50; }), "crush[0].offset",
                   "must put the damage centre on V1's front, at most a tenth of its length "
                   "beyond either end: between -1.08 m and 1.08 m, got 50 m"));
  EXPECT_TRUE(none(broken(Side::Right, [](CrushEvidence& c) { c.offset = 2.7; })));
  EXPECT_TRUE(only(broken(Side::Right, [](CrushEvidence& c) { c.offset = 2.72; }),
                   "crush[0].offset", "between -2.81 m and 2.71 m"));
  // Depths: less than the length behind the front or the rear, the width behind a side.
  EXPECT_TRUE(only(broken(Side::Front, [](CrushEvidence& c) { c.depths[2] = 4.6; }),
                   "crush[0].depths[2]",
                   "must be less than V1's length, 4.6 m (the vehicle across V1's front), got "
                   "4.6 m"));
  EXPECT_TRUE(none(broken(Side::Front, [](CrushEvidence& c) { c.depths[2] = 4.5; })));
  EXPECT_TRUE(only(broken(Side::Left, [](CrushEvidence& c) { c.depths[2] = 1.8; }),
                   "crush[0].depths[2]",
                   "must be less than V1's width, 1.8 m (the vehicle across V1's left side)"));
  // A value past its own limit is told once, by that limit; a run's profile is not judged.
  EXPECT_TRUE(only(broken(Side::Front, [](CrushEvidence& c) { c.depths[2] = 11; }),
                   "crush[0].depths[2]", "must be <= 10 m"));
  EXPECT_TRUE(only(broken(Side::Front, [](CrushEvidence& c) { c.width = 150; }), "crush[0].width",
                   "must be between 0.01 m and 100 m"));
  Evidence run = front;
  run.crush[0].width = 20;
  run.crush[0].offset = 50;
  EXPECT_TRUE(none(run.validate(vehicles)));
}

}  // namespace
}  // namespace smacfit
