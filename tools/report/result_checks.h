// A saved result file (`--json` of simulate or fit) read as hostile input, for `smacfit report`
// and the Python module's report(): `smacfit report` trusts nothing in it that could run the
// drawing out of time or memory. The limits (cases/case-format.md, "Limits"):
//   * the file at most kMaxResultBytes, nested at most kMaxResultDepth levels, no list longer than
//     kMaxResultListLength;
//   * every number finite and within kMaxResultMagnitude;
//   * the history's times within [0, limits::kMaxRunTime] s and in order, its interval > 0, each
//     vehicle's series as long as the times, and every position of the drawing (scene, history,
//     outlines) within kMaxResultPosition of the origin;
//   * the posterior's draws (`posterior_draws`) at most kMaxPosteriorDraws, one list of that
//     many numbers per speed, at most limits::kMaxVehicles lists;
//   * the scene's `length_unit`, where given, "m" or "ft", and every vehicle's and trailer's
//     outline (length, width, cg_to_front) one a case could hold (the case's rule: 0.01 m to
//     1000 m, the CG within the length).
// Each problem names the file and the value's JSON pointer ("/history/t/3").
#pragma once

#include <cstddef>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

namespace smacfit {

inline constexpr std::size_t kMaxResultBytes = 256u << 20;  // 256 MiB
inline constexpr int kMaxResultDepth = 64;
inline constexpr std::size_t kMaxResultListLength = 100000;
inline constexpr double kMaxResultMagnitude = 1e15;  // above a failed fit's cost of 1e12
// A vehicle at the highest speed a case allows (150 m/s) for the longest run (3600 s) goes
// 540 km.
inline constexpr double kMaxResultPosition = 1e6;  // m

struct ResultRead {
  nlohmann::json result;
  std::vector<std::string> problems;  // "FILE: /pointer: message"; empty when it can be drawn
};

// Parses `text` as a result, within the limits above, and checks what the drawings rely on.
ResultRead read_result_text(const std::string& text, const std::string& file_label);

// The problems of a parsed result (as read_result_text finds them after parsing).
std::vector<std::string> result_problems(const nlohmann::json& result,
                                         const std::string& file_label);

}  // namespace smacfit
