// Tests of the CRASH3 / EDCRASH closed form (core/crash3.h), the damage analysis: crush energy,
// PDOF, stiffness from a barrier test, delta-V and the impulse centre. Section numbers refer to
// the design note core/physics-notes.md. Beside it, in the same executable: speeds from
// momentum and the spin-out seed (crash3_momentum_test.cpp), and the RICSAC staged tests with
// the whole analysis of a case (crash3_ricsac_test.cpp; data: tests/data/ricsac-public.md).
#include "core/crash3.h"

#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "core/planar.h"
#include "core/stiffness.h"
#include "tests/support/crash3_test_support.h"

namespace smacfit {
namespace {

using testing::centimetres;
using testing::make_crush;
using testing::make_vehicle;
using testing::set_stiffness;

// Exact unit definitions.
constexpr double kInch = 0.0254;                                     // m
constexpr double kPoundForce = 4.4482216152605;                      // N
constexpr double kMph = 0.44704;                                     // m/s
constexpr double kLbfPerInch = kPoundForce / kInch;                  // N/m
constexpr double kLbfPerSquareInch = kPoundForce / (kInch * kInch);  // N/m^2
// SMAC's g = 386.4 in/s^2 (design note 0.1), used by the G6 figures for m = W/g.
constexpr double kSmacGravity = 386.4 * kInch;  // m/s^2

// A mid-size car with a front stiffness of the order of the RICSAC Chevelle's (624 N/cm, 23
// N/cm^2).
Vehicle test_car() {
  Vehicle car = make_vehicle("car", 1500.0, 2500.0, 4.6, 1.8, 2.2);
  car.geometry.wheelbase = 2.7;
  car.geometry.cg_to_front_axle = 1.2;
  for (Side side : {Side::Front, Side::Rear, Side::Left, Side::Right}) {
    set_stiffness(car, side, 62400.0, 230000.0);
  }
  return car;
}

// ---- Crush energy (D2) ----------------------------------------------------------------------

TEST(Crash3Energy, UniformProfileEqualsWidthTimesEnergyPerWidth) {
  const Vehicle car = test_car();
  const Crash3Stiffness s{62400.0, 230000.0};
  const double crush = 0.25;
  const double width = 1.5;
  for (std::size_t n : {2u, 4u, 6u}) {
    const CrushEvidence evidence =
        make_crush(0, Side::Front, width, 0.0, std::vector<double>(n, crush), 0.0);
    const DamageAnalysis d = analyze_damage(evidence, car, 0);
    ASSERT_TRUE(d.ok());
    const double expected = width * (s.A * crush + s.B * crush * crush / 2.0 + s.G());
    EXPECT_NEAR(d.crush_energy, expected, 1e-9 * expected) << "n = " << n;
    EXPECT_NEAR(d.crush_energy, width * energy_per_width(s, crush), 1e-9 * expected);
    EXPECT_EQ(d.zones.size(), n - 1);
    EXPECT_NEAR(d.average_crush, crush, 1e-15);
    EXPECT_DOUBLE_EQ(d.energy_factor, 1.0);
  }
}

TEST(Crash3Energy, SixPointFormulaEqualsZoneFormula) {
  const Vehicle car = test_car();
  const double A = 62400.0;
  const double B = 230000.0;
  const double G = A * A / (2.0 * B);
  const std::vector<double> c = centimetres({10, 14, 18, 26, 31, 38});
  const double L = 1.17;
  const DamageAnalysis d = analyze_damage(make_crush(0, Side::Front, L, 0.36, c, 0.0), car, 0);
  ASSERT_TRUE(d.ok());
  // The familiar CRASH3 six-point formula (D2), written out independently.
  const double linear = c[0] + 2 * c[1] + 2 * c[2] + 2 * c[3] + 2 * c[4] + c[5];
  const double squares = c[0] * c[0] + 2 * c[1] * c[1] + 2 * c[2] * c[2] + 2 * c[3] * c[3] +
                         2 * c[4] * c[4] + c[5] * c[5] + c[0] * c[1] + c[1] * c[2] + c[2] * c[3] +
                         c[3] * c[4] + c[4] * c[5];
  const double six_point = (L / 5.0) * (A / 2.0 * linear + B / 6.0 * squares + 5.0 * G);
  EXPECT_NEAR(d.crush_energy, six_point, 1e-9 * six_point);
  // Average crush of six points: (C1 + 2C2 + ... + 2C5 + C6) / 10.
  EXPECT_NEAR(d.average_crush, linear / 10.0, 1e-15);
}

TEST(Crash3Energy, ObliqueFactorAndItsCapAtTwo) {
  const Vehicle car = test_car();
  const std::vector<double> depths = centimetres({20, 25, 30, 25});
  struct Case {
    Side side;
    double pdof_deg;
    double alpha_deg;
  };
  for (const Case& c :
       {Case{Side::Front, 30, 30}, Case{Side::Front, -45, -45}, Case{Side::Front, 60, 60},
        Case{Side::Right, 120, 30}, Case{Side::Left, -150, -60}, Case{Side::Rear, -170, 10}}) {
    const DamageAnalysis d =
        analyze_damage(make_crush(0, c.side, 1.2, 0.0, depths, c.pdof_deg * kDegToRad), car, 0);
    ASSERT_TRUE(d.ok());
    const double alpha = c.alpha_deg * kDegToRad;
    EXPECT_NEAR(d.alpha, alpha, 1e-12);
    const double factor = std::min(1.0 + std::tan(alpha) * std::tan(alpha), 2.0);
    EXPECT_NEAR(d.energy_factor, factor, 1e-12) << c.pdof_deg;
    EXPECT_EQ(d.energy_factor_capped, std::abs(c.alpha_deg) > 45.0);
    EXPECT_NEAR(d.crush_energy, factor * d.zone_energy, 1e-9 * d.crush_energy);
    EXPECT_NEAR(d.crush_force, d.normal_force / std::cos(alpha), 1e-9 * d.crush_force);
  }
  // 30 deg: 1 + tan^2 = 4/3 exactly; 60 deg would be 4, capped at 2.
  const DamageAnalysis thirty =
      analyze_damage(make_crush(0, Side::Front, 1.2, 0.0, depths, 30 * kDegToRad), car, 0);
  EXPECT_NEAR(thirty.energy_factor, 4.0 / 3.0, 1e-12);
}

TEST(Crash3Energy, ZoneStiffnessSumsZoneEnergies) {
  const Vehicle car = test_car();
  const std::vector<double> depths = centimetres({5, 12, 20, 9});
  CrushEvidence evidence = make_crush(0, Side::Front, 1.5, 0.1, depths, 0.0);
  evidence.zone_stiffness = {{98000.0, 2.0e6}, {40000.0, 300000.0}, {62400.0, 230000.0}};
  const DamageAnalysis d = analyze_damage(evidence, car, 0);
  ASSERT_TRUE(d.ok());
  ASSERT_EQ(d.zones.size(), 3u);
  double sum = 0;
  for (std::size_t j = 0; j < 3; ++j) {
    // Each zone alone: a two-station profile of width w with that zone's A, B (and its own G).
    Vehicle single = test_car();
    set_stiffness(single, Side::Front, evidence.zone_stiffness[j].A, evidence.zone_stiffness[j].B);
    const DamageAnalysis zone = analyze_damage(
        make_crush(0, Side::Front, 0.5, 0.0, {depths[j], depths[j + 1]}, 0.0), single, 0);
    ASSERT_TRUE(zone.ok());
    EXPECT_NEAR(d.zones[j].energy, zone.crush_energy, 1e-9 * zone.crush_energy);
    EXPECT_NEAR(d.zones[j].G, evidence.zone_stiffness[j].G(), 1e-9);
    sum += zone.crush_energy;
  }
  EXPECT_NEAR(d.crush_energy, sum, 1e-9 * sum);
  // With the vehicle's single front stiffness instead, the energy differs.
  const DamageAnalysis uniform =
      analyze_damage(make_crush(0, Side::Front, 1.5, 0.1, depths, 0.0), car, 0);
  EXPECT_GT(std::abs(uniform.crush_energy - d.crush_energy), 0.01 * d.crush_energy);
}

// ---- Errors and PDOF estimate ---------------------------------------------------------------

TEST(Crash3Errors, MissingStiffnessAndPdofOffTheSide) {
  Vehicle car = test_car();
  car.structure->crash3[static_cast<std::size_t>(Side::Rear)].reset();
  const DamageAnalysis no_ab =
      analyze_damage(make_crush(0, Side::Rear, 1.0, 0.0, {0.1, 0.1}, kPi), car, 2);
  ASSERT_FALSE(no_ab.ok());
  EXPECT_EQ(no_ab.problems[0].field, "evidence.crush[2]");
  EXPECT_NE(no_ab.problems[0].message.find("rear"), std::string::npos) << no_ab.problems[0].message;

  const DamageAnalysis backwards =
      analyze_damage(make_crush(0, Side::Front, 1.0, 0.0, {0.1, 0.1}, 120 * kDegToRad), car, 0);
  ASSERT_FALSE(backwards.ok());
  EXPECT_EQ(backwards.problems[0].field, "evidence.crush[0]");
  EXPECT_NE(backwards.problems[0].message.find("90 deg"), std::string::npos)
      << backwards.problems[0].message;

  // A right-side crush with a force from the left cannot be.
  const DamageAnalysis wrong_side =
      analyze_damage(make_crush(0, Side::Right, 1.0, 0.0, {0.1, 0.1}, -90 * kDegToRad), car, 5);
  EXPECT_FALSE(wrong_side.ok());

  // No structure at all, and bad zone count.
  Vehicle bare = make_vehicle("bare", 1000, 1500, 4, 1.7, 2);
  bare.structure.reset();
  EXPECT_FALSE(analyze_damage(make_crush(0, Side::Front, 1.0, 0.0, {0.1, 0.1}, 0.0), bare, 0).ok());
  CrushEvidence bad_zones = make_crush(0, Side::Front, 1.0, 0.0, {0.1, 0.1, 0.2}, 0.0);
  bad_zones.zone_stiffness = {{62400.0, 230000.0}};
  EXPECT_FALSE(analyze_damage(bad_zones, car, 0).ok());
}

TEST(Crash3Pdof, EstimatedNormalToTheSideWhenNotGiven) {
  const Vehicle car = test_car();
  const DamageAnalysis d =
      analyze_damage(make_crush(0, Side::Right, 1.5, 0.0, {0.1, 0.2, 0.1}, std::nullopt), car, 0);
  ASSERT_TRUE(d.ok());
  EXPECT_TRUE(d.pdof_estimated());
  EXPECT_EQ(d.pdof_source, PdofSource::SideNormal);
  EXPECT_NEAR(d.pdof, 90 * kDegToRad, 1e-12);
  EXPECT_DOUBLE_EQ(d.energy_factor, 1.0);
  EXPECT_FALSE(d.notes.empty());
}

// ---- Stiffness from a barrier test and back (D1, B6, G6) ------------------------------------

TEST(Crash3Stiffness, BarrierTestRoundTripDesignNoteG6) {
  const double mass = 3000.0 * kPoundForce / kSmacGravity;  // W / g, kg
  const double width = 60.0 * kInch;
  const double b0 = 5.0 * kMph;
  const double b1 = 1.2 * kMph / kInch;  // 1.2 mph per inch of crush, 1/s
  const double crush = 20.0 * kInch;
  const double speed = b0 + b1 * crush;
  EXPECT_NEAR(speed, 29.0 * kMph, 1e-12);
  const BarrierTestStiffness t = stiffness_from_barrier_test(mass, speed, crush, width, b0);
  ASSERT_TRUE(t.ok());
  EXPECT_NEAR(t.speed_per_crush, b1, 1e-12 * b1);
  EXPECT_NEAR(t.stiffness.A / kLbfPerInch, 240.50, 0.01);
  EXPECT_NEAR(t.stiffness.B / kLbfPerSquareInch, 57.719, 0.001);
  EXPECT_NEAR(t.G / kPoundForce, 501.04, 0.01);
  EXPECT_NEAR(t.stiffness.G(), t.G, 1e-9 * t.G);  // G = A^2/(2B) = m b0^2/(2L)
  EXPECT_NEAR(t.d0, t.stiffness.A / std::sqrt(t.stiffness.B), 1e-9);
  const Crash3Stiffness back = stiffness_from_d0_d1(t.d0, t.d1);
  EXPECT_NEAR(back.A, t.stiffness.A, 1e-9 * back.A);
  EXPECT_NEAR(back.B, t.stiffness.B, 1e-9 * back.B);

  // Back: at C = 20 in the energy per width is (1/2) m V^2 / L = 16 854.8 lb, and V = 29 mph.
  const double e_per_width = energy_per_width(t.stiffness, crush);
  EXPECT_NEAR(e_per_width, 0.5 * mass * speed * speed / width, 1e-9 * e_per_width);
  EXPECT_NEAR(e_per_width / kPoundForce, 16854.8, 0.1);
  EXPECT_NEAR(energy_per_width(t.stiffness, 0.0), t.G, 1e-9 * t.G);
  EXPECT_NEAR(barrier_equivalent_speed(t.stiffness, mass, width, crush) / kMph, 29.0, 1e-9);
  EXPECT_NEAR(barrier_equivalent_speed(t.stiffness, mass, width, 0.0) / kMph, 5.0, 1e-9);

  // Energy-equivalent SMAC stiffness (B6).
  EXPECT_NEAR(energy_equivalent_kv(t.stiffness, 10 * kInch) / kLbfPerSquareInch, 115.84, 0.01);
  EXPECT_NEAR(energy_equivalent_kv(t.stiffness, 20 * kInch) / kLbfPerSquareInch, 84.27, 0.01);

  EXPECT_FALSE(stiffness_from_barrier_test(mass, b0, crush, width, b0).ok());
  EXPECT_FALSE(stiffness_from_barrier_test(mass, speed, 0.0, width, b0).ok());
}

// ---- Barrier delta-V, gamma, yaw (D3, D4, D5) -----------------------------------------------

Scenario single_vehicle(const Vehicle& vehicle, const CrushEvidence& crush) {
  Scenario scenario;
  scenario.vehicles = {vehicle};
  scenario.start = {StartState{}};
  scenario.evidence.crush = {crush};
  return scenario;
}

TEST(Crash3DeltaV, BarrierTestCrushGivesTheTestSpeedBack) {
  // Stiffness from a 48 km/h full-width test; the same uniform crush on the same car, central,
  // must give a barrier delta-V equal to the test speed (no restitution).
  const double speed = 48.0 / 3.6;
  const double width = 1.6;
  const double crush = 0.45;
  Vehicle car = test_car();
  const BarrierTestStiffness t = stiffness_from_barrier_test(car.mass, speed, crush, width, 2.2);
  ASSERT_TRUE(t.ok());
  set_stiffness(car, Side::Front, t.stiffness.A, t.stiffness.B);
  const Crash3Result r = analyze_crash3(single_vehicle(
      car, make_crush(0, Side::Front, width, 0.0, std::vector<double>(6, crush), 0.0)));
  ASSERT_TRUE(r.ok()) << r.problems[0].to_string();
  EXPECT_TRUE(r.barrier);
  EXPECT_EQ(r.method, Crash3Method::Damage);
  EXPECT_NEAR(r.damage[0].gamma, 1.0, 1e-15);  // central: the force passes through the CG
  EXPECT_NEAR(r.damage[0].moment_arm, 0.0, 1e-15);
  EXPECT_NEAR(*r.vehicles[0].delta_v, speed, 1e-9 * speed);
  EXPECT_NEAR(*r.vehicles[0].yaw_rate_change_damage, 0.0, 1e-12);
  const Vec2 components = *r.vehicles[0].delta_v_damage_vehicle;
  EXPECT_NEAR(components.x(), -speed, 1e-9);  // force from ahead: speed lost along x
  EXPECT_NEAR(components.y(), 0.0, 1e-12);
}

TEST(Crash3DeltaV, OffsetBarrierImpactUsesGamma) {
  const Vehicle car = test_car();
  const CrushEvidence crush =
      make_crush(0, Side::Front, 0.8, 0.5, centimetres({10, 20, 30, 40}), -20 * kDegToRad);
  const Crash3Result r = analyze_crash3(single_vehicle(car, crush));
  ASSERT_TRUE(r.ok());
  const DamageAnalysis& d = r.damage[0];
  const double k2 = car.yaw_inertia / car.mass;
  EXPECT_NEAR(d.radius_of_gyration_sq, k2, 1e-12);
  EXPECT_NEAR(d.gamma, k2 / (k2 + d.moment_arm * d.moment_arm), 1e-12);
  EXPECT_LT(d.gamma, 0.9);
  EXPECT_NEAR(
      d.moment_arm,
      std::abs(d.impulse_centre.x() * std::sin(d.pdof) - d.impulse_centre.y() * std::cos(d.pdof)),
      1e-12);  // |r_c x u_PDOF|
  const double expected = std::sqrt(2.0 * d.crush_energy * d.gamma / car.mass);
  EXPECT_NEAR(*r.vehicles[0].delta_v, expected, 1e-12 * expected);

  // Restitution, default convention: (1 + e) times the common-velocity delta-V.
  Crash3Options options;
  options.restitution.coefficient = 0.2;
  const Crash3Result with_e = analyze_crash3(single_vehicle(car, crush), std::nullopt, options);
  EXPECT_NEAR(*with_e.vehicles[0].delta_v, 1.2 * expected, 1e-12);
  options.restitution.convention = RestitutionConvention::DissipatedEnergy;
  const Crash3Result dissipated = analyze_crash3(single_vehicle(car, crush), std::nullopt, options);
  EXPECT_NEAR(*dissipated.vehicles[0].delta_v, expected * std::sqrt(1.2 / 0.8), 1e-12);
}

TEST(Crash3DeltaV, YawRateChangeSign) {
  const Vehicle car = test_car();
  const auto yaw = [&car](Side side, double offset, double pdof_deg) {
    const Crash3Result r = analyze_crash3(single_vehicle(
        car, make_crush(0, side, 0.6, offset, {0.2, 0.2, 0.2}, pdof_deg * kDegToRad)));
    EXPECT_TRUE(r.ok());
    return *r.vehicles[0].yaw_rate_change_damage;
  };
  // Pushed back at the right front: the nose swings right, clockwise (+).
  EXPECT_GT(yaw(Side::Front, 0.5, 0), 0.0);
  EXPECT_LT(yaw(Side::Front, -0.5, 0), 0.0);
  // Pushed left behind the CG (right side, rear of the wheelbase midpoint): clockwise.
  EXPECT_GT(yaw(Side::Right, -1.2, 90), 0.0);
  EXPECT_LT(yaw(Side::Right, 1.5, 90), 0.0);
  // Rear, pushed forward at the left rear corner: the left side advances, the nose turns right.
  EXPECT_GT(yaw(Side::Rear, -0.5, 180), 0.0);
  // The magnitude is I h / Iz.
  const Crash3Result r = analyze_crash3(
      single_vehicle(car, make_crush(0, Side::Front, 0.6, 0.5, {0.2, 0.2, 0.2}, 0.0)));
  EXPECT_NEAR(*r.vehicles[0].yaw_rate_change_damage,
              r.damage_delta_v->impulse * r.damage[0].signed_moment_arm / car.yaw_inertia, 1e-12);
  EXPECT_NEAR(r.damage[0].signed_moment_arm, r.damage[0].impulse_centre.y(), 1e-12);
}

TEST(Crash3ImpulseCentre, CaseFormatStationConventions) {
  const Vehicle car = test_car();  // length 4.6, width 1.8, CG 2.2 behind the front, a = 1.2
  const std::vector<double> toward_c6 = {0.0, 0.0, 0.3};
  const std::vector<double> toward_c1 = {0.3, 0.0, 0.0};
  // Front: C1 at the left end, so crush at C6 moves the centre to the right (+y).
  const DamageAnalysis front =
      analyze_damage(make_crush(0, Side::Front, 1.0, 0.2, toward_c6, 0.0), car, 0);
  EXPECT_GT(front.impulse_centre.y(), 0.2);
  EXPECT_NEAR(front.impulse_centre.x(), 2.2 - front.centre_depth, 1e-12);
  EXPECT_NEAR(front.centre_depth, 0.1, 1e-12);  // crushed triangle: centroid at C/3 of 0.3
  // Rear: C1 at the left end too (NASS, DaCoTA), so crush at C1 moves the centre to the left.
  const DamageAnalysis rear =
      analyze_damage(make_crush(0, Side::Rear, 1.0, 0.2, toward_c1, kPi), car, 0);
  EXPECT_LT(rear.impulse_centre.y(), 0.2);
  EXPECT_NEAR(rear.impulse_centre.y(), 0.2 - 0.5 + rear.centre_along_width, 1e-12);
  EXPECT_NEAR(rear.impulse_centre.x(), -2.4 + rear.centre_depth, 1e-12);
  // Sides: C1 at the rear end; offset from the wheelbase midpoint, which is a - wb/2 = -0.15 m.
  const DamageAnalysis left =
      analyze_damage(make_crush(0, Side::Left, 1.0, 0.3, toward_c1, -90 * kDegToRad), car, 0);
  EXPECT_LT(left.impulse_centre.x(), 0.3 - 0.15);
  EXPECT_NEAR(left.impulse_centre.y(), -0.9 + left.centre_depth, 1e-12);
  const DamageAnalysis right =
      analyze_damage(make_crush(0, Side::Right, 1.0, 0.3, toward_c6, 90 * kDegToRad), car, 0);
  EXPECT_GT(right.impulse_centre.x(), 0.3 - 0.15);
  EXPECT_NEAR(right.impulse_centre.y(), 0.9 - right.centre_depth, 1e-12);
  // Uniform stiffness and a uniform profile: the centre is the middle of the damage.
  const DamageAnalysis middle =
      analyze_damage(make_crush(0, Side::Right, 1.0, 0.3, {0.2, 0.2, 0.2}, kPi / 2), car, 0);
  EXPECT_NEAR(middle.impulse_centre.x(), 0.3 - 0.15, 1e-12);
  EXPECT_NEAR(middle.centre_depth, 0.1, 1e-12);
}

// A rear profile deepest at C1, centred on the car's axis, is a hit on the rear-left corner:
// C1 lies at the vehicle's left end (the corrected case format). The impulse centre is left of
// the centreline and the forward force (PDOF 180) yaws the car clockwise, nose to the right;
// read with C1 at the right end, both would flip. The same damage written from the other end
// (c1_end: right, depths reversed) is the same impulse centre, energy and moment arm.
TEST(Crash3ImpulseCentre, RearProfileHasC1AtTheLeftEnd) {
  const Vehicle car = test_car();  // CG 2.4 m ahead of the rear bumper
  const std::vector<double> deep_at_c1 = {0.30, 0.20, 0.10, 0.05, 0.0, 0.0};
  const DamageAnalysis rear =
      analyze_damage(make_crush(0, Side::Rear, 1.2, 0.0, deep_at_c1, kPi), car, 0);
  ASSERT_TRUE(rear.ok());
  EXPECT_LT(rear.centre_along_width, 0.6);  // nearer C1 than the middle of the width
  EXPECT_NEAR(rear.impulse_centre.y(), -0.6 + rear.centre_along_width, 1e-12);
  EXPECT_LT(rear.impulse_centre.y(), -0.05);
  EXPECT_GT(rear.signed_moment_arm, 0.05);                               // + yaws clockwise
  EXPECT_NEAR(rear.signed_moment_arm, -rear.impulse_centre.y(), 1e-12);  // force along +x

  CrushEvidence mirrored =
      make_crush(0, Side::Rear, 1.2, 0.0, {deep_at_c1.rbegin(), deep_at_c1.rend()}, kPi);
  mirrored.c1_end = CrushEnd::Right;
  const DamageAnalysis same = analyze_damage(mirrored, car, 0);
  ASSERT_TRUE(same.ok());
  EXPECT_NEAR(same.impulse_centre.x(), rear.impulse_centre.x(), 1e-12);
  EXPECT_NEAR(same.impulse_centre.y(), rear.impulse_centre.y(), 1e-12);
  EXPECT_NEAR(same.crush_energy, rear.crush_energy, 1e-9 * rear.crush_energy);
  EXPECT_NEAR(same.signed_moment_arm, rear.signed_moment_arm, 1e-12);
  EXPECT_NEAR(same.centre_along_width, 1.2 - rear.centre_along_width, 1e-12);

  // A side profile written from its front end (c1_end: front) likewise.
  const std::vector<double> deep_at_rear = {0.2, 0.1, 0.0};
  const DamageAnalysis side =
      analyze_damage(make_crush(0, Side::Left, 1.0, 0.3, deep_at_rear, -90 * kDegToRad), car, 0);
  CrushEvidence from_front = make_crush(0, Side::Left, 1.0, 0.3, {0.0, 0.1, 0.2}, -90 * kDegToRad);
  from_front.c1_end = CrushEnd::Front;
  const DamageAnalysis side_same = analyze_damage(from_front, car, 0);
  EXPECT_NEAR(side_same.impulse_centre.x(), side.impulse_centre.x(), 1e-12);
  EXPECT_NEAR(side_same.impulse_centre.y(), side.impulse_centre.y(), 1e-12);
  EXPECT_LT(side.impulse_centre.x(), 0.3 - 0.15);  // toward the rear end, where C1 is
}

// ---- Two-vehicle damage delta-V (D4) --------------------------------------------------------

TEST(Crash3DeltaV, TwoVehicleImpulseConservesMomentumAndEnergy) {
  const CollisionPartner first{1500.0, 2500.0, 60000.0, 0.8, -20 * kDegToRad, 0.7};
  const CollisionPartner second{1100.0, 1700.0, 45000.0, 0.95, 70 * kDegToRad, -0.3};
  const DamageDeltaV r = two_vehicle_delta_v(first, second);
  const double m1 = 0.8 * 1500.0;
  const double m2 = 0.95 * 1100.0;
  const double reduced = m1 * m2 / (m1 + m2);
  EXPECT_NEAR(r.impulse, std::sqrt(2.0 * 105000.0 * reduced), 1e-9);
  // Equal and opposite impulse: m1 dV1 = m2 dV2; relative energy at the impulse centres.
  EXPECT_NEAR(first.mass * r.vehicles[0].delta_v, second.mass * r.vehicles[1].delta_v, 1e-9);
  EXPECT_NEAR(r.impulse * r.impulse / (2.0 * reduced), 105000.0, 1e-6);
  // Equivalent form of D4: dV1 = gamma1 sqrt(2E M2 / (M1 (M1 + M2))).
  EXPECT_NEAR(r.vehicles[0].delta_v, 0.8 * std::sqrt(2.0 * 105000.0 * m2 / (m1 * (m1 + m2))),
              1e-12);
  EXPECT_NEAR(r.vehicles[0].delta_v_vehicle.x(), -r.vehicles[0].delta_v * std::cos(first.pdof),
              1e-12);
  EXPECT_NEAR(r.vehicles[0].delta_v_vehicle.y(), -r.vehicles[0].delta_v * std::sin(first.pdof),
              1e-12);
  EXPECT_NEAR(r.vehicles[0].impulse_centre_delta_v, r.vehicles[0].delta_v / 0.8, 1e-12);
  EXPECT_LT(r.vehicles[1].yaw_rate_change, 0.0);
  // A very heavy partner tends to the barrier formula.
  CollisionPartner wall = second;
  wall.mass = 1e12;
  wall.yaw_inertia = 1e13;
  wall.crush_energy = 0;
  wall.gamma = 1;
  const double barrier = barrier_delta_v(first).vehicles[0].delta_v;
  EXPECT_NEAR(two_vehicle_delta_v(first, wall).vehicles[0].delta_v, barrier, 1e-6 * barrier);
  EXPECT_NEAR(barrier, std::sqrt(2.0 * 60000.0 * 0.8 / 1500.0), 1e-12);
}

TEST(Crash3DeltaV, RestitutionConventions) {
  EXPECT_DOUBLE_EQ(restitution_factor({}), 1.0);
  EXPECT_NEAR(restitution_factor({0.3, RestitutionConvention::EnergyAtMaximumEngagement}), 1.3,
              1e-15);
  EXPECT_NEAR(restitution_factor({0.3, RestitutionConvention::DissipatedEnergy}),
              1.3 / std::sqrt(1.0 - 0.09), 1e-12);
}

}  // namespace
}  // namespace smacfit
