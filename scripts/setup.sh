#!/usr/bin/env bash
# Install what shadowvol needs on Debian 12 (only what is missing), then configure and build.
# Usage: scripts/setup.sh [BUILD_DIR] [extra cmake args...]
set -euo pipefail
here=$(cd "$(dirname "$0")/.." && pwd)
build=${1:-"$here/build"}
shift || true

packages=(build-essential cmake ninja-build pkg-config
  libocct-foundation-dev libocct-modeling-data-dev libocct-modeling-algorithms-dev
  libocct-data-exchange-dev libocct-ocaf-dev libocct-visualization-dev
  libglm-dev libgtest-dev libgmock-dev libbenchmark-dev libtbb-dev libpng-dev
  libcli11-dev nlohmann-json3-dev libfmt-dev povray python3 gnuplot-nox
  python3-dev pybind11-dev python3-numpy freecad python3-dask python3-distributed)
# python3-dev, pybind11-dev: the Python module (python/); python3-numpy: its typed calls' arrays;
# freecad: its plugin's test (freecadcmd); python3-dask, python3-distributed: shadowvol.batch
# (python/shadowvol/batch.py, docs/batch.md).
# -DSV_FUZZ=ON: the libFuzzer build needs clang and its runtime libraries (libclang_rt.fuzzer).
fuzz=0
for a in "$@"; do [ "$a" = "-DSV_FUZZ=ON" ] && fuzz=1; done
[ "$fuzz" -eq 0 ] || packages+=(clang-14 libclang-rt-14-dev)

missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -gt 0 ]; then
  echo "setup: installing ${missing[*]}"
  sudo_cmd=""
  [ "$(id -u)" -eq 0 ] || sudo_cmd="sudo"
  $sudo_cmd apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $sudo_cmd apt-get install -y -qq --no-install-recommends "${missing[@]}"
fi

if [ ! -f "$build/build.ninja" ]; then
  if [ "$fuzz" -eq 1 ]; then
    CC=clang-14 CXX=clang++-14 cmake -S "$here" -B "$build" -G Ninja "$@"
  else
    cmake -S "$here" -B "$build" -G Ninja "$@"
  fi
fi
cmake --build "$build" -j "$(nproc)"
