// The stiffness conversions (stiffness.h). Section numbers (D1, B6) refer to the design note
// core/physics-notes.md; tags [P] [D] [I] are the note's provenance tags.
#include "core/stiffness.h"

#include <cmath>
#include <sstream>

#include "core/limits.h"
#include "core/rule_checks.h"

namespace smacfit {

BarrierTestStiffness stiffness_from_barrier_test(double mass, double speed, double average_crush,
                                                 double width, double no_damage_speed) {
  BarrierTestStiffness result;
  if (!(mass > 0) || !(width > 0) || !(average_crush > 0) || !(no_damage_speed >= 0) ||
      !(speed > no_damage_speed)) {
    result.problem = Problem{"",
                             "barrier test: need mass > 0, width > 0, average crush > 0 and speed "
                             "> no-damage speed >= 0"};
    return result;
  }
  // Campbell: V = b0 + b1 C, so b1 = (V - b0) / C_avg (D1, single-test derivation [D]).
  result.no_damage_speed = no_damage_speed;
  result.speed_per_crush = (speed - no_damage_speed) / average_crush;  // 1/s
  const double b0 = result.no_damage_speed;
  const double b1 = result.speed_per_crush;
  // E/L = m (b0 + b1 C)^2 / (2L) = A C + B C^2/2 + G term by term (D1):
  result.stiffness.A = mass * b0 * b1 / width;                     // N/m
  result.stiffness.B = mass * b1 * b1 / width;                     // N/m^2
  result.G = mass * b0 * b0 / (2.0 * width);                       // N
  result.d0 = result.stiffness.A / std::sqrt(result.stiffness.B);  // sqrt(N)
  result.d1 = std::sqrt(result.stiffness.B);                       // sqrt(N)/m
  // A stiffness a case could not hold (core/limits.h) is no usable answer: the inputs are not
  // one barrier test's (a millimetre of crush at highway speed).
  const double a_limit = quantity_limit(Dimension::ForcePerLength);
  const double b_limit = quantity_limit(Dimension::ForcePerArea);
  if (!(result.stiffness.A <= a_limit) || !(result.stiffness.B <= b_limit)) {
    std::ostringstream message;
    message << "barrier test: the inputs give A = " << result.stiffness.A
            << " N/m and B = " << result.stiffness.B << " N/m^2, beyond the " << a_limit
            << " N/m and " << b_limit
            << " N/m^2 a case may hold (cases/case-format.md, \"Limits\"); check the crush and "
               "the speeds";
    result.problem = Problem{"", message.str()};
  }
  return result;
}

std::vector<Problem> barrier_test_input_problems(double mass, double average_crush, double width) {
  constexpr Dimension kLength = Dimension::Length;
  rule_checks::Rules rules(RuleSet::Case);
  rules.positive_within("mass", mass, limits::kMinMass, limits::kMaxMass, Dimension::Mass);
  rules.positive_within("width", width, limits::kMinBodyLength, limits::kMaxCrushWidth, kLength);
  rules.positive_within("average_crush", average_crush, 0.0, limits::kMaxCrushDepth, kLength);
  return rules.take();
}

std::vector<Problem> barrier_test_result_problems(const BarrierTestStiffness& result, double kv) {
  rule_checks::Rules rules(RuleSet::Case);
  rules.part("", rule_checks::crash3_values(RuleSet::Case, result.stiffness));
  rule_checks::stiffness_value(rules, "kv", kv);
  return rules.take();
}

Crash3Stiffness stiffness_from_d0_d1(double d0, double d1) {
  // sqrt(2E/L) = d0 + d1 C with 2E/L = (A + BC)^2 / B gives d0 = A/sqrt(B), d1 = sqrt(B) (D1).
  return {d0 * d1, d1 * d1};
}

double energy_per_width(const Crash3Stiffness& stiffness, double crush) {
  // Integral of the force per width A + B x over 0..C, plus G (D1). J/m.
  return stiffness.A * crush + 0.5 * stiffness.B * crush * crush + stiffness.G();
}

double barrier_equivalent_speed(const Crash3Stiffness& stiffness, double mass, double width,
                                double crush) {
  // (1/2) m V^2 = L (E/L)  (D1), m/s.
  return std::sqrt(2.0 * width * energy_per_width(stiffness, crush) / mass);
}

double energy_equivalent_kv(const Crash3Stiffness& stiffness, double crush) {
  // (1/2) Kv C^2 = (A + B C)^2 / (2B)  (B6, [D]), N/m^2.
  const double force_per_width = stiffness.A + stiffness.B * crush;
  return force_per_width * force_per_width / (stiffness.B * crush * crush);
}

double average_crush(const std::vector<double>& depths) {
  if (depths.size() < 2) return depths.empty() ? 0.0 : depths.front();
  double sum = 0.5 * (depths.front() + depths.back());
  for (std::size_t i = 1; i + 1 < depths.size(); ++i) sum += depths[i];
  return sum / static_cast<double>(depths.size() - 1);
}

}  // namespace smacfit
