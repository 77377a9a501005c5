// Physics tests of the SMAC-87 dynamic weight transfer of the pitch mode inside the engine
// (core/steering.cpp, WeightTransfer); in the executable of extensions_steer_test.cpp.
// Each test checks measured quantities against an analytic expectation or a conservation law
// derived in its comment; measured values are printed ("[ measured ]") so the log documents them.
// SAE frame: X up the page, Y to the right, headings and yaw rates positive clockwise seen from
// above; vehicle x forward, y right (left = -y). What the three files share (the bit-for-bit
// comparison, the sliding car): tests/support/smac87_test_support.h.
//
// Reference car: testing::mid_size_car() (m = 1500 kg, Iz = 2500 kg m^2, 4.6 m x 1.8 m, CG 2.1 m
// behind the front bumper, a = 1.2 m, b = 1.5 m, L = 2.7 m, track 1.5 m); crash_car() adds a
// uniform Kv = 7e5 N/m^2 structure.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <limits>
#include <utility>
#include <vector>

#include "core/scenario.h"
#include "core/simulate.h"
#include "tests/support/physics_test_support.h"
#include "tests/support/smac87_test_support.h"
#include "tests/support/test_scenarios.h"

namespace smacfit {
namespace {

using testing::crash_car;
using testing::expect_identical;
using testing::kLF;
using testing::kLR;
using testing::kRF;
using testing::kRR;
using testing::report;
using testing::run_ok;
using testing::start_at;
using testing::two_body;

// ==== Weight transfer =======================================================================

// Per step of vehicle 0: the four tire loads used and the collision force along its x axis.
struct LoadSample {
  double time = 0;
  double dt = 0;
  std::array<double, kWheelCount> load{};
  double fx = 0;  // N, collision force along the vehicle's x axis over [time, time + dt]
  bool contact = false;
  double yaw_rate = 0;
};

class LoadObserver : public StepObserver {
 public:
  void record(const StepRecord& step) override {
    LoadSample sample;
    sample.time = step.time;
    const VehicleState& s = (*step.states)[0];
    for (int w = 0; w < kWheelCount; ++w) sample.load[w] = (*step.wheels)[0][w].load;
    const Vec2& f = (*step.collision_force)[0];
    sample.fx = f.x() * std::cos(s.heading) + f.y() * std::sin(s.heading);
    sample.contact = step.contact;
    sample.yaw_rate = s.yaw_rate;
    if (!samples.empty()) samples.back().dt = step.time - samples.back().time;
    samples.push_back(sample);
  }
  std::vector<LoadSample> samples;
};

// A crash_car square into a wide rigid barrier (collision_test's set-up: the wall's face 5 cm
// ahead of the bumper), tires off so that the car keeps rebounding and the run lasts, with
// weight transfer on.
Scenario barrier_impact(double speed, const WeightTransfer& transfer) {
  Vehicle car = crash_car("V1");
  car.weight_transfer = transfer;
  Scenario scenario =
      two_body(car, start_at(0.0, 0.0, 0.0, speed), testing::fixed_barrier("wall", 1.0, 20.0),
               start_at(2.65, 0.0, 0.0, 0.0));
  testing::tires_off(&scenario);
  scenario.simulation.max_time = 4.0;
  return scenario;
}

// A local extremum of samples y[k-1], y[k], y[k+1] refined by the parabola through them.
struct Peak {
  double time = 0;
  double value = 0;
};
Peak refine(const std::vector<double>& t, const std::vector<double>& y, std::size_t k) {
  const double h = t[k + 1] - t[k];
  const double denominator = y[k - 1] - 2.0 * y[k] + y[k + 1];
  const double shift = denominator == 0.0 ? 0.0 : 0.5 * (y[k - 1] - y[k + 1]) / denominator;
  return {t[k] + shift * h, y[k] - 0.25 * (y[k - 1] - y[k + 1]) * shift};
}

// 12. After separation nothing drives the pitch mode, so q obeys the free damped oscillator and
// so does the load moved, dW = (Omega^2 q + 2 zeta Omega q') / L, a fixed combination of q and
// q': dW = A exp(-zeta Omega t) cos(Omega_d t + phi), Omega_d = Omega sqrt(1 - zeta^2). Its
// maxima come exactly one damped period 1 / (f sqrt(1 - zeta^2)) apart, each
// exp(-2 pi zeta / sqrt(1 - zeta^2)) times the one before (likewise the minima).
// Tolerances: the pitch step is semi-implicit Euler, q'_n+1 = q'_n + (u - 2 zeta Omega q'_n -
// Omega^2 q_n) h, q_n+1 = q_n + q'_n+1 h, whose free update matrix
//   [[1 - 2 zeta Omega h, -Omega^2 h], [h (1 - 2 zeta Omega h), 1 - Omega^2 h^2]]
// has eigenvalues rho exp(+-i theta), rho^2 = 1 - 2 zeta Omega h (its determinant): the discrete
// free response is exactly a sampled damped sinusoid of period 2 pi h / theta, decaying by
// rho^(2 pi / theta) per period. At h = 2 ms that is 0.87178 s and 0.13795 against the
// continuous 0.87357 s and 0.13863: errors of -0.2 % and -0.5 %, both first order in h
// (2 zeta Omega h = 0.9 %). So the measured period and ratio must equal the discrete-map values
// to 1e-4 (the peaks are refined by a parabola through three samples), and the continuous
// formulas within 1 % and 2 %.
// Magnitude: the pulse is known from the recorded collision force, so by Duhamel's integral
// with the impulse response g(t) = exp(-zeta Omega t) sin(Omega_d t) / Omega_d of
// q'' + 2 zeta Omega q' + Omega^2 q = u, u = -F_x arm, the first peak of dW is predicted (2 %:
// the same first-order step error over the 0.14 s to the peak, and the staggered q').
// The load moves between the axles, so the four loads always sum to the weight (1e-12), and
// the clamp keeps every tire load >= 0: at 15 m/s with a 0.5 m arm the transfer asks for more
// than the rear axle carries and the rear tires are unloaded to exactly 0.
// A barrier impact at 4 m/s with the transfer on, its steps 2 ms after the contact: the loads
// of every step, and the maxima and minima of the front axle's load change dW after separation.
struct FreeOscillation {
  WeightTransfer transfer;
  Scenario scenario;
  LoadObserver observer;
  double separation = 0;  // s, the last contact's end
  double weight = 0;      // N
  std::vector<Peak> maxima;
  std::vector<Peak> minima;
};

FreeOscillation free_oscillation() {
  FreeOscillation run;
  run.transfer.enabled = true;
  run.scenario = barrier_impact(4.0, run.transfer);
  run.scenario.simulation.dt_trajectory = 0.002;
  run.scenario.simulation.dt_separation = 0.002;
  const SimulationResult result = run_ok(run.scenario, &run.observer);
  EXPECT_TRUE(result.contact);
  const Vehicle& car = run.scenario.vehicles[0];
  run.weight = car.mass * kGravity;
  const double static_front = run.weight * car.geometry.cg_to_rear_axle() / car.geometry.wheelbase;
  run.separation = result.vehicles[0].last_contact.time;
  std::vector<double> t;
  std::vector<double> dw;
  for (const LoadSample& s : run.observer.samples) {
    if (s.time < run.separation) continue;
    t.push_back(s.time);
    dw.push_back(s.load[kLF] + s.load[kRF] - static_front);
  }
  for (std::size_t k = 1; k + 1 < dw.size(); ++k) {
    if (dw[k] > dw[k - 1] && dw[k] >= dw[k + 1]) run.maxima.push_back(refine(t, dw, k));
    if (dw[k] < dw[k - 1] && dw[k] <= dw[k + 1]) run.minima.push_back(refine(t, dw, k));
  }
  return run;
}

// The largest |sum of the four loads - W| / W over a run's steps, and its least tire load.
std::pair<double, double> load_sum_error_and_least_load(const LoadObserver& observer,
                                                        double weight) {
  double worst = 0;
  double least = std::numeric_limits<double>::infinity();
  for (const LoadSample& s : observer.samples) {
    const double sum = s.load[0] + s.load[1] + s.load[2] + s.load[3];
    worst = std::max(worst, std::abs(sum - weight) / weight);
    least = std::min({least, s.load[0], s.load[1], s.load[2], s.load[3]});
  }
  return {worst, least};
}

TEST(WeightTransfer, DecaysAsAFreeDampedOscillatorAfterSeparation) {
  const FreeOscillation run = free_oscillation();
  const auto [worst_sum, min_load] = load_sum_error_and_least_load(run.observer, run.weight);
  EXPECT_LT(worst_sum, 1e-12);
  EXPECT_GT(min_load, 0.0);  // no clamping in this case: the free oscillator holds
  double last_contact = 0;
  for (const LoadSample& s : run.observer.samples) {
    if (s.contact) last_contact = s.time + s.dt;
  }
  EXPECT_LE(last_contact, run.separation + 1e-9);
  const std::vector<Peak>& maxima = run.maxima;
  const std::vector<Peak>& minima = run.minima;
  ASSERT_GE(maxima.size(), 2u);
  ASSERT_GE(minima.size(), 2u);
  EXPECT_GT(maxima[0].value, 0.0);  // a frontal impact loads the front
  const double zeta = run.transfer.damping_ratio;
  const double omega = 2.0 * kPi * run.transfer.frequency;
  const double period = 1.0 / (run.transfer.frequency * std::sqrt(1.0 - zeta * zeta));
  const double ratio = std::exp(-2.0 * kPi * zeta / std::sqrt(1.0 - zeta * zeta));
  const double max_ratio = maxima[1].value / maxima[0].value;
  const double min_ratio = minima[1].value / minima[0].value;
  EXPECT_NEAR(maxima[1].time - maxima[0].time, period, 0.01 * period);
  EXPECT_NEAR(minima[1].time - minima[0].time, period, 0.01 * period);
  EXPECT_NEAR(max_ratio, ratio, 0.02 * ratio);
  EXPECT_NEAR(min_ratio, ratio, 0.02 * ratio);
  // The discrete map's eigenvalue lambda = rho exp(i theta) (trace 2 rho cos theta).
  const double h = run.scenario.simulation.dt_trajectory;
  const double d = 1.0 - 2.0 * zeta * omega * h;
  const double trace = d + 1.0 - omega * omega * h * h;
  const double rho = std::sqrt(d);
  const double theta = std::acos(0.5 * trace / rho);
  const double discrete_period = 2.0 * kPi * h / theta;
  const double discrete_ratio = std::pow(rho, 2.0 * kPi / theta);
  EXPECT_NEAR(maxima[1].time - maxima[0].time, discrete_period, 1e-4 * discrete_period);
  EXPECT_NEAR(minima[1].time - minima[0].time, discrete_period, 1e-4 * discrete_period);
  EXPECT_NEAR(max_ratio, discrete_ratio, 1e-4 * discrete_ratio);
  EXPECT_NEAR(min_ratio, discrete_ratio, 1e-4 * discrete_ratio);
  report("transfer: separation (s)", run.separation);
  report("transfer: period between maxima (s)", maxima[1].time - maxima[0].time);
  report("transfer: period between minima (s)", minima[1].time - minima[0].time);
  report("transfer: 1 / (f sqrt(1 - zeta^2)) (s)", period);
  report("transfer: discrete-map period (s)", discrete_period);
  report("transfer: ratio of maxima", max_ratio);
  report("transfer: ratio of minima", min_ratio);
  report("transfer: exp(-2 pi zeta / sqrt(1 - zeta^2))", ratio);
  report("transfer: discrete-map ratio", discrete_ratio);
  report("transfer: worst |sum of loads - W| / W", worst_sum);
}

// The first peak of dW from the recorded collision force by Duhamel's integral (see above).
TEST(WeightTransfer, FirstPeakIsTheDuhamelIntegralOfTheCollisionForce) {
  const FreeOscillation run = free_oscillation();
  ASSERT_FALSE(run.maxima.empty());
  const double zeta = run.transfer.damping_ratio;
  const double omega = 2.0 * kPi * run.transfer.frequency;
  const double sigma = zeta * omega;
  const double omega_d = omega * std::sqrt(1.0 - zeta * zeta);
  // Each step's force as an impulse at the step's midpoint (error O((Omega dt)^2)).
  double q = 0;
  double q_rate = 0;
  const double when = run.maxima[0].time;
  for (const LoadSample& s : run.observer.samples) {
    if (!s.contact || s.fx == 0.0) continue;
    const double impulse = -s.fx * run.transfer.arm * s.dt;
    const double tau = when - (s.time + 0.5 * s.dt);
    const double decay = std::exp(-sigma * tau);
    q += impulse * decay * std::sin(omega_d * tau) / omega_d;
    q_rate +=
        impulse * decay * (std::cos(omega_d * tau) - sigma / omega_d * std::sin(omega_d * tau));
  }
  const double predicted = (omega * omega * q + 2.0 * zeta * omega * q_rate) /
                           run.scenario.vehicles[0].geometry.wheelbase;
  EXPECT_NEAR(run.maxima[0].value, predicted, 0.02 * predicted);
  report("transfer: first peak dW (N)", run.maxima[0].value);
  report("transfer: Duhamel prediction at that time (N)", predicted);
  report("transfer: first peak at (s)", run.maxima[0].time);
}

// Severe: at 15 m/s with a 0.5 m arm the transfer asks for more than the rear axle carries; the
// clamp unloads the rear tires to exactly 0 and the four loads still sum to the weight.
TEST(WeightTransfer, ClampUnloadsTheRearAxleInASevereImpact) {
  WeightTransfer strong;
  strong.enabled = true;
  strong.arm = 0.5;
  const Scenario scenario = barrier_impact(15.0, strong);
  LoadObserver severe;
  const SimulationResult hard = run_ok(scenario, &severe);
  ASSERT_TRUE(hard.contact);
  const double weight = scenario.vehicles[0].mass * kGravity;
  const auto [worst, lowest] = load_sum_error_and_least_load(severe, weight);
  int unloaded = 0;
  for (const LoadSample& s : severe.samples) unloaded += s.load[kLR] == 0.0 && s.load[kRR] == 0.0;
  EXPECT_GE(lowest, 0.0);
  EXPECT_GT(unloaded, 0);
  EXPECT_LT(worst, 1e-12);
  report("transfer, severe: steps with the rear axle unloaded", unloaded);
}

// 13. Yaw resistance drops while the transfer acts. The front-heavy reference car (a = 1.2 m
// < b = 1.5 m) strikes a rigid 0.3 m pole with the left 0.35 m of its front at 15 m/s; the
// frontal force at its left corner turns it counter-clockwise, and it leaves the pole still
// rolling forward at about 9 m/s while spinning. Its tires then slow the spin by the moment of
// their side forces: spinning counter-clockwise while moving forward, the rear tires slide
// outward at a large slip angle (v + |r| b over u) and their saturated forces, mu F_r at the
// lever b, resist the spin, while the front tires' smaller slip (v - |r| a over u) gives forces
// that push the same way at the lever a and so drive the spin. Moving dW from the rear axle to
// the front weakens the first and strengthens the second. (In a pure spin about the CG the
// change would be mu dW (rho_f - rho_r), also a loss for a < b, the front wheels being nearer
// the CG.) So over the 0.3 s after separation the yaw rate falls less with weight transfer than
// without. The transfer acts during the 0.3 s of contact too, so the two runs separate with
// different yaw rates (both shown); the front stays loaded over the interval (mean dW > 0), and
// no tire is unloaded.
TEST(WeightTransfer, YawResistanceDropsWhileTheTransferActs) {
  auto run = [](bool enabled, LoadObserver* observer) {
    Vehicle car = crash_car("V1");
    car.weight_transfer.enabled = enabled;
    Scenario scenario =
        two_body(car, start_at(0.0, 0.0, 0.0, 15.0), testing::fixed_barrier("pole", 0.3, 0.3),
                 start_at(2.3, -0.7, 0.0, 0.0));
    scenario.simulation.max_time = 3.0;
    return run_ok(scenario, observer);
  };
  struct Drop {
    double at_separation = 0;
    double later = 0;
    double mean_transfer = 0;
    double lowest_load = std::numeric_limits<double>::infinity();
  };
  const Vehicle reference = crash_car("V1");
  const double static_front = reference.mass * kGravity * reference.geometry.cg_to_rear_axle() /
                              reference.geometry.wheelbase;
  auto measure = [static_front](const SimulationResult& result, const LoadObserver& observer) {
    Drop drop;
    const double t0 = result.vehicles[0].primary_separation.time;
    drop.at_separation = result.vehicles[0].primary_separation.state.yaw_rate;
    int n = 0;
    for (const LoadSample& s : observer.samples) {
      drop.lowest_load = std::min({drop.lowest_load, s.load[0], s.load[1], s.load[2], s.load[3]});
      if (s.time < t0 || s.time > t0 + 0.3 + 1e-9) continue;
      EXPECT_FALSE(s.contact) << s.time;
      drop.later = s.yaw_rate;
      drop.mean_transfer += s.load[kLF] + s.load[kRF] - static_front;
      ++n;
    }
    EXPECT_GT(n, 10);
    drop.mean_transfer /= std::max(n, 1);
    return drop;
  };
  LoadObserver with_observer;
  LoadObserver without_observer;
  const SimulationResult with = run(true, &with_observer);
  const SimulationResult without = run(false, &without_observer);
  ASSERT_TRUE(with.contact);
  ASSERT_TRUE(without.contact);
  ASSERT_EQ(with.contacts.size(), 1u);
  ASSERT_EQ(without.contacts.size(), 1u);
  const Drop a = measure(with, with_observer);
  const Drop b = measure(without, without_observer);
  EXPECT_LT(a.at_separation, -0.5);  // spinning counter-clockwise
  EXPECT_LT(b.at_separation, -0.5);
  EXPECT_GT(a.mean_transfer, 200.0);  // the front is loaded over the interval
  EXPECT_NEAR(b.mean_transfer, 0.0, 1e-9);
  EXPECT_GT(a.lowest_load, 0.0);
  const double fall_with = std::abs(a.at_separation) - std::abs(a.later);
  const double fall_without = std::abs(b.at_separation) - std::abs(b.later);
  EXPECT_GT(fall_without, 0.0);
  EXPECT_LT(fall_with, 0.5 * fall_without);
  report("spin: yaw rate at separation with transfer (rad/s)", a.at_separation);
  report("spin: yaw rate at separation without (rad/s)", b.at_separation);
  report("spin: fall of |r| over 0.3 s with transfer (rad/s)", fall_with);
  report("spin: fall of |r| over 0.3 s without (rad/s)", fall_without);
  report("spin: mean dW over the 0.3 s (N)", a.mean_transfer);
  report("spin: lowest tire load with transfer (N)", a.lowest_load);
}

// 14. Weight transfer disabled, whatever its parameters, leaves every double unchanged.
TEST(WeightTransfer, DisabledIsBitIdenticalToThePlainVehicle) {
  Scenario plain = barrier_impact(8.0, WeightTransfer{});
  plain.surface.friction = 0.75;  // tires on
  plain.vehicles[0].tires.rolling_resistance = 0.01;
  Scenario disabled = plain;
  WeightTransfer& transfer = disabled.vehicles[0].weight_transfer;
  transfer.enabled = false;
  transfer.arm = 1.0;
  transfer.frequency = 5.0;
  transfer.damping_ratio = 0.9;
  const SimulationResult a = run_ok(plain);
  const SimulationResult b = run_ok(disabled);
  ASSERT_TRUE(a.contact);
  expect_identical(a, b);
}

}  // namespace
}  // namespace smacfit
