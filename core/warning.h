// The engine's modelling notes as counted kinds, as MuJoCo counts its warnings (mjWarningStat):
// the engine records what it noticed, where and when, with the numbers of it, and writes no
// text. tools/report/warning_text.h renders a warning to the text the user reads.
#pragma once

#include <array>
#include <cstddef>
#include <vector>

#include "core/limits.h"

namespace smacfit {

// What a warning is about; the fields of Warning each kind sets are named after it.
enum class WarningKind {
  // A side's Kv matched to its CRASH3 A, B by equal energy: body, side, stiffness, crush_depth.
  StiffnessFromCrash3,
  // A side with no stiffness given takes the mean Kv of the given sides: body, side, stiffness.
  StiffnessFromMean,
  // The articulation first went beyond the jackknife angle: body (the tractor), time,
  // articulation, articulation_limit.
  Jackknife,
  // The vehicles were still in contact at the end of the run: time (the end of the run).
  ContactAtEnd,
};
inline constexpr std::size_t kWarningKindCount = 4;

struct Warning {
  WarningKind kind = WarningKind::ContactAtEnd;
  int body = -1;                  // the body it concerns (vehicles, then trailers); -1: none
  int side = -1;                  // the side of the body's periphery (kSideNames); -1: none
  double time = 0;                // s, when it was raised in the run; 0 for the model's
  double stiffness = 0;           // N/m^2, the side's Kv
  double crush_depth = 0;         // m, at which Kv was matched to CRASH3 A, B
  double articulation = 0;        // rad, the vehicle's heading minus the trailer's
  double articulation_limit = 0;  // rad, the jackknife angle
  bool operator==(const Warning&) const = default;
};

// Of each kind at most this many warnings are kept, the first ones: every side of every body of
// the largest case (a vehicle and its trailer each), so that no note of the model is dropped.
// What a run repeats beyond that is only counted.
inline constexpr std::size_t kWarningsKeptPerKind = 4 * 2 * limits::kMaxVehicles;

// The warnings of a model or a run: the kept ones in the order they were raised, and the count
// of each kind (kept or not).
struct Warnings {
  std::vector<Warning> kept;
  std::array<long, kWarningKindCount> counts{};

  void add(const Warning& warning);
  long count(WarningKind kind) const { return counts[static_cast<std::size_t>(kind)]; }
  bool operator==(const Warnings&) const = default;
};

}  // namespace smacfit
