// What the case-reading tests (tests/unit/case_reader*_test.cpp) share: where a needle is in a
// test text, reading a case text, expecting a diagnostic at a field and a line:column, and the
// articulated case the SMAC-87 tests edit.
#pragma once

#include <gtest/gtest.h>

#include <cstddef>
#include <string>

#include "tests/support/minimal_case.h"
#include "tools/case/case_reader.h"

namespace smacfit::testing {

// Reference SI values, from the exact definitions (1 lb = 0.45359237 kg, 1 lbf = 4.4482216152605
// N, 1 in = 0.0254 m, 1 ft = 0.3048 m, 1 mph = 0.44704 m/s).
inline constexpr double kMph = 0.44704;  // m/s
inline constexpr double kDeg = 3.14159265358979323846 / 180.0;

struct Position {
  int line = 0;
  int column = 0;
};

// 1-based line and column of the `occurrence`-th appearance of `needle` in `text`.
inline Position position_of(const std::string& text, const std::string& needle,
                            int occurrence = 1) {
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
inline Position after(const std::string& text, const std::string& needle) {
  Position position = position_of(text, needle);
  position.column += static_cast<int>(needle.size());
  return position;
}

inline CaseReadResult read(const std::string& text) { return read_case_text(text, "case.yaml"); }

inline std::string all_diagnostics(const CaseReadResult& result) {
  std::string text;
  for (const Diagnostic& diagnostic : result.diagnostics) text += diagnostic.to_string() + "\n";
  return text;
}

// Expects a diagnostic for `field` at `at` whose message contains `message_part`.
inline void expect_diagnostic(const CaseReadResult& result, const std::string& field, Position at,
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
inline void expect_only_diagnostic(const CaseReadResult& result, const std::string& field,
                                   Position at, const std::string& message_part = "") {
  EXPECT_EQ(result.diagnostics.size(), 1u) << all_diagnostics(result);
  expect_diagnostic(result, field, at, message_part);
}

inline const std::string& kMinimal = testing::kMinimalCase;

// Every extension field, in customary units where it has them.
inline const std::string kArticulated = R"(format: smacfit/1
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
inline void replace_once(std::string& text, const std::string& old_text,
                         const std::string& new_text) {
  const std::size_t at = text.find(old_text);
  ASSERT_NE(at, std::string::npos) << "'" << old_text << "' not in the test text";
  text.replace(at, old_text.size(), new_text);
}

// Replaces the first `old_text` of kArticulated with `new_text`.
inline std::string articulated_with(const std::string& old_text, const std::string& new_text) {
  std::string text = kArticulated;
  replace_once(text, old_text, new_text);
  return text;
}

}  // namespace smacfit::testing
