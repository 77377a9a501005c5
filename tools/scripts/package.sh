#!/usr/bin/env bash
# Builds the Debian package: the program and the Python module into build/ (tools/scripts/build.sh),
# then `cpack -G DEB` (cmake/package.cmake), which writes out/smacfit_<version>-1_<arch>.deb.
# Install it with `sudo apt install ./out/smacfit_*.deb` (apt fetches its dependencies).
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)"
bash "$root/tools/scripts/build.sh" smacfit smacfit_python
mkdir -p "$root/out"
cpack -G DEB --config "$root/build/CPackConfig.cmake" -B "$root/out/package" >/dev/null
deb="$(ls "$root"/out/package/smacfit_*.deb)"
mv "$deb" "$root/out/"
rm -rf "$root/out/package"
echo "smacfit: wrote out/$(basename "$deb")"
