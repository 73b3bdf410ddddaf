#!/usr/bin/env bash
# Plans the scenes of scenes/ and three assimp-testmodels files with two builds of `sightline`
# and compares what they wrote: plan.json without its timing keys (timings_ms, *_ms, "ms",
# elapsed_s, version), config.toml as a set of lines (TOML is unordered), every other file byte
# for byte, and the commands' stdout and stderr. For refactors that must not change any plan.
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
  "two_cubes_flags $scenes/two_cubes.obj --config $scenes/two_cubes.toml --scoring exact --no-prune --resolve --resolve-pool 50 --max-guards 40 --audit-points 500 --views iso,top --size 800x600 --colour-by count --seed 7 --clearance 0.1 --closed --no-guard-bound"
  "two_cubes_greedy $scenes/two_cubes.obj --config $scenes/two_cubes.toml --guards greedy --pool 2000 --no-merge --sampling rejection --voxel-size 0.2 --max-voxels 2000000 --two-sided"
  "corridors $scenes/corridors.geojson"
  "hilbert2 $scenes/hilbert2.geojson"
  "hilbert4 $scenes/hilbert4.geojson"
  "office $scenes/office.geojson"
  "office_ext $scenes/office.geojson --exterior --fov 90 --yaw fixed:30 --max-range 20 --seed 3"
  "corridors_opts $scenes/corridors.geojson --no-prune --max-guards 5 --closed --patch-size 0.5 --candidates 10"
  "cube_ply $models/PLY/cube.ply"
  "spider_obj $models/OBJ/spider.obj --max-range 50"
  "box_gltf $models/glTF2/BoxTextured-glTF/BoxTextured.gltf"
)
for side in old new; do
  bin=${!side}
  mkdir -p "$work/$side"
  for run in "${runs[@]}"; do
    read -r -a args <<<"$run"
    name=${args[0]}
    rc=0
    "$bin" plan "${args[@]:1}" -o "$work/$side/$name" --no-render --quiet \
      >"$work/$side/$name.stdout" 2>"$work/$side/$name.stderr" || rc=$?
    echo "exit $rc" >>"$work/$side/$name.stdout"
    sed -i "s#$work/$side/##g" "$work/$side/$name.stdout" "$work/$side/$name.stderr"
  done
done
python3 - "$work/old" "$work/new" <<'PY'
import json, os, sys
old, new = sys.argv[1], sys.argv[2]
def files(root):
    return sorted(os.path.relpath(os.path.join(d, f), root) for d, _, fs in os.walk(root) for f in fs)
def untimed(x):
    if isinstance(x, dict):
        return {k: untimed(v) for k, v in x.items()
                if not (k.startswith("timings") or k.endswith("_ms") or k in ("ms", "elapsed_s", "version"))}
    return [untimed(v) for v in x] if isinstance(x, list) else x
bad = 0
a, b = files(old), files(new)
for f in sorted(set(a) ^ set(b)):
    print("only in one:", f); bad += 1
for f in sorted(set(a) & set(b)):
    p, q = os.path.join(old, f), os.path.join(new, f)
    if f.endswith("plan.json"):
        same = untimed(json.load(open(p))) == untimed(json.load(open(q)))
    elif f.endswith("config.toml"):
        same = sorted(open(p).read().splitlines()) == sorted(open(q).read().splitlines())
    else:
        same = open(p, "rb").read() == open(q, "rb").read()
    if not same:
        print("differs:", f); bad += 1
print(f"{len(a)} files compared, {bad} differ")
sys.exit(1 if bad else 0)
PY
