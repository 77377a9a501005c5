#include "tools/report/trace_csv.h"

#include <algorithm>
#include <array>
#include <iomanip>
#include <string_view>

namespace smacfit {

namespace {
constexpr std::array<std::string_view, 2> kTrailerWheels = {"LT", "RT"};

const char* phase_name(Phase phase) {
  switch (phase) {
    case Phase::Trajectory:
      return "trajectory";
    case Phase::Collision:
      return "collision";
    case Phase::Separation:
      return "separation";
  }
  return "unknown";
}
}  // namespace

TraceCsv::TraceCsv(const Scenario& scenario) {
  for (const Vehicle& v : scenario.vehicles) weight_transfer_.push_back(v.weight_transfer.enabled);
  out_ << std::setprecision(10);
  // Units in the header: SI, angles in degrees.
  out_ << "t_s,phase,contact";
  for (const Vehicle& v : scenario.vehicles) {
    const std::string p = v.id + ".";
    out_ << ',' << p << "X_m," << p << "Y_m," << p << "heading_deg," << p << "u_mps," << p
         << "v_mps," << p << "r_degps," << p << "at_rest," << p << "Fcx_N," << p << "Fcy_N," << p
         << "Mc_Nm," << p << "crush_max_m";
    for (std::string_view wheel : kWheelNames) {
      const std::string w = p + std::string(wheel) + ".";
      out_ << ',' << w << "steer_deg," << w << "slip_deg," << w << "Fx_N," << w << "Fy_N," << w
           << "mu";
    }
    // With weight transfer the tire loads change: they follow, LF RF LR RR.
    if (v.weight_transfer.enabled) {
      for (std::string_view wheel : kWheelNames) out_ << ',' << p << wheel << ".Fz_N";
    }
    // An articulated vehicle's trailer follows its vehicle: CG speed instead of u and v, the
    // articulation (vehicle heading minus trailer heading), and its two wheels LT, RT.
    if (v.trailer) {
      const std::string t = p + "trailer.";
      out_ << ',' << t << "X_m," << t << "Y_m," << t << "heading_deg," << t << "speed_mps," << t
           << "r_degps," << t << "articulation_deg," << t << "Fcx_N," << t << "Fcy_N," << t
           << "Mc_Nm," << t << "crush_max_m";
      for (std::string_view wheel : kTrailerWheels) {
        const std::string w = t + std::string(wheel) + ".";
        out_ << ',' << w << "steer_deg," << w << "slip_deg," << w << "Fx_N," << w << "Fy_N," << w
             << "mu";
      }
    }
  }
  out_ << '\n';
}

void TraceCsv::record(const StepRecord& step) {
  if (overflowed_) return;
  if (static_cast<std::size_t>(out_.tellp()) > kMaxTraceBytes) {
    overflowed_ = true;
    out_.str("");  // the trace will not be written: its memory is given back at once
    return;
  }
  ++rows_;
  out_ << step.time << ',' << phase_name(step.phase) << ',' << (step.contact ? 1 : 0);
  const auto& states = *step.states;
  const std::size_t vehicles =
      step.vehicle_count > 0 ? static_cast<std::size_t>(step.vehicle_count) : states.size();
  for (std::size_t i = 0; i < vehicles; ++i) {
    const VehicleState& s = states[i];
    out_ << ',' << s.position.x() << ',' << s.position.y() << ',' << s.heading * kRadToDeg << ','
         << s.forward_velocity() << ',' << s.lateral_velocity() << ',' << s.yaw_rate * kRadToDeg
         << ',' << ((*step.at_rest)[i] ? 1 : 0);
    write_collision(step, i);
    for (const WheelState& w : (*step.wheels)[i]) write_wheel(w);
    if (weight_transfer_[i]) {
      for (const WheelState& w : (*step.wheels)[i]) out_ << ',' << w.load;
    }
    const int body = step.trailer_body != nullptr && i < step.trailer_body->size()
                         ? (*step.trailer_body)[i]
                         : -1;
    if (body < 0) continue;
    const VehicleState& t = states[body];
    out_ << ',' << t.position.x() << ',' << t.position.y() << ',' << t.heading * kRadToDeg << ','
         << t.speed() << ',' << t.yaw_rate * kRadToDeg << ','
         << (s.heading - t.heading) * kRadToDeg;
    write_collision(step, static_cast<std::size_t>(body));
    // The trailer's tires are its body's rear wheels (its "front axle" is the hitch).
    const auto& wheels = (*step.wheels)[body];
    write_wheel(wheels[static_cast<int>(Wheel::LR)]);
    write_wheel(wheels[static_cast<int>(Wheel::RR)]);
  }
  out_ << '\n';
}

// Collision force and moment acting during the step from this time (zero without contact),
// and the deepest dynamic crush of any radial vector so far.
void TraceCsv::write_collision(const StepRecord& step, std::size_t body) {
  const Vec2 force = step.collision_force ? (*step.collision_force)[body] : Vec2::Zero();
  const double moment = step.collision_moment ? (*step.collision_moment)[body] : 0.0;
  double crush = 0.0;
  if (step.peripheries != nullptr && body < step.peripheries->size()) {
    const Periphery& p = (*step.peripheries)[body];
    for (int k = 0; k < p.count(); ++k) crush = std::max(crush, p.undeformed[k] - p.deepest[k]);
  }
  out_ << ',' << force.x() << ',' << force.y() << ',' << moment << ',' << crush;
}

void TraceCsv::write_wheel(const WheelState& w) {
  out_ << ',' << w.steer * kRadToDeg << ',' << w.slip_angle * kRadToDeg << ','
       << w.longitudinal_force << ',' << w.lateral_force << ',' << w.friction;
}

}  // namespace smacfit
