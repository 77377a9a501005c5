#include "fit/crash3_seed.h"

#include <cmath>
#include <sstream>

namespace smacfit {

Crash3Seed crash3_seed(const Scenario& scenario, const ParameterSet& parameters) {
  Crash3Seed seed;
  seed.result = analyze_crash3(scenario, separation_from_departure(scenario));
  // An estimate past any road vehicle's speed is no start: clipped to the bounds it would be a
  // point the evidence never pointed to.
  if (const std::vector<std::string> beyond = crash3_figures_beyond_limit(seed.result);
      !beyond.empty()) {
    seed.refused = "CRASH3's estimate is no start point: " + beyond.front();
    return seed;
  }
  std::vector<double> values = parameters.start_values();
  bool any = false;
  for (std::size_t v = 0; v < seed.result.vehicles.size(); ++v) {
    const auto& speed = seed.result.vehicles[v].impact_speed;
    const int index = parameters.find(UnknownKind::Speed, static_cast<int>(v));
    if (!speed || index < 0) continue;
    if (!std::isfinite(*speed) || *speed < 0) {
      std::ostringstream reason;
      reason << "CRASH3's impact speed of " << seed.result.vehicles[v].id << " is " << *speed
             << " m/s: its momentum solution does not hold here, so it is not a start";
      seed.refused = reason.str();
      return seed;
    }
    values[index] = *speed;
    any = true;
  }
  if (any) seed.values = parameters.clip(values);
  return seed;
}

bool add_crash3_seed(const Crash3Seed& seed, FitOptions* options) {
  if (!seed.values) return false;
  options->seeds.push_back(*seed.values);
  options->seed_names.push_back("CRASH3 estimate");
  return true;
}

}  // namespace smacfit
