#!/usr/bin/env bash
# Installs the dependencies and builds smacfit (Release, warnings as errors) into build/: the
# targets named as arguments (e.g. `smacfit`), or everything, tests and benchmarks included.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
bash "$root/tools/install-deps.sh"
cmake -S "$root" -B "$root/build" -DCMAKE_BUILD_TYPE=Release -DSMACFIT_WARNINGS_AS_ERRORS=ON >/dev/null
if [ $# -gt 0 ]; then
  cmake --build "$root/build" -j2 --target "$@"
else
  cmake --build "$root/build" -j2
fi
