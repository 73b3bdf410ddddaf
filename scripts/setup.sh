#!/usr/bin/env bash
# Installs the Debian packages Sightline needs (only the missing ones), configures ./build
# (Release) and builds the `sightline` CLI: all the README's first command needs, and only its
# packages. With SIGHTLINE_TARGETS=all (scripts/test.sh) it installs the packages of the tests,
# the Python module, the benchmarks and CI too, and builds every target.
# A build folder that does not exist yet is configured as a unity build (CMakeLists.txt,
# SIGHTLINE_UNITY: about a third of the compiler time of a file-by-file build) and, for the CLI
# alone, without the tests, the Python module and the benchmarks; an existing folder keeps its
# settings.
# Usage: scripts/setup.sh [extra cmake -D options]
# Environment: BUILD_DIR (default build), SIGHTLINE_SKIP_APT=1 to skip package installation,
# SIGHTLINE_TARGETS (default sightline; "all" builds every target), SIGHTLINE_UNITY (ON/OFF:
# overrides the unity setting, also of an existing folder; OFF for incremental work).
set -euo pipefail
cd "$(dirname "$0")/.."

# What the CLI needs to build and run.
PACKAGES=(
  build-essential cmake ninja-build pkg-config
  libembree-dev libassimp-dev libtbb-dev libeigen3-dev libosmesa6-dev
  libnanoflann-dev nlohmann-json3-dev libcli11-dev libtomlplusplus-dev
  libpng-dev libstb-dev
  # The LP relaxation of set cover (guard lower bound).
  coinor-libclp-dev
  # Missions (sightline export): WGS84 geodesy.
  libgeographiclib-dev
  # The zip (3MF) precheck: minizip (the zip reader assimp uses), zlib's CRC-32 and pugixml for
  # the 3MF relationships.
  libminizip-dev zlib1g-dev libpugixml-dev
  # report.html's 3D view: three.js r111 (inlined into the page) and meshoptimizer (display
  # simplification of large meshes).
  libjs-three libmeshoptimizer-dev
)
# What the tests, the Python module and CI add (SIGHTLINE_TARGETS=all).
TEST_PACKAGES=(
  catch2 assimp-testmodels chromium
  # Hardening: libFuzzer and the sanitizer runtimes for scripts/fuzz.sh (clang), GNU time for
  # benchmarks/memory.sh (peak RSS).
  clang libclang-rt-14-dev time
  # scripts/check-format.sh (CI): clang-format on the lines a change touches.
  clang-format
  # Mission tests: GDAL's ogrinfo reads the exported files.
  gdal-bin
  # Batch recipes run for real (tests/recipes/): a one-node Slurm (scripts/slurm-local.sh) and
  # GNU parallel.
  slurm-wlm munge parallel
  # The Python module (python/) and its tests, for Debian's python3.
  pybind11-dev python3-dev python3-numpy python3-pytest
)
targets=${SIGHTLINE_TARGETS:-sightline}
[[ "$targets" == sightline ]] || PACKAGES+=("${TEST_PACKAGES[@]}")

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
configure=()
if [[ ! -f "$BUILD_DIR/CMakeCache.txt" ]]; then
  configure+=(-DSIGHTLINE_UNITY=ON)
  if [[ "$targets" == sightline ]]; then
    configure+=(-DSIGHTLINE_BUILD_TESTS=OFF -DSIGHTLINE_PYTHON=OFF -DSIGHTLINE_BUILD_BENCHMARKS=OFF)
  fi
fi
[[ -n "${SIGHTLINE_UNITY:-}" ]] && configure+=("-DSIGHTLINE_UNITY=$SIGHTLINE_UNITY")
cmake -S . -B "$BUILD_DIR" -G Ninja -DCMAKE_BUILD_TYPE=Release "${configure[@]}" "$@"
# shellcheck disable=SC2086  # several targets may be named, space-separated
cmake --build "$BUILD_DIR" --parallel "$(nproc)" --target $targets
