#!/usr/bin/env bash
# Guards and cost of the guard stage, side by side in one run: the randomized loop alone
# (--no-merge), with the default merge after it, with --resolve-pool N, and greedy over a 20k
# grid pool.
#   benchmarks/guard_count_compare.sh BUILD_DIR MESH "PLAN FLAGS" [SEEDS] [POOL]
# prints one line per mode: mean guards, mean guard-stage ms (plan.json timings_ms.guards),
# mean plan CPU seconds (user + sys), mean coverage of the reachable area.
set -euo pipefail
build=$1 mesh=$2 flags=$3 seeds=${4:-"1 2 3"} pool=${5:-2000}
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
run() {
  local label=$1
  shift
  local g=0 ms=0 cpu=0 cov=0 n=0
  for seed in $seeds; do
    # shellcheck disable=SC2086
    /usr/bin/time -f "%U %S" -o "$out/time" "$build/sightline" plan "$mesh" -o "$out/p" \
      --no-render --quiet --no-guard-bound --audit-points 0 --seed "$seed" $flags "$@" >/dev/null 2>"$out/stderr"
    read -r line < <(python3 - "$out/p/plan.json" <<'PY'
import json, sys
p = json.load(open(sys.argv[1]))
print(len(p["guards"]), p["timings_ms"]["guards"], p["coverage"]["fraction_of_reachable"])
PY
)
    read -r gi msi covi <<<"$line"
    read -r u s < "$out/time"
    g=$(echo "$g + $gi" | bc -l); ms=$(echo "$ms + $msi" | bc -l)
    cpu=$(echo "$cpu + $u + $s" | bc -l); cov=$(echo "$cov + $covi" | bc -l); n=$((n + 1))
  done
  printf '%-22s guards %6.1f  guard stage %8.1f ms  plan CPU %6.2f s  coverage %.4f\n' "$label" \
    "$(echo "$g / $n" | bc -l)" "$(echo "$ms / $n" | bc -l)" "$(echo "$cpu / $n" | bc -l)" \
    "$(echo "$cov / $n" | bc -l)"
}
run "loop (--no-merge)" --no-merge
run "loop + merge" 
run "+ --resolve-pool $pool" --resolve-pool "$pool"
run "greedy --pool 20000" --guards greedy --pool 20000
