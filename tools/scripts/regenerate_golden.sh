#!/usr/bin/env bash
# Rewrites the golden results (tests/golden/*.json) from the current build: every bundled case's
# simulate, crash and fit --json output. Commit the result on its own, saying why it changed.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)"
cmake --build "$root/build" -j2 --target smacfit golden_test
rm -f "$root"/tests/golden/*.json
SMACFIT_UPDATE_GOLDEN=1 "$root/build/tests/golden_test" --gtest_brief=1
git -C "$root" status --short tests/golden
