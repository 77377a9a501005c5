// What the physics tests of the SMAC collision model share (tests/physics/collision_test.cpp,
// collision_contact_test.cpp, collision_run_test.cpp): a side's distance from the CG, and the
// scenarios of two crash cars (testing::crash_car()).
#pragma once

#include <string>

#include "core/collision.h"
#include "core/scenario.h"
#include "tests/support/test_scenarios.h"

namespace smacfit::testing {

// Distance from the CG to an undeformed side.
inline double face_distance(const Periphery& p, Side side) {
  switch (side) {
    case Side::Front:
      return p.cg_to_front;
    case Side::Rear:
      return p.cg_to_rear;
    case Side::Left:
    case Side::Right:
      return p.half_width;
  }
  return p.half_width;
}

// ---- Scenarios -------------------------------------------------------------------------------

// A lighter second car (1200 kg, Iz 1900 kg m^2) so that the sweep vehicle is fixed by mass.
inline Vehicle light_car(const std::string& id = "V2") {
  Vehicle car = crash_car(id);
  car.mass = 1200.0;
  car.yaw_inertia = 1900.0;
  return car;
}

// Oblique 60 deg front-to-side: V1 (1500 kg) along +X at 12 m/s strikes the right side of V2
// (1200 kg) crossing at 60 deg at 10 m/s.
inline Scenario oblique() {
  return two_body(crash_car("V1"), start_at(-3.0, 0.0, 0.0, 12.0), light_car(),
                  start_at(0.6, -1.5, 60.0 * kDegToRad, 10.0));
}

// Offset frontal: opposite directions, CG lines 1.2 m apart (0.6 m of the fronts overlap).
inline Scenario offset_frontal() {
  return two_body(crash_car("V1"), start_at(-2.5, -0.6, 0.0, 12.0), light_car(),
                  start_at(2.5, 0.6, kPi, 10.0));
}

// Side-swipe: opposite directions, CG lines 1.6 m apart (0.2 m of overlap), 5 deg apart.
inline Scenario side_swipe() {
  return two_body(crash_car("V1"), start_at(-2.5, -0.8, 0.0, 15.0), light_car(),
                  start_at(2.5, 0.8, kPi + 5.0 * kDegToRad, 15.0));
}

// Collinear front-to-rear with 0.3 m lateral offset: V1 at 15 m/s into V2 at 5 m/s.
inline Scenario offset_rear_end() {
  return two_body(crash_car("V1"), start_at(-5.0, 0.0, 0.0, 15.0), light_car(),
                  start_at(0.0, 0.3, 0.0, 5.0));
}

inline Scenario tires_off(Scenario scenario) {
  testing::tires_off(&scenario);
  return scenario;
}

}  // namespace smacfit::testing
