// The case reader against the case-format contract, the vehicles block: mass and inertia,
// geometry, tires, controls and their tables, structure, the vehicles' ids, the names of wheels
// and sides; each problem checked with the field path and the line:column it points at.
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "tests/support/case_reader_support.h"
#include "tools/case/case_reader.h"

namespace smacfit {
namespace {

using testing::after;
using testing::all_diagnostics;
using testing::expect_diagnostic;
using testing::expect_only_diagnostic;
using testing::kDeg;
using testing::kMinimal;
using testing::position_of;
using testing::read;

TEST(CaseReader, PerWheelKeysOverrideGroupKeys) {
  const std::string text = R"(format: smacfit/1
name: overrides
vehicles:
  - id: V1
    mass: 1500
    yaw_inertia: 2500
    geometry: {length: 4.5, width: 1.8, cg_to_front: 2.2, wheelbase: 2.7, cg_to_front_axle: 1.2,
               track: 1.5}
    tires:
      cornering_stiffness: {RF: "1000 N/rad", front: 40000, LR: "500 N/deg"}
    structure:
      kv: {front: "100 lb/in^2", left: 500000}
      restitution: {c0: 0.1, c1: "0.001 1/in", c2: 2}
    controls:
      brake: {LF: [[0, 0.5]], all: [[0, 0], [0.2, 1]]}
    changes:
      - {time: 0.5, tires: {rolling_resistance: 0.3}}
      - {time: 0.2, tires: {cornering_stiffness: {rear: "10 kN/m"}}}
start:
  V1: {speed: 10}
)";
  CaseReadResult result = read(text);
  // The second change's unit is wrong on purpose: force per length is not a cornering stiffness.
  expect_only_diagnostic(result, "vehicles[0].changes[1].tires.cornering_stiffness.rear",
                         position_of(text, "\"10 kN/m"), "cornering stiffness (N/rad)");

  std::string valid = text;
  valid.replace(valid.find("10 kN/m"), 7, "2000 N/rad");
  result = read(valid);
  ASSERT_TRUE(result.ok()) << all_diagnostics(result);
  const Vehicle& vehicle = result.case_file.scenario.vehicles[0];
  EXPECT_DOUBLE_EQ(*vehicle.tires.cornering_stiffness[0], 40000);
  EXPECT_DOUBLE_EQ(*vehicle.tires.cornering_stiffness[1], 1000);
  EXPECT_NEAR(*vehicle.tires.cornering_stiffness[2], 500 / kDeg, 1e-9);
  EXPECT_FALSE(vehicle.tires.cornering_stiffness[3].has_value());
  EXPECT_NEAR(*vehicle.structure->kv[0], 689475.7293168361, 1e-6);
  EXPECT_FALSE(vehicle.structure->kv[1].has_value());
  EXPECT_DOUBLE_EQ(*vehicle.structure->kv[2], 500000);
  EXPECT_DOUBLE_EQ(vehicle.structure->restitution.c0, 0.1);
  EXPECT_NEAR(vehicle.structure->restitution.c1, 0.001 / 0.0254, 1e-15);
  EXPECT_DOUBLE_EQ(vehicle.structure->restitution.c2, 2);
  EXPECT_EQ(vehicle.controls.brake[0].values, std::vector<double>{0.5});
  for (int wheel : {1, 2, 3}) {
    EXPECT_EQ(vehicle.controls.brake[wheel].values, (std::vector<double>{0, 1}));
  }
  ASSERT_EQ(vehicle.changes.size(), 2u);  // sorted by time
  EXPECT_DOUBLE_EQ(vehicle.changes[0].time, 0.2);
  EXPECT_DOUBLE_EQ(*vehicle.changes[0].cornering_stiffness[3], 2000);
  EXPECT_FALSE(vehicle.changes[0].cornering_stiffness[0].has_value());
  EXPECT_DOUBLE_EQ(vehicle.changes[1].time, 0.5);
  EXPECT_DOUBLE_EQ(*vehicle.changes[1].rolling_resistance, 0.3);
}

TEST(CaseReaderErrors, MassMustBePositiveInTheContractStyle) {
  const std::string text = R"(format: smacfit/1
name: minimal
vehicles:
  - id: V1
    mass: -5
    yaw_inertia: 2500
    geometry:
      length: 4.5
      width: 1.8
      cg_to_front: 2.2
      wheelbase: 2.7
      cg_to_front_axle: 1.2
      track: 1.5
start:
  V1: {speed: 10}
)";
  const CaseReadResult result = read(text);
  ASSERT_EQ(result.diagnostics.size(), 1u) << all_diagnostics(result);
  EXPECT_FALSE(result.ok());
  EXPECT_EQ(result.diagnostics[0].to_string(),
            "case.yaml:5:11: vehicles[0].mass: must be > 0 kg, got -5");
}

TEST(CaseReaderErrors, ValueInUserUnitsInMessage) {
  std::string text = kMinimal;
  text.replace(text.find("mass: 1500"), 10, "mass: \"-5 lb\"");
  const CaseReadResult result = read(text);
  expect_only_diagnostic(result, "vehicles[0].mass", {5, 11}, "must be > 0 kg, got -5 lb");
}

TEST(CaseReaderErrors, YawInertiaMustBePositive) {
  std::string text = kMinimal;
  text.replace(text.find("yaw_inertia: 2500"), 17, "yaw_inertia: 0");
  const CaseReadResult result = read(text);
  expect_only_diagnostic(result, "vehicles[0].yaw_inertia", {6, 18}, "must be > 0 kg m^2, got 0");
}

TEST(CaseReaderErrors, NonPositiveDimensions) {
  const std::string text = R"(format: smacfit/1
name: dims
vehicles:
  - id: V1
    mass: 1500
    yaw_inertia: 2500
    geometry:
      length: 0
      width: "0 in"
      cg_to_front: 2.2
      wheelbase: -1
      cg_to_front_axle: 1.2
      track: 0
start:
  V1: {}
)";
  const CaseReadResult result = read(text);
  EXPECT_EQ(result.diagnostics.size(), 4u) << all_diagnostics(result);
  expect_diagnostic(result, "vehicles[0].geometry.length", {8, 15}, "must be > 0 m, got 0");
  expect_diagnostic(result, "vehicles[0].geometry.width", {9, 14}, "must be > 0 m, got 0 in");
  expect_diagnostic(result, "vehicles[0].geometry.wheelbase", {11, 18}, "must be > 0 m, got -1");
  expect_diagnostic(result, "vehicles[0].geometry.track", {13, 14}, "must be > 0 m, got 0");
}

TEST(CaseReaderErrors, SeparateTracksMustBePositiveAndComplete) {
  std::string text = kMinimal;
  text.replace(text.find("track: 1.5"), 10, "track_front: -1.5");
  const CaseReadResult result = read(text);
  EXPECT_EQ(result.diagnostics.size(), 2u) << all_diagnostics(result);
  expect_diagnostic(result, "vehicles[0].geometry.track_front", {13, 20}, "must be > 0 m");
  expect_diagnostic(result, "vehicles[0].geometry.track_rear", {8, 7}, "required field is missing");
}

TEST(CaseReaderErrors, CgToFrontOutsideTheBody) {
  std::string text = kMinimal;
  text.replace(text.find("cg_to_front: 2.2"), 16, "cg_to_front: 4.6");
  const CaseReadResult result = read(text);
  expect_only_diagnostic(result, "vehicles[0].geometry.cg_to_front", {10, 20},
                         "must be > 0 m and < length (4.5 m), got 4.6");
}

TEST(CaseReaderErrors, CgToFrontAxleBeyondTheWheelbase) {
  std::string text = kMinimal;
  text.replace(text.find("cg_to_front_axle: 1.2"), 21, "cg_to_front_axle: 2.8");
  const CaseReadResult result = read(text);
  expect_only_diagnostic(result, "vehicles[0].geometry.cg_to_front_axle", {12, 25},
                         "must be > 0 m and < wheelbase (2.7 m), got 2.8");
}

TEST(CaseReaderErrors, WheelbaseLongerThanTheVehicle) {
  std::string text = kMinimal;
  text.replace(text.find("wheelbase: 2.7"), 14, "wheelbase: 4.6");
  const CaseReadResult result = read(text);
  expect_only_diagnostic(result, "vehicles[0].geometry.wheelbase", {11, 18},
                         "must not exceed length (4.5 m), got 4.6");
}

TEST(CaseReaderErrors, AxleOutsideTheBody) {
  std::string text = kMinimal;
  text.replace(text.find("cg_to_front_axle: 1.2"), 21, "cg_to_front_axle: 0.3");
  const CaseReadResult result = read(text);
  // b = 2.4 m behind the CG, the rear bumper only 2.3 m.
  expect_only_diagnostic(result, "vehicles[0].geometry.cg_to_front_axle", {12, 25},
                         "rear axle behind the rear bumper");
}

// The rolling resistance's range is the model's (TireProperties and PropertyChange::validate),
// reported at the field with the value as written.
TEST(CaseReaderErrors, RollingResistanceOutOfRange) {
  std::string text = kMinimal;
  text.replace(text.find("start:"), 0,
               "    tires: {rolling_resistance: 1}\n"
               "    changes: [{time: 0.5, tires: {rolling_resistance: -0.010}}]\n");
  const CaseReadResult result = read(text);
  EXPECT_EQ(result.diagnostics.size(), 2u) << all_diagnostics(result);
  expect_diagnostic(result, "vehicles[0].tires.rolling_resistance",
                    after(text, "{rolling_resistance: "), "must be >= 0 and < 1, got 1");
  expect_diagnostic(result, "vehicles[0].changes[0].tires.rolling_resistance",
                    position_of(text, "-0.010"), "must be >= 0 and < 1, got -0.010");
}

TEST(CaseReaderErrors, NegativeFrictionMultiplier) {
  std::string text = kMinimal;
  text.replace(text.find("start:"), 0,
               "    tires:\n      friction_multiplier: {LF: 1.0, RR: -0.6}\n");
  const CaseReadResult result = read(text);
  expect_only_diagnostic(result, "vehicles[0].tires.friction_multiplier.RR",
                         position_of(text, "-0.6"), "must be >= 0, got -0.6");
}

TEST(CaseReaderErrors, NonPositiveCorneringStiffness) {
  std::string text = kMinimal;
  text.replace(text.find("start:"), 0,
               "    tires:\n      cornering_stiffness: {front: 0, RR: \"-8000 lb/rad\"}\n");
  const CaseReadResult result = read(text);
  EXPECT_EQ(result.diagnostics.size(), 2u) << all_diagnostics(result);
  expect_diagnostic(result, "vehicles[0].tires.cornering_stiffness.front",
                    position_of(text, "0, RR"), "must be > 0 N/rad, got 0");
  expect_diagnostic(result, "vehicles[0].tires.cornering_stiffness.RR",
                    position_of(text, "\"-8000"), "got -8000 lb/rad");
}

TEST(CaseReaderErrors, BrakeFractionOutsideZeroToOne) {
  std::string text = kMinimal;
  text.replace(text.find("start:"), 0,
               "    controls:\n      brake: {all: [[0, 0], [0.2, 1.2]], RR: [[0, -0.1]]}\n");
  const CaseReadResult result = read(text);
  EXPECT_EQ(result.diagnostics.size(), 2u) << all_diagnostics(result);
  expect_diagnostic(result, "vehicles[0].controls.brake.all[1][1]", position_of(text, "1.2]"),
                    "must be in [0, 1], got 1.2");
  expect_diagnostic(result, "vehicles[0].controls.brake.RR[0][1]", position_of(text, "-0.1"),
                    "must be in [0, 1], got -0.1");
}

TEST(CaseReaderErrors, TableWithDecreasingTimes) {
  std::string text = kMinimal;
  text.replace(text.find("start:"), 0,
               "    controls:\n      steer: [[0, 0], [0.4, 12], [0.3, 10]]\n");
  const CaseReadResult result = read(text);
  expect_only_diagnostic(result, "vehicles[0].controls.steer[2]", position_of(text, "[0.3"),
                         "times must not decrease: t = 0.3 comes after t = 0.4");
}

TEST(CaseReaderErrors, TableRowsMustBeTimeValuePairs) {
  std::string text = kMinimal;
  text.replace(text.find("start:"), 0, "    controls:\n      steer: [[0, 0], [0.4, 12, 3], 7]\n");
  const CaseReadResult result = read(text);
  EXPECT_EQ(result.diagnostics.size(), 2u) << all_diagnostics(result);
  expect_diagnostic(result, "vehicles[0].controls.steer[1]", position_of(text, "[0.4"),
                    "each row must be [t, value]");
  expect_diagnostic(result, "vehicles[0].controls.steer[2]", position_of(text, "7]"),
                    "each row must be [t, value], got '7'");
}

TEST(CaseReaderErrors, DuplicateVehicleIds) {
  const std::string text = R"(format: smacfit/1
name: twins
vehicles:
  - id: V1
    mass: 1500
    yaw_inertia: 2500
    geometry: {length: 4.5, width: 1.8, cg_to_front: 2.2, wheelbase: 2.7, cg_to_front_axle: 1.2,
               track: 1.5}
  - id: V1
    mass: 1400
    yaw_inertia: 2400
    geometry: {length: 4.5, width: 1.8, cg_to_front: 2.2, wheelbase: 2.7, cg_to_front_axle: 1.2,
               track: 1.5}
start:
  V1: {speed: 10}
)";
  const CaseReadResult result = read(text);
  expect_only_diagnostic(result, "vehicles[1].id", {9, 9},
                         "duplicate vehicle id 'V1' (also vehicles[0])");
}

TEST(CaseReaderErrors, UnknownWheelName) {
  std::string text = kMinimal;
  text.replace(text.find("start:"), 0, "    tires:\n      friction_multiplier: {LF: 1, XR: 1}\n");
  text += R"(evidence:
  marks:
    - {vehicle: V1, wheel: LT, points: [[0, 0], [1, 1]]}
    - {vehicle: V1, wheel: XT, points: [[0, 0], [1, 1]]}
)";
  const CaseReadResult result = read(text);
  EXPECT_EQ(result.diagnostics.size(), 3u) << all_diagnostics(result);
  expect_diagnostic(result, "vehicles[0].tires.friction_multiplier.XR", position_of(text, "XR"),
                    "unknown wheel 'XR'");
  // LT, RT are a trailer's wheels: only for a vehicle with a trailer.
  expect_diagnostic(result, "evidence.marks[0].wheel", position_of(text, "LT"),
                    "wheel 'LT' is a trailer's; vehicle V1 has no trailer");
  expect_diagnostic(result, "evidence.marks[1].wheel", position_of(text, "XT"),
                    "unknown wheel 'XT'; expected LF, RF, LR, RR, LT, RT or CG");
}

TEST(CaseReaderErrors, UnknownSide) {
  std::string text = kMinimal;
  text.replace(text.find("start:"), 0, "    structure:\n      kv: {front: 5e5, top: 1e5}\n");
  text += R"(evidence:
  crush:
    - {vehicle: V1, side: roof, width: 1.0, depths: [0.1, 0.2]}
)";
  const CaseReadResult result = read(text);
  EXPECT_EQ(result.diagnostics.size(), 2u) << all_diagnostics(result);
  expect_diagnostic(result, "vehicles[0].structure.kv.top", position_of(text, "top"),
                    "unknown side 'top'");
  expect_diagnostic(result, "evidence.crush[0].side", position_of(text, "roof"),
                    "unknown side 'roof'; expected front, rear, left or right");
}

TEST(CaseReaderErrors, StructureWithoutKvOrCrash3) {
  std::string text = kMinimal;
  text.replace(text.find("start:"), 0, "    structure:\n      restitution: plastic\n");
  const CaseReadResult result = read(text);
  expect_only_diagnostic(result, "vehicles[0].structure", {15, 7}, "needs kv or crash3");
}

TEST(CaseReaderErrors, RestitutionOutsideZeroToOne) {
  std::string text = kMinimal;
  text.replace(text.find("start:"), 0,
               "    structure:\n      kv: 5e5\n      restitution: {c0: 1.2, c1: 0, c2: 0}\n");
  const CaseReadResult result = read(text);
  expect_only_diagnostic(result, "vehicles[0].structure.restitution.c0", position_of(text, "1.2,"),
                         "C(0) = c0 must be in [0, 1], got 1.2");
}

TEST(CaseReaderErrors, UnknownRestitutionName) {
  std::string text = kMinimal;
  text.replace(text.find("start:"), 0,
               "    structure:\n      kv: 5e5\n      restitution: bouncy\n");
  const CaseReadResult result = read(text);
  expect_only_diagnostic(result, "vehicles[0].structure.restitution", position_of(text, "bouncy"),
                         "must be normal, plastic, elastic or {c0, c1, c2}");
}

}  // namespace
}  // namespace smacfit
