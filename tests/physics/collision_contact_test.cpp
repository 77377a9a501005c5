// Physics tests of the SMAC collision model (core/collision.h) inside the engine
// (core/simulate.h), the contact itself: symmetry of the pair's order, no force without overlap,
// the yaw's sign, the interface's pressure balance, and the crush profiles in the case format's
// conventions; in the executable of collision_test.cpp.
// Every expected value is a conservation law or an analytic relation derived in the comment of its
// test, never a number copied from a run; measured accuracies are printed ("[ measured ]") so the
// log documents them. SAE frame throughout: X up the page, Y to the right, headings and yaw rates
// positive clockwise seen from above; vehicle x forward, y right. The reference car and the
// pressure law the checks rely on: tests/physics/collision_test.cpp; the scenarios the three
// files share: tests/support/collision_test_support.h.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "core/collision.h"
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
using testing::oblique;
using testing::report;
using testing::run_ok;
using testing::start_at;
using testing::tires_off;
using testing::two_body;

// ---- 4. Symmetry -------------------------------------------------------------------------------

// With unequal masses the engine always sweeps with the lighter vehicle, so listing the two cars
// in either order is the same computation: every result must agree (to round-off; the issue
// allows 1 %).
TEST(Symmetry, UnequalMassesGiveTheSameResultInBothOrders) {
  const Scenario forward = oblique();
  Scenario swapped = forward;
  std::swap(swapped.vehicles[0], swapped.vehicles[1]);
  std::swap(swapped.start[0], swapped.start[1]);
  const SimulationResult a = run_ok(forward);
  const SimulationResult b = run_ok(swapped);
  for (int i = 0; i < 2; ++i) {
    const VehicleOutcome& x = a.vehicles[i];
    const VehicleOutcome& y = b.vehicles[1 - i];
    EXPECT_NEAR(x.delta_v, y.delta_v, 1e-9 * x.delta_v);
    EXPECT_NEAR(x.pdof, y.pdof, 1e-9);
    EXPECT_NEAR((x.final_state.position - y.final_state.position).norm(), 0.0, 1e-9);
    EXPECT_NEAR(x.final_state.heading, y.final_state.heading, 1e-9);
    EXPECT_NEAR(x.crush[static_cast<int>(Side::Front)].max_crush,
                y.crush[static_cast<int>(Side::Front)].max_crush, 1e-9);
  }
}

// Central head-on of identical cars at equal speeds (mirror images under a 180 deg rotation
// about the origin): by symmetry, and exactly by momentum conservation of the equal and opposite
// impulses, the delta-Vs are equal and the CG velocities opposite; both fronts crush alike, so
// the maximum front crush of the two must agree (the issue: 1 %), and the impact is along the
// common axis (PDOF 0 within 1 deg). The interface is searched along both cars' vectors and
// the two estimates averaged, so the two cars are treated alike.
TEST(Symmetry, CentralHeadOnOfIdenticalCarsIsMirrorImage) {
  Scenario scenario = two_body(crash_car("V1"), start_at(-2.5, 0.0, 0.0, 12.0), crash_car("V2"),
                               start_at(2.5, 0.0, kPi, 12.0));
  testing::tires_off(&scenario);
  scenario.simulation.max_time = 0.4;
  const SimulationResult r = run_ok(scenario);
  const VehicleOutcome& a = r.vehicles[0];
  const VehicleOutcome& b = r.vehicles[1];
  EXPECT_NEAR(a.delta_v, b.delta_v, 1e-9 * a.delta_v);
  EXPECT_NEAR((a.final_state.velocity + b.final_state.velocity).norm(), 0.0, 1e-9);
  const double crush_a = a.crush[static_cast<int>(Side::Front)].max_crush;
  const double crush_b = b.crush[static_cast<int>(Side::Front)].max_crush;
  EXPECT_NEAR(crush_a, crush_b, 0.01 * crush_a);
  EXPECT_NEAR(a.pdof, 0.0, 1.0 * kDegToRad);
  EXPECT_NEAR(b.pdof, 0.0, 1.0 * kDegToRad);
  report("central head-on: front crush V1 / V2 - 1", crush_a / crush_b - 1.0);
  report("central head-on: yaw rate V1 (rad/s), should be 0", a.final_state.yaw_rate);
  report("central head-on: yaw rate V2 (rad/s), should be 0", b.final_state.yaw_rate);
}

// Compares the results of an equal-mass collision run with V1 and V2 in both orders; the
// physics is the same, so results must agree within `tolerance`
// (relative; headings within tolerance of a radian).
void expect_order_independent(const Scenario& forward, double tolerance) {
  Scenario swapped = forward;
  std::swap(swapped.vehicles[0], swapped.vehicles[1]);
  std::swap(swapped.start[0], swapped.start[1]);
  const SimulationResult a = run_ok(forward);
  const SimulationResult b = run_ok(swapped);
  for (int i = 0; i < 2; ++i) {
    const VehicleOutcome& x = a.vehicles[i];
    const VehicleOutcome& y = b.vehicles[1 - i];
    const double speed = x.last_contact.state.speed();
    EXPECT_NEAR(x.delta_v, y.delta_v, tolerance * x.delta_v) << x.id;
    EXPECT_NEAR((x.last_contact.state.velocity - y.last_contact.state.velocity).norm(), 0.0,
                tolerance * speed)
        << x.id;
    EXPECT_NEAR(x.last_contact.state.yaw_rate, y.last_contact.state.yaw_rate,
                tolerance * std::abs(x.last_contact.state.yaw_rate))
        << x.id;
    for (int side = 0; side < 4; ++side) {
      EXPECT_NEAR(x.crush[side].max_crush, y.crush[side].max_crush,
                  tolerance * std::max(x.crush[side].max_crush, 0.05))
          << x.id << " " << kSideNames[side];
    }
    report(x.id + ": delta-V relative change on swapping", y.delta_v / x.delta_v - 1.0);
    report(x.id + ": yaw rate relative change on swapping",
           y.last_contact.state.yaw_rate / x.last_contact.state.yaw_rate - 1.0);
  }
}

// Swapping V1 and V2 of equal mass (an offset head-on of identical cars, and a 60 deg
// front-to-side) must change the results by less than 1 % (the issue). With the symmetric
// interface search (both cars' vectors, the two estimates averaged) the order cannot matter
// beyond the order of floating-point sums.
TEST(Symmetry, SwappingTheSweepVehicleChangesResultsByLessThanOnePercent) {
  expect_order_independent(tires_off(two_body(crash_car("V1"), start_at(-2.5, -0.5, 0.0, 12.0),
                                              crash_car("V2"), start_at(2.5, 0.5, kPi, 12.0))),
                           0.01);
  expect_order_independent(
      tires_off(two_body(crash_car("V1"), start_at(-3.0, 0.0, 0.0, 12.0), crash_car("V2"),
                         start_at(0.6, -1.5, 60.0 * kDegToRad, 10.0))),
      0.01);
}

// ---- 5. No force without overlap; yaw sign
// -------------------------------------------------------

// The interface exists only where the outlines overlap: two rectangles 1 cm apart (their
// circumscribed circles overlap, so collide() must do the full search) give no contact, no
// force and no crush.
TEST(Contact, NoForceWhenOutlinesDoNotOverlap) {
  const Vehicle car = crash_car("V1");
  Periphery a = make_periphery(car, kDegToRad, {});
  Periphery b = make_periphery(car, kDegToRad, {});
  CollisionWorkspace workspace;
  workspace.reserve(a.count(), b.count());
  const CollisionSettings settings;
  // Side by side (1.81 m between CG lines, 1 cm gap), opposite directions, and nose to the
  // corner of a car turned by 90 deg, 1 cm short of it.
  const std::vector<std::pair<VehicleState, VehicleState>> poses = {
      {{{0, 0}, 0.0, {10, 0}, 0.0}, {{0.5, 1.81}, kPi, {-10, 0}, 0.0}},
      {{{0, 0}, 0.0, {10, 0}, 0.5}, {{2.1 + 0.9 + 0.01, 2.0}, 0.5 * kPi, {0, 5}, 0.0}}};
  for (const auto& [pose_a, pose_b] : poses) {
    const PairForce force = collide(settings, pose_a, &a, pose_b, &b, &workspace);
    EXPECT_FALSE(force.contact);
    EXPECT_EQ(force.point_count, 0);
    EXPECT_EQ(force.force_on_a.norm(), 0.0);
    EXPECT_EQ(force.moment_on_a, 0.0);
    EXPECT_EQ(force.moment_on_b, 0.0);
  }
  EXPECT_EQ(a.deepest, a.undeformed);
  EXPECT_EQ(b.deepest, b.undeformed);

  // In the engine: two cars passing 5 cm apart at 15 m/s each (tires off) keep their velocity
  // exactly and record no contact.
  Scenario pass = two_body(crash_car("V1"), start_at(-6.0, 0.0, 0.0, 15.0), light_car(),
                           start_at(6.0, 1.85, kPi, 15.0));
  testing::tires_off(&pass);
  pass.simulation.max_time = 1.0;
  const SimulationResult result = run_ok(pass);
  EXPECT_FALSE(result.contact);
  EXPECT_TRUE(result.contacts.empty());
  EXPECT_EQ(result.vehicles[0].delta_v, 0.0);
  EXPECT_EQ(result.vehicles[0].final_state.velocity, initial_state(pass.start[0]).velocity);
  EXPECT_EQ(result.vehicles[1].final_state.velocity, initial_state(pass.start[1]).velocity);
}

// The interface point on every ray in contact is where the two pressures are equal,
// p_own(s) = p_other(P(s)) (core/collision.md, "The interface"), to the stated tolerance on its
// position, step after step: two cars of different stiffness (so the interface is not midway)
// close on each other obliquely at 8 m/s with a yaw rate, and at every step the root each ray
// found (the warm-started bracket from the step before) is compared with the root bisected to
// 1e-12 m from the pressures of both peripheries as they were before the step's crush.
TEST(Interface, EveryPointBalancesThePressuresToItsTolerance) {
  const Periphery stiff_start = make_periphery(crash_car("V1", 1.4e6), kDegToRad, {});
  const Periphery soft_start = make_periphery(crash_car("V2", 5.0e5), kDegToRad, {});
  Periphery a = stiff_start;
  Periphery b = soft_start;
  CollisionWorkspace workspace;
  workspace.reserve(a.count(), b.count());
  const CollisionSettings settings;
  // a's front into b's right side 0.5 m ahead of b's CG, b turned by 80 deg (heading +Y side
  // facing -X), a yawing; the front just touches at t = 0.
  VehicleState state_a{{-2.1 - 0.9 + 0.002, 0.5}, 0.0, {8.0, 0.5}, 0.3};
  VehicleState state_b{{0, 0}, 80.0 * kDegToRad, {0.0, 0.0}, 0.0};
  const double dt = 1e-3;  // s, the collision step
  int points_checked = 0;
  int warm_points = 0;
  double worst_error = 0;
  for (int step = 0; step < 60; ++step) {
    const Periphery a_before = a;
    const Periphery b_before = b;
    const std::vector<double> previous_root_a = workspace.a.previous_root;
    collide(settings, state_a, &a, state_b, &b, &workspace);
    const auto check = [&](const SweepBuffers& rays, const Periphery& own,
                           const VehicleState& own_state, const Periphery& other,
                           const VehicleState& other_state) {
      for (int k = 0; k < own.count(); ++k) {
        const double s = rays.ray_length[k];
        if (s < 0.0) continue;
        const Vec2 e = Rotation(own_state.heading).apply(own.direction[k]);
        const auto mismatch = [&](double r) {
          const Vec2 rel = Rotation(other_state.heading)
                               .apply_inverse(own_state.position + r * e - other_state.position);
          return contact_pressure(own, own.bearing(k), r) -
                 contact_pressure(other, std::atan2(rel.y(), rel.x()), rel.norm());
        };
        // Bisect h > 0 (inside) to h <= 0 (outside) around the found root.
        double low = std::max(0.0, s - 1e-4);
        double high = std::min(own.free_length[k], s + 1e-4);
        ASSERT_GT(mismatch(low), 0.0) << "ray " << k << " step " << step;
        ASSERT_LE(mismatch(high), 0.0) << "ray " << k << " step " << step;
        while (high - low > 1e-12) {
          const double middle = 0.5 * (low + high);
          (mismatch(middle) > 0.0 ? low : high) = middle;
        }
        worst_error = std::max(worst_error, std::abs(s - 0.5 * (low + high)));
        ++points_checked;
      }
    };
    check(workspace.a, a_before, state_a, b_before, state_b);
    check(workspace.b, b_before, state_b, a_before, state_a);
    for (int k = 0; k < a.count(); ++k) {
      if (workspace.a.ray_length[k] >= 0.0 && previous_root_a[k] >= 0.0) ++warm_points;
    }
    // The vehicles move on kinematically (no forces): the overlap grows every step.
    state_a.position += dt * state_a.velocity;
    state_a.heading += dt * state_a.yaw_rate;
    state_b.position += dt * state_b.velocity;
  }
  EXPECT_GT(points_checked, 1000);
  EXPECT_GT(warm_points, 500);  // most points came from the previous step's bracket
  EXPECT_LE(worst_error, settings.interface_tolerance);
  report("interface points checked", points_checked);
  report("worst interface position error, m", worst_error);
}

// How far the contact force is from continuous in the state (fit/fit.md, "Where the roughness
// comes from"): a's front pressed 5 cm into b's right side, undeformed each time, while b slides
// along it by 0.02 mm a step over 6 cm, so that b's side vectors (1 deg apart) enter the contact
// at one corner of a's front and leave it at the other. Between entries the force changes by what
// the sliding changes; where a vector enters, its body already crossed by a's corner, it comes in
// at a finite pressure (a radial column crushes only from its tip): some 60-160 N, under 1 % of
// the force. A larger step would be a new discontinuity of the contact rules.
TEST(Interface, ForceChangesByUnderOnePercentAsTheContactEdgeCrossesAVector) {
  const Periphery a_start = make_periphery(crash_car("V1"), kDegToRad, {});
  const Periphery b_start = make_periphery(crash_car("V2"), kDegToRad, {});
  const CollisionSettings settings;
  const double depth = 0.05;  // m, a's front into b's right side
  const double step = 2e-5;   // m, b's slide per evaluation
  auto force_at = [&](double slide) {
    Periphery a = a_start;
    Periphery b = b_start;
    CollisionWorkspace workspace;
    workspace.reserve(a.count(), b.count());
    // b heading -90 deg: its right side faces -X, toward a's front; a's front at X = 2.1.
    const VehicleState state_a{{0.0, 0.0}, 0.0, {0.0, 0.0}, 0.0};
    const VehicleState state_b{{2.1 + 0.9 - depth, 0.3 + slide}, -0.5 * kPi, {0.0, 0.0}, 0.0};
    return collide(settings, state_a, &a, state_b, &b, &workspace).force_on_a;
  };
  Vec2 previous = force_at(0.0);
  ASSERT_LT(previous.x(), -1.0e4);  // a pushed back (-X) by some 10 kN at least
  double largest_change = 0;
  double smallest_force = previous.norm();
  for (int i = 1; i <= 3000; ++i) {
    const Vec2 here = force_at(i * step);
    largest_change = std::max(largest_change, (here - previous).norm());
    smallest_force = std::min(smallest_force, here.norm());
    previous = here;
  }
  report("largest force change per 0.02 mm of slide (N)", largest_change);
  report("least force over the slide (N)", smallest_force);
  EXPECT_LT(largest_change, 0.01 * smallest_force);
}

// Offset barrier impact: only the right half of the front (vehicle y > 0) meets a fixed wall. The
// normal force on the car is along -x at points with y > 0, so its moment about the CG,
// M = x Fy - y Fx (SAE, clockwise +), is -y Fx > 0: the car must yaw clockwise (r > 0; the
// right side is held back, the left side runs on). Wall friction opposes the front's sliding to
// the right as it yaws, which slows the rotation but cannot reverse it. Same with a side impact
// behind the CG: V1 (+X) strikes the right side of V2 (heading +Y, so its right side faces -X)
// 1 m behind V2's CG; the force on V2 is +X = -y in V2's axes, at x = -1 m: M = x Fy = (-1)(-F)
// > 0, clockwise, and V2's rear is pushed to its left.
TEST(Contact, OffsetImpactsYawWithTheSignOfTheImpulseMoment) {
  for (double friction : {0.0, 0.55}) {
    Scenario barrier = two_body(crash_car("V1"), start_at(0.0, 0.0, 0.0, 10.0),
                                testing::fixed_barrier("wall", 1.0, 10.0),
                                start_at(2.65, 5.0, 0.0, 0.0));  // wall spans Y from 0 to 10
    testing::tires_off(&barrier);
    barrier.simulation.inter_vehicle_friction = friction;
    barrier.simulation.max_time = 0.5;
    const SimulationResult r = run_ok(barrier);
    ASSERT_TRUE(r.contact);
    EXPECT_GT(r.vehicles[0].last_contact.state.yaw_rate, 0.0) << friction;
    report("offset barrier: yaw rate after (rad/s), friction " + std::to_string(friction),
           r.vehicles[0].last_contact.state.yaw_rate);
  }
  // V2's right side is at X = -0.9 m; V1's front (X = -1.9 at t = 0, 10 m/s) reaches it at
  // t = 0.1 s, when V2's CG (5 m/s along +Y from Y = 0.5) is at Y = 1.0.
  Scenario side = two_body(crash_car("V1"), start_at(-4.0, 0.0, 0.0, 10.0), light_car(),
                           start_at(0.0, 0.5, 0.5 * kPi, 5.0));
  testing::tires_off(&side);
  side.simulation.max_time = 0.6;
  const SimulationResult r = run_ok(side);
  ASSERT_TRUE(r.contact);
  EXPECT_GT(r.vehicles[1].last_contact.state.yaw_rate, 0.0);
  report("side impact behind V2's CG: V2 yaw rate after (rad/s)",
         r.vehicles[1].last_contact.state.yaw_rate);
}

// ---- Crush profiles in the case format's conventions ------------------------------------------

std::string profile_text(const SideCrush& c) {
  std::string text = "width " + std::to_string(c.width) + " offset " + std::to_string(c.offset) +
                     " max residual " + std::to_string(c.max_residual) + " C1..C6";
  for (double d : c.profile) text += " " + std::to_string(d);
  return text;
}

// V1 runs into the rear of a stationary V2 (both testing::crash_car()), 10 deg clockwise of
// V2's axis, its centreline 0.9 m left of V2's: V1's front-left corner leads and strikes V2's
// rear near its left end, which is crushed deepest. The case format puts C1 of a rear profile
// at the vehicle's LEFT end (NASS, DaCoTA, as for a front), so in V2's rear summary C1 is the
// deep end and the damage centre D is left of the centreline (y < 0).
TEST(CrushProfile, RearImpactOnTheLeftIsDeepestAtC1) {
  const Scenario scenario = two_body(crash_car("V1"), start_at(-4.62, -0.9, 10.0 * kDegToRad, 10.0),
                                     crash_car("V2"), start_at(0.0, 0.0, 0.0, 0.0));
  const SimulationResult r = run_ok(scenario);
  ASSERT_TRUE(r.contact);
  const SideCrush& rear = r.vehicles[1].crush[static_cast<int>(Side::Rear)];
  ASSERT_TRUE(rear.damaged) << profile_text(rear);
  report("rear-left impact: V2 rear " + profile_text(rear), rear.profile[0]);
  EXPECT_LT(rear.offset, -0.2) << profile_text(rear);
  EXPECT_GT(rear.profile[0], rear.profile[5] + 0.05) << profile_text(rear);
  for (double depth : rear.profile) {
    EXPECT_LE(depth, rear.profile[0] + 1e-9) << profile_text(rear);
    EXPECT_LE(depth, rear.max_residual + 1e-9) << profile_text(rear);
  }
}

// Perpendicular residual crush of each of a side's vectors (the crush of its own surface), by
// bearing: residual radial crush times the obliquity face / rho0 (core/collision.md).
struct VectorCrush {
  double along = 0;  // undeformed position along the side (front: y)
  double crush = 0;  // m
};
std::vector<VectorCrush> own_crush(const Periphery& p, Side side) {
  std::vector<VectorCrush> out;
  for (int k = 0; k < p.count(); ++k) {
    if (p.vector_side[k] != side) continue;
    const Vec2 end = p.undeformed[k] * p.direction[k];
    const bool across = side == Side::Front || side == Side::Rear;
    const double obliquity = face_distance(p, side) / p.undeformed[k];
    out.push_back({across ? end.y() : end.x(), p.residual_crush(k) * obliquity});
  }
  return out;
}

// V1 (stationary) is struck at its front-left corner by V2 driving along +Y at 45 deg to it.
// Both the front and the left side are crushed at the corner. A crush station on a side reads
// that side's own surface: no front profile value may exceed the front's deepest residual
// crush (the left side, crushed deeper behind the corner, is not the front's crush), the
// same for the left side, and C1 of the front, at the left end of its damage, equals the
// residual crush of the front's own vector there.
TEST(CrushProfile, CornerStationsReadTheSidesOwnSurface) {
  const Scenario scenario = two_body(
      crash_car("V1"), start_at(0.0, 0.0, 0.0, 0.0), crash_car("V2"),
      start_at(2.1 + 2.2 * std::sqrt(0.5), -0.9 - 2.2 * std::sqrt(0.5), 135.0 * kDegToRad, 12.0));
  const SimulationResult r = run_ok(scenario);
  ASSERT_TRUE(r.contact);
  for (Side side : {Side::Front, Side::Left}) {
    const SideCrush& c = r.vehicles[0].crush[static_cast<int>(side)];
    const std::string name(kSideNames[static_cast<int>(side)]);
    ASSERT_TRUE(c.has_profile) << name << " " << profile_text(c);
    report("corner impact: V1 " + name + " " + profile_text(c), c.max_residual);
    for (double depth : c.profile) EXPECT_LE(depth, c.max_residual + 1e-9) << name;
  }
  const SideCrush& front = r.vehicles[0].crush[static_cast<int>(Side::Front)];
  // The damage reaches the front's leftmost vector (the corner), where C1 lies.
  const std::vector<VectorCrush> vectors = own_crush(r.peripheries[0], Side::Front);
  const auto corner = std::min_element(
      vectors.begin(), vectors.end(),
      [](const VectorCrush& a, const VectorCrush& b) { return a.along < b.along; });
  EXPECT_NEAR(front.offset - 0.5 * front.width, corner->along, 1e-9);
  EXPECT_NEAR(front.profile[0], corner->crush, 1e-9);
  EXPECT_GT(front.profile[0], 0.02);
}

}  // namespace
}  // namespace smacfit
