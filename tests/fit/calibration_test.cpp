// The calibration study of the fit's error bars (fit/fit.md, "Calibration"): synthetic
// collisions whose truth the fit does not share. Each case's truth run uses a stiffness factor
// per vehicle, a restitution factor, an inter-vehicle friction and a road friction drawn from
// the default priors; its evidence carries measurement noise of its stated sigmas and, on the
// crush, the model error the metric assumes (a common offset and a shape error per station).
// The fit is given the nominal model (every factor 1, the case's frictions), the default
// nuisance parameters and the CRASH3 seed, as `smacfit fit` would run it.
//
// Reported: the share of true impact speeds within 1 and 2 of their fitted sd (target about
// 68 % and at least 90 %), the median relative error, the share of fits called good. The test
// fails below 60 % or above 85 % within 1 sd, below 90 % within 2 sd, or when fewer than 80 %
// of the fits are called good. The truth is drawn from the fit's own priors: this checks that
// the error bars are what they claim under the model's stated uncertainty, not the model's
// fidelity to real crashes (tests/validation.md does that). It is the project's longest test
// (label `long`): 40 fits.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <random>
#include <string>
#include <vector>

#include "fit/crash3_seed.h"
#include "fit/fitter.h"
#include "fit/parameters.h"
#include "fit/residuals.h"
#include "tests/support/synthetic_evidence.h"
#include "tests/support/test_scenarios.h"

namespace smacfit {
namespace {

void report(const std::string& what, double value) {
  std::printf("[ measured ] %s = %.6g\n", what.c_str(), value);
}

constexpr int kCases = 40;

struct CalibrationCase {
  std::string name;
  Scenario nominal;            // the model the fit assumes, with the evidence
  std::vector<double> speeds;  // the true impact speeds, m/s
};

// The impact configurations the study cycles through: V1 always strikes with its front.
enum class Configuration { FrontToSide90, FrontToSide60, RearEnd, HeadOnOblique };

// Case k of the study, from its own generator (seeded by k): configuration, speeds, masses,
// braking, the true model inputs and the evidence.
CalibrationCase make_case(int k) {
  std::mt19937_64 rng(7'000'001ULL + 7919ULL * static_cast<std::uint64_t>(k));
  std::uniform_real_distribution<double> uniform(0.0, 1.0);
  std::normal_distribution<double> normal(0.0, 1.0);
  const auto between = [&](double lo, double hi) { return lo + (hi - lo) * uniform(rng); };

  Vehicle v1 = testing::crash3_car("V1");
  Vehicle v2 = testing::crash3_car("V2");
  for (Vehicle* v : {&v1, &v2}) {
    const double mass_factor = between(0.75, 1.35);
    v->mass *= mass_factor;
    v->yaw_inertia *= mass_factor;
    testing::brake_all(v, between(0.3, 0.9));
  }
  const auto configuration = static_cast<Configuration>(k % 4);
  double speed1 = between(8.0, 20.0);
  double speed2 = between(4.0, 14.0);
  double x = 0, y = 0, heading = 0;
  Side struck = Side::Right;
  std::string name;
  switch (configuration) {
    case Configuration::FrontToSide90:
      heading = 90.0 + between(-8.0, 8.0);
      x = 2.1 + 0.9 + 0.25;
      y = between(-1.0, 0.6);
      struck = Side::Right;
      name = "front-to-side 90";
      break;
    case Configuration::FrontToSide60:
      heading = -60.0 + between(-8.0, 8.0);
      x = 2.1 + 1.25 + 0.2;
      y = between(-0.2, 0.8);
      struck = Side::Left;
      name = "front-to-side 60";
      break;
    case Configuration::RearEnd:
      heading = between(-8.0, 8.0);
      x = 2.1 + 2.5 + 0.2;
      y = between(-0.8, 0.8);
      speed2 = between(0.0, std::max(0.0, speed1 - 5.0));
      struck = Side::Rear;
      name = "rear-end";
      break;
    case Configuration::HeadOnOblique:
      heading = 180.0 + between(-15.0, 15.0);
      x = 2.1 + 2.1 + 0.5;
      y = between(-1.0, 1.0);
      speed1 = between(6.0, 14.0);
      struck = Side::Front;
      name = "head-on oblique";
      break;
  }
  Scenario nominal = testing::two_body(v1, testing::start_at(0, 0, 0, speed1), v2,
                                       testing::start_at(x, y, heading * kDegToRad, speed2));
  nominal.simulation.max_time = 15.0;

  // The truth: the nominal model with its uncertain inputs drawn from the default priors.
  Scenario truth = nominal;
  for (Vehicle& v : truth.vehicles) {
    scale_stiffness(&*v.structure, std::exp(kStiffnessLogSd * normal(rng)));
  }
  const double restitution = std::exp(kRestitutionLogSd * normal(rng));
  for (Vehicle& v : truth.vehicles) scale_restitution(&*v.structure, restitution);
  truth.simulation.inter_vehicle_friction = std::clamp(
      nominal.simulation.inter_vehicle_friction + kInterVehicleFrictionSd * normal(rng), 0.05, 1.0);
  truth.surface.friction =
      nominal.surface.friction * (1.0 + kSurfaceFrictionRelativeSd * normal(rng));

  const SimulationResult r = simulate(truth);
  EXPECT_EQ(r.status, RunStatus::Completed) << name << " " << k;
  EXPECT_TRUE(r.contact) << name << " " << k;

  // Evidence: both crush profiles always; rest positions, departures (direction and speed) or
  // both, in turn.
  Evidence& e = nominal.evidence;
  const ResidualOptions model_error;
  for (const auto& [vehicle, side] : {std::pair{0, Side::Front}, std::pair{1, struck}}) {
    CrushEvidence c = testing::crush_from(truth, r, vehicle, side);
    const double deepest = *std::max_element(c.depths.begin(), c.depths.end());
    const double offset = model_error.crush_offset_sd * normal(rng);
    for (double& d : c.depths) {
      d +=
          offset + c.sigma * normal(rng) + model_error.crush_shape_fraction * deepest * normal(rng);
    }
    e.crush.push_back(c);
  }
  const int evidence_kind = (k / 4) % 3;
  if (evidence_kind != 1) {
    for (int v = 0; v < 2; ++v) {
      RestEvidence rest = testing::rest_from(r, v);
      rest.position += Vec2(rest.sigma_position * normal(rng), rest.sigma_position * normal(rng));
      *rest.heading += rest.sigma_heading * normal(rng);
      e.rest.push_back(rest);
    }
  }
  if (evidence_kind != 0) {
    for (int v = 0; v < 2; ++v) {
      DepartureEvidence d = testing::departure_from(r, v, true);
      d.direction += d.sigma_direction * normal(rng);
      *d.speed = std::max(0.0, *d.speed + d.sigma_speed * normal(rng));
      e.departure.push_back(d);
    }
  }
  return {name + " #" + std::to_string(k), nominal, {speed1, speed2}};
}

struct Outcome {
  std::vector<double> error_in_sd;            // per true speed: |fit - truth| / sd
  std::vector<double> error_in_curvature_sd;  // the same over the covariance's sd alone
  std::vector<double> relative_error;         // per true speed with truth > 1 m/s
  int good = 0;
};

TEST(FitCalibration, ErrorBarsCoverTheTruthOnSyntheticCasesTheFitDoesNotShare) {
  Outcome outcome;
  for (int k = 0; k < kCases; ++k) {
    const CalibrationCase c = make_case(k);
    SCOPED_TRACE(c.name);
    FitSpec spec;  // the defaults: both speeds 0..60 m/s and the default nuisance parameters
    std::vector<std::string> errors;
    const ParameterSet parameters = build_parameters(c.nominal, spec, &errors);
    ASSERT_TRUE(errors.empty());
    FitOptions options;
    options.starts = 4;
    options.threads = 2;
    add_crash3_seed(crash3_seed(c.nominal, parameters), &options);
    const ResidualModel model(c.nominal, parameters, residual_options(spec));
    const FitSummary s = fit(model, options);
    ASSERT_NE(s.status, FitStatus::Failed) << s.message;
    ASSERT_TRUE(s.sd.has_value()) << c.name;
    outcome.good += fit_quality(s) == FitQuality::Good ? 1 : 0;
    for (int v = 0; v < 2; ++v) {
      const int i = parameters.find(UnknownKind::Speed, v);
      const double error = s.values[i] - c.speeds[v];
      const double sd = (*s.sd)[i];
      std::printf(
          "[ case ] %-22s V%d true %6.2f fit %6.2f sd %5.2f error/sd %+6.2f cost %6.2f "
          "dof %d p %.3f\n",
          c.name.c_str(), v + 1, c.speeds[v], s.values[i], sd, error / sd, s.cost,
          s.degrees_of_freedom, s.p_value.value_or(-1.0));
      outcome.error_in_sd.push_back(std::abs(error) / sd);
      if (s.sd_curvature) {
        outcome.error_in_curvature_sd.push_back(std::abs(error) / (*s.sd_curvature)[i]);
      }
      if (c.speeds[v] > 1.0) outcome.relative_error.push_back(std::abs(error) / c.speeds[v]);
    }
  }
  const auto share_of = [](const std::vector<double>& errors, double sds) {
    const auto n = std::count_if(errors.begin(), errors.end(), [&](double e) { return e <= sds; });
    return static_cast<double>(n) / static_cast<double>(errors.size());
  };
  const auto share_within = [&](double sds) { return share_of(outcome.error_in_sd, sds); };
  std::vector<double> relative = outcome.relative_error;
  std::sort(relative.begin(), relative.end());
  const double median = relative[relative.size() / 2];
  report("speeds within 1 sd", share_within(1.0));
  report("speeds within 2 sd", share_within(2.0));
  report("median relative speed error", median);
  report("fits called good", static_cast<double>(outcome.good) / kCases);
  // What the profile widening adds: the same shares with the covariance's curvature alone.
  report("speeds within 1 curvature sd", share_of(outcome.error_in_curvature_sd, 1.0));
  report("speeds within 2 curvature sd", share_of(outcome.error_in_curvature_sd, 2.0));
  // Too narrow and too wide are both wrong: the 1-sd share within 60 .. 85 % (68 % is the
  // target; over 80 fair draws 85 % is 3.3 binomial sd above it), the 2-sd share at least
  // 90 %; and with the truth inside the model the chi-square test must call most fits good.
  EXPECT_GE(share_within(1.0), 0.60);
  EXPECT_LE(share_within(1.0), 0.85);
  EXPECT_GE(share_within(2.0), 0.90);
  EXPECT_GE(static_cast<double>(outcome.good) / kCases, 0.80);
}

}  // namespace
}  // namespace smacfit
