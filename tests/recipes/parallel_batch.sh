#!/usr/bin/env bash
# The GNU parallel recipe of docs/batch.md, run as written (the lines between its markers) over
# 9 inputs (one broken, one past the time limit), compared with a one-machine batch. Usage: parallel_batch.sh SIGHTLINE SOURCE_DIR
# Exit 77 (CTest SKIP_RETURN_CODE) when GNU parallel is not installed.
set -euo pipefail
SIGHTLINE=$(realpath "$1")
SRC=$(realpath "$2")
source "$SRC/tests/recipes/common.sh"

if ! parallel --version 2>/dev/null | grep -q "GNU parallel"; then
  echo "SKIP: GNU parallel not installed (Debian parallel, see scripts/setup.sh)" >&2
  exit 77
fi

recipe=$(sed -n '/^<!-- begin parallel recipe -->$/,/^<!-- end parallel recipe -->$/p' \
  "$SRC/docs/batch.md" | sed '1,2d;$d' | sed '$d')
[[ "$recipe" == *"--time-limit 600"* ]] || fail "the doc's parallel recipe lost its --time-limit 600"
export TIME_LIMIT=20
# The only change: the time limit, so the heavy input is killed in seconds.
recipe=${recipe//--time-limit 600/--time-limit $TIME_LIMIT}

WORK=$(mktemp -d "${TMPDIR:-/tmp}/sightline-parallel-test.XXXXXX")
trap 'kill_reference; rm -rf "$WORK"' EXIT
export PATH="$(dirname "$SIGHTLINE"):$PATH"
make_models
start_reference

cd "$WORK"
run_recipe() {
  # Shards with a failed input exit 3, so parallel exits non-zero: the summary is the verdict.
  bash -c "$recipe" >recipe.log 2>&1 || true
}
run_recipe
note "recipe done"
finish_reference
note "reference done"
same_as_reference out/summary.csv
for k in 1 2 3 4; do
  [[ -f "out/shard-$k/summary.csv" ]] || fail "no out/shard-$k/summary.csv (see recipe.log)"
done
# index.html of the merge links into the shard folders.
grep -q 'shard-4/' out/index.html || fail "out/index.html does not link into the shards"
# (Resuming is checked by slurm_batch.sh; a rerun here would cost another time limit.)
echo "parallel recipe: 9 rows as the one-machine batch"
