#!/bin/sh
# Sorties (issue 27): a generated field of 40 tilted panels flown in a 3.5-6.5 m band with an
# 84 x 62 degree camera, and the paper scenes, exported at several flight-time limits. Prints
# one markdown row per (scene, limit): sorties, total and longest flight time, against the
# naive cut of the tour and the reference (single tour + cheapest forced cuts).
#   benchmarks/sorties.sh BUILD_DIR OUT_DIR
set -eu
build=${1:?build folder}
out=${2:?output folder}
src=$(cd "$(dirname "$0")/.." && pwd)
mkdir -p "$out"

# 40 panels (8 x 5 tables) of 10 m x 3 m, tilted 25 degrees about x (top sides facing up and
# south), every 12 m in x and 6 m in y, their low edge 0.5 m above the ground; home (the
# origin) is 2 m off the field's south-west corner.
python3 - "$out/panels.obj" <<'PY'
import math, sys
c, s = math.cos(math.radians(25)), math.sin(math.radians(25))
v, f = [], []
for i in range(8):
    for j in range(5):
        x0, y0 = 2 + 12.0 * i, 2 + 6.0 * j
        b = len(v)
        v += [(x0, y0, 0.5), (x0 + 10, y0, 0.5), (x0 + 10, y0 + 3 * c, 0.5 + 3 * s), (x0, y0 + 3 * c, 0.5 + 3 * s)]
        f += [(b, b + 1, b + 2), (b, b + 2, b + 3)]
with open(sys.argv[1], "w") as o:
    for p in v: o.write("v %g %g %g\n" % p)
    for t in f: o.write("f %d %d %d\n" % tuple(i + 1 for i in t))
PY

plan() {  # name, mesh, flags...
  name=$1; mesh=$2; shift 2
  /usr/bin/time -f "plan $name: wall %e s user %U s sys %S s" \
    "$build/sightline" plan "$mesh" -o "$out/$name" --no-render --threads 2 "$@" > "$out/$name.log"
}
row() {  # name, minutes
  name=$1; min=$2
  rm -rf "$out/$name-$min"
  /usr/bin/time -f "export $name $min min: wall %e s user %U s sys %S s" \
    "$build/sightline" export "$out/$name/plan.json" -o "$out/$name-$min" --format qgc \
      --origin 47.3977,8.5456,488 --speed 3 --hold 2 --max-flight-time "$min" > /dev/null
  python3 - "$out/$name-$min/sorties.json" "$name" "$min" <<'PY'
import json, sys
s = json.load(open(sys.argv[1]))
n = s.get("naive_cut"); r = s.get("reference")
photos = sum(x["photos"] for x in s["sorties"])
if n is None:
    print("| %s | %s | %d | 1 (fits) | %.1f | %.1f | - | - |" % (sys.argv[2], sys.argv[3], photos,
          s["total_flight_time_s"], s["longest_flight_time_s"]))
else:
    print("| %s | %s | %d | %d | %.1f | %.1f | %d / %.1f / %.1f | %d / %.1f (single %.1f) |" % (
        sys.argv[2], sys.argv[3], photos, len(s["sorties"]), s["total_flight_time_s"],
        s["longest_flight_time_s"], n["sorties"], n["total_flight_time_s"], n["longest_flight_time_s"],
        r["sorties"], r["lower_s"], r["single_tour_s"]))
PY
}

# Checks a split folder: every mission_NN.plan has the keys and types QGroundControl's loader
# requires (docs/missions.md), starts with takeoff and ends with return to launch; every guard
# of the plan is photographed exactly once over the sorties; each sortie's time recomputed from
# its waypoints under the documented model fits the budget.
check() {  # plan.json, folder
  python3 - "$1" "$2" <<'PY'
import glob, json, math, os, sys
plan = json.load(open(sys.argv[1])); d = sys.argv[2]
s = json.load(open(os.path.join(d, "sorties.json")))
m = s["model"]; v = m["speed_m_s"]; hold = m["hold_s"]; home = s["model"]["home"]
budget = s["limits"]["budget_s"] or math.inf
seen = []
for k, r in enumerate(s["sorties"]):
    name = os.path.join(d, (r["files"] if s["split"] else "mission") + ".plan")
    q = json.load(open(name))
    assert q["fileType"] == "Plan" and isinstance(q["groundStation"], str) and q["version"] == 1, name
    mi = q["mission"]
    assert mi["version"] == 2 and isinstance(mi["firmwareType"], (int, float)), name
    assert isinstance(mi["plannedHomePosition"], list) and len(mi["plannedHomePosition"]) == 3, name
    for it in mi["items"]:
        assert it["type"] == "SimpleItem" and isinstance(it["autoContinue"], bool), name
        assert isinstance(it["frame"], int) and isinstance(it["command"], int), name
        assert len(it["params"]) == 7 and all(p is None or isinstance(p, (int, float)) for p in it["params"]), name
    assert q["geoFence"]["version"] == 2 and q["geoFence"]["circles"] == [] and q["geoFence"]["polygons"] == []
    assert q["rallyPoints"]["version"] == 2 and q["rallyPoints"]["points"] == []
    items = mi["items"]
    assert items[0]["command"] == 22 and items[-1]["command"] == 20, name
    assert sum(it["command"] == 16 for it in items) == r["waypoint_count"], name
    assert sum(it["command"] == 2000 for it in items) == len(r["guards"]), name
    w = r["waypoints"]; climb = items[0]["params"][6]
    dist = lambda a, b: math.dist(a, b)
    length = climb + dist([home[0], home[1], home[2] + climb], w[0])
    length += sum(dist(w[i], w[i + 1]) for i in range(len(w) - 1)) + dist(w[-1], home)
    t = length / v + hold * len(r["guards"])
    assert abs(t - r["flight_time_s"]) < 1e-6 and t <= budget + 1e-9, (name, t, budget)
    seen += r["guards"]
assert sorted(seen) == list(range(len(plan["guards"]))), "every guard exactly once"
print("checked: %d mission files, %d photos, each once, all within %.1f s" % (len(s["sorties"]), len(seen), budget))
PY
}

plan panels "$out/panels.obj" --fov 84,62 --workspace 0,0,3.5,100,34,6.5 --max-range 5 \
  --max-incidence 60 --patch-size 0.5
plan two_cubes "$src/scenes/two_cubes.obj" --config "$src/scenes/two_cubes.toml"
plan cubes_and_tetrahedra "$src/scenes/cubes_and_tetrahedra.obj" --config "$src/scenes/cubes_and_tetrahedra.toml"

echo "| scene | limit (min) | photos | sorties | total (s) | longest (s) | naive cut: sorties / total / longest | reference: sorties / lower (s) |"
echo "|---|---|---|---|---|---|---|---|"
for m in 2 3 4; do row panels $m; check "$out/panels/plan.json" "$out/panels-$m"; done
for m in 0.4 0.5 0.75; do row two_cubes $m; done
for m in 0.75 1 1.25; do row cubes_and_tetrahedra $m; done
