#!/usr/bin/env bash
# The Slurm array recipe of docs/batch.md, run for real on a one-node Slurm on localhost
# (scripts/slurm-local.sh): scripts/slurm-batch.sbatch as 3 shards over 9 inputs (one broken,
# one past the time limit), the doc's afterany batch-merge job, then a cancelled shard
# resubmitted. Usage: slurm_batch.sh SIGHTLINE SOURCE_DIR
# Exit 77 (CTest SKIP_RETURN_CODE) only when it cannot run here: not root, or no Slurm/munge.
set -euo pipefail
SIGHTLINE=$(realpath "$1")
SRC=$(realpath "$2")
source "$SRC/tests/recipes/common.sh"

if [[ $(id -u) -ne 0 ]]; then
  echo "SKIP: needs root to run slurmd (CI runs as root)" >&2
  exit 77
fi
for b in sbatch squeue scancel slurmctld slurmd munged; do
  if ! command -v "$b" >/dev/null && [[ ! -x "/usr/sbin/$b" ]]; then
    echo "SKIP: '$b' not installed (Debian slurm-wlm and munge, see scripts/setup.sh)" >&2
    exit 77
  fi
done

# The doc shows the script verbatim: the copy there must be the file run here.
doc_copy=$(sed -n '/^<!-- begin scripts\/slurm-batch.sbatch -->$/,/^<!-- end scripts\/slurm-batch.sbatch -->$/p' \
  "$SRC/docs/batch.md" | sed '1,2d;$d' | sed '$d')
[[ "$doc_copy" == "$(cat "$SRC/scripts/slurm-batch.sbatch")" ]] ||
  fail "docs/batch.md's copy of scripts/slurm-batch.sbatch differs from the file"

WORK=$(mktemp -d "${TMPDIR:-/tmp}/sightline-slurm-test.XXXXXX")
SLURM_DIR="$WORK/slurm"
cleanup() {
  kill_reference
  "$SRC/scripts/slurm-local.sh" stop "$SLURM_DIR" || echo "warning: slurm-local stop failed" >&2
  rm -rf "$WORK"
}
trap cleanup EXIT
eval "$("$SRC/scripts/slurm-local.sh" start "$SLURM_DIR")"
note "slurm up: $SLURM_CONF"
export PATH="$(dirname "$SIGHTLINE"):$PATH:/usr/sbin"  # the jobs inherit it (sbatch --export=ALL)

# One input at a time per shard, so the cancel below lands while m4 runs (for the whole
# TIME_LIMIT) with m1 done and m7 not started.
export TIME_LIMIT=20 JOBS=1
make_models
start_reference

# Waits (at most $1 seconds) until none of the jobs $2... is pending, running or completing.
wait_jobs() {
  local bound=$1 left
  shift
  for _ in $(seq $((bound * 5))); do
    left=$(squeue -h -j "$(
      IFS=,
      echo "$*"
    )" -t PD,CF,R,CG,S -o %i 2>/dev/null || true)
    [[ -z "$left" ]] && return 0
    sleep 0.2
  done
  squeue >&2 || true
  fail "jobs $* still not finished after ${bound}s"
}

# The recipe's shard job with sbatch's own overrides for this 2-CPU node and short test.
submit_shards() {
  sbatch --parsable --cpus-per-task=1 --time=5 "$@" "$SRC/scripts/slurm-batch.sbatch"
}

# 1. The whole array, then the doc's merge job (afterany: shards with failures exit 3).
cd "$WORK"
jobid=$(submit_shards --array=1-3)
merge=$(sbatch --parsable --dependency=afterany:"$jobid" --wrap "sightline batch-merge out/shard-* -o out")
wait_jobs 90 "$jobid" "$merge"
note "array $jobid and merge job $merge done"
finish_reference
note "reference done"
[[ -f out/summary.csv ]] || fail "batch-merge wrote no out/summary.csv (see $(ls slurm-"$merge".out))"
same_as_reference out/summary.csv
for k in 1 2 3; do
  [[ $(tail -n +2 "out/shard-$k/summary.csv" | wc -l) -eq 3 ]] || fail "shard $k has not 3 rows"
done

# 2. Cancel shard 2 while m4 runs (m1 done, m7 not started), then resubmit only that shard.
# TIME_LIMIT 10 here (both submissions of this round must agree, it is a plan argument): m4 still
# runs far longer than the cancel takes, and fewer processes compete than in step 1.
export OUT=out2 TIME_LIMIT=10
jobid=$(submit_shards --array=1-3)
for _ in $(seq 300); do
  [[ -f out2/shard-2/m4-heavy.obj/plan.log ]] &&
    name_status out2/shard-2/summary.csv 2>/dev/null | grep -qx m1-cube.obj,ok && break
  sleep 0.2
done
[[ -f out2/shard-2/m4-heavy.obj/plan.log ]] || fail "shard 2 never started m4"
note "m4 running in shard 2: scancel ${jobid}_2"
scancel "${jobid}_2"
wait_jobs 60 "$jobid"
note "array $jobid ended"
s2=$(name_status out2/shard-2/summary.csv | tr '\n' ' ')
[[ "$s2" == "m1-cube.obj,ok m4-heavy.obj,pending m7-cube.obj,pending " ]] ||
  fail "after scancel, shard 2 is: $s2 (expected m1 ok, m4 and m7 pending)"
m1_plan=out2/shard-2/m1-cube.obj/plan.json
m1_mtime=$(stat -c %y "$m1_plan")

# The doc's partial resubmission: SHARDS keeps the shard count of the whole array.
jobid=$(SHARDS=3 submit_shards --array=2)
merge=$(sbatch --parsable --dependency=afterany:"$jobid" --wrap "sightline batch-merge out2/shard-* -o out2")
wait_jobs 90 "$jobid" "$merge"
note "resubmitted shard $jobid and merge job $merge done"
same_as_reference out2/summary.csv
[[ "$(skipped_of out2/shard-2/summary.csv m1-cube.obj)" == true ]] || fail "m1 was planned again"
[[ "$(stat -c %y "$m1_plan")" == "$m1_mtime" ]] || fail "m1's plan.json was rewritten"
[[ "$(skipped_of out2/shard-2/summary.csv m7-cube.obj)" == false ]] || fail "m7 was not planned"
echo "slurm recipe: 9 rows as the one-machine batch; cancelled shard resumed (m1 reused, m7 planned)"
