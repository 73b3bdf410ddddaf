#!/usr/bin/env bash
# Plans the scenes of scenes/ and three assimp-testmodels files with two builds of `sightline`
# (single view, and K = 3 views per point on both paper scenes and the Spider scan)
# and compares what they wrote: plan.json without its timing keys (timings_ms, *_ms, "ms",
# elapsed_s, version) and without guard_bound (its fractional bound runs against the wall clock,
# so it differs from run to run of one build), config.toml as a set of lines (TOML is
# unordered), every other file byte for byte, and the commands' stdout and stderr. Then the new
# build replans every run from the config.toml it wrote (`--config`) and the plan must be the
# same again (the round trip): guards.csv and path.csv byte for byte, and plan.json's guards,
# path, coverage and status (not how the inputs were given: the replan states the scale, up
# axis, workspace and start the first plan resolved, so provenance, free-space counts and the 2D
# roadmap's start node may differ).
# For refactors that must not change any plan.
# Usage: scripts/same_plans.sh OLD_SIGHTLINE NEW_SIGHTLINE [WORKDIR]
# Exit 0 when everything matches; the differences are printed otherwise.
set -euo pipefail
cd "$(dirname "$0")/.."
old=$1 new=$2
work=${3:-$(mktemp -d)}
scenes=$PWD/scenes models=/usr/share/assimp/models
runs=(
  "two_cubes $scenes/two_cubes.obj --config $scenes/two_cubes.toml"
  "cubes_tet $scenes/cubes_and_tetrahedra.obj --config $scenes/cubes_and_tetrahedra.toml"
  "two_cubes_cam $scenes/two_cubes.obj --config $scenes/two_cubes.toml --camera $scenes/camera_phantom4pro.toml --gsd 2 --pitch-range=-90,0"
  "two_cubes_fov $scenes/two_cubes.obj --config $scenes/two_cubes.toml --fov 60,45 --yaw fixed:30 --max-guards 30"
  "two_cubes_flags $scenes/two_cubes.obj --config $scenes/two_cubes.toml --scoring exact --no-prune --resolve --resolve-per-round 5 --resolve-pool 50 --max-guards 40 --audit-points 500 --views iso,top --size 800x600 --colour-by count --seed 7 --clearance 0.1 --closed --no-guard-bound"
  "two_cubes_greedy $scenes/two_cubes.obj --config $scenes/two_cubes.toml --guards greedy --pool 2000 --no-merge --sampling rejection --voxel-size 0.2 --free-space-memory 2000 --two-sided"
  "two_cubes_alt $scenes/two_cubes.obj --max-range 3 --min-altitude 0.2 --guard-bound-time 0.5 --patch-size 0.2 --min-range 0.1 --time-limit 60"
  "two_cubes_ws $scenes/two_cubes.obj --max-range 3 --workspace=-2,-2,-1,5,3,3 --start=-1,-1,0.5 --up +y --scale 1.5"
  "corridors $scenes/corridors.geojson"
  "hilbert2 $scenes/hilbert2.geojson"
  "hilbert4 $scenes/hilbert4.geojson"
  "office $scenes/office.geojson"
  "office_ext $scenes/office.geojson --exterior --fov 90 --yaw fixed:30 --max-range 20 --seed 3"
  "corridors_opts $scenes/corridors.geojson --no-prune --max-guards 5 --closed --patch-size 0.5 --candidates 10 --time-limit 30"
  "cube_ply $models/PLY/cube.ply"
  "spider_obj $models/OBJ/spider.obj --max-range 50"
  "box_gltf $models/glTF2/BoxTextured-glTF/BoxTextured.gltf"
  "two_cubes_k3 $scenes/two_cubes.obj --config $scenes/two_cubes.toml --views-per-point 3"
  "cubes_tet_k3 $scenes/cubes_and_tetrahedra.obj --config $scenes/cubes_and_tetrahedra.toml --views-per-point 3 --triangulation-angle 15,40"
  "two_cubes_k3_fov $scenes/two_cubes.obj --config $scenes/two_cubes.toml --views-per-point 3 --fov 84,62"
  "spider_k3 $models/STL/Spider_binary.stl --views-per-point 3 --fov 84,62"
  "spider_k3_omni $models/STL/Spider_binary.stl --views-per-point 3 --max-range 50"
)
plan_all() {  # BIN SIDE [replan]
  local bin=$1 side=$2 replan=${3:-}
  mkdir -p "$work/$side"
  for run in "${runs[@]}"; do
    read -r -a args <<<"$run"
    local name=${args[0]} rc=0
    local input=("${args[1]}") rest=("${args[@]:2}")
    if [[ -n $replan ]]; then
      # The input and the config.toml the first pass wrote, nothing else.
      cp "$work/new/$name/config.toml" "$work/$side/$name.toml"
      rest=(--config "$work/$side/$name.toml")
    fi
    "$bin" plan "${input[@]}" "${rest[@]}" -o "$work/$side/$name" --no-render --quiet \
      >"$work/$side/$name.stdout" 2>"$work/$side/$name.stderr" || rc=$?
    echo "exit $rc" >>"$work/$side/$name.stdout"
    sed -i "s#$work/$side/##g" "$work/$side/$name.stdout" "$work/$side/$name.stderr"
  done
}
plan_all "$old" old
plan_all "$new" new
plan_all "$new" again replan
python3 - "$work" <<'PY'
import json, os, sys
work = sys.argv[1]
def files(root):
    return sorted(os.path.relpath(os.path.join(d, f), root) for d, _, fs in os.walk(root) for f in fs)
def untimed(x):
    if isinstance(x, dict):
        return {k: untimed(v) for k, v in x.items()
                if not (k.startswith("timings") or k.endswith("_ms")
                        or k in ("ms", "elapsed_s", "version", "guard_bound"))}
    return [untimed(v) for v in x] if isinstance(x, list) else x
def compare(old, new, only_plans=False):
    bad = 0
    a, b = files(old), files(new)
    if only_plans:
        plan_files = ("plan.json", "guards.csv", "path.csv")
        a = [f for f in a if f.endswith(plan_files)]
        b = [f for f in b if f.endswith(plan_files)]
    for f in sorted(set(a) ^ set(b)):
        print("only in one:", f); bad += 1
    for f in sorted(set(a) & set(b)):
        p, q = os.path.join(old, f), os.path.join(new, f)
        if f.endswith("plan.json"):
            x, y = untimed(json.load(open(p))), untimed(json.load(open(q)))
            if only_plans:
                keep = ("method", "guards", "coverage", "status", "tour", "path", "path_length",
                        "start", "closed", "unreachable_guards", "patches", "seed", "audit")
                x = {k: v for k, v in x.items() if k in keep}
                y = {k: v for k, v in y.items() if k in keep}
            same = x == y
        elif f.endswith("config.toml"):
            same = sorted(open(p).read().splitlines()) == sorted(open(q).read().splitlines())
        else:
            same = open(p, "rb").read() == open(q, "rb").read()
        if not same:
            print("differs:", os.path.basename(old), os.path.basename(new), f); bad += 1
    print(f"{os.path.basename(old)} vs {os.path.basename(new)}: {len(a)} files compared, {bad} differ")
    return bad
bad = compare(os.path.join(work, "old"), os.path.join(work, "new"))
bad += compare(os.path.join(work, "new"), os.path.join(work, "again"), only_plans=True)
sys.exit(1 if bad else 0)
PY
