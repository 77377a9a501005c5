// Tests of the automatic fitter (fit/): round trips on synthetic cases whose evidence is made
// from a simulation with known unknowns, the optimiser choices, starts that miss, bounds,
// thread independence, the residual bookkeeping and the not-converged status.
//
// The evidence of a round trip is taken FROM the simulation at the true values (rest states,
// wheel paths, residual crush at the case format's stations, the primary separation), so a
// correct fitter must give the true values back: within 0.5 % for noise-free evidence, within
// 3 standard deviations (its own covariance) when every measured value carries a normal error
// of its stated sigma (std::mt19937_64, fixed seed).
#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <random>
#include <string>
#include <vector>

#include "core/crash3.h"
#include "core/simulate.h"
#include "fit/crash3_seed.h"
#include "fit/fitter.h"
#include "fit/parameters.h"
#include "fit/residuals.h"
#include "tests/support/synthetic_evidence.h"
#include "tests/support/test_scenarios.h"

namespace smacfit {
namespace {

using testing::crash3_car;
using testing::crush_from;
using testing::departure_from;
using testing::rest_from;
using testing::TraceRecorder;

void report(const std::string& what, double value) {
  std::printf("[ measured ] %s = %.6g\n", what.c_str(), value);
}

// ---- Evidence taken from a simulation --------------------------------------------------------

// A mark of wheel w of vehicle v: points of the recorded wheel centre path every `every`
// records from record `first` on.
MarkEvidence mark_from(const TraceRecorder& trace, int v, int w, std::size_t first,
                       std::size_t every, std::size_t count) {
  MarkEvidence m;
  m.vehicle = v;
  m.wheel = w;
  for (std::size_t i = first; i < trace.records.size() && m.points.size() < count; i += every) {
    m.points.push_back(trace.records[i].wheels[v][w].position);
  }
  EXPECT_EQ(m.points.size(), count);
  return m;
}

// Every measured value moved by a normal draw of its sigma.
Evidence with_noise(Evidence e, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> normal(0.0, 1.0);
  auto jitter = [&](double value, double sigma) { return value + sigma * normal(rng); };
  for (RestEvidence& r : e.rest) {
    r.position = {jitter(r.position.x(), r.sigma_position),
                  jitter(r.position.y(), r.sigma_position)};
    if (r.heading) r.heading = jitter(*r.heading, r.sigma_heading);
  }
  for (MarkEvidence& m : e.marks) {
    for (Vec2& p : m.points) p = {jitter(p.x(), m.sigma), jitter(p.y(), m.sigma)};
  }
  for (CrushEvidence& c : e.crush) {
    for (double& d : c.depths) d = jitter(d, c.sigma);
  }
  for (DepartureEvidence& d : e.departure) {
    d.direction = jitter(d.direction, d.sigma_direction);
    if (d.speed) d.speed = jitter(*d.speed, d.sigma_speed);
  }
  return e;
}

// ---- Synthetic cases ---------------------------------------------------------------------------

UnknownSpec speed_of(int vehicle, const std::string& id) {
  UnknownSpec u;
  u.name = id + ".speed";
  u.kind = UnknownKind::Speed;
  u.vehicle = vehicle;
  return u;
}

UnknownSpec heading_of(int vehicle, const std::string& id, double within_deg) {
  UnknownSpec u;
  u.name = id + ".heading";
  u.kind = UnknownKind::Heading;
  u.vehicle = vehicle;
  u.within = within_deg * kDegToRad;
  return u;
}

UnknownSpec articulation_of(int vehicle, const std::string& id, double within_deg) {
  UnknownSpec u = heading_of(vehicle, id, within_deg);
  u.name = id + ".articulation";
  u.kind = UnknownKind::Articulation;
  return u;
}

struct RoundTrip {
  std::string name;
  Scenario truth;  // start state = the true values; evidence filled from its run
  std::vector<UnknownSpec> unknowns;
  std::vector<double> start;  // the case's own start values given to the fitter (SI)
  bool crash3_seed = false;   // seed with the CRASH3 estimate
};

// Runs the truth and fills its evidence with `build`.
template <typename Build>
void fill_evidence(RoundTrip* c, Build build) {
  TraceRecorder trace;
  const SimulationResult r = simulate(c->truth, &trace);
  ASSERT_EQ(r.status, RunStatus::Completed) << r.message();
  build(r, trace, &c->truth.evidence);
}

// The start of a two-vehicle case: V1 at the origin heading along +X, V2 at (x, y) with its
// heading; speeds are the truth.
Scenario collision(const Vehicle& v1, double speed1, const Vehicle& v2, double x, double y,
                   double heading_deg, double speed2, double max_time) {
  Scenario s = testing::two_body(v1, testing::start_at(0, 0, 0, speed1), v2,
                                 testing::start_at(x, y, heading_deg * kDegToRad, speed2));
  // The default numerics (1 ms collision step, 1 deg vectors): a 2 ms step or 2 deg vectors
  // make the cost visibly rougher (jumps where a brief second contact comes and goes) and the
  // covariance worse, so they would test the numerics rather than the fitter.
  s.simulation.max_time = max_time;
  return s;
}

// 1. Front-to-side, 90 deg: V1 strikes the right side of V2 crossing from V1's left (V2 heading
// 90), 0.2 m apart at t = 0. Both braked at 0.6 of the available friction. Evidence: rest of
// both, crush V1 front and V2 right, departure direction and speed of both (which give CRASH3
// its separation velocities). Seeded with the CRASH3 estimate.
RoundTrip front_to_side() {
  RoundTrip c;
  c.name = "front-to-side";
  Vehicle v1 = crash3_car("V1");
  Vehicle v2 = crash3_car("V2");
  testing::brake_all(&v1, 0.6);
  testing::brake_all(&v2, 0.6);
  c.truth = collision(v1, 11.0, v2, 3.2, -0.4, 90, 8.0, 5.0);
  c.unknowns = {speed_of(0, "V1"), speed_of(1, "V2")};
  c.start = {6.0, 12.0};
  c.crash3_seed = true;
  fill_evidence(&c, [&](const SimulationResult& r, const TraceRecorder&, Evidence* e) {
    e->rest = {rest_from(r, 0), rest_from(r, 1)};
    e->crush = {crush_from(c.truth, r, 0, Side::Front), crush_from(c.truth, r, 1, Side::Right)};
    e->departure = {departure_from(r, 0, true), departure_from(r, 1, true)};
  });
  return c;
}

// 2. Rear-end with a 0.4 m lateral offset: V1 at 16 m/s into V2 ahead at 6 m/s, 0.05 m apart,
// both braked at 0.7. Evidence: rest of both, crush V1 front and V2 rear (no departure).
RoundTrip rear_end() {
  RoundTrip c;
  c.name = "rear-end";
  Vehicle v1 = crash3_car("V1");
  Vehicle v2 = crash3_car("V2");
  testing::brake_all(&v1, 0.7);
  testing::brake_all(&v2, 0.7);
  c.truth = collision(v1, 16.0, v2, 2.1 + 2.5 + 0.05, 0.4, 0, 6.0, 6.0);
  c.unknowns = {speed_of(0, "V1"), speed_of(1, "V2")};
  c.start = {10.0, 10.0};
  fill_evidence(&c, [&](const SimulationResult& r, const TraceRecorder&, Evidence* e) {
    e->rest = {rest_from(r, 0), rest_from(r, 1)};
    e->crush = {crush_from(c.truth, r, 0, Side::Front), crush_from(c.truth, r, 1, Side::Rear)};
  });
  return c;
}

// 3. Head-on with a 1.0 m offset, V2 approaching at 182 deg: three unknowns, both speeds and
// V2's heading (+-5 deg around the case's 180). Both braked at 0.5. Evidence: rest of both,
// crush of both fronts, departure directions (no speeds).
RoundTrip head_on_offset() {
  RoundTrip c;
  c.name = "head-on offset";
  Vehicle v1 = crash3_car("V1");
  Vehicle v2 = crash3_car("V2");
  testing::brake_all(&v1, 0.5);
  testing::brake_all(&v2, 0.5);
  c.truth = collision(v1, 12.0, v2, 2.1 + 2.1 + 0.1, 1.0, 182, 10.0, 6.0);
  c.unknowns = {speed_of(0, "V1"), speed_of(1, "V2"), heading_of(1, "V2", 5.0)};
  c.start = {8.0, 14.0, 180.0 * kDegToRad};
  fill_evidence(&c, [&](const SimulationResult& r, const TraceRecorder&, Evidence* e) {
    e->rest = {rest_from(r, 0), rest_from(r, 1)};
    e->crush = {crush_from(c.truth, r, 0, Side::Front), crush_from(c.truth, r, 1, Side::Front)};
    e->departure = {departure_from(r, 0, false), departure_from(r, 1, false)};
  });
  return c;
}

// 4. Spin-out of a single car: 22 m/s, heading 3 deg, rear wheels locked and 4 deg of steer,
// so it yaws through more than a quarter turn to rest. Unknowns: speed and heading (+-10 deg
// around the case's 0). Evidence: rest (x, y, heading) and the tire marks of LF and RR, six
// points each sampled from the recorded wheel paths.
RoundTrip spin_out() {
  RoundTrip c;
  c.name = "spin-out with marks";
  Vehicle car = testing::mid_size_car("V1");
  testing::brake_wheels(&car, {Wheel::LR, Wheel::RR}, 1.0);
  testing::steer_constant(&car, 4.0 * kDegToRad);
  c.truth = testing::single_vehicle(car, 22.0);
  c.truth.start[0].heading = 3.0 * kDegToRad;
  c.truth.simulation.max_time = 10.0;
  c.unknowns = {speed_of(0, "V1"), heading_of(0, "V1", 10.0)};
  c.start = {15.0, 0.0};
  fill_evidence(&c, [&](const SimulationResult& r, const TraceRecorder& trace, Evidence* e) {
    EXPECT_GT(std::abs(r.vehicles[0].final_state.heading), 90.0 * kDegToRad);
    e->rest = {rest_from(r, 0)};
    const std::size_t every = trace.records.size() / 8;
    e->marks = {mark_from(trace, 0, static_cast<int>(Wheel::LF), every, every, 6),
                mark_from(trace, 0, static_cast<int>(Wheel::RR), every, every, 6)};
  });
  return c;
}

// The grass polygon of case 5 and its friction.
constexpr double kGrassFriction = 0.35;
FrictionZone grass() {
  FrictionZone zone;
  zone.name = "grass";
  zone.friction = kGrassFriction;
  zone.kind = FrictionZone::Kind::Polygon;
  zone.polygon = {{3.5, -1.2}, {30.0, -1.2}, {30.0, -30.0}, {3.5, -30.0}};
  return zone;
}

// 5. A 60 deg front-to-side into V2's left side (V2 heading -60, crossing from V1's right) with
// a grass polygon (friction 0.35 against 0.75) where both cars run after the impact. Both
// braked at 0.8. Evidence: rest of both, crush V1 front and V2 left, departure directions.
RoundTrip friction_polygon() {
  RoundTrip c;
  c.name = "friction polygon";
  Vehicle v1 = crash3_car("V1");
  Vehicle v2 = crash3_car("V2");
  testing::brake_all(&v1, 0.8);
  testing::brake_all(&v2, 0.8);
  c.truth = collision(v1, 13.0, v2, 3.35, 0.3, -60, 7.0, 6.0);
  c.truth.surface.zones = {grass()};
  c.unknowns = {speed_of(0, "V1"), speed_of(1, "V2")};
  c.start = {9.0, 11.0};
  fill_evidence(&c, [&](const SimulationResult& r, const TraceRecorder& trace, Evidence* e) {
    // The zone matters: some wheel of each car ran on the grass.
    for (int v = 0; v < 2; ++v) {
      bool on_grass = false;
      for (const auto& record : trace.records) {
        for (const WheelState& w : record.wheels[v]) on_grass = on_grass || w.friction < 0.5;
      }
      EXPECT_TRUE(on_grass) << "vehicle " << v;
    }
    e->rest = {rest_from(r, 0), rest_from(r, 1)};
    e->crush = {crush_from(c.truth, r, 0, Side::Front), crush_from(c.truth, r, 1, Side::Left)};
    e->departure = {departure_from(r, 0, false), departure_from(r, 1, false)};
  });
  return c;
}

// 6. An articulated vehicle: a tractor-semitrailer (testing::tractor_semitrailer, all axles
// braked at 0.6 from t = 0, the trailer 4 deg out of line at impact) strikes the left side of a
// car crossing from its right (heading -90), braked at 0.8. Unknowns: both speeds and the
// start articulation (+-10 deg around the case's 0). Evidence: rest of both (the tractor's CG)
// and of the trailer, crush of the car's left side, and the tire mark of the trailer's left
// wheel (LT), six points from its recorded path.
RoundTrip articulated() {
  RoundTrip c;
  c.name = "tractor-semitrailer";
  Vehicle truck = testing::tractor_semitrailer("T1");
  testing::brake_all(&truck, 0.6);
  testing::brake_trailer(&truck, 0.6);
  testing::give_structure(&truck, 2.0e6);
  Vehicle car = crash3_car("V2");
  testing::brake_all(&car, 0.8);
  c.truth = collision(truck, 12.0, car, 3.05, 0.6, -90, 5.0, 10.0);
  c.truth.start[0].articulation = 4.0 * kDegToRad;
  c.unknowns = {speed_of(0, "T1"), speed_of(1, "V2"), articulation_of(0, "T1", 10.0)};
  c.start = {8.0, 8.0, 0.0};
  fill_evidence(&c, [&](const SimulationResult& r, const TraceRecorder& trace, Evidence* e) {
    EXPECT_TRUE(r.contact);
    // The rest of both vehicles and of the trailer.
    RestEvidence trailer_rest;
    trailer_rest.vehicle = 0;
    trailer_rest.trailer = true;
    EXPECT_EQ(r.trailers.size(), 1u);
    if (!r.trailers.empty()) {
      trailer_rest.position = r.trailers[0].body.final_state.position;
      trailer_rest.heading = r.trailers[0].body.final_state.heading;
    }
    e->rest = {rest_from(r, 0), rest_from(r, 1), trailer_rest};
    e->crush = {crush_from(c.truth, r, 1, Side::Left)};
    // The trailer body comes after the two vehicles; its LR wheel is the trailer's LT.
    MarkEvidence mark;
    mark.vehicle = 0;
    mark.wheel = kTrailerWheelLT;
    const std::size_t every = trace.records.size() / 8;
    for (std::size_t i = every; i < trace.records.size() && mark.points.size() < 6; i += every) {
      mark.points.push_back(trace.records[i].wheels[2][static_cast<int>(Wheel::LR)].position);
    }
    EXPECT_EQ(mark.points.size(), 6u);
    e->marks = {mark};
  });
  return c;
}

// What a round trip hands the fitter: the case with the wrong start values and its evidence.
struct Prepared {
  Scenario base;
  ParameterSet parameters;
  std::vector<double> truth;
  FitOptions options;
};

Prepared prepare(const RoundTrip& c, const Evidence& evidence) {
  Prepared p;
  FitSpec spec;
  spec.unknowns = c.unknowns;
  // The model is given exactly here (the truth's own stiffness and frictions): these round
  // trips test the search and the covariance; the nuisance parameters have their own tests and
  // the calibration study (calibration_test.cpp).
  spec.model_uncertainty.automatic = false;
  std::vector<Problem> problems;
  const ParameterSet at_truth = build_parameters(c.truth, spec, &problems);
  for (const Unknown& u : at_truth.unknowns) p.truth.push_back(u.start);
  p.base = apply_parameters(c.truth, at_truth, c.start);
  p.base.evidence = evidence;
  // Built from the base, so that the case's own start values are the wrong ones, not the truth.
  p.parameters = build_parameters(p.base, spec, &problems);
  EXPECT_TRUE(problems.empty());
  p.options.starts = 2;
  p.options.threads = 2;
  if (c.crash3_seed) {
    EXPECT_TRUE(add_crash3_seed(crash3_seed(p.base, p.parameters), &p.options)) << c.name;
  }
  return p;
}

std::vector<RoundTrip> all_round_trips() {
  return {front_to_side(), rear_end(),         head_on_offset(),
          spin_out(),      friction_polygon(), articulated()};
}

// Speeds back within 0.5 %; angles within 0.05 deg (1 % of the default heading sigma).
void expect_recovered(const RoundTrip& c, const Prepared& p, const FitSummary& s) {
  ASSERT_EQ(s.values.size(), p.truth.size());
  for (std::size_t i = 0; i < p.truth.size(); ++i) {
    const Unknown& u = p.parameters.unknowns[i];
    const double error = s.values[i] - p.truth[i];
    if (u.kind == UnknownKind::Speed) {
      report(c.name + " noise-free " + u.name + " relative error", error / p.truth[i]);
      EXPECT_LE(std::abs(error), 0.005 * p.truth[i]) << c.name << " " << u.name;
    } else {
      report(c.name + " noise-free " + u.name + " error (deg)", error * kRadToDeg);
      EXPECT_LE(std::abs(error), 0.05 * kDegToRad) << c.name << " " << u.name;
    }
  }
}

}  // namespace

// Noise-free evidence drawn from a simulation: the fitter, started from the CRASH3 estimate or
// the case's wrong start values, gives the true speeds (and heading) back within 0.5 %, in all
// six configurations (front-to-side, rear-end, head-on offset, spin-out with marks, a friction
// polygon, a tractor-semitrailer with a trailer-wheel mark), and says it converged with a cost
// near zero.
TEST(FitRoundTrip, NoiseFreeEvidenceGivesTheTruthBack) {
  for (const RoundTrip& c : all_round_trips()) {
    SCOPED_TRACE(c.name);
    const Prepared p = prepare(c, c.truth.evidence);
    const ResidualModel model(p.base, p.parameters);
    EXPECT_LT(model.evaluate(p.truth).cost, 1e-12) << "the evidence is the truth's own";
    const auto t0 = std::chrono::steady_clock::now();
    const FitSummary s = fit(model, p.options);
    report(c.name + " fit wall s",
           std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
    report(c.name + " evaluations", static_cast<double>(s.evaluations));
    EXPECT_EQ(s.status, FitStatus::Converged) << s.message();
    // Near zero, not zero: the cost is rough at the 1e-2 level (time-step quantisation), so a
    // fit can stop a hair away from the truth with the speeds still within 0.5 %.
    EXPECT_LT(s.cost, 1e-2);
    expect_recovered(c, p, s);
  }
}

// Evidence with a normal error of its sigma on every measured value (fixed seed): each fitted
// unknown is within 3 of its own standard deviations (from the covariance) of the truth, and
// the standard deviation exists.
TEST(FitRoundTrip, NoisyEvidenceWithinThreeStandardDeviations) {
  std::uint64_t seed = 20240501;
  for (const RoundTrip& c : all_round_trips()) {
    SCOPED_TRACE(c.name);
    const Prepared p = prepare(c, with_noise(c.truth.evidence, ++seed));
    const ResidualModel model(p.base, p.parameters);
    const FitSummary s = fit(model, p.options);
    EXPECT_EQ(s.status, FitStatus::Converged) << s.message();
    report(c.name + " noisy cost", s.cost);
    report(c.name + " noisy dof", s.degrees_of_freedom);
    ASSERT_TRUE(s.sd.has_value());
    for (std::size_t i = 0; i < p.truth.size(); ++i) {
      const Unknown& u = p.parameters.unknowns[i];
      const double sd = (*s.sd)[i];
      const double error = s.values[i] - p.truth[i];
      report(c.name + " noisy " + u.name + " error", error);
      report(c.name + " noisy " + u.name + " sd", sd);
      EXPECT_GT(sd, 0.0) << u.name;
      EXPECT_LE(std::abs(error), 3.0 * sd) << u.name;
    }
  }
}

namespace {

// A single car braked on all wheels at 0.8 (no yaw): the rest position is a smooth function of
// the start speed and heading.
Scenario straight_braking(double speed, double heading_deg) {
  Vehicle car = testing::mid_size_car("V1");
  testing::brake_all(&car, 0.8);
  Scenario s = testing::single_vehicle(car, speed);
  s.start[0].heading = heading_deg * kDegToRad;
  s.simulation.max_time = 10.0;
  return s;
}

ParameterSet parameters_of(const Scenario& s, const std::vector<UnknownSpec>& unknowns) {
  FitSpec spec;
  spec.unknowns = unknowns;
  spec.model_uncertainty.automatic = false;  // as in prepare()
  std::vector<Problem> problems;
  ParameterSet p = build_parameters(s, spec, &problems);
  EXPECT_TRUE(problems.empty());
  return p;
}

}  // namespace

// Levenberg-Marquardt alone (optimizer "ceres") and the derivative-free stages alone
// ("nlopt"), from the same single start, reach the same optimum of a smooth problem (straight
// braking, unknown speed and heading, noisy rest evidence): values within 1 % of their sd,
// costs within 1e-4.
TEST(FitOptimizers, CeresAloneAndNloptAloneReachTheSameOptimum) {
  Scenario truth = straight_braking(18.0, 2.0);
  const SimulationResult r = simulate(truth);
  ASSERT_EQ(r.status, RunStatus::Completed);
  truth.evidence.rest = {rest_from(r, 0)};
  truth.evidence = with_noise(truth.evidence, 99);
  Scenario base = truth;
  base.start[0].speed = 12.0;
  base.start[0].heading = -3.0 * kDegToRad;
  const ParameterSet p = parameters_of(base, {speed_of(0, "V1"), heading_of(0, "V1", 10.0)});
  const ResidualModel model(base, p);
  FitOptions options;
  options.starts = 0;  // only the case's start values
  options.optimizer = "ceres";
  const FitSummary ceres = fit(model, options);
  options.optimizer = "nlopt";
  const FitSummary nlopt = fit(model, options);
  ASSERT_EQ(ceres.status, FitStatus::Converged) << ceres.message();
  ASSERT_EQ(nlopt.status, FitStatus::Converged) << nlopt.message();
  ASSERT_TRUE(ceres.sd && nlopt.sd);
  report("ceres cost", ceres.cost);
  report("nlopt cost", nlopt.cost);
  for (int i = 0; i < 2; ++i) {
    report(p.unknowns[i].name + " ceres - nlopt in sd",
           (ceres.values[i] - nlopt.values[i]) / (*ceres.sd)[i]);
    EXPECT_LE(std::abs(ceres.values[i] - nlopt.values[i]), 0.01 * (*ceres.sd)[i]);
  }
  EXPECT_NEAR(ceres.cost, nlopt.cost, 1e-4);
  // Not a trivial optimum: the noise leaves a cost of order the residual count.
  EXPECT_GT(ceres.cost, 0.1);
}

// Cars that never separate (fit/fit.md): V1 pushes a braked, parked V2 northward at walking
// pace and both come to rest still pressed together, so the run separates them at its end, at
// rest. Their separation's direction, and so their departures measured northward (90 deg), are
// the way they last went, not the 0 deg of a velocity that has no direction.
TEST(FitResiduals, APairThatNeverSeparatesIsScoredByTheWayItLastWent) {
  Vehicle pusher = testing::crash_car("V1");
  Vehicle parked = testing::crash_car("V2");
  testing::brake_all(&pusher, 0.3);
  testing::brake_all(&parked, 1.0);
  Scenario base = testing::two_body(pusher, testing::start_at(0.0, 0.0, 0.5 * kPi, 2.0), parked,
                                    testing::start_at(0.0, 4.601, 0.5 * kPi, 0.0));
  base.simulation.max_time = 10.0;
  const SimulationResult run = simulate(base);
  ASSERT_EQ(run.status, RunStatus::Completed);
  for (const VehicleOutcome& v : run.vehicles) {
    ASSERT_TRUE(v.at_rest) << v.id;
    ASSERT_DOUBLE_EQ(v.primary_separation.state.speed(), 0.0) << v.id;  // separated at rest
    // The separation's direction is the velocity's it last moved with (core/simulate.h).
    EXPECT_NEAR(v.primary_separation.direction(), 0.5 * kPi, 0.03) << v.id;
  }
  for (int v = 0; v < 2; ++v) {
    DepartureEvidence departure;
    departure.vehicle = v;
    departure.direction = 0.5 * kPi;
    base.evidence.departure.push_back(departure);
  }
  const ResidualModel model(base, parameters_of(base, {speed_of(0, "V1")}));
  const Evaluation at_truth = model.evaluate({2.0});
  ASSERT_TRUE(at_truth.ok);
  int scored = 0;
  for (const ResidualBlock& block : at_truth.blocks) {
    if (block.evidence.rfind("departure ", 0) != 0) continue;
    ASSERT_EQ(block.components[0], "direction");
    report(block.evidence + ": direction scored (deg)", block.simulated[0]);
    EXPECT_NEAR(block.simulated[0], 90.0, 2.0) << block.evidence;
    ++scored;
  }
  EXPECT_EQ(scored, 2);
}

// A start at which the vehicles miss each other (V1 creeping at 0.5 m/s, V2 crossing at 20 m/s
// clears V1's front before it arrives) is the only start; the contact penalty and the crush and
// departure residuals lead the search back to the collision, and the true speeds come back
// within 0.5 %.
TEST(FitSearch, StartThatMissesConvergesToTheContactSolution) {
  RoundTrip c = front_to_side();
  c.start = {0.5, 20.0};
  c.crash3_seed = false;
  Prepared p = prepare(c, c.truth.evidence);
  p.options.starts = 0;
  const ResidualModel model(p.base, p.parameters);
  const Evaluation at_start = model.evaluate(p.parameters.start_values());
  ASSERT_TRUE(at_start.ok);
  EXPECT_FALSE(at_start.contact) << "the start must miss";
  report("cost at the missing start", at_start.cost);
  const FitSummary s = fit(model, p.options);
  EXPECT_EQ(s.status, FitStatus::Converged) << s.message();
  EXPECT_TRUE(s.best.contact);
  expect_recovered(c, p, s);
}

// Bounds: V1.speed capped at 9 m/s below its true 11 m/s. The fit stays inside every range (the
// best, every minimum and alternative), V1 ends on its bound and is flagged, V2 is not; and
// the spin-out's heading limited to 0 +- 2 deg (truth 3 deg) ends on its upper bound, flagged,
// with the speed free.
TEST(FitBounds, BoundsAreRespectedAndAnUnknownPinnedAtOneIsFlagged) {
  auto inside = [](const ParameterSet& p, const std::vector<double>& x) {
    for (int i = 0; i < p.size(); ++i) {
      EXPECT_GE(x[i], p.unknowns[i].lower) << p.unknowns[i].name;
      EXPECT_LE(x[i], p.unknowns[i].upper) << p.unknowns[i].name;
    }
  };
  {
    RoundTrip c = front_to_side();
    c.unknowns[0].max = 9.0;
    const Prepared p = prepare(c, c.truth.evidence);
    const ResidualModel model(p.base, p.parameters);
    const FitSummary s = fit(model, p.options);
    ASSERT_NE(s.status, FitStatus::Failed) << s.message();
    inside(p.parameters, s.values);
    for (const LocalMinimum& m : s.minima) inside(p.parameters, m.values);
    for (const LocalMinimum& m : s.alternatives) inside(p.parameters, m.values);
    report("V1.speed capped at 9", s.values[0]);
    EXPECT_NEAR(s.values[0], 9.0, 1e-6 * 60.0);
    ASSERT_EQ(s.at_bound.size(), 2u);
    EXPECT_TRUE(s.at_bound[0]);
    EXPECT_FALSE(s.at_bound[1]);
  }
  {
    RoundTrip c = spin_out();
    c.unknowns[1].within = 2.0 * kDegToRad;
    const Prepared p = prepare(c, c.truth.evidence);
    const ResidualModel model(p.base, p.parameters);
    const FitSummary s = fit(model, p.options);
    ASSERT_NE(s.status, FitStatus::Failed) << s.message();
    inside(p.parameters, s.values);
    for (const LocalMinimum& m : s.minima) inside(p.parameters, m.values);
    report("spin-out heading limited to +-2 deg", s.values[1] * kRadToDeg);
    EXPECT_NEAR(s.values[1], 2.0 * kDegToRad, 1e-6 * 4.0 * kDegToRad);
    EXPECT_FALSE(s.at_bound[0]);
    EXPECT_TRUE(s.at_bound[1]);
  }
}

// An impossible unknown is a problem at its entry of fit.unknowns, so that the case reader can
// locate it without building the unknowns one at a time: an empty range (min above max) at
// fit.unknowns[1], the speed of a fixed object at fit.unknowns[2]; the well-formed entry before
// them has none. A default nuisance parameter no entry lists (the road friction of a case whose
// road has none: a prior of mean and sd 0) is a problem of `fit`.
TEST(FitParameters, AnImpossibleUnknownIsAProblemAtItsEntry) {
  Scenario s =
      testing::two_body(crash3_car("V1"), testing::start_at(0, 0, 0, 10.0),
                        testing::fixed_barrier("B1", 1.0, 10.0), testing::start_at(20.0, 0, 0, 0));
  FitSpec spec;
  UnknownSpec empty = speed_of(0, "V1");
  empty.min = 10.0;
  empty.max = 5.0;
  spec.unknowns = {speed_of(0, "V1"), empty, speed_of(1, "B1")};
  spec.model_uncertainty.automatic = false;
  std::vector<Problem> problems;
  build_parameters(s, spec, &problems);
  ASSERT_EQ(problems.size(), 2u);
  EXPECT_EQ(problems[0].field, "fit.unknowns[1]");
  EXPECT_EQ(problems[0].message, "fit.unknowns V1.speed: empty range (10 .. 5 m/s in SI)");
  EXPECT_EQ(problems[1].field, "fit.unknowns[2]");
  EXPECT_EQ(problems[1].message,
            "fit.unknowns B1.speed: B1 is a fixed object, which never moves; only its "
            "stiffness can be fitted");

  Scenario frictionless = testing::single_vehicle(crash3_car("V1"), 10.0, 0.0);
  frictionless.evidence.rest.push_back(RestEvidence{});
  FitSpec nuisance;
  nuisance.unknowns = {speed_of(0, "V1")};
  problems.clear();
  const ParameterSet set = build_parameters(frictionless, nuisance, &problems);
  ASSERT_EQ(set.size(), 2) << "V1.speed and surface.friction";
  ASSERT_EQ(problems.size(), 1u);
  EXPECT_EQ(problems[0].field, "fit");
  EXPECT_EQ(problems[0].message.rfind("fit.unknowns surface.friction: empty range", 0), 0u)
      << problems[0].message;
}

// The same fit on 1, 2 and 3 threads gives bit-identical results: values, cost, sd,
// evaluations, every minimum (noisy front-to-side, so that several starts and basins matter).
// The stages, the simulations of a Jacobian's differences and those of the profile points
// inside a stage run in parallel; none of it may show.
TEST(FitThreads, OneTwoAndThreeThreadsGiveIdenticalResults) {
  const RoundTrip c = front_to_side();
  Prepared p = prepare(c, with_noise(c.truth.evidence, 7));
  p.options.starts = 4;
  const ResidualModel model(p.base, p.parameters);
  p.options.threads = 1;
  const FitSummary one = fit(model, p.options);
  for (int threads : {2, 3}) {
    SCOPED_TRACE(std::to_string(threads) + " threads");
    p.options.threads = threads;
    const FitSummary more = fit(model, p.options);
    EXPECT_EQ(one.status, more.status);
    EXPECT_EQ(one.values, more.values);
    EXPECT_EQ(one.cost, more.cost);
    EXPECT_EQ(one.evaluations, more.evaluations);
    EXPECT_EQ(one.simulations, more.simulations);
    ASSERT_TRUE(one.sd && more.sd);
    EXPECT_EQ(*one.sd, *more.sd);
    EXPECT_EQ(one.at_bound, more.at_bound);
    ASSERT_EQ(one.minima.size(), more.minima.size());
    for (std::size_t i = 0; i < one.minima.size(); ++i) {
      EXPECT_EQ(one.minima[i].values, more.minima[i].values);
      EXPECT_EQ(one.minima[i].cost, more.minima[i].cost);
      EXPECT_EQ(one.minima[i].origin, more.minima[i].origin);
    }
    EXPECT_EQ(one.alternatives.size(), more.alternatives.size());
  }
  report("minima", static_cast<double>(one.minima.size()));
  report("evaluations", static_cast<double>(one.evaluations));
}

// The residual bookkeeping against a hand computation. Straight braking keeps a symmetric car
// on its axis (y = 0, heading 0) whatever its speed, so with one rest item at (x_true, 0.6 m,
// 15 deg), sigmas 0.3 m and 5 deg, the fit matches x and leaves by hand:
//   y: (0 - 0.6) / 0.3 = -2,  heading: (0 - 15) / 5 = -3,  cost = 4 + 9 = 13,
//   shares of cost 4/13 = 30.8 % and 9/13 = 69.2 %.
TEST(FitResiduals, ResidualNumbersMatchAHandComputation) {
  Scenario truth = straight_braking(15.0, 0.0);
  const SimulationResult r = simulate(truth);
  ASSERT_EQ(r.status, RunStatus::Completed);
  RestEvidence rest;
  rest.vehicle = 0;
  rest.position = {r.vehicles[0].final_state.position.x(), 0.6};
  rest.heading = 15.0 * kDegToRad;
  rest.sigma_position = 0.3;
  rest.sigma_heading = 5.0 * kDegToRad;
  Scenario base = truth;
  base.start[0].speed = 10.0;
  base.evidence.rest = {rest};
  const ParameterSet p = parameters_of(base, {speed_of(0, "V1")});
  const ResidualModel model(base, p);
  EXPECT_EQ(model.residual_count(), 4);
  FitOptions options;
  options.starts = 2;
  const FitSummary s = fit(model, options);
  ASSERT_EQ(s.status, FitStatus::Converged) << s.message();
  ASSERT_EQ(s.best.blocks.size(), 1u);
  const ResidualBlock& b = s.best.blocks[0];
  EXPECT_EQ(b.evidence, "rest V1");
  ASSERT_EQ(b.components, (std::vector<std::string>{"x", "y", "heading", "still moving (speed)"}));
  EXPECT_EQ(b.measured[1], 0.6);
  EXPECT_NEAR(b.measured[2], 15.0, 1e-12);
  EXPECT_NEAR(b.sigma[2], 5.0, 1e-12);
  EXPECT_NEAR(b.simulated[1], 0.0, 1e-9);
  EXPECT_NEAR(b.simulated[2], 0.0, 1e-9);
  EXPECT_NEAR(b.normalized[1], -2.0, 1e-8);
  EXPECT_NEAR(b.normalized[2], -3.0, 1e-8);
  EXPECT_EQ(b.normalized[3], 0.0);  // at rest
  for (std::size_t k = 0; k < b.components.size(); ++k) {
    EXPECT_DOUBLE_EQ(b.normalized[k], (b.simulated[k] - b.measured[k]) / b.sigma[k]);
  }
  report("x residual", b.normalized[0]);
  EXPECT_LT(std::abs(b.normalized[0]), 0.01);
  EXPECT_NEAR(s.cost, 13.0, 1e-3);
  EXPECT_DOUBLE_EQ(s.cost, b.cost());
  EXPECT_NEAR(100.0 * b.normalized[1] * b.normalized[1] / s.cost, 100.0 * 4.0 / 13.0, 0.01);
  EXPECT_NEAR(100.0 * b.normalized[2] * b.normalized[2] / s.cost, 100.0 * 9.0 / 13.0, 0.01);
  // x, y and heading less the one unknown; the still-moving penalty is not a measurement.
  EXPECT_EQ(s.degrees_of_freedom, 2);
  EXPECT_NEAR(s.values[0], 15.0, 0.005 * 15.0);
}

// The crush residuals of a rear profile: C1 lies at the vehicle's LEFT end (the corrected case
// format), and an item that states c1_end: right with its depths in the reverse order is the
// same measurement. In the offset rear-end (V1 strikes the left part of V2's rear), at the
// truth and at a wrong trial alike, the mirrored item gives the normal item's residuals in the
// reverse order; read from the wrong end, the profile would not match the truth's own crush.
TEST(FitResiduals, RearProfileStationsFollowTheC1End) {
  const RoundTrip c = rear_end();
  const SimulationResult r = simulate(c.truth);
  ASSERT_EQ(r.status, RunStatus::Completed);
  const CrushEvidence& rear = c.truth.evidence.crush[1];
  ASSERT_EQ(rear.side, Side::Rear);
  // C1 at y = D - L/2 (the left end), C6 at D + L/2, measured here without the station helper.
  const Periphery& struck = r.peripheries[1];
  EXPECT_NEAR(rear.depths.front(),
              residual_crush_at(struck, Side::Rear, rear.offset - 0.5 * rear.width), 1e-12);
  EXPECT_NEAR(rear.depths.back(),
              residual_crush_at(struck, Side::Rear, rear.offset + 0.5 * rear.width), 1e-12);
  EXPECT_GT(std::abs(rear.depths.front() - rear.depths.back()), 0.005)
      << "the profile must not be symmetric for the test to tell the ends apart";

  Scenario mirrored = c.truth;
  CrushEvidence& from_right = mirrored.evidence.crush[1];
  from_right.c1_end = CrushEnd::Right;
  std::reverse(from_right.depths.begin(), from_right.depths.end());
  Scenario wrong_end = c.truth;
  wrong_end.evidence.crush[1].c1_end = CrushEnd::Right;

  const Prepared p = prepare(c, c.truth.evidence);
  const ResidualModel normal(c.truth, p.parameters);
  const ResidualModel mirror(mirrored, p.parameters);
  const ResidualModel misread(wrong_end, p.parameters);
  EXPECT_GT(misread.evaluate(p.truth).cost, 0.01);
  for (const std::vector<double>& values : {p.truth, p.parameters.start_values()}) {
    const Evaluation a = normal.evaluate(values);
    const Evaluation b = mirror.evaluate(values);
    ASSERT_TRUE(a.ok && b.ok);
    auto rear_block = [](const Evaluation& e) {
      const auto found = std::find_if(
          e.blocks.begin(), e.blocks.end(),
          [](const ResidualBlock& block) { return block.evidence == "crush V2 rear"; });
      EXPECT_NE(found, e.blocks.end());
      return found == e.blocks.end() ? ResidualBlock{} : *found;
    };
    const ResidualBlock x = rear_block(a);
    const ResidualBlock y = rear_block(b);
    // The stations C1..Cn, then the profile's common offset, which the order cannot change.
    ASSERT_EQ(y.normalized.size(), x.normalized.size());
    ASSERT_EQ(x.components.back(), "common offset");
    const std::size_t n = x.normalized.size() - 1;
    for (std::size_t i = 0; i < n; ++i) {
      EXPECT_NEAR(y.normalized[i], x.normalized[n - 1 - i], 1e-9) << "C" << i + 1;
      EXPECT_NEAR(y.simulated[i], x.simulated[n - 1 - i], 1e-12) << "C" << i + 1;
    }
    EXPECT_NEAR(y.normalized[n], x.normalized[n], 1e-9);
    EXPECT_NEAR(b.cost, a.cost, 1e-9 * std::max(1.0, a.cost));
  }
}

// A search cut off by its budget says so: one evaluation per unknown for each stage and one
// Levenberg-Marquardt iteration from a start that misses gives status NotConverged (what the
// command maps to exit 3), with results still filled in.
TEST(FitStatus, BudgetExhaustedIsNotConverged) {
  RoundTrip c = front_to_side();
  c.start = {0.5, 20.0};
  c.crash3_seed = false;
  Prepared p = prepare(c, c.truth.evidence);
  p.options.starts = 0;
  p.options.global_evaluations_per_unknown = 1;
  p.options.refine_evaluations_per_unknown = 1;
  p.options.polish_iterations = 1;
  const ResidualModel model(p.base, p.parameters);
  const FitSummary s = fit(model, p.options);
  EXPECT_EQ(s.status, FitStatus::NotConverged) << s.message();
  EXPECT_STREQ(fit_status_name(s.status), "not_converged");
  EXPECT_EQ(s.values.size(), 2u);
  EXPECT_TRUE(s.best.ok);
}

// A search whose stages stop at their budgets, ending at the minimum (noise-free evidence, the
// true values as the case's start: chi-square 0), and a final Levenberg-Marquardt polish that
// finds no step that lowers the cost: the fit has converged; exit 3 is for a search stopped
// while still moving. The polish hands back its start in its own units, x / scale x scale,
// which for V2.x = 3.3 m (scale 0.1 m) is 3.2999999999999994 m, a point whose chi-square is
// not exactly 0: a polish that did not lower the cost, whose verdict was dropped with its point.
TEST(FitStatus, APolishThatFindsNoLowerCostAtTheBestHasConverged) {
  RoundTrip c;
  c.name = "front-to-side, V2.x unknown";
  Vehicle v1 = crash3_car("V1");
  Vehicle v2 = crash3_car("V2");
  testing::brake_all(&v1, 0.6);
  testing::brake_all(&v2, 0.6);
  c.truth = collision(v1, 11.0, v2, 3.3, -0.4, 90, 8.0, 5.0);
  UnknownSpec x;
  x.name = "V2.x";
  x.kind = UnknownKind::X;
  x.vehicle = 1;
  x.within = 0.5;
  c.unknowns = {speed_of(0, "V1"), speed_of(1, "V2"), x};
  c.start = {11.0, 8.0, 3.3};
  fill_evidence(&c, [&](const SimulationResult& r, const TraceRecorder&, Evidence* e) {
    e->rest = {rest_from(r, 0), rest_from(r, 1)};
    e->crush = {crush_from(c.truth, r, 0, Side::Front), crush_from(c.truth, r, 1, Side::Right)};
  });
  Prepared p = prepare(c, c.truth.evidence);
  p.options.starts = 0;
  p.options.global_evaluations_per_unknown = 1;
  p.options.refine_evaluations_per_unknown = 1;
  const ResidualModel model(p.base, p.parameters);
  const FitSummary s = fit(model, p.options);
  for (const std::string& note : s.notes) std::printf("  %s\n", note.c_str());
  EXPECT_EQ(s.status, FitStatus::Converged) << s.message();
  EXPECT_TRUE(s.best.ok);
}

}  // namespace smacfit
