#include "core/warning.h"

namespace smacfit {

void Warnings::add(const Warning& warning) {
  long& count = counts[static_cast<std::size_t>(warning.kind)];
  if (static_cast<std::size_t>(count) < kWarningsKeptPerKind) kept.push_back(warning);
  ++count;
}

}  // namespace smacfit
