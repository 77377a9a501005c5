#!/usr/bin/env bash
# Installs the dependencies and builds smacfit (Release, warnings as errors) into build/: the
# targets named as arguments (e.g. `smacfit smacfit_python`), or everything, tests and
# benchmarks included. `smacfit_python` is skipped, with a note, when the build has the Python
# module off (-DSMACFIT_BUILD_PYTHON=OFF).
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)"
bash "$root/tools/scripts/install-deps.sh"
cmake -S "$root" -B "$root/build" -DCMAKE_BUILD_TYPE=Release -DSMACFIT_WARNINGS_AS_ERRORS=ON >/dev/null
if [ $# -eq 0 ]; then
  cmake --build "$root/build" -j2
  exit 0
fi
targets=()
for target in "$@"; do
  if [ "$target" = smacfit_python ] &&
     grep -qiE '^SMACFIT_BUILD_PYTHON:BOOL=(OFF|0|NO|FALSE|N)$' "$root/build/CMakeCache.txt"; then
    echo "smacfit: the Python module is off in build/ (-DSMACFIT_BUILD_PYTHON=OFF): not building smacfit_python" >&2
  else
    targets+=("$target")
  fi
done
[ ${#targets[@]} -eq 0 ] || cmake --build "$root/build" -j2 --target "${targets[@]}"
