// The case reader against the case-format contract: a whole case read (conversion, defaults,
// the JSON form, the summary), each problem checked with the field path and the line:column it
// points at. The blocks' own tests: case_reader_syntax_test.cpp (the document),
// case_reader_vehicles_test.cpp, case_reader_extensions_test.cpp (SMAC-87),
// case_reader_road_test.cpp, case_reader_evidence_test.cpp, case_reader_fit_test.cpp, and
// case_reader_rules_test.cpp (the model's rules located in the file).
#include "tools/case/case_reader.h"

#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "tests/support/case_reader_support.h"
#include "tools/case/case_summary.h"

namespace smacfit {
namespace {

using testing::all_diagnostics;
using testing::expect_only_diagnostic;
using testing::kDeg;
using testing::kMinimal;
using testing::kMph;
using testing::position_of;
using testing::read;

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

TEST(CaseReader, ReadsTheFullExamplesNameFileAndSurface) {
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
}

TEST(CaseReader, ReadsTheFullExamplesVehiclesWithUnitConversion) {
  const CaseReadResult result = read(kFullCase);
  ASSERT_TRUE(result.ok()) << all_diagnostics(result);
  const Scenario& scenario = result.case_file.scenario;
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
}

TEST(CaseReader, ReadsTheFullExamplesStartAndSimulation) {
  const CaseReadResult result = read(kFullCase);
  ASSERT_TRUE(result.ok()) << all_diagnostics(result);
  const Scenario& scenario = result.case_file.scenario;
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
}

TEST(CaseReader, ReadsTheFullExamplesEvidenceWithUnitConversion) {
  const CaseReadResult result = read(kFullCase);
  ASSERT_TRUE(result.ok()) << all_diagnostics(result);
  const Scenario& scenario = result.case_file.scenario;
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
}

TEST(CaseReader, ReadsTheFullExamplesFitSection) {
  const CaseReadResult result = read(kFullCase);
  ASSERT_TRUE(result.ok()) << all_diagnostics(result);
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

TEST(Diagnostic, ToStringFormats) {
  Diagnostic diagnostic{"case.yaml", 14, 9, "vehicles[0].mass", "must be > 0 kg, got -5"};
  EXPECT_EQ(diagnostic.to_string(), "case.yaml:14:9: vehicles[0].mass: must be > 0 kg, got -5");
  diagnostic.line = 0;
  diagnostic.column = 0;
  EXPECT_EQ(diagnostic.to_string(), "case.yaml: vehicles[0].mass: must be > 0 kg, got -5");
  diagnostic.field.clear();
  EXPECT_EQ(diagnostic.to_string(), "case.yaml: must be > 0 kg, got -5");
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

}  // namespace
}  // namespace smacfit
