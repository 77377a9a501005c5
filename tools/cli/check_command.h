// `smacfit check`: a case read and checked against the rules of every command; what was read
// printed with its units, and with --json written as an object (tools/report/case_json.h).
#pragma once

#include <string>
#include <vector>

#include "tools/cli/output_targets.h"

namespace smacfit {

// Exit status 0, or 2 when the case has problems (each on stderr, located; nothing written).
// `json_path` empty: no JSON file.
// `units`: --units (si, us; empty: the case's), the system of the echo's SI values.
int run_check_command(const std::string& path, const std::string& json_path = "",
                      const std::string& units = "");

// The outputs of `check`, each with its option (empty paths for those not given).
std::vector<NamedPath> check_outputs(const std::string& json_path);

}  // namespace smacfit
