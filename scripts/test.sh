#!/usr/bin/env bash
# Checks the formatting of the lines changed since the last commit (scripts/check-format.sh) and
# the names the unity build's batches would see twice (scripts/check-unity-names.py),
# sets up (packages + a Release build of every target in ./build: CLI, tests, Python module,
# benchmarks; a unity build, see scripts/setup.sh), runs the whole test suite with CTest, then
# builds the suite again under AddressSanitizer + UndefinedBehaviorSanitizer in ./build-asan and
# runs it there too. The CLI the tests spawn is the instrumented one in that tree.
# Environment: BUILD_DIR (default build), ASAN_BUILD_DIR (default build-asan),
# SIGHTLINE_SKIP_ASAN=1 for a quick local run (Release only), SIGHTLINE_FORMAT_BASE (see
# scripts/check-format.sh).
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/check-format.sh
# Names two files of one target define alike would clash in the unity build's batches.
scripts/check-unity-names.py
# The layers scripts/setup.sh leaves out of a CLI-only build, switched on in case it made one.
SIGHTLINE_TARGETS=all scripts/setup.sh -DSIGHTLINE_BUILD_TESTS=ON -DSIGHTLINE_PYTHON=ON \
  -DSIGHTLINE_BUILD_BENCHMARKS=ON
ctest --test-dir "${BUILD_DIR:-build}" --output-on-failure --parallel "$(nproc)" --no-tests=error

if [[ "${SIGHTLINE_SKIP_ASAN:-0}" == 1 ]]; then
  echo "test: SIGHTLINE_SKIP_ASAN=1, sanitizer run skipped" >&2
  exit 0
fi
ASAN_BUILD_DIR=${ASAN_BUILD_DIR:-build-asan}
# -O1 -g1 (line tables only), as the sanitizer docs advise: reports keep file:line stacks, and
# the build takes about half the compiler time of -O2 -g (measured per file: cmd_info.cpp 48.9 ->
# 28.2 s, test_batch.cpp 62.6 -> 29.4 s, planner.cpp 11.5 -> 6.4 s of user time), which keeps CI
# inside its 30 minutes.
SIGHTLINE_SKIP_APT=1 SIGHTLINE_TARGETS=all BUILD_DIR="$ASAN_BUILD_DIR" scripts/setup.sh \
  -DSIGHTLINE_SANITIZE=ON -DCMAKE_BUILD_TYPE=RelWithDebInfo -DSIGHTLINE_BUILD_BENCHMARKS=OFF \
  "-DCMAKE_CXX_FLAGS_RELWITHDEBINFO=-O1 -g1 -DNDEBUG"
# Any report fails the test that triggered it (child CLI processes inherit these).
# Suppressions cover third-party code only; see the file for why each entry is there.
export ASAN_OPTIONS="halt_on_error=1:detect_leaks=1:abort_on_error=0:strict_string_checks=1:detect_stack_use_after_return=1"
export UBSAN_OPTIONS="halt_on_error=1:print_stacktrace=1:suppressions=$PWD/scripts/ubsan.supp"
export LSAN_OPTIONS="suppressions=$PWD/scripts/lsan.supp:print_suppressions=0"
# -LE recipe|browser: run once, in the Release pass. The Slurm / GNU parallel recipe tests
# (tests/recipes/) only drive the CLI, whose batch code test_batch.cpp already runs under ASan
# here; the browser tests drive headless Chromium over report.html, whose writer the report
# tests run under ASan here.
ctest --test-dir "$ASAN_BUILD_DIR" --output-on-failure --parallel "$(nproc)" -LE "recipe|browser" \
  --no-tests=error
