// What the CRASH3 tests share (tests/unit/crash3_test.cpp, crash3_ricsac_test.cpp): a vehicle
// with a structure and its CRASH3 A, B per side, and a crush profile as the case states it.
#pragma once

#include <cstddef>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "core/scenario.h"

namespace smacfit::testing {

inline Vehicle make_vehicle(const std::string& id, double mass, double yaw_inertia, double length,
                            double width, double cg_to_front) {
  Vehicle vehicle;
  vehicle.id = id;
  vehicle.mass = mass;
  vehicle.yaw_inertia = yaw_inertia;
  vehicle.geometry.length = length;
  vehicle.geometry.width = width;
  vehicle.geometry.cg_to_front = cg_to_front;
  vehicle.structure = Structure{};
  return vehicle;
}

inline void set_stiffness(Vehicle& vehicle, Side side, double A, double B) {
  vehicle.structure->crash3[static_cast<std::size_t>(side)] = Crash3Stiffness{A, B};
}

inline CrushEvidence make_crush(int vehicle, Side side, double width, double offset,
                                std::vector<double> depths, std::optional<double> pdof) {
  CrushEvidence crush;
  crush.vehicle = vehicle;
  crush.side = side;
  crush.width = width;
  crush.offset = offset;
  crush.depths = std::move(depths);
  crush.pdof = pdof;
  return crush;
}

inline std::vector<double> centimetres(std::vector<double> values) {
  for (double& value : values) value *= 0.01;
  return values;
}

}  // namespace smacfit::testing
