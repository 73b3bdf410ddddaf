#!/usr/bin/env bash
# Peak memory of a plan on generated meshes, measured with GNU time (/usr/bin/time -v).
# Usage: benchmarks/memory.sh [TRIANGLES...]   (default: 1000000 5000000)
# Environment: BUILD_DIR (default build), WORK (scratch folder, default a fresh mktemp -d),
# PLAN_FLAGS (default below: bounded guard count and time so it finishes in minutes; the
# memory is dominated by the mesh, BVH and patches, which these flags do not shrink).
# Prints one line per size: triangles, patches, peak RSS (MiB), MiB per million triangles.
set -euo pipefail
cd "$(dirname "$0")/.."
BUILD_DIR=${BUILD_DIR:-build}
SIZES=("$@")
((${#SIZES[@]})) || SIZES=(1000000 5000000)
PLAN_FLAGS=${PLAN_FLAGS:---max-range 20 --max-guards 20 --time-limit 30 --no-render}
WORK=${WORK:-$(mktemp -d)}
[[ -x /usr/bin/time ]] || { echo "memory: /usr/bin/time missing (scripts/setup.sh installs it)" >&2; exit 1; }
cmake --build "$BUILD_DIR" --target sightline gen_mesh >/dev/null

printf "%12s %10s %12s %14s %10s\n" triangles patches peak_MiB MiB_per_Mtri wall_s
for n in "${SIZES[@]}"; do
  mesh="$WORK/m$n.ply"
  [[ -f "$mesh" ]] || "$BUILD_DIR/benchmarks/gen_mesh" "$mesh" "$n" >/dev/null
  # shellcheck disable=SC2086  # PLAN_FLAGS is a list of flags on purpose
  /usr/bin/time -v "$BUILD_DIR/sightline" plan "$mesh" -o "$WORK/out$n" $PLAN_FLAGS \
    >"$WORK/plan$n.log" 2>"$WORK/time$n.log" || { cat "$WORK/time$n.log" >&2; exit 1; }
  kb=$(awk -F': ' '/Maximum resident set size/ {print $2}' "$WORK/time$n.log")
  wall=$(awk -F': ' '/Elapsed \(wall clock\)/ {print $2}' "$WORK/time$n.log")
  # plan.json is indented one key per line: "triangles" is input.triangles, the "count" after
  # "patches" is patches.count.
  tris=$(grep -m1 '"triangles"' "$WORK/out$n/plan.json" | tr -dc 0-9)
  patches=$(awk '/"patches": \{/ {f=1} f && /"count"/ {gsub(/[^0-9]/, ""); print; exit}' "$WORK/out$n/plan.json")
  awk -v t="$tris" -v p="$patches" -v kb="$kb" -v w="$wall" \
    'BEGIN { printf "%12d %10d %12.0f %14.0f %10s\n", t, p, kb/1024, kb/1024/(t/1e6), w }'
done
