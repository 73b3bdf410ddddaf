#!/usr/bin/env bash
# Builds the libFuzzer targets (clang, ASan+UBSan) into ./build-fuzz and runs each mesh format's
# or input file kind's fuzzer for SECONDS (default 60) from the seed corpus in
# tests/fuzz_corpus/FORMAT.
# Usage: scripts/fuzz.sh [SECONDS] [FORMAT...]
#   formats: stl obj ply off (text; seeds in tests/fuzz_corpus/FORMAT) and gltf glb fbx 3mf dae
#   (binary / container formats; seeded from the assimp-testmodels files with that extension,
#   up to 64 KiB, copied to build-fuzz/seeds/FORMAT), and 3mfmodel (the 3MF model part's XML,
#   wrapped in an intact package by the target); and Sightline's own input files (plan_json,
#   viewpoints, camera, manifest: fuzz/input_readers.hpp, seeds in tests/fuzz_corpus/KIND).
#   The 3MF formats are seeded with the .3mf test
#   models plus the small (<= 16 KiB) OBJ, PLY, STL, OFF, 3DS, X and COLLADA test models
#   exported to 3MF by assimp (fuzz/seeds_3mf.cpp). Default: all.
# Run inside build-fuzz/corpus/KIND with `-runs=0` to replay a corpus without fuzzing.
# New corpus entries go to build-fuzz/corpus/FORMAT (not committed); crashes to
# build-fuzz/crashes/FORMAT. Copy a fixed crasher to tests/data/crashers/ so the regular suite
# (test_crashers.cpp) keeps loading it. Environment: FUZZ_ARGS, extra libFuzzer flags (e.g.
# "-fork=1 -ignore_crashes=1 -ignore_ooms=1 -ignore_timeouts=1" to keep fuzzing for the whole
# time after a finding, collecting every crash file).
set -euo pipefail
cd "$(dirname "$0")/.."
SECONDS_PER_FORMAT=${1:-60}
shift || true
FORMATS=("$@")
((${#FORMATS[@]})) || FORMATS=(stl obj ply off gltf glb fbx 3mf 3mfmodel dae plan_json viewpoints camera manifest)
# The mesh formats' binaries are fuzz_mesh_FORMAT, the input kinds' fuzz_KIND.
target_of() {
  case $1 in plan_json | viewpoints | camera | manifest) echo "fuzz_$1" ;; *) echo "fuzz_mesh_$1" ;; esac
}
MODELS=${ASSIMP_MODELS:-/usr/share/assimp/models}  # Debian assimp-testmodels

BUILD=build-fuzz
# Fuzzer-only tree: tests, renderer output and benchmarks are not needed, only the targets.
cmake -S . -B "$BUILD" -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo \
  -DCMAKE_C_COMPILER=clang -DCMAKE_CXX_COMPILER=clang++ \
  -DSIGHTLINE_FUZZ=ON -DSIGHTLINE_BUILD_TESTS=OFF >/dev/null
targets=()
for f in "${FORMATS[@]}"; do targets+=("$(target_of "$f")"); done
[[ " ${FORMATS[*]} " == *" 3mf"* ]] && targets+=(fuzz_seeds_3mf)
cmake --build "$BUILD" --target "${targets[@]}"

# Leaks are findings too; abort on the first UBSan report so it becomes a crash file.
export ASAN_OPTIONS=${ASAN_OPTIONS:-halt_on_error=1:detect_leaks=1:abort_on_error=1}
export UBSAN_OPTIONS=${UBSAN_OPTIONS:-halt_on_error=1:print_stacktrace=1:suppressions=$PWD/scripts/ubsan.supp}
# assimp's own leaks on malformed files are suppressed (see the file); ours are findings.
export LSAN_OPTIONS=${LSAN_OPTIONS:-suppressions=$PWD/scripts/lsan.supp:print_suppressions=0}
status=0
for f in "${FORMATS[@]}"; do
  mkdir -p "$BUILD/corpus/$f" "$BUILD/crashes/$f"
  seeds=("tests/fuzz_corpus/$f")
  if [[ $f == 3mf || $f == 3mfmodel ]]; then
    seeds=("$BUILD/seeds/$f")
    # Not models/invalid/: deliberately broken files (OutOfMemory.off takes GBs in assimp).
    mapfile -d '' inputs < <(find "$MODELS" -type f -not -path '*/invalid/*' \( -iname '*.3mf' -o \( -size -16385c \( \
      -iname '*.obj' -o -iname '*.ply' -o -iname '*.stl' -o -iname '*.off' -o -iname '*.3ds' \
      -o -iname '*.x' -o -iname '*.dae' \) \) \) -print0 | sort -z)
    # Both kinds are written; this run keeps its own (so 3mf and 3mfmodel may run at once).
    # Leak checks off: this is assimp's exporter, not code under test.
    tmp="$BUILD/seeds/.tmp-$f-$$"
    rm -rf "$tmp" "$BUILD/seeds/$f"
    ASAN_OPTIONS=detect_leaks=0 "$BUILD/fuzz/fuzz_seeds_3mf" "$tmp/3mf" "$tmp/3mfmodel" \
      "${inputs[@]}" 2>/dev/null >/dev/null
    mv "$tmp/$f" "$BUILD/seeds/$f" && rm -rf "$tmp"
    find "$BUILD/seeds/$f" -type f -size +65536c -delete
    echo "fuzz: $f: $(find "$BUILD/seeds/$f" -type f | wc -l) seeds (3MF test models and exports)" >&2
  elif [[ ! -d "tests/fuzz_corpus/$f" ]]; then
    # Real files from assimp's own test models; larger ones would only slow every mutation.
    seeds=("$BUILD/seeds/$f")
    rm -rf "$BUILD/seeds/$f" && mkdir -p "$BUILD/seeds/$f"
    n=0
    while IFS= read -r -d '' m; do
      cp "$m" "$BUILD/seeds/$f/seed-$((n++)).$f"
    done < <(find "$MODELS" -type f -iname "*.$f" -size -65537c -print0 | sort -z)
    ((n)) || { echo "fuzz: no $f seed under $MODELS (install assimp-testmodels)" >&2; exit 1; }
    echo "fuzz: $f: $n seeds from $MODELS" >&2
  fi
  echo "fuzz: $f for ${SECONDS_PER_FORMAT}s" >&2
  # The target removes each input's scratch file after loading it; a job process that dies
  # inside a load (a finding) cannot, so the scratch files live in a folder removed afterwards.
  scratch="$BUILD/tmp/$f"
  rm -rf "$scratch" && mkdir -p "$scratch"
  # -rss_limit_mb: an input that needs more than this is a finding (allocation from a header).
  TMPDIR="$PWD/$scratch" "$BUILD/fuzz/$(target_of "$f")" -max_total_time="$SECONDS_PER_FORMAT" -rss_limit_mb=2048 \
    -timeout=20 -max_len=65536 -print_final_stats=1 ${FUZZ_ARGS:-} \
    -artifact_prefix="$BUILD/crashes/$f/" "$BUILD/corpus/$f" "${seeds[@]}" || status=1
  rm -rf "$scratch"
done
exit $status
