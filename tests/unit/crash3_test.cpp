// Tests of the CRASH3 / EDCRASH closed form (core/crash3.h). Section numbers refer to the design
// note core/physics-notes.md; the RICSAC data are tests/data/ricsac-public.md.
#include "core/crash3.h"

#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "core/planar.h"
#include "core/stiffness.h"

namespace smacfit {
namespace {

// Exact unit definitions.
constexpr double kInch = 0.0254;                                     // m
constexpr double kPoundForce = 4.4482216152605;                      // N
constexpr double kMph = 0.44704;                                     // m/s
constexpr double kLbfPerInch = kPoundForce / kInch;                  // N/m
constexpr double kLbfPerSquareInch = kPoundForce / (kInch * kInch);  // N/m^2
// SMAC's g = 386.4 in/s^2 (design note 0.1), used by the G6 figures for m = W/g.
constexpr double kSmacGravity = 386.4 * kInch;  // m/s^2

Vehicle make_vehicle(const std::string& id, double mass, double yaw_inertia, double length,
                     double width, double cg_to_front) {
  Vehicle vehicle;
  vehicle.id = id;
  vehicle.mass = mass;
  vehicle.yaw_inertia = yaw_inertia;
  vehicle.geometry.length = length;
  vehicle.geometry.width = width;
  vehicle.geometry.cg_to_front = cg_to_front;
  vehicle.structure = Structure{};
  return vehicle;
}

void set_stiffness(Vehicle& vehicle, Side side, double A, double B) {
  vehicle.structure->crash3[static_cast<std::size_t>(side)] = Crash3Stiffness{A, B};
}

CrushEvidence make_crush(int vehicle, Side side, double width, double offset,
                         std::vector<double> depths, std::optional<double> pdof) {
  CrushEvidence crush;
  crush.vehicle = vehicle;
  crush.side = side;
  crush.width = width;
  crush.offset = offset;
  crush.depths = std::move(depths);
  crush.pdof = pdof;
  return crush;
}

std::vector<double> centimetres(std::vector<double> values) {
  for (double& value : values) value *= 0.01;
  return values;
}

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

// ---- Momentum (D7) --------------------------------------------------------------------------

struct SyntheticCollision {
  MomentumVehicle first;
  MomentumVehicle second;
  double v1 = 0;
  double v2 = 0;
  Vec2 impulse_on_first{0, 0};
};

// Known impact velocities and an impulse J on vehicle 1 (-J on vehicle 2): momentum is exactly
// conserved.
SyntheticCollision synthetic(double theta1_deg, double theta2_deg, double v1, double v2,
                             const Vec2& impulse, double slip1_deg = 0, double slip2_deg = 0) {
  SyntheticCollision c;
  c.v1 = v1;
  c.v2 = v2;
  c.impulse_on_first = impulse;
  c.first.mass = 1600.0;
  c.second.mass = 1150.0;
  c.first.course = theta1_deg * kDegToRad;
  c.second.course = theta2_deg * kDegToRad;
  c.first.heading = c.first.course - slip1_deg * kDegToRad;
  c.second.heading = c.second.course - slip2_deg * kDegToRad;
  const Vec2 u1(std::cos(c.first.course), std::sin(c.first.course));
  const Vec2 u2(std::cos(c.second.course), std::sin(c.second.course));
  c.first.separation_velocity = v1 * u1 + impulse / c.first.mass;
  c.second.separation_velocity = v2 * u2 - impulse / c.second.mass;
  return c;
}

TEST(Crash3Momentum, RecoversKnownImpactSpeeds) {
  const std::vector<SyntheticCollision> cases = {
      synthetic(0, 90, 15.0, 12.0, {-9000, 6000}),
      synthetic(0, 60, 8.8, 8.8, {-7000, -9000}),
      synthetic(30, -100, 20.0, 5.0, {-12000, 14000}, 3, -4),
      synthetic(180, -60, 8.95, 8.86, {11000, 5000}),
      synthetic(-45, 170, 25.0, 18.0, {-3000, 20000}),
      synthetic(10, 35, 30.0, 10.0, {-15000, 2000})};
  for (const auto& c : cases) {
    const MomentumSolution m = momentum_solution(c.first, c.second);
    ASSERT_FALSE(m.singular);
    EXPECT_NEAR(m.vehicles[0].impact_speed, c.v1, 1e-9 * c.v1);
    EXPECT_NEAR(m.vehicles[1].impact_speed, c.v2, 1e-9 * c.v2);
    EXPECT_NEAR(m.vehicles[0].delta_v, c.impulse_on_first.norm() / c.first.mass,
                1e-9 * m.vehicles[0].delta_v);
    EXPECT_NEAR(m.vehicles[1].delta_v, c.impulse_on_first.norm() / c.second.mass,
                1e-9 * m.vehicles[1].delta_v);
  }
}

TEST(Crash3Momentum, PdofOfAKnownImpulse) {
  // Vehicle 1 heading 30 deg; the impulse on it points to earth 30 + 180 + 25 deg, i.e. it comes
  // from 25 deg to the right of straight ahead: PDOF1 = +25 deg. Vehicle 2 gets the opposite
  // impulse, pointing to earth 55 deg, so coming from earth 235 deg; heading -100 deg, so
  // PDOF2 = 235 - (-100) - 360 = -25 deg.
  const double impulse_direction = (30.0 + 180.0 + 25.0) * kDegToRad;
  const Vec2 impulse = 15000.0 * Vec2(std::cos(impulse_direction), std::sin(impulse_direction));
  const SyntheticCollision c = synthetic(30, -100, 20.0, 5.0, impulse);
  const MomentumSolution m = momentum_solution(c.first, c.second);
  ASSERT_FALSE(m.singular);
  EXPECT_NEAR(m.vehicles[0].pdof, 25.0 * kDegToRad, 1e-9);
  EXPECT_NEAR(m.vehicles[1].pdof, -25.0 * kDegToRad, 1e-9);
  EXPECT_NEAR(check_pdof_relation(m.vehicles[0].pdof, c.first.heading, m.vehicles[1].pdof,
                                  c.second.heading, 1e-6)
                  .deviation,
              0.0, 1e-9);
  // Kinetic-energy loss equals the work of the impulse, J.(v1i + v1s)/2 - J.(v2i + v2s)/2.
  const Vec2 v1i = m.vehicles[0].impact_velocity;
  const Vec2 v2i = m.vehicles[1].impact_velocity;
  const double work = impulse.dot(v1i + c.first.separation_velocity) / 2.0 -
                      impulse.dot(v2i + c.second.separation_velocity) / 2.0;
  EXPECT_NEAR(m.kinetic_energy_loss, -work, 1e-6);
}

TEST(Crash3Momentum, NearCollinearIsSingular) {
  for (double theta2 : {5.0, -8.0, 175.0, 185.0, -178.0, 360.0 + 3.0}) {
    const SyntheticCollision c = synthetic(0, theta2, 15.0, 10.0, {-5000, 100});
    const MomentumSolution m = momentum_solution(c.first, c.second);
    EXPECT_TRUE(m.singular) << theta2;
    EXPECT_FALSE(m.message.empty());
  }
  for (double theta2 : {11.0, 169.0, -30.0, 100.0}) {
    const SyntheticCollision c = synthetic(0, theta2, 15.0, 10.0, {-5000, 100});
    EXPECT_FALSE(momentum_solution(c.first, c.second).singular) << theta2;
  }
}

// ---- Spin-out seed (D8) ---------------------------------------------------------------------

TEST(Crash3SpinOut, StraightRolloutFromLockFractions) {
  Geometry geometry;
  geometry.wheelbase = 2.8;
  geometry.cg_to_front_axle = 1.12;  // 60 % of the weight on the front axle
  const auto loads = static_load_fractions(geometry);
  EXPECT_NEAR(loads[0] + loads[1], 0.6, 1e-12);
  EXPECT_NEAR(loads[2] + loads[3], 0.4, 1e-12);
  EXPECT_NEAR(lock_drag_factor(0.8, loads, {1, 1, 1, 1}), 0.8, 1e-12);
  EXPECT_NEAR(lock_drag_factor(0.8, loads, {1, 1, 0, 0}), 0.8 * 0.6, 1e-12);
  EXPECT_NEAR(lock_drag_factor(0.8, loads, {0, 0, 0, 1}), 0.8 * 0.2, 1e-12);

  SpinOutInput input;
  input.separation_position = {2.0, 1.0};
  input.rest_position = {2.0 + 18.0, 1.0 + 24.0};  // 30 m away
  input.separation_heading = 0.3;
  input.rest_heading = 0.35;
  input.friction = 0.8;
  input.load_fraction = loads;
  input.lock_fraction = {1, 1, 0, 0};
  const SpinOutEstimate s = estimate_spin_out(input);
  EXPECT_FALSE(s.rotating);
  EXPECT_NEAR(s.path_length, 30.0, 1e-12);
  EXPECT_NEAR(s.speed, std::sqrt(2.0 * kGravity * 0.48 * 30.0), 1e-12);
  EXPECT_DOUBLE_EQ(s.yaw_rate, 0.0);
  EXPECT_NEAR(s.departure_direction, std::atan2(24.0, 18.0), 1e-12);
}

TEST(Crash3SpinOut, RotatingSkidDepartsUpstream) {
  SpinOutInput input;
  input.rest_position = {20.0, 0.0};
  input.separation_heading = 0.0;
  input.rest_heading = 120 * kDegToRad;  // clockwise spin
  input.friction = 0.7;
  const SpinOutEstimate cw = estimate_spin_out(input);
  ASSERT_TRUE(cw.rotating);
  EXPECT_LT(cw.departure_direction, cw.chord_direction);  // clockwise: to the left of the rest
  EXPECT_NEAR(cw.course_change, 60 * kDegToRad, 1e-12);
  EXPECT_NEAR(cw.upstream_angle, -30 * kDegToRad, 1e-12);
  EXPECT_GT(cw.path_length, cw.chord_length);
  EXPECT_NEAR(cw.speed, std::sqrt(2.0 * 0.7 * kGravity * cw.path_length), 1e-12);
  EXPECT_NEAR(cw.yaw_rate, cw.speed * input.rest_heading / cw.path_length, 1e-12);
  EXPECT_GT(cw.yaw_rate, 0.0);
  EXPECT_NEAR(cw.time_to_rest, 2.0 * input.rest_heading / cw.yaw_rate, 1e-12);

  input.rest_heading = -400 * kDegToRad;  // counter-clockwise, more than a turn: course cap
  const SpinOutEstimate ccw = estimate_spin_out(input);
  EXPECT_GT(ccw.departure_direction, ccw.chord_direction);  // to the right
  EXPECT_NEAR(ccw.upstream_angle, 45 * kDegToRad, 1e-12);
  EXPECT_LT(ccw.yaw_rate, 0.0);

  input.course_fraction = 0.0;  // no path curvature: straight to rest
  const SpinOutEstimate straight = estimate_spin_out(input);
  EXPECT_NEAR(straight.departure_direction, straight.chord_direction, 1e-15);
  EXPECT_NEAR(straight.path_length, 20.0, 1e-12);
}

// ---- Consistency checks (EDCRASH ranges) ----------------------------------------------------

// The checks are data: their numbers in SI with their dimension (the text is made at the edge:
// tests/unit/warning_test.cpp, TheTextOfEachConsistencyCheck).
TEST(Crash3Consistency, RangesAndTheirNumbers) {
  EXPECT_TRUE(check_delta_v(0, 5.4, 5.0, 0.10).passed);
  const ConsistencyCheck dv = check_delta_v(1, 6.0, 5.0, 0.10);
  EXPECT_FALSE(dv.passed);
  EXPECT_EQ(dv.name, "delta_v");
  EXPECT_EQ(dv.vehicle, 1);
  EXPECT_EQ(dv.dimension, Dimension::Speed);
  EXPECT_EQ(dv.value, 6.0);
  EXPECT_EQ(dv.reference, 5.0);
  EXPECT_NEAR(dv.deviation, 0.2, 1e-12);
  EXPECT_EQ(dv.limit, 0.10);
  EXPECT_TRUE(check_pdof(0, 175 * kDegToRad, -178 * kDegToRad, 10 * kDegToRad).passed);
  const ConsistencyCheck pdof = check_pdof(0, 20 * kDegToRad, 5 * kDegToRad, 10 * kDegToRad);
  EXPECT_FALSE(pdof.passed);
  EXPECT_EQ(pdof.dimension, Dimension::Angle);
  EXPECT_NEAR(pdof.deviation, 15 * kDegToRad, 1e-12);
  EXPECT_TRUE(check_energy(120e3, 90e3, 0.5).passed);
  const ConsistencyCheck energy = check_energy(150e3, 90e3, 0.5);
  EXPECT_FALSE(energy.passed);
  EXPECT_EQ(energy.dimension, Dimension::Energy);
  EXPECT_EQ(energy.vehicle, -1);
  EXPECT_FALSE(check_energy(150e3, 0.0, 0.5).passed);  // no loss at all: not physical
  EXPECT_TRUE(check_forces(100e3, 190e3, 1.0).passed);
  const ConsistencyCheck force = check_forces(300e3, 100e3, 1.0);
  EXPECT_FALSE(force.passed);
  EXPECT_EQ(force.dimension, Dimension::Force);
  EXPECT_NEAR(force.deviation, 2.0, 1e-12);
  // PDOF1 + psi1 = PDOF2 + psi2 + 180: -30 + 180 = 150 and 30 - 60 + 180 = 150.
  EXPECT_TRUE(
      check_pdof_relation(-30 * kDegToRad, kPi, 30 * kDegToRad, -60 * kDegToRad, 10 * kDegToRad)
          .passed);
  EXPECT_FALSE(
      check_pdof_relation(-30 * kDegToRad, kPi, 50 * kDegToRad, -60 * kDegToRad, 10 * kDegToRad)
          .passed);
}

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
