// `smacfit check`: a case read and checked against the rules of every command; what was read
// printed with its units.
#pragma once

#include <string>

namespace smacfit {

// Exit status 0, or 2 when the case has problems (each on stderr, located).
int run_check_command(const std::string& path);

}  // namespace smacfit
