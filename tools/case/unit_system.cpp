#include "tools/case/unit_system.h"

#include <regex>
#include <sstream>

namespace smacfit {

UnitSystem written_unit_system(const std::string& case_text) {
  // A number followed by the unit, not followed by more of a compound unit (m/s, m^2, ft/s) or
  // by letters (mph, min).
  static const std::regex quantity(R"(([0-9]\.?)\s*(ft|feet|m)(?![A-Za-z0-9_/^*.]))");
  std::size_t feet = 0;
  std::size_t metres = 0;
  std::istringstream lines(case_text);
  std::string line;
  while (std::getline(lines, line)) {
    // A YAML comment: `#` at the start or after a blank (quantities do not contain one).
    const std::size_t hash = line.find('#');
    if (hash != std::string::npos && (hash == 0 || line[hash - 1] == ' ')) line.erase(hash);
    for (auto it = std::sregex_iterator(line.begin(), line.end(), quantity);
         it != std::sregex_iterator(); ++it) {
      ((*it)[2] == "m" ? metres : feet) += 1;
    }
  }
  return feet > metres ? UnitSystem::Us : UnitSystem::Si;
}

UnitSystem display_unit_system(const CaseFile& case_file, std::optional<UnitSystem> chosen) {
  if (chosen) return *chosen;
  if (case_file.units) return *case_file.units;
  return written_unit_system(case_file.text);
}

}  // namespace smacfit
