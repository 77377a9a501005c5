// The engine's warnings as counted kinds (core/warning.h) and their text at the edge
// (tools/report/warning_text.h): what a run records, how repeats are counted, and that the text is
// the one the engine used to write itself. The same for the CRASH3 consistency checks
// (core/crash3.h): in SI the text core/crash3.cpp wrote, in US units mph, ft-lb and lbf, SI beside.
#include "core/warning.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <sstream>
#include <string>
#include <vector>

#include "core/simulate.h"
#include "tests/support/physics_test_support.h"
#include "tests/support/test_scenarios.h"
#include "tools/report/warning_text.h"

namespace smacfit {
namespace {

// Locking the tractor's rear wheels in a turn jackknifes the combination (as
// tests/physics/extensions_test.cpp, StopsHoldAJackknifeAndItIsFlagged).
Scenario jackknife_scenario() {
  Vehicle truck = testing::tractor_semitrailer();
  testing::steer_constant(&truck, 3.0 * kDegToRad);
  testing::brake_wheels(&truck, {Wheel::LR, Wheel::RR}, 1.0);
  truck.trailer->jackknife_angle = 45.0 * kDegToRad;
  return testing::single_vehicle(truck, 22.0);
}

TEST(Warnings, AJackknifeIsOneWarningOfItsKindOnTheTractorAtItsTime) {
  const Scenario scenario = jackknife_scenario();
  const SimulationResult result = testing::run_ok(scenario);
  ASSERT_EQ(result.trailers.size(), 1u);
  ASSERT_TRUE(result.trailers[0].jackknifed);
  EXPECT_EQ(result.warnings.count(WarningKind::Jackknife), 1);
  EXPECT_EQ(result.warnings.count(WarningKind::ContactAtEnd), 0);
  const auto jackknife =
      std::find_if(result.warnings.kept.begin(), result.warnings.kept.end(),
                   [](const Warning& w) { return w.kind == WarningKind::Jackknife; });
  ASSERT_NE(jackknife, result.warnings.kept.end());
  EXPECT_EQ(jackknife->body, 0);  // the tractor
  EXPECT_EQ(jackknife->time, result.trailers[0].jackknife_time);
  EXPECT_GT(jackknife->time, 0.0);
  EXPECT_EQ(jackknife->articulation_limit, 45.0 * kDegToRad);
  EXPECT_GT(std::abs(jackknife->articulation), jackknife->articulation_limit);

  // The text the engine wrote before warnings were kinds (core/joint_step.cpp, track_articulation).
  std::ostringstream old_text;
  old_text << scenario.vehicles[0].id << ": jackknife at t = " << jackknife->time
           << " s (articulation " << jackknife->articulation * kRadToDeg
           << " deg beyond the limit of " << jackknife->articulation_limit * kRadToDeg
           << " deg); tractor-trailer contact is not modelled";
  EXPECT_EQ(warning_text(*jackknife, scenario), old_text.str());
}

TEST(Warnings, TheTextOfEachKind) {
  const Scenario scenario = jackknife_scenario();
  Warning jackknife;
  jackknife.kind = WarningKind::Jackknife;
  jackknife.body = 0;
  jackknife.time = 1.2345;
  jackknife.articulation = -0.8;
  jackknife.articulation_limit = 45.0 * kDegToRad;
  EXPECT_EQ(warning_text(jackknife, scenario),
            "T1: jackknife at t = 1.2345 s (articulation -45.8366 deg beyond the limit of 45 "
            "deg); tractor-trailer contact is not modelled");

  Warning from_crash3;
  from_crash3.kind = WarningKind::StiffnessFromCrash3;
  from_crash3.body = 1;  // the trailer, the body after the vehicles
  from_crash3.side = static_cast<int>(Side::Rear);
  from_crash3.stiffness = 1000070.4;
  from_crash3.crush_depth = 0.25;
  EXPECT_EQ(warning_text(from_crash3, scenario),
            "T1 trailer rear: Kv = 1.00007e+06 N/m^2 derived from CRASH3 A, B by equal energy "
            "at a crush of 0.25 m");

  Warning from_mean;
  from_mean.kind = WarningKind::StiffnessFromMean;
  from_mean.body = 0;
  from_mean.side = static_cast<int>(Side::Left);
  from_mean.stiffness = 838960.0;
  EXPECT_EQ(warning_text(from_mean, scenario),
            "T1 left: no stiffness given; uses the mean Kv of the given sides, 838960 N/m^2");

  Warning contact_at_end;
  contact_at_end.kind = WarningKind::ContactAtEnd;
  contact_at_end.time = 5.0;
  EXPECT_EQ(warning_text(contact_at_end, scenario),
            "the vehicles were still in contact at the end of the run");
}

// Two vehicles named as a CRASH3 analysis names them.
Scenario two_vehicles() {
  Scenario scenario;
  scenario.vehicles.resize(2);
  scenario.vehicles[0].id = "V1";
  scenario.vehicles[1].id = "V2";
  return scenario;
}

TEST(Warnings, TheTextOfEachConsistencyCheckInSi) {
  const Scenario scenario = two_vehicles();
  // The texts core/crash3.cpp wrote before the checks were data (tests/golden/ keeps them too).
  EXPECT_EQ(consistency_check_text(check_delta_v(1, 6.0, 5.0, 0.10), scenario),
            "V2: damage delta-V 6.00 m/s vs momentum 5.00 m/s: +20.0 % (limit +-10 %)");
  EXPECT_EQ(consistency_check_text(
                check_pdof(0, -30 * kDegToRad, -17.4 * kDegToRad, 10 * kDegToRad), scenario),
            "V1: damage PDOF -30.0 deg vs momentum -17.4 deg: -12.6 deg (limit +-10 deg)");
  EXPECT_EQ(consistency_check_text(check_energy(150e3, 90e3, 0.5), scenario),
            "crush energy 150.0 kJ vs kinetic-energy loss 90.0 kJ: +66.7 % (limit +-50 %)");
  EXPECT_EQ(consistency_check_text(check_energy(150e3, 0.0, 0.5), scenario),
            "crush energy 150.0 kJ vs kinetic-energy loss 0.0 kJ: no loss (limit +-50 %)");
  EXPECT_EQ(consistency_check_text(check_forces(300e3, 100e3, 1.0), scenario),
            "crush forces 300.0 kN and 100.0 kN differ by 200 % of the smaller (limit 100 %)");
  EXPECT_EQ(consistency_check_text(check_pdof_relation(-30 * kDegToRad, kPi, 50 * kDegToRad,
                                                       -60 * kDegToRad, 10 * kDegToRad),
                                   scenario),
            "PDOF1 + heading1 = 150.0 deg, PDOF2 + heading2 + 180 = 170.0 deg: -20.0 deg "
            "(limit +-10 deg)");
}

TEST(Warnings, TheTextOfEachConsistencyCheckInUsUnits) {
  const Scenario scenario = two_vehicles();
  const UnitSystem us = UnitSystem::Us;
  EXPECT_EQ(consistency_check_text(check_delta_v(1, 6.0, 5.0, 0.10), scenario, us),
            "V2: damage delta-V 13.42 mph [6.00 m/s] vs momentum 11.18 mph [5.00 m/s]: +20.0 % "
            "(limit +-10 %)");
  EXPECT_EQ(consistency_check_text(check_energy(150e3, 90e3, 0.5), scenario, us),
            "crush energy 110634 ft-lb [150.0 kJ] vs kinetic-energy loss 66381 ft-lb [90.0 kJ]: "
            "+66.7 % (limit +-50 %)");
  EXPECT_EQ(consistency_check_text(check_forces(300e3, 100e3, 1.0), scenario, us),
            "crush forces 67443 lbf [300.0 kN] and 22481 lbf [100.0 kN] differ by 200 % of the "
            "smaller (limit 100 %)");
  // Angles are degrees in both systems.
  const ConsistencyCheck pdof = check_pdof(0, -30 * kDegToRad, -17.4 * kDegToRad, 10 * kDegToRad);
  EXPECT_EQ(consistency_check_text(pdof, scenario, us), consistency_check_text(pdof, scenario));

  // The failed ones, in order, as the reports list them.
  Crash3Result result;
  result.warnings = {check_delta_v(0, 6.0, 5.0, 0.10), check_forces(300e3, 100e3, 1.0)};
  const std::vector<std::string> texts = consistency_warning_texts(result, scenario, us);
  ASSERT_EQ(texts.size(), 2u);
  EXPECT_EQ(texts[0].rfind("V1: damage delta-V 13.42 mph [6.00 m/s]", 0), 0u) << texts[0];
  EXPECT_EQ(texts[1].rfind("crush forces 67443 lbf", 0), 0u) << texts[1];
}

// Repeats of a kind beyond kWarningsKeptPerKind are counted, not kept: memory stays bounded
// however often a run raises one.
TEST(Warnings, RepeatsBeyondTheKeptOnesAreOnlyCounted) {
  Warnings warnings;
  Warning contact_at_end;
  contact_at_end.kind = WarningKind::ContactAtEnd;
  const long raised = 10 * static_cast<long>(kWarningsKeptPerKind);
  for (long i = 0; i < raised; ++i) {
    contact_at_end.time = static_cast<double>(i);
    warnings.add(contact_at_end);
  }
  Warning jackknife;
  jackknife.kind = WarningKind::Jackknife;
  warnings.add(jackknife);
  EXPECT_EQ(warnings.count(WarningKind::ContactAtEnd), raised);
  EXPECT_EQ(warnings.count(WarningKind::Jackknife), 1);
  EXPECT_EQ(warnings.count(WarningKind::StiffnessFromMean), 0);
  ASSERT_EQ(warnings.kept.size(), kWarningsKeptPerKind + 1);
  EXPECT_EQ(warnings.kept.front().time, 0.0);  // the first ones are kept, in order
  EXPECT_EQ(warnings.kept[kWarningsKeptPerKind - 1].time,
            static_cast<double>(kWarningsKeptPerKind - 1));
  EXPECT_EQ(warnings.kept.back().kind, WarningKind::Jackknife);
}

}  // namespace
}  // namespace smacfit
