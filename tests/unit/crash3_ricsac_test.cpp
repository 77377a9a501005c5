// Tests of the CRASH3 / EDCRASH closed form (core/crash3.h) on the RICSAC staged tests against
// the published CRASH figures (tests/data/ricsac-public.md), and the whole analysis of a case
// (the partner's PDOF, the fallbacks, the errors, the separation from a departure). Section
// numbers refer to the design note core/physics-notes.md; in the executable of crash3_test.cpp.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "core/crash3.h"
#include "core/planar.h"
#include "tests/support/crash3_test_support.h"

namespace smacfit {
namespace {

using testing::centimetres;
using testing::make_crush;
using testing::make_vehicle;
using testing::set_stiffness;

// ---- RICSAC (ricsac-public.md: Neades 2011 App. D crush, A/B, original PDOFs) ---------------
// Headings: the Brach/Vossou frame (vehicle 1 travelling along -x) has y mirrored with respect to
// SAE; with y flipped the original PDOFs satisfy PDOF1 + psi1 = PDOF2 + psi2 + 180 exactly.
// Wheelbase and CG-to-axle distances are unknown: side offsets are then measured from the CG.

struct RicsacVehicle {
  double mass, yaw_inertia, length, width, cg_to_front;
  Side side;
  double A, B;  // N/m, N/m^2
  double crush_width, offset;
  std::vector<double> depths_cm;
  double pdof_deg, heading_deg;
};

Scenario ricsac(const RicsacVehicle& first, const RicsacVehicle& second) {
  Scenario scenario;
  int index = 0;
  for (const RicsacVehicle* r : {&first, &second}) {
    Vehicle vehicle = make_vehicle(index == 0 ? "V1" : "V2", r->mass, r->yaw_inertia, r->length,
                                   r->width, r->cg_to_front);
    set_stiffness(vehicle, r->side, r->A, r->B);
    scenario.vehicles.push_back(vehicle);
    StartState start;
    start.heading = r->heading_deg * kDegToRad;
    scenario.start.push_back(start);
    scenario.evidence.crush.push_back(make_crush(index, r->side, r->crush_width, r->offset,
                                                 centimetres(r->depths_cm),
                                                 r->pdof_deg * kDegToRad));
    ++index;
  }
  return scenario;
}

Scenario ricsac1() {
  return ricsac({2096,
                 5054,
                 5.41,
                 1.96,
                 2.51,
                 Side::Front,
                 62400,
                 230000,
                 1.17,
                 0.36,
                 {10, 14, 18, 26, 31, 38},
                 -30,
                 180},
                {1398,
                 2659,
                 4.44,
                 1.71,
                 2.12,
                 Side::Right,
                 24600,
                 460000,
                 2.88,
                 0.55,
                 {1, 30, 27, 30, 23, 10},
                 30,
                 -60});
}
Scenario ricsac3() {
  return ricsac({2244,
                 5413,
                 5.41,
                 1.96,
                 2.51,
                 Side::Front,
                 62400,
                 230000,
                 0.76,
                 0.56,
                 {5, 5, 4, 4, 5, 6},
                 0,
                 180},
                {1415,
                 2692,
                 4.44,
                 1.71,
                 2.12,
                 Side::Rear,
                 68400,
                 280000,
                 0.76,
                 0.13,
                 {17, 17, 15, 13, 10, 8},
                 170,
                 -170});
}
Scenario ricsac8() {
  return ricsac({2031,
                 4899,
                 5.41,
                 1.96,
                 2.51,
                 Side::Front,
                 62400,
                 230000,
                 1.85,
                 0.0,
                 {7, 9, 0, 0, 0, 0},
                 -30,
                 180},
                {2136,
                 5152,
                 5.41,
                 1.96,
                 2.51,
                 Side::Right,
                 25100,
                 350000,
                 2.15,
                 0.38,
                 {16, 21, 23, 15, 11, 2},
                 60,
                 -90});
}

TEST(Crash3Ricsac, Test1DamageOnlyDeltaVMatchesPublishedCrash) {
  const Crash3Result r = analyze_crash3(ricsac1());
  ASSERT_TRUE(r.ok()) << r.problems[0].to_string();
  EXPECT_EQ(r.method, Crash3Method::Damage);
  // Neades 2011 Table 5.4 / App. E: CRASH damage-only (AiDamage) with the raw RICSAC crush and
  // the original PDOFs -30/30 gives 6.2 / 9.3 m/s. The energies and the impulse follow from the
  // published crush, A, B and PDOF alone, but gamma depends on the impulse centre, whose
  // construction in AiDamage is not published, and on the geometry, of which only class
  // defaults are known here (no wheelbase or CG-to-axle distance: the Pinto's side offset is
  // taken from its CG). We therefore ask for the published answer within 15 %, not exactly
  // (this code gives about 5 % more). Both are well above the measured 5.27 / 6.62 m/s: the raw
  // Pinto crush is known to be too deep (Neades Tables 5.6-5.7 suggest 10 cm less).
  EXPECT_NEAR(*r.vehicles[0].delta_v, 6.2, 0.15 * 6.2);
  EXPECT_NEAR(*r.vehicles[1].delta_v, 9.3, 0.15 * 9.3);
  // Equal and opposite impulse, and the Pinto's 60 deg obliquity is capped.
  EXPECT_NEAR(2096 * *r.vehicles[0].delta_v, 1398 * *r.vehicles[1].delta_v, 1e-6);
  EXPECT_TRUE(r.damage[1].energy_factor_capped);
  EXPECT_NEAR(r.damage[0].energy_factor, 4.0 / 3.0, 1e-12);
  // Plausible magnitudes where no published figure exists: a few tens of kJ each.
  EXPECT_GT(r.damage[0].crush_energy, 20e3);
  EXPECT_LT(r.damage[0].crush_energy, 100e3);
  EXPECT_GT(r.damage[1].crush_energy, 50e3);
  EXPECT_LT(r.damage[1].crush_energy, 200e3);
  EXPECT_GT(r.damage[0].gamma, 0.3);
  EXPECT_LT(r.damage[0].gamma, 1.0);
  // Newton's third law: the raw crush forces differ by far more than 100 % (Neades: 363 %).
  bool force_warning = false;
  for (const auto& w : r.warnings) force_warning |= w.name == "force";
  EXPECT_TRUE(force_warning);
  // The original PDOFs are consistent with the headings.
  bool relation_checked = false;
  for (const auto& c : r.checks) {
    if (c.name == "pdof_relation") {
      relation_checked = true;
      EXPECT_TRUE(c.passed) << c.deviation * kRadToDeg << " deg";
    }
  }
  EXPECT_TRUE(relation_checked);
}

TEST(Crash3Ricsac, Test1MomentumFromMeasuredSeparation) {
  // Vossou 2018 Table 1 separation velocities, y mirrored into SAE; yaw rate sign flips too.
  std::vector<SeparationVelocity> separation = {{Vec2(-3.76, -2.41), 1.57},
                                                {Vec2(-2.07, -5.17), 0.0}};
  const Crash3Result r = analyze_crash3(ricsac1(), separation);
  ASSERT_TRUE(r.ok());
  ASSERT_EQ(r.method, Crash3Method::Momentum);
  // Measured impact speeds 8.8 / 8.8 m/s (Neades Table 7.1); the momentum balance of the
  // tabulated velocities is not exact (tire forces, measurement), so only within 20 %.
  EXPECT_NEAR(*r.vehicles[0].impact_speed, 8.8, 0.2 * 8.8);
  EXPECT_NEAR(*r.vehicles[1].impact_speed, 8.8, 0.2 * 8.8);
  // Damage vs momentum checks exist for both vehicles; the raw-crush damage delta-V is too high.
  int delta_v_checks = 0;
  for (const auto& c : r.checks) delta_v_checks += c.name == "delta_v";
  EXPECT_EQ(delta_v_checks, 2);
  ASSERT_TRUE(r.kinetic_energy_loss.has_value());
  EXPECT_GT(*r.kinetic_energy_loss, 0.0);
  for (const auto& w : r.warnings) {
    EXPECT_FALSE(w.passed) << w.name;
    EXPECT_NE(w.dimension, Dimension::Dimensionless) << w.name;
  }
}

TEST(Crash3Ricsac, Tests3And8DamageOnlyMatchPublishedCrash) {
  // Same source and tolerance as test 1: Neades 2011 Table 5.4 / App. E, AiDamage with the raw
  // crush and original PDOFs: test 3 (10 deg front-to-rear) 2.79 / 4.43 m/s, test 8 (90 deg
  // front-to-side) 4.84 / 4.60 m/s.
  const Crash3Result r3 = analyze_crash3(ricsac3());
  ASSERT_TRUE(r3.ok()) << r3.problems[0].to_string();
  EXPECT_NEAR(*r3.vehicles[0].delta_v, 2.79, 0.15 * 2.79);
  EXPECT_NEAR(*r3.vehicles[1].delta_v, 4.43, 0.15 * 4.43);
  // Neades Tables 5.6-5.7 give the raw-crush partner-force mismatch of test 3 as 47 %: the same
  // |F1 - F2| / min(F1, F2) with F = sum w (A + B Cavg) / cos(alpha) (D3).
  bool force_checked = false;
  for (const auto& c : r3.checks) {
    if (c.name != "force") continue;
    force_checked = true;
    EXPECT_NEAR(c.deviation, 0.47, 0.01) << c.value << " N vs " << c.reference << " N";
    EXPECT_TRUE(c.passed);
  }
  EXPECT_TRUE(force_checked);

  const Crash3Result r8 = analyze_crash3(ricsac8());
  ASSERT_TRUE(r8.ok()) << r8.problems[0].to_string();
  EXPECT_NEAR(*r8.vehicles[0].delta_v, 4.84, 0.15 * 4.84);
  EXPECT_NEAR(*r8.vehicles[1].delta_v, 4.60, 0.15 * 4.60);
}

// ---- Whole-case behaviour -------------------------------------------------------------------

TEST(Crash3Analysis, PartnerPdofFromThirdLawAndUndamagedPartner) {
  Scenario scenario = ricsac1();
  scenario.evidence.crush[1].pdof.reset();
  const Crash3Result r = analyze_crash3(scenario);
  ASSERT_TRUE(r.ok());
  EXPECT_EQ(r.damage[1].pdof_source, PdofSource::FromPartner);
  EXPECT_NEAR(r.damage[1].pdof, 30 * kDegToRad, 1e-12);

  // Only vehicle 1 measured: vehicle 2 absorbs nothing and is taken as central.
  scenario.evidence.crush.pop_back();
  const Crash3Result one = analyze_crash3(scenario);
  ASSERT_TRUE(one.ok());
  EXPECT_EQ(one.method, Crash3Method::Damage);
  EXPECT_NEAR(one.vehicles[1].crush_energy, 0.0, 0.0);
  EXPECT_NEAR(*one.vehicles[1].pdof, 30 * kDegToRad, 1e-12);
  EXPECT_FALSE(one.notes.empty());
}

TEST(Crash3Analysis, CollinearFallsBackToDamageWithSeparation) {
  // RICSAC 3 is a 10 deg front-to-rear: momentum is singular; the impact speeds come from the
  // separation velocity minus the damage delta-V.
  std::vector<SeparationVelocity> separation = {{Vec2(-5.34, 0.32), std::nullopt},
                                                {Vec2(-6.73, -1.14), std::nullopt}};
  const Crash3Result r = analyze_crash3(ricsac3(), separation);
  ASSERT_TRUE(r.ok());
  ASSERT_TRUE(r.momentum.has_value());
  EXPECT_TRUE(r.momentum->singular);
  EXPECT_EQ(r.method, Crash3Method::Damage);
  ASSERT_TRUE(r.vehicles[0].impact_speed.has_value());
  const Vec2 dv_earth = Rotation(kPi).apply(*r.vehicles[0].delta_v_damage_vehicle);
  EXPECT_NEAR((*r.vehicles[0].impact_velocity - (separation[0].velocity - dv_earth)).norm(), 0.0,
              1e-12);
}

TEST(Crash3Analysis, ErrorsNameTheEvidenceItem) {
  Scenario scenario = ricsac1();
  scenario.evidence.crush[1].pdof = -90 * kDegToRad;  // from the left, on the right side
  const Crash3Result r = analyze_crash3(scenario);
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.problems[0].field, "evidence.crush[1]") << r.problems[0].message;
  EXPECT_FALSE(r.vehicles[0].delta_v.has_value());
  EXPECT_EQ(r.method, Crash3Method::None);
}

TEST(Crash3Analysis, SeparationFromDeparture) {
  Scenario scenario = ricsac1();
  EXPECT_FALSE(separation_from_departure(scenario).has_value());
  scenario.evidence.departure = {{0, 17 * kDegToRad, 4.5, std::nullopt},
                                 {1, 67 * kDegToRad, std::nullopt, std::nullopt}};
  EXPECT_FALSE(separation_from_departure(scenario).has_value());  // V2 speed missing
  scenario.evidence.departure[1].speed = 5.6;
  scenario.evidence.departure[1].yaw_rate = 0.2;
  const auto separation = separation_from_departure(scenario);
  ASSERT_TRUE(separation.has_value());
  EXPECT_NEAR((*separation)[0].velocity.x(), 4.5 * std::cos(17 * kDegToRad), 1e-12);
  EXPECT_NEAR((*separation)[1].velocity.y(), 5.6 * std::sin(67 * kDegToRad), 1e-12);
  EXPECT_NEAR(*(*separation)[1].yaw_rate, 0.2, 0.0);
}

}  // namespace
}  // namespace smacfit
