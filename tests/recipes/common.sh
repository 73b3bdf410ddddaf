# Shared by the batch recipe tests (sourced): the 9-input folder, the one-machine reference
# batch and the summary checks. Every helper fails the test through `fail`.
# Needs: SIGHTLINE (the CLI), WORK (a scratch folder), TIME_LIMIT.
# TIME_LIMIT: a cube plan takes 0.3 s of CPU and about 1 s of wall time, but on the shared
# 2-core machine (load 15, the reference batch and the recipe at once) cubes took up to 9 s, so
# the comparisons use 20 s (10 s was too tight once). The heavy input runs to the limit whatever
# it is; the tests keep the number of its runs small.

fail() {
  echo "FAIL: $*" >&2
  exit 1
}

# Progress on stderr with the seconds since the test started (shown by ctest on failure).
note() {
  echo "[${SECONDS}s] $*" >&2
}

# A unit cube as OBJ, shifted by $1 along x so every file has different content.
cube_obj() {
  local x=$1 i
  for i in 0 1 2 3 4 5 6 7; do
    echo "v $((x + (i & 1))) $(((i >> 1) & 1)) $(((i >> 2) & 1))"
  done
  printf 'f 1 3 4 2\nf 5 6 8 7\nf 1 2 6 5\nf 3 7 8 4\nf 1 5 7 3\nf 2 4 8 6\n'
}

# $2 copies of one planar face with $1 corners on a circle (assimp allows 32,767 per face): its
# ear-clipping triangulation is quadratic in the corner count, so 12 faces of 30,000 corners
# keep the load alone busy for about a minute of CPU (measured: 6 s per face on the 2-core
# build machine) from a 1.5 MB file, far past any --time-limit used here: the batch must kill it
# (status timeout) on any machine.
heavy_obj() {
  awk -v n="$1" -v faces="$2" 'BEGIN {
    for (i = 0; i < n; ++i) printf "v %.9f %.9f 0\n", cos(6.283185307179586 * i / n), sin(6.283185307179586 * i / n)
    for (k = 0; k < faces; ++k) { printf "f"; for (i = 1; i <= n; ++i) printf " %d", i; printf "\n" }
  }'
}

# WORK/models: 9 inputs whose sorted order (the batch index) is m0 ... m8.
# Shard K of 3 takes indices K-1, K+2, K+5: shard 2 is m1 (ok), m4 (timeout), m7 (ok).
make_models() {
  local d="$WORK/models" i
  mkdir -p "$d"
  for i in 0 1 3 5 6 7 8; do cube_obj "$i" >"$d/m$i-cube.obj"; done
  printf 'this is not a mesh\n\001\002\003 f 9 9 9\n' >"$d/m2-broken.obj"
  heavy_obj 30000 12 >"$d/m4-heavy.obj"
}

# name,status of every row of summary.csv $1, sorted (names and statuses have no commas).
name_status() {
  tail -n +2 "$1" | cut -d, -f2,3 | sort
}

# The one-machine batch of the same folder with the recipe's flags, into WORK/reference: started
# in the background (it runs beside the recipe, saving one time limit of wall time) and checked
# by finish_reference.
start_reference() {
  (cd "$WORK" && exec "$SIGHTLINE" batch models/ -o reference --jobs 2 --time-limit "$TIME_LIMIT" \
    --max-range 5 --no-render >reference.log 2>&1) &
  REFERENCE_PID=$!
}

# For the EXIT trap: a failing test must not leave the reference batch running.
kill_reference() {
  [[ -n "${REFERENCE_PID:-}" ]] || return 0
  kill "$REFERENCE_PID" 2>/dev/null || true
  wait "$REFERENCE_PID" 2>/dev/null || true
}

finish_reference() {
  local code=0
  wait "$REFERENCE_PID" || code=$?
  REFERENCE_PID=""
  [[ $code -eq 3 ]] || fail "reference batch exited $code, expected 3 (one failed, one timeout)"
  # Known answers, so the comparisons below cannot pass vacuously.
  local expected
  expected=$(printf '%s\n' m0-cube.obj,ok m1-cube.obj,ok m2-broken.obj,failed m3-cube.obj,ok \
    m4-heavy.obj,timeout m5-cube.obj,ok m6-cube.obj,ok m7-cube.obj,ok m8-cube.obj,ok)
  if [[ "$(name_status "$WORK/reference/summary.csv")" != "$expected" ]]; then
    cat "$WORK/reference/summary.csv" >&2
    fail "reference statuses: $(name_status "$WORK/reference/summary.csv" | tr '\n' ' ')"
  fi
}

# Checks that merged summary.csv $1 has 9 rows with the reference's statuses.
same_as_reference() {
  local rows
  rows=$(tail -n +2 "$1" | wc -l)
  [[ $rows -eq 9 ]] || fail "$1 has $rows rows, expected 9"
  if [[ "$(name_status "$1")" != "$(name_status "$WORK/reference/summary.csv")" ]]; then
    cat "$1" >&2
    fail "$1 statuses differ from the one-machine batch: $(name_status "$1" | tr '\n' ' ')"
  fi
}

# The `skipped` column (the last one) of row NAME in summary.csv $1.
skipped_of() {
  awk -F, -v n="$2" '$2 == n { print $NF }' "$1"
}
