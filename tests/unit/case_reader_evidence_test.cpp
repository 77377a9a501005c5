// The case reader against the case-format contract, the evidence block: the vehicles the items
// refer to, crush profiles and their C1 end, the sigmas; each problem checked with the field
// path and the line:column it points at.
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "tests/support/case_reader_support.h"
#include "tools/case/case_reader.h"
#include "tools/case/case_summary.h"

namespace smacfit {
namespace {

using testing::all_diagnostics;
using testing::expect_diagnostic;
using testing::expect_only_diagnostic;
using testing::kMinimal;
using testing::position_of;
using testing::read;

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
  const std::string floor = ", a millionth of the SI unit: no measurement is finer, got ";
  expect_diagnostic(result, "evidence.rest[0].sigma.position", position_of(text, "0, heading"),
                    "must be >= 1e-06 m" + floor + "0");
  expect_diagnostic(result, "evidence.marks[0].sigma", position_of(text, "-0.2"),
                    "must be >= 1e-06 m" + floor + "-0.2");
  expect_diagnostic(result, "evidence.departure[0].sigma.speed", position_of(text, "\"0 mph"),
                    "must be >= 1e-06 m/s" + floor + "0 mph");
  expect_diagnostic(result, "evidence.speed[0].sigma", position_of(text, "\"-1 mph"),
                    "must be >= 1e-06 m/s" + floor + "-1 mph");
}

// A sigma > 0 but below a millionth of its unit (5e-324, "1e-320 m") passed `check`, and `fit`
// then failed at every start with "the residual of rest V1 is not a finite number", at no line:
// refused where it is written, its value quoted as written (not as if > 0 were what it broke).
TEST(CaseReaderErrors, SigmaIsAtLeastAMillionthOfItsUnit) {
  const std::string text = kMinimal + R"(evidence:
  rest:
    - {vehicle: V1, x: 1, y: 2, sigma: {position: 5e-324, heading: "1e-320 deg"}}
  positions:
    - {vehicle: V1, x: 1, y: 2, sigma: {position: "1e-320 m", heading: 5e-324}}
  crush:
    - {vehicle: V1, side: front, width: 1.0, depths: [0.1, 0.2], sigma: "0.0005 mm"}
  delta_v:
    - {vehicle: V1, value: 10, sigma: 1e-6}
)";
  const CaseReadResult result = read(text);
  EXPECT_EQ(result.diagnostics.size(), 5u) << all_diagnostics(result);
  expect_diagnostic(result, "evidence.rest[0].sigma.position", position_of(text, "5e-324"),
                    "must be >= 1e-06 m, a millionth of the SI unit: no measurement is finer, "
                    "got 5e-324");
  expect_diagnostic(result, "evidence.rest[0].sigma.heading", position_of(text, "\"1e-320 deg"),
                    "must be >= 5.72958e-05 deg (1e-06 rad), a millionth of the SI unit: no "
                    "measurement is finer, got 1e-320 deg");
  expect_diagnostic(result, "evidence.positions[0].sigma.position", position_of(text, "\"1e-320 m"),
                    "must be >= 1e-06 m, a millionth");
  expect_diagnostic(result, "evidence.positions[0].sigma.heading", position_of(text, "5e-324}}"),
                    "must be >= 5.72958e-05 deg (1e-06 rad), a millionth of the SI unit: no "
                    "measurement is finer, got 5e-324");
  expect_diagnostic(result, "evidence.crush[0].sigma", position_of(text, "\"0.0005 mm"),
                    "must be >= 1e-06 m, a millionth of the SI unit: no measurement is finer, "
                    "got 0.0005 mm");
}

// A crush profile fits its vehicle (V1: 4.5 m long, 1.8 m wide, CG 2.2 m behind the front, the
// wheelbase midpoint 0.15 m behind the CG): a 20 m width of its front, a damage centre 50 m off
// it and depths past the whole car passed `check`. Each is refused where it is written.
TEST(CaseReaderErrors, CrushProfileFitsItsVehicle) {
  const std::string text = kMinimal + R"(evidence:
  crush:
    - {vehicle: V1, side: front, width: 20, depths: [0.1, 0.2]}
    - {vehicle: V1, side: front, width: 1.2, offset: "50 m", depths: [0.1, 0.2]}
    - {vehicle: V1, side: rear, width: 1.2, depths: [0.1, "15 ft"]}
    - {vehicle: V1, side: left, width: 4.9, offset: -0.3, depths: [0.1, 1.9]}
    - {vehicle: V1, side: right, width: 2.0, offset: 2.4, depths: [0.1, 0.3]}
)";
  const CaseReadResult result = read(text);
  EXPECT_EQ(result.diagnostics.size(), 4u) << all_diagnostics(result);
  expect_diagnostic(result, "evidence.crush[0].width", position_of(text, "20,"),
                    "must be at most 1.98 m, the length of V1's front (1.8 m) and a tenth more "
                    "(damage wraps a corner a little, not metres), got 20");
  expect_diagnostic(result, "evidence.crush[1].offset", position_of(text, "\"50 m"),
                    "must put the damage centre on V1's front, at most a tenth of its length "
                    "beyond either end: between -1.08 m and 1.08 m, got 50 m");
  expect_diagnostic(result, "evidence.crush[2].depths[1]", position_of(text, "\"15 ft"),
                    "must be less than V1's length, 4.5 m (the vehicle across V1's rear), got "
                    "15 ft");
  expect_diagnostic(result, "evidence.crush[3].depths[1]", position_of(text, "1.9]"),
                    "must be less than V1's width, 1.8 m (the vehicle across V1's left side), "
                    "got 1.9");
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

}  // namespace
}  // namespace smacfit
