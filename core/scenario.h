// The model of one case: vehicles, road surface, start state, numerical settings and evidence.
//
// Everything here is plain data in SI units (m, kg, s, N, rad). Angles are radians internally;
// the case file's degrees are converted by the reader. The frame is SAE, as in SMAC and CRASH3:
// earth X and Y in the road plane, Z down, so seen from above Y is 90 deg clockwise from X and
// headings and yaw rates are positive clockwise. Vehicle axes: x forward, y to the right.
//
// A Scenario is never modified by the engine; the fitter builds modified copies.
//
// The rules the data must satisfy are the structs' own: each `validate()` returns the problems
// of its struct (core/problem.h), its fields named by their path relative to the struct as the
// case format spells it; the rules are written once, in core/rules.cpp (a vehicle's in
// core/rules_vehicle.cpp, the evidence's in core/rules_evidence.cpp). Scenario::validate()
// gathers them all, simulate() refuses a scenario that has any, and the case reader locates
// each in the file.
#pragma once

#include <array>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "core/planar.h"
#include "core/problem.h"

namespace smacfit {

// Which rules a validate() applies: those of every run (simulate(), each evaluation of a fit), or
// also those of a case (what a case file may state; the case reader's). A case's add the limits
// of core/limits.h (cases/case-format.md, "Limits") and the ranges a fit's unknowns may carry a
// value past while the fit explores (a start speed >= 0, brake fractions and C(0) in [0, 1]: a
// speed's range, a factor on the brakes or the restitution): a run takes a body past a case's
// limits (the engine's tests: a negligible trailer) and what a fit explores.
enum class RuleSet { Run, Case };

inline constexpr double kGravity = 9.80665;  // m/s^2, standard gravity
inline constexpr double kPi = 3.14159265358979323846;
inline constexpr double kDegToRad = kPi / 180.0;
inline constexpr double kRadToDeg = 180.0 / kPi;

// Wheels in a fixed order; the index is used for every per-wheel array.
enum class Wheel : int { LF = 0, RF = 1, LR = 2, RR = 3 };
inline constexpr int kWheelCount = 4;
inline constexpr std::array<std::string_view, kWheelCount> kWheelNames = {"LF", "RF", "LR", "RR"};
inline constexpr bool is_front(int wheel) { return wheel < 2; }
// A trailer's wheels in tire-mark evidence (MarkEvidence::wheel): LT and RT.
inline constexpr int kTrailerWheelLT = 4;
inline constexpr int kTrailerWheelRT = 5;
// Name of a mark's wheel index: LF RF LR RR, LT RT (a trailer's), or CG for -1.
inline constexpr std::string_view mark_wheel_name(int wheel) {
  if (wheel == kTrailerWheelLT) return "LT";
  if (wheel == kTrailerWheelRT) return "RT";
  return wheel >= 0 && wheel < 4 ? kWheelNames[wheel] : std::string_view("CG");
}
inline constexpr bool is_left(int wheel) { return wheel % 2 == 0; }

// A piecewise-linear table of values against time. Before the first entry the first value
// holds, after the last entry the last value holds. Times are non-decreasing; two entries at
// the same time make a step (the later entry wins from that time on).
struct TimeTable {
  std::vector<double> times;   // s
  std::vector<double> values;  // unit of the quantity tabulated

  bool empty() const { return times.empty(); }
  double at(double t) const;

  // As many values as times, every entry finite, times non-decreasing ("[k]" is row k, "[k][0]"
  // its time, "[k][1]" its value, as the case format writes a table [[t, value], ...]).
  std::vector<Problem> validate() const;
};

struct Geometry {
  double length = 0;            // m, bumper to bumper
  double width = 0;             // m
  double cg_to_front = 0;       // m, CG to front bumper
  double wheelbase = 0;         // m
  double cg_to_front_axle = 0;  // m, "a"
  double track_front = 0;       // m
  double track_rear = 0;        // m

  double cg_to_rear() const { return length - cg_to_front; }               // m, CG to rear bumper
  double cg_to_rear_axle() const { return wheelbase - cg_to_front_axle; }  // m, "b"

  // The outline a fixed object needs: length and width > 0 (a case's within the limits of a
  // body, core/limits.h), 0 < cg_to_front < length.
  std::vector<Problem> validate_outline(RuleSet set = RuleSet::Run) const;
  // A vehicle's: the outline, a wheelbase and tracks > 0 (a case's within the limits of a body),
  // the wheelbase at most the length, 0 < cg_to_front_axle < wheelbase, the axles within the body.
  std::vector<Problem> validate(RuleSet set = RuleSet::Run) const;
};

struct TireProperties {
  // Cornering stiffness of each tire (N/rad, magnitude). Unset: the default of
  // default_cornering_stiffness() for the tire's static load.
  std::array<std::optional<double>, kWheelCount> cornering_stiffness{};
  // Per-tire friction multiplier (SMAC's TIRMU), dimensionless.
  std::array<double, kWheelCount> friction_multiplier{1.0, 1.0, 1.0, 1.0};
  // Rolling resistance as a fraction of the tire load (force = c_rr * Fz), applied against the
  // wheel's rolling direction. EDC's guidance for free-rolling undamaged tires is 0.01-0.02 of
  // the load (HVE EDCRASH manual, tables 2-6 and 5-1: 0.01/mu-0.02/mu of available friction).
  double rolling_resistance = 0.01;

  // Friction multipliers finite and >= 0, cornering stiffnesses (where given) finite and > 0,
  // rolling resistance in [0, 1): the tire model clamps friction at zero (max(0, NaN) is 0), so
  // a NaN or negative value would silently give a frictionless run instead of an error.
  std::vector<Problem> validate() const;
};

enum class Side : int { Front = 0, Rear = 1, Left = 2, Right = 3 };
inline constexpr std::array<std::string_view, 4> kSideNames = {"front", "rear", "left", "right"};

// CRASH3 stiffness of a surface: force per unit width F/L = A + B*C for residual crush C.
struct Crash3Stiffness {
  double A = 0;  // N/m
  double B = 0;  // N/m^2
  // Energy per unit width absorbed before permanent crush begins: G = A^2 / (2B), N.
  double G() const { return B > 0 ? A * A / (2.0 * B) : 0.0; }
};

// SMAC restitution parabola C(delta) = c0 - c1*delta + c2*delta^2 in the maximum crush delta of a
// radial vector (m-smac card 14; EDSMAC "restitution constant").
struct Restitution {
  double c0 = 0;                 // dimensionless
  double c1 = 0;                 // 1/m
  double c2 = 0;                 // 1/m^2
  static Restitution normal();   // 0.04606, 1.7547e-3 /in, 1.6711e-5 /in^2
  static Restitution plastic();  // 5.0e-5, 0.10 /in, 50.0 /in^2
  static Restitution elastic();  // 1.000, 2.0e-5 /in, 1.0e-10 /in^2
};

struct Structure {
  std::array<std::optional<double>, 4> kv{};               // N/m^2 per Side
  std::array<std::optional<Crash3Stiffness>, 4> crash3{};  // per Side
  // m, per Side: the crush depth at which a side's Kv is matched to its crash3 A, B (equal
  // energy, core/collision.md). A model input like the stiffness itself: the case reader sets it
  // from the case's crush evidence (resolve_matching_depths, core/structure.h), so the engine
  // never reads the evidence; unset: kDefaultMatchingDepth.
  std::array<std::optional<double>, 4> matching_depth{};
  Restitution restitution = Restitution::normal();

  // Kv (where given) finite and > 0, CRASH3 A finite and >= 0 and B finite and > 0, matching
  // depths finite and > 0, restitution coefficients finite. The periphery takes a Kv that is
  // not > 0 for "not given" and would silently replace it by the mean of the other sides.
  // A case's (RuleSet::Case): Kv and B at least limits::kMinStiffness, C(0) = c0 in [0, 1].
  std::vector<Problem> validate(RuleSet set = RuleSet::Run) const;
};

// Driver inputs, functions of time from the start of the run.
struct Controls {
  TimeTable steer;                           // rad, front road-wheel angle, + = right
  std::array<TimeTable, kWheelCount> brake;  // fraction 0..1 of the available friction

  // Each table valid (TimeTable::validate), at "steer" and "brake.LF" ... "brake.RR"; a case's
  // (RuleSet::Case) brake fractions in [0, 1] (a run clamps them).
  std::vector<Problem> validate(RuleSet set = RuleSet::Run) const;
};

// A change of tire properties during the run (SMAC-87 REREAD). Unset entries keep their value.
struct PropertyChange {
  double time = 0;  // s
  std::array<std::optional<double>, kWheelCount> friction_multiplier{};
  std::array<std::optional<double>, kWheelCount> cornering_stiffness{};  // N/rad
  std::optional<double> rolling_resistance;

  // A finite time >= 0; the values given obey the rules of TireProperties, at "tires.<field>".
  // (That the changes of a vehicle are sorted by time is the vehicle's rule.)
  std::vector<Problem> validate() const;
};

// Steering degree of freedom (SMAC-87 / m-smac cards 25-26, HVOSM-like; design note C2;
// core/extensions.md). While free, the front road-wheel angle delta obeys
//   I_s delta'' = -t_p (F_s,LF + F_s,RF) - friction - stops,
// the front tires' aligning torque (pneumatic trail x side force) steering the wheels toward
// their direction of travel, against a Coulomb friction torque (driver restraint and system
// friction) and the steering stops.
struct SteeringSystem {
  enum class Mode {
    Off,          // the steer table alone (the plain model)
    Free,         // free from t = 0, starting at the steer table's first value
    AfterTable,   // the steer table until its last entry, then free from that angle
    FromContact,  // the steer table until the first contact, then free from the current angle
  };
  Mode mode = Mode::Off;
  // Defaults: the m-smac sample input (design note C2), the trail ours.
  double inertia = 56.5;                // kg m^2 at the road wheels (XIPS 500 lb s^2 in)
  double friction_torque = 113.0;       // N m, Coulomb, at the road wheels (CPSP 1000 lb in)
  double max_angle = 25.0 * kDegToRad;  // rad, the stops (OMGPS)
  double pneumatic_trail = 0.0381;      // m (1.5 in; design note C2: typical 1-2 in)
  bool active() const { return mode != Mode::Off; }

  // When active: inertia > 0, friction_torque >= 0, 0 < max_angle < 90 deg,
  // 0 <= pneumatic_trail < 0.3 m (core/limits.h).
  std::vector<Problem> validate() const;
};

// Dynamic weight transfer from the pitch response to a frontal or rear impact (the seed's
// planned extension; core/extensions.md). The body pitches on its suspension, a damped
// oscillator driven by the pitching moment of the longitudinal collision force (an impulsive
// constraint's impulse included) acting `arm` below the CG: with q = I_pitch * theta,
//   q'' + 2 zeta Omega q' + Omega^2 q = -F_x,collision * arm,
// and the suspension moves dW = (Omega^2 q + 2 zeta Omega q') / wheelbase of load from the rear
// axle to the front (each axle's change shared equally by its two tires; no axle goes below
// zero load). The pitch inertia cancels out. A frontal impact (F_x < 0) loads the front; the
// change outlasts the contact and decays with the suspension's damping after separation.
struct WeightTransfer {
  bool enabled = false;
  double arm = 0.2;            // m, CG height above the collision force's line of action
  double frequency = 1.2;      // Hz, pitch natural frequency of the sprung mass
  double damping_ratio = 0.3;  // of the pitch mode

  // When enabled: |arm| < 3 m (core/limits.h), frequency > 0 and damping_ratio >= 0.
  std::vector<Problem> validate() const;
};

// An articulated vehicle's trailer (SMAC-87 tractor-semitrailer option, EDSMAC4 hitch;
// design note C1; core/extensions.md). The trailer is a second rigid body joined to the
// vehicle at the hitch by an exact point constraint (no spring), with an articulation friction
// moment and stops. Trailer axes: x forward, y right, origin at the trailer CG.
struct Trailer {
  std::string description;
  double mass = 0;         // kg
  double yaw_inertia = 0;  // kg m^2, about the trailer CG
  double length = 0;       // m, front face to rear face
  double width = 0;        // m
  double cg_to_front = 0;  // m, trailer CG to its front face
  double hitch_x = 0;      // m, hitch (king-pin or ball) x in the trailer axes (> 0, ahead of CG)
  double tractor_hitch_x = 0;  // m, the same hitch point x in the vehicle axes (< 0 behind CG)
  double axle_x = 0;           // m, trailer axle x in the trailer axes (< 0, behind the CG)
  double track = 0;            // m
  // Trailer tires LT, RT.
  std::array<std::optional<double>, 2> cornering_stiffness{};  // N/rad; unset: default for load
  std::array<double, 2> friction_multiplier{1.0, 1.0};
  std::array<TimeTable, 2> brake;  // fraction 0..1 of the available friction, LT, RT
  // Articulation (gamma = vehicle heading - trailer heading): a Coulomb friction moment, and
  // stops whose moment rises linearly from 0 at stop_start to stop_moment at stop_end (m-smac
  // cards 22/23: Gam1, Gam2, NF, NS) and keeps rising at the same rate beyond.
  double articulation_friction = 0;      // N m
  double stop_start = 70.0 * kDegToRad;  // rad
  double stop_end = 80.0 * kDegToRad;    // rad
  double stop_moment = 1.0e6;            // N m
  // Flagged (and warned) when exceeded; by default where the stops begin, so that a run whose
  // articulation reaches the stops says so.
  double jackknife_angle = 70.0 * kDegToRad;  // rad
  std::optional<Structure> structure;         // crush properties; none: cannot be struck
  double cg_to_rear() const { return length - cg_to_front; }

  // Mass, yaw inertia, length, width and track > 0 (a case's within their limits,
  // core/limits.h), 0 < cg_to_front < length; the axle behind the CG and under the body,
  // the hitch ahead of it (axle_x < 0 < hitch_x), both finite, and the vehicle's hitch point
  // finite; stops 0 < stop_start < stop_end <= 180 deg, stop_moment > 0, articulation friction
  // >= 0, a finite jackknife angle > 0; the tires as a vehicle's; the brake tables and the
  // structure valid. Paths as the case format's trailer block: "geometry.axle_x",
  // "hitch.trailer_x", "articulation.stops[1]". (That the hitch lies on the vehicle and its load
  // leaves both of the vehicle's axles loaded is the vehicle's rule.)
  std::vector<Problem> validate(RuleSet set = RuleSet::Run) const;
};

struct Vehicle {
  std::string id;
  std::string description;
  // A fixed object (barrier, pole, wall): infinite mass, never moves, no tires. Its outline is
  // the geometry's rectangle; without a structure it is rigid.
  bool fixed = false;
  double mass = 0;         // kg
  double yaw_inertia = 0;  // kg m^2
  Geometry geometry;
  TireProperties tires;
  std::optional<Structure> structure;
  Controls controls;
  std::vector<PropertyChange> changes;  // sorted by time
  SteeringSystem steering;              // off unless the case has a steering block
  WeightTransfer weight_transfer;       // off unless the case asks for it
  std::optional<Trailer> trailer;       // an articulated vehicle

  // The rules of its parts, at their paths ("geometry.wheelbase", "changes[2].time",
  // "trailer.hitch.x"), and its own: mass and yaw inertia > 0 (a case's within their limits,
  // core/limits.h), changes sorted by time (the engine applies them in list order), no trailer
  // behind a fixed object, a hitch whose load leaves both axles loaded (a case's on the vehicle,
  // or at most limits::kMaxHitchBehindRear behind it). A fixed object needs only its outline and
  // structure.
  std::vector<Problem> validate(RuleSet set = RuleSet::Run) const;
};

// A region of the road with its own friction coefficient.
struct FrictionZone {
  enum class Kind { Polygon, HalfPlane };
  std::string name;
  double friction = 0;
  Kind kind = Kind::Polygon;
  std::vector<Vec2> polygon;  // earth X, Y vertices (m), for Kind::Polygon
  Vec2 line_from{0, 0};       // directed line through two points, for Kind::HalfPlane
  Vec2 line_to{0, 0};
  bool right_side = true;  // the zone is the side right (true) or left of the directed line

  // A finite friction >= 0.
  std::vector<Problem> validate() const;
};

struct Surface {
  double friction = 0.75;           // default tire-road friction where no zone applies
  double speed_decrement = 0.0;     // s/m; mu = mu0 * (1 - speed_decrement * tire speed) (m-smac)
  std::vector<FrictionZone> zones;  // first zone containing a tire's contact point wins

  // A finite friction >= 0, a finite speed decrement >= 0 ("friction_decrement" in the case
  // format), every zone valid ("zones[k].friction").
  std::vector<Problem> validate() const;
};

// State of a vehicle at t = 0.
struct StartState {
  double x = 0;         // m
  double y = 0;         // m
  double heading = 0;   // rad, from +X, clockwise seen from above
  double speed = 0;     // m/s, CG speed
  double sideslip = 0;  // rad, from the vehicle x axis to the CG velocity, + to the right
  double yaw_rate = 0;  // rad/s, + clockwise seen from above
  // Articulated vehicles: vehicle heading minus trailer heading, and its rate.
  double articulation = 0;       // rad
  double articulation_rate = 0;  // rad/s

  // Every value finite (the case reader's limits bound them further); a case's speed >= 0 (a
  // fit's speed may range below it).
  std::vector<Problem> validate(RuleSet set = RuleSet::Run) const;
};

// An impulsive constraint between interlocked structures (SMAC-87's generalised SNAG; design
// note B9; core/extensions.md): over a time window, a material point of one vehicle is held to
// the coincident point of another vehicle (or to the point of the road where it was when the
// window opened) by a linear spring-damper, and the relative heading by a torsional one, each
// solved implicitly, equal and opposite on the two bodies, and each limited to a maximum
// impulse after which it releases.
struct ImpulsiveConstraint {
  std::string name;
  int vehicle = 0;                 // index of the first vehicle
  int other = -1;                  // index of the second vehicle, -1: a point fixed in space
  Vec2 point{0, 0};                // m, the material point in the first vehicle's axes
  std::optional<double> start;     // s; unset: at the first contact of the two (or of vehicle)
  double duration = 0;             // s, the window
  double stiffness = 0;            // N/m, resists relative displacement
  double damping = 0;              // N s/m, resists relative velocity
  double max_impulse = 0;          // N s, linear capacity (0: no linear part)
  double angular_stiffness = 0;    // N m/rad
  double angular_damping = 0;      // N m s/rad
  double max_angular_impulse = 0;  // N m s (0: no angular part)

  // A finite duration > 0 and a finite start >= 0 (when given); a linear or an angular part
  // (a capacity > 0), each with a stiffness or a damping > 0; stiffnesses and dampings >= 0,
  // capacities finite (a case's > 0 for a part with a stiffness or a damping). Paths as the case
  // format's: "duration", "linear.stiffness", "angular". (The vehicles it joins are checked by
  // the scenario, which has them.)
  std::vector<Problem> validate(RuleSet set = RuleSet::Run) const;
};
// Numerical settings of a run ("Options" in the model/state/options/report split).
struct SimulationSettings {
  double max_time = 10.0;           // s
  double dt_trajectory = 0.01;      // s, before contact and after the separation window
  double dt_collision = 0.001;      // s, while vehicles are in contact
  double dt_separation = 0.005;     // s, during separation_window after a contact ends
  double separation_window = 0.25;  // s (m-smac DTCOLT window)
  double inter_vehicle_friction = 0.55;
  // Relative sliding speed at which inter-vehicle friction reaches its full value (null band;
  // m-smac ZETAV, recommended 5-20 in/s).
  double inter_vehicle_friction_speed = 0.25;  // m/s
  double vector_spacing = 1.0 * kDegToRad;     // rad, radial vectors of the crushable periphery
  // Rest criterion: a vehicle is at rest once its CG speed is below rest_speed and its yaw
  // rate below rest_yaw_rate (both at the same time).
  double rest_speed = 0.05;                // m/s
  double rest_yaw_rate = 1.0 * kDegToRad;  // rad/s

  // Steps and times finite and > 0; max_time and the steps within the limits of core/limits.h,
  // and not more steps than limits::kMaxSteps; the rest thresholds > 0; separation window and
  // inter-vehicle friction >= 0. Paths as in the case format's simulation block ("dt.collision").
  std::vector<Problem> validate() const;
};

// ---- Evidence (measured at the scene). Every item refers to a vehicle by index. -----------

struct RestEvidence {
  int vehicle = 0;
  bool trailer = false;           // the item is the vehicle's trailer (its CG and heading)
  Vec2 position{0, 0};            // m
  std::optional<double> heading;  // rad, cumulative
  double sigma_position = 0.3;    // m
  double sigma_heading = 5.0 * kDegToRad;

  // Sigmas finite and > 0 ("sigma.position", "sigma.heading"). (That its vehicle exists, moves and
  // has the trailer it names is the evidence's rule.)
  std::vector<Problem> validate(RuleSet set = RuleSet::Run) const;
};

using PositionEvidence = RestEvidence;  // a point the vehicle passed through (heading optional)

struct MarkEvidence {
  int vehicle = 0;
  int wheel = -1;  // wheel index, kTrailerWheelLT/RT for a trailer's wheel, or -1 for the CG
  std::vector<Vec2> points;  // m
  double sigma = 0.2;        // m

  // A sigma finite and > 0.
  std::vector<Problem> validate(RuleSet set = RuleSet::Run) const;
};

// The end of a damaged side at which C1 of a crush profile lies: the vehicle's left or right
// end for a front or rear profile, its rear or front end for a left or right one.
enum class CrushEnd : int { Left = 0, Right = 1, Rear = 2, Front = 3 };
inline constexpr std::array<std::string_view, 4> kCrushEndNames = {"left", "right", "rear",
                                                                   "front"};

// The field convention (NASS, DaCoTA, the RICSAC crush data; the case format): C1 at the
// vehicle's left end of a front or rear profile, at the rear end of a left or right one.
CrushEnd default_c1_end(Side side);
// Whether `end` is an end of `side`: left or right for front and rear, rear or front for sides.
bool is_end_of(Side side, CrushEnd end);

struct CrushEvidence {
  int vehicle = 0;
  Side side = Side::Front;
  double width = 0;                // m, damage width L
  double offset = 0;               // m, D in vehicle axes (see the case format)
  std::vector<double> depths;      // m, C1..Cn at equally spaced stations
  std::optional<CrushEnd> c1_end;  // where C1 lies, as the case states it; unset: the default
  std::optional<double> pdof;      // rad, vehicle axes, 0 = force from straight ahead, + clockwise
  std::vector<Crash3Stiffness> zone_stiffness;  // empty, or depths.size() - 1 entries
  double sigma = 0.05;                          // m

  // Where C1 lies: the case's c1_end, else the field convention for the side.
  CrushEnd c1() const { return c1_end.value_or(default_c1_end(side)); }

  // A width > 0, depths >= 0, zone stiffnesses as a structure's CRASH3 A, B ("stiffness[1].B"),
  // a sigma > 0, all finite; a case's width and depths within the limits of core/limits.h.
  std::vector<Problem> validate(RuleSet set = RuleSet::Run) const;
};

// Position along a damaged side, in vehicle axes from the CG (front and rear: y, + right; left
// and right: x, + forward), of the point `from_c1` (m) from the C1 end along the damage width of
// a profile of width L and offset D. A side's D is measured from the wheelbase midpoint, which
// lies a - wheelbase/2 ahead of the CG (at the CG when the wheelbase is not known).
double crush_position_along(Side side, CrushEnd c1_end, double width, double offset,
                            const Geometry& geometry, double from_c1);
// The same for station i (C1 is station 0) of the profile's equally spaced stations.
double crush_station_along(const CrushEvidence& crush, const Geometry& geometry, std::size_t i);

struct DepartureEvidence {
  int vehicle = 0;
  double direction = 0;            // rad, earth heading of the CG velocity after separation
  std::optional<double> speed;     // m/s
  std::optional<double> yaw_rate;  // rad/s
  double sigma_direction = 5.0 * kDegToRad;
  double sigma_speed = 1.5;  // m/s
  double sigma_yaw_rate = 30.0 * kDegToRad;

  // A speed >= 0 (when given), sigmas > 0, all finite.
  std::vector<Problem> validate(RuleSet set = RuleSet::Run) const;
};

struct ScalarEvidence {  // delta_v, speed
  int vehicle = 0;
  double value = 0;    // m/s
  double sigma = 1.5;  // m/s

  // A value >= 0 and a sigma > 0, both finite.
  std::vector<Problem> validate(RuleSet set = RuleSet::Run) const;
};

// An event data recorder's download (49 CFR Part 563 and its equivalents; cases/case-format.md,
// evidence.edr). Times are the recorder's own, from its time zero; the recorder's time zero lies
// `time_zero_min .. time_zero_max` after the vehicle's first contact (negative: before it) and is
// fitted in that window (fit/fit.md, "EDR evidence").
struct EdrPreCrashSample {
  double time = 0;                    // s, <= 0
  double speed = 0;                   // m/s, indicated (wheel-speed based)
  bool brake = false;                 // service brake on
  std::optional<double> accelerator;  // fraction 0..1 of full pedal
  std::optional<double> steering;     // rad, steering-wheel angle as recorded
};

struct EdrEvidence {
  int vehicle = 0;
  Vec2 module{0, 0};  // m, vehicle axes from the CG (x forward, y right)
  // Cumulative delta-V at the module, vehicle axes, sign as recorded (a frontal crash gives a
  // negative longitudinal delta-V): rows [t (s), dv (m/s)].
  TimeTable longitudinal;
  TimeTable lateral;  // empty when the recorder has no lateral channel
  // Sigma of a delta-V sample on its own: max(fraction * |dv|, floor); the floor is Part 563's
  // resolution of 1 km/h (section 563.8, Table III), the fraction the model's error in the
  // pulse's shape (fit/fit.md). Part 563's +-10 % accuracy is an error of the whole pulse, the
  // fit's recorder gain <vehicle>.edr_scale, not of each sample.
  double delta_v_sigma_fraction = 0.05;
  double delta_v_sigma_floor = 1.0 / 3.6;  // m/s
  std::vector<EdrPreCrashSample> pre_crash;
  // Sigma of each pre-crash speed on its own (its resolution and sampling noise; fit/fit.md):
  // Part 563, Table III, indicated speed resolution 1 km/h.
  double speed_sigma = 1.0 / 3.6;  // m/s
  // Sd of the record's calibration factor, common to all of its speeds (wheel-speed scaling:
  // tyre size, wear and pressure; fit/fit.md), as a fraction; the fit's prior on
  // <vehicle>.edr_speed_scale, never below Part 563's +-1 km/h at the record's highest speed.
  double speed_scale_sd = 0.02;
  double time_zero_min = -0.02;  // s, recorder time zero minus first contact
  double time_zero_max = 0.02;   // s

  // Sigmas > 0 ("sigma.speed", "sigma.speed_scale", "delta_v.sigma.floor"), the delta-V's
  // fraction >= 0, a window min <= max ("time_zero.min"); pre-crash rows ("pre_crash[k][0]",
  // "[1]", "[3]") with times <= 0 that do not decrease, speeds >= 0 and an accelerator a
  // fraction 0 .. 1; all finite. (That one of a moving vehicle, inside its outline, is the
  // evidence's rule.)
  std::vector<Problem> validate(RuleSet set = RuleSet::Run) const;
};

struct Evidence {
  std::vector<RestEvidence> rest;
  std::vector<PositionEvidence> positions;
  std::vector<MarkEvidence> marks;
  std::vector<CrushEvidence> crush;
  std::vector<DepartureEvidence> departure;
  std::vector<ScalarEvidence> delta_v;
  std::vector<ScalarEvidence> speed;
  std::vector<EdrEvidence> edr;  // at most one per vehicle

  // Every item refers to one of `vehicles`; a trailer item or a trailer wheel's mark to a
  // vehicle with a trailer, a mark to a wheel LF .. RT or the CG; at most one EDR item per
  // vehicle, none of a fixed object; each item's own rules, where a case's sigmas are at least
  // limits::kMinSigma (a run's > 0); a case's crush profile fits its vehicle (its width, centre
  // and depths against the damaged side, core/rules_evidence.cpp). Paths as "rest[0].vehicle",
  // "marks[2].wheel", "crush[1].depths[3]".
  std::vector<Problem> validate(const std::vector<Vehicle>& vehicles,
                                RuleSet set = RuleSet::Run) const;
};

struct Scenario {
  std::string name;
  std::string notes;
  Surface surface;
  std::vector<Vehicle> vehicles;
  std::vector<StartState> start;  // one per vehicle, same order
  SimulationSettings simulation;
  std::vector<ImpulsiveConstraint> constraints;
  Evidence evidence;

  // Index of the vehicle with this id, or -1.
  int vehicle_index(std::string_view id) const;

  // Every rule of the model, at the case format's paths: the simulation settings
  // ("simulation.dt.collision"), at most limits::kMaxVehicles vehicles, one start per vehicle,
  // each vehicle ("vehicles[1].geometry.wheelbase"), each constraint and the vehicles it joins
  // ("constraints[0].between": two different vehicles, the first not fixed), the surface and
  // the evidence's references; a case's max_time at least its smallest time step. Empty: the
  // engine can run it (RuleSet::Run), or a case may state it (RuleSet::Case, the case reader's).
  std::vector<Problem> validate(RuleSet set = RuleSet::Run) const;
};

// A start is first contact (cases/case-format.md): no body's centre of gravity inside another
// body's outline at t = 0 (two fixed objects aside; trailers, placed by the engine from the
// hitch, not checked), at "start.<id>" of the body whose centre it is. The rule of `simulate`
// and `fit` (tools/case/case_rules.cpp) and of `crash` (core/crash3_case.cpp).
std::vector<Problem> centres_inside_outlines(const Scenario& scenario);

}  // namespace smacfit
