// The case reader against the case-format contract: conversion, defaults, and one test per class
// of error, each checking the field path and the line:column it points at.
#include "tools/case/case_reader.h"

#include <gtest/gtest.h>
#include <sys/stat.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "tests/support/minimal_case.h"
#include "tools/case/case_summary.h"

namespace smacfit {
namespace {

// Reference SI values, from the exact definitions (1 lb = 0.45359237 kg, 1 lbf = 4.4482216152605
// N, 1 in = 0.0254 m, 1 ft = 0.3048 m, 1 mph = 0.44704 m/s).
constexpr double kMph = 0.44704;  // m/s
constexpr double kDeg = 3.14159265358979323846 / 180.0;

struct Position {
  int line = 0;
  int column = 0;
};

// 1-based line and column of the `occurrence`-th appearance of `needle` in `text`.
Position position_of(const std::string& text, const std::string& needle, int occurrence = 1) {
  std::size_t offset = std::string::npos;
  for (int i = 0; i < occurrence; ++i) {
    offset = text.find(needle, offset == std::string::npos ? 0 : offset + 1);
    if (offset == std::string::npos) {
      ADD_FAILURE() << "'" << needle << "' not in the test text";
      return {};
    }
  }
  Position position{1, 1};
  for (std::size_t i = 0; i < offset; ++i) {
    if (text[i] == '\n') {
      ++position.line;
      position.column = 1;
    } else {
      ++position.column;
    }
  }
  return position;
}

// The position just after `needle` (where the value following a key begins).
Position after(const std::string& text, const std::string& needle) {
  Position position = position_of(text, needle);
  position.column += static_cast<int>(needle.size());
  return position;
}

CaseReadResult read(const std::string& text) { return read_case_text(text, "case.yaml"); }

std::string all_diagnostics(const CaseReadResult& result) {
  std::string text;
  for (const Diagnostic& diagnostic : result.diagnostics) text += diagnostic.to_string() + "\n";
  return text;
}

// Expects a diagnostic for `field` at `at` whose message contains `message_part`.
void expect_diagnostic(const CaseReadResult& result, const std::string& field, Position at,
                       const std::string& message_part = "") {
  EXPECT_FALSE(result.ok());
  for (const Diagnostic& diagnostic : result.diagnostics) {
    if (diagnostic.field != field) continue;
    EXPECT_EQ(diagnostic.file, "case.yaml");
    EXPECT_EQ(diagnostic.line, at.line) << diagnostic.to_string();
    EXPECT_EQ(diagnostic.column, at.column) << diagnostic.to_string();
    EXPECT_NE(diagnostic.message.find(message_part), std::string::npos)
        << "'" << message_part << "' not in: " << diagnostic.to_string();
    return;
  }
  ADD_FAILURE() << "no diagnostic for " << field << "; got:\n" << all_diagnostics(result);
}

// As expect_diagnostic, and that it is the only one.
void expect_only_diagnostic(const CaseReadResult& result, const std::string& field, Position at,
                            const std::string& message_part = "") {
  EXPECT_EQ(result.diagnostics.size(), 1u) << all_diagnostics(result);
  expect_diagnostic(result, field, at, message_part);
}

const std::string& kMinimal = testing::kMinimalCase;

// The example of the case format, complete.
const std::string kFullCase = R"(format: smacfit/1
name: RICSAC-like 60 degree front-to-side
notes: staged test, values partly assumed
surface:
  friction: 0.75
  zones:
    - name: grass shoulder
      friction: 0.45
      polygon: [[20, -5], [60, -5], [60, -12], [20, -12]]
    - name: wet lane
      friction: 0.5
      half_plane: {through: [[0, 0], [10, 0]], side: right}
vehicles:
  - id: V1
    description: 1974 Chevrolet Chevelle Malibu
    mass: "4621 lb"
    yaw_inertia: 5054
    geometry:
      length: 5.41
      width: 1.96
      cg_to_front: 2.51
      wheelbase: 2.95
      cg_to_front_axle: 1.35
      track: 1.55
    tires:
      cornering_stiffness: {front: "8600 lb/rad", rear: "8000 lb/rad"}
      friction_multiplier: {LF: 1.0, RF: 1.0, LR: 1.0, RR: 0.6}
    structure:
      kv: "100 lb/in^2"
      crash3:
        front: {A: "624 N/cm", B: "23 N/cm^2"}
        right: {A: "246 N/cm", B: "46 N/cm^2"}
      restitution: normal
    controls:
      steer: [[0, 0], [0.4, 12]]
      brake: {all: [[0, 0], [0.2, 1.0]]}
    changes:
      - time: 0.35
        tires: {friction_multiplier: {RF: 0.3}, cornering_stiffness: {RF: "1700 lb/rad"}}
  - id: V2
    description: 1975 Honda Civic
    mass: 1000
    yaw_inertia: "1200 kg m^2"
    geometry:
      length: "13.5 ft"
      width: 1.5
      cg_to_front: 1.7
      wheelbase: 2.2
      cg_to_front_axle: 0.9
      track_front: 1.3
      track_rear: 1.28
start:
  V1: {x: 0, y: 0, heading: 0, speed: "20 mph", sideslip: 0, yaw_rate: 0}
  V2: {x: 3.4, y: -2.6, heading: 60, speed: "20 mph"}
simulation:
  max_time: 10
  dt: {trajectory: 0.01, collision: 0.001, separation: 0.005}
  inter_vehicle_friction: 0.55
evidence:
  rest:
    - {vehicle: V1, x: 18.3, y: 3.35, heading: 15, sigma: {position: 0.3, heading: 5}}
  positions:
    - {vehicle: V2, x: 6.0, y: 4.0, heading: 120}
  marks:
    - {vehicle: V2, wheel: LR, points: [[0.5, 1.0], [2.0, 2.4], [3.1, 3.9]], sigma: 0.2}
  crush:
    - vehicle: V1
      side: front
      width: 1.17
      offset: 0.36
      depths: [0.10, 0.14, 0.18, 0.26, 0.31, 0.38]
      c1_end: left
      pdof: -30
      stiffness:
        - {A: "980 N/cm", B: "200 N/cm^2"}
        - {A: "980 N/cm", B: "200 N/cm^2"}
        - {A: "624 N/cm", B: "23 N/cm^2"}
        - {A: "624 N/cm", B: "23 N/cm^2"}
        - {A: "624 N/cm", B: "23 N/cm^2"}
  departure:
    - {vehicle: V1, direction: 17}
    - {vehicle: V2, direction: 64, speed: "11 mph", yaw_rate: -90}
  delta_v:
    - {vehicle: V1, value: "12 mph", sigma: "1 mph"}
  speed:
    - {vehicle: V2, value: "31 mph", sigma: "2 mph"}
fit:
  unknowns:
    - {name: V1.speed, min: 0, max: "80 mph"}
    - {name: V2.speed, min: 0, max: "80 mph"}
    - {name: V1.heading, within: 5}
    - {name: V2.x, within: 0.5}
  optimizer: auto
  starts: 16
  random_seed: 1
)";

// The same case as JSON (parsed by the same reader).
const std::string kFullCaseJson = R"({
  "format": "smacfit/1",
  "name": "RICSAC-like 60 degree front-to-side",
  "notes": "staged test, values partly assumed",
  "surface": {
    "friction": 0.75,
    "zones": [
      {"name": "grass shoulder", "friction": 0.45,
       "polygon": [[20, -5], [60, -5], [60, -12], [20, -12]]},
      {"name": "wet lane", "friction": 0.5,
       "half_plane": {"through": [[0, 0], [10, 0]], "side": "right"}}
    ]
  },
  "vehicles": [
    {
      "id": "V1",
      "description": "1974 Chevrolet Chevelle Malibu",
      "mass": "4621 lb",
      "yaw_inertia": 5054,
      "geometry": {"length": 5.41, "width": 1.96, "cg_to_front": 2.51, "wheelbase": 2.95,
                   "cg_to_front_axle": 1.35, "track": 1.55},
      "tires": {
        "cornering_stiffness": {"front": "8600 lb/rad", "rear": "8000 lb/rad"},
        "friction_multiplier": {"LF": 1.0, "RF": 1.0, "LR": 1.0, "RR": 0.6}
      },
      "structure": {
        "kv": "100 lb/in^2",
        "crash3": {"front": {"A": "624 N/cm", "B": "23 N/cm^2"},
                   "right": {"A": "246 N/cm", "B": "46 N/cm^2"}},
        "restitution": "normal"
      },
      "controls": {"steer": [[0, 0], [0.4, 12]], "brake": {"all": [[0, 0], [0.2, 1.0]]}},
      "changes": [{"time": 0.35, "tires": {"friction_multiplier": {"RF": 0.3},
                                           "cornering_stiffness": {"RF": "1700 lb/rad"}}}]
    },
    {
      "id": "V2",
      "description": "1975 Honda Civic",
      "mass": 1000,
      "yaw_inertia": "1200 kg m^2",
      "geometry": {"length": "13.5 ft", "width": 1.5, "cg_to_front": 1.7, "wheelbase": 2.2,
                   "cg_to_front_axle": 0.9, "track_front": 1.3, "track_rear": 1.28}
    }
  ],
  "start": {
    "V1": {"x": 0, "y": 0, "heading": 0, "speed": "20 mph", "sideslip": 0, "yaw_rate": 0},
    "V2": {"x": 3.4, "y": -2.6, "heading": 60, "speed": "20 mph"}
  },
  "simulation": {"max_time": 10, "dt": {"trajectory": 0.01, "collision": 0.001,
                                        "separation": 0.005},
                 "inter_vehicle_friction": 0.55},
  "evidence": {
    "rest": [{"vehicle": "V1", "x": 18.3, "y": 3.35, "heading": 15,
              "sigma": {"position": 0.3, "heading": 5}}],
    "positions": [{"vehicle": "V2", "x": 6.0, "y": 4.0, "heading": 120}],
    "marks": [{"vehicle": "V2", "wheel": "LR", "points": [[0.5, 1.0], [2.0, 2.4], [3.1, 3.9]],
               "sigma": 0.2}],
    "crush": [{"vehicle": "V1", "side": "front", "width": 1.17, "offset": 0.36,
               "depths": [0.10, 0.14, 0.18, 0.26, 0.31, 0.38], "c1_end": "left", "pdof": -30,
               "stiffness": [{"A": "980 N/cm", "B": "200 N/cm^2"},
                             {"A": "980 N/cm", "B": "200 N/cm^2"},
                             {"A": "624 N/cm", "B": "23 N/cm^2"},
                             {"A": "624 N/cm", "B": "23 N/cm^2"},
                             {"A": "624 N/cm", "B": "23 N/cm^2"}]}],
    "departure": [{"vehicle": "V1", "direction": 17},
                  {"vehicle": "V2", "direction": 64, "speed": "11 mph", "yaw_rate": -90}],
    "delta_v": [{"vehicle": "V1", "value": "12 mph", "sigma": "1 mph"}],
    "speed": [{"vehicle": "V2", "value": "31 mph", "sigma": "2 mph"}]
  },
  "fit": {
    "unknowns": [{"name": "V1.speed", "min": 0, "max": "80 mph"},
                 {"name": "V2.speed", "min": 0, "max": "80 mph"},
                 {"name": "V1.heading", "within": 5},
                 {"name": "V2.x", "within": 0.5}],
    "optimizer": "auto",
    "starts": 16,
    "random_seed": 1
  }
}
)";

// ---- Valid cases ---------------------------------------------------------------------------

TEST(CaseReader, ReadsTheFullExampleWithUnitConversion) {
  const CaseReadResult result = read(kFullCase);
  ASSERT_TRUE(result.ok()) << all_diagnostics(result);
  const Scenario& scenario = result.case_file.scenario;
  EXPECT_EQ(scenario.name, "RICSAC-like 60 degree front-to-side");
  EXPECT_EQ(scenario.notes, "staged test, values partly assumed");
  EXPECT_EQ(result.case_file.path, "case.yaml");
  EXPECT_EQ(result.case_file.sha256.size(), 64u);

  EXPECT_DOUBLE_EQ(scenario.surface.friction, 0.75);
  ASSERT_EQ(scenario.surface.zones.size(), 2u);
  const FrictionZone& grass = scenario.surface.zones[0];
  EXPECT_EQ(grass.name, "grass shoulder");
  EXPECT_EQ(grass.kind, FrictionZone::Kind::Polygon);
  EXPECT_DOUBLE_EQ(grass.friction, 0.45);
  ASSERT_EQ(grass.polygon.size(), 4u);
  EXPECT_EQ(grass.polygon[2], Vec2(60, -12));
  const FrictionZone& wet = scenario.surface.zones[1];
  EXPECT_EQ(wet.kind, FrictionZone::Kind::HalfPlane);
  EXPECT_EQ(wet.line_from, Vec2(0, 0));
  EXPECT_EQ(wet.line_to, Vec2(10, 0));
  EXPECT_TRUE(wet.right_side);

  ASSERT_EQ(scenario.vehicles.size(), 2u);
  const Vehicle& v1 = scenario.vehicles[0];
  EXPECT_EQ(v1.id, "V1");
  EXPECT_EQ(v1.description, "1974 Chevrolet Chevelle Malibu");
  EXPECT_NEAR(v1.mass, 2096.1, 0.05);  // 4621 lb
  EXPECT_NEAR(v1.mass, 2096.05034177, 1e-8);
  EXPECT_DOUBLE_EQ(v1.yaw_inertia, 5054);
  EXPECT_DOUBLE_EQ(v1.geometry.length, 5.41);
  EXPECT_DOUBLE_EQ(v1.geometry.cg_to_front_axle, 1.35);
  EXPECT_DOUBLE_EQ(v1.geometry.track_front, 1.55);
  EXPECT_DOUBLE_EQ(v1.geometry.track_rear, 1.55);
  for (int wheel : {0, 1}) {  // front tires, 8600 lb/rad
    ASSERT_TRUE(v1.tires.cornering_stiffness[wheel].has_value());
    EXPECT_NEAR(*v1.tires.cornering_stiffness[wheel], 38254.70589124029, 1e-6);
  }
  for (int wheel : {2, 3}) {  // rear tires, 8000 lb/rad
    EXPECT_NEAR(*v1.tires.cornering_stiffness[wheel], 8000 * 4.4482216152605, 1e-6);
  }
  EXPECT_DOUBLE_EQ(v1.tires.friction_multiplier[3], 0.6);
  EXPECT_DOUBLE_EQ(v1.tires.friction_multiplier[0], 1.0);
  ASSERT_TRUE(v1.structure.has_value());
  for (int side = 0; side < 4; ++side) {  // one kv value: every side, 100 lb/in^2
    ASSERT_TRUE(v1.structure->kv[side].has_value());
    EXPECT_NEAR(*v1.structure->kv[side], 689475.7293168361, 1e-6);
  }
  ASSERT_TRUE(v1.structure->crash3[0].has_value());
  EXPECT_NEAR(v1.structure->crash3[0]->A, 62400, 1e-9);
  EXPECT_NEAR(v1.structure->crash3[0]->B, 230000, 1e-9);
  EXPECT_FALSE(v1.structure->crash3[1].has_value());
  EXPECT_NEAR(v1.structure->crash3[3]->A, 24600, 1e-9);
  EXPECT_DOUBLE_EQ(v1.structure->restitution.c0, Restitution::normal().c0);
  ASSERT_EQ(v1.controls.steer.times.size(), 2u);
  EXPECT_NEAR(v1.controls.steer.values[1], 12 * kDeg, 1e-12);  // stored in rad
  EXPECT_DOUBLE_EQ(v1.controls.steer.times[1], 0.4);
  for (const TimeTable& brake : v1.controls.brake) {
    ASSERT_EQ(brake.values.size(), 2u);
    EXPECT_DOUBLE_EQ(brake.values[1], 1.0);
    EXPECT_DOUBLE_EQ(brake.times[1], 0.2);
  }
  ASSERT_EQ(v1.changes.size(), 1u);
  EXPECT_DOUBLE_EQ(v1.changes[0].time, 0.35);
  EXPECT_DOUBLE_EQ(*v1.changes[0].friction_multiplier[1], 0.3);
  EXPECT_FALSE(v1.changes[0].friction_multiplier[0].has_value());
  EXPECT_NEAR(*v1.changes[0].cornering_stiffness[1], 7561.976745942849, 1e-6);

  const Vehicle& v2 = scenario.vehicles[1];
  EXPECT_DOUBLE_EQ(v2.yaw_inertia, 1200);
  EXPECT_NEAR(v2.geometry.length, 4.1148, 1e-12);  // 13.5 ft
  EXPECT_DOUBLE_EQ(v2.geometry.track_front, 1.3);
  EXPECT_DOUBLE_EQ(v2.geometry.track_rear, 1.28);
  EXPECT_FALSE(v2.structure.has_value());
  EXPECT_FALSE(v2.tires.cornering_stiffness[0].has_value());

  ASSERT_EQ(scenario.start.size(), 2u);
  EXPECT_NEAR(scenario.start[0].speed, 20 * kMph, 1e-12);
  EXPECT_DOUBLE_EQ(scenario.start[1].x, 3.4);
  EXPECT_DOUBLE_EQ(scenario.start[1].y, -2.6);
  EXPECT_NEAR(scenario.start[1].heading, 1.0472, 1e-4);  // 60 deg
  EXPECT_DOUBLE_EQ(scenario.start[1].yaw_rate, 0.0);

  EXPECT_DOUBLE_EQ(scenario.simulation.max_time, 10);
  EXPECT_DOUBLE_EQ(scenario.simulation.dt_collision, 0.001);
  EXPECT_DOUBLE_EQ(scenario.simulation.dt_separation, 0.005);
  EXPECT_DOUBLE_EQ(scenario.simulation.inter_vehicle_friction, 0.55);

  const Evidence& evidence = scenario.evidence;
  ASSERT_EQ(evidence.rest.size(), 1u);
  EXPECT_EQ(evidence.rest[0].vehicle, 0);
  EXPECT_EQ(evidence.rest[0].position, Vec2(18.3, 3.35));
  EXPECT_NEAR(*evidence.rest[0].heading, 15 * kDeg, 1e-12);
  EXPECT_NEAR(evidence.rest[0].sigma_heading, 5 * kDeg, 1e-12);
  ASSERT_EQ(evidence.positions.size(), 1u);
  EXPECT_EQ(evidence.positions[0].vehicle, 1);
  EXPECT_NEAR(*evidence.positions[0].heading, 120 * kDeg, 1e-12);
  ASSERT_EQ(evidence.marks.size(), 1u);
  EXPECT_EQ(evidence.marks[0].vehicle, 1);
  EXPECT_EQ(evidence.marks[0].wheel, static_cast<int>(Wheel::LR));
  EXPECT_EQ(evidence.marks[0].points.size(), 3u);
  ASSERT_EQ(evidence.crush.size(), 1u);
  const CrushEvidence& crush = evidence.crush[0];
  EXPECT_EQ(crush.side, Side::Front);
  EXPECT_DOUBLE_EQ(crush.width, 1.17);
  EXPECT_DOUBLE_EQ(crush.offset, 0.36);
  EXPECT_EQ(crush.depths.size(), 6u);
  EXPECT_EQ(crush.c1_end, CrushEnd::Left);
  EXPECT_NEAR(*crush.pdof, -30 * kDeg, 1e-12);
  ASSERT_EQ(crush.zone_stiffness.size(), 5u);
  EXPECT_NEAR(crush.zone_stiffness[0].A, 98000, 1e-9);
  EXPECT_NEAR(crush.zone_stiffness[0].B, 2000000, 1e-6);
  ASSERT_EQ(evidence.departure.size(), 2u);
  EXPECT_FALSE(evidence.departure[0].speed.has_value());
  EXPECT_NEAR(*evidence.departure[1].speed, 11 * kMph, 1e-12);
  EXPECT_NEAR(*evidence.departure[1].yaw_rate, -90 * kDeg, 1e-12);
  EXPECT_NEAR(evidence.departure[1].direction, 64 * kDeg, 1e-12);
  ASSERT_EQ(evidence.delta_v.size(), 1u);
  EXPECT_NEAR(evidence.delta_v[0].value, 12 * kMph, 1e-12);
  EXPECT_NEAR(evidence.delta_v[0].sigma, 1 * kMph, 1e-12);
  ASSERT_EQ(evidence.speed.size(), 1u);
  EXPECT_EQ(evidence.speed[0].vehicle, 1);
  EXPECT_NEAR(evidence.speed[0].sigma, 2 * kMph, 1e-12);

  const FitSpec& fit = result.case_file.fit;
  ASSERT_EQ(fit.unknowns.size(), 4u);
  EXPECT_EQ(fit.unknowns[0].name, "V1.speed");
  EXPECT_EQ(fit.unknowns[0].kind, UnknownKind::Speed);
  EXPECT_EQ(fit.unknowns[0].vehicle, 0);
  EXPECT_DOUBLE_EQ(*fit.unknowns[0].min, 0.0);
  EXPECT_NEAR(*fit.unknowns[0].max, 35.7632, 1e-12);
  EXPECT_EQ(fit.unknowns[1].vehicle, 1);
  EXPECT_EQ(fit.unknowns[2].kind, UnknownKind::Heading);
  EXPECT_NEAR(*fit.unknowns[2].within, 5 * kDeg, 1e-12);
  EXPECT_FALSE(fit.unknowns[2].min.has_value());
  EXPECT_EQ(fit.unknowns[3].kind, UnknownKind::X);
  EXPECT_DOUBLE_EQ(*fit.unknowns[3].within, 0.5);
  EXPECT_EQ(fit.optimizer, "auto");
  EXPECT_EQ(fit.starts, 16);
  EXPECT_EQ(fit.random_seed, 1u);
}

TEST(CaseReader, JsonVersionReadsIdentically) {
  const CaseReadResult yaml = read(kFullCase);
  CaseReadResult json = read_case_text(kFullCaseJson, "case.yaml");
  ASSERT_TRUE(yaml.ok()) << all_diagnostics(yaml);
  ASSERT_TRUE(json.ok()) << all_diagnostics(json);
  EXPECT_NE(json.case_file.sha256, yaml.case_file.sha256);
  json.case_file.sha256 = yaml.case_file.sha256;
  // The summary prints every field that was read.
  EXPECT_EQ(describe_case(json.case_file), describe_case(yaml.case_file));
  EXPECT_EQ(json.case_file.scenario.vehicles[0].mass, yaml.case_file.scenario.vehicles[0].mass);
  EXPECT_EQ(json.case_file.scenario.evidence.crush[0].depths,
            yaml.case_file.scenario.evidence.crush[0].depths);
}

TEST(CaseReader, JsonWithTabsAndErrorsPointsIntoTheJson) {
  const std::string text =
      "{\n\t\"format\": \"smacfit/1\",\n\t\"name\": \"json\",\n\t\"vehicles\": [{\"id\": \"V1\", "
      "\"mass\": -3, \"yaw_inertia\": 1, \"geometry\": {\"length\": 4, \"width\": 1.8, "
      "\"cg_to_front\": 2, \"wheelbase\": 2.5, \"cg_to_front_axle\": 1.2, \"track\": 1.5}}],\n"
      "\t\"start\": {\"V1\": {}}\n}\n";
  const CaseReadResult result = read(text);
  expect_only_diagnostic(result, "vehicles[0].mass", position_of(text, "-3"),
                         "must be > 0 kg, got -3");
}

TEST(CaseReader, ExtensionKeysAreIgnoredAnywhere) {
  const std::string text = R"(format: smacfit/1
name: with extensions
x-author: somebody
vehicles:
  - id: V1
    x-source: EDC sample data
    mass: 1500
    yaw_inertia: 2500
    geometry: {length: 4.5, width: 1.8, cg_to_front: 2.2, wheelbase: 2.7, cg_to_front_axle: 1.2,
               track: 1.5, x-measured: false}
    tires:
      friction_multiplier: {LF: 0.9, x-why: worn}
start:
  V1: {speed: 10, x-note: guess}
  x-V9: {speed: 3}
evidence:
  rest:
    - {vehicle: V1, x: 10, y: 0, x-photo: 12}
x-anything: {deeply: [nested, 1]}
)";
  const CaseReadResult result = read(text);
  ASSERT_TRUE(result.ok()) << all_diagnostics(result);
  EXPECT_DOUBLE_EQ(result.case_file.scenario.vehicles[0].tires.friction_multiplier[0], 0.9);
  EXPECT_EQ(result.case_file.scenario.evidence.rest.size(), 1u);
}

TEST(CaseReader, DefaultsWhenOptionalSectionsAreAbsent) {
  const std::string text = kMinimal + R"(evidence:
  rest:
    - {vehicle: V1, x: 10, y: 0}
  marks:
    - {vehicle: V1, wheel: CG, points: [[0, 0], [1, 0]]}
  crush:
    - {vehicle: V1, side: right, width: 1.0, depths: [0.1, 0.2]}
  departure:
    - {vehicle: V1, direction: 10}
  delta_v:
    - {vehicle: V1, value: 5}
  speed:
    - {vehicle: V1, value: 9}
)";
  const CaseReadResult result = read(text);
  ASSERT_TRUE(result.ok()) << all_diagnostics(result);
  const Scenario& scenario = result.case_file.scenario;
  EXPECT_DOUBLE_EQ(scenario.surface.friction, 0.75);
  EXPECT_DOUBLE_EQ(scenario.surface.speed_decrement, 0.0);
  EXPECT_TRUE(scenario.surface.zones.empty());
  EXPECT_TRUE(scenario.notes.empty());

  const Vehicle& vehicle = scenario.vehicles[0];
  EXPECT_FALSE(vehicle.structure.has_value());
  EXPECT_TRUE(vehicle.controls.steer.empty());
  EXPECT_TRUE(vehicle.changes.empty());
  EXPECT_DOUBLE_EQ(vehicle.tires.rolling_resistance, 0.01);
  for (int wheel = 0; wheel < kWheelCount; ++wheel) {
    EXPECT_FALSE(vehicle.tires.cornering_stiffness[wheel].has_value());
    EXPECT_DOUBLE_EQ(vehicle.tires.friction_multiplier[wheel], 1.0);
    EXPECT_TRUE(vehicle.controls.brake[wheel].empty());
  }
  const StartState& start = scenario.start[0];
  EXPECT_DOUBLE_EQ(start.speed, 10);
  EXPECT_DOUBLE_EQ(start.x, 0);
  EXPECT_DOUBLE_EQ(start.heading, 0);
  EXPECT_DOUBLE_EQ(start.sideslip, 0);
  EXPECT_DOUBLE_EQ(start.yaw_rate, 0);

  const SimulationSettings defaults;
  EXPECT_DOUBLE_EQ(scenario.simulation.max_time, defaults.max_time);
  EXPECT_DOUBLE_EQ(scenario.simulation.dt_trajectory, defaults.dt_trajectory);
  EXPECT_DOUBLE_EQ(scenario.simulation.inter_vehicle_friction, 0.55);

  // Sigma defaults of the case format.
  const Evidence& evidence = scenario.evidence;
  EXPECT_DOUBLE_EQ(evidence.rest[0].sigma_position, 0.3);
  EXPECT_NEAR(evidence.rest[0].sigma_heading, 5 * kDeg, 1e-15);
  EXPECT_FALSE(evidence.rest[0].heading.has_value());
  EXPECT_EQ(evidence.marks[0].wheel, -1);
  EXPECT_DOUBLE_EQ(evidence.marks[0].sigma, 0.2);
  EXPECT_DOUBLE_EQ(evidence.crush[0].sigma, 0.05);
  EXPECT_DOUBLE_EQ(evidence.crush[0].offset, 0.0);
  EXPECT_FALSE(evidence.crush[0].pdof.has_value());
  EXPECT_TRUE(evidence.crush[0].zone_stiffness.empty());
  // No c1_end: the field convention, C1 at the rear end of a side (a front or rear: the left).
  EXPECT_FALSE(evidence.crush[0].c1_end.has_value());
  EXPECT_EQ(evidence.crush[0].c1(), CrushEnd::Rear);
  EXPECT_NEAR(evidence.departure[0].sigma_direction, 5 * kDeg, 1e-15);
  EXPECT_DOUBLE_EQ(evidence.departure[0].sigma_speed, 1.5);
  EXPECT_NEAR(evidence.departure[0].sigma_yaw_rate, 30 * kDeg, 1e-15);
  EXPECT_DOUBLE_EQ(evidence.delta_v[0].sigma, 1.5);
  EXPECT_DOUBLE_EQ(evidence.speed[0].sigma, 1.5);

  const FitSpec& fit = result.case_file.fit;
  EXPECT_TRUE(fit.unknowns.empty());
  EXPECT_EQ(fit.optimizer, "auto");
  EXPECT_EQ(fit.starts, 16);
  EXPECT_EQ(fit.random_seed, 1u);
}

TEST(CaseReader, ProjectExtensions) {
  const std::string text = R"(format: smacfit/1
name: extensions
surface: {friction: 0.8, friction_decrement: "0.003 s/ft"}
vehicles:
  - id: V1
    mass: 1500
    yaw_inertia: "1500 lb ft s^2"
    geometry: {length: 4.5, width: 1.8, cg_to_front: 2.2, wheelbase: 2.7, cg_to_front_axle: 1.2,
               track: 1.5}
    tires: {rolling_resistance: 0.015}
start:
  V1: {speed: 10}
simulation:
  rest: {speed: "0.1 mph", yaw_rate: 2}
  separation_window: 300 ms
)";
  const CaseReadResult result = read(text);
  ASSERT_TRUE(result.ok()) << all_diagnostics(result);
  const Scenario& scenario = result.case_file.scenario;
  EXPECT_NEAR(scenario.surface.speed_decrement, 0.003 / 0.3048, 1e-15);
  EXPECT_NEAR(scenario.vehicles[0].yaw_inertia, 1500 * 1.3558179483314003, 1e-9);
  EXPECT_DOUBLE_EQ(scenario.vehicles[0].tires.rolling_resistance, 0.015);
  EXPECT_NEAR(scenario.simulation.rest_speed, 0.1 * kMph, 1e-15);
  EXPECT_NEAR(scenario.simulation.rest_yaw_rate, 2 * kDeg, 1e-15);
  EXPECT_NEAR(scenario.simulation.separation_window, 0.3, 1e-15);
}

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

TEST(CaseReader, FitUnknownKindsAndUnits) {
  const std::string text = kMinimal + R"(fit:
  unknowns:
    - {name: V1.yaw_rate, within: 10}
    - {name: V1.sideslip, min: -5, max: "0.1 rad"}
    - {name: V1.y, within: "20 in"}
    - {name: V1.brake, min: 0.5, max: 1.2}
    - {name: surface.friction, min: 0.5, max: 0.9}
    - {name: inter_vehicle_friction, within: 0.2}
  optimizer: LN_BOBYQA
  starts: 4
  random_seed: 12345678901
)";
  const CaseReadResult result = read(text);
  ASSERT_TRUE(result.ok()) << all_diagnostics(result);
  const auto& unknowns = result.case_file.fit.unknowns;
  ASSERT_EQ(unknowns.size(), 6u);
  EXPECT_EQ(unknowns[0].kind, UnknownKind::YawRate);
  EXPECT_NEAR(*unknowns[0].within, 10 * kDeg, 1e-15);
  EXPECT_NEAR(*unknowns[1].min, -5 * kDeg, 1e-15);
  EXPECT_DOUBLE_EQ(*unknowns[1].max, 0.1);
  EXPECT_NEAR(*unknowns[2].within, 0.508, 1e-15);
  EXPECT_EQ(unknowns[3].kind, UnknownKind::BrakeScale);
  EXPECT_EQ(unknowns[3].vehicle, 0);
  EXPECT_EQ(unknowns[4].kind, UnknownKind::SurfaceFriction);
  EXPECT_EQ(unknowns[4].vehicle, -1);
  EXPECT_EQ(unknowns[5].kind, UnknownKind::InterVehicleFriction);
  EXPECT_EQ(result.case_file.fit.optimizer, "LN_BOBYQA");
  EXPECT_EQ(result.case_file.fit.starts, 4);
  EXPECT_EQ(result.case_file.fit.random_seed, 12345678901u);
}

TEST(CaseReader, Sha256OfTheBytes) {
  // sha256 of "format: smacfit/1\n", computed independently (Python hashlib).
  const CaseReadResult result = read("format: smacfit/1\n");
  EXPECT_EQ(result.case_file.sha256,
            "0d37d4bf18c0e3bdfe86f296b98670657c95e669a1fe6138bcb37e9ce5c086eb");
}

TEST(CaseReader, MissingFileIsAClearError) {
  const CaseReadResult result = read_case_file("/nonexistent-dir/no-such-case.yaml");
  EXPECT_FALSE(result.ok());
  ASSERT_EQ(result.diagnostics.size(), 1u);
  const std::string text = result.diagnostics[0].to_string();
  EXPECT_EQ(text.rfind("/nonexistent-dir/no-such-case.yaml: ", 0), 0u) << text;
  EXPECT_NE(text.find("cannot open"), std::string::npos) << text;
  EXPECT_NE(text.find("No such file"), std::string::npos) << text;
}

TEST(CaseReader, EmptyTextIsAnError) {
  const CaseReadResult result = read("");
  ASSERT_EQ(result.diagnostics.size(), 1u);
  EXPECT_NE(result.diagnostics[0].message.find("empty"), std::string::npos);
}

TEST(CaseReader, SummaryNamesEveryQuantityWithItsUnit) {
  const CaseReadResult result = read(kFullCase);
  ASSERT_TRUE(result.ok()) << all_diagnostics(result);
  const std::string summary = describe_case(result.case_file);
  for (const char* part : {"Case: RICSAC-like 60 degree front-to-side",
                           "grass shoulder",
                           "half plane right",
                           "mass 2096.05 kg",
                           "yaw inertia 5054 kg m^2",
                           "CG to rear 2.9 m",
                           "b (CG to rear axle) 1.6 m",
                           "LF 38254.7 N/rad",
                           "RR 0.6",
                           "kv 689476 N/m^2",
                           "CRASH3 A 62400 N/m, B 230000 N/m^2",
                           "0.4 s: 12 deg",
                           "all wheels: 0 s: 0, 0.2 s: 1",
                           "change at 0.35 s: RF friction multiplier 0.3",
                           "heading 60 deg",
                           "speed 8.9408 m/s",
                           "max time 10 s",
                           "rest V1: (18.3, 3.35) m, heading 15 deg",
                           "mark V2 LR",
                           "crush V1 front",
                           "PDOF -30 deg",
                           "departure V2: direction 64 deg",
                           "yaw rate -90 deg/s",
                           "delta-V V1: 5.36448 m/s",
                           "unknown V1.speed: min 0 m/s, max 35.7632 m/s",
                           "unknown V1.heading: within +-5 deg",
                           "optimizer auto, 16 starts"}) {
    EXPECT_NE(summary.find(part), std::string::npos) << "'" << part << "' not in:\n" << summary;
  }
  // V2 has no cornering stiffness given: the model's default applies.
  EXPECT_NE(summary.find("cornering stiffness: LF default"), std::string::npos) << summary;
}

TEST(FitSpec, UnknownNames) {
  std::string vehicle;
  EXPECT_EQ(parse_unknown_name("V1.speed", &vehicle), UnknownKind::Speed);
  EXPECT_EQ(vehicle, "V1");
  EXPECT_EQ(parse_unknown_name("car.2.yaw_rate", &vehicle), UnknownKind::YawRate);
  EXPECT_EQ(vehicle, "car.2");
  EXPECT_EQ(parse_unknown_name("V2.brake", &vehicle), UnknownKind::BrakeScale);
  EXPECT_EQ(parse_unknown_name("surface.friction", &vehicle), UnknownKind::SurfaceFriction);
  EXPECT_EQ(vehicle, "");
  EXPECT_EQ(parse_unknown_name("inter_vehicle_friction", nullptr),
            UnknownKind::InterVehicleFriction);
  EXPECT_FALSE(parse_unknown_name("V1.sped", &vehicle).has_value());
  EXPECT_FALSE(parse_unknown_name(".speed", &vehicle).has_value());
  EXPECT_FALSE(parse_unknown_name("speed", &vehicle).has_value());
  EXPECT_EQ(unknown_dimension(UnknownKind::Speed), Dimension::Speed);
  EXPECT_EQ(unknown_dimension(UnknownKind::Heading), Dimension::Angle);
  EXPECT_EQ(unknown_dimension(UnknownKind::Sideslip), Dimension::Angle);
  EXPECT_EQ(unknown_dimension(UnknownKind::X), Dimension::Length);
  EXPECT_EQ(unknown_dimension(UnknownKind::Y), Dimension::Length);
  EXPECT_EQ(unknown_dimension(UnknownKind::YawRate), Dimension::AngularRate);
  EXPECT_EQ(unknown_dimension(UnknownKind::BrakeScale), Dimension::Dimensionless);
  EXPECT_EQ(unknown_dimension(UnknownKind::SurfaceFriction), Dimension::Dimensionless);
  EXPECT_EQ(unknown_dimension(UnknownKind::InterVehicleFriction), Dimension::Dimensionless);
}

TEST(Diagnostic, ToStringFormats) {
  Diagnostic diagnostic{"case.yaml", 14, 9, "vehicles[0].mass", "must be > 0 kg, got -5"};
  EXPECT_EQ(diagnostic.to_string(), "case.yaml:14:9: vehicles[0].mass: must be > 0 kg, got -5");
  diagnostic.line = 0;
  diagnostic.column = 0;
  EXPECT_EQ(diagnostic.to_string(), "case.yaml: vehicles[0].mass: must be > 0 kg, got -5");
  diagnostic.field.clear();
  EXPECT_EQ(diagnostic.to_string(), "case.yaml: must be > 0 kg, got -5");
}

// ---- One test per class of error -----------------------------------------------------------

TEST(CaseReaderErrors, YamlSyntaxErrorHasParserPosition) {
  const std::string text = R"(format: smacfit/1
name: bad
vehicles:
  - id: V1
    mass: [1500, 2
start: {}
)";
  const CaseReadResult result = read(text);
  ASSERT_EQ(result.diagnostics.size(), 1u) << all_diagnostics(result);
  const Diagnostic& diagnostic = result.diagnostics[0];
  EXPECT_FALSE(result.ok());
  EXPECT_EQ(diagnostic.field, "");
  EXPECT_NE(diagnostic.message.find("YAML syntax error"), std::string::npos);
  EXPECT_EQ(diagnostic.line, 6) << diagnostic.to_string();
  EXPECT_EQ(diagnostic.column, 6) << diagnostic.to_string();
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

TEST(CaseReaderErrors, UnknownField) {
  std::string text = kMinimal;
  text.replace(text.find("    yaw_inertia"), 0, "    descripton: typo\n");
  const CaseReadResult result = read(text);
  expect_only_diagnostic(result, "vehicles[0].descripton", {6, 5},
                         "unknown field 'descripton' (did you mean 'description'?)");
}

TEST(CaseReaderErrors, UnknownTopLevelField) {
  const std::string text = kMinimal + "evidense: {}\n";
  const CaseReadResult result = read(text);
  expect_only_diagnostic(result, "evidense", {16, 1}, "did you mean 'evidence'");
}

TEST(CaseReaderErrors, DuplicateKey) {
  std::string text = kMinimal;
  text.replace(text.find("    yaw_inertia"), 0, "    mass: 1600\n");
  const CaseReadResult result = read(text);
  expect_only_diagnostic(result, "vehicles[0].mass", {6, 5}, "duplicate key 'mass'");
  // The first occurrence is the one kept.
}

TEST(CaseReaderErrors, WrongUnitForTheField) {
  std::string text = kMinimal;
  text.replace(text.find("mass: 1500"), 10, "mass: 35 mph");
  const CaseReadResult result = read(text);
  expect_only_diagnostic(result, "vehicles[0].mass", {5, 11}, "mass (kg)");
  const std::string& message = result.diagnostics[0].message;
  EXPECT_NE(message.find("'mph'"), std::string::npos) << message;
  EXPECT_NE(message.find("kg, g, lb"), std::string::npos) << message;
}

TEST(CaseReaderErrors, UnitOnADimensionlessField) {
  const std::string text = kMinimal + "surface: {friction: 0.7 m}\n";
  const CaseReadResult result = read(text);
  expect_only_diagnostic(result, "surface.friction", position_of(text, "0.7 m"), "dimensionless");
}

TEST(CaseReaderErrors, WrongType) {
  std::string text = kMinimal;
  text.replace(text.find("width: 1.8"), 10, "width: {value: 1.8}");
  const CaseReadResult result = read(text);
  expect_only_diagnostic(result, "vehicles[0].geometry.width", {9, 14}, "got a map");
  EXPECT_NE(result.diagnostics[0].message.find("length (m)"), std::string::npos);
}

TEST(CaseReaderErrors, WrongTypeForASection) {
  const std::string text = kMinimal + "evidence: [1, 2]\n";
  const CaseReadResult result = read(text);
  expect_only_diagnostic(result, "evidence", {16, 11}, "expected a map");
}

TEST(CaseReaderErrors, MissingRequiredFieldPointsAtTheParentMap) {
  std::string text = kMinimal;
  text.erase(text.find("    yaw_inertia: 2500\n"), 22);
  const CaseReadResult result = read(text);
  expect_only_diagnostic(result, "vehicles[0].yaw_inertia", {4, 5}, "required field is missing");
}

TEST(CaseReaderErrors, MissingTopLevelSections) {
  const CaseReadResult result = read("format: smacfit/1\n");
  EXPECT_EQ(result.diagnostics.size(), 3u) << all_diagnostics(result);
  expect_diagnostic(result, "name", {1, 1}, "required field is missing");
  expect_diagnostic(result, "vehicles", {1, 1}, "required field is missing");
  expect_diagnostic(result, "start", {1, 1}, "required field is missing");
}

TEST(CaseReaderErrors, WrongFormatVersion) {
  std::string text = kMinimal;
  text.replace(0, 17, "format: smacfit/2");
  const CaseReadResult result = read(text);
  expect_only_diagnostic(result, "format", {1, 9}, "must be \"smacfit/1\", got \"smacfit/2\"");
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

TEST(CaseReaderErrors, VehicleIdUsedButNotDefined) {
  const std::string text = kMinimal + R"(evidence:
  rest:
    - {vehicle: V2, x: 18.3, y: 3.35}
  delta_v:
    - {vehicle: V9, value: 5}
)";
  const CaseReadResult result = read(text);
  EXPECT_EQ(result.diagnostics.size(), 2u) << all_diagnostics(result);
  expect_diagnostic(result, "evidence.rest[0].vehicle", position_of(text, "V2"),
                    "no vehicle 'V2' in vehicles (defined: V1)");
  expect_diagnostic(result, "evidence.delta_v[0].vehicle", position_of(text, "V9"),
                    "no vehicle 'V9'");
  // Kept, of no vehicle, so that the items keep the file's indices.
  ASSERT_EQ(result.case_file.scenario.evidence.rest.size(), 1u);
  EXPECT_EQ(result.case_file.scenario.evidence.rest[0].vehicle, -1);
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

TEST(CaseReaderErrors, CrushDepthsTooFewOrNegative) {
  const std::string text = kMinimal + R"(evidence:
  crush:
    - {vehicle: V1, side: front, width: 1.0, depths: [0.1]}
    - {vehicle: V1, side: front, width: 1.0, depths: [0.1, -0.02, 0.3]}
)";
  const CaseReadResult result = read(text);
  EXPECT_EQ(result.diagnostics.size(), 2u) << all_diagnostics(result);
  expect_diagnostic(result, "evidence.crush[0].depths", position_of(text, "[0.1]"),
                    "needs at least 2 depths (C1..Cn), got 1");
  expect_diagnostic(result, "evidence.crush[1].depths[1]", position_of(text, "-0.02"),
                    "must be >= 0 m, got -0.02");
}

// c1_end: left or right for a front or rear profile, rear or front for a side; the default is
// the field convention (C1 at the left end of a front AND a rear, at the rear end of a side).
TEST(CaseReader, CrushC1EndIsReadPerSide) {
  const std::string text = kMinimal + R"(evidence:
  crush:
    - {vehicle: V1, side: rear, width: 1.0, depths: [0.1, 0.2]}
    - {vehicle: V1, side: rear, width: 1.0, depths: [0.1, 0.2], c1_end: right}
    - {vehicle: V1, side: front, width: 1.0, depths: [0.1, 0.2], c1_end: left}
    - {vehicle: V1, side: left, width: 1.0, depths: [0.1, 0.2], c1_end: front}
    - {vehicle: V1, side: right, width: 1.0, depths: [0.1, 0.2], c1_end: rear}
)";
  const CaseReadResult result = read(text);
  ASSERT_TRUE(result.ok()) << all_diagnostics(result);
  const std::vector<CrushEvidence>& crush = result.case_file.scenario.evidence.crush;
  ASSERT_EQ(crush.size(), 5u);
  EXPECT_FALSE(crush[0].c1_end.has_value());
  EXPECT_EQ(crush[0].c1(), CrushEnd::Left);
  EXPECT_EQ(crush[1].c1(), CrushEnd::Right);
  EXPECT_EQ(crush[2].c1(), CrushEnd::Left);
  EXPECT_EQ(crush[3].c1(), CrushEnd::Front);
  EXPECT_EQ(crush[4].c1(), CrushEnd::Rear);
  // `check` says where C1 lies, and whether the case said so.
  const std::string summary = describe_case(result.case_file);
  EXPECT_NE(summary.find("crush V1 rear: width 1 m, offset 0 m, depths 0.1, 0.2 m, C1 at the left "
                         "end (the default)"),
            std::string::npos)
      << summary;
  EXPECT_NE(summary.find("depths 0.1, 0.2 m, C1 at the right end (sigma"), std::string::npos)
      << summary;
}

TEST(CaseReaderErrors, CrushC1EndMustBeAnEndOfTheSide) {
  const std::string text = kMinimal + R"(evidence:
  crush:
    - {vehicle: V1, side: rear, width: 1.0, depths: [0.1, 0.2], c1_end: front}
    - {vehicle: V1, side: left, width: 1.0, depths: [0.1, 0.2], c1_end: right}
    - {vehicle: V1, side: front, width: 1.0, depths: [0.1, 0.2], c1_end: middle}
)";
  const CaseReadResult result = read(text);
  EXPECT_EQ(result.diagnostics.size(), 3u) << all_diagnostics(result);
  expect_diagnostic(result, "evidence.crush[0].c1_end", position_of(text, "front}"),
                    "'front' is not an end of the rear; expected left or right for a rear profile");
  expect_diagnostic(result, "evidence.crush[1].c1_end", position_of(text, "right}"),
                    "'right' is not an end of the left; expected rear or front for a left profile");
  expect_diagnostic(result, "evidence.crush[2].c1_end", position_of(text, "middle"),
                    "unknown end 'middle'; expected left or right for a front profile");
}

TEST(CaseReaderErrors, CrushWidthMustBePositive) {
  const std::string text = kMinimal + R"(evidence:
  crush:
    - {vehicle: V1, side: front, width: -1.0, depths: [0.1, 0.2]}
)";
  const CaseReadResult result = read(text);
  expect_only_diagnostic(result, "evidence.crush[0].width", position_of(text, "-1.0"),
                         "must be > 0 m, got -1.0");
}

TEST(CaseReaderErrors, ZoneStiffnessCountMustBeDepthsMinusOne) {
  const std::string text = kMinimal + R"(evidence:
  crush:
    - vehicle: V1
      side: front
      width: 1.0
      depths: [0.1, 0.2, 0.3]
      stiffness: [{A: "980 N/cm", B: "200 N/cm^2"}]
)";
  const CaseReadResult result = read(text);
  expect_only_diagnostic(result, "evidence.crush[0].stiffness", position_of(text, "[{A"),
                         "needs 2 entries (one per zone between the 3 depths), got 1");
}

TEST(CaseReaderErrors, SigmaMustBePositive) {
  const std::string text = kMinimal + R"(evidence:
  rest:
    - {vehicle: V1, x: 1, y: 2, sigma: {position: 0, heading: 5}}
  marks:
    - {vehicle: V1, wheel: RF, points: [[0, 0]], sigma: -0.2}
  departure:
    - {vehicle: V1, direction: 10, sigma: {speed: "0 mph"}}
  speed:
    - {vehicle: V1, value: 10, sigma: "-1 mph"}
)";
  const CaseReadResult result = read(text);
  EXPECT_EQ(result.diagnostics.size(), 4u) << all_diagnostics(result);
  expect_diagnostic(result, "evidence.rest[0].sigma.position", position_of(text, "0, heading"),
                    "must be > 0 m, got 0");
  expect_diagnostic(result, "evidence.marks[0].sigma", position_of(text, "-0.2"),
                    "must be > 0 m, got -0.2");
  expect_diagnostic(result, "evidence.departure[0].sigma.speed", position_of(text, "\"0 mph"),
                    "must be > 0 m/s, got 0 mph");
  expect_diagnostic(result, "evidence.speed[0].sigma", position_of(text, "\"-1 mph"),
                    "must be > 0 m/s, got -1 mph");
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

TEST(CaseReaderErrors, UnknownFitParameterName) {
  const std::string text = kMinimal + R"(fit:
  unknowns:
    - {name: V1.sped, min: 0, max: 30}
)";
  const CaseReadResult result = read(text);
  expect_only_diagnostic(result, "fit.unknowns[0].name", position_of(text, "V1.sped"),
                         "unknown fit parameter 'V1.sped'");
}

// A rest or position item of a trailer needs a vehicle with a trailer.
TEST(CaseReaderErrors, TrailerRestWithoutATrailer) {
  const std::string text = kMinimal + R"(evidence:
  rest:
    - {vehicle: V1, trailer: true, x: 10, y: 1}
)";
  const CaseReadResult result = read(text);
  expect_only_diagnostic(result, "evidence.rest[0].trailer", position_of(text, "true"),
                         "vehicle V1 has no trailer");
}

// The articulation unknowns belong to a vehicle with a trailer.
TEST(CaseReaderErrors, ArticulationUnknownWithoutATrailer) {
  const std::string text = kMinimal + R"(fit:
  unknowns:
    - {name: V1.articulation, within: 5}
)";
  const CaseReadResult result = read(text);
  expect_only_diagnostic(result, "fit.unknowns[0].name", position_of(text, "V1.articulation"),
                         "'V1.articulation' needs a vehicle with a trailer; V1 has none");
}

TEST(CaseReaderErrors, UnknownOptimizerName) {
  const std::string text = kMinimal + R"(fit:
  optimizer: simulated_annealing
)";
  const CaseReadResult result = read(text);
  expect_only_diagnostic(result, "fit.optimizer", position_of(text, "simulated_annealing"),
                         "unknown optimizer 'simulated_annealing'");
}

TEST(CaseReaderErrors, UncertainInputNeedsARange) {
  const std::string text = kMinimal + R"(fit:
  uncertain:
    - {name: surface.friction, min: 0.8, max: 0.6}
)";
  const CaseReadResult result = read(text);
  expect_only_diagnostic(result, "fit.uncertain[0].max", position_of(text, "0.6}"),
                         "must be > min (0.8)");
}

// Priors on unknowns and the model-uncertainty block (project extensions, fit/fit.md): units
// as the unknown's, a factor's prior in ln units, nuisance defaults switched off or fixed.
TEST(CaseReader, ReadsPriorsAndModelUncertainty) {
  std::string text = kMinimal;
  text.insert(text.find("start:"), "    structure: {kv: 7.0e5}\n");
  text += R"(fit:
  unknowns:
    - {name: V1.speed, min: 0, max: 40}
    - {name: V1.heading, prior: {sd: 2}}
    - {name: V1.x, within: 0.5, prior: {mean: 0.1, sd: "10 cm"}}
    - {name: V1.stiffness, prior: {mean: 1.2, sd: 0.1}}
  model_uncertainty:
    nuisance: none
    fixed: [restitution, V1.stiffness]
    crush_offset: "3 cm"
    crush_shape: 0.2
    impulse: 0.25
)";
  const CaseReadResult result = read(text);
  ASSERT_TRUE(result.diagnostics.empty()) << result.diagnostics.front().to_string();
  const FitSpec& fit = result.case_file.fit;
  ASSERT_EQ(fit.unknowns.size(), 4u);
  EXPECT_FALSE(fit.unknowns[0].prior.has_value());
  ASSERT_TRUE(fit.unknowns[1].prior.has_value());
  EXPECT_FALSE(fit.unknowns[1].prior->mean.has_value());
  EXPECT_NEAR(fit.unknowns[1].prior->sd, 2.0 * kDegToRad, 1e-15);
  EXPECT_NEAR(*fit.unknowns[2].prior->mean, 0.1, 1e-15);
  EXPECT_NEAR(fit.unknowns[2].prior->sd, 0.1, 1e-15);
  EXPECT_EQ(fit.unknowns[3].kind, UnknownKind::StiffnessScale);
  EXPECT_NEAR(*fit.unknowns[3].prior->mean, 1.2, 1e-15);
  EXPECT_FALSE(fit.model_uncertainty.automatic);
  EXPECT_EQ(fit.model_uncertainty.fixed, (std::vector<std::string>{"restitution", "V1.stiffness"}));
  EXPECT_NEAR(fit.model_uncertainty.crush_offset_sd, 0.03, 1e-15);
  EXPECT_NEAR(fit.model_uncertainty.crush_shape_fraction, 0.2, 1e-15);
  EXPECT_NEAR(fit.model_uncertainty.impulse_fraction, 0.25, 1e-15);
}

TEST(CaseReaderErrors, PriorNeedsAPositiveSd) {
  const std::string text = kMinimal + R"(fit:
  unknowns:
    - {name: V1.heading, prior: {mean: 3, sd: 0}}
)";
  const CaseReadResult result = read(text);
  expect_only_diagnostic(result, "fit.unknowns[0].prior.sd", after(text, "sd: "),
                         "must be > 0 deg, got 0");
}

TEST(CaseReaderErrors, StiffnessUnknownNeedsAStructure) {
  const std::string text = kMinimal + R"(fit:
  unknowns:
    - {name: V1.stiffness, prior: {sd: 0.2}}
)";
  const CaseReadResult result = read(text);
  expect_only_diagnostic(result, "fit.unknowns[0].name", position_of(text, "V1.stiffness"),
                         "needs a vehicle with a structure");
}

TEST(CaseReaderErrors, ModelUncertaintyRejectsUnknownNuisanceAndNegativeErrors) {
  const std::string text = kMinimal + R"(fit:
  model_uncertainty:
    nuisance: sometimes
    fixed: [V1.speed]
    crush_offset: -0.01
)";
  const CaseReadResult result = read(text);
  ASSERT_EQ(result.diagnostics.size(), 3u);
  EXPECT_EQ(result.diagnostics[0].field, "fit.model_uncertainty.nuisance");
  EXPECT_NE(result.diagnostics[0].message.find("expected auto or none"), std::string::npos);
  EXPECT_EQ(result.diagnostics[1].field, "fit.model_uncertainty.fixed[0]");
  EXPECT_NE(result.diagnostics[1].message.find("is not a nuisance parameter"), std::string::npos);
  EXPECT_EQ(result.diagnostics[2].field, "fit.model_uncertainty.crush_offset");
  EXPECT_NE(result.diagnostics[2].message.find("must be >= 0"), std::string::npos);
}

TEST(CaseReaderErrors, FitMinGreaterThanMax) {
  const std::string text = kMinimal + R"(fit:
  unknowns:
    - {name: V1.speed, min: "50 mph", max: 20}
)";
  const CaseReadResult result = read(text);
  expect_only_diagnostic(result, "fit.unknowns[0].min", position_of(text, "\"50 mph"),
                         "must be <= max (20 m/s), got 50 mph");
}

TEST(CaseReaderErrors, FitWithinMustBePositive) {
  const std::string text = kMinimal + R"(fit:
  unknowns:
    - {name: V1.heading, within: 0}
)";
  const CaseReadResult result = read(text);
  expect_only_diagnostic(result, "fit.unknowns[0].within", after(text, "within: "),
                         "must be > 0 deg, got 0");
}

TEST(CaseReaderErrors, FitUnknownForAVehicleNotInTheCase) {
  const std::string text = kMinimal + R"(fit:
  unknowns:
    - {name: V2.speed, min: 0, max: 30}
)";
  const CaseReadResult result = read(text);
  expect_only_diagnostic(result, "fit.unknowns[0].name", position_of(text, "V2.speed"),
                         "no vehicle 'V2' in vehicles");
}

TEST(CaseReaderErrors, FitDuplicateUnknownAndBadCounts) {
  const std::string text = kMinimal + R"(fit:
  unknowns:
    - {name: V1.speed, min: 0, max: 30}
    - {name: V1.speed, within: 2}
  starts: 0
  random_seed: -3
)";
  const CaseReadResult result = read(text);
  EXPECT_EQ(result.diagnostics.size(), 3u) << all_diagnostics(result);
  expect_diagnostic(result, "fit.unknowns[1].name", position_of(text, "V1.speed", 2),
                    "already listed as fit.unknowns[0]");
  expect_diagnostic(result, "fit.starts", after(text, "starts: "), "must be >= 1, got 0");
  expect_diagnostic(result, "fit.random_seed", position_of(text, "-3"), "must be >= 0, got -3");
}

TEST(CaseReaderErrors, StartSpeedMustNotBeNegative) {
  std::string text = kMinimal;
  text.replace(text.find("{speed: 10}"), 11, "{speed: \"-10 mph\"}");
  const CaseReadResult result = read(text);
  expect_only_diagnostic(result, "start.V1.speed", position_of(text, "\"-10"),
                         "must be >= 0 m/s, got -10 mph");
}

TEST(CaseReaderErrors, AllProblemsAreReportedAtOnce) {
  const std::string text = R"(format: smacfit/1
name: three problems
vehicles:
  - id: V1
    mass: -5
    yaw_inertia: 2500
    colour: red
    geometry:
      length: 4.5
      width: 1.8
      cg_to_front: 2.2
      wheelbase: 2.7
      cg_to_front_axle: 1.2
      track: 1.5
start:
  V1: {speed: 30 kg}
)";
  const CaseReadResult result = read(text);
  ASSERT_EQ(result.diagnostics.size(), 3u) << all_diagnostics(result);
  EXPECT_FALSE(result.ok());
  // In document order.
  EXPECT_EQ(result.diagnostics[0].to_string(),
            "case.yaml:5:11: vehicles[0].mass: must be > 0 kg, got -5");
  EXPECT_EQ(result.diagnostics[1].field, "vehicles[0].colour");
  EXPECT_EQ(result.diagnostics[1].line, 7);
  EXPECT_EQ(result.diagnostics[1].column, 5);
  EXPECT_EQ(result.diagnostics[2].field, "start.V1.speed");
  EXPECT_EQ(result.diagnostics[2].line, 16);
  EXPECT_EQ(result.diagnostics[2].column, 15);
}

// ---- SMAC-87 extensions: steering, weight transfer, trailer, constraints ---------------------

// Every extension field, in customary units where it has them.
const std::string kArticulated = R"(format: smacfit/1
name: articulated
vehicles:
  - id: V1
    description: tractor
    mass: "18000 lb"
    yaw_inertia: 40000
    geometry:
      length: 6.0
      width: 2.5
      cg_to_front: 2.5
      wheelbase: 4.5
      cg_to_front_axle: 1.5
      track: 2.0
    steering:
      mode: from_contact
      inertia: "500 lb in s^2"
      friction_torque: "1000 lb in"
      max_angle: 30
      pneumatic_trail: "2 in"
    weight_transfer:
      arm: "10 in"
      frequency: 1.5 Hz
      damping_ratio: 0.4
    trailer:
      description: 48 ft van semitrailer
      mass: "30000 lb"
      yaw_inertia: "180000 lb ft s^2"
      geometry:
        length: "48 ft"
        width: 2.59
        cg_to_front: 7.0
        axle_x: -5.5
        track: 1.83
      hitch:
        x: -0.3
        trailer_x: "20 ft"
      tires:
        cornering_stiffness: "8000 lb/rad"
        friction_multiplier: {LT: 1.0, RT: 0.5}
      controls:
        brake: {all: [[0, 0], [0.2, 1]], RT: [[0, 0.5]]}
      articulation:
        friction: "2000 N m"
        stops: [60, "1.5 rad"]
        stop_moment: "1e6 lb ft"
        jackknife: 85
      structure:
        kv: "50 lb/in^2"
        restitution: plastic
  - id: V2
    mass: 1500
    yaw_inertia: 2500
    geometry: {length: 4.5, width: 1.8, cg_to_front: 2.2, wheelbase: 2.7, cg_to_front_axle: 1.2,
               track: 1.5}
    structure: {kv: 5e5}
    steering: {mode: free}
    weight_transfer: {enabled: false}
start:
  V1: {speed: "30 mph", articulation: 5, articulation_rate: -10}
  V2: {x: 10, y: -3, heading: 90}
constraints:
  - name: interlocked frame rails
    between: [V1, V2]
    point: [2.3, -0.75]
    start: 0.02
    duration: 100 ms
    linear: {stiffness: "5000 lb/in", damping: "20 lb s/in", max_impulse: "2000 lb s"}
    angular: {stiffness: "1e5 lb ft/rad", damping: "500 lb ft s/rad", max_impulse: "3000 lb ft s"}
  - between: [V2, ground]
    point: ["10 in", 0]
    start: contact
    duration: 0.2
    angular: {damping: 4000, max_impulse: 2500}
)";

// Replaces the first `old_text` in `text` with `new_text`.
void replace_once(std::string& text, const std::string& old_text, const std::string& new_text) {
  const std::size_t at = text.find(old_text);
  ASSERT_NE(at, std::string::npos) << "'" << old_text << "' not in the test text";
  text.replace(at, old_text.size(), new_text);
}

TEST(CaseReader, ReadsTheSmac87Extensions) {
  const CaseReadResult result = read(kArticulated);
  ASSERT_TRUE(result.ok()) << all_diagnostics(result);
  const Scenario& scenario = result.case_file.scenario;
  ASSERT_EQ(scenario.vehicles.size(), 2u);
  const Vehicle& v1 = scenario.vehicles[0];

  EXPECT_EQ(v1.steering.mode, SteeringSystem::Mode::FromContact);
  EXPECT_TRUE(v1.steering.active());
  EXPECT_NEAR(v1.steering.inertia, 56.49241451380834, 1e-12);           // 500 lb in s^2
  EXPECT_NEAR(v1.steering.friction_torque, 112.98482902761668, 1e-12);  // 1000 lb in
  EXPECT_NEAR(v1.steering.max_angle, 30 * kDeg, 1e-15);
  EXPECT_NEAR(v1.steering.pneumatic_trail, 0.0508, 1e-15);

  EXPECT_TRUE(v1.weight_transfer.enabled);
  EXPECT_NEAR(v1.weight_transfer.arm, 0.254, 1e-15);
  EXPECT_DOUBLE_EQ(v1.weight_transfer.frequency, 1.5);
  EXPECT_DOUBLE_EQ(v1.weight_transfer.damping_ratio, 0.4);

  ASSERT_TRUE(v1.trailer.has_value());
  const Trailer& trailer = *v1.trailer;
  EXPECT_EQ(trailer.description, "48 ft van semitrailer");
  EXPECT_NEAR(trailer.mass, 13607.7711, 1e-9);                 // 30000 lb
  EXPECT_NEAR(trailer.yaw_inertia, 244047.23069965208, 1e-6);  // 180000 lb ft s^2
  EXPECT_NEAR(trailer.length, 14.6304, 1e-12);                 // 48 ft
  EXPECT_DOUBLE_EQ(trailer.width, 2.59);
  EXPECT_DOUBLE_EQ(trailer.cg_to_front, 7.0);
  EXPECT_DOUBLE_EQ(trailer.axle_x, -5.5);
  EXPECT_DOUBLE_EQ(trailer.track, 1.83);
  EXPECT_DOUBLE_EQ(trailer.tractor_hitch_x, -0.3);
  EXPECT_NEAR(trailer.hitch_x, 6.096, 1e-12);        // 20 ft
  for (std::size_t wheel = 0; wheel < 2; ++wheel) {  // one value: both wheels, 8000 lb/rad
    ASSERT_TRUE(trailer.cornering_stiffness[wheel].has_value());
    EXPECT_NEAR(*trailer.cornering_stiffness[wheel], 35585.772922084, 1e-6);
  }
  EXPECT_DOUBLE_EQ(trailer.friction_multiplier[0], 1.0);
  EXPECT_DOUBLE_EQ(trailer.friction_multiplier[1], 0.5);
  EXPECT_EQ(trailer.brake[0].values, (std::vector<double>{0, 1}));  // all
  EXPECT_EQ(trailer.brake[0].times, (std::vector<double>{0, 0.2}));
  EXPECT_EQ(trailer.brake[1].values, std::vector<double>{0.5});  // RT overrides all
  EXPECT_DOUBLE_EQ(trailer.articulation_friction, 2000);
  EXPECT_NEAR(trailer.stop_start, 60 * kDeg, 1e-15);
  EXPECT_DOUBLE_EQ(trailer.stop_end, 1.5);
  EXPECT_NEAR(trailer.stop_moment, 1355817.9483314003, 1e-6);  // 1e6 lb ft
  EXPECT_NEAR(trailer.jackknife_angle, 85 * kDeg, 1e-15);
  ASSERT_TRUE(trailer.structure.has_value());
  EXPECT_NEAR(*trailer.structure->kv[0], 344737.86465841805, 1e-6);  // 50 lb/in^2
  EXPECT_DOUBLE_EQ(trailer.structure->restitution.c0, Restitution::plastic().c0);

  // The second vehicle: a free steering with the defaults, the weight transfer switched off.
  const Vehicle& v2 = scenario.vehicles[1];
  const SteeringSystem defaults;
  EXPECT_EQ(v2.steering.mode, SteeringSystem::Mode::Free);
  EXPECT_DOUBLE_EQ(v2.steering.inertia, defaults.inertia);
  EXPECT_DOUBLE_EQ(v2.steering.friction_torque, defaults.friction_torque);
  EXPECT_DOUBLE_EQ(v2.steering.max_angle, defaults.max_angle);
  EXPECT_DOUBLE_EQ(v2.steering.pneumatic_trail, defaults.pneumatic_trail);
  EXPECT_FALSE(v2.weight_transfer.enabled);
  EXPECT_FALSE(v2.trailer.has_value());

  EXPECT_NEAR(scenario.start[0].articulation, 5 * kDeg, 1e-15);
  EXPECT_NEAR(scenario.start[0].articulation_rate, -10 * kDeg, 1e-15);
  EXPECT_DOUBLE_EQ(scenario.start[1].articulation, 0);

  ASSERT_EQ(scenario.constraints.size(), 2u);
  const ImpulsiveConstraint& rails = scenario.constraints[0];
  EXPECT_EQ(rails.name, "interlocked frame rails");
  EXPECT_EQ(rails.vehicle, 0);
  EXPECT_EQ(rails.other, 1);
  EXPECT_EQ(rails.point, Vec2(2.3, -0.75));
  ASSERT_TRUE(rails.start.has_value());
  EXPECT_DOUBLE_EQ(*rails.start, 0.02);
  EXPECT_NEAR(rails.duration, 0.1, 1e-15);
  EXPECT_NEAR(rails.stiffness, 875634.1762323818, 1e-6);            // 5000 lb/in
  EXPECT_NEAR(rails.damping, 3502.5367049295273, 1e-9);             // 20 lb s/in
  EXPECT_NEAR(rails.max_impulse, 8896.443230521, 1e-9);             // 2000 lb s
  EXPECT_NEAR(rails.angular_stiffness, 135581.79483314004, 1e-6);   // 1e5 lb ft/rad
  EXPECT_NEAR(rails.angular_damping, 677.9089741657002, 1e-9);      // 500 lb ft s/rad
  EXPECT_NEAR(rails.max_angular_impulse, 4067.453844994201, 1e-9);  // 3000 lb ft s
  const ImpulsiveConstraint& ground = scenario.constraints[1];
  EXPECT_EQ(ground.name, "constraint 2");
  EXPECT_EQ(ground.vehicle, 1);
  EXPECT_EQ(ground.other, -1);
  EXPECT_NEAR(ground.point.x(), 0.254, 1e-15);
  EXPECT_FALSE(ground.start.has_value());  // "contact"
  EXPECT_DOUBLE_EQ(ground.duration, 0.2);
  EXPECT_DOUBLE_EQ(ground.stiffness, 0);  // no linear part
  EXPECT_DOUBLE_EQ(ground.damping, 0);
  EXPECT_DOUBLE_EQ(ground.max_impulse, 0);
  EXPECT_DOUBLE_EQ(ground.angular_stiffness, 0);
  EXPECT_DOUBLE_EQ(ground.angular_damping, 4000);
  EXPECT_DOUBLE_EQ(ground.max_angular_impulse, 2500);
}

TEST(CaseReader, Smac87ExtensionsAreOffByDefault) {
  const CaseReadResult result = read(kMinimal);
  ASSERT_TRUE(result.ok()) << all_diagnostics(result);
  const Scenario& scenario = result.case_file.scenario;
  const Vehicle& vehicle = scenario.vehicles[0];
  EXPECT_EQ(vehicle.steering.mode, SteeringSystem::Mode::Off);
  EXPECT_FALSE(vehicle.weight_transfer.enabled);
  EXPECT_FALSE(vehicle.trailer.has_value());
  EXPECT_TRUE(scenario.constraints.empty());

  // A weight_transfer block enables it, with the model's defaults; a minimal trailer keeps
  // the defaults of its optional blocks.
  std::string text = kMinimal;
  // (A trailer light enough that its hitch load leaves V1's front axle on the road.)
  text.replace(text.find("start:"), 0, R"(    weight_transfer: {}
    trailer:
      mass: 2000
      yaw_inertia: 60000
      geometry: {length: 8, width: 2.4, cg_to_front: 4, axle_x: -3, track: 2}
      hitch: {x: -2.5, trailer_x: 3.5}
)");
  const CaseReadResult with_blocks = read(text);
  ASSERT_TRUE(with_blocks.ok()) << all_diagnostics(with_blocks);
  const Vehicle& v = with_blocks.case_file.scenario.vehicles[0];
  const WeightTransfer transfer_defaults;
  EXPECT_TRUE(v.weight_transfer.enabled);
  EXPECT_DOUBLE_EQ(v.weight_transfer.arm, transfer_defaults.arm);
  EXPECT_DOUBLE_EQ(v.weight_transfer.frequency, transfer_defaults.frequency);
  EXPECT_DOUBLE_EQ(v.weight_transfer.damping_ratio, transfer_defaults.damping_ratio);
  ASSERT_TRUE(v.trailer.has_value());
  const Trailer trailer_defaults;
  EXPECT_TRUE(v.trailer->description.empty());
  EXPECT_FALSE(v.trailer->cornering_stiffness[0].has_value());
  EXPECT_DOUBLE_EQ(v.trailer->friction_multiplier[1], 1.0);
  EXPECT_TRUE(v.trailer->brake[0].empty());
  EXPECT_DOUBLE_EQ(v.trailer->articulation_friction, trailer_defaults.articulation_friction);
  EXPECT_DOUBLE_EQ(v.trailer->stop_start, trailer_defaults.stop_start);
  EXPECT_DOUBLE_EQ(v.trailer->stop_end, trailer_defaults.stop_end);
  EXPECT_DOUBLE_EQ(v.trailer->stop_moment, trailer_defaults.stop_moment);
  EXPECT_DOUBLE_EQ(v.trailer->jackknife_angle, trailer_defaults.jackknife_angle);
  EXPECT_FALSE(v.trailer->structure.has_value());
}

// The model's rules (Scenario::validate, core/rules.cpp) decide the values the reader reads:
// a case whose fields all read is still refused, located at the field, when its hitch load
// would lift the towing vehicle's front axle off the road.
TEST(CaseReader, TheModelsRulesAreReportedAtTheirFieldWhenTheFileReads) {
  std::string text = kMinimal;
  text.replace(text.find("start:"), 0, R"(    trailer:
      mass: 5000
      yaw_inertia: 60000
      geometry: {length: 8, width: 2.4, cg_to_front: 4, axle_x: -3, track: 2}
      hitch: {x: -2.5, trailer_x: 3.5}
)");
  const CaseReadResult result = read(text);
  expect_only_diagnostic(result, "vehicles[0].trailer.hitch.x", position_of(text, "-2.5"),
                         "lifts an axle of the vehicle off the road (the front axle");
}

// Every problem at once: a file with a problem of the reader's own (a type) still has the
// model's rules applied to the rest of it, so that a range problem is listed beside it.
TEST(CaseReader, AReaderProblemAndARangeProblemAreListedTogether) {
  std::string text = kMinimal;
  replace_once(text, "mass: 1500", "mass: heavy");
  text.replace(text.find("start:"), 0, "    steering: {mode: free, max_angle: 95}\n");
  const CaseReadResult result = read(text);
  EXPECT_EQ(result.diagnostics.size(), 2u) << all_diagnostics(result);
  expect_diagnostic(result, "vehicles[0].mass", position_of(text, "heavy"),
                    "'heavy' does not start with a number");
  expect_diagnostic(result, "vehicles[0].steering.max_angle", position_of(text, "95"),
                    "must be > 0 deg and < 90 deg, got 95");
}

// A value the reader cannot read is not judged again by the rules (nor the values compared with
// it), and a value under one it cannot read (a block that is not a map) is not judged at all.
TEST(CaseReader, TheRulesDoNotRepeatWhatTheReaderSaid) {
  std::string text = kMinimal;
  text.replace(text.find("start:"), 0,
               "    steering: {mode: free, max_angle: wide}\n"
               "  - just a name\n");
  const CaseReadResult result = read(text);
  EXPECT_EQ(result.diagnostics.size(), 2u) << all_diagnostics(result);
  expect_diagnostic(result, "vehicles[0].steering.max_angle", position_of(text, "wide"),
                    "'wide' does not start with a number");
  expect_diagnostic(result, "vehicles[1]", position_of(text, "just a name"), "expected a vehicle");
}

// The reader puts the changes in time order; the rules' problems of a change are told at its
// place in the file, whatever its place in the model.
TEST(CaseReader, AProblemOfAReorderedChangeIsToldWhereTheFileHasIt) {
  std::string text = kMinimal;
  text.replace(text.find("start:"), 0,
               "    changes:\n"
               "      - {time: 2, tires: {rolling_resistance: 0.5}}\n"
               "      - {time: 1, tires: {rolling_resistance: 1.5}}\n");
  const CaseReadResult result = read(text);
  expect_only_diagnostic(result, "vehicles[0].changes[1].tires.rolling_resistance",
                         position_of(text, "1.5}"), "must be >= 0 and < 1, got 1.5");
  ASSERT_EQ(result.case_file.scenario.vehicles[0].changes.size(), 2u);
  EXPECT_DOUBLE_EQ(result.case_file.scenario.vehicles[0].changes[0].time, 1.0);
}

// An item with a problem of its own is kept (of no vehicle), so that the items after it keep
// their indices: the rules' problem of the second recorder is told at the second.
TEST(CaseReader, AnItemWithAProblemKeepsTheIndicesOfTheOthers) {
  std::string text = kMinimal + R"(evidence:
  edr:
    - {vehicle: V9, pre_crash: [[-1, 10, off]]}
    - {vehicle: V1, module: [3, 0], pre_crash: [[-1, 10, off]]}
)";
  const CaseReadResult result = read(text);
  EXPECT_EQ(result.diagnostics.size(), 2u) << all_diagnostics(result);
  expect_diagnostic(result, "evidence.edr[0].vehicle", position_of(text, "V9"), "no vehicle 'V9'");
  expect_diagnostic(result, "evidence.edr[1].module", position_of(text, "[3, 0]"),
                    "the module at (3 m, 0 m) from the CG lies outside V1's outline");
  ASSERT_EQ(result.case_file.scenario.evidence.edr.size(), 2u);
  EXPECT_EQ(result.case_file.scenario.evidence.edr[0].vehicle, -1);
}

// A value read for several wheels or sides (a group key, one value for all) breaks the rules
// of each; its problem is told once, at the key it was read from.
TEST(CaseReaderErrors, AValueForSeveralWheelsOrSidesIsToldOnceAtItsKey) {
  std::string text = kMinimal;
  text.replace(text.find("start:"), 0,
               "    tires: {cornering_stiffness: {front: 0, RR: 5000}}\n"
               "    structure: {kv: 0.5}\n"
               "    controls: {brake: {all: [[0, 0], [1, 1.5]], LF: [[0, 1]]}}\n");
  const CaseReadResult result = read(text);
  EXPECT_EQ(result.diagnostics.size(), 3u) << all_diagnostics(result);
  expect_diagnostic(result, "vehicles[0].tires.cornering_stiffness.front", after(text, "{front: "),
                    "must be > 0 N/rad, got 0");
  expect_diagnostic(result, "vehicles[0].structure.kv", after(text, "{kv: "),
                    "must be between 1 N/m^2 and 1e+10 N/m^2, got 0.5");
  expect_diagnostic(result, "vehicles[0].controls.brake.all[1][1]", position_of(text, "1.5]"),
                    "must be in [0, 1], got 1.5");

  std::string articulated = kArticulated;
  replace_once(articulated, "cornering_stiffness: \"8000 lb/rad\"", "cornering_stiffness: 0");
  const CaseReadResult trailer = read(articulated);
  expect_only_diagnostic(trailer, "vehicles[0].trailer.tires.cornering_stiffness",
                         after(articulated, "        cornering_stiffness: "),
                         "must be > 0 N/rad, got 0");
}

// A length the reader cannot read is not compared with the others: the wheelbase, the CG and
// the axles are judged alone.
TEST(CaseReaderErrors, AnUnreadLengthIsNotComparedWithTheOthers) {
  std::string text = kMinimal;
  replace_once(text, "length: 4.5", "length: long");
  replace_once(text, "wheelbase: 2.7", "wheelbase: 5");
  const CaseReadResult result = read(text);
  expect_only_diagnostic(result, "vehicles[0].geometry.length", position_of(text, "long"),
                         "'long' does not start with a number");
}

// A recorder's values, each at its field, quoted as written; a row the reader cannot read keeps
// the indices of the rows after it.
TEST(CaseReaderErrors, ARecordersRangesAtTheirFields) {
  const std::string text = kMinimal + R"(evidence:
  edr:
    - vehicle: V1
      time_zero: {min: 30 ms, max: 10 ms}
      sigma: {speed: 0}
      pre_crash: [[-1, 10, off], [oops], [0.5, -3, on, 1.5], [-2, 9, off]]
)";
  const CaseReadResult result = read(text);
  EXPECT_EQ(result.diagnostics.size(), 7u) << all_diagnostics(result);
  expect_diagnostic(result, "evidence.edr[0].time_zero.min", position_of(text, "30 ms"),
                    "must be <= max (0.01 s), got 30 ms");
  expect_diagnostic(result, "evidence.edr[0].sigma.speed", after(text, "sigma: {speed: "),
                    "must be > 0 m/s, got 0");
  expect_diagnostic(result, "evidence.edr[0].pre_crash[1]", position_of(text, "[oops]"),
                    "each row must be [t, speed, brake]");
  expect_diagnostic(result, "evidence.edr[0].pre_crash[2][0]", position_of(text, "0.5, -3"),
                    "must be <= 0 s (before time zero), got 0.5");
  expect_diagnostic(result, "evidence.edr[0].pre_crash[2][1]", position_of(text, "-3"),
                    "must be >= 0 m/s, got -3");
  expect_diagnostic(result, "evidence.edr[0].pre_crash[2][3]", position_of(text, "1.5]"),
                    "must be a fraction 0 .. 1 of full pedal, got 1.5");
  expect_diagnostic(result, "evidence.edr[0].pre_crash[3]", position_of(text, "[-2, 9"),
                    "times must not decrease: t = -2 s comes after t = -1 s");
}

// A fixed object never moves: a start that gives it a speed is refused, at its start entry.
TEST(CaseReaderErrors, AFixedObjectsStartHasNoSpeed) {
  std::string text = kMinimal;
  text.replace(text.find("start:"), 0,
               "  - id: wall\n    fixed: true\n    geometry: {length: 1, width: 4}\n");
  text += "  wall: {x: 30, speed: 5}\n";
  const CaseReadResult result = read(text);
  expect_only_diagnostic(result, "start.wall", position_of(text, "{x: 30"),
                         "vehicle 'wall' is a fixed object: its speed and yaw_rate must be 0");
}

TEST(CaseReader, TrailerWheelValuesAsAllOrPerWheel) {
  std::string text = kArticulated;
  replace_once(text, "cornering_stiffness: \"8000 lb/rad\"",
               "cornering_stiffness: {all: 30000, LT: \"100 N/deg\"}");
  replace_once(text, "friction_multiplier: {LT: 1.0, RT: 0.5}", "friction_multiplier: 0.8");
  const CaseReadResult result = read(text);
  ASSERT_TRUE(result.ok()) << all_diagnostics(result);
  const Trailer& trailer = *result.case_file.scenario.vehicles[0].trailer;
  EXPECT_NEAR(*trailer.cornering_stiffness[0], 100 / kDeg, 1e-9);
  EXPECT_DOUBLE_EQ(*trailer.cornering_stiffness[1], 30000);
  EXPECT_DOUBLE_EQ(trailer.friction_multiplier[0], 0.8);
  EXPECT_DOUBLE_EQ(trailer.friction_multiplier[1], 0.8);
}

TEST(CaseReader, SummaryShowsTheSmac87Extensions) {
  const CaseReadResult result = read(kArticulated);
  ASSERT_TRUE(result.ok()) << all_diagnostics(result);
  const std::string summary = describe_case(result.case_file);
  for (const char* part :
       {"steering: the steer table, free from the first contact (from_contact)",
        "inertia 56.4924 kg m^2, friction torque 112.985 N m, stops at +-30 deg, pneumatic trail "
        "0.0508 m",
        "steering: free from t = 0 (free)",
        "weight transfer (pitch): arm 0.254 m (CG above the collision force), natural frequency "
        "1.5 Hz, damping ratio 0.4",
        "trailer - 48 ft van semitrailer", "mass 13607.8 kg, yaw inertia 244047 kg m^2",
        "length 14.6304 m, width 2.59 m, CG to front 7 m, CG to rear 7.6304 m",
        "axle x -5.5 m, track 1.83 m",
        "hitch: x -0.3 m in the vehicle axes, 6.096 m in the trailer axes",
        // W2 = 13607.7711 kg * g = 133447 N; axle W2 * 6.096 / (6.096 + 5.5), hitch the rest.
        "static loads: trailer axle 70152.7 N, hitch 63293.9 N (of the trailer's weight 133447 N)",
        "cornering stiffness: LT 35585.8 N/rad, RT 35585.8 N/rad",
        "friction multiplier: LT 1, RT 0.5",
        "brake (fraction of available friction), LT: 0 s: 0, 0.2 s: 1",
        "brake (fraction of available friction), RT: 0 s: 0.5",
        "articulation: friction 2000 N m; stop moment from 0 at 60 deg to 1.35582e+06 N m at "
        "85.9437 deg; jackknife beyond 85 deg",
        "        front: kv 344738 N/m^2", "articulation 5 deg, articulation rate -10 deg/s",
        "Constraints:",
        "\"interlocked frame rails\": V1 to V2 at (2.3, -0.75) m in V1's axes, from 0.02 s for "
        "0.1 s",
        "linear: stiffness 875634 N/m, damping 3502.54 N s/m, releases beyond 8896.44 N s",
        "angular: stiffness 135582 N m/rad, damping 677.909 N m s/rad, releases beyond 4067.45 "
        "N m s",
        "\"constraint 2\": V2 to ground at (0.254, 0) m in V2's axes, from the first contact for "
        "0.2 s"}) {
    EXPECT_NE(summary.find(part), std::string::npos) << "'" << part << "' not in:\n" << summary;
  }
  // The second constraint has no linear part; V2 has no weight transfer (enabled: false).
  EXPECT_EQ(summary.find("linear:", summary.find("\"constraint 2\"")), std::string::npos)
      << summary;
  EXPECT_EQ(summary.find("weight transfer", summary.find("  V2")), std::string::npos) << summary;
}

// Replaces the first `old_text` of kArticulated with `new_text`.
std::string articulated_with(const std::string& old_text, const std::string& new_text) {
  std::string text = kArticulated;
  replace_once(text, old_text, new_text);
  return text;
}

TEST(CaseReaderErrors, ExtensionRequiredFieldsMissing) {
  std::string text = articulated_with("      mode: from_contact\n", "");
  replace_once(text, "      mass: \"30000 lb\"\n", "");
  replace_once(text, "        trailer_x: \"20 ft\"\n", "");
  replace_once(text, "        track: 1.83\n", "");
  replace_once(text, "    between: [V1, V2]\n", "");
  replace_once(text, "    point: [\"10 in\", 0]\n", "");
  replace_once(text, "    duration: 0.2\n", "");
  replace_once(text, ", max_impulse: \"2000 lb s\"", "");
  const CaseReadResult result = read(text);
  EXPECT_EQ(result.diagnostics.size(), 8u) << all_diagnostics(result);
  expect_diagnostic(result, "vehicles[0].steering.mode", position_of(text, "inertia: \"500"),
                    "required field is missing");
  expect_diagnostic(result, "vehicles[0].trailer.mass", position_of(text, "description: 48"),
                    "required field is missing");
  expect_diagnostic(result, "vehicles[0].trailer.hitch.trailer_x", position_of(text, "x: -0.3"),
                    "required field is missing");
  expect_diagnostic(result, "vehicles[0].trailer.geometry.track",
                    position_of(text, "length: \"48 ft"), "required field is missing");
  expect_diagnostic(result, "constraints[0].between", position_of(text, "name: interlocked"),
                    "required field is missing");
  expect_diagnostic(result, "constraints[1].point", position_of(text, "between: [V2"),
                    "required field is missing");
  expect_diagnostic(result, "constraints[1].duration", position_of(text, "between: [V2"),
                    "required field is missing");
  expect_diagnostic(result, "constraints[0].linear.max_impulse", position_of(text, "{stiffness"),
                    "required field is missing");
  // Both kept, the first joining no vehicle, so that the constraints keep the file's indices.
  ASSERT_EQ(result.case_file.scenario.constraints.size(), 2u);
  EXPECT_EQ(result.case_file.scenario.constraints[0].vehicle, -1);
}

TEST(CaseReaderErrors, TrailerWithoutGeometryOrHitch) {
  std::string text = kMinimal;
  replace_once(text, "start:",
               "    trailer: {mass: 5000, yaw_inertia: 60000}\n"
               "start:");
  const CaseReadResult result = read(text);
  EXPECT_EQ(result.diagnostics.size(), 2u) << all_diagnostics(result);
  expect_diagnostic(result, "vehicles[0].trailer.geometry", position_of(text, "{mass: 5000"),
                    "required field is missing");
  expect_diagnostic(result, "vehicles[0].trailer.hitch", position_of(text, "{mass: 5000"),
                    "required field is missing");
}

TEST(CaseReaderErrors, UnknownSteeringMode) {
  const std::string text = articulated_with("mode: from_contact", "mode: locked");
  const CaseReadResult result = read(text);
  expect_only_diagnostic(result, "vehicles[0].steering.mode", position_of(text, "locked"),
                         "unknown mode 'locked'; expected off, free, after_table or from_contact");
}

TEST(CaseReaderErrors, NewDimensionsRejectUnitsOfAnotherDimension) {
  std::string text =
      articulated_with("friction_torque: \"1000 lb in\"", "friction_torque: \"1000 lb in/rad\"");
  replace_once(text, "frequency: 1.5 Hz", "frequency: 1.5 s");
  replace_once(text, "damping: \"20 lb s/in\"", "damping: \"20 lb s\"");
  replace_once(text, "max_impulse: \"2000 lb s\"", "max_impulse: \"2000 lb s/in\"");
  replace_once(text, "stiffness: \"1e5 lb ft/rad\"", "stiffness: \"1e5 lb/in\"");
  replace_once(text, "damping: \"500 lb ft s/rad\"", "damping: \"500 lb ft s\"");
  replace_once(text, "max_impulse: \"3000 lb ft s\"", "max_impulse: \"3000 lb ft\"");
  const CaseReadResult result = read(text);
  EXPECT_EQ(result.diagnostics.size(), 7u) << all_diagnostics(result);
  expect_diagnostic(result, "vehicles[0].steering.friction_torque",
                    position_of(text, "\"1000 lb in/rad"),
                    "does not fit a torque (N m) (it is a unit of rotational stiffness");
  expect_diagnostic(result, "vehicles[0].weight_transfer.frequency", position_of(text, "1.5 s"),
                    "does not fit a frequency (Hz)");
  expect_diagnostic(result, "constraints[0].linear.damping", position_of(text, "\"20 lb s\""),
                    "does not fit a damping (N s/m) (it is a unit of impulse");
  expect_diagnostic(result, "constraints[0].linear.max_impulse",
                    position_of(text, "\"2000 lb s/in"),
                    "does not fit an impulse (N s) (it is a unit of damping");
  expect_diagnostic(result, "constraints[0].angular.stiffness", position_of(text, "\"1e5 lb/in"),
                    "does not fit a rotational stiffness (N m/rad) (it is a unit of force per "
                    "length");
  expect_diagnostic(result, "constraints[0].angular.damping", position_of(text, "\"500 lb ft s\""),
                    "does not fit a rotational damping (N m s/rad) (it is a unit of angular "
                    "impulse");
  expect_diagnostic(result, "constraints[0].angular.max_impulse",
                    position_of(text, "\"3000 lb ft\""),
                    "does not fit an angular impulse (N m s) (it is a unit of torque");
}

TEST(CaseReaderErrors, SteeringAndWeightTransferOutOfRange) {
  std::string text = articulated_with("inertia: \"500 lb in s^2\"", "inertia: 0");
  replace_once(text, "friction_torque: \"1000 lb in\"", "friction_torque: -1");
  replace_once(text, "max_angle: 30", "max_angle: 90");
  replace_once(text, "pneumatic_trail: \"2 in\"", "pneumatic_trail: 0.3");
  replace_once(text, "arm: \"10 in\"", "arm: \"10 ft\"");
  replace_once(text, "frequency: 1.5 Hz", "frequency: 0");
  replace_once(text, "damping_ratio: 0.4", "damping_ratio: -0.1");
  const CaseReadResult result = read(text);
  EXPECT_EQ(result.diagnostics.size(), 7u) << all_diagnostics(result);
  expect_diagnostic(result, "vehicles[0].steering.inertia", after(text, "      inertia: "),
                    "must be > 0 kg m^2, got 0");
  expect_diagnostic(result, "vehicles[0].steering.friction_torque", position_of(text, "-1\n"),
                    "must be >= 0 N m, got -1");
  expect_diagnostic(result, "vehicles[0].steering.max_angle", after(text, "max_angle: "),
                    "must be > 0 deg and < 90 deg, got 90");
  expect_diagnostic(result, "vehicles[0].steering.pneumatic_trail",
                    after(text, "pneumatic_trail: "), "must be >= 0 m and < 0.3 m, got 0.3");
  expect_diagnostic(result, "vehicles[0].weight_transfer.arm", after(text, "arm: "),
                    "must be > -3 m and < 3 m, got 10 ft");
  expect_diagnostic(result, "vehicles[0].weight_transfer.frequency", after(text, "frequency: "),
                    "must be > 0 Hz, got 0");
  expect_diagnostic(result, "vehicles[0].weight_transfer.damping_ratio",
                    after(text, "damping_ratio: "), "must be >= 0, got -0.1");
}

TEST(CaseReaderErrors, TrailerValuesOutOfRange) {
  std::string text = articulated_with("mass: \"30000 lb\"", "mass: \"0 lb\"");
  replace_once(text, "yaw_inertia: \"180000 lb ft s^2\"", "yaw_inertia: -1");
  replace_once(text, "width: 2.59", "width: \"0 in\"");
  replace_once(text, "cg_to_front: 7.0", "cg_to_front: \"50 ft\"");
  replace_once(text, "axle_x: -5.5", "axle_x: 0.5");
  replace_once(text, "track: 1.83", "track: \"0 ft\"");
  replace_once(text, "x: -0.3", "x: -5.6");
  replace_once(text, "trailer_x: \"20 ft\"", "trailer_x: -1");
  replace_once(text, "cornering_stiffness: \"8000 lb/rad\"", "cornering_stiffness: 0");
  replace_once(text, "RT: 0.5}", "RT: -0.5}");
  replace_once(text, "RT: [[0, 0.5]]", "RT: [[0, 1.5]]");
  const CaseReadResult result = read(text);
  EXPECT_EQ(result.diagnostics.size(), 11u) << all_diagnostics(result);
  const std::string trailer = "vehicles[0].trailer.";
  expect_diagnostic(result, trailer + "mass", position_of(text, "\"0 lb"),
                    "must be > 0 kg, got 0 lb");
  expect_diagnostic(result, trailer + "yaw_inertia", position_of(text, "-1\n"),
                    "must be > 0 kg m^2, got -1");
  expect_diagnostic(result, trailer + "geometry.width", position_of(text, "\"0 in"),
                    "must be > 0 m, got 0");
  expect_diagnostic(result, trailer + "geometry.cg_to_front", position_of(text, "\"50 ft"),
                    "must be > 0 m and < length (14.6304 m), got 50 ft");
  expect_diagnostic(result, trailer + "geometry.axle_x", after(text, "axle_x: "),
                    "must be < 0 m (behind the trailer CG), got 0.5");
  expect_diagnostic(result, trailer + "geometry.track", position_of(text, "\"0 ft"),
                    "must be > 0 m, got 0");
  // The tractor: CG to rear bumper 3.5 m, so the hitch may be up to 5.5 m behind the CG.
  expect_diagnostic(result, trailer + "hitch.x", position_of(text, "-5.6"),
                    "must lie on the vehicle, at most 2 m behind its rear bumper: > -5.5 m and < "
                    "cg_to_front (2.5 m), got -5.6");
  expect_diagnostic(result, trailer + "hitch.trailer_x", after(text, "trailer_x: "),
                    "must be > 0 m, got -1");
  expect_diagnostic(result, trailer + "tires.cornering_stiffness",
                    after(text, "cornering_stiffness: "), "must be > 0 N/rad, got 0");
  expect_diagnostic(result, trailer + "tires.friction_multiplier.RT", position_of(text, "-0.5"),
                    "must be >= 0, got -0.5");
  expect_diagnostic(result, trailer + "controls.brake.RT[0][1]", position_of(text, "1.5]]"),
                    "must be in [0, 1], got 1.5");
}

TEST(CaseReaderErrors, HitchBehindTheTrailerAxle) {
  const std::string text = articulated_with("trailer_x: \"20 ft\"", "trailer_x: \"-20 ft\"");
  const CaseReadResult result = read(text);
  expect_only_diagnostic(result, "vehicles[0].trailer.hitch.trailer_x",
                         position_of(text, "\"-20 ft"),
                         "must be > 0 m and > axle_x (-5.5 m), got -20 ft");
}

TEST(CaseReaderErrors, ArticulationStopsOutOfRange) {
  std::string text = articulated_with("stops: [60, \"1.5 rad\"]", "stops: [0, 190]");
  replace_once(text, "stop_moment: \"1e6 lb ft\"", "stop_moment: 0");
  replace_once(text, "jackknife: 85", "jackknife: -5");
  replace_once(text, "friction: \"2000 N m\"", "friction: \"-2000 N m\"");
  CaseReadResult result = read(text);
  EXPECT_EQ(result.diagnostics.size(), 5u) << all_diagnostics(result);
  const std::string articulation = "vehicles[0].trailer.articulation.";
  expect_diagnostic(result, articulation + "friction", position_of(text, "\"-2000 N m"),
                    "must be >= 0 N m, got -2000 N m");
  expect_diagnostic(result, articulation + "stops[0]", after(text, "stops: ["),
                    "must be > 0 deg and < 180 deg, got 0");
  expect_diagnostic(result, articulation + "stops[1]", position_of(text, "190]"),
                    "must be > the start (0 deg) and <= 180 deg, got 190");
  expect_diagnostic(result, articulation + "stop_moment", after(text, "stop_moment: "),
                    "must be > 0 N m, got 0");
  expect_diagnostic(result, articulation + "jackknife", after(text, "jackknife: "),
                    "must be > 0 deg, got -5");

  text = articulated_with("stops: [60, \"1.5 rad\"]", "stops: [80, 70]");
  result = read(text);
  expect_only_diagnostic(result, "vehicles[0].trailer.articulation.stops[1]",
                         position_of(text, "70]"), "must be > the start (80 deg)");

  text = articulated_with("stops: [60, \"1.5 rad\"]", "stops: 70");
  result = read(text);
  expect_only_diagnostic(result, "vehicles[0].trailer.articulation.stops", after(text, "stops: "),
                         "expected [start, end]");
}

TEST(CaseReaderErrors, TrailerTiresMustBeOneValueOrAMap) {
  const std::string text =
      articulated_with("cornering_stiffness: \"8000 lb/rad\"", "cornering_stiffness: [1, 2]");
  const CaseReadResult result = read(text);
  expect_only_diagnostic(result, "vehicles[0].trailer.tires.cornering_stiffness",
                         position_of(text, "[1, 2]"),
                         "expected one value for both wheels, or a map {all} or of wheels {LT, "
                         "RT}; got a list");
}

TEST(CaseReaderErrors, ArticulationOnAVehicleWithoutTrailer) {
  const std::string text =
      articulated_with("V2: {x: 10, y: -3, heading: 90}",
                       "V2: {x: 10, y: -3, heading: 90, articulation: 3, articulation_rate: 1}");
  const CaseReadResult result = read(text);
  EXPECT_EQ(result.diagnostics.size(), 2u) << all_diagnostics(result);
  expect_diagnostic(result, "start.V2.articulation", position_of(text, "3, articulation_rate"),
                    "only for a vehicle with a trailer (vehicle 'V2' has none)");
  expect_diagnostic(result, "start.V2.articulation_rate", position_of(text, "1}"),
                    "only for a vehicle with a trailer");
}

TEST(CaseReaderErrors, FixedObjectTakesNoSteeringTrailerOrWeightTransfer) {
  const std::string text = R"(format: smacfit/1
name: fixed
vehicles:
  - id: wall
    fixed: true
    geometry: {length: 1.0, width: 8.0}
    steering: {mode: free}
    weight_transfer: {}
    trailer: {mass: 1}
start:
  wall: {}
)";
  const CaseReadResult result = read(text);
  EXPECT_EQ(result.diagnostics.size(), 3u) << all_diagnostics(result);
  expect_diagnostic(result, "vehicles[0].steering", position_of(text, "{mode: free}"),
                    "a fixed object (fixed: true) is immovable and takes no steering");
  expect_diagnostic(result, "vehicles[0].weight_transfer", position_of(text, "{}"),
                    "takes no weight_transfer");
  expect_diagnostic(result, "vehicles[0].trailer", position_of(text, "{mass: 1}"),
                    "takes no trailer");
}

TEST(CaseReaderErrors, ConstraintGroundMustBeSecond) {
  const std::string text = articulated_with("between: [V2, ground]", "between: [ground, V2]");
  const CaseReadResult result = read(text);
  expect_only_diagnostic(result, "constraints[1].between[0]", position_of(text, "ground, V2"),
                         "ground may only be the second: [vehicle, ground]");
  // Kept, joining no vehicle, so that the constraints keep the file's indices.
  ASSERT_EQ(result.case_file.scenario.constraints.size(), 2u);
  EXPECT_EQ(result.case_file.scenario.constraints[1].vehicle, -1);
}

TEST(CaseReaderErrors, ConstraintUnknownVehicle) {
  const std::string text = articulated_with("between: [V1, V2]", "between: [V1, V3]");
  const CaseReadResult result = read(text);
  expect_only_diagnostic(result, "constraints[0].between[1]", position_of(text, "V3]"),
                         "no vehicle 'V3' in vehicles (defined: V1, V2)");
}

TEST(CaseReaderErrors, ConstraintSameVehicleTwice) {
  const std::string text = articulated_with("between: [V1, V2]", "between: [V1, V1]");
  const CaseReadResult result = read(text);
  expect_only_diagnostic(result, "constraints[0].between[1]", position_of(text, "V1]"),
                         "the same vehicle 'V1' twice");
}

TEST(CaseReaderErrors, ConstraintBetweenMustBeTwoIds) {
  const std::string text = articulated_with("between: [V1, V2]", "between: [V1]");
  const CaseReadResult result = read(text);
  expect_only_diagnostic(result, "constraints[0].between", position_of(text, "[V1]"),
                         "expected [vehicle, vehicle] or [vehicle, ground], got a list");
}

TEST(CaseReaderErrors, ConstraintNeedsLinearOrAngular) {
  const std::string text =
      articulated_with("    angular: {damping: 4000, max_impulse: 2500}\n", "");
  const CaseReadResult result = read(text);
  expect_only_diagnostic(result, "constraints[1]", position_of(text, "between: [V2"),
                         "needs linear or angular (or both)");
}

TEST(CaseReaderErrors, ConstraintPartWithoutMaxImpulse) {
  const std::string text =
      articulated_with("{damping: 4000, max_impulse: 2500}", "{damping: 4000}");
  const CaseReadResult result = read(text);
  expect_only_diagnostic(result, "constraints[1].angular.max_impulse",
                         position_of(text, "{damping: 4000}"), "required field is missing");
}

TEST(CaseReaderErrors, ConstraintPartWithZeroStiffnessAndDamping) {
  std::string text =
      articulated_with("{damping: 4000, max_impulse: 2500}", "{stiffness: 0, max_impulse: 2500}");
  replace_once(text, "stiffness: \"5000 lb/in\", damping: \"20 lb s/in\", ", "");
  const CaseReadResult result = read(text);
  EXPECT_EQ(result.diagnostics.size(), 2u) << all_diagnostics(result);
  expect_diagnostic(result, "constraints[0].linear", position_of(text, "{max_impulse"),
                    "needs stiffness or damping (or both) > 0");
  expect_diagnostic(result, "constraints[1].angular", position_of(text, "{stiffness: 0"),
                    "needs stiffness or damping (or both) > 0");
}

TEST(CaseReaderErrors, ConstraintTimesAndValuesOutOfRange) {
  std::string text = articulated_with("start: 0.02", "start: -0.02");
  replace_once(text, "duration: 100 ms", "duration: 0");
  replace_once(text, "stiffness: \"5000 lb/in\"", "stiffness: -5");
  replace_once(text, "max_impulse: 2500", "max_impulse: 0");
  replace_once(text, "start: contact", "start: later");
  const CaseReadResult result = read(text);
  EXPECT_EQ(result.diagnostics.size(), 5u) << all_diagnostics(result);
  expect_diagnostic(result, "constraints[0].start", after(text, "start: "),
                    "must be >= 0 s, got -0.02");
  expect_diagnostic(result, "constraints[0].duration", after(text, "duration: "),
                    "must be > 0 s, got 0");
  expect_diagnostic(result, "constraints[0].linear.stiffness", position_of(text, "-5,"),
                    "must be >= 0 N/m, got -5");
  expect_diagnostic(result, "constraints[1].angular.max_impulse",
                    after(text, "{damping: 4000, max_impulse: "), "must be > 0 N m s, got 0");
  expect_diagnostic(result, "constraints[1].start", position_of(text, "later"),
                    "'later' does not start with a number");
}

TEST(CaseReaderErrors, ConstraintsMustBeAList) {
  const std::string text = kMinimal + "constraints: {between: [V1, ground]}\n";
  const CaseReadResult result = read(text);
  expect_only_diagnostic(result, "constraints", {16, 14}, "expected a list of constraints");
}

TEST(CaseReaderErrors, UnknownKeysInTheExtensionBlocks) {
  std::string text =
      articulated_with("      mode: from_contact\n", "      mode: from_contact\n      ratio: 20\n");
  replace_once(text, "      damping_ratio: 0.4\n",
               "      cg_height: 0.55\n"
               "      damping_ratio: 0.4\n");
  replace_once(text, "      description: 48 ft",
               "      kingpin: 1\n"
               "      description: 48 ft");
  replace_once(text, "        track: 1.83\n",
               "        wheelbase: 9\n"
               "        track: 1.83\n");
  replace_once(text, "        trailer_x:",
               "        y: 0\n"
               "        trailer_x:");
  replace_once(text, "        friction_multiplier: {LT",
               "        rolling_resistance: 0\n"
               "        friction_multiplier: {LT");
  replace_once(text, "{LT: 1.0, RT: 0.5}", "{LT: 1.0, RR: 0.5}");
  replace_once(text, "        brake: {all",
               "        steer: [[0, 0]]\n"
               "        brake: {all");
  replace_once(text, "{all: [[0, 0], [0.2, 1]], RT", "{all: [[0, 0], [0.2, 1]], LF");
  replace_once(text, "        jackknife: 85\n",
               "        stop: 80\n"
               "        jackknife: 85\n");
  replace_once(text, "        restitution: plastic\n",
               "        kw: 1\n"
               "        restitution: plastic\n");
  replace_once(text, "    duration: 100 ms\n",
               "    strength: 2\n"
               "    duration: 100 ms\n");
  replace_once(text, "max_impulse: \"2000 lb s\"",
               "capacity: 1, "
               "max_impulse: \"2000 lb s\"");
  replace_once(text, "max_impulse: 2500",
               "stiffnes: 1, "
               "max_impulse: 2500");
  const CaseReadResult result = read(text);
  EXPECT_EQ(result.diagnostics.size(), 14u) << all_diagnostics(result);
  const std::string trailer = "vehicles[0].trailer.";
  expect_diagnostic(result, "vehicles[0].steering.ratio", position_of(text, "ratio: 20"),
                    "unknown field 'ratio'; expected one of: mode, inertia");
  expect_diagnostic(result, "vehicles[0].weight_transfer.cg_height", position_of(text, "cg_height"),
                    "unknown field 'cg_height'");
  expect_diagnostic(result, trailer + "kingpin", position_of(text, "kingpin"),
                    "unknown field 'kingpin'");
  expect_diagnostic(result, trailer + "geometry.wheelbase", position_of(text, "wheelbase: 9"),
                    "unknown field 'wheelbase'");
  expect_diagnostic(result, trailer + "hitch.y", position_of(text, "y: 0\n"),
                    "unknown field 'y' (did you mean 'x'?); expected one of: x, trailer_x");
  expect_diagnostic(result, trailer + "tires.rolling_resistance",
                    position_of(text, "rolling_resistance"), "unknown field 'rolling_resistance'");
  expect_diagnostic(result, trailer + "tires.friction_multiplier.RR", position_of(text, "RR: 0.5"),
                    "unknown wheel 'RR' (did you mean 'RT'?)");
  expect_diagnostic(result, trailer + "controls.steer", position_of(text, "steer: [[0, 0]]"),
                    "unknown field 'steer'; expected one of: brake");
  expect_diagnostic(result, trailer + "controls.brake.LF", position_of(text, "LF: [[0, 0.5]]"),
                    "unknown wheel 'LF' (did you mean 'LT'?); expected one of: all, LT, RT");
  expect_diagnostic(result, trailer + "articulation.stop", position_of(text, "stop: 80"),
                    "unknown field 'stop'");
  expect_diagnostic(result, trailer + "structure.kw", position_of(text, "kw: 1"),
                    "unknown field 'kw' (did you mean 'kv'?)");
  expect_diagnostic(result, "constraints[0].strength", position_of(text, "strength"),
                    "unknown field 'strength'");
  expect_diagnostic(result, "constraints[0].linear.capacity", position_of(text, "capacity"),
                    "unknown field 'capacity'");
  expect_diagnostic(result, "constraints[1].angular.stiffnes", position_of(text, "stiffnes: 1"),
                    "unknown field 'stiffnes' (did you mean 'stiffness'?)");
}

// ---- Numbers and files the reader once misread ----------------------------------------------

// Was: "'1e400' does not start with a number".
TEST(CaseReaderErrors, NumbersBeyondTheRangeOfADoubleAreNotFinite) {
  std::string text = kMinimal;
  text.replace(text.find("mass: 1500"), 10, "mass: 1e400");
  text.replace(text.find("yaw_inertia: 2500"), 17, "yaw_inertia: -1e400 kg m^2");
  const CaseReadResult result = read(text);
  expect_diagnostic(result, "vehicles[0].mass", after(text, "mass: "),
                    "must be a finite number, got 1e400 (beyond the range of a double");
  expect_diagnostic(result, "vehicles[0].yaw_inertia", after(text, "yaw_inertia: "),
                    "'-1e400 kg m^2' is not a finite number");
  EXPECT_EQ(result.diagnostics.size(), 2u) << all_diagnostics(result);
}

// A number too small for a double is what strtod makes of it: here 0, refused as a mass.
TEST(CaseReaderErrors, NumbersBelowTheRangeOfADoubleAreZero) {
  std::string text = kMinimal;
  text.replace(text.find("mass: 1500"), 10, "mass: 1e-400");
  expect_only_diagnostic(read(text), "vehicles[0].mass", after(text, "mass: "),
                         "must be > 0 kg, got 1e-400");
}

class CaseFileTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = std::filesystem::temp_directory_path() /
           ("case_reader_test_" + std::to_string(::getpid()) + "_" +
            ::testing::UnitTest::GetInstance()->current_test_info()->name());
    std::filesystem::create_directories(dir_);
  }
  void TearDown() override { std::filesystem::remove_all(dir_); }
  std::filesystem::path dir_;
};

// Was: "the file has 16777217 bytes": the count of the bytes read, not the file's size.
TEST_F(CaseFileTest, ATooLargeFileIsRefusedWithItsSize) {
  const std::filesystem::path path = dir_ / "big.yaml";
  std::ofstream(path).close();
  std::filesystem::resize_file(path, 20u << 20);
  const CaseReadResult result = read_case_file(path.string());
  ASSERT_EQ(result.diagnostics.size(), 1u) << all_diagnostics(result);
  EXPECT_EQ(result.diagnostics[0].message,
            "the file has 20,971,520 bytes, more than the 16 MiB (16,777,216 bytes) a case may "
            "have");
}

// Was: `smacfit check` on a FIFO waited for a writer forever.
TEST_F(CaseFileTest, AFifoOrADirectoryIsRefusedWithoutBlocking) {
  const std::filesystem::path fifo = dir_ / "case.yaml";
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  const CaseReadResult from_fifo = read_case_file(fifo.string());
  ASSERT_EQ(from_fifo.diagnostics.size(), 1u) << all_diagnostics(from_fifo);
  EXPECT_EQ(from_fifo.diagnostics[0].to_string(),
            fifo.string() + ": not a regular file (a pipe); a case is read from a file");
  const CaseReadResult from_directory = read_case_file(dir_.string());
  ASSERT_EQ(from_directory.diagnostics.size(), 1u) << all_diagnostics(from_directory);
  EXPECT_NE(from_directory.diagnostics[0].message.find("not a regular file (a directory)"),
            std::string::npos);
}

// ---- What YAML allows and a case does not ---------------------------------------------------

// Was: blamed on the aliased map's key. Merge keys are not part of YAML 1.2 (nor of the format).
TEST(CaseReaderErrors, MergeKeysAreRefusedAtTheKey) {
  std::string text = kMinimal;
  text.replace(text.find("    mass: 1500"), 0, "    <<: {mass: 1500}\n");
  expect_only_diagnostic(read(text), "vehicles[0].<<", position_of(text, "<<"),
                         "merge keys (<<) are not supported; write the fields out");
  // Through an alias: the merge key is the problem, not the alias.
  std::string aliased = "x-base: &base {mass: 1500}\n" + kMinimal;
  aliased.replace(aliased.find("    mass: 1500"), 0, "    <<: *base\n");
  expect_only_diagnostic(read(aliased), "vehicles[0].<<", position_of(aliased, "<<"),
                         "merge keys (<<) are not supported");
}

// A collection reused through an alias is reported where the alias is: that is what to edit.
TEST(CaseReaderErrors, ARepeatedCollectionIsReportedAtTheAlias) {
  const std::string text = kMinimal + "x-a: &shape [1, 2]\nx-b: *shape\n";
  expect_only_diagnostic(read(text), "x-b", position_of(text, "*shape"),
                         "a list or map repeated through a YAML alias (*name); write it out");
}

// Was: "YAML syntax error: bad file" past about 500 levels (yaml-cpp's recursion guard).
TEST(CaseReaderErrors, NestingDeeperThanTheLimitIsRefusedWhereItGoesTooDeep) {
  for (const int depth : {65, 600, 100000}) {
    const std::string text =
        "format: smacfit/1\nx-deep: " + std::string(depth, '[') + std::string(depth, ']') + "\n";
    const CaseReadResult result = read(text);
    ASSERT_EQ(result.diagnostics.size(), 1u) << all_diagnostics(result);
    const Diagnostic& diagnostic = result.diagnostics[0];
    // The root map is the first level, x-deep's lists the next 63; the 64th list is too deep.
    EXPECT_EQ(diagnostic.line, 2);
    EXPECT_EQ(diagnostic.column, 9 + 63) << diagnostic.to_string();
    EXPECT_EQ(diagnostic.message,
              "lists and maps nested more than 64 deep; a case needs far fewer");
  }
  std::string block = "format: smacfit/1\n";
  for (int level = 0; level < 70; ++level) block += std::string(2 * level, ' ') + "x-a:\n";
  const CaseReadResult result = read(block);
  ASSERT_EQ(result.diagnostics.size(), 1u) << all_diagnostics(result);
  EXPECT_NE(result.diagnostics[0].message.find("nested more than 64 deep"), std::string::npos);
  // 63 levels below the root are read.
  const std::string deepest =
      "format: smacfit/1\nx-deep: " + std::string(63, '[') + std::string(63, ']') + "\n";
  for (const Diagnostic& diagnostic : read(deepest).diagnostics) {
    EXPECT_EQ(diagnostic.message.find("nested"), std::string::npos) << diagnostic.to_string();
  }
}

// Was: printed raw to the terminal and into the Markdown report (a raw NUL turned "\0b" into a
// backspace). Written raw or as an escape, a control character is refused, located.
TEST(CaseReaderErrors, ControlCharactersAreRefusedInEveryScalar) {
  struct Example {
    std::string from, to, field, at, code;
  };
  const std::vector<Example> examples = {
      {"name: minimal", "name: mini\x1b[31mmal", "name", "\x1b", "U+001B"},
      {"name: minimal", "name: \"mini\\emal\"", "name", "\"mini", "U+001B"},
      {"name: minimal", "name: \"mini\\0b\"", "name", "\"mini", "U+0000"},
      {"name: minimal", std::string("name: mini\0b", 12), "name", std::string("\0", 1), "U+0000"},
      {"id: V1", "id: \"V\\a1\"", "vehicles[0].id", "\"V", "U+0007"},
      {"id: V1",
       "id: 'V\x7f"
       "1'",
       "vehicles[0].id", "\x7f", "U+007F"},
      {"id: V1", "id: \"V\\u009b1\"", "vehicles[0].id", "\"V", "U+009B"},
      {"id: V1", "id: \"V1\\r\"", "vehicles[0].id", "\"V1", "U+000D"},
  };
  for (const Example& example : examples) {
    std::string text = kMinimal;
    text.replace(text.find(example.from), example.from.size(), example.to);
    const CaseReadResult result = read(text);
    expect_only_diagnostic(result, example.field, position_of(text, example.at),
                           "contains the control character " + example.code + ";");
  }
  // In a key: tab and line feed too.
  const std::string key = kMinimal + "\"x-a\\tb\": 1\n";
  expect_only_diagnostic(read(key), "", position_of(key, "\"x-a"),
                         "a key contains the control character U+0009");
  // Outside any value.
  const std::string comment = kMinimal + "# a comment \x07\n";
  expect_only_diagnostic(read(comment), "", position_of(comment, "\x07"),
                         "the control character U+0007 is not accepted anywhere in a case file");
  // Tab and line feed are text in values.
  const std::string notes = kMinimal + "notes: \"a\\tb\"\nx-text: |\n  two\n  lines\n";
  const CaseReadResult accepted = read(notes);
  EXPECT_TRUE(accepted.ok()) << all_diagnostics(accepted);
  EXPECT_EQ(accepted.case_file.scenario.notes, "a\tb");
}

// A list longer than any field may have is counted, not kept: its limit's message says how long
// it is.
TEST(CaseReaderErrors, AVeryLongListIsCountedButNotKept) {
  std::string text = kMinimal;
  std::string points;
  for (int i = 0; i < 25000; ++i) points += i == 0 ? "0" : ",0";
  text.replace(text.find("    mass: 1500"), 0, "    x-list: [" + points + "]\n");
  text += "evidence:\n  marks:\n    - {vehicle: V1, wheel: LF, points: [" + points + "]}\n";
  const CaseReadResult result = read(text);
  expect_only_diagnostic(result, "evidence.marks[0].points", after(text, "points: "),
                         "at most 10000 points, got 25000");
}

// Anchors and aliases among the items not kept: counted like any other item.
TEST(CaseReader, AliasesPastTheItemsKeptAreCounted) {
  std::string zeros;
  for (int i = 0; i < 10000; ++i) zeros += "0, ";
  const std::string text = kMinimal + "x-list: [" + zeros + "&s a, *s, {*s: 1}]\nx-b: *s\n";
  const CaseReadResult result = read(text);
  EXPECT_TRUE(result.ok()) << all_diagnostics(result);
}

TEST(CaseReaderErrors, AtMostAThousandProblemsAreListed) {
  std::string text = kMinimal;
  for (int i = 0; i < 1500; ++i) text += "k" + std::to_string(i) + ": 0\n";
  const CaseReadResult result = read(text);
  ASSERT_EQ(result.diagnostics.size(), 1001u);
  EXPECT_EQ(result.diagnostics.back().message,
            "and 500 more problems from here on, not listed (at most 1000 are)");
  EXPECT_EQ(result.diagnostics.back().line, 16 + 1000);
  EXPECT_EQ(result.unlisted_problems, 500u);
  EXPECT_EQ(result.problem_count(), 1500u);
  EXPECT_EQ(read(kMinimal + "k: 0\n").problem_count(), 1u);
}

}  // namespace
}  // namespace smacfit
