// The case reader against the case-format contract, the SMAC-87 extensions: free steering,
// weight transfer, the trailer, fixed objects and the impulsive constraints, read from the
// articulated case (tests/support/case_reader_support.h) and from edits of it.
#include <gtest/gtest.h>

#include <string>

#include "tests/support/case_reader_support.h"
#include "tools/case/case_reader.h"
#include "tools/case/case_summary.h"

namespace smacfit {
namespace {

using testing::after;
using testing::all_diagnostics;
using testing::articulated_with;
using testing::expect_diagnostic;
using testing::expect_only_diagnostic;
using testing::kArticulated;
using testing::kDeg;
using testing::kMinimal;
using testing::position_of;
using testing::read;
using testing::replace_once;

// ---- SMAC-87 extensions: steering, weight transfer, trailer, constraints ---------------------

TEST(CaseReader, ReadsTheSmac87SteeringAndWeightTransfer) {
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
}

TEST(CaseReader, ReadsTheSmac87Trailer) {
  const CaseReadResult result = read(kArticulated);
  ASSERT_TRUE(result.ok()) << all_diagnostics(result);
  const Scenario& scenario = result.case_file.scenario;
  ASSERT_EQ(scenario.vehicles.size(), 2u);
  const Vehicle& v1 = scenario.vehicles[0];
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
}

TEST(CaseReader, ReadsTheSmac87StartArticulationAndConstraints) {
  const CaseReadResult result = read(kArticulated);
  ASSERT_TRUE(result.ok()) << all_diagnostics(result);
  const Scenario& scenario = result.case_file.scenario;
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

}  // namespace
}  // namespace smacfit
