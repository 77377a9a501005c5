// Physics tests of the SMAC collision model (core/collision.h) inside the engine
// (core/simulate.h), the run: the collision step's convergence, determinism, the first
// collision of RICSAC 1, side-slap and the step switching, no allocation in the collision step;
// in the executable of collision_test.cpp.
// Every expected value is a conservation law or an analytic relation derived in the comment of its
// test, never a number copied from a run; measured accuracies are printed ("[ measured ]") so the
// log documents them. SAE frame throughout: X up the page, Y to the right, headings and yaw rates
// positive clockwise seen from above; vehicle x forward, y right. The reference car and the
// pressure law the checks rely on: tests/physics/collision_test.cpp; the scenarios the three
// files share: tests/support/collision_test_support.h.
#include <gtest/gtest.h>

#include <bit>
#include <cstdint>
#include <string>
#include <vector>

#include "core/collision.h"
#include "core/scenario.h"
#include "core/simulate.h"
#include "tests/support/collision_test_support.h"
#include "tests/support/counting_allocator.h"  // defines this executable's operator new
#include "tests/support/physics_test_support.h"
#include "tests/support/test_scenarios.h"
#include "tools/case/case_reader.h"

namespace smacfit {
namespace {

using testing::crash_car;
using testing::oblique;
using testing::offset_frontal;
using testing::report;
using testing::run_ok;
using testing::start_at;
using testing::two_body;

// ---- 6. Step convergence
// -------------------------------------------------------------------------

// The collision pulse is integrated with dt_collision; halving it must change the delta-Vs by
// less than 1 % (the issue), at each of two successive halvings (1 -> 0.5 -> 0.25 ms).
TEST(Convergence, HalvingTheCollisionStepChangesDeltaVByLessThanOnePercent) {
  const std::vector<std::pair<std::string, Scenario>> cases = {{"oblique", oblique()},
                                                               {"offset", offset_frontal()}};
  for (const auto& [name, configuration] : cases) {
    std::vector<SimulationResult> results;
    for (double dt : {1e-3, 5e-4, 2.5e-4}) {
      Scenario scenario = configuration;
      scenario.simulation.dt_collision = dt;
      results.push_back(run_ok(scenario));
    }
    for (int i = 0; i < 2; ++i) {
      const double d0 = results[0].vehicles[i].delta_v;
      const double d1 = results[1].vehicles[i].delta_v;
      const double d2 = results[2].vehicles[i].delta_v;
      EXPECT_NEAR(d1, d0, 0.01 * d1) << name << " V" << i + 1;
      EXPECT_NEAR(d2, d1, 0.01 * d2) << name << " V" << i + 1;
      report(name + " V" + std::to_string(i + 1) + ": delta-V change 1 ms -> 0.5 ms",
             d1 / d0 - 1.0);
      report(name + " V" + std::to_string(i + 1) + ": delta-V change 0.5 ms -> 0.25 ms",
             d2 / d1 - 1.0);
    }
  }
}

// ---- 7. Determinism
// --------------------------------------------------------------------------------

bool same_bits(double a, double b) {
  return std::bit_cast<std::uint64_t>(a) == std::bit_cast<std::uint64_t>(b);
}

bool same_state(const VehicleState& a, const VehicleState& b) {
  return same_bits(a.position.x(), b.position.x()) && same_bits(a.position.y(), b.position.y()) &&
         same_bits(a.heading, b.heading) && same_bits(a.velocity.x(), b.velocity.x()) &&
         same_bits(a.velocity.y(), b.velocity.y()) && same_bits(a.yaw_rate, b.yaw_rate);
}

// simulate() is a pure function of the Scenario: two runs of a collision with tires on must agree
// bit for bit in every output (states, impulses, crush, energy, contacts).
TEST(Determinism, CollisionRunsAreBitIdentical) {
  const Scenario scenario = oblique();
  const SimulationResult a = run_ok(scenario);
  const SimulationResult b = run_ok(scenario);
  ASSERT_EQ(a.steps, b.steps);
  EXPECT_TRUE(same_bits(a.end_time, b.end_time));
  EXPECT_TRUE(same_bits(a.energy.crush, b.energy.crush));
  EXPECT_TRUE(same_bits(a.energy.friction, b.energy.friction));
  EXPECT_TRUE(same_bits(a.energy.restitution, b.energy.restitution));
  ASSERT_EQ(a.contacts.size(), b.contacts.size());
  for (std::size_t c = 0; c < a.contacts.size(); ++c) {
    EXPECT_TRUE(same_bits(a.contacts[c].start, b.contacts[c].start));
    EXPECT_TRUE(same_bits(a.contacts[c].end, b.contacts[c].end));
  }
  for (int i = 0; i < 2; ++i) {
    const VehicleOutcome& x = a.vehicles[i];
    const VehicleOutcome& y = b.vehicles[i];
    EXPECT_TRUE(same_state(x.final_state, y.final_state));
    EXPECT_TRUE(same_state(x.last_contact.state, y.last_contact.state));
    EXPECT_TRUE(same_bits(x.delta_v, y.delta_v) && same_bits(x.pdof, y.pdof));
    EXPECT_TRUE(same_bits(x.impulse.x(), y.impulse.x()) && same_bits(x.impulse.y(), y.impulse.y()));
    const Periphery& p = a.peripheries[i];
    const Periphery& q = b.peripheries[i];
    ASSERT_EQ(p.count(), q.count());
    for (int k = 0; k < p.count(); ++k) {
      ASSERT_TRUE(same_bits(p.deepest[k], q.deepest[k]) &&
                  same_bits(p.free_length[k], q.free_length[k]))
          << i << " " << k;
    }
  }
}

// ---- 8. RICSAC 1
// -------------------------------------------------------------------------------------

// cases/ricsac-01.yaml (60 deg front-to-side, Chevelle 2096 kg into Pinto 1398 kg, 8.8 m/s each).
// Measured (tests/data/ricsac-public.md, Neades 2011 Table 5.3): delta-V 5.27-5.5 m/s (V1) and
// 6.6-7.55 m/s (V2) corrected to the CG. A SMAC collision pulse of two cars lasts about 0.1 s:
// the first contact must last 80-200 ms. Bands: the measured range widened by 25 % on each side.
// Why 25 %: the case's geometry is class-default and its CG position and Kv are assumed or
// energy-matched (CRASH3-class stiffness errors are "tens of percent", design note F14), and the
// measurements themselves violate m1 dV1 = m2 dV2 by 8-16 % (2096 x 5.27 = 11 046 N s against
// 1398 x 6.62 = 9 255 N s), which any impulse model satisfies exactly, so no model can fit both
// cars closer than about 8 %. That exact impulse relation is asserted too.
TEST(Ricsac, FirstCollisionDurationAndDeltaVsAreRealistic) {
  const CaseReadResult read =
      read_case_file(std::string(SMACFIT_SOURCE_DIR) + "/cases/ricsac-01.yaml");
  ASSERT_TRUE(read.ok()) << (read.diagnostics.empty() ? "" : read.diagnostics[0].to_string());
  const Scenario& scenario = read.case_file.scenario;
  const SimulationResult result = run_ok(scenario);
  ASSERT_FALSE(result.contacts.empty());
  const double duration = result.contacts[0].end - result.contacts[0].start;
  EXPECT_GE(duration, 0.080);
  EXPECT_LE(duration, 0.200);
  const double dv1 = result.vehicles[0].delta_v;
  const double dv2 = result.vehicles[1].delta_v;
  EXPECT_GE(dv1, 0.75 * 5.27);
  EXPECT_LE(dv1, 1.25 * 5.5);
  EXPECT_GE(dv2, 0.75 * 6.6);
  EXPECT_LE(dv2, 1.25 * 7.55);
  const double m1 = scenario.vehicles[0].mass;
  const double m2 = scenario.vehicles[1].mass;
  EXPECT_NEAR(m1 * dv1, m2 * dv2, 1e-9 * m1 * dv1);
  report("RICSAC 1: first contact duration (s)", duration);
  report("RICSAC 1: delta-V V1 (m/s), measured 5.27-5.5", dv1);
  report("RICSAC 1: delta-V V2 (m/s), measured 6.6-7.55", dv2);
}

// ---- 9. Side-slap and step switching
// ---------------------------------------------------------------

// A step of the run as seen by an observer: the record at time t carries the step that arrived
// at t (dt) and the phase of the step that starts at t.
struct StepSample {
  double time = 0;
  double dt = 0;
  Phase phase = Phase::Trajectory;
  bool contact = false;
};

class StepSampler : public StepObserver {
 public:
  void record(const StepRecord& step) override {
    samples.push_back({step.time, step.dt, step.phase, step.contact});
  }
  std::vector<StepSample> samples;
};

// Offset frontal of identical cars at 15 m/s each with the left-front corners overlapping by
// 0.45 m, tires on. The corner impact pushes each car's front toward the other's side (force
// along -x at y < 0: M = -y Fx < 0, both yaw counter-clockwise), so as they pass their sides
// swing together: a second contact (side-slap) after a gap of more than the 10 ms that bridges
// flicker must be recorded as a second ContactInterval.
Scenario side_slap() {
  const double y = 0.9 - 0.45 / 2.0;
  Scenario scenario = two_body(crash_car("V1"), start_at(-2.6, -y, 0.0, 15.0), crash_car("V2"),
                               start_at(2.6, y, kPi, 15.0));
  scenario.simulation.max_time = 1.5;
  return scenario;
}

struct StepCounts {
  int collision = 0;         // contact steps taken with dt_collision
  int late_onset = 0;        // contact steps taken with a longer step
  int separation = 0;        // steps in a separation window taken with dt_separation
  int trajectory_after = 0;  // steps after the last window taken with dt_trajectory
};

// Checks the step size and phase of every step against the SMAC rule: dt_collision while in
// contact; dt_separation from the end of a contact for separation_window; dt_trajectory after
// the window. The engine tests for contact before it chooses the step, so both switches take
// effect at the step where contact begins or ends; a contact step with a longer step would be
// counted as a late onset.
StepCounts check_steps(const std::vector<StepSample>& s, const SimulationSettings& sim,
                       double end_time) {
  StepCounts counts;
  double last_end = -1e9;  // start of the current separation window (first record out of contact)
  for (std::size_t i = 0; i + 1 < s.size(); ++i) {
    const double dt = s[i + 1].dt;  // the step from s[i].time to s[i + 1].time
    EXPECT_NEAR(s[i + 1].time - s[i].time, dt, 1e-12) << i;
    const bool after_contact = i > 0 && s[i - 1].contact;
    if (!s[i].contact && after_contact) last_end = s[i].time;
    if (s[i].contact) {
      EXPECT_EQ(s[i].phase, Phase::Collision) << s[i].time;
      if (dt == sim.dt_collision) {
        ++counts.collision;
      } else {
        ++counts.late_onset;
        EXPECT_FALSE(after_contact) << s[i].time;  // only the first step of a contact
        EXPECT_EQ(dt, sim.dt_separation) << s[i].time;
      }
    } else if (s[i].time < last_end + sim.separation_window - 1e-9) {
      EXPECT_EQ(s[i].phase, Phase::Separation) << s[i].time;
      EXPECT_EQ(dt, sim.dt_separation) << s[i].time;
      ++counts.separation;
    } else if (last_end > 0 && s[i + 1].time < end_time - 1e-9) {
      EXPECT_EQ(s[i].phase, Phase::Trajectory) << s[i].time;
      EXPECT_EQ(dt, sim.dt_trajectory) << s[i].time;
      ++counts.trajectory_after;
    }
  }
  return counts;
}

// Steps: dt_collision (1 ms) in contact, dt_separation (5 ms) for separation_window (0.25 s)
// after each contact, dt_trajectory (10 ms) after the window (check_steps).
TEST(SideSlap, SecondContactIsASecondIntervalAndStepsFollowThePhase) {
  const Scenario scenario = side_slap();
  StepSampler sampler;
  const SimulationResult result = run_ok(scenario, &sampler);
  ASSERT_GE(result.contacts.size(), 2u);
  const ContactInterval& first = result.contacts[0];
  const ContactInterval& second = result.contacts[1];
  EXPECT_GT(second.start - first.end, 0.010);
  EXPECT_LT(second.start, first.end + scenario.simulation.separation_window);
  report("side-slap: first contact start (s)", first.start);
  report("  first contact end (s)", first.end);
  report("  second contact start (s)", second.start);
  report("  second contact end (s)", second.end);

  const StepCounts counts = check_steps(sampler.samples, scenario.simulation, result.end_time);
  const SimulationSettings& sim = scenario.simulation;
  EXPECT_GT(counts.collision, 100);
  EXPECT_GE(counts.separation, static_cast<int>(sim.separation_window / sim.dt_separation) - 2);
  EXPECT_GT(counts.trajectory_after, 0);
  // Every contact, the side-slap included, starts on the collision step.
  EXPECT_EQ(counts.late_onset, 0);
  report("side-slap: contact steps with dt_separation (late onset)", counts.late_onset);
}

// A contact that begins inside a separation window (a side-slap) is integrated with the
// collision step from its first step: the engine tests for contact before choosing the step.
TEST(SideSlap, EveryContactStepUsesTheCollisionStep) {
  const Scenario scenario = side_slap();
  StepSampler sampler;
  const SimulationResult result = run_ok(scenario, &sampler);
  EXPECT_EQ(check_steps(sampler.samples, scenario.simulation, result.end_time).late_onset, 0);
}

// ---- 10. No allocation in the collision step
// ----------------------------------------------------------

// The interface search uses the pair's preallocated workspace, so the number of heap allocations
// of a run does not depend on how many collision steps it takes: a soft pair (Kv = 2e5 N/m^2,
// pulse about sqrt(10) times longer) and a stiff pair (2e6 N/m^2) in the same offset frontal,
// same run length, no observer, must allocate exactly as often (setup and result only).
TEST(Allocation, CollisionStepDoesNotAllocate) {
  auto allocations_for = [](double kv, long* contact_steps) {
    Scenario scenario = two_body(crash_car("V1", kv), start_at(-2.5, -0.6, 0.0, 12.0),
                                 crash_car("V2", kv), start_at(2.5, 0.6, kPi, 10.0));
    scenario.vehicles[1].mass = 1200.0;
    scenario.vehicles[1].yaw_inertia = 1900.0;
    scenario.simulation.max_time = 1.0;
    const testing::CountedRun run = testing::run_counting_allocations(scenario);
    const SimulationResult& result = run.result;
    EXPECT_EQ(result.status, RunStatus::Completed) << result.message();
    // The offset frontal may end with a brief side-slap; every contact counts below.
    EXPECT_GE(result.contacts.size(), 1u);
    double duration = 0;
    for (const ContactInterval& c : result.contacts) duration += c.end - c.start;
    *contact_steps = std::lround(duration / scenario.simulation.dt_collision);
    return run.allocations;
  };
  long soft_steps = 0;
  long stiff_steps = 0;
  const long soft = allocations_for(2.0e5, &soft_steps);
  const long stiff = allocations_for(2.0e6, &stiff_steps);
  EXPECT_GT(soft_steps, stiff_steps + 30);
  EXPECT_GT(soft, 0);
  EXPECT_EQ(soft, stiff) << "collision steps " << soft_steps << " vs " << stiff_steps;
  report("allocations per run, soft pair", static_cast<double>(soft));
  report("allocations per run, stiff pair", static_cast<double>(stiff));
  report("collision steps soft / stiff",
         static_cast<double>(soft_steps) / static_cast<double>(stiff_steps));
}

}  // namespace
}  // namespace smacfit
