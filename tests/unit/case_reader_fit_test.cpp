// The case reader against the case-format contract, the fit block: the unknowns' names, kinds,
// units and bounds, priors, uncertain inputs, the model uncertainty, the optimizer and the
// counts; each problem checked with the field path and the line:column it points at.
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

TEST(CaseReaderErrors, UnknownFitParameterName) {
  const std::string text = kMinimal + R"(fit:
  unknowns:
    - {name: V1.sped, min: 0, max: 30}
)";
  const CaseReadResult result = read(text);
  expect_only_diagnostic(result, "fit.unknowns[0].name", position_of(text, "V1.sped"),
                         "unknown fit parameter 'V1.sped'");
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
                         "must be >= 5.72958e-05 deg (1e-06 rad), a millionth of the SI unit: no "
                         "measurement is finer, got 0");
  // Nor > 0 and below a millionth of the unit: (value - mean) / sd and its square overflow.
  const std::string tiny = kMinimal + R"(fit:
  unknowns:
    - {name: V1.heading, prior: {mean: 3, sd: 5e-324}}
)";
  expect_only_diagnostic(read(tiny), "fit.unknowns[0].prior.sd", position_of(tiny, "5e-324"),
                         "must be >= 5.72958e-05 deg (1e-06 rad), a millionth of the SI unit: no "
                         "measurement is finer, got 5e-324");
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

}  // namespace
}  // namespace smacfit
