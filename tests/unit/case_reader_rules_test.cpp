// The case reader and the model's rules (Scenario::validate): a case whose fields all read is
// still judged by the rules, every problem at once, located at the field the file has it, told
// once, and never a repeat of what the reader said.
#include <gtest/gtest.h>

#include <string>

#include "tests/support/case_reader_support.h"
#include "tools/case/case_reader.h"

namespace smacfit {
namespace {

using testing::after;
using testing::all_diagnostics;
using testing::expect_diagnostic;
using testing::expect_only_diagnostic;
using testing::kArticulated;
using testing::kMinimal;
using testing::position_of;
using testing::read;
using testing::replace_once;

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
                    "must be >= 1e-06 m/s, a millionth of the SI unit: no measurement is "
                    "finer, got 0");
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

}  // namespace
}  // namespace smacfit
