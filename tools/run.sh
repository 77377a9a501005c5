#!/usr/bin/env bash
# The main job: set up, build, and fit the bundled RICSAC 1 staged collision (impact speeds
# from crush profiles and departure evidence), writing the report and the JSON result to out/.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
# The program and the Python module (tools/python/python.md); the tests are tools/test.sh's.
bash "$root/tools/scripts/build.sh" smacfit smacfit_python
mkdir -p "$root/out"
status=0
"$root/build/tools/smacfit" fit "$root/cases/ricsac-01.yaml" --threads 2 \
  --json "$root/out/ricsac-01-fit.json" --report "$root/out/ricsac-01-fit.md" || status=$?
echo "smacfit fit: exit status $status; report in out/ricsac-01-fit.md, result in out/ricsac-01-fit.json"
exit "$status"
