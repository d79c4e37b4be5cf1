#!/usr/bin/env bash
# Installs the Debian 12 packages qflow needs to build, test and chart, and any packages given
# as arguments.
# Quick when everything is present: apt-get runs only for what is missing.
set -euo pipefail

packages=(
  build-essential cmake pkg-config
  libeigen3-dev libfftw3-dev libsundials-dev libhdf5-dev
  libgtest-dev libbenchmark-dev
  libtomlplusplus-dev libcli11-dev nlohmann-json3-dev librandom123-dev
  libopenmpi-dev openmpi-bin   # MPI: comparisons, ensembles and sph runs over ranks (optional at configure time)
  libkainjow-mustache-dev   # the report's page template (header-only)
  gnuplot-nox
  chromium    # the report's rendering test (headless)
)
packages+=("$@")  # extra packages a script needs (scripts/fuzz.sh: clang)

missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done

if [ ${#missing[@]} -eq 0 ]; then
  exit 0
fi

echo "install-deps: installing ${missing[*]}" >&2
sudo_cmd=()
[ "$(id -u)" -eq 0 ] || sudo_cmd=(sudo)
export DEBIAN_FRONTEND=noninteractive
"${sudo_cmd[@]}" apt-get update -qq
"${sudo_cmd[@]}" apt-get install -y -qq --no-install-recommends "${missing[@]}"
