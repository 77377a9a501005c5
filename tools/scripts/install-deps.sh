#!/usr/bin/env bash
# Installs the Debian packages smacfit builds with, if any is missing. Safe to run repeatedly.
set -euo pipefail

packages=(
  cmake g++ make pkg-config
  # The Debian package (tools/scripts/package.sh, cpack -G DEB): dpkg-shlibdeps finds the packages of
  # the shared libraries the program and the module link.
  dpkg-dev
  libeigen3-dev libceres-dev libnlopt-cxx-dev libyaml-dev nlohmann-json3-dev libcli11-dev
  libssl-dev libgtest-dev libgmock-dev googletest libbenchmark-dev
  # The report tests: an XML parser for the SVG, a PNG reader for the screenshots, and the
  # headless browser that renders the HTML report.
  libexpat1-dev libpng-dev chromium
  # The print test reads the text of the printed PDF.
  poppler-utils
  # The sanitizer and fuzzing run (tools/scripts/sanitize.sh): clang with its sanitizer and libFuzzer
  # runtimes.
  clang libclang-rt-14-dev
  # The Python module (tools/python/) and its tests: pybind11, the headers of Debian's Python,
  # numpy for the time histories and dask.distributed for the cluster helpers.
  pybind11-dev python3-dev python3-numpy python3-distributed
)

missing=()
for package in "${packages[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$package" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$package")
  fi
done
[ ${#missing[@]} -eq 0 ] && exit 0

as_root=()
if [ "$(id -u)" -ne 0 ]; then as_root=(sudo); fi
echo "smacfit: installing ${missing[*]}" >&2
"${as_root[@]}" apt-get update -qq
DEBIAN_FRONTEND=noninteractive "${as_root[@]}" apt-get install -y -qq --no-install-recommends "${missing[@]}"
