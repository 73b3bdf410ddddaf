#!/usr/bin/env bash
# Installs the Debian packages Sightline needs (only the missing ones: those of the tests, the
# Python module and the benchmarks too), configures ./build (Release) and builds the `sightline`
# CLI, all the README's first command needs. scripts/test.sh builds the rest.
# Usage: scripts/setup.sh [extra cmake -D options]
# Environment: BUILD_DIR (default build), SIGHTLINE_SKIP_APT=1 to skip package installation,
# SIGHTLINE_TARGETS (default sightline; "all" builds every target).
set -euo pipefail
cd "$(dirname "$0")/.."

PACKAGES=(
  build-essential cmake ninja-build pkg-config
  libembree-dev libassimp-dev libtbb-dev libeigen3-dev libosmesa6-dev
  libnanoflann-dev nlohmann-json3-dev libcli11-dev libspdlog-dev libtomlplusplus-dev
  libpng-dev libstb-dev catch2 assimp-testmodels chromium
  # The LP relaxation of set cover (guard lower bound).
  coinor-libclp-dev
  # Hardening: libFuzzer and the sanitizer runtimes for scripts/fuzz.sh (clang), GNU time for
  # benchmarks/memory.sh (peak RSS).
  clang libclang-rt-14-dev time
  # scripts/check-format.sh (CI): clang-format on the lines a change touches.
  clang-format
  # Missions (sightline export): WGS84 geodesy; the tests' XML parser and GDAL's ogrinfo.
  libgeographiclib-dev libpugixml-dev gdal-bin
  # Batch recipes run for real (tests/recipes/): a one-node Slurm (scripts/slurm-local.sh) and
  # GNU parallel.
  slurm-wlm munge parallel
  # The zip (3MF) precheck: minizip (the zip reader assimp uses) and zlib's CRC-32.
  libminizip-dev zlib1g-dev
  # The Python module (python/) and its tests, for Debian's python3.
  pybind11-dev python3-dev python3-numpy python3-pytest
  # report.html's 3D view: three.js r111 (inlined into the page) and meshoptimizer (display
  # simplification of large meshes).
  libjs-three libmeshoptimizer-dev
)

if [[ "${SIGHTLINE_SKIP_APT:-0}" != 1 ]]; then
  missing=()
  for p in "${PACKAGES[@]}"; do
    dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
  done
  if ((${#missing[@]})); then
    echo "setup: installing ${missing[*]}" >&2
    SUDO=""
    [[ $(id -u) -ne 0 ]] && SUDO="sudo"
    $SUDO apt-get update -qq
    DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}"
  fi
fi

BUILD_DIR=${BUILD_DIR:-build}
cmake -S . -B "$BUILD_DIR" -G Ninja -DCMAKE_BUILD_TYPE=Release "$@"
targets=${SIGHTLINE_TARGETS:-sightline}
# shellcheck disable=SC2086  # several targets may be named, space-separated
cmake --build "$BUILD_DIR" --parallel "$(nproc)" --target $targets
