#!/usr/bin/env python3
"""Photogrammetry coverage (issue 26) against its baselines, one mesh and one K:

    benchmarks/views_compare.py BUILD_DIR MESH K[,K...] [PLAN FLAGS...]

1. the multi-view plan (--views-per-point K): guards, the loop's guards before the greedy
   re-solve, greedy multicover over the same candidates (guard_stats.multicover), the local
   search after it (guard_stats.view_merge: guards in and out, merges, of them by fresh draws,
   relocations, drops, its wall ms and rays), the claimed coverage of the rule and an
   independent `sightline audit` count of it (100k samples);
2. the union of m independent single-view plans (seeds 1..m) for m = K, K+1, ... until the
   union's audited rule coverage reaches the multi-view plan's (at most 3K plans).
Prints one line of figures per K; CPU seconds are user + sys of each child. The single-view
plans are shared by the Ks."""
import json
import os
import resource
import subprocess
import sys
import tempfile

build, mesh = sys.argv[1], sys.argv[2]
ks = [int(x) for x in sys.argv[3].split(",")]
flags = sys.argv[4:]
cli = os.path.join(build, "sightline")
tmp = tempfile.mkdtemp()


def run(args):
    before = resource.getrusage(resource.RUSAGE_CHILDREN)
    r = subprocess.run([cli, *args], capture_output=True, text=True)
    after = resource.getrusage(resource.RUSAGE_CHILDREN)
    if r.returncode != 0:
        sys.exit(r.stderr)
    return r.stdout, (after.ru_utime - before.ru_utime) + (after.ru_stime - before.ru_stime)


def plan(out, extra):
    _, cpu = run(["plan", mesh, "-o", out, "--no-render", "--quiet", "--no-guard-bound",
                  "--audit-points", "0", *flags, *extra])
    return json.load(open(os.path.join(out, "plan.json"))), cpu


def audit(args, k):
    text, _ = run(["audit", *args, "--points", "100000", "--json", "--views-per-point", str(k)])
    return json.loads(text[text.index("{"):])


singles = {}  # seed -> (plan.json, CPU s)


def single(seed):
    if seed not in singles:
        singles[seed] = plan(os.path.join(tmp, f"s{seed}"), ["--seed", str(seed)])
    return singles[seed]


def compare(k):
    multi, multi_cpu = plan(os.path.join(tmp, f"multi{k}"), ["--views-per-point", str(k)])
    ma = audit([os.path.join(tmp, f"multi{k}", "plan.json")], k)
    c = multi["constraints"]
    stats = multi["guard_stats"].get("multicover", {})
    vm = multi["guard_stats"].get("view_merge", {})
    sensor = ["--max-range", str(c["max_range"] if c["max_range"] is not None else 1e300),
              "--min-range", str(c["min_range"]), "--max-incidence", str(c["max_incidence_deg"]),
              "--clearance", str(c["clearance"])]
    if c.get("two_sided"):
        sensor.append("--two-sided")
    if "fov_h_deg" in c:
        sensor += ["--fov", f'{c["fov_h_deg"]},{c["fov_v_deg"]}']

    rows, union_cpu, union_rows = [], 0.0, {}
    for seed in range(1, 3 * k + 1):
        p, cpu = single(seed)
        union_cpu += cpu
        for g in p["guards"]:
            r = g["position"][:]
            if "yaw_deg" in g:
                r += [g["yaw_deg"], g["pitch_deg"]]
            rows.append(r)
        if seed < k:
            continue
        csv = os.path.join(tmp, "union.csv")
        open(csv, "w").write("".join(",".join(repr(v) for v in r) + "\n" for r in rows))
        ua = audit([mesh, "--viewpoints", csv, *sensor], k)
        union_rows[seed] = (len(rows), ua["views_coverage"])
        if ua["views_coverage"] >= ma["views_coverage"]:
            break

    cov = multi["coverage"]
    reach = cov["total_area"] - cov["unreachable_area"]
    uk_guards, uk_cov = union_rows[k]
    m_needed = max(union_rows)
    um_guards, um_cov = union_rows[m_needed]
    reached = um_cov >= ma["views_coverage"]
    print(f"{os.path.basename(mesh)} K={k}: guards {len(multi['guards'])} "
          f"(loop {stats.get('loop_guards', '-')}, greedy multicover {stats.get('greedy_guards', '-')}, "
          f"pool {stats.get('pool', '-')}; search {vm.get('before', '-')} -> {vm.get('after', '-')}: "
          f"merges {vm.get('merges', '-')} (drawn {vm.get('from_draws', '-')}), moves "
          f"{vm.get('moves', '-')}, dropped {vm.get('dropped', '-')}, {vm.get('ms', 0):.0f} ms, "
          f"{vm.get('rays', 0)} rays), plan CPU {multi_cpu:.2f} s, guards stage "
          f"{multi['timings_ms']['guards']:.0f} ms wall; rule {cov['fraction']:.4f} "
          f"({cov['covered_area'] / reach:.4f} of reachable), single view {cov['single_view_fraction']:.4f}; "
          f"audit rule {ma['views_coverage']:.4f} +- {ma['views_standard_error']:.4f}, coverable "
          f"{ma['coverable']:.4f}; union of {k}: {uk_guards} guards, audit rule {uk_cov:.4f}; "
          f"union to match: {m_needed} plans, {um_guards} guards, rule {um_cov:.4f}"
          f"{'' if reached else ' (not reached)'}, ratio {um_guards / len(multi['guards']):.2f}; "
          f"single-view plans CPU {union_cpu:.2f} s")


for k in ks:
    compare(k)
