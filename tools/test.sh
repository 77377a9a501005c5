#!/usr/bin/env bash
# Set up, build, and run the whole test suite.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
bash "$root/tools/scripts/build.sh"
# The posterior calibration study (label `study`, about an hour and a half) is run by hand:
# fit/fit.md, "Calibration".
ctest --test-dir "$root/build" --output-on-failure -j2 -LE study
# The same code under AddressSanitizer and UndefinedBehaviorSanitizer, and a short fuzzing run.
bash "$root/tools/scripts/sanitize.sh"
