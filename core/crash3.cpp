// CRASH3 / EDCRASH-style closed-form reconstruction: angles and PDOF, damage delta-V, the
// momentum solution, the spin-out seed, the consistency checks and the whole-case analysis (the
// damage analysis of one crush profile is in crash3_damage.cpp). Section numbers (D1...D8, B6,
// G6) refer to the design note core/physics-notes.md; tags [P] [D] [I] are the note's
// provenance tags.
#include "core/crash3.h"

#include <algorithm>
#include <cmath>
#include <utility>

#include "core/crash3_text.h"
#include "core/limits.h"
#include "core/planar.h"

namespace smacfit {

namespace {

using crash3_text::crush_label;
using crash3_text::degrees;
using crash3_text::fixed;

}  // namespace

// ---- Angles and PDOF --------------------------------------------------------------------

double wrap_angle(double angle) {
  double wrapped = std::remainder(angle, 2.0 * kPi);  // [-pi, pi]
  if (wrapped <= -kPi) wrapped += 2.0 * kPi;
  return wrapped;
}

double side_normal_pdof(Side side) {
  switch (side) {
    case Side::Front:
      return 0.0;
    case Side::Rear:
      return kPi;
    case Side::Left:
      return -0.5 * kPi;
    case Side::Right:
      return 0.5 * kPi;
  }
  return 0.0;
}

Vec2 force_direction(double pdof) { return -Rotation(pdof).forward(); }

Vec2 delta_v_components(double delta_v, double pdof) { return delta_v * force_direction(pdof); }

double pdof_from_delta_v(const Vec2& delta_v_vehicle) {
  return std::atan2(-delta_v_vehicle.y(), -delta_v_vehicle.x());
}

// ---- Damage delta-V ---------------------------------------------------------------------

double restitution_factor(const RestitutionOptions& restitution) {
  const double e = std::clamp(restitution.coefficient, 0.0, 0.999999);
  switch (restitution.convention) {
    case RestitutionConvention::EnergyAtMaximumEngagement:
      return 1.0 + e;  // D5: dV_total = (1 + e) dV_CRASH3
    case RestitutionConvention::DissipatedEnergy:
      return std::sqrt((1.0 + e) / (1.0 - e));  // D5: (1 + e) / sqrt(1 - e^2)
  }
  return 1.0;
}

CollisionPartner collision_partner(const DamageAnalysis& damage, const Vehicle& vehicle) {
  return {vehicle.mass, vehicle.yaw_inertia, damage.crush_energy,
          damage.gamma, damage.pdof,         damage.signed_moment_arm};
}

namespace {

// Per-vehicle delta-V from the impulse (D4): dV = I / m along the force, yaw change I h / Iz.
PartnerDeltaV partner_delta_v(const CollisionPartner& partner, double impulse_common,
                              double impulse) {
  PartnerDeltaV out;
  out.effective_mass = partner.gamma * partner.mass;
  out.delta_v_common = impulse_common / partner.mass;
  out.delta_v = impulse / partner.mass;
  out.delta_v_vehicle = delta_v_components(out.delta_v, partner.pdof);
  out.impulse_centre_delta_v = out.effective_mass > 0 ? impulse / out.effective_mass : 0.0;
  out.yaw_rate_change =
      partner.yaw_inertia > 0 ? impulse * partner.signed_moment_arm / partner.yaw_inertia : 0.0;
  return out;
}

}  // namespace

DamageDeltaV two_vehicle_delta_v(const CollisionPartner& first, const CollisionPartner& second,
                                 const RestitutionOptions& restitution) {
  DamageDeltaV out;
  const double m1 = first.gamma * first.mass;  // kg, effective masses M_i = gamma_i m_i (D4)
  const double m2 = second.gamma * second.mass;
  out.total_energy = first.crush_energy + second.crush_energy;  // J
  out.reduced_mass = m1 * m2 / (m1 + m2);                       // kg
  // Common velocity of the impulse centres at maximum engagement: the relative kinetic energy
  // along the PDOF, I^2 / (2 M_reduced), equals the crush energy (D4 [P]): N s.
  out.impulse_common = std::sqrt(2.0 * out.total_energy * out.reduced_mass);
  out.restitution_factor = restitution_factor(restitution);
  out.impulse = out.restitution_factor * out.impulse_common;
  out.vehicles.push_back(partner_delta_v(first, out.impulse_common, out.impulse));
  out.vehicles.push_back(partner_delta_v(second, out.impulse_common, out.impulse));
  return out;
}

DamageDeltaV barrier_delta_v(const CollisionPartner& vehicle,
                             const RestitutionOptions& restitution) {
  DamageDeltaV out;
  out.barrier = true;
  out.total_energy = vehicle.crush_energy;
  out.reduced_mass = vehicle.gamma * vehicle.mass;  // M2 -> infinity: M1 M2/(M1+M2) -> M1
  // I = sqrt(2 E M1), dV = I / m = sqrt(2 E gamma / m) (D4), N s.
  out.impulse_common = std::sqrt(2.0 * out.total_energy * out.reduced_mass);
  out.restitution_factor = restitution_factor(restitution);
  out.impulse = out.restitution_factor * out.impulse_common;
  out.vehicles.push_back(partner_delta_v(vehicle, out.impulse_common, out.impulse));
  return out;
}

// ---- Linear momentum solution -----------------------------------------------------------

MomentumSolution momentum_solution(const MomentumVehicle& first, const MomentumVehicle& second,
                                   double collinear_tolerance) {
  MomentumSolution out;
  out.course_difference = wrap_angle(second.course - first.course);
  out.total_momentum =
      first.mass * first.separation_velocity + second.mass * second.separation_velocity;
  // EDCRASH uses the damage solution when the courses differ by <= 10 deg or are within 10 deg of
  // anti-parallel (D7 [P]): there sin(theta2 - theta1) -> 0 and the system is ill-conditioned.
  const double from_parallel =
      std::min(std::abs(out.course_difference), kPi - std::abs(out.course_difference));
  // A small slack keeps an exact 10 deg (e.g. RICSAC 3's 10 deg front-to-rear) on the singular
  // side despite rounding of the degree-to-radian conversions.
  if (from_parallel <= collinear_tolerance + 1e-9) {
    out.singular = true;
    out.message = "impact courses differ by " + degrees(out.course_difference) + ", within " +
                  degrees(collinear_tolerance) +
                  " of collinear: the momentum solution is singular; use the damage solution";
    return out;
  }
  // P = m1 v1 (cos th1, sin th1) + m2 v2 (cos th2, sin th2): two equations, two speeds (D7 [D]).
  const double px = out.total_momentum.x();
  const double py = out.total_momentum.y();
  const double sine = std::sin(second.course - first.course);
  const std::array<double, 2> speeds = {
      (px * std::sin(second.course) - py * std::cos(second.course)) / (first.mass * sine),
      (py * std::cos(first.course) - px * std::sin(first.course)) / (second.mass * sine)};
  const std::array<const MomentumVehicle*, 2> inputs = {&first, &second};
  for (std::size_t i = 0; i < 2; ++i) {
    const MomentumVehicle& in = *inputs[i];
    MomentumVehicleResult& v = out.vehicles[i];
    v.impact_speed = speeds[i];
    v.impact_velocity = v.impact_speed * Rotation(in.course).forward();
    v.delta_v_earth = in.separation_velocity - v.impact_velocity;  // dV = V_sep - V_impact
    v.delta_v = v.delta_v_earth.norm();
    v.delta_v_vehicle = Rotation(in.heading).apply_inverse(v.delta_v_earth);
    // The force comes from the direction opposite to dV (CRASH sense, B10).
    v.pdof = pdof_from_delta_v(v.delta_v_vehicle);
    v.kinetic_energy_impact = 0.5 * in.mass * v.impact_velocity.squaredNorm() +
                              0.5 * in.yaw_inertia * in.impact_yaw_rate * in.impact_yaw_rate;
    v.kinetic_energy_separation =
        0.5 * in.mass * in.separation_velocity.squaredNorm() +
        0.5 * in.yaw_inertia * in.separation_yaw_rate * in.separation_yaw_rate;
    out.kinetic_energy_loss += v.kinetic_energy_impact - v.kinetic_energy_separation;
  }
  return out;
}

// ---- Spin-out / rollout seed ------------------------------------------------------------

std::array<double, kWheelCount> static_load_fractions(const Geometry& geometry) {
  if (!(geometry.wheelbase > 0)) return {0.25, 0.25, 0.25, 0.25};
  // Static axle loads: front W b / L, rear W a / L (a = CG to front axle), half per tire.
  const double front = 0.5 * geometry.cg_to_rear_axle() / geometry.wheelbase;
  const double rear = 0.5 * geometry.cg_to_front_axle / geometry.wheelbase;
  return {front, front, rear, rear};
}

double lock_drag_factor(double friction, const std::array<double, kWheelCount>& load_fraction,
                        const std::array<double, kWheelCount>& lock_fraction) {
  // f = mu sum_i (Fz_i / W) lambda_i (D8 [D]): locked wheels slide at mu, rolling ones add none.
  double sum = 0;
  for (int i = 0; i < kWheelCount; ++i) {
    const auto k = static_cast<std::size_t>(i);
    sum += load_fraction[k] * std::clamp(lock_fraction[k], 0.0, 1.0);
  }
  return friction * sum;
}

double rollout_speed(double drag_factor, double path_length) {
  // Work of a constant drag f W over S equals (1/2) m V^2: V = sqrt(2 g f S) (D8 [P]), m/s.
  return std::sqrt(2.0 * kGravity * std::max(drag_factor, 0.0) * std::max(path_length, 0.0));
}

SpinOutEstimate estimate_spin_out(const SpinOutInput& input) {
  SpinOutEstimate out;
  const Vec2 chord = input.rest_position - input.separation_position;
  out.rotation = input.rest_heading - input.separation_heading;  // cumulative, + clockwise
  out.chord_length = chord.norm();
  out.chord_direction = std::atan2(chord.y(), chord.x());
  out.rotating = std::abs(out.rotation) >= input.rotation_threshold;
  if (!out.rotating) {
    // Straight rollout, no rotation: V = sqrt(2 g f S), f from the lock fractions (D8).
    out.drag_factor = lock_drag_factor(input.friction, input.load_fraction, input.lock_fraction);
    out.path_length = out.chord_length;
    out.departure_direction = out.chord_direction;
    out.speed = rollout_speed(out.drag_factor, out.path_length);
  } else {
    // Upstream departure [I] (D8; McHenry: a clockwise spin departs to the left of the line to
    // rest, "just how much is the question"). We model the path as a circular arc: the tire side
    // forces of a yawing car turn its velocity towards its heading, so the path bends the way the
    // car spins; the velocity cannot turn more than the car does, and once the sideslip passes a
    // quarter turn the side forces reverse and stop bending the path further. Hence the course
    // change dchi = course_fraction * rotation (default 1/2) limited to max_course_change
    // (default 90 deg). The chord of an arc lies dchi/2 from its initial tangent, so the
    // departure is the chord direction - dchi/2 (clockwise: to the left, smaller heading), and
    // the arc length is S = chord (dchi/2) / sin(dchi/2). This is only the seed for shooting with
    // the trajectory simulator (D8 step 2).
    out.course_change = std::clamp(input.course_fraction * out.rotation, -input.max_course_change,
                                   input.max_course_change);
    out.upstream_angle = -0.5 * out.course_change;
    out.departure_direction = out.chord_direction + out.upstream_angle;
    const double half_turn = 0.5 * std::abs(out.course_change);
    out.path_length =
        half_turn > 1e-9 ? out.chord_length * half_turn / std::sin(half_turn) : out.chord_length;
    // Sliding and spinning vehicle: mu_eff = mu; linear and angular decelerations constant and
    // ending together, t = 2S/V = 2 rotation/omega: V = sqrt(2 mu g S), omega = V rotation / S
    // (D8 step 1 [I]).
    out.drag_factor = input.friction;
    out.speed = rollout_speed(out.drag_factor, out.path_length);
    out.yaw_rate = out.path_length > 0 ? out.speed * out.rotation / out.path_length : 0.0;
  }
  out.time_to_rest = out.speed > 0 ? 2.0 * out.path_length / out.speed : 0.0;
  out.velocity = out.speed * Rotation(out.departure_direction).forward();
  return out;
}

// ---- Consistency checks -----------------------------------------------------------------

ConsistencyCheck check_delta_v(int vehicle, double damage_delta_v, double momentum_delta_v,
                               double limit_fraction) {
  ConsistencyCheck check;
  check.name = "delta_v";
  check.vehicle = vehicle;
  check.dimension = Dimension::Speed;
  check.value = damage_delta_v;
  check.reference = momentum_delta_v;
  check.deviation =
      momentum_delta_v > 0 ? (damage_delta_v - momentum_delta_v) / momentum_delta_v : 0.0;
  check.limit = limit_fraction;
  check.passed = std::abs(check.deviation) <= limit_fraction;
  return check;
}

ConsistencyCheck check_pdof(int vehicle, double damage_pdof, double momentum_pdof, double limit) {
  ConsistencyCheck check;
  check.name = "pdof";
  check.vehicle = vehicle;
  check.dimension = Dimension::Angle;
  check.value = damage_pdof;
  check.reference = momentum_pdof;
  check.deviation = wrap_angle(damage_pdof - momentum_pdof);
  check.limit = limit;
  check.passed = std::abs(check.deviation) <= limit;
  return check;
}

ConsistencyCheck check_energy(double crush_energy, double kinetic_energy_loss,
                              double limit_fraction) {
  ConsistencyCheck check;
  check.name = "energy";
  check.dimension = Dimension::Energy;
  check.value = crush_energy;
  check.reference = kinetic_energy_loss;
  check.limit = limit_fraction;
  if (kinetic_energy_loss > 0) {
    check.deviation = (crush_energy - kinetic_energy_loss) / kinetic_energy_loss;
    check.passed = std::abs(check.deviation) <= limit_fraction;
  } else {
    check.deviation = 0;
    check.passed = false;  // the kinematics show no energy loss at all: not physical
  }
  return check;
}

ConsistencyCheck check_forces(double first_force, double second_force, double limit_fraction) {
  // Newton's third law: the two crush forces should match; EDCRASH warns beyond +-100 % (D3).
  // Deviation relative to the smaller force, so 100 % means one force is twice the other.
  ConsistencyCheck check;
  check.name = "force";
  check.dimension = Dimension::Force;
  check.value = first_force;
  check.reference = second_force;
  const double smaller = std::min(first_force, second_force);
  check.deviation = smaller > 0 ? std::abs(first_force - second_force) / smaller : 0.0;
  check.limit = limit_fraction;
  check.passed = std::abs(check.deviation) <= limit_fraction;
  return check;
}

ConsistencyCheck check_pdof_relation(double first_pdof, double first_heading, double second_pdof,
                                     double second_heading, double limit) {
  // Equal and opposite forces in the earth frame: PDOF1 + psi1 = PDOF2 + psi2 +- 180 deg (D3 [P]).
  ConsistencyCheck check;
  check.name = "pdof_relation";
  check.dimension = Dimension::Angle;
  check.value = wrap_angle(first_pdof + first_heading);
  check.reference = wrap_angle(second_pdof + second_heading + kPi);
  check.deviation = wrap_angle(check.value - check.reference);
  check.limit = limit;
  check.passed = std::abs(check.deviation) <= limit;
  return check;
}

// ---- Whole-case analysis ----------------------------------------------------------------

std::string_view crash3_method_name(Crash3Method method) {
  switch (method) {
    case Crash3Method::None:
      return "none";
    case Crash3Method::Damage:
      return "damage";
    case Crash3Method::Momentum:
      return "momentum";
  }
  return "";
}

std::optional<std::vector<SeparationVelocity>> separation_from_departure(const Scenario& scenario) {
  std::vector<std::optional<SeparationVelocity>> found(scenario.vehicles.size());
  for (const DepartureEvidence& departure : scenario.evidence.departure) {
    if (departure.vehicle < 0 || departure.vehicle >= static_cast<int>(found.size())) continue;
    if (!departure.speed) continue;
    SeparationVelocity state;
    state.velocity = *departure.speed * Rotation(departure.direction).forward();
    state.yaw_rate = departure.yaw_rate;
    found[static_cast<std::size_t>(departure.vehicle)] = state;
  }
  std::vector<SeparationVelocity> states;
  for (const auto& state : found) {
    if (!state) return std::nullopt;
    states.push_back(*state);
  }
  if (states.empty()) return std::nullopt;
  return states;
}

namespace {

// Index (into `damage`) of the item with the largest crush energy among `items`, or -1.
int principal_item(const std::vector<DamageAnalysis>& damage, const std::vector<int>& items) {
  int best = -1;
  for (int item : items) {
    const DamageAnalysis& analysis = damage[static_cast<std::size_t>(item)];
    if (!analysis.ok()) continue;
    if (best < 0 || analysis.crush_energy > damage[static_cast<std::size_t>(best)].crush_energy) {
      best = item;
    }
  }
  return best;
}

// Heading (rad) of a vehicle at impact: CRASH3 takes the separation heading equal to it.
double impact_heading(const Scenario& scenario, int vehicle) {
  return scenario.start[static_cast<std::size_t>(vehicle)].heading;
}

// Newton's third law in the earth frame maps a PDOF of vehicle `from` to vehicle `to`:
// PDOF_to = PDOF_from + psi_from - psi_to + 180 deg (D3).
double pdof_mapped_to_partner(const Scenario& scenario, int from, int to, double pdof) {
  return wrap_angle(pdof + impact_heading(scenario, from) - impact_heading(scenario, to) + kPi);
}

// What the whole-case analysis cannot do without: one or two vehicles, a start state per
// vehicle and, when separation states are given, one per vehicle. False (reported) otherwise.
bool check_case_shape(const Scenario& scenario,
                      const std::optional<std::vector<SeparationVelocity>>& separation,
                      Crash3Result& result) {
  const int vehicle_count = static_cast<int>(scenario.vehicles.size());
  if (vehicle_count < 1 || vehicle_count > 2) {
    result.problems.push_back(
        {"vehicles", "CRASH3 analyses one or two vehicles, got " + std::to_string(vehicle_count)});
    return false;
  }
  if (scenario.start.size() != scenario.vehicles.size()) {
    result.problems.push_back({"start", "need one start state per vehicle"});
    return false;
  }
  if (separation && separation->size() != scenario.vehicles.size()) {
    result.problems.push_back({"separation", "need one separation state per vehicle, got " +
                                                 std::to_string(separation->size())});
    return false;
  }
  return true;
}

// The vehicle of each crush item; -1 (reported) for an index that names no vehicle.
std::vector<int> crush_item_vehicles(const Scenario& scenario, Crash3Result& result) {
  const int vehicle_count = static_cast<int>(scenario.vehicles.size());
  const auto& crush_items = scenario.evidence.crush;
  std::vector<int> item_vehicle(crush_items.size(), -1);
  for (std::size_t i = 0; i < crush_items.size(); ++i) {
    const int v = crush_items[i].vehicle;
    if (v < 0 || v >= vehicle_count) {
      result.problems.push_back({crush_label(static_cast<int>(i)),
                                 "vehicle index " + std::to_string(v) + " is not defined"});
      continue;
    }
    item_vehicle[i] = v;
  }
  return item_vehicle;
}

// The damage analysis of every crush item (D2-D4), in the evidence's order. An item without a
// PDOF takes the partner's principal given PDOF (its first item with one), mapped through
// Newton's third law (D3), when that PDOF can crush the item's side.
void analyze_every_crush_item(const Scenario& scenario, Crash3Result& result) {
  const int vehicle_count = static_cast<int>(scenario.vehicles.size());
  const auto& crush_items = scenario.evidence.crush;
  const std::vector<int> item_vehicle = crush_item_vehicles(scenario, result);
  std::vector<std::optional<double>> given_pdof(static_cast<std::size_t>(vehicle_count));
  for (std::size_t i = 0; i < crush_items.size(); ++i) {
    const int v = item_vehicle[i];
    if (v >= 0 && crush_items[i].pdof && !given_pdof[static_cast<std::size_t>(v)]) {
      given_pdof[static_cast<std::size_t>(v)] = *crush_items[i].pdof;
    }
  }
  const auto partner_estimate = [&](int v) -> std::optional<double> {
    if (vehicle_count != 2) return std::nullopt;
    const int other = 1 - v;
    const auto& other_pdof = given_pdof[static_cast<std::size_t>(other)];
    if (!other_pdof) return std::nullopt;
    return pdof_mapped_to_partner(scenario, other, v, *other_pdof);
  };

  for (std::size_t i = 0; i < crush_items.size(); ++i) {
    const int v = item_vehicle[i];
    DamageAnalysis analysis;
    if (v < 0) {
      analysis.evidence_index = static_cast<int>(i);
      analysis.problems.push_back({crush_label(static_cast<int>(i)), "unknown vehicle"});
    } else {
      DamageOptions damage_options;
      damage_options.pdof_from_partner = partner_estimate(v);
      analysis = analyze_damage(crush_items[i], scenario.vehicles[static_cast<std::size_t>(v)],
                                static_cast<int>(i), damage_options);
      result.vehicles[static_cast<std::size_t>(v)].damage_items.push_back(static_cast<int>(i));
      if (!crush_items[i].pdof && damage_options.pdof_from_partner &&
          analysis.pdof_source == PdofSource::SideNormal) {
        analysis.notes.push_back(crush_label(static_cast<int>(i)) +
                                 ": the partner's PDOF maps to " +
                                 degrees(*damage_options.pdof_from_partner) +
                                 ", which cannot crush this side; side normal used instead");
      }
    }
    for (const auto& note : analysis.notes) result.notes.push_back(note);
    for (const Problem& problem : analysis.problems) {
      if (v >= 0) result.problems.push_back(problem);
    }
    result.damage.push_back(analysis);
  }
}

// One vehicle's damage summary: energies summed over its items (all absorbed in the one event
// CRASH3 models); PDOF, gamma, moment arm and force from the principal item (largest energy)
// [I]. Fills `partner` for the delta-V; false when the vehicle's damage gives no solution.
bool summarise_vehicle_damage(const Scenario& scenario, int v, Crash3Result& result,
                              CollisionPartner& partner) {
  const int vehicle_count = static_cast<int>(scenario.vehicles.size());
  Crash3VehicleResult& vr = result.vehicles[static_cast<std::size_t>(v)];
  const Vehicle& vehicle = scenario.vehicles[static_cast<std::size_t>(v)];
  bool vehicle_ok = true;
  for (int item : vr.damage_items) {
    const DamageAnalysis& analysis = result.damage[static_cast<std::size_t>(item)];
    if (!analysis.ok()) vehicle_ok = false;
    vr.crush_energy += analysis.crush_energy;
  }
  vr.principal_damage = principal_item(result.damage, vr.damage_items);
  partner.mass = vehicle.mass;
  partner.yaw_inertia = vehicle.yaw_inertia;
  partner.crush_energy = vr.crush_energy;
  if (vr.principal_damage >= 0) {
    const DamageAnalysis& principal = result.damage[static_cast<std::size_t>(vr.principal_damage)];
    partner.gamma = principal.gamma;
    partner.pdof = principal.pdof;
    partner.signed_moment_arm = principal.signed_moment_arm;
    vr.crush_force = principal.crush_force;
    vr.gamma = principal.gamma;
    vr.pdof_source = principal.pdof_source;
    if (vr.damage_items.size() > 1) {
      result.notes.push_back(vr.id + ": " + std::to_string(vr.damage_items.size()) +
                             " crush items: energies summed; PDOF and gamma of " +
                             crush_label(vr.principal_damage) + " (largest energy)");
    }
  } else if (vr.damage_items.empty()) {
    if (vehicle_count == 1) {
      vehicle_ok = false;
      result.notes.push_back(vr.id + ": no crush evidence; no damage solution");
    } else {
      // [I] An undamaged partner (or one without measured crush) absorbs no energy; it is
      // taken as a central impact (gamma = 1) with the PDOF mapped from the other vehicle.
      const int other = 1 - v;
      const int other_item = principal_item(
          result.damage, result.vehicles[static_cast<std::size_t>(other)].damage_items);
      if (other_item >= 0) {
        const double other_pdof = result.damage[static_cast<std::size_t>(other_item)].pdof;
        partner.pdof = pdof_mapped_to_partner(scenario, other, v, other_pdof);
        vr.pdof_source = PdofSource::FromPartner;
        result.notes.push_back(vr.id + ": no crush evidence: crush energy 0, gamma 1, PDOF " +
                               degrees(partner.pdof) + " from the partner");
      } else {
        vehicle_ok = false;
      }
    }
  } else {
    vehicle_ok = false;
  }
  return vehicle_ok;
}

// The collision partners of the damage delta-V, one per vehicle, and the total crush energy;
// nullopt when some vehicle's damage gives no solution or no energy was absorbed at all.
std::optional<std::vector<CollisionPartner>> damage_partners(const Scenario& scenario,
                                                             Crash3Result& result) {
  const int vehicle_count = static_cast<int>(scenario.vehicles.size());
  bool damage_usable = true;
  std::vector<CollisionPartner> partners;
  for (int v = 0; v < vehicle_count; ++v) {
    CollisionPartner partner;
    if (!summarise_vehicle_damage(scenario, v, result, partner)) damage_usable = false;
    partners.push_back(partner);
  }
  for (const auto& vr : result.vehicles) result.total_crush_energy += vr.crush_energy;
  if (damage_usable && result.total_crush_energy <= 0) {
    damage_usable = false;
    result.notes.push_back("no crush energy: no damage solution");
  }
  if (!damage_usable) return std::nullopt;
  return partners;
}

// The damage solution (D4, D5): two vehicles, or one against a barrier; it is the headline
// delta-V and PDOF until a momentum solution replaces it.
void apply_damage_solution(const std::vector<CollisionPartner>& partners,
                           const RestitutionOptions& restitution, Crash3Result& result) {
  result.damage_delta_v = result.barrier
                              ? barrier_delta_v(partners[0], restitution)
                              : two_vehicle_delta_v(partners[0], partners[1], restitution);
  for (std::size_t v = 0; v < result.vehicles.size(); ++v) {
    Crash3VehicleResult& vr = result.vehicles[v];
    const PartnerDeltaV& dv = result.damage_delta_v->vehicles[v];
    vr.delta_v_damage = dv.delta_v;
    vr.pdof_damage = partners[v].pdof;
    vr.delta_v_damage_vehicle = dv.delta_v_vehicle;
    vr.yaw_rate_change_damage = dv.yaw_rate_change;
    vr.delta_v = vr.delta_v_damage;
    vr.pdof = vr.pdof_damage;
  }
  result.method = Crash3Method::Damage;
}

// The linear-momentum solution of two vehicles from their impact course angles (start heading
// + sideslip) and separation velocities (D7); the headline result unless it is singular.
void apply_momentum_solution(const Scenario& scenario,
                             const std::vector<SeparationVelocity>& separation,
                             double collinear_tolerance, Crash3Result& result) {
  std::array<MomentumVehicle, 2> inputs{};
  for (std::size_t k = 0; k < 2; ++k) {
    MomentumVehicle& input = inputs[k];
    const StartState& start = scenario.start[k];
    input.mass = scenario.vehicles[k].mass;
    input.yaw_inertia = scenario.vehicles[k].yaw_inertia;
    input.heading = start.heading;
    input.course = start.heading + start.sideslip;  // impact course angle theta
    input.separation_velocity = separation[k].velocity;
    input.impact_yaw_rate = start.yaw_rate;
    input.separation_yaw_rate = separation[k].yaw_rate.value_or(0.0);
  }
  result.momentum = momentum_solution(inputs[0], inputs[1], collinear_tolerance);
  if (result.momentum->singular) {
    result.notes.push_back("momentum: " + result.momentum->message);
    return;
  }
  for (std::size_t v = 0; v < 2; ++v) {
    Crash3VehicleResult& vr = result.vehicles[v];
    const MomentumVehicleResult& mv = result.momentum->vehicles[v];
    vr.delta_v_momentum = mv.delta_v;
    vr.pdof_momentum = mv.pdof;
    vr.delta_v = mv.delta_v;
    vr.pdof = mv.pdof;
    vr.impact_speed = mv.impact_speed;
    vr.impact_velocity = mv.impact_velocity;
    if (mv.impact_speed < 0) {
      // The speed itself is the result's impact_speed, written by each report in its units.
      result.notes.push_back(vr.id +
                             ": momentum gives a negative impact speed: check the course "
                             "angles and separation velocities");
    }
  }
  result.kinetic_energy_loss = result.momentum->kinetic_energy_loss;
  result.method = Crash3Method::Momentum;
}

// Damage + trajectory: where momentum is unavailable (barrier, collinear), the impact velocity
// is the separation velocity minus the damage delta-V (earth): V_i = V_s - dV; the kinetic-energy
// loss follows, translational plus rotational.
void impact_from_separation_and_damage(const Scenario& scenario,
                                       const std::vector<SeparationVelocity>& separation,
                                       Crash3Result& result) {
  double loss = 0;
  for (std::size_t k = 0; k < result.vehicles.size(); ++k) {
    Crash3VehicleResult& vr = result.vehicles[k];
    const Vec2 delta_v_earth =
        Rotation(impact_heading(scenario, static_cast<int>(k))).apply(*vr.delta_v_damage_vehicle);
    vr.impact_velocity = separation[k].velocity - delta_v_earth;
    vr.impact_speed = vr.impact_velocity->norm();
    const double mass = scenario.vehicles[k].mass;
    const double inertia = scenario.vehicles[k].yaw_inertia;
    const double yaw_before = scenario.start[k].yaw_rate;
    const double yaw_after = separation[k].yaw_rate.value_or(0.0);
    loss +=
        0.5 * mass * (vr.impact_velocity->squaredNorm() - separation[k].velocity.squaredNorm()) +
        0.5 * inertia * (yaw_before * yaw_before - yaw_after * yaw_after);
  }
  result.kinetic_energy_loss = loss;
  result.notes.push_back(
      "impact speeds from the separation velocities minus the damage delta-V (earth frame)");
}

// The EDCRASH consistency checks that the results allow (D3, D7): damage against momentum
// delta-V and PDOF, crush energy against kinetic-energy loss, the two crush forces, and the
// earth-frame PDOF relation of two independently known PDOFs. The failed ones are the warnings.
void run_consistency_checks(const Scenario& scenario, const ConsistencyLimits& limits,
                            Crash3Result& result) {
  const int vehicle_count = static_cast<int>(scenario.vehicles.size());
  if (result.damage_delta_v && result.momentum && !result.momentum->singular) {
    for (int v = 0; v < vehicle_count; ++v) {
      const Crash3VehicleResult& vr = result.vehicles[static_cast<std::size_t>(v)];
      result.checks.push_back(
          check_delta_v(v, *vr.delta_v_damage, *vr.delta_v_momentum, limits.delta_v_fraction));
      result.checks.push_back(check_pdof(v, *vr.pdof_damage, *vr.pdof_momentum, limits.pdof));
    }
  }
  const bool every_vehicle_damaged =
      std::all_of(result.vehicles.begin(), result.vehicles.end(),
                  [](const Crash3VehicleResult& vr) { return vr.principal_damage >= 0; });
  if (result.kinetic_energy_loss && every_vehicle_damaged) {
    result.checks.push_back(check_energy(result.total_crush_energy, *result.kinetic_energy_loss,
                                         limits.energy_fraction));
  }
  if (vehicle_count == 2 && every_vehicle_damaged) {
    const Crash3VehicleResult& first = result.vehicles[0];
    const Crash3VehicleResult& second = result.vehicles[1];
    result.checks.push_back(
        check_forces(*first.crush_force, *second.crush_force, limits.force_fraction));
    const bool independent_pdofs = first.pdof_source != PdofSource::FromPartner &&
                                   second.pdof_source != PdofSource::FromPartner;
    if (independent_pdofs) {
      result.checks.push_back(
          check_pdof_relation(result.damage[static_cast<std::size_t>(first.principal_damage)].pdof,
                              impact_heading(scenario, 0),
                              result.damage[static_cast<std::size_t>(second.principal_damage)].pdof,
                              impact_heading(scenario, 1), limits.pdof_relation));
    }
  }
  for (const auto& check : result.checks) {
    if (!check.passed) result.warnings.push_back(check);
  }
}

}  // namespace

Crash3Result analyze_crash3(const Scenario& scenario,
                            const std::optional<std::vector<SeparationVelocity>>& separation,
                            const Crash3Options& options) {
  Crash3Result result;
  if (!check_case_shape(scenario, separation, result)) return result;
  const int vehicle_count = static_cast<int>(scenario.vehicles.size());
  result.barrier = vehicle_count == 1;
  for (int v = 0; v < vehicle_count; ++v) {
    Crash3VehicleResult vehicle_result;
    vehicle_result.vehicle = v;
    vehicle_result.id = scenario.vehicles[static_cast<std::size_t>(v)].id;
    result.vehicles.push_back(vehicle_result);
  }
  analyze_every_crush_item(scenario, result);
  if (const auto partners = damage_partners(scenario, result)) {
    apply_damage_solution(*partners, options.restitution, result);
  }
  if (separation && vehicle_count == 2) {
    apply_momentum_solution(scenario, *separation, options.collinear_tolerance, result);
  }
  if (separation && result.method == Crash3Method::Damage) {
    impact_from_separation_and_damage(scenario, *separation, result);
  }
  run_consistency_checks(scenario, options.limits, result);
  return result;
}

std::vector<std::string> crash3_figures_beyond_limit(const Crash3Result& result) {
  const double limit = quantity_limit(Dimension::Speed);
  const double mph = unit_factor(Dimension::Speed, "mph").value_or(1.0);
  std::vector<std::string> beyond;
  for (const Crash3VehicleResult& v : result.vehicles) {
    // The headline delta-V is the damage or the momentum one.
    const std::pair<const char*, const std::optional<double>*> figures[] = {
        {"impact speed", &v.impact_speed},
        {"damage delta-V", &v.delta_v_damage},
        {"momentum delta-V", &v.delta_v_momentum}};
    for (const auto& [name, value] : figures) {
      if (!*value || std::abs(**value) <= limit) continue;
      beyond.push_back(v.id + ": " + name + " " + fixed(**value, 2) + " m/s (" +
                       fixed(**value / mph, 1) + " mph) is beyond " + number_text(limit) +
                       " m/s, the case format's limit for any road vehicle: the crush, stiffness "
                       "or masses given are not a vehicle's");
    }
  }
  return beyond;
}

}  // namespace smacfit
