// `smacfit check`: a case read and checked against the rules of every command; what was read
// printed with its units, and with --json written as an object (tools/report/case_json.h).
#pragma once

#include <string>

namespace smacfit {

// Exit status 0, or 2 when the case has problems (each on stderr, located; nothing written).
// `json_path` empty: no JSON file.
// `units`: --units (si, us; empty: the case's), the system of the echo's SI values.
int run_check_command(const std::string& path, const std::string& json_path = "",
                      const std::string& units = "");

}  // namespace smacfit
