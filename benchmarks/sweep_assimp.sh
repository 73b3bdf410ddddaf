#!/usr/bin/env bash
# Plans every model of Debian's assimp-testmodels that loads and checks each plan
# independently (benchmarks/guard_winding: guards with |winding number| > 0.5, unreachable
# guards, surface seen only by them). Writes one CSV row per model.
# Usage: benchmarks/sweep_assimp.sh [BUILD_DIR] [OUT.csv] [TIME_LIMIT_S]
# Environment: MODELS (default /usr/share/assimp/models), JOBS filter regex (default all),
# THREADS (default 1), MAX_TRIANGLES (default 0 = no cap: larger models get a "skipped" row,
# from `sightline info --json`).
set -uo pipefail
BUILD=${1:-build}
OUT=${2:-sweep.csv}
LIMIT=${3:-20}
MODELS=${MODELS:-/usr/share/assimp/models}
TMP=$(mktemp -d)
trap 'rm -rf "$TMP"' EXIT
echo "model,status,triangles,guards,inside,unreachable,lost_area,coverage,seconds" > "$OUT"
find "$MODELS" -type f \( -iname '*.obj' -o -iname '*.stl' -o -iname '*.ply' -o -iname '*.off' \
  -o -iname '*.3ds' -o -iname '*.dae' -o -iname '*.fbx' -o -iname '*.gltf' -o -iname '*.glb' \
  -o -iname '*.blend' -o -iname '*.lwo' -o -iname '*.ase' -o -iname '*.ac' -o -iname '*.x' \
  -o -iname '*.nff' -o -iname '*.amf' -o -iname '*.ifc' -o -iname '*.ms3d' -o -iname '*.md2' \
  -o -iname '*.md3' -o -iname '*.mdl' -o -iname '*.cob' -o -iname '*.irr' -o -iname '*.3mf' \
  -o -iname '*.m3d' -o -iname '*.ogex' -o -iname '*.smd' -o -iname '*.q3o' -o -iname '*.b3d' \) \
  | grep -E "${JOBS:-.}" | sort |
  # Interleave the folders (the first model of each, then the second, ...) so that a sweep cut
  # short still covers every format.
  awk -F/ '{d = $0; sub(/\/[^\/]*$/, "", d); printf "%06d\t%s\n", n[d]++, $0}' | sort | cut -f2- |
  while read -r model; do
  rel=${model#"$MODELS"/}
  out="$TMP/plan"
  if [[ ${MAX_TRIANGLES:-0} -gt 0 ]]; then
    tris=$(timeout 60 "$BUILD/sightline" info "$model" --json 2>/dev/null |
      python3 -c "import json,sys; print(json.load(sys.stdin)['triangles'])" 2>/dev/null)
    if [[ -n "$tris" && "$tris" -gt "$MAX_TRIANGLES" ]]; then
      echo "\"$rel\",skipped_over_${MAX_TRIANGLES}_triangles,$tris,,,,,," >> "$OUT"
      continue
    fi
  fi
  rm -rf "$out"
  start=$(date +%s.%N)
  timeout -k 5 $((LIMIT * 3 + 30)) "$BUILD/sightline" plan "$model" -o "$out" --no-render --quiet \
    --time-limit "$LIMIT" --threads "${THREADS:-1}" >/dev/null 2>"$TMP/err"
  rc=$?
  secs=$(echo "$(date +%s.%N) - $start" | bc)
  if [[ $rc -ne 0 || ! -f "$out/plan.json" ]]; then
    echo "\"$rel\",load_failed_or_error_$rc,,,,,,,$secs" >> "$OUT"
    continue
  fi
  read -r status tris cov < <(python3 -c "
import json,sys; j=json.load(open('$out/plan.json'))
print(j['status'], j['input']['triangles'], j['coverage']['fraction'])")
  w=$(timeout 300 "$BUILD/benchmarks/guard_winding" "$model" "$out/plan.json" 2>/dev/null)
  read -r _ guards _ inside _ unreach _ lost <<<"$w"
  echo "\"$rel\",$status,$tris,$guards,$inside,$unreach,$lost,$cov,$secs" >> "$OUT"
done
