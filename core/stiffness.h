// The stiffness conversions shared by the SMAC engine and the CRASH3 estimator: CRASH3 A, B, G
// from a barrier test or the WinSMASH d0, d1; energy per width and barrier-equivalent speed of a
// uniform crush; the energy-equivalent SMAC Kv of A, B at a crush depth; the average of a crush
// profile.
//
// Sources: design note core/physics-notes.md, sections D1 (Campbell's linear speed-crush law and
// its A, B, G), B6 (the energy-equivalent Kv) and G6.
//
// Units: SI throughout (m, kg, s, N, J). Pure functions: no I/O, no printing, no exceptions for
// bad input (stiffness_from_barrier_test reports it in its result).
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "core/problem.h"
#include "core/scenario.h"

namespace smacfit {

// A, B, G of a surface from one full-width rigid-barrier test (Campbell, design note D1):
// V = b0 + b1 C, b1 = (V - b0) / C_avg, A = m b0 b1 / L, B = m b1^2 / L, G = m b0^2 / (2L).
struct BarrierTestStiffness {
  double no_damage_speed = 0;  // b0, m/s
  double speed_per_crush = 0;  // b1, 1/s (m/s per m of residual crush)
  Crash3Stiffness stiffness;   // A (N/m), B (N/m^2)
  double G = 0;                // N, = m b0^2 / (2L) = A^2 / (2B)
  double d0 = 0;               // sqrt(N), NHTSA/WinSMASH intercept A / sqrt(B)
  double d1 = 0;               // sqrt(N)/m, NHTSA/WinSMASH slope sqrt(B)
  // Set when the inputs are not one barrier test's: an Input problem of the test as a whole
  // (no field), its message naming the inputs ("barrier test: need mass > 0, ...").
  std::optional<Problem> problem;
  bool ok() const { return !problem; }
};
// mass kg, test speed m/s, average residual crush m (see average_crush), crush width m, no-damage
// speed b0 m/s (the design note marks the customary 5 mph as unverified: the caller chooses it).
BarrierTestStiffness stiffness_from_barrier_test(double mass, double speed, double average_crush,
                                                 double width, double no_damage_speed);

// A barrier test held to the rules of a case (RuleSet::Case, cases/case-format.md, "Limits"),
// the same rules a case's vehicle, crush evidence and stiffness are held to. The inputs: the test
// mass as a vehicle's `mass` (1 kg to 10^6 kg), the crush width as evidence.crush's `width`
// (0.01 m to 100 m) and the average crush as its depths (at most 10 m), at "mass", "width",
// "average_crush". What an ok() test gives: A and B as a `crash3` side's (A >= 0, B at least
// 1 N/m^2) and Kv at the test crush as a `kv` (at least 1 N/m^2), at "A", "B", "kv". Empty: a
// test a case could hold.
std::vector<Problem> barrier_test_input_problems(double mass, double average_crush, double width);
std::vector<Problem> barrier_test_result_problems(const BarrierTestStiffness& result, double kv);

// A = d0 d1, B = d1^2 from the WinSMASH form sqrt(2E/L) = d0 + d1 C (D1).
Crash3Stiffness stiffness_from_d0_d1(double d0, double d1);

// Energy per unit width (J/m = N) absorbed at a uniform residual crush C (m):
// E/L = A C + B C^2 / 2 + G = (A + B C)^2 / (2B) (D1).
double energy_per_width(const Crash3Stiffness& stiffness, double crush);

// Barrier-equivalent speed (m/s) of a uniform full-width crush C (m) of width L (m) on a vehicle
// of mass m (kg): (1/2) m V^2 = L E/L, V = (A + B C) sqrt(L / (m B)) (D1).
double barrier_equivalent_speed(const Crash3Stiffness& stiffness, double mass, double width,
                                double crush);

// Energy-equivalent SMAC stiffness (N/m^2) at crush C (m): Kv = (A + B C)^2 / (B C^2) (B6).
double energy_equivalent_kv(const Crash3Stiffness& stiffness, double crush);

// Average crush (m) of n >= 2 equally spaced stations with linear crush between them (trapezoid
// rule): (C1/2 + C2 + ... + C(n-1) + Cn/2) / (n - 1); for six points (C1 + 2C2 + ... + C6)/10.
double average_crush(const std::vector<double>& depths);

}  // namespace smacfit
