// Evidence taken from a simulation, for the fit's round trips and its calibration study: the
// measured values a scene would give if the simulation were the accident (rest states, the
// residual crush at the case format's stations, the primary separation).
#pragma once

#include <gtest/gtest.h>

#include <string>

#include "core/scenario.h"
#include "core/simulate.h"
#include "tests/support/test_scenarios.h"

namespace smacfit::testing {

// A six-station crush profile of `side` of vehicle v over the damaged width the run reports,
// sampled from the final periphery.
inline CrushEvidence crush_from(const Scenario& s, const SimulationResult& r, int v, Side side) {
  const SideCrush& damage = r.vehicles[v].crush[static_cast<int>(side)];
  EXPECT_TRUE(damage.damaged) << s.vehicles[v].id << " " << kSideNames[static_cast<int>(side)];
  CrushEvidence c;
  c.vehicle = v;
  c.side = side;
  c.width = damage.width;
  c.offset = damage.offset;
  constexpr int kStations = 6;
  c.depths.assign(kStations, 0.0);
  // The case format's stations (C1 at the left end of a front or rear, the rear end of a side).
  for (std::size_t i = 0; i < c.depths.size(); ++i) {
    c.depths[i] = residual_crush_at(r.peripheries[v], side,
                                    crush_station_along(c, s.vehicles[v].geometry, i));
  }
  return c;
}

inline RestEvidence rest_from(const SimulationResult& r, int v) {
  EXPECT_TRUE(r.vehicles[v].at_rest) << r.vehicles[v].id;
  RestEvidence e;
  e.vehicle = v;
  e.position = r.vehicles[v].final_state.position;
  e.heading = r.vehicles[v].final_state.heading;
  return e;
}

inline DepartureEvidence departure_from(const SimulationResult& r, int v, bool with_speed) {
  const SeparationState& p = r.vehicles[v].primary_separation;
  EXPECT_TRUE(p.valid) << r.vehicles[v].id;
  DepartureEvidence d;
  d.vehicle = v;
  d.direction = p.direction();
  if (with_speed) d.speed = p.speed();
  return d;
}

// A car with SMAC Kv on every side and CRASH3 A, B beside them (a front like RICSAC 1's
// Chevelle, sides like its Pinto's), so that the CRASH3 seed is available. Kv is given
// explicitly: a side with CRASH3 values only gets its Kv matched at the mean depth of the
// case's crush evidence (core/simulate.cpp), which would make the truth depend on the evidence
// drawn from it.
inline Vehicle crash3_car(const std::string& id) {
  Vehicle car = mid_size_car(id);
  Structure structure;
  structure.kv = {1.1e6, 1.2e6, 7.0e5, 7.0e5};
  structure.crash3[static_cast<int>(Side::Front)] = Crash3Stiffness{62400.0, 230000.0};
  structure.crash3[static_cast<int>(Side::Rear)] = Crash3Stiffness{68400.0, 280000.0};
  structure.crash3[static_cast<int>(Side::Left)] = Crash3Stiffness{24600.0, 460000.0};
  structure.crash3[static_cast<int>(Side::Right)] = Crash3Stiffness{24600.0, 460000.0};
  car.structure = structure;
  return car;
}

// The 90 degree front-to-side of the fit tests: two crash3 cars braked at 0.6, V1 at 11 m/s
// into the right side of V2 crossing at 8 m/s, run for `max_time` (s).
inline Scenario crash3_front_to_side(double max_time) {
  Vehicle v1 = crash3_car("V1");
  Vehicle v2 = crash3_car("V2");
  brake_all(&v1, 0.6);
  brake_all(&v2, 0.6);
  Scenario s =
      two_body(v1, start_at(0, 0, 0, 11.0), v2, start_at(3.2, -0.4, 90.0 * kDegToRad, 8.0));
  s.simulation.max_time = max_time;
  return s;
}

}  // namespace smacfit::testing
