// Impact-to-rest ("trajectory") analysis: the separation velocity of a vehicle from where and
// how it came to rest, for the CRASH3 linear-momentum solution.
//
// The method follows the EDCRASH trajectory option (design note D8, [P] HVE EDCRASH manual
// ch. 2/4): a closed-form spin-out / rollout seed (estimate_spin_out in core/crash3.h) is
// refined by SHOOTING with the smacfit trajectory engine: a one-vehicle copy of the scenario is
// run from the vehicle's start position and heading (CRASH3: separation position and heading =
// impact position and heading) with a trial separation velocity and yaw rate until the simulated
// rest position and heading hit the measured ones within the EDCRASH tolerances (position within
// 10 % of the path length, heading within 10 % of the rotation).
//
// The shooter is a damped Gauss-Newton (Levenberg-Marquardt) iteration with forward-difference
// derivatives on three unknowns (speed, departure direction, yaw rate) and three residuals
// (rest X, Y, heading). It lives here, in core/, on purpose: the problem is a small square
// system whose residuals are smooth where it matters (a single vehicle, no collision, so none of
// the contact/no-contact discontinuities that make the full fit need derivative-free global
// searches), a hand-written 3x3 solve is a few dozen lines, and core/ must not depend on NLopt or
// Ceres. See core/crash3.md.
//
// Everything here is a pure function of its arguments: no I/O, no printing.
#pragma once

#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "core/crash3.h"
#include "core/scenario.h"
#include "core/simulate.h"

namespace smacfit {

// EDCRASH default rest tolerances (design note D8, H: rest X-Y 0.10, rest heading 0.10), with
// floors of our own so that a short or non-rotating run-out does not demand the impossible.
struct TrajectoryTolerances {
  double position_fraction = 0.10;       // of the simulated path length
  double heading_fraction = 0.10;        // of the measured rotation |rest heading - start heading|
  double min_position = 0.10;            // m [ours]: at least 10 cm
  double min_heading = 2.0 * kDegToRad;  // rad [ours]: at least 2 deg
};

struct TrajectoryOptions {
  TrajectoryTolerances tolerances;
  // The shooter stops once every residual is within this fraction of its tolerance [ours]: it
  // aims well inside the tolerance so that the answer does not sit on the edge of it.
  double target_fraction = 0.05;
  int max_iterations = 30;  // Gauss-Newton iterations per start
  // Shortest run allowed for the run-out (s) [ours]; the case's simulation.max_time is used when
  // longer. A run-out that has not stopped by then is not a rest prediction.
  double minimum_run_time = 30.0;
  double max_speed = 60.0;                // m/s, upper bound of the trial separation speed
  double max_yaw_rate = 720 * kDegToRad;  // rad/s, bound of the trial yaw rate (2 turns/s)
};

// One trial of the shooter: the separation state and what the engine made of it.
struct TrajectoryRun {
  double speed = 0;          // m/s
  double direction = 0;      // rad, earth heading of the CG velocity
  double yaw_rate = 0;       // rad/s, + clockwise
  bool valid = false;        // the run completed and the vehicle came to rest
  Vec2 rest_position{0, 0};  // m
  double rest_heading = 0;   // rad, cumulative
  double rest_time = 0;      // s
  double path_length = 0;    // m
};

struct TrajectoryAnalysis {
  int vehicle = -1;
  int rest_evidence = -1;     // index into evidence.rest
  bool heading_known = true;  // the rest item gives a heading; if not, yaw rate is fixed at 0
  Vec2 start_position{0, 0};  // m, = separation position (CRASH3)
  double start_heading = 0;   // rad
  Vec2 rest_position{0, 0};   // m, measured
  double rest_heading = 0;    // rad, measured (cumulative), when heading_known
  double rotation = 0;        // rad, measured rest heading - start heading

  SpinOutEstimate seed;         // closed-form seed (D8 step 1)
  double seed_drag_factor = 0;  // drag factor used for a straight-rollout seed (locks + rolling)

  TrajectoryRun best;         // the best run found (the answer when converged)
  int starts = 0;             // starting points tried
  int iterations = 0;         // Gauss-Newton iterations, all starts
  int simulations = 0;        // engine runs, all starts
  double run_time_limit = 0;  // s, max_time of the one-vehicle runs

  double position_miss = 0;        // m, |simulated - measured rest position|
  double heading_miss = 0;         // rad, simulated - measured rest heading (signed)
  double position_tolerance = 0;   // m
  double heading_tolerance = 0;    // rad
  bool converged = false;          // within both tolerances (heading only when known)
  std::string message;             // why not, when !converged
  std::vector<std::string> notes;  // modelling choices taken

  SeparationVelocity separation() const;  // of `best`; meaningful only when converged
};

// Shoots the run-out of `vehicle` (index into scenario.vehicles) from its start state to the rest
// evidence item `rest_index`.
TrajectoryAnalysis analyze_trajectory(const Scenario& scenario, int vehicle, int rest_index,
                                      const TrajectoryOptions& options = {});

// Where the separation velocity of a vehicle came from.
enum class SeparationSource {
  Departure,   // evidence.departure gives direction and speed
  Trajectory,  // trajectory analysis of evidence.rest (converged)
  None,        // not available (reason says why)
};
std::string_view separation_source_name(SeparationSource source);

struct VehicleSeparation {
  int vehicle = -1;
  SeparationSource source = SeparationSource::None;
  std::optional<SeparationVelocity> separation;  // set unless source is None
  int departure_evidence = -1;                   // index into evidence.departure, or -1
  std::optional<TrajectoryAnalysis> trajectory;  // when one was attempted
  std::string reason;                            // why None
  std::vector<std::string> notes;                // e.g. departure direction vs trajectory
};

// The separation state of every vehicle (same order as scenario.vehicles): from
// evidence.departure where it gives direction and speed, else from the trajectory analysis of
// the vehicle's first evidence.rest item. An unconverged trajectory analysis gives None.
std::vector<VehicleSeparation> estimate_separations(const Scenario& scenario,
                                                    const TrajectoryOptions& options = {});

// The separation states for analyze_crash3 when every vehicle has one, else nullopt.
std::optional<std::vector<SeparationVelocity>> usable_separations(
    const std::vector<VehicleSeparation>& separations);

}  // namespace smacfit
