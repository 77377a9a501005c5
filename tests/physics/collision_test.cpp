// Physics tests of the SMAC collision model (core/collision.h) inside the engine
// (core/simulate.h), its conservation laws: momentum, energy, restitution and the full-width
// barrier. Beside it, in the same executable: the contact itself (collision_contact_test.cpp)
// and the run (collision_run_test.cpp); the scenarios the three files share are in
// tests/support/collision_test_support.h.
//
// Every expected value is a conservation law or an analytic relation derived in the comment of
// its test, never a number copied from a run; measured accuracies are printed ("[ measured ]")
// so the log documents them. SAE frame throughout: X up the page, Y to the right, headings and
// yaw rates positive clockwise seen from above; vehicle x forward, y right.
//
// Reference car: testing::crash_car() = testing::mid_size_car() (m = 1500 kg, Iz = 2500 kg m^2,
// 4.6 m x 1.8 m, CG 2.1 m behind the front bumper) with a uniform Kv = 7e5 N/m^2 (about
// 100 lb/in^2) on all sides.
//
// The pressure law (core/collision.cpp, pressure_law): a radial vector k of undeformed length
// rho0 at obliquity c = face distance / rho0 (cosine between the vector and the side's normal),
// pushed to length s, carries p = Kv c (rho0 - s) rho0 / s per unit of interface width.
// Consequences used below (derived, design note B4/B6):
//  * a flat interface crossing vector k at angle phi to its normal has the width element
//    w = s dpsi / cos(phi), and moving it by dn along its normal pushes the vector in by
//    d(delta) = dn / cos(phi); the normal work is p w dn = p s dpsi d(delta)
//      = Kv c rho0 dpsi delta d(delta),
//    so the energy stored in vector k at radial crush delta is 1/2 Kv (c delta)^2 (rho0 dpsi / c):
//    the energy under the loading line for the crush measured perpendicular to the side (c delta)
//    over the vector's original share of the side (rho0 dpsi / c). Per vector that is
//    1/2 Kv face dpsi delta^2.
//  * against a flat rigid wall parallel to the front, every front vector then carries exactly
//    Kv C (rho0 dpsi / c): the front pushes with Kv W C, the SMAC / CRASH barrier relation.
#include "core/collision.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <string>
#include <vector>

#include "core/scenario.h"
#include "core/simulate.h"
#include "tests/support/collision_test_support.h"
#include "tests/support/physics_test_support.h"
#include "tests/support/test_scenarios.h"

namespace smacfit {
namespace {

using testing::crash_car;
using testing::face_distance;
using testing::light_car;
using testing::MomentumObserver;
using testing::oblique;
using testing::offset_frontal;
using testing::offset_rear_end;
using testing::report;
using testing::run_ok;
using testing::side_swipe;
using testing::start_at;
using testing::tires_off;
using testing::total_kinetic_energy;
using testing::two_body;

constexpr double kKv = 7.0e5;  // N/m^2, testing::crash_car() default

std::vector<VehicleState> start_states(const Scenario& scenario) {
  std::vector<VehicleState> states;
  for (const StartState& start : scenario.start) states.push_back(initial_state(start));
  return states;
}

std::vector<VehicleState> final_states(const SimulationResult& result) {
  std::vector<VehicleState> states;
  for (const VehicleOutcome& outcome : result.vehicles) states.push_back(outcome.final_state);
  return states;
}

// Deformation energy implied by the final (deepest) crush of a periphery: the sum over vectors of
// the energy under the loading line, 1/2 Kv face dpsi delta^2 (header comment).
double deformation_energy(const Periphery& p) {
  if (p.rigid) return 0.0;
  double energy = 0;
  for (int k = 0; k < p.count(); ++k) {
    const double delta = p.undeformed[k] - p.deepest[k];
    const Side side = p.side_at(p.bearing(k));
    energy +=
        0.5 * p.kv[static_cast<int>(side)] * face_distance(p, side) * p.spacing * delta * delta;
  }
  return energy;
}

// ---- 1. Momentum conservation ------------------------------------------------------------------

// With tire friction and rolling resistance off, only the interface forces act. They are equal
// and opposite at the same earth points (design note B7), and the semi-implicit step
//   v' = v + F dt / m,  x' = x + v' dt,  r' = r + M dt / Iz
// changes sum m v by sum F dt = 0 and H = sum m (x cross v) + Iz r by
//   sum [x cross F dt + (P - x) cross F dt] = sum P cross F dt = 0
// (m x' cross v' = m x cross v' because v' cross v' = 0). Both are conserved to round-off at every
// step, for any configuration. Scales: sum m |v0| for momentum, times (|X0| + vehicle length) for
// angular momentum about the origin.
TEST(Momentum, LinearAndAngularConservedWithTiresOff) {
  const std::vector<std::pair<std::string, Scenario>> cases = {
      {"oblique", oblique()}, {"offset", offset_frontal()}, {"side-swipe", side_swipe()}};
  for (const auto& [name, configuration] : cases) {
    const Scenario scenario = tires_off(configuration);
    MomentumObserver observer(scenario);
    const SimulationResult result = run_ok(scenario, &observer);
    ASSERT_TRUE(result.contact) << name;
    double p_scale = 0;
    double h_scale = 0;
    const std::vector<VehicleState> start = start_states(scenario);
    for (std::size_t i = 0; i < start.size(); ++i) {
      const double mv = scenario.vehicles[i].mass * start[i].speed();
      p_scale += mv;
      h_scale += mv * (start[i].position.norm() + scenario.vehicles[i].geometry.length);
    }
    // The collision must be substantial for the check to mean anything.
    EXPECT_GT(result.vehicles[0].delta_v, 2.0) << name;
    EXPECT_LT(observer.max_dp() / p_scale, 1e-9) << name;
    EXPECT_LT(observer.max_dh() / h_scale, 1e-9) << name;
    report(name + ": max |dP| / sum m|v|", observer.max_dp() / p_scale);
    report(name + ": max |dH| / H scale", observer.max_dh() / h_scale);
  }
}

// ---- 2. Energy ---------------------------------------------------------------------------------

// With tires off, the kinetic energy lost over the run is the work of the interface forces. The
// engine splits it into crush (negative normal work), restitution (positive normal work) and
// friction. For the semi-implicit step the kinetic-energy change of a body under a force held
// over the step is exactly F . v_mid dt (v_mid from the mean of the start and end velocities;
// m/2 (v'^2 - v^2) = m/2 (v' - v).(v' + v) = F dt . v_mid), so the balance
//   KE_before - KE_after = crush + friction - restitution
// must close to round-off (the issue asks for 0.5 %). Friction and crush are dissipative:
// friction >= 0, and the structures cannot return more than they absorbed.
TEST(Energy, KineticEnergyLostEqualsCrushPlusFrictionMinusRestitution) {
  Scenario barrier = two_body(crash_car("V1"), start_at(0.0, 0.0, 0.0, 10.0),
                              testing::fixed_barrier("wall", 1.0, 20.0),
                              start_at(2.65, 3.0, 0.0, 0.0));  // half the front overlaps
  const std::vector<std::pair<std::string, Scenario>> cases = {{"oblique", oblique()},
                                                               {"offset", offset_frontal()},
                                                               {"side-swipe", side_swipe()},
                                                               {"rear-end", offset_rear_end()},
                                                               {"barrier", barrier}};
  for (const auto& [name, configuration] : cases) {
    const Scenario scenario = tires_off(configuration);
    const SimulationResult result = run_ok(scenario);
    ASSERT_TRUE(result.contact) << name;
    const double lost = total_kinetic_energy(scenario, start_states(scenario)) -
                        total_kinetic_energy(scenario, final_states(result));
    const CollisionEnergy& e = result.energy;
    const double booked = e.crush + e.friction - e.restitution;
    EXPECT_GT(lost, 1000.0) << name;
    EXPECT_NEAR(booked, lost, 0.005 * lost) << name;
    EXPECT_GE(e.friction, 0.0) << name;
    EXPECT_LE(e.restitution, e.crush) << name;
    report(name + ": (booked - lost) / lost", (booked - lost) / lost);
  }
}

// The crush energy booked from the work of the pressure must equal the deformation energy stored
// in the final crush of both peripheries, sum over vectors of 1/2 Kv face dpsi delta^2 (header
// comment: exact in the continuum for a flat interface, whatever its angle to the vectors).
// Tolerance 1.5 % for contacts between flat faces: the discrete sums differ from the continuum
// at the two edges of the contact (the last vector in contact carries a partial width from the
// edge extension while its crush counts a full dpsi; two edge vectors of 40-100 in contact, with
// crush tapering to zero, are worth about 1 %), plus the O(dt^2) energy error of the step and the
// restitution fraction C0 = 5e-5 of the plastic preset near zero crush. Corner-into-face contacts
// (the oblique case) are only reported: there the non-sweep vehicle's vectors are crushed to the
// chord between an interface point on the flat part and one at the sweep vehicle's corner,
// deformation that no pressure did work on (design note B3 "J-points"; measured ~5 % at 1 deg).
TEST(Energy, CrushEnergyMatchesDeformationOfTheFinalCrush) {
  Vehicle narrow = crash_car("V2");
  narrow.geometry.width = 1.7;
  const std::vector<std::pair<std::string, Scenario>> flat = {
      {"barrier",
       two_body(crash_car("V1", kKv, Restitution::plastic()), start_at(0.0, 0.0, 0.0, 8.0),
                testing::fixed_barrier("wall", 1.0, 20.0), start_at(2.65, 0.0, 0.0, 0.0))},
      {"offset frontal", offset_frontal()},
      {"offset rear-end", offset_rear_end()},
      {"head-on", two_body(crash_car("V1"), start_at(-2.5, 0.0, 0.0, 10.0), narrow,
                           start_at(2.5, 0.0, kPi, 10.0))}};
  for (const auto& [name, configuration] : flat) {
    const SimulationResult result = run_ok(tires_off(configuration));
    ASSERT_EQ(result.peripheries.size(), 2u);
    const double stored =
        deformation_energy(result.peripheries[0]) + deformation_energy(result.peripheries[1]);
    EXPECT_NEAR(stored, result.energy.crush, 0.015 * result.energy.crush) << name;
    report(name + ": (deformation - crush energy) / crush energy",
           (stored - result.energy.crush) / result.energy.crush);
  }
  const SimulationResult corner = run_ok(tires_off(oblique()));
  const double stored =
      deformation_energy(corner.peripheries[0]) + deformation_energy(corner.peripheries[1]);
  report("oblique (corner into side): (deformation - crush energy) / crush energy",
         (stored - corner.energy.crush) / corner.energy.crush);
}

// Central collinear head-on of identical cars, plastic preset (C = 0 beyond 0.001 in of crush):
// the structures return no energy, so the cars end at the common velocity
// (m1 v1 + m2 v2) / (m1 + m2) = (12 - 4) / 2 = 4 m/s, e = (v2' - v1') / (v1 - v2) = 0.
// The explicit step leaves a residue: in the step where the closing speed crosses zero the
// loaded pressure still acts for the whole step, so the opening speed can reach one step's
// change of relative velocity, F_max dt / mu. For a linear spring F_max = mu omega v_c with
// omega^2 = k / mu, k = Kv W / 2 (two fronts in series), mu = m / 2: omega = 29 rad/s and
// e <= omega dt. The corner vectors stiffen the front by a few % (test 3); the bound used is
// 1.5 omega dt = 0.0044 at dt = 0.1 ms, against e = 0.2 for the normal preset.
TEST(Restitution, PlasticPresetEndsAtCommonVelocity) {
  Scenario scenario =
      two_body(crash_car("V1", kKv, Restitution::plastic()), start_at(-2.15, 0.0, 0.0, 12.0),
               crash_car("V2", kKv, Restitution::plastic()), start_at(2.15, 0.0, kPi, 4.0));
  testing::tires_off(&scenario);
  scenario.simulation.dt_collision = 1e-4;
  scenario.simulation.max_time = 0.5;
  const SimulationResult result = run_ok(scenario);
  ASSERT_TRUE(result.contact);
  const double v1 = result.vehicles[0].last_contact.state.velocity.x();
  const double v2 = result.vehicles[1].last_contact.state.velocity.x();
  const double closing = 12.0 + 4.0;
  const double e = (v2 - v1) / closing;
  const double omega = std::sqrt(0.5 * kKv * 1.8 / 750.0);
  const double bound = 1.5 * omega * scenario.simulation.dt_collision;
  EXPECT_GE(e, -1e-9);
  EXPECT_LT(e, bound);
  EXPECT_NEAR(v1, 4.0, bound * closing);
  EXPECT_NEAR(v2, 4.0, bound * closing);
  report("plastic: e", e);
  report("plastic: common velocity V1, V2 (m/s)", v1);
  report("plastic: V2 (m/s)", v2);
}

// Normal preset (0.04606, 1.7547e-3 /in, 1.6711e-5 /in^2). With the bilinear unloading the energy
// returned by a vector is C(delta_max) times the energy it absorbed, so for a central collinear
// impact (all absorbed energy is the relative kinetic energy 1/2 mu v_c^2 at the common-velocity
// instant) e^2 = returned / absorbed = sum_k C(delta_k) E_k / sum_k E_k, E_k ~ face dpsi delta_k^2
// over both cars (header comment). C falls with crush, and crush grows with closing speed, so e
// must fall monotonically with the closing speed (design note B5; the measured trend, Monson &
// Germane). The model relation is checked to 0.02: the unloading line is stiffer than the
// loading one by 1/C (20x to 100x), so unloading lasts only a few 1 ms steps and the explicit
// step's error on the returned energy is a few % of e^2.
TEST(Restitution, NormalPresetCoefficientFallsAsClosingSpeedRises) {
  double previous = 1.0;
  for (double closing : {4.0, 8.0, 16.0, 24.0, 32.0}) {
    Scenario scenario = two_body(crash_car("V1"), start_at(-2.15, 0.0, 0.0, 0.75 * closing),
                                 crash_car("V2"), start_at(2.15, 0.0, kPi, 0.25 * closing));
    testing::tires_off(&scenario);
    scenario.simulation.max_time = 0.4;
    const SimulationResult result = run_ok(scenario);
    ASSERT_TRUE(result.contact);
    const double e = (result.vehicles[1].last_contact.state.velocity.x() -
                      result.vehicles[0].last_contact.state.velocity.x()) /
                     closing;
    double returned = 0;
    double absorbed = 0;
    for (const Periphery& p : result.peripheries) {
      for (int k = 0; k < p.count(); ++k) {
        const double delta = p.undeformed[k] - p.deepest[k];
        const double weight = face_distance(p, p.side_at(p.bearing(k))) * delta * delta;
        absorbed += weight;
        returned += restitution_fraction(p.restitution, delta) * weight;
      }
    }
    const double predicted = std::sqrt(returned / absorbed);
    EXPECT_LT(e, previous) << closing;
    EXPECT_NEAR(e, predicted, 0.02) << closing;
    previous = e;
    report("normal restitution: e at closing speed " + std::to_string(closing), e);
    report("  model sqrt(sum C E / sum E)", predicted);
  }
}

// Random configurations (fixed seed): V1 along +X, V2 with a random heading, both speeds in
// [3, 25] m/s, placed so that their CGs would meet 0.4 s later with a random offset of up to
// +-1.5 m in X and Y. With tires off nothing but the interface acts, and the interface is
// passive: kinetic energy after <= before, and the engine's bookkeeping must say the same
// (crush + friction - restitution >= 0). Round-off allowance 1e-9 of the start energy.
TEST(Energy, NeverCreatedOnRandomConfigurations) {
  std::mt19937 random(20241212u);
  std::uniform_real_distribution<double> speed(3.0, 25.0);
  std::uniform_real_distribution<double> heading(-kPi, kPi);
  std::uniform_real_distribution<double> offset(-1.5, 1.5);
  int collisions = 0;
  int runs = 0;
  double worst = -1.0;
  while (runs < 40) {
    const double v1 = speed(random);
    const double v2 = speed(random);
    const double h2 = heading(random);
    const Vec2 meet = Vec2(v1 * 0.4, 0.0) + Vec2(offset(random), offset(random));
    const Vec2 p2 = meet - v2 * 0.4 * Vec2(std::cos(h2), std::sin(h2));
    if (p2.norm() < 6.0) continue;  // would start overlapped (circumscribed radii 2.5 m each)
    Scenario scenario = two_body(crash_car("V1"), start_at(0.0, 0.0, 0.0, v1), light_car(),
                                 start_at(p2.x(), p2.y(), h2, v2));
    testing::tires_off(&scenario);
    scenario.simulation.max_time = 1.5;
    ++runs;
    const SimulationResult result = run_ok(scenario);
    const double before = total_kinetic_energy(scenario, start_states(scenario));
    const double after = total_kinetic_energy(scenario, final_states(result));
    EXPECT_LE(after, before * (1.0 + 1e-9)) << "run " << runs;
    const CollisionEnergy& e = result.energy;
    EXPECT_GE(e.crush + e.friction - e.restitution, -1e-9 * before) << "run " << runs;
    EXPECT_GE(e.friction, 0.0) << "run " << runs;
    if (result.contact) {
      ++collisions;
      worst = std::max(worst, (after - before) / before);
    }
  }
  EXPECT_GE(collisions, 20);  // the draw must actually produce collisions
  report("random configurations with contact (of 40)", collisions);
  report("largest (KE_after - KE_before) / KE_before", worst);
}

// ---- 3. Full-width rigid barrier ---------------------------------------------------------------

// Continuum force of the radial-vector model on a flat rigid wall at crush C, parallel to the
// front (XF, YS = half width): the front vectors give exactly Kv W C (header comment); the side
// vectors just behind each front corner, bearing theta in (atan(YS/XF), atan(YS/(XF - C))), also
// reach the wall: rho0 = YS / sin(theta), s = (XF - C) / cos(theta), c = sin(theta) (obliquity to
// the side), wall width element s dtheta / cos(theta), so each corner adds
//   Kv YS integral (YS / sin(theta) - (XF - C) / cos(theta)) / cos(theta) dtheta.
double barrier_force(double kv, double xf, double ys, double crush) {
  const double t0 = std::atan(ys / xf);
  const double t1 = std::atan(ys / (xf - crush));
  const int n = 200;  // Simpson, even
  double sum = 0;
  for (int i = 0; i <= n; ++i) {
    const double t = t0 + (t1 - t0) * i / n;
    const double f = (ys / std::sin(t) - (xf - crush) / std::cos(t)) / std::cos(t);
    sum += (i == 0 || i == n ? 1.0 : (i % 2 == 1 ? 4.0 : 2.0)) * f;
  }
  const double corner = kv * ys * sum * (t1 - t0) / (3.0 * n);
  return kv * 2.0 * ys * crush + 2.0 * corner;
}

// Crush at which the energy integral of barrier_force reaches `energy` (bisection).
double barrier_crush(double kv, double xf, double ys, double energy) {
  auto absorbed = [&](double crush) {
    const int n = 200;
    double sum = 0;
    for (int i = 0; i <= n; ++i) {
      sum += (i == 0 || i == n ? 1.0 : (i % 2 == 1 ? 4.0 : 2.0)) *
             barrier_force(kv, xf, ys, crush * i / n);
    }
    return sum * crush / (3.0 * n);
  };
  double lo = 0.0;
  double hi = xf;
  for (int i = 0; i < 100; ++i) {
    const double mid = 0.5 * (lo + hi);
    (absorbed(mid) < energy ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi);
}

// A car with uniform Kv into a wide rigid fixed barrier, square, tires off: at maximum crush the
// car is at rest and its whole kinetic energy is in the front, so 1/2 m v^2 = 1/2 Kv W C^2 with
// W = 1.8 m (SMAC/CRASH barrier relation, design note B6): C = v sqrt(m / (Kv W)).
// SMAC measures crush along radial vectors; with the obliquity-corrected pressure law every front
// vector has the same perpendicular crush C, but the side vectors just behind the front corners
// also meet the wall (they are cut by it over a band YS C / XF wide) and stiffen the front by
// about tan(theta_c) C / (4 XF) (theta_c = 23 deg the corner bearing): the model is slightly
// stiffer than 1/2 Kv W C^2, by 1.3 % in C at 8 m/s and 2.3 % at 15 m/s (0.5 m of crush). The
// issue's 2 % is asserted at 8 m/s (C = 0.28 m); at every speed the crush must match the exact
// continuum relation of barrier_crush() to 0.5 % (vector spacing and the step).
TEST(Barrier, MaximumCrushMatchesBarrierEnergyRelation) {
  const double xf = 2.1;
  const double ys = 0.9;
  const double mass = 1500.0;
  for (double v : {5.0, 8.0, 15.0}) {
    Scenario scenario = two_body(
        crash_car("V1", kKv, Restitution::plastic()), start_at(0.0, 0.0, 0.0, v),
        testing::fixed_barrier("wall", 1.0, 20.0), start_at(xf + 0.5 + 0.05, 0.0, 0.0, 0.0));
    testing::tires_off(&scenario);
    scenario.simulation.max_time = 0.5;
    const SimulationResult result = run_ok(scenario);
    ASSERT_TRUE(result.contact);
    const Periphery& p = result.peripheries[0];
    const double centre_crush = p.undeformed[0] - p.deepest[0];
    const double simple = v * std::sqrt(mass / (kKv * 2.0 * ys));
    const double exact = barrier_crush(kKv, xf, ys, 0.5 * mass * v * v);
    // The front's summary (perpendicular crush, deepest) is the uniform C.
    EXPECT_NEAR(result.vehicles[0].crush[static_cast<int>(Side::Front)].max_crush, centre_crush,
                0.002);
    EXPECT_NEAR(centre_crush, exact, 0.005 * exact) << v;
    if (v == 8.0) {
      EXPECT_NEAR(centre_crush, simple, 0.02 * simple);
    }
    report("barrier " + std::to_string(v) + " m/s: C / sqrt(m v^2 / (Kv W)) - 1",
           centre_crush / simple - 1.0);
    report("  C / continuum model - 1", centre_crush / exact - 1.0);
  }
}

}  // namespace
}  // namespace smacfit
