// An event data recorder's download taken from a simulation, for the EDR round trips: the
// delta-V pulse the module would record (every 10 ms from its time zero) and a pre-crash record
// (every 0.5 s for 5 s) driven by a known braking deceleration up to the impact state.
#pragma once

#include <gtest/gtest.h>

#include "core/simulate.h"
#include "fit/edr.h"

namespace smacfit::testing {

struct EdrTruth {
  Vec2 module{0, 0};         // m, vehicle axes
  double time_zero = 0;      // s, recorder time zero minus first contact
  double pulse_end = 0.25;   // s, last delta-V sample
  double braking_g = 0.5;    // braking deceleration before contact (g)
  double brake_from = -1.5;  // s, recorder time from which the brake is on
  bool lateral = true;
};

inline EdrEvidence edr_from(const Scenario& s, int vehicle, const EdrTruth& truth) {
  EdrEvidence edr;
  edr.vehicle = vehicle;
  edr.module = truth.module;
  for (int k = 0; k * 0.01 <= truth.pulse_end + 1e-9; ++k) {
    edr.longitudinal.times.push_back(0.01 * k);
    if (truth.lateral) edr.lateral.times.push_back(0.01 * k);
  }
  edr.longitudinal.values.assign(edr.longitudinal.times.size(), 0.0);
  edr.lateral.values.assign(edr.lateral.times.size(), 0.0);
  for (int k = -10; k <= 0; ++k) {
    EdrPreCrashSample sample;
    sample.time = 0.5 * k;
    sample.brake = sample.time >= truth.brake_from - 1e-9;
    edr.pre_crash.push_back(sample);
  }
  EdrRecorder recorder({edr}, {truth.time_zero});
  const SimulationResult r = simulate(s, &recorder);
  EXPECT_EQ(r.status, RunStatus::Completed);
  recorder.finish();
  const EdrRecorder::Track& track = recorder.tracks()[0];
  EXPECT_TRUE(track.contact);
  edr.longitudinal.values = track.simulated[0];
  if (truth.lateral) edr.lateral.values = track.simulated[1];
  const std::vector<double> speeds =
      pre_crash_speeds(edr.pre_crash, -truth.time_zero, track.impact_speed,
                       pre_crash_model(s.vehicles[vehicle].mass, truth.braking_g));
  for (std::size_t k = 0; k < speeds.size(); ++k) edr.pre_crash[k].speed = speeds[k];
  return edr;
}

}  // namespace smacfit::testing
