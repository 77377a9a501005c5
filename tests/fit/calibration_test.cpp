// The calibration study of the fit's error bars (fit/fit.md, "Calibration"): synthetic
// collisions whose truth the fit does not share. Each case's truth run uses a stiffness factor
// per vehicle, a restitution factor, an inter-vehicle friction and a road friction drawn from
// the default priors; its evidence carries measurement noise of its stated sigmas and, on the
// crush, the model error the metric assumes (a common offset and a shape error per station).
// The fit is given the nominal model (every factor 1, the case's frictions), the default
// nuisance parameters and the CRASH3 seed, as `smacfit fit` would run it.
//
// The cases come in families, each from its own generator with fixed seeds: the four
// configurations of the original study (90 and 60 degree front-to-side, rear-end, oblique
// head-on; 10 cases each, V1 always striking with its front) and six that test what those do
// not (8 cases each): sideswipes (opposing and same-direction), a mass ratio of 2.5 to 3.2,
// rest positions as the only evidence, a heading unknown besides the speeds, and V1's EDR
// pre-crash record (no pulse) while cruising and while braking.
//
// Reported, per family and overall: the share of true impact speeds within 1 and 2 of their
// fitted sd (target about 68 % and at least 90 %), the same with the covariance's curvature
// alone, the median relative error and the share of fits called good, as lines
//   [ family ] NAME n within1 within2 median_err     (n: true speeds, shares as fractions)
//   [ curvature ] NAME n within1 within2 median_err   (the curvature sd alone)
// and per case the chi-square at the truth beside the best fit's (a best that costs more than
// the truth is a search stopped short; the [ good ] lines count them per family).
// Asserted: overall 60 .. 85 % within 1 sd and at least 90 % within 2 sd, at least 80 % of the
// fits called good, and in every family at least 80 % within 2 sd. The truth is drawn from the
// fit's own priors: this checks that the error bars are what they claim under the model's stated
// uncertainty, not the model's fidelity to real crashes (tests/validation.md does that). It is
// the project's longest test (label `long`): 88 fits, about 7 minutes of CPU time (measured:
// 429 s on an otherwise busy machine), so at most that on 2 threads.
//
// Measured (the fitter of this commit): overall 71.0 % within 1 sd, 95.5 % within 2 sd, median
// error 5.1 %, 98.9 % of the fits good; within 2 sd per family: front-to-side 90 100 %, 60
// 85 %, rear-end 100 %, head-on 100 %, sideswipe 88 % (14 of 16), mass ratio 100 %, rest only
// 100 %, heading unknown 94 %, EDR cruising 100 %, EDR braking 88 % (fit/fit.md, Calibration).
// With the posterior (label `study`): 72.2 % inside its 68 %, 94.9 % inside its 95 %, every
// family at least 87.5 % inside its 95 %, all 88 chains converged (about an hour and a half on 2
// threads, most of it three sideswipes that end locked together: fit/fit.md, "Locked pairs").
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <numeric>
#include <optional>
#include <random>
#include <string>
#include <utility>
#include <vector>

#include "fit/crash3_seed.h"
#include "fit/edr.h"
#include "fit/fitter.h"
#include "fit/parameters.h"
#include "fit/posterior.h"
#include "fit/residuals.h"
#include "tests/support/synthetic_evidence.h"
#include "tests/support/test_scenarios.h"

namespace smacfit {
namespace {

void report(const std::string& what, double value) {
  std::printf("[ measured ] %s = %.6g\n", what.c_str(), value);
}

// Cases of the original four configurations (taken in turn) and of each newer family.
constexpr int kOriginalCases = 40;
constexpr int kFamilyCases = 8;

struct CalibrationCase {
  std::string family;          // one word, for the per-family table
  std::string name;            // family, variant and index, for the case lines
  Scenario nominal;            // the model the fit assumes, with the evidence
  FitSpec spec;                // the defaults unless the family lists its own unknowns
  std::vector<double> speeds;  // the true impact speeds, m/s
  Scenario truth;              // the truth run's scenario (its start, its model inputs)
  // V1's pre-crash record: its calibration factor and the braking deceleration (g) before
  // contact, as drawn.
  double edr_calibration = 1.0;
  double braking_g = 0.0;
};

// One case's random draws, from its own fixed seed.
class Draws {
 public:
  explicit Draws(std::uint64_t seed) : rng_(seed) {}
  double between(double lo, double hi) { return lo + (hi - lo) * uniform_(rng_); }
  double normal() { return normal_(rng_); }

 private:
  std::mt19937_64 rng_;
  std::uniform_real_distribution<double> uniform_{0.0, 1.0};
  std::normal_distribution<double> normal_{0.0, 1.0};
};

std::uint64_t case_seed(std::uint64_t family_base, int k) {
  return family_base + 7919ULL * static_cast<std::uint64_t>(k);
}

// Two crash3 cars, each with its mass (and yaw inertia) scaled by 0.75 .. 1.35 and all four
// wheels braked at 0.3 .. 0.9 of the friction from the start.
std::pair<Vehicle, Vehicle> braked_cars(Draws* d) {
  Vehicle v1 = testing::crash3_car("V1");
  Vehicle v2 = testing::crash3_car("V2");
  for (Vehicle* v : {&v1, &v2}) {
    const double mass_factor = d->between(0.75, 1.35);
    v->mass *= mass_factor;
    v->yaw_inertia *= mass_factor;
    testing::brake_all(v, d->between(0.3, 0.9));
  }
  return {v1, v2};
}

// The impact configurations of the original study: V1 always strikes with its front.
enum class Configuration { FrontToSide90, FrontToSide60, RearEnd, HeadOnOblique };

// Where V2 starts (V1 at the origin heading along +X), its heading (deg), its struck side.
struct Placement {
  double x = 0;
  double y = 0;
  double heading = 0;
  Side struck = Side::Right;
  std::string name;
};

// The configuration's placement of V2 and its speeds (m/s), drawn in that order.
Placement place(Configuration configuration, Draws* d, double* speed1, double* speed2) {
  *speed1 = d->between(8.0, 20.0);
  *speed2 = d->between(4.0, 14.0);
  Placement p;
  switch (configuration) {
    case Configuration::FrontToSide90:
      p = {2.1 + 0.9 + 0.25, 0, 90.0 + d->between(-8.0, 8.0), Side::Right, "front-to-side-90"};
      p.y = d->between(-1.0, 0.6);
      break;
    case Configuration::FrontToSide60:
      p = {2.1 + 1.25 + 0.2, 0, -60.0 + d->between(-8.0, 8.0), Side::Left, "front-to-side-60"};
      p.y = d->between(-0.2, 0.8);
      break;
    case Configuration::RearEnd:
      p = {2.1 + 2.5 + 0.2, 0, d->between(-8.0, 8.0), Side::Rear, "rear-end"};
      p.y = d->between(-0.8, 0.8);
      *speed2 = d->between(0.0, std::max(0.0, *speed1 - 5.0));
      break;
    case Configuration::HeadOnOblique:
      p = {2.1 + 2.1 + 0.5, 0, 180.0 + d->between(-15.0, 15.0), Side::Front, "head-on-oblique"};
      p.y = d->between(-1.0, 1.0);
      *speed1 = d->between(6.0, 14.0);
      break;
  }
  return p;
}

Scenario two_cars(const Vehicle& v1, double speed1, const Vehicle& v2, const Placement& p,
                  double speed2) {
  Scenario s = testing::two_body(v1, testing::start_at(0, 0, 0, speed1), v2,
                                 testing::start_at(p.x, p.y, p.heading * kDegToRad, speed2));
  s.simulation.max_time = 15.0;
  return s;
}

// The truth: the nominal model with its uncertain inputs drawn from the default priors.
Scenario draw_truth(const Scenario& nominal, Draws* d) {
  Scenario truth = nominal;
  for (Vehicle& v : truth.vehicles) {
    scale_stiffness(&*v.structure, std::exp(kStiffnessLogSd * d->normal()));
  }
  const double restitution = std::exp(kRestitutionLogSd * d->normal());
  for (Vehicle& v : truth.vehicles) scale_restitution(&*v.structure, restitution);
  truth.simulation.inter_vehicle_friction = std::clamp(
      nominal.simulation.inter_vehicle_friction + kInterVehicleFrictionSd * d->normal(), 0.05, 1.0);
  truth.surface.friction =
      nominal.surface.friction * (1.0 + kSurfaceFrictionRelativeSd * d->normal());
  return truth;
}

SimulationResult simulate_truth(const Scenario& truth, const std::string& name,
                                StepObserver* observer = nullptr) {
  const SimulationResult r = simulate(truth, observer);
  EXPECT_EQ(r.status, RunStatus::Completed) << name;
  EXPECT_TRUE(r.contact) << name;
  return r;
}

// Both crush profiles (V1's side `first`, V2's `second`) with the stated noise and the model
// error the crush metric assumes.
void add_crush(const Scenario& truth, const SimulationResult& r, Side first, Side second, Draws* d,
               Evidence* e) {
  const ResidualOptions model_error;
  for (const auto& [vehicle, side] : {std::pair{0, first}, std::pair{1, second}}) {
    CrushEvidence c = testing::crush_from(truth, r, vehicle, side);
    const double deepest = *std::max_element(c.depths.begin(), c.depths.end());
    const double offset = model_error.crush_offset_sd * d->normal();
    for (double& depth : c.depths) {
      depth +=
          offset + c.sigma * d->normal() + model_error.crush_shape_fraction * deepest * d->normal();
    }
    e->crush.push_back(c);
  }
}

void add_rest(const SimulationResult& r, Draws* d, Evidence* e) {
  for (int v = 0; v < 2; ++v) {
    RestEvidence rest = testing::rest_from(r, v);
    rest.position += Vec2(rest.sigma_position * d->normal(), rest.sigma_position * d->normal());
    *rest.heading += rest.sigma_heading * d->normal();
    e->rest.push_back(rest);
  }
}

void add_departures(const SimulationResult& r, Draws* d, Evidence* e) {
  for (int v = 0; v < 2; ++v) {
    DepartureEvidence departure = testing::departure_from(r, v, true);
    departure.direction += departure.sigma_direction * d->normal();
    *departure.speed = std::max(0.0, *departure.speed + departure.sigma_speed * d->normal());
    e->departure.push_back(departure);
  }
}

// Besides the crush: rest positions (kind 0), departures (1) or both (2).
void add_motion_evidence(int kind, const SimulationResult& r, Draws* d, Evidence* e) {
  if (kind != 1) add_rest(r, d, e);
  if (kind != 0) add_departures(r, d, e);
}

// The side of vehicle v among `sides` with the deepest residual crush.
Side most_crushed(const SimulationResult& r, int v, std::initializer_list<Side> sides) {
  Side best = *sides.begin();
  for (Side side : sides) {
    const SideCrush& crush = r.vehicles[v].crush[static_cast<int>(side)];
    if (crush.max_residual > r.vehicles[v].crush[static_cast<int>(best)].max_residual) {
      best = side;
    }
  }
  return best;
}

// Case k of the original study: configuration k % 4, evidence kind (k / 4) % 3.
CalibrationCase make_original_case(int k) {
  Draws d(case_seed(7'000'001ULL, k));
  auto [v1, v2] = braked_cars(&d);
  double speed1 = 0, speed2 = 0;
  const Placement p = place(static_cast<Configuration>(k % 4), &d, &speed1, &speed2);
  Scenario nominal = two_cars(v1, speed1, v2, p, speed2);
  const Scenario truth = draw_truth(nominal, &d);
  const std::string name = p.name + " #" + std::to_string(k);
  const SimulationResult r = simulate_truth(truth, name);
  add_crush(truth, r, Side::Front, p.struck, &d, &nominal.evidence);
  add_motion_evidence((k / 4) % 3, r, &d, &nominal.evidence);
  return {p.name, name, nominal, FitSpec{}, {speed1, speed2}, truth};
}

// Sideswipes: opposing (even k: V2 heading 180 +- 6 deg, the left sides overlapping by
// 0.25 .. 0.6 m, the front-left corners meeting) or same-direction (odd k: V2 heading 8 .. 15
// deg to the left of V1's course, V1 2 .. 6 m/s faster, V1's front-right corner 0.1 m off V2's
// left side). The crush is taken on the more crushed of each car's candidate sides.
CalibrationCase make_sideswipe(int k) {
  Draws d(case_seed(7'100'001ULL, k));
  auto [v1, v2] = braked_cars(&d);
  double speed1 = 0, speed2 = 0;
  Placement p;
  const bool opposing = k % 2 == 0;
  if (opposing) {
    speed1 = d.between(8.0, 20.0);
    speed2 = d.between(6.0, 16.0);
    p.heading = 180.0 + d.between(-6.0, 6.0);
    p.x = 2.1 + 2.1 + 0.3;
    p.y = -(1.8 - d.between(0.25, 0.6));
    p.name = "sideswipe opposing";
  } else {
    speed2 = d.between(8.0, 18.0);
    speed1 = speed2 + d.between(2.0, 6.0);
    const double angle = d.between(8.0, 15.0) * kDegToRad;
    // V1's front-right corner (2.1, 0.9) at (along, -0.9 - 0.1) in V2's body axes.
    const double along = d.between(-1.5, 1.0);
    const double across = -0.9 - 0.1;
    p.heading = -angle * kRadToDeg;
    p.x = 2.1 - (along * std::cos(angle) + across * std::sin(angle));
    p.y = 0.9 - (-along * std::sin(angle) + across * std::cos(angle));
    p.name = "sideswipe same-direction";
  }
  Scenario nominal = two_cars(v1, speed1, v2, p, speed2);
  const Scenario truth = draw_truth(nominal, &d);
  const std::string name = p.name + " #" + std::to_string(k);
  const SimulationResult r = simulate_truth(truth, name);
  const Side first = opposing ? most_crushed(r, 0, {Side::Front, Side::Left})
                              : most_crushed(r, 0, {Side::Front, Side::Right});
  const Side second = most_crushed(r, 1, {Side::Front, Side::Left});
  add_crush(truth, r, first, second, &d, &nominal.evidence);
  add_motion_evidence(k % 3, r, &d, &nominal.evidence);
  return {"sideswipe", name, nominal, FitSpec{}, {speed1, speed2}, truth};
}

// A mass ratio of 2.5 .. 3.2: V2 heavy when struck (even k), V1 heavy when striking (odd k),
// in the four configurations in turn. The heavy one keeps the car's outline; its yaw inertia
// and its stiffness scale with its mass (a stiffness per unit mass as a car's, so its crush at
// a given barrier-equivalent speed is a car's; ours).
CalibrationCase make_mass_ratio(int k) {
  Draws d(case_seed(7'200'001ULL, k));
  auto [v1, v2] = braked_cars(&d);
  const double ratio = d.between(2.5, 3.2);
  Vehicle* heavy = k % 2 == 0 ? &v2 : &v1;
  const Vehicle& light = k % 2 == 0 ? v1 : v2;
  const double factor = ratio * light.mass / heavy->mass;
  heavy->mass *= factor;
  heavy->yaw_inertia *= factor;
  scale_stiffness(&*heavy->structure, factor);
  double speed1 = 0, speed2 = 0;
  Placement p = place(static_cast<Configuration>(k % 4), &d, &speed1, &speed2);
  Scenario nominal = two_cars(v1, speed1, v2, p, speed2);
  const Scenario truth = draw_truth(nominal, &d);
  const std::string name =
      std::string(k % 2 == 0 ? "heavy V2 " : "heavy V1 ") + p.name + " #" + std::to_string(k);
  const SimulationResult r = simulate_truth(truth, name);
  add_crush(truth, r, Side::Front, p.struck, &d, &nominal.evidence);
  add_motion_evidence(k % 3, r, &d, &nominal.evidence);
  return {"mass-ratio", name, nominal, FitSpec{}, {speed1, speed2}, truth};
}

// Both rest positions (and headings) the only evidence, in the four configurations in turn.
CalibrationCase make_rest_only(int k) {
  Draws d(case_seed(7'300'001ULL, k));
  auto [v1, v2] = braked_cars(&d);
  double speed1 = 0, speed2 = 0;
  const Placement p = place(static_cast<Configuration>(k % 4), &d, &speed1, &speed2);
  Scenario nominal = two_cars(v1, speed1, v2, p, speed2);
  const Scenario truth = draw_truth(nominal, &d);
  const std::string name = "rest only " + p.name + " #" + std::to_string(k);
  const SimulationResult r = simulate_truth(truth, name);
  add_rest(r, &d, &nominal.evidence);
  return {"rest-only", name, nominal, FitSpec{}, {speed1, speed2}, truth};
}

UnknownSpec unknown(const std::string& name, UnknownKind kind, int vehicle) {
  UnknownSpec u;
  u.name = name;
  u.kind = kind;
  u.vehicle = vehicle;
  return u;
}

// V2's heading unknown besides both speeds (its default window, +- 10 deg around the case's
// value), the case's value 5 deg or less off the truth; the four configurations in turn.
CalibrationCase make_heading_unknown(int k) {
  Draws d(case_seed(7'400'001ULL, k));
  auto [v1, v2] = braked_cars(&d);
  double speed1 = 0, speed2 = 0;
  const Placement p = place(static_cast<Configuration>(k % 4), &d, &speed1, &speed2);
  Scenario nominal = two_cars(v1, speed1, v2, p, speed2);
  const Scenario truth = draw_truth(nominal, &d);
  const std::string name = "heading " + p.name + " #" + std::to_string(k);
  const SimulationResult r = simulate_truth(truth, name);
  add_crush(truth, r, Side::Front, p.struck, &d, &nominal.evidence);
  add_motion_evidence(k % 3, r, &d, &nominal.evidence);
  nominal.start[1].heading += d.between(-5.0, 5.0) * kDegToRad;
  FitSpec spec;
  spec.unknowns = {unknown("V1.speed", UnknownKind::Speed, 0),
                   unknown("V2.speed", UnknownKind::Speed, 1),
                   unknown("V2.heading", UnknownKind::Heading, 1)};
  return {"heading-unknown", name, nominal, spec, {speed1, speed2}, truth};
}

// V1's EDR pre-crash record (every 0.5 s from -5 s to 0 s, no pulse, accelerator not
// recorded): the brake on from `brake_from` (s; none when it is above 0) at `braking_g`, the
// speeds from the impact speed backwards (fit/edr.h, pre_crash_speeds), then the recorder's
// errors under the fit's own model: one calibration factor for the record (its prior) and each
// sample's own sigma (widened during hard braking).
EdrEvidence pre_crash_record(const Scenario& truth, const std::string& name, double brake_from,
                             double braking_g, Draws* d, SimulationResult* r,
                             double* calibration_drawn) {
  EdrEvidence edr;
  edr.vehicle = 0;
  edr.time_zero_min = edr.time_zero_max = 0.0;
  for (int i = -10; i <= 0; ++i) {
    EdrPreCrashSample sample;
    sample.time = 0.5 * i;
    sample.brake = sample.time >= brake_from - 1e-9;
    edr.pre_crash.push_back(sample);
  }
  EdrRecorder recorder({edr}, {0.0});
  *r = simulate_truth(truth, name, &recorder);
  recorder.finish();
  EXPECT_TRUE(recorder.tracks()[0].contact) << name;
  const std::vector<double> speeds =
      pre_crash_speeds(edr.pre_crash, 0.0, recorder.tracks()[0].impact_speed,
                       pre_crash_model(truth.vehicles[0].mass, braking_g));
  for (std::size_t i = 0; i < speeds.size(); ++i) edr.pre_crash[i].speed = speeds[i];
  const double calibration = std::exp(speed_scale_log_sd(edr) * d->normal());
  *calibration_drawn = calibration;
  const std::vector<bool> hard = hard_braking_samples(edr.pre_crash);
  for (std::size_t i = 0; i < speeds.size(); ++i) {
    EdrPreCrashSample& sample = edr.pre_crash[i];
    const double sigma = pre_crash_sigma(edr, sample, hard[i]);
    sample.speed = std::max(0.0, calibration * sample.speed + sigma * d->normal());
  }
  return edr;
}

// Both crush profiles, the motion evidence in turn and V1's pre-crash record: cruising (the
// speed held, brake off) or braking (brake on from -2.5 .. -1 s at the braking prior's
// deceleration, drawn from it), in the four configurations in turn.
CalibrationCase make_edr_case(int k, bool braking) {
  Draws d(case_seed(braking ? 7'600'001ULL : 7'500'001ULL, k));
  auto [v1, v2] = braked_cars(&d);
  double speed1 = 0, speed2 = 0;
  const Placement p = place(static_cast<Configuration>(k % 4), &d, &speed1, &speed2);
  Scenario nominal = two_cars(v1, speed1, v2, p, speed2);
  const Scenario truth = draw_truth(nominal, &d);
  const std::string family = braking ? "edr-braking" : "edr-cruising";
  const std::string name = family + " " + p.name + " #" + std::to_string(k);
  const double mu = nominal.surface.friction;
  const double brake_from = braking ? d.between(-2.5, -1.0) : 1.0;
  const double braking_g = std::clamp(
      mu * (kBrakingDecelerationFraction + kBrakingDecelerationRelativeSd * d.normal()), 0.15, mu);
  SimulationResult r;
  double calibration = 1.0;
  const EdrEvidence edr =
      pre_crash_record(truth, name, brake_from, braking_g, &d, &r, &calibration);
  add_crush(truth, r, Side::Front, p.struck, &d, &nominal.evidence);
  add_motion_evidence(k % 3, r, &d, &nominal.evidence);
  nominal.evidence.edr = {edr};
  CalibrationCase c{family, name, nominal, FitSpec{}, {speed1, speed2}, truth};
  c.edr_calibration = calibration;
  c.braking_g = braking_g;
  return c;
}

// Every case of the study, family by family.
std::vector<CalibrationCase> make_study() {
  std::vector<CalibrationCase> cases;
  for (int k = 0; k < kOriginalCases; ++k) cases.push_back(make_original_case(k));
  for (int k = 0; k < kFamilyCases; ++k) cases.push_back(make_sideswipe(k));
  for (int k = 0; k < kFamilyCases; ++k) cases.push_back(make_mass_ratio(k));
  for (int k = 0; k < kFamilyCases; ++k) cases.push_back(make_rest_only(k));
  for (int k = 0; k < kFamilyCases; ++k) cases.push_back(make_heading_unknown(k));
  for (int k = 0; k < kFamilyCases; ++k) cases.push_back(make_edr_case(k, false));
  for (int k = 0; k < kFamilyCases; ++k) cases.push_back(make_edr_case(k, true));
  return cases;
}

// The generators alone, cheaply: every truth run completes with contact, every case has the
// evidence its family names, and the pre-crash records are what they claim.
TEST(FitCalibration, GeneratorsMakeTheirFamilies) {
  for (const CalibrationCase& c : make_study()) {
    SCOPED_TRACE(c.name);
    const Evidence& e = c.nominal.evidence;
    EXPECT_EQ(e.crush.empty(), c.family == "rest-only");
    EXPECT_EQ(e.edr.size(), c.family.rfind("edr-", 0) == 0 ? 1U : 0U);
    for (const EdrEvidence& edr : e.edr) {
      const bool braked = std::any_of(edr.pre_crash.begin(), edr.pre_crash.end(),
                                      [](const EdrPreCrashSample& s) { return s.brake; });
      EXPECT_EQ(braked, c.family == "edr-braking");
    }
    std::printf("[ generated ] %-44s V1 %6.2f V2 %6.2f crush %zu rest %zu departure %zu\n",
                c.name.c_str(), c.speeds[0], c.speeds[1], e.crush.size(), e.rest.size(),
                e.departure.size());
  }
}

// What the study measures over a set of fits.
struct Coverage {
  std::vector<double> error_in_sd;            // per true speed: |fit - truth| / sd
  std::vector<double> error_in_curvature_sd;  // the same over the covariance's sd alone
  std::vector<double> relative_error;         // per true speed with truth > 1 m/s
  // Per true speed, with SMACFIT_CALIBRATION_MONTE_CARLO: inside the 5 .. 95 % Monte Carlo band.
  std::vector<double> monte_carlo_inside;
  // Per true speed, with SMACFIT_CALIBRATION_POSTERIOR: inside the posterior's central 68 % and
  // 95 % intervals (1 inside, 0 outside); and the posteriors run and those not converged.
  std::vector<double> posterior_inside68, posterior_inside95;
  int posteriors = 0;
  int posteriors_not_converged = 0;
  int fits = 0;
  int good = 0;
  int short_searches = 0;  // fits whose best costs more than the truth

  void add(const Coverage& other) {
    const auto append = [](std::vector<double>* to, const std::vector<double>& from) {
      to->insert(to->end(), from.begin(), from.end());
    };
    append(&error_in_sd, other.error_in_sd);
    append(&error_in_curvature_sd, other.error_in_curvature_sd);
    append(&relative_error, other.relative_error);
    append(&monte_carlo_inside, other.monte_carlo_inside);
    append(&posterior_inside68, other.posterior_inside68);
    append(&posterior_inside95, other.posterior_inside95);
    posteriors += other.posteriors;
    posteriors_not_converged += other.posteriors_not_converged;
    fits += other.fits;
    good += other.good;
    short_searches += other.short_searches;
  }
};

double share_within(const std::vector<double>& errors, double sds) {
  if (errors.empty()) return 0.0;
  const auto n = std::count_if(errors.begin(), errors.end(), [&](double e) { return e <= sds; });
  return static_cast<double>(n) / static_cast<double>(errors.size());
}

double mean_of(const std::vector<double>& values) {
  if (values.empty()) return 0.0;
  return std::accumulate(values.begin(), values.end(), 0.0) / static_cast<double>(values.size());
}

double median_of(std::vector<double> values) {
  if (values.empty()) return 0.0;
  std::sort(values.begin(), values.end());
  return values[values.size() / 2];
}

double good_share(const Coverage& c) {
  return c.fits > 0 ? static_cast<double>(c.good) / c.fits : 0.0;
}

// The unknowns at the truth: the true speeds and heading, the truth run's model inputs as the
// nuisance parameters see them (factors against the nominal model), the record's calibration
// and braking; any other unknown at its case value.
std::vector<double> truth_values(const CalibrationCase& c, const ParameterSet& parameters) {
  std::vector<double> values = parameters.start_values();
  for (int i = 0; i < parameters.size(); ++i) {
    const Unknown& u = parameters.unknowns[i];
    const auto kv = [&](const Scenario& s) { return *s.vehicles[u.vehicle].structure->kv[0]; };
    switch (u.kind) {
      case UnknownKind::Speed:
        values[i] = c.speeds[u.vehicle];
        break;
      case UnknownKind::Heading:
        values[i] = c.truth.start[u.vehicle].heading;
        break;
      case UnknownKind::StiffnessScale:
        values[i] = kv(c.truth) / kv(c.nominal);
        break;
      case UnknownKind::RestitutionScale:
        values[i] = c.truth.vehicles[0].structure->restitution.c0 /
                    c.nominal.vehicles[0].structure->restitution.c0;
        break;
      case UnknownKind::InterVehicleFriction:
        values[i] = c.truth.simulation.inter_vehicle_friction;
        break;
      case UnknownKind::SurfaceFriction:
        values[i] = c.truth.surface.friction;
        break;
      case UnknownKind::EdrSpeedScale:
        values[i] = c.edr_calibration;
        break;
      case UnknownKind::BrakingDeceleration:
        values[i] = c.braking_g;
        break;
      default:
        break;
    }
  }
  return values;
}

// SMACFIT_CALIBRATION_MONTE_CARLO=N also runs `--monte-carlo N` after every fit (not by
// default: it costs N re-fits a case) and reports the share of true speeds inside its 5 .. 95 %
// band (target 90 %).
int monte_carlo_samples() {
  const char* samples = std::getenv("SMACFIT_CALIBRATION_MONTE_CARLO");
  return samples ? std::max(0, std::atoi(samples)) : 0;
}

// The share of true speeds inside the Monte Carlo band of `fit` (one entry per speed).
void add_monte_carlo(const ResidualModel& model, const FitSummary& fit, const CalibrationCase& c,
                     const FitOptions& options, Coverage* out) {
  const MonteCarloSummary mc =
      monte_carlo(model, fit, monte_carlo_samples(), c.spec.uncertain, options);
  const ParameterSet& parameters = model.parameters();
  for (int v = 0; v < 2; ++v) {
    const Percentiles& band = mc.unknowns[parameters.find(UnknownKind::Speed, v)];
    const bool inside = band.p05 <= c.speeds[v] && c.speeds[v] <= band.p95;
    std::printf("[ monte-carlo ] %-44s V%d true %6.2f band %6.2f .. %6.2f %s\n", c.name.c_str(),
                v + 1, c.speeds[v], band.p05, band.p95, inside ? "inside" : "outside");
    out->monte_carlo_inside.push_back(inside ? 1.0 : 0.0);
  }
}

// SMACFIT_CALIBRATION_POSTERIOR=N also samples the posterior after every fit, N kept samples
// (`auto`: until converged, fit/fit.md "The posterior of a fit"), and reports the share of true
// speeds inside its central 68 % and 95 % intervals. Not by default: a posterior costs 5 000 to
// 370 000 simulations a case; `ctest -L study` runs it (tests/CMakeLists.txt).
std::optional<PosteriorOptions> calibration_posterior() {
  const char* samples = std::getenv("SMACFIT_CALIBRATION_POSTERIOR");
  if (!samples || !*samples) return std::nullopt;
  PosteriorOptions options;
  options.until_converged = std::string(samples) == "auto";
  options.samples = options.until_converged ? 1000000 : std::max(1, std::atoi(samples));
  options.threads = 2;
  return options;
}

// The q-quantile of `values` (sorted in place), by the nearest rank.
double quantile_of(std::vector<double>& values, double q) {
  std::sort(values.begin(), values.end());
  const auto rank = static_cast<std::size_t>(q * static_cast<double>(values.size() - 1) + 0.5);
  return values[rank];
}

// Whether each true speed lies inside the posterior's central 68 % and 95 % intervals.
void add_posterior(const ResidualModel& model, const FitSummary& fit, const CalibrationCase& c,
                   Coverage* out) {
  const PosteriorSummary posterior = sample_posterior(model, fit, *calibration_posterior());
  ASSERT_TRUE(posterior.ok) << c.name << ": " << posterior.message;
  ++out->posteriors;
  out->posteriors_not_converged += posterior.converged ? 0 : 1;
  const ParameterSet& parameters = model.parameters();
  for (int v = 0; v < 2; ++v) {
    const int i = parameters.find(UnknownKind::Speed, v);
    std::vector<double> speeds = posterior.chain.coordinate(i, posterior.burn_in);
    const double q025 = quantile_of(speeds, 0.025), q16 = quantile_of(speeds, 0.16);
    const double q84 = quantile_of(speeds, 0.84), q975 = quantile_of(speeds, 0.975);
    const double truth = c.speeds[v];
    out->posterior_inside68.push_back(q16 <= truth && truth <= q84 ? 1.0 : 0.0);
    out->posterior_inside95.push_back(q025 <= truth && truth <= q975 ? 1.0 : 0.0);
    std::printf(
        "[ posterior ] %-44s V%d true %6.2f 68 %% %6.2f .. %6.2f 95 %% %6.2f .. %6.2f ess %.0f "
        "rhat %.4f %s, %ld simulations\n",
        c.name.c_str(), v + 1, truth, q16, q84, q025, q975, posterior.diagnostics.ess[i],
        posterior.diagnostics.split_rhat[i], posterior.converged ? "converged" : "NOT converged",
        posterior.evaluations);
  }
}

// One case fitted as `smacfit fit` runs it (4 quasi-random starts besides the CRASH3 seed, on
// 2 threads), its speeds' errors added to `out`.
void fit_case(const CalibrationCase& c, Coverage* out) {
  SCOPED_TRACE(c.name);
  std::vector<Problem> problems;
  const ParameterSet parameters = build_parameters(c.nominal, c.spec, &problems);
  ASSERT_TRUE(problems.empty());
  FitOptions options;
  options.starts = 4;
  options.threads = 2;
  add_crash3_seed(crash3_seed(c.nominal, parameters), &options);
  const ResidualModel model(c.nominal, parameters, residual_options(c.spec));
  const FitSummary s = fit(model, options);
  ASSERT_NE(s.status, FitStatus::Failed) << s.message();
  ASSERT_TRUE(s.sd.has_value()) << c.name;
  ++out->fits;
  out->good += fit_quality(s) == FitQuality::Good ? 1 : 0;
  // The chi-square at the truth: a best fit that costs more than it is a search stopped short.
  const Evaluation at_truth = model.evaluate(truth_values(c, parameters));
  const double truth_cost = at_truth.ok ? at_truth.cost : -1.0;
  out->short_searches += at_truth.ok && truth_cost < s.cost ? 1 : 0;
  for (int v = 0; v < 2; ++v) {
    const int i = parameters.find(UnknownKind::Speed, v);
    const double error = s.values[i] - c.speeds[v];
    const double sd = (*s.sd)[i];
    std::printf(
        "[ case ] %-44s V%d true %6.2f fit %6.2f sd %5.2f error/sd %+6.2f cost %7.2f truth "
        "%7.2f dof %d p %.3f %s\n",
        c.name.c_str(), v + 1, c.speeds[v], s.values[i], sd, error / sd, s.cost, truth_cost,
        s.degrees_of_freedom, s.p_value.value_or(-1.0), fit_status_name(s.status));
    out->error_in_sd.push_back(std::abs(error) / sd);
    if (s.sd_curvature)
      out->error_in_curvature_sd.push_back(std::abs(error) / (*s.sd_curvature)[i]);
    if (c.speeds[v] > 1.0) out->relative_error.push_back(std::abs(error) / c.speeds[v]);
  }
  if (monte_carlo_samples() > 0) add_monte_carlo(model, s, c, options, out);
  if (calibration_posterior()) add_posterior(model, s, c, out);
  std::fflush(stdout);  // each case's lines as it ends: the posterior study runs for hours
}

// The study's coverage per family (in the order the families come) and overall, fitted once
// for every test of this file.
struct Study {
  std::vector<std::pair<std::string, Coverage>> families;
  Coverage overall;
  const Coverage* family(const std::string& name) const {
    for (const auto& [family, coverage] : families) {
      if (family == name) return &coverage;
    }
    return nullptr;
  }
};

void print_row(const char* table, const std::string& name, const std::vector<double>& errors,
               const std::vector<double>& relative) {
  std::printf("[ %s ] %-18s %3zu %5.3f %5.3f %6.4f\n", table, name.c_str(), errors.size(),
              share_within(errors, 1.0), share_within(errors, 2.0), median_of(relative));
}

void print_tables(const Study& study) {
  for (const char* table : {"family", "curvature"}) {
    std::printf("[ %s ] %-18s %3s %5s %5s %6s\n", table, "NAME", "n", "w1", "w2", "median");
    const auto errors = [&](const Coverage& c) {
      return std::string(table) == "family" ? c.error_in_sd : c.error_in_curvature_sd;
    };
    for (const auto& [name, c] : study.families)
      print_row(table, name, errors(c), c.relative_error);
    print_row(table, "overall", errors(study.overall), study.overall.relative_error);
  }
  for (const auto& [name, c] : study.families) {
    std::printf("[ good ] %-18s %d of %d good, %d costing more than the truth\n", name.c_str(),
                c.good, c.fits, c.short_searches);
  }
  if (monte_carlo_samples() > 0) {
    for (const auto& [name, c] : study.families) {
      std::printf("[ monte-carlo ] %-18s %3zu within90 %5.3f\n", name.c_str(),
                  c.monte_carlo_inside.size(), mean_of(c.monte_carlo_inside));
    }
  }
  if (!calibration_posterior()) return;
  std::vector<std::pair<std::string, Coverage>> rows = study.families;
  rows.emplace_back("overall", study.overall);
  for (const auto& [name, c] : rows) {
    std::printf("[ posterior ] %-18s %3zu within68 %5.3f within95 %5.3f, %d of %d not converged\n",
                name.c_str(), c.posterior_inside68.size(), mean_of(c.posterior_inside68),
                mean_of(c.posterior_inside95), c.posteriors_not_converged, c.posteriors);
  }
}

// SMACFIT_CALIBRATION_FAMILIES, a comma-separated list of family names, runs those families
// alone (to measure a change of the fitter on the families it concerns); the overall
// assertions are then skipped, the families' own still made.
std::optional<std::string> family_filter() {
  const char* names = std::getenv("SMACFIT_CALIBRATION_FAMILIES");
  if (!names || !*names) return std::nullopt;
  return "," + std::string(names) + ",";
}

// SMACFIT_CALIBRATION_CASES, a comma-separated list of case names ("sideswipe same-direction
// #7"), runs those cases alone, within the families selected (to measure one long posterior).
std::optional<std::string> case_filter() {
  const char* names = std::getenv("SMACFIT_CALIBRATION_CASES");
  if (!names || !*names) return std::nullopt;
  return "," + std::string(names) + ",";
}

bool selected(const CalibrationCase& c) {
  const std::optional<std::string> families = family_filter();
  const std::optional<std::string> cases = case_filter();
  return (!families || families->find("," + c.family + ",") != std::string::npos) &&
         (!cases || cases->find("," + c.name + ",") != std::string::npos);
}

const Study& study() {
  static const Study result = [] {
    Study s;
    for (const CalibrationCase& c : make_study()) {
      if (!selected(c)) continue;
      Coverage* family = nullptr;
      for (auto& [name, coverage] : s.families) {
        if (name == c.family) family = &coverage;
      }
      if (!family) family = &s.families.emplace_back(c.family, Coverage{}).second;
      fit_case(c, family);
    }
    for (const auto& [name, coverage] : s.families) s.overall.add(coverage);
    print_tables(s);
    return s;
  }();
  return result;
}

TEST(FitCalibration, ErrorBarsCoverTheTruthOnSyntheticCasesTheFitDoesNotShare) {
  const Coverage& overall = study().overall;
  if (family_filter() || case_filter())
    GTEST_SKIP() << "some families or cases only (SMACFIT_CALIBRATION_FAMILIES, _CASES)";
  report("speeds within 1 sd", share_within(overall.error_in_sd, 1.0));
  report("speeds within 2 sd", share_within(overall.error_in_sd, 2.0));
  report("median relative speed error", median_of(overall.relative_error));
  report("fits called good", good_share(overall));
  // What the profile widening adds: the same shares with the covariance's curvature alone.
  report("speeds within 1 curvature sd", share_within(overall.error_in_curvature_sd, 1.0));
  report("speeds within 2 curvature sd", share_within(overall.error_in_curvature_sd, 2.0));
  // Too narrow and too wide are both wrong: the 1-sd share within 60 .. 85 % (68 % is the
  // target; over 176 fair draws 85 % is 4.8 binomial sd above it), the 2-sd share at least
  // 90 %; and with the truth inside the model the chi-square test must call most fits good.
  EXPECT_GE(share_within(overall.error_in_sd, 1.0), 0.60);
  EXPECT_LE(share_within(overall.error_in_sd, 1.0), 0.85);
  EXPECT_GE(share_within(overall.error_in_sd, 2.0), 0.90);
  EXPECT_GE(good_share(overall), 0.80);
}

// With SMACFIT_CALIBRATION_POSTERIOR (`ctest -L study`): the posterior's intervals hold what
// they claim as the sd's must, 60 .. 80 % of the true speeds inside the central 68 % and at least
// 90 % inside the 95 % overall, at least 80 % inside the 95 % in every family.
TEST(FitCalibration, PosteriorIntervalsCoverTheTruthInEveryFamily) {
  if (!calibration_posterior())
    GTEST_SKIP() << "the posterior study: SMACFIT_CALIBRATION_POSTERIOR";
  const Study& s = study();
  if (!family_filter() && !case_filter()) {
    report("speeds inside the posterior's 68 %", mean_of(s.overall.posterior_inside68));
    report("speeds inside the posterior's 95 %", mean_of(s.overall.posterior_inside95));
    EXPECT_GE(mean_of(s.overall.posterior_inside68), 0.60);
    EXPECT_LE(mean_of(s.overall.posterior_inside68), 0.80);
    EXPECT_GE(mean_of(s.overall.posterior_inside95), 0.90);
  }
  for (const auto& [name, coverage] : s.families) {
    EXPECT_GE(mean_of(coverage.posterior_inside95), 0.80) << name;
  }
}

// In every family at least 80 % of the true speeds within 2 sd (95 % is the target; over a
// family's 16 or 20 fair draws 80 % is 2.8 or 3.1 binomial sd below it).
TEST(FitCalibration, EveryFamilyCoversTheTruthWithinTwoSd) {
  ASSERT_FALSE(study().families.empty()) << "SMACFIT_CALIBRATION_FAMILIES names no family";
  for (const auto& [name, coverage] : study().families) {
    EXPECT_GE(share_within(coverage.error_in_sd, 2.0), 0.80) << name;
  }
}

}  // namespace
}  // namespace smacfit
