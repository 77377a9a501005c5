// CRASH3 / EDCRASH-style closed-form reconstruction: crush energy, crush force, impulse centre,
// effective mass and damage delta-V; the linear-momentum solution; the spin-out seed of the
// impact-to-rest analysis; the EDCRASH consistency checks. The stiffness conversions it shares
// with the engine (A, B from a barrier test, energy-equivalent Kv, average crush) are in
// core/stiffness.h.
//
// Sources: design note core/physics-notes.md, section D (D1-D8) and G6, which restates
// the CRASH3 algorithm (McHenry/Calspan) as documented in the EDCRASH calculation-method manual;
// the crush-evidence conventions are those of the case format (cases/case-format.md).
//
// Units: SI throughout (m, kg, s, N, J, rad). Frame: SAE, as in scenario.h: earth X, Y in the
// road plane, headings + clockwise seen from above; vehicle x forward, y to the right; yaw rate
// + clockwise. PDOF is in the CRASH sense: the direction (vehicle axes) the force comes FROM,
// 0 = from straight ahead, + clockwise (+90 deg = from the right).
//
// Everything here is a pure function of its arguments: no I/O, no printing, no exceptions for
// bad input. Problems with the input come back as messages in the result structs, each naming
// the evidence item or vehicle ("evidence.crush[0]: ...").
#pragma once

#include <array>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "core/problem.h"
#include "core/scenario.h"
#include "core/units.h"

namespace smacfit {

// ---- Angles and PDOF --------------------------------------------------------------------

// The angle wrapped to (-pi, pi], rad.
double wrap_angle(double angle);

// PDOF (rad) of a force acting along the inward normal of a side: front 0, right +pi/2,
// rear pi, left -pi/2.
double side_normal_pdof(Side side);

// Unit vector, vehicle axes, of the force acting ON the vehicle for a PDOF: -(cos, sin), because
// the PDOF is the direction the force comes from.
Vec2 force_direction(double pdof);

// Delta-V components in vehicle axes (design note D4): dVx = -dV cos(PDOF), dVy = -dV sin(PDOF).
Vec2 delta_v_components(double delta_v, double pdof);

// PDOF (rad) of a velocity change given in vehicle axes: atan2(-dVy, -dVx) (D7, B10).
double pdof_from_delta_v(const Vec2& delta_v_vehicle);

// ---- Damage analysis of one crush profile (D2, D3, D4) ----------------------------------

// One zone between two adjacent crush stations, linear crush across it.
struct CrushZone {
  double width = 0;        // m, w = L / (n - 1)
  double depth_start = 0;  // m, C_i (station nearer C1)
  double depth_end = 0;    // m, C_(i+1)
  Crash3Stiffness stiffness;
  double G = 0;               // N, A^2 / (2B) of this zone
  double energy = 0;          // J, w [A (Ci+Ci1)/2 + B (Ci^2+Ci Ci1+Ci1^2)/6 + G], no angle factor
  double normal_force = 0;    // N, w (A + B (Ci+Ci1)/2), force normal to the surface
  double force_centroid = 0;  // m, from the C1 end of the profile, of the force per width
  double crushed_area = 0;    // m^2, w (Ci + Ci1)/2
  double depth_moment = 0;    // m^3, integral of C^2/2 across the zone = w (Ci^2+Ci Ci1+Ci1^2)/6
};

// Where the PDOF used for a crush item came from.
enum class PdofSource {
  Given,        // evidence.crush[i].pdof
  FromPartner,  // estimated from the partner's PDOF by Newton's third law (D3)
  SideNormal,   // estimated: normal to the damaged side (alpha = 0)
};
std::string_view pdof_source_name(PdofSource source);

struct DamageAnalysis {
  int evidence_index = -1;  // index in scenario.evidence.crush
  int vehicle = -1;         // vehicle index
  Side side = Side::Front;
  std::vector<CrushZone> zones;  // n - 1 zones, from the C1 end

  double pdof = 0;  // rad, used for this item
  PdofSource pdof_source = PdofSource::Given;
  bool pdof_estimated() const { return pdof_source != PdofSource::Given; }
  double side_normal = 0;    // rad, PDOF of the side's inward normal
  double alpha = 0;          // rad, PDOF - side normal, wrapped to (-pi, pi]
  double energy_factor = 1;  // 1 + tan^2(alpha), capped at 2 (EDCRASH)
  bool energy_factor_capped = false;
  double force_factor = 1;  // 1 / cos(alpha)

  double zone_energy = 0;    // J, sum of the zone energies (no angle factor)
  double crush_energy = 0;   // J, energy_factor * zone_energy
  double normal_force = 0;   // N, sum of the zone normal forces
  double crush_force = 0;    // N, normal_force * force_factor (EDCRASH "peak force")
  double average_crush = 0;  // m
  double crushed_area = 0;   // m^2

  double centre_along_width = 0;  // m, from the C1 end: force-weighted centroid of the zones
  double centre_depth = 0;        // m, behind the undeformed surface: crushed-area centroid depth
  Vec2 impulse_centre{0, 0};      // m, vehicle axes, CG at the origin
  Vec2 force_unit{0, 0};          // force direction on the vehicle, vehicle axes (unit)
  double signed_moment_arm = 0;   // m, (r_c x u_force)_z: + = the force yaws the vehicle clockwise
  double moment_arm = 0;          // m, h = |r_c x u_PDOF|
  double radius_of_gyration_sq = 0;  // m^2, k^2 = Iz / m
  double gamma = 1;                  // k^2 / (k^2 + h^2)
  double effective_mass = 0;         // kg, gamma m

  std::vector<std::string> notes;  // modelling choices taken (estimated PDOF, capped factor...)
  std::vector<Problem> problems;   // Input problems of the item, each at "evidence.crush[i]"
  bool ok() const { return problems.empty(); }
};

struct DamageOptions {
  // PDOF (rad) to use when the evidence gives none, estimated from the partner by Newton's third
  // law; when unset (or incompatible with the damaged side) the side normal is used.
  std::optional<double> pdof_from_partner;
};

// The CRASH3 damage analysis of one crush profile. Stiffness per zone: crush.zone_stiffness
// when given, otherwise the vehicle's structure.crash3 for the damaged side.
DamageAnalysis analyze_damage(const CrushEvidence& crush, const Vehicle& vehicle,
                              int evidence_index, const DamageOptions& options = {});

// ---- Damage delta-V (D4, D5) ------------------------------------------------------------

enum class RestitutionConvention {
  // A, B fitted with E = (1/2) m V^2 (classic CRASH3): E is the energy at maximum engagement and
  // the common-velocity delta-V is the approach phase: dV_total = (1 + e) dV. The default.
  EnergyAtMaximumEngagement,
  // A, B fitted with E = (1/2) m V^2 (1 - e^2) (dissipated energy):
  // dV_total = dV (1 + e) / sqrt(1 - e^2) = dV sqrt((1 + e) / (1 - e)).
  DissipatedEnergy,
};

struct RestitutionOptions {
  double coefficient = 0;  // e, 0 <= e < 1; 0 = classic CRASH3 (common velocity)
  RestitutionConvention convention = RestitutionConvention::EnergyAtMaximumEngagement;
};

// dV_total / dV_common for the chosen convention (D5).
double restitution_factor(const RestitutionOptions& restitution);

// What the delta-V formulas need of one vehicle.
struct CollisionPartner {
  double mass = 0;               // kg
  double yaw_inertia = 0;        // kg m^2 (total, not sprung: D4)
  double crush_energy = 0;       // J
  double gamma = 1;              // mass reduction factor
  double pdof = 0;               // rad
  double signed_moment_arm = 0;  // m, + = clockwise yaw
};
CollisionPartner collision_partner(const DamageAnalysis& damage, const Vehicle& vehicle);

struct PartnerDeltaV {
  double effective_mass = 0;          // kg, gamma m
  double delta_v_common = 0;          // m/s, I_common / m (no restitution)
  double delta_v = 0;                 // m/s, I / m (with restitution)
  Vec2 delta_v_vehicle{0, 0};         // m/s, vehicle axes
  double impulse_centre_delta_v = 0;  // m/s, I / (gamma m): speed change at the impulse centre
  double yaw_rate_change = 0;         // rad/s, I h / Iz, + clockwise
};

struct DamageDeltaV {
  bool barrier = false;
  double total_energy = 0;    // J, E1 + E2 (or E1)
  double reduced_mass = 0;    // kg, M1 M2 / (M1 + M2) (barrier: M1)
  double impulse_common = 0;  // N s, sqrt(2 E M_reduced)
  double restitution_factor = 1;
  double impulse = 0;  // N s, restitution_factor * impulse_common
  std::vector<PartnerDeltaV> vehicles;
};

// Two vehicles: I = sqrt(2 (E1 + E2) M1 M2 / (M1 + M2)), M_i = gamma_i m_i, dV_i = I / m_i.
DamageDeltaV two_vehicle_delta_v(const CollisionPartner& first, const CollisionPartner& second,
                                 const RestitutionOptions& restitution = {});
// One vehicle against a fixed object (m2 -> infinity): dV = sqrt(2 E gamma / m).
DamageDeltaV barrier_delta_v(const CollisionPartner& vehicle,
                             const RestitutionOptions& restitution = {});

// ---- Linear momentum solution (D7) ------------------------------------------------------

struct MomentumVehicle {
  double mass = 0;                 // kg
  double heading = 0;              // rad, at impact (CRASH: separation heading = impact heading)
  double course = 0;               // rad, impact course angle theta = heading + sideslip
  Vec2 separation_velocity{0, 0};  // m/s, earth frame
  // Optional rotational terms of the kinetic-energy balance (0 = translational only).
  double yaw_inertia = 0;          // kg m^2
  double impact_yaw_rate = 0;      // rad/s
  double separation_yaw_rate = 0;  // rad/s
};

struct MomentumVehicleResult {
  double impact_speed = 0;           // m/s, along the course angle (negative = moving backwards)
  Vec2 impact_velocity{0, 0};        // m/s, earth
  Vec2 delta_v_earth{0, 0};          // m/s, separation - impact velocity
  double delta_v = 0;                // m/s
  Vec2 delta_v_vehicle{0, 0};        // m/s, vehicle axes
  double pdof = 0;                   // rad, CRASH sense
  double kinetic_energy_impact = 0;  // J
  double kinetic_energy_separation = 0;  // J
};

struct MomentumSolution {
  bool singular = false;         // courses within the collinear tolerance of parallel/anti-parallel
  double course_difference = 0;  // rad, wrap(theta2 - theta1)
  std::string message;           // why it is singular
  Vec2 total_momentum{0, 0};     // N s, m1 V1s + m2 V2s (earth)
  std::array<MomentumVehicleResult, 2> vehicles{};  // valid only when !singular
  double kinetic_energy_loss = 0;                   // J, valid only when !singular
};

// Impact speeds from the course angles and separation velocities (D7):
// v1 = (PX sin th2 - PY cos th2) / (m1 sin(th2 - th1)), v2 = (PY cos th1 - PX sin th1) /
// (m2 sin(th2 - th1)). Singular (flagged, nothing else computed) when |th2 - th1| is within
// collinear_tolerance of 0 or pi (EDCRASH: 10 deg): the caller falls back to the damage solution.
MomentumSolution momentum_solution(const MomentumVehicle& first, const MomentumVehicle& second,
                                   double collinear_tolerance = 10.0 * kDegToRad);

// ---- Spin-out / rollout seed (D8 step 1) ------------------------------------------------

// Static tire load fractions Fz_i / W from the axle positions (front b/L, rear a/L, halved per
// side), in Wheel order; 0.25 each when the wheelbase is unknown (<= 0).
std::array<double, kWheelCount> static_load_fractions(const Geometry& geometry);

// Drag factor of a straight rollout from wheel lock fractions (D8): f = mu sum (Fz_i / W) lambda_i.
double lock_drag_factor(double friction, const std::array<double, kWheelCount>& load_fraction,
                        const std::array<double, kWheelCount>& lock_fraction);

// Speed (m/s) that a constant drag factor f dissipates over a path S (m): V = sqrt(2 g f S).
double rollout_speed(double drag_factor, double path_length);

struct SpinOutInput {
  Vec2 separation_position{0, 0};  // m, earth, CG at separation
  double separation_heading = 0;   // rad
  Vec2 rest_position{0, 0};        // m, earth, CG at rest
  double rest_heading = 0;         // rad, cumulative (sign of the difference = spin direction)
  double friction = 0.75;          // tire-road mu
  std::array<double, kWheelCount> load_fraction{0.25, 0.25, 0.25, 0.25};  // Fz_i / W
  std::array<double, kWheelCount> lock_fraction{0, 0, 0, 0};  // lambda_i, 0 rolling .. 1 locked
  // Rotation below which the rollout is treated as straight (no yaw rate) [our choice].
  double rotation_threshold = 10.0 * kDegToRad;
  // Upstream rule [our choice]: the path to rest is a circular arc whose course changes by
  // course_fraction * rotation, limited to max_course_change; see estimate_spin_out.
  double course_fraction = 0.5;
  double max_course_change = 90.0 * kDegToRad;
};

struct SpinOutEstimate {
  bool rotating = false;
  double rotation = 0;             // rad, rest heading - separation heading (cumulative)
  double chord_length = 0;         // m, straight distance separation -> rest
  double chord_direction = 0;      // rad, earth direction of the straight line to rest
  double course_change = 0;        // rad, change of the velocity direction along the arc
  double upstream_angle = 0;       // rad, departure direction - chord direction
  double departure_direction = 0;  // rad, earth direction of the separation velocity
  double path_length = 0;          // m, arc length
  double drag_factor = 0;          // f (straight) or mu_eff = mu (rotating)
  double speed = 0;                // m/s, V_sep
  double yaw_rate = 0;             // rad/s, omega_sep
  double time_to_rest = 0;         // s, 2 S / V
  Vec2 velocity{0, 0};             // m/s, earth, speed along the departure direction
};

// Closed-form separation state from the impact-to-rest travel (design note D8 step 1, [I]):
// straight rollout V = sqrt(2 g f S) with the lock-weighted f when |rotation| < threshold;
// otherwise rotating skid V = sqrt(2 mu g S), omega = V rotation / S (decelerations constant and
// ending together). The departure direction is rotated "upstream" of the chord to rest
// (clockwise spin -> to the left). See the .cpp for the arc rule and why.
SpinOutEstimate estimate_spin_out(const SpinOutInput& input);

// ---- Consistency checks (EDCRASH ranges, D3, D7) ----------------------------------------

struct ConsistencyLimits {
  double delta_v_fraction = 0.10;           // damage vs momentum delta-V
  double pdof = 10.0 * kDegToRad;           // damage vs momentum PDOF, rad
  double energy_fraction = 0.50;            // crush energy vs kinetic-energy loss
  double force_fraction = 1.00;             // |F1 - F2| / min(F1, F2)
  double pdof_relation = 10.0 * kDegToRad;  // PDOF1 + psi1 = PDOF2 + psi2 +- 180 deg, rad
};

// A check as data, as core/warning.h keeps the engine's warnings: what was compared, in SI with
// its dimension, and no text. tools/report/warning_text.h writes it in the report's units.
struct ConsistencyCheck {
  std::string name;  // delta_v | pdof | energy | force | pdof_relation
  int vehicle = -1;  // vehicle index, or -1 for a check of the pair
  // Of value and reference: Speed (delta_v), Angle (pdof, pdof_relation), Energy (energy),
  // Force (force).
  Dimension dimension = Dimension::Dimensionless;
  double value = 0;      // the quantity tested (SI: m/s, rad, J, N)
  double reference = 0;  // what it is compared with
  double deviation = 0;  // fraction (delta_v, energy, force) or rad (pdof, pdof_relation)
  double limit = 0;      // same unit as deviation
  bool passed = true;
  bool operator==(const ConsistencyCheck&) const = default;
};

ConsistencyCheck check_delta_v(int vehicle, double damage_delta_v, double momentum_delta_v,
                               double limit_fraction);
ConsistencyCheck check_pdof(int vehicle, double damage_pdof, double momentum_pdof, double limit);
ConsistencyCheck check_energy(double crush_energy, double kinetic_energy_loss,
                              double limit_fraction);
ConsistencyCheck check_forces(double first_force, double second_force, double limit_fraction);
ConsistencyCheck check_pdof_relation(double first_pdof, double first_heading, double second_pdof,
                                     double second_heading, double limit);

// ---- Whole-case CRASH3 analysis ---------------------------------------------------------

enum class Crash3Method { None, Damage, Momentum };
std::string_view crash3_method_name(Crash3Method method);

// Earth-frame CG velocity (and optionally yaw rate) of a vehicle just after separation.
struct SeparationVelocity {
  Vec2 velocity{0, 0};             // m/s
  std::optional<double> yaw_rate;  // rad/s
};

struct Crash3Options {
  RestitutionOptions restitution;
  double collinear_tolerance = 10.0 * kDegToRad;  // D7
  ConsistencyLimits limits;
};

struct Crash3VehicleResult {
  int vehicle = -1;
  std::string id;
  std::vector<int> damage_items;  // indices into Crash3Result::damage for this vehicle
  int principal_damage = -1;      // the item with the largest crush energy, or -1

  double crush_energy = 0;            // J, sum over the vehicle's crush items
  std::optional<double> crush_force;  // N, of the principal item
  double gamma = 1;
  std::optional<PdofSource> pdof_source;  // of the damage PDOF

  std::optional<double> delta_v_damage;          // m/s
  std::optional<double> pdof_damage;             // rad
  std::optional<Vec2> delta_v_damage_vehicle;    // m/s, vehicle axes
  std::optional<double> yaw_rate_change_damage;  // rad/s, + clockwise

  std::optional<double> delta_v_momentum;  // m/s
  std::optional<double> pdof_momentum;     // rad

  // The result of the method used (Crash3Result::method): momentum when it was solved,
  // otherwise damage.
  std::optional<double> delta_v;  // m/s
  std::optional<double> pdof;     // rad
  // Momentum solution, or (damage method, separation known) V_impact = V_sep - dV (earth).
  std::optional<double> impact_speed;   // m/s
  std::optional<Vec2> impact_velocity;  // m/s, earth
};

struct Crash3Result {
  Crash3Method method = Crash3Method::None;
  bool barrier = false;                // one vehicle against a fixed object
  std::vector<DamageAnalysis> damage;  // one per evidence.crush item, same order
  std::optional<DamageDeltaV> damage_delta_v;
  std::optional<MomentumSolution> momentum;
  std::vector<Crash3VehicleResult> vehicles;  // one per scenario vehicle, same order
  double total_crush_energy = 0;              // J
  std::optional<double> kinetic_energy_loss;  // J, when impact and separation are both known
  std::vector<ConsistencyCheck> checks;       // every check that could be made
  std::vector<ConsistencyCheck> warnings;     // the failed ones
  std::vector<std::string> notes;             // modelling choices and fall-backs
  // Input that could not be used: the crush items' problems at "evidence.crush[i]", and the
  // shape of the arguments ("vehicles", "start", "separation").
  std::vector<Problem> problems;
  bool ok() const { return problems.empty(); }
};

// Runs the damage analysis of every evidence.crush item, combines the two vehicles (or a barrier
// for one vehicle), and, when separation states are given (one per vehicle), the momentum
// solution from the start headings and sideslips (impact course angles). Headline delta-V/PDOF
// per vehicle come from momentum when it is solved, from damage otherwise.
Crash3Result analyze_crash3(
    const Scenario& scenario,
    const std::optional<std::vector<SeparationVelocity>>& separation = std::nullopt,
    const Crash3Options& options = {});

// The figures of an estimate beyond the speed limit of a case (quantity_limit(Speed), 150 m/s,
// cases/case-format.md "Limits", the bound of any road vehicle's speed): each vehicle's impact
// speed and delta-V (damage and momentum; the headline is one of them) whose magnitude is past
// it, one text each: "V1: impact speed 7185.95 m/s (16074.5 mph) is beyond 150 m/s, ...". Such
// an estimate is no result: the crush, stiffness or masses it was given are not a vehicle's
// (`smacfit crash` exits 4 on it, and the fit takes no start point from it). Empty: every
// figure is within the limit.
std::vector<std::string> crash3_figures_beyond_limit(const Crash3Result& result);

// Separation states from evidence.departure when it gives direction and speed for every
// vehicle (yaw rate where given); otherwise nullopt.
std::optional<std::vector<SeparationVelocity>> separation_from_departure(const Scenario& scenario);

}  // namespace smacfit
