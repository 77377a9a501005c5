// The case reader against the case-format contract, the road and the run: the surface and its
// friction zones, the start states, the simulation settings; each problem checked with the
// field path and the line:column it points at.
#include <gtest/gtest.h>

#include <string>

#include "tests/support/case_reader_support.h"
#include "tools/case/case_reader.h"

namespace smacfit {
namespace {

using testing::all_diagnostics;
using testing::expect_diagnostic;
using testing::expect_only_diagnostic;
using testing::kMinimal;
using testing::position_of;
using testing::read;

TEST(CaseReaderErrors, NegativeFriction) {
  const std::string text = kMinimal + R"(surface:
  friction: -0.1
  zones:
    - name: grass
      friction: -0.2
      polygon: [[0, 0], [1, 0], [1, 1]]
simulation:
  inter_vehicle_friction: -0.5
)";
  const CaseReadResult result = read(text);
  EXPECT_EQ(result.diagnostics.size(), 3u) << all_diagnostics(result);
  expect_diagnostic(result, "surface.friction", {17, 13}, "must be finite and >= 0, got -0.1");
  expect_diagnostic(result, "surface.zones[0].friction", {20, 17},
                    "must be finite and >= 0, got -0.2");
  expect_diagnostic(result, "simulation.inter_vehicle_friction", {23, 27},
                    "must be >= 0, got -0.5");
}

TEST(CaseReaderErrors, PolygonWithFewerThanThreePoints) {
  const std::string text = kMinimal + R"(surface:
  zones:
    - {name: sliver, friction: 0.4, polygon: [[0, 0], [1, 1]]}
)";
  const CaseReadResult result = read(text);
  expect_only_diagnostic(result, "surface.zones[0].polygon", position_of(text, "[[0, 0]"),
                         "needs at least 3 points, got 2");
}

TEST(CaseReaderErrors, ZoneNeedsAShape) {
  const std::string text = kMinimal + R"(surface:
  zones:
    - {name: nowhere, friction: 0.4}
)";
  const CaseReadResult result = read(text);
  expect_only_diagnostic(result, "surface.zones[0]", position_of(text, "{name: nowhere"),
                         "needs either polygon or half_plane");
}

TEST(CaseReaderErrors, HalfPlaneThroughTwoIdenticalPoints) {
  const std::string text = kMinimal + R"(surface:
  zones:
    - name: wet
      friction: 0.5
      half_plane: {through: [[2, 1], [2, 1]], side: right}
)";
  const CaseReadResult result = read(text);
  expect_only_diagnostic(result, "surface.zones[0].half_plane.through",
                         position_of(text, "[[2, 1]"), "the two points must differ");
}

TEST(CaseReaderErrors, HalfPlaneUnknownSide) {
  const std::string text = kMinimal + R"(surface:
  zones:
    - {friction: 0.5, half_plane: {through: [[0, 0], [1, 0]], side: up}}
)";
  const CaseReadResult result = read(text);
  expect_only_diagnostic(result, "surface.zones[0].half_plane.side", position_of(text, "up}"),
                         "unknown side 'up'; expected right or left");
}

TEST(CaseReaderErrors, StartEntryMissingOrForAnUnknownVehicle) {
  const std::string text = R"(format: smacfit/1
name: start
vehicles:
  - id: V1
    mass: 1500
    yaw_inertia: 2500
    geometry: {length: 4.5, width: 1.8, cg_to_front: 2.2, wheelbase: 2.7, cg_to_front_axle: 1.2,
               track: 1.5}
  - id: V2
    mass: 1400
    yaw_inertia: 2400
    geometry: {length: 4.5, width: 1.8, cg_to_front: 2.2, wheelbase: 2.7, cg_to_front_axle: 1.2,
               track: 1.5}
start:
  V1: {speed: 10}
  V3: {speed: 5}
)";
  const CaseReadResult result = read(text);
  EXPECT_EQ(result.diagnostics.size(), 2u) << all_diagnostics(result);
  expect_diagnostic(result, "start.V2", {15, 3}, "no start state for vehicle 'V2'");
  expect_diagnostic(result, "start.V3", {16, 3}, "unknown vehicle id 'V3'");
}

TEST(CaseReaderErrors, TimeStepsAndMaxTimeMustBePositive) {
  const std::string text = kMinimal + R"(simulation:
  max_time: 0
  dt: {trajectory: 0.01, collision: "-1 ms", separation: 0.005}
)";
  const CaseReadResult result = read(text);
  EXPECT_EQ(result.diagnostics.size(), 2u) << all_diagnostics(result);
  expect_diagnostic(result, "simulation.max_time", {17, 13}, "must be finite and > 0 s, got 0");
  expect_diagnostic(result, "simulation.dt.collision", position_of(text, "\"-1 ms"),
                    "must be finite and > 0 s, got -1 ms");
}

// A max_time > 0 that is shorter than one time step ran no step at all, and `fit` called that
// converged: refused where it is written, against the case's smallest step or its default.
TEST(CaseReaderErrors, MaxTimeIsAtLeastOneTimeStep) {
  const std::string text = kMinimal + R"(simulation:
  max_time: 5e-324
)";
  expect_only_diagnostic(read(text), "simulation.max_time", position_of(text, "5e-324"),
                         "must be at least one time step (the smallest, dt.collision: 0.001 s), "
                         "got 5e-324");
  const std::string stepped = kMinimal + R"(simulation:
  max_time: "2 ms"
  dt: {trajectory: 0.01, collision: 0.004, separation: 0.005}
)";
  expect_only_diagnostic(read(stepped), "simulation.max_time", position_of(stepped, "\"2 ms"),
                         "(the smallest, dt.collision: 0.004 s), got 2 ms");
  const std::string one_step = kMinimal + R"(simulation:
  max_time: "1 ms"
)";
  EXPECT_TRUE(read(one_step).ok()) << all_diagnostics(read(one_step));
}

TEST(CaseReaderErrors, StartSpeedMustNotBeNegative) {
  std::string text = kMinimal;
  text.replace(text.find("{speed: 10}"), 11, "{speed: \"-10 mph\"}");
  const CaseReadResult result = read(text);
  expect_only_diagnostic(result, "start.V1.speed", position_of(text, "\"-10"),
                         "must be >= 0 m/s, got -10 mph");
}

}  // namespace
}  // namespace smacfit
