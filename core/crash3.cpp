// CRASH3 / EDCRASH-style closed-form reconstruction. Section numbers (D1...D8, B6, G6) refer to
// the design note core/physics-notes.md; tags [P] [D] [I] are the note's provenance tags.
#include "core/crash3.h"

#include <algorithm>
#include <cmath>
#include <iomanip>
#include <sstream>

#include "core/planar.h"
#include "core/stiffness.h"

namespace smacfit {

namespace {

// EDCRASH caps the energy magnification factor 1 + tan^2(alpha) at 2.0 (D2, [P]).
constexpr double kMaxEnergyFactor = 2.0;

// Formats a number with a fixed count of decimals, for messages.
std::string fixed(double value, int decimals) {
  std::ostringstream out;
  out << std::fixed << std::setprecision(decimals) << value;
  return out.str();
}

std::string degrees(double radians, int decimals = 1) {
  return fixed(radians * kRadToDeg, decimals) + " deg";
}

std::string signed_percent(double fraction) {
  return (fraction >= 0 ? "+" : "") + fixed(100.0 * fraction, 1) + " %";
}

std::string crush_label(int evidence_index) {
  return "evidence.crush[" + std::to_string(evidence_index) + "]";
}

std::string vehicle_name(const Scenario& scenario, int vehicle) {
  const auto& id = scenario.vehicles[static_cast<std::size_t>(vehicle)].id;
  return id.empty() ? "vehicle " + std::to_string(vehicle) : id;
}

// (a x b)_z in the SAE frame (z down): positive for a clockwise yaw moment seen from above.
double cross_z(const Vec2& a, const Vec2& b) { return a.x() * b.y() - a.y() * b.x(); }

// A point of the damaged surface in vehicle axes (case format, "crush"): `along` is the distance
// from the C1 end of the profile along the damage width, `depth` the distance behind the
// undeformed surface. C1 lies where the item's c1_end says, by default at the vehicle's left end
// of a front or rear profile and the rear end of a side profile; a side offset D is measured
// from the wheelbase midpoint.
Vec2 surface_point(const CrushEvidence& crush, const Geometry& geometry, double along,
                   double depth) {
  const double position =
      crush_position_along(crush.side, crush.c1(), crush.width, crush.offset, geometry, along);
  switch (crush.side) {
    case Side::Front:
      return {geometry.cg_to_front - depth, position};
    case Side::Rear:
      return {-geometry.cg_to_rear() + depth, position};
    case Side::Left:
      return {position, -0.5 * geometry.width + depth};
    case Side::Right:
      return {position, 0.5 * geometry.width - depth};
  }
  return {0, 0};
}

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

// ---- Damage analysis --------------------------------------------------------------------

std::string_view pdof_source_name(PdofSource source) {
  switch (source) {
    case PdofSource::Given:
      return "given";
    case PdofSource::FromPartner:
      return "estimated from the partner (Newton's third law)";
    case PdofSource::SideNormal:
      return "estimated normal to the damaged side";
  }
  return "";
}

DamageAnalysis analyze_damage(const CrushEvidence& crush, const Vehicle& vehicle,
                              int evidence_index, const DamageOptions& options) {
  DamageAnalysis result;
  result.evidence_index = evidence_index;
  result.vehicle = crush.vehicle;
  result.side = crush.side;
  const std::string label = crush_label(evidence_index);
  const std::string side_name{kSideNames[static_cast<std::size_t>(crush.side)]};
  auto fail = [&result, &label](const std::string& message) {
    result.errors.push_back(label + ": " + message);
  };

  // ---- Input checks.
  const std::size_t station_count = crush.depths.size();
  if (station_count < 2) fail("need at least 2 crush depths, got " + std::to_string(station_count));
  if (!(crush.width > 0)) fail("damage width must be > 0 m, got " + fixed(crush.width, 3));
  for (std::size_t i = 0; i < station_count; ++i) {
    if (!(crush.depths[i] >= 0)) {
      fail("depth C" + std::to_string(i + 1) + " must be >= 0 m, got " + fixed(crush.depths[i], 3));
    }
  }
  if (!(vehicle.mass > 0)) fail("vehicle " + vehicle.id + " mass must be > 0 kg");
  if (!(vehicle.yaw_inertia > 0)) fail("vehicle " + vehicle.id + " yaw inertia must be > 0 kg m^2");

  // Stiffness per zone: evidence.crush[i].stiffness overrides the vehicle's side values.
  const std::size_t zone_count = station_count >= 2 ? station_count - 1 : 0;
  std::vector<Crash3Stiffness> zone_stiffness;
  if (!crush.zone_stiffness.empty()) {
    if (crush.zone_stiffness.size() != zone_count) {
      fail("stiffness needs " + std::to_string(zone_count) + " zones (one per pair of stations), " +
           "got " + std::to_string(crush.zone_stiffness.size()));
    } else {
      zone_stiffness = crush.zone_stiffness;
    }
  } else {
    const std::optional<Crash3Stiffness> side_stiffness =
        vehicle.structure ? vehicle.structure->crash3[static_cast<std::size_t>(crush.side)]
                          : std::nullopt;
    if (!side_stiffness) {
      fail("vehicle " + vehicle.id + " has no CRASH3 stiffness (A, B) for the " + side_name +
           " and the crush item gives none");
    } else {
      zone_stiffness.assign(zone_count, *side_stiffness);
    }
  }
  for (std::size_t j = 0; j < zone_stiffness.size(); ++j) {
    if (!(zone_stiffness[j].A >= 0) || !(zone_stiffness[j].B > 0)) {
      fail("zone " + std::to_string(j + 1) + " needs A >= 0 N/m and B > 0 N/m^2, got A = " +
           fixed(zone_stiffness[j].A, 1) + ", B = " + fixed(zone_stiffness[j].B, 1));
    }
  }

  // ---- PDOF and its angle to the side's inward normal (D2).
  result.side_normal = side_normal_pdof(crush.side);
  if (crush.pdof) {
    result.pdof = *crush.pdof;
    result.pdof_source = PdofSource::Given;
  } else if (options.pdof_from_partner &&
             std::abs(wrap_angle(*options.pdof_from_partner - result.side_normal)) < 0.5 * kPi) {
    result.pdof = wrap_angle(*options.pdof_from_partner);
    result.pdof_source = PdofSource::FromPartner;
    result.notes.push_back(label + ": no PDOF given; estimated " + degrees(result.pdof) +
                           " from the partner's PDOF and the headings (Newton's third law)");
  } else {
    // [I] Without a PDOF (and no usable partner estimate) the force is taken normal to the
    // damaged side: alpha = 0, the minimal assumption (no energy magnification).
    result.pdof = result.side_normal;
    result.pdof_source = PdofSource::SideNormal;
    result.notes.push_back(label + ": no PDOF given; estimated normal to the " + side_name + " (" +
                           degrees(result.pdof, 0) + ")");
  }
  result.alpha = wrap_angle(result.pdof - result.side_normal);
  if (std::abs(result.alpha) >= 0.5 * kPi) {
    fail("PDOF " + degrees(result.pdof) + " is " + degrees(std::abs(result.alpha)) +
         " from the inward normal of the " + side_name + " (" + degrees(result.side_normal, 0) +
         "); a force can crush this side only within 90 deg of it");
  }
  if (!result.ok()) return result;

  // Energy magnification 1 + tan^2(alpha), capped at 2.0 (D2 [P] EDCRASH): the oblique force
  // travels a longer path than the normal crush. Force factor 1/cos(alpha) (D3, EDCRASH "peak
  // force"), not capped (the note's formula).
  const double tan_alpha = std::tan(result.alpha);
  result.energy_factor = 1.0 + tan_alpha * tan_alpha;
  if (result.energy_factor > kMaxEnergyFactor) {
    result.energy_factor = kMaxEnergyFactor;
    result.energy_factor_capped = true;
    result.notes.push_back(label + ": PDOF is " + degrees(std::abs(result.alpha)) +
                           " from the side normal; energy factor 1 + tan^2 capped at 2");
  }
  result.force_factor = 1.0 / std::cos(result.alpha);

  // ---- Zones: linear crush between equally spaced stations (D2).
  const double zone_width = crush.width / static_cast<double>(zone_count);  // m, w = L/(n-1)
  double force_moment = 0;  // N m, sum of zone force * centroid position along the width
  double depth_moment = 0;  // m^3
  for (std::size_t j = 0; j < zone_count; ++j) {
    CrushZone zone;
    zone.width = zone_width;
    zone.depth_start = crush.depths[j];
    zone.depth_end = crush.depths[j + 1];
    zone.stiffness = zone_stiffness[j];
    const double A = zone.stiffness.A;
    const double B = zone.stiffness.B;
    const double c0 = zone.depth_start;
    const double c1 = zone.depth_end;
    zone.G = A * A / (2.0 * B);  // N, per zone (D2)
    // E_zone = w [A (Ci + Ci+1)/2 + B (Ci^2 + Ci Ci+1 + Ci+1^2)/6 + G]: the integral across the
    // zone of the energy per width A C + B C^2/2 + G with C linear in the position (D2, [D]),
    // J.
    zone.energy =
        zone_width * (A * (c0 + c1) / 2.0 + B * (c0 * c0 + c0 * c1 + c1 * c1) / 6.0 + zone.G);
    // Force normal to the surface: integral of A + B C across the zone, w (A + B Cavg) (D3), N.
    zone.normal_force = zone_width * (A + B * (c0 + c1) / 2.0);
    // Centroid of the trapezoidal force-per-width distribution f0 -> f1 over the zone,
    // w (f0 + 2 f1) / (3 (f0 + f1)) from its start [D]; the midpoint if the zone carries no force.
    const double f0 = A + B * c0;  // N/m
    const double f1 = A + B * c1;  // N/m
    const double zone_start = zone_width * static_cast<double>(j);
    zone.force_centroid =
        zone_start +
        (f0 + f1 > 0 ? zone_width * (f0 + 2.0 * f1) / (3.0 * (f0 + f1)) : 0.5 * zone_width);
    zone.crushed_area = zone_width * (c0 + c1) / 2.0;                      // m^2
    zone.depth_moment = zone_width * (c0 * c0 + c0 * c1 + c1 * c1) / 6.0;  // m^3, int C^2/2 ds

    result.zone_energy += zone.energy;
    result.normal_force += zone.normal_force;
    result.crushed_area += zone.crushed_area;
    force_moment += zone.normal_force * zone.force_centroid;
    depth_moment += zone.depth_moment;
    result.zones.push_back(zone);
  }
  result.crush_energy = result.energy_factor * result.zone_energy;  // J (D2)
  result.crush_force = result.force_factor * result.normal_force;   // N (D3)
  result.average_crush = average_crush(crush.depths);

  // ---- Impulse centre (D3, [I]): along the width, the force-weighted centroid of the zones
  // (where the zone forces balance in moment, EDCRASH's default); in depth, the centroid of the
  // crushed area, int(C^2/2) / int(C), i.e. the depth coordinate of the damage-area centroid
  // (EDCRASH: for homogeneous stiffness the impulse centre is the damage-area centroid).
  result.centre_along_width =
      result.normal_force > 0 ? force_moment / result.normal_force : 0.5 * crush.width;
  result.centre_depth = result.crushed_area > 0 ? depth_moment / result.crushed_area : 0.0;
  result.impulse_centre =
      surface_point(crush, vehicle.geometry, result.centre_along_width, result.centre_depth);
  if ((crush.side == Side::Left || crush.side == Side::Right) &&
      !(vehicle.geometry.wheelbase > 0)) {
    result.notes.push_back(label + ": wheelbase of " + vehicle.id +
                           " unknown; side offset measured from the CG");
  }

  // ---- Moment arm and mass reduction factor (D3, D4).
  result.force_unit = force_direction(result.pdof);
  // h = (r_c x u)_z: perpendicular distance from the CG to the line of action through the
  // impulse centre, signed + for a clockwise yaw moment (D3, [D]), m.
  result.signed_moment_arm = cross_z(result.impulse_centre, result.force_unit);
  result.moment_arm = std::abs(result.signed_moment_arm);
  result.radius_of_gyration_sq = vehicle.yaw_inertia / vehicle.mass;  // m^2, k^2 = Iz / m
  const double h2 = result.moment_arm * result.moment_arm;
  result.gamma = result.radius_of_gyration_sq / (result.radius_of_gyration_sq + h2);  // D4
  result.effective_mass = result.gamma * vehicle.mass;  // kg, M = gamma m
  return result;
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

ConsistencyCheck check_delta_v(int vehicle, std::string_view vehicle_label, double damage_delta_v,
                               double momentum_delta_v, double limit_fraction) {
  ConsistencyCheck check;
  check.name = "delta_v";
  check.vehicle = vehicle;
  check.value = damage_delta_v;
  check.reference = momentum_delta_v;
  check.deviation =
      momentum_delta_v > 0 ? (damage_delta_v - momentum_delta_v) / momentum_delta_v : 0.0;
  check.limit = limit_fraction;
  check.passed = std::abs(check.deviation) <= limit_fraction;
  check.message = std::string(vehicle_label) + ": damage delta-V " + fixed(damage_delta_v, 2) +
                  " m/s vs momentum " + fixed(momentum_delta_v, 2) +
                  " m/s: " + signed_percent(check.deviation) + " (limit +-" +
                  fixed(100 * limit_fraction, 0) + " %)";
  return check;
}

ConsistencyCheck check_pdof(int vehicle, std::string_view vehicle_label, double damage_pdof,
                            double momentum_pdof, double limit) {
  ConsistencyCheck check;
  check.name = "pdof";
  check.vehicle = vehicle;
  check.value = damage_pdof;
  check.reference = momentum_pdof;
  check.deviation = wrap_angle(damage_pdof - momentum_pdof);
  check.limit = limit;
  check.passed = std::abs(check.deviation) <= limit;
  check.message = std::string(vehicle_label) + ": damage PDOF " + degrees(damage_pdof) +
                  " vs momentum " + degrees(momentum_pdof) + ": " + degrees(check.deviation) +
                  " (limit +-" + degrees(limit, 0) + ")";
  return check;
}

ConsistencyCheck check_energy(double crush_energy, double kinetic_energy_loss,
                              double limit_fraction) {
  ConsistencyCheck check;
  check.name = "energy";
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
  check.message =
      "crush energy " + fixed(crush_energy / 1000.0, 1) + " kJ vs kinetic-energy loss " +
      fixed(kinetic_energy_loss / 1000.0, 1) + " kJ: " +
      (kinetic_energy_loss > 0 ? signed_percent(check.deviation) : std::string("no loss")) +
      " (limit +-" + fixed(100 * limit_fraction, 0) + " %)";
  return check;
}

ConsistencyCheck check_forces(double first_force, double second_force, double limit_fraction) {
  // Newton's third law: the two crush forces should match; EDCRASH warns beyond +-100 % (D3).
  // Deviation relative to the smaller force, so 100 % means one force is twice the other.
  ConsistencyCheck check;
  check.name = "force";
  check.value = first_force;
  check.reference = second_force;
  const double smaller = std::min(first_force, second_force);
  check.deviation = smaller > 0 ? std::abs(first_force - second_force) / smaller : 0.0;
  check.limit = limit_fraction;
  check.passed = std::abs(check.deviation) <= limit_fraction;
  check.message = "crush forces " + fixed(first_force / 1000.0, 1) + " kN and " +
                  fixed(second_force / 1000.0, 1) + " kN differ by " +
                  fixed(100 * check.deviation, 0) + " % of the smaller (limit " +
                  fixed(100 * limit_fraction, 0) + " %)";
  return check;
}

ConsistencyCheck check_pdof_relation(double first_pdof, double first_heading, double second_pdof,
                                     double second_heading, double limit) {
  // Equal and opposite forces in the earth frame: PDOF1 + psi1 = PDOF2 + psi2 +- 180 deg (D3 [P]).
  ConsistencyCheck check;
  check.name = "pdof_relation";
  check.value = wrap_angle(first_pdof + first_heading);
  check.reference = wrap_angle(second_pdof + second_heading + kPi);
  check.deviation = wrap_angle(check.value - check.reference);
  check.limit = limit;
  check.passed = std::abs(check.deviation) <= limit;
  check.message = "PDOF1 + heading1 = " + degrees(check.value) +
                  ", PDOF2 + heading2 + 180 = " + degrees(check.reference) + ": " +
                  degrees(check.deviation) + " (limit +-" + degrees(limit, 0) + ")";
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

}  // namespace

Crash3Result analyze_crash3(const Scenario& scenario,
                            const std::optional<std::vector<SeparationVelocity>>& separation,
                            const Crash3Options& options) {
  Crash3Result result;
  const int vehicle_count = static_cast<int>(scenario.vehicles.size());
  if (vehicle_count < 1 || vehicle_count > 2) {
    result.errors.push_back("vehicles: CRASH3 analyses one or two vehicles, got " +
                            std::to_string(vehicle_count));
    return result;
  }
  if (scenario.start.size() != scenario.vehicles.size()) {
    result.errors.push_back("start: need one start state per vehicle");
    return result;
  }
  if (separation && separation->size() != scenario.vehicles.size()) {
    result.errors.push_back("separation: need one separation state per vehicle, got " +
                            std::to_string(separation->size()));
    return result;
  }
  result.barrier = vehicle_count == 1;
  const auto heading = [&scenario](int vehicle) {
    return scenario.start[static_cast<std::size_t>(vehicle)].heading;
  };

  for (int v = 0; v < vehicle_count; ++v) {
    Crash3VehicleResult vehicle_result;
    vehicle_result.vehicle = v;
    vehicle_result.id = scenario.vehicles[static_cast<std::size_t>(v)].id;
    result.vehicles.push_back(vehicle_result);
  }

  // ---- Damage, pass 1: items with a given PDOF or none at all for the vehicle's partner.
  const auto& crush_items = scenario.evidence.crush;
  std::vector<int> item_vehicle(crush_items.size(), -1);
  for (std::size_t i = 0; i < crush_items.size(); ++i) {
    const int v = crush_items[i].vehicle;
    if (v < 0 || v >= vehicle_count) {
      result.errors.push_back(crush_label(static_cast<int>(i)) + ": vehicle index " +
                              std::to_string(v) + " is not defined");
      continue;
    }
    item_vehicle[i] = v;
  }
  // A given PDOF of the partner's principal (first with a given PDOF) item, mapped through
  // Newton's third law: PDOF_j = PDOF_i + psi_i - psi_j + 180 deg (D3).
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
    return wrap_angle(*other_pdof + heading(other) - heading(v) + kPi);
  };

  for (std::size_t i = 0; i < crush_items.size(); ++i) {
    const int v = item_vehicle[i];
    DamageAnalysis analysis;
    if (v < 0) {
      analysis.evidence_index = static_cast<int>(i);
      analysis.errors.push_back(crush_label(static_cast<int>(i)) + ": unknown vehicle");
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
    for (const auto& error : analysis.errors) {
      if (v >= 0) result.errors.push_back(error);
    }
    result.damage.push_back(analysis);
  }

  // ---- Per-vehicle damage summary: energies summed over the vehicle's items (all absorbed in
  // the one event CRASH3 models); PDOF, gamma, moment arm and force from the principal item
  // (largest energy) [I].
  bool damage_usable = true;
  std::vector<CollisionPartner> partners;
  for (int v = 0; v < vehicle_count; ++v) {
    Crash3VehicleResult& vr = result.vehicles[static_cast<std::size_t>(v)];
    const Vehicle& vehicle = scenario.vehicles[static_cast<std::size_t>(v)];
    bool vehicle_ok = true;
    for (int item : vr.damage_items) {
      const DamageAnalysis& analysis = result.damage[static_cast<std::size_t>(item)];
      if (!analysis.ok()) vehicle_ok = false;
      vr.crush_energy += analysis.crush_energy;
    }
    vr.principal_damage = principal_item(result.damage, vr.damage_items);
    CollisionPartner partner;
    partner.mass = vehicle.mass;
    partner.yaw_inertia = vehicle.yaw_inertia;
    partner.crush_energy = vr.crush_energy;
    if (vr.principal_damage >= 0) {
      const DamageAnalysis& principal =
          result.damage[static_cast<std::size_t>(vr.principal_damage)];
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
          partner.pdof = wrap_angle(other_pdof + heading(other) - heading(v) + kPi);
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
    if (!vehicle_ok) damage_usable = false;
    partners.push_back(partner);
  }
  for (const auto& vr : result.vehicles) result.total_crush_energy += vr.crush_energy;
  if (damage_usable && result.total_crush_energy <= 0) {
    damage_usable = false;
    result.notes.push_back("no crush energy: no damage solution");
  }

  if (damage_usable) {
    result.damage_delta_v =
        result.barrier ? barrier_delta_v(partners[0], options.restitution)
                       : two_vehicle_delta_v(partners[0], partners[1], options.restitution);
    for (int v = 0; v < vehicle_count; ++v) {
      Crash3VehicleResult& vr = result.vehicles[static_cast<std::size_t>(v)];
      const PartnerDeltaV& dv = result.damage_delta_v->vehicles[static_cast<std::size_t>(v)];
      vr.delta_v_damage = dv.delta_v;
      vr.pdof_damage = partners[static_cast<std::size_t>(v)].pdof;
      vr.delta_v_damage_vehicle = dv.delta_v_vehicle;
      vr.yaw_rate_change_damage = dv.yaw_rate_change;
      vr.delta_v = vr.delta_v_damage;
      vr.pdof = vr.pdof_damage;
    }
    result.method = Crash3Method::Damage;
  }

  // ---- Momentum (two vehicles with separation states) (D7).
  if (separation && vehicle_count == 2) {
    std::array<MomentumVehicle, 2> inputs{};
    for (std::size_t k = 0; k < 2; ++k) {
      MomentumVehicle& input = inputs[k];
      const StartState& start = scenario.start[k];
      input.mass = scenario.vehicles[k].mass;
      input.yaw_inertia = scenario.vehicles[k].yaw_inertia;
      input.heading = start.heading;
      input.course = start.heading + start.sideslip;  // impact course angle theta
      input.separation_velocity = (*separation)[k].velocity;
      input.impact_yaw_rate = start.yaw_rate;
      input.separation_yaw_rate = (*separation)[k].yaw_rate.value_or(0.0);
    }
    result.momentum = momentum_solution(inputs[0], inputs[1], options.collinear_tolerance);
    if (result.momentum->singular) {
      result.notes.push_back("momentum: " + result.momentum->message);
    } else {
      for (int v = 0; v < 2; ++v) {
        Crash3VehicleResult& vr = result.vehicles[static_cast<std::size_t>(v)];
        const MomentumVehicleResult& mv = result.momentum->vehicles[static_cast<std::size_t>(v)];
        vr.delta_v_momentum = mv.delta_v;
        vr.pdof_momentum = mv.pdof;
        vr.delta_v = mv.delta_v;
        vr.pdof = mv.pdof;
        vr.impact_speed = mv.impact_speed;
        vr.impact_velocity = mv.impact_velocity;
        if (mv.impact_speed < 0) {
          result.notes.push_back(vr.id + ": momentum gives a negative impact speed (" +
                                 fixed(mv.impact_speed, 2) +
                                 " m/s): check the course angles and separation velocities");
        }
      }
      result.kinetic_energy_loss = result.momentum->kinetic_energy_loss;
      result.method = Crash3Method::Momentum;
    }
  }

  // ---- Damage + trajectory: where momentum is unavailable (barrier, collinear), the impact
  // velocity is the separation velocity minus the damage delta-V (earth): V_i = V_s - dV.
  if (separation && result.method == Crash3Method::Damage) {
    double loss = 0;
    for (int v = 0; v < vehicle_count; ++v) {
      const auto k = static_cast<std::size_t>(v);
      Crash3VehicleResult& vr = result.vehicles[k];
      const Vec2 delta_v_earth = Rotation(heading(v)).apply(*vr.delta_v_damage_vehicle);
      vr.impact_velocity = (*separation)[k].velocity - delta_v_earth;
      vr.impact_speed = vr.impact_velocity->norm();
      const double mass = scenario.vehicles[k].mass;
      const double inertia = scenario.vehicles[k].yaw_inertia;
      const double yaw_before = scenario.start[k].yaw_rate;
      const double yaw_after = (*separation)[k].yaw_rate.value_or(0.0);
      loss += 0.5 * mass *
                  (vr.impact_velocity->squaredNorm() - (*separation)[k].velocity.squaredNorm()) +
              0.5 * inertia * (yaw_before * yaw_before - yaw_after * yaw_after);
    }
    result.kinetic_energy_loss = loss;
    result.notes.push_back(
        "impact speeds from the separation velocities minus the damage delta-V (earth frame)");
  }

  // ---- Consistency checks (EDCRASH ranges, D3, D7).
  const ConsistencyLimits& limits = options.limits;
  if (result.damage_delta_v && result.momentum && !result.momentum->singular) {
    for (int v = 0; v < vehicle_count; ++v) {
      const Crash3VehicleResult& vr = result.vehicles[static_cast<std::size_t>(v)];
      const std::string name = vehicle_name(scenario, v);
      result.checks.push_back(check_delta_v(v, name, *vr.delta_v_damage, *vr.delta_v_momentum,
                                            limits.delta_v_fraction));
      result.checks.push_back(check_pdof(v, name, *vr.pdof_damage, *vr.pdof_momentum, limits.pdof));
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
      result.checks.push_back(check_pdof_relation(
          result.damage[static_cast<std::size_t>(first.principal_damage)].pdof, heading(0),
          result.damage[static_cast<std::size_t>(second.principal_damage)].pdof, heading(1),
          limits.pdof_relation));
    }
  }
  for (const auto& check : result.checks) {
    if (!check.passed) result.warnings.push_back(check);
  }
  return result;
}

}  // namespace smacfit
