"""The sightline Python module against known answers: the CLI's own outputs for the same
arguments, analytic scenes built from numpy arrays, and the module's contracts (exceptions, the
GIL released while planning, progress and stopping).

Run by CTest (python_module) with PYTHONPATH at the built module and SIGHTLINE_CLI at the CLI.
"""
import json
import os
import pathlib
import signal
import subprocess
import threading
import time

import numpy as np
import pytest

import sightline

SOURCE = pathlib.Path(os.environ["SIGHTLINE_SOURCE_DIR"])
CLI = os.environ["SIGHTLINE_CLI"]
SCENE = SOURCE / "scenes" / "two_cubes.obj"
SCENE_CONFIG = SOURCE / "scenes" / "two_cubes.toml"
PLAN_FILES = ["config.toml", "guards.csv", "path.csv", "path.gltf", "path.ply", "plan.json"]


def box(lo, hi):
    """Vertices and outward-facing triangles of an axis-aligned box."""
    (x0, y0, z0), (x1, y1, z1) = lo, hi
    v = np.array([[x0, y0, z0], [x1, y0, z0], [x1, y1, z0], [x0, y1, z0],
                  [x0, y0, z1], [x1, y0, z1], [x1, y1, z1], [x0, y1, z1]], dtype=float)
    t = np.array([[0, 2, 1], [0, 3, 2], [4, 5, 6], [4, 6, 7], [0, 1, 5], [0, 5, 4],
                  [2, 3, 7], [2, 7, 6], [1, 2, 6], [1, 6, 5], [0, 4, 7], [0, 7, 3]])
    return v, t


def two_boxes():
    v1, t1 = box((0, 0, 0), (1, 1, 1))
    v2, t2 = box((2, 0, 0), (3, 1, 2))
    return np.vstack([v1, v2]), np.vstack([t1, t2 + len(v1)])


def grid(n, size):
    """A flat n x n square grid of side `size` at z = 0, facing up: long to cover with a short
    range (each guard sees a small disc)."""
    xs = np.linspace(0.0, size, n + 1)
    x, y = np.meshgrid(xs, xs)
    v = np.column_stack([x.ravel(), y.ravel(), np.zeros(x.size)])
    i = np.arange(n)[:, None] * (n + 1) + np.arange(n)[None, :]
    a, b, c, d = i.ravel(), i.ravel() + 1, i.ravel() + n + 2, i.ravel() + n + 1
    t = np.vstack([np.column_stack([a, b, c]), np.column_stack([a, c, d])])
    return v, t


# A guard selection long enough to be stopped: over a thousand guards (range 1 m over 2500 m^2)
# with a thousand candidates scored per round, seconds in all; the tests stop it far earlier.
LONG = dict(max_range=1.0, max_incidence=80, margin=0.5, patch_size=0.5, coverage=1.0,
            candidates=1000, threads=1)


def without_timings(value):
    """A JSON value without its wall-clock fields (timings_ms, roadmap.build_ms, ...)."""
    if isinstance(value, dict):
        return {k: without_timings(v) for k, v in value.items() if not k.endswith("_ms")}
    if isinstance(value, list):
        return [without_timings(v) for v in value]
    return value


def comparable(plan_json_text):
    j = json.loads(plan_json_text)
    j.pop("version")
    # The guard bound's budget is counted work, not time (no --guard-bound-time here), so its
    # fields compare too.
    return without_timings(j)


def run_cli(*args):
    return subprocess.run([CLI, *map(str, args)], capture_output=True, text=True, timeout=60)


def test_the_same_plan_as_the_cli_for_a_seed(tmp_path):
    r = run_cli("plan", SCENE, "-o", tmp_path / "cli", "--config", SCENE_CONFIG, "--seed", 7,
                "--threads", 2, "--closed", "--start=-1,-1,0.5", "--no-render")
    assert r.returncode == 0, r.stderr
    p = sightline.plan(str(SCENE), config=SCENE_CONFIG, seed=7, threads=2, closed=True,
                       start=(-1, -1, 0.5))
    p.write(tmp_path / "py", render=False)
    assert sorted(os.listdir(tmp_path / "py")) == PLAN_FILES
    assert sorted(os.listdir(tmp_path / "cli")) == PLAN_FILES
    cli_json = (tmp_path / "cli" / "plan.json").read_text()
    assert comparable((tmp_path / "py" / "plan.json").read_text()) == comparable(cli_json)
    assert comparable(p.to_json()) == comparable(cli_json)
    for name in ["guards.csv", "path.csv", "path.ply", "path.gltf"]:
        assert (tmp_path / "py" / name).read_bytes() == (tmp_path / "cli" / name).read_bytes()
    # config.toml differs only in no_render (the CLI ran with --no-render, write had render=False
    # without no_render): every other line is the same.
    cfg = lambda d: [l for l in (tmp_path / d / "config.toml").read_text().splitlines()
                     if not l.startswith("no_render")]
    assert cfg("py") == cfg("cli")
    # The arrays are plan.json's numbers.
    j = json.loads(cli_json)
    assert p.status == j["status"]
    assert np.array_equal(p.guards, np.array([g["position"] for g in j["guards"]]))
    assert np.array_equal(p.tour, np.array(j["tour"]))
    assert np.allclose(p.path, np.array(j["path"]), rtol=0, atol=1e-12) or \
        np.array_equal(p.path, np.array([q["position"] for q in j["path"]]))
    assert p.path_length == j["path_length"]
    # The bound, the audit and the free space are plan.json's sections, from the same plan.
    for section in ["audit", "free_space", "tour_stats", "guard_stats"]:
        assert getattr(p, section) == j[section], section
    # The guard bound's time-capped part is a wall-clock result (see comparable).
    assert comparable(json.dumps({"version": 0, "guard_bound": p.guard_bound})) == \
        comparable(json.dumps({"version": 0, "guard_bound": j["guard_bound"]}))
    assert p.guard_bound["lower"] >= 1 and p.audit["samples"] > 0


def test_a_loaded_mesh_plans_like_its_path_and_write_draws_the_cli_pictures(tmp_path):
    args = dict(max_range=3.0, max_incidence=45, margin=2.0, seed=3, views="top,iso",
                size=(64, 48))
    mesh = sightline.load_mesh(SCENE)
    assert comparable(sightline.plan(mesh, **args).to_json()) == \
        comparable(sightline.plan(SCENE, **args).to_json())
    r = run_cli("plan", SCENE, "-o", tmp_path / "cli", "--max-range", 3, "--max-incidence", 45,
                "--margin", 2, "--seed", 3, "--views", "top,iso", "--size", "64x48")
    assert r.returncode == 0, r.stderr
    sightline.plan(SCENE, **args).write(tmp_path / "py")
    assert sorted(os.listdir(tmp_path / "py")) == sorted(os.listdir(tmp_path / "cli"))
    assert (tmp_path / "py" / "config.toml").read_text() == \
        (tmp_path / "cli" / "config.toml").read_text()


def test_config_toml_repeats_a_plan_made_with_the_newer_plan_options(tmp_path):
    # resolve, resolve_pool, no_merge, no_guard_bound, audit_points, voxel_size and free_space_memory
    # are recorded in config.toml, and planning again with it gives the same plan.
    args = dict(max_range=3.0, max_incidence=45, margin=1.0, seed=4, resolve=True,
                resolve_per_round=3, resolve_pool=50, no_merge=True, no_guard_bound=True,
                audit_points=500, voxel_size=0.1, free_space_memory=1000, no_render=True)
    p = sightline.plan(SCENE, **args)
    p.write(tmp_path)
    lines = (tmp_path / "config.toml").read_text().splitlines()
    for line in ["resolve = true", "resolve_per_round = 3", "resolve_pool = 50", "no_merge = true",
                 "no_guard_bound = true",
                 "audit_points = 500", "voxel_size = 0.10000000000000001",
                 "free_space_memory = 1000"]:
        assert line in lines
    assert p.guard_bound["lower"] == 0 and p.audit["samples"] > 0
    assert p.free_space["voxel_size"] == pytest.approx(0.1)
    again = sightline.plan(SCENE, config=tmp_path / "config.toml")
    assert again.guard_stats["resolve"]["pool"] > 0  # the re-solve ran again

    def same(j):  # but for the re-solve's time, and the workspace now given as a box
        j = comparable(j)
        j["guard_stats"]["resolve"].pop("ms")
        j["workspace"].pop("margin")
        return j
    assert same(again.to_json()) == same(p.to_json())


def test_a_floor_plan_plans_like_the_cli_with_a_sector(tmp_path):
    floor = SOURCE / "scenes" / "hilbert2.geojson"
    r = run_cli("plan", floor, "-o", tmp_path / "cli", "--fov", 90, "--seed", 3, "--threads", 2,
                "--no-render")
    assert r.returncode == 0, r.stderr
    p = sightline.plan(floor, fov=90, seed=3, threads=2, no_render=True)
    assert isinstance(p, sightline.FloorPlan) and p.mode == "interior"
    p.write(tmp_path / "py")
    assert sorted(os.listdir(tmp_path / "py")) == PLAN_FILES
    for name in PLAN_FILES:
        if name != "plan.json":
            assert (tmp_path / "py" / name).read_bytes() == (tmp_path / "cli" / name).read_bytes()
    j = json.loads((tmp_path / "cli" / "plan.json").read_text())
    assert comparable((tmp_path / "py" / "plan.json").read_text()) == comparable(json.dumps(j))
    # The arrays are plan.json's numbers: z = 0, a heading per guard inside the sector's range.
    assert np.array_equal(p.guards, np.array([g["position"] for g in j["guards"]]))
    assert (p.guards[:, 2] == 0).all() and p.status == j["status"]
    assert np.array_equal(p.heading, np.array([g["heading_deg"] for g in j["guards"]]))
    assert ((p.heading > -180) & (p.heading <= 180)).all()
    assert p.coverage_of_reachable >= 0.99 - 1e-12
    assert np.array_equal(p.path[p.path_guard >= 0], p.guards[p.tour])
    # Omnidirectional: no headings; 3D-only keywords are refused naming the keyword.
    assert sightline.plan(floor, seed=3, coverage=0.5).heading is None
    with pytest.raises(sightline.ParameterError) as e:
        sightline.plan(floor, guards="greedy")
    assert e.value.keyword == "guards"
    # progress returning False at the first guard stops it there: one guard, no path.
    calls = []
    stopped = sightline.plan(floor, seed=3, progress=lambda q: calls.append(q.guards) or False)
    assert stopped.status == "stopped" and calls == [1]
    assert len(stopped.guards) == 1 and len(stopped.path) == 0


def test_arrays_round_trip_as_read_only_views():
    v, t = two_boxes()
    m = sightline.Mesh.from_arrays(v, t)
    # Vertices are renumbered in order of first use; each triangle keeps its corners.
    assert np.array_equal(m.vertices[m.triangles], v[t])
    assert m.vertices.dtype == np.float64 and m.triangles.dtype == np.uint32
    assert m.vertices.shape == (16, 3) and m.triangles.shape == (24, 3) and len(m) == 24
    assert m.area == pytest.approx(6 + 10)  # unit cube + 1 x 1 x 2 box
    assert m.closed
    assert np.array_equal(m.bbox, [[0, 0, 0], [3, 1, 2]])
    # Views into the mesh, not copies: no data of their own, the same memory every time.
    assert not m.vertices.flags.owndata and not m.vertices.flags.writeable
    assert np.shares_memory(m.vertices, m.vertices)
    with pytest.raises(ValueError):
        m.vertices[0, 0] = 5.0
    # Each normal is the cross product of its triangle's edges, normalised.
    a, b, c = (m.vertices[m.triangles[:, k]] for k in range(3))
    n = np.cross(b - a, c - a)
    assert np.allclose(m.normals, n / np.linalg.norm(n, axis=1)[:, None])
    assert np.allclose(m.areas, 0.5 * np.linalg.norm(n, axis=1))
    # A file's arrays rebuild the same mesh.
    f = sightline.load_mesh(SCENE)
    g = sightline.Mesh.from_arrays(f.vertices, f.triangles)
    assert np.array_equal(g.vertices, f.vertices) and np.array_equal(g.triangles, f.triangles)
    assert g.area == f.area and f.source == str(SCENE) and g.source is None
    # Arrays stay valid after the mesh object is gone (they keep it alive).
    verts = sightline.Mesh.from_arrays(f.vertices, f.triangles).vertices
    assert np.array_equal(verts, f.vertices)


def test_small_triangles_share_patches_and_triangle_patch_maps_them():
    # 2 m x 2 m in 40 x 40 quads (5 cm): at patch size 0.5 neighbours share patches.
    v, t = grid(40, 2.0)
    p = sightline.plan(sightline.Mesh.from_arrays(v, t), max_range=3.0, max_incidence=80,
                       margin=1.0, patch_size=0.5, seed=1)
    tp = p.triangle_patch
    assert tp.dtype == np.int64 and len(tp) == len(t)
    assert (tp >= 0).all()  # no triangle is split at this size
    assert len(p.patch_area) < len(t) / 10
    # Each patch's area is its triangles' area; its representative is one of them.
    e1, e2 = v[t[:, 1]] - v[t[:, 0]], v[t[:, 2]] - v[t[:, 0]]
    area = 0.5 * np.linalg.norm(np.cross(e1, e2), axis=1)
    assert np.allclose(np.bincount(tp, weights=area), p.patch_area)
    assert (tp[p.patch_triangle] == np.arange(len(p.patch_area))).all()


def test_a_mesh_from_numpy_arrays_plans_to_its_target():
    v, t = two_boxes()
    p = sightline.plan(sightline.Mesh.from_arrays(v, t), max_range=3.0, max_incidence=60,
                       margin=1.5, patch_size=0.1, coverage=0.95, seed=2)
    assert p.status == "complete"
    assert p.coverage >= 0.95
    # patch_seen is the coverage: the seen patches' area over the surface.
    assert p.patch_area.sum() == pytest.approx(16.0)
    assert p.patch_area[p.patch_seen].sum() / p.patch_area.sum() == pytest.approx(p.coverage)
    assert p.patch_seen.dtype == np.bool_ and len(p.patch_seen) == len(p.patch_area)
    # Guards stand in the workspace, the path visits each once, in tour order.
    lo, hi = p.workspace
    assert ((p.guards >= lo) & (p.guards <= hi)).all()
    visited = p.path_guard[p.path_guard >= 0]
    assert np.array_equal(visited, p.tour)
    assert np.array_equal(p.path[p.path_guard >= 0], p.guards[p.tour])
    assert p.path_length == pytest.approx(np.linalg.norm(np.diff(p.path, axis=0), axis=1).sum())
    assert p.yaw is None and p.pitch is None
    assert set(p.timings) == {"load", "bvh", "patches", "free_space", "guards", "roadmap", "tour",
                              "guard_bound", "guard_bound_fractional", "audit", "total"}


def test_a_camera_plan_has_yaw_and_pitch_per_guard():
    v, t = two_boxes()
    p = sightline.plan(sightline.Mesh.from_arrays(v, t), max_range=3.0, margin=1.5,
                       fov=(90, 70), coverage=0.9, seed=1)
    assert p.yaw.shape == p.pitch.shape == (len(p.guards),)
    assert ((p.pitch >= -90) & (p.pitch <= 30)).all()  # the default gimbal limits


def cli_error(*args):
    r = run_cli("plan", SCENE, "-o", "/nonexistent-never-written", *args)
    assert r.returncode != 0
    # The first line (CLI11 adds "Run with --help for more information.").
    return r.stderr.strip().splitlines()[0].removeprefix("error: ")


@pytest.mark.parametrize("keywords, flags, keyword", [
    (dict(max_range=-1.0), ["--max-range", "-1.0"], "max_range"),
    (dict(coverage=1.5), ["--coverage", "1.5"], "coverage"),
    (dict(fov=(90, 70, 1)), ["--fov", "90,70,1"], "fov"),
    (dict(guards="bogus"), ["--guards", "bogus"], "guards"),
    (dict(gsd=2.0), ["--gsd", "2"], "gsd"),
    (dict(views="iso,bogus"), ["--views", "iso,bogus"], "views"),
    (dict(workspace=(0, 0, 0, 1, 1, 1), margin=1.0), ["--workspace", "0,0,0,1,1,1", "--margin", "1"],
     "workspace"),
    # Counts are range-checked by the settings table before any conversion (not wrapped round).
    (dict(candidates=-1), ["--candidates", "-1"], "candidates"),
    (dict(seed=10**20), ["--seed", "100000000000000000000"], "seed"),
    (dict(max_guards=2.5), ["--max-guards", "2.5"], "max_guards"),
])
def test_bad_keywords_raise_the_clis_message_naming_the_keyword(keywords, flags, keyword):
    with pytest.raises(sightline.ParameterError) as e:
        sightline.plan(SCENE, **keywords)
    assert isinstance(e.value, ValueError)
    assert e.value.keyword == keyword
    # The CLI's text with each --flag written as its keyword.
    expected = cli_error(*flags)
    for flag in ["--max-range", "--coverage", "--fov", "--guards", "--gsd", "--views",
                 "--workspace", "--margin", "--camera", "--candidates", "--seed", "--max-guards"]:
        expected = expected.replace(flag, flag[2:].replace("-", "_"))
    assert str(e.value) == expected


def test_a_config_files_unknown_key_names_the_file_and_the_key(tmp_path):
    config = tmp_path / "typo.toml"
    config.write_text("max_range = 3\nmax_rnage = 4\n")
    with pytest.raises(sightline.MeshError) as e:
        sightline.plan(SCENE, config=config)
    assert e.value.filename == str(config)
    assert str(e.value) == f"{config}: line 2: unknown key 'max_rnage' (did you mean 'max_range'?)"


def test_files_and_types_map_to_python_exceptions(tmp_path):
    with pytest.raises(sightline.MeshError) as e:
        sightline.plan(tmp_path / "missing.obj")
    assert isinstance(e.value, OSError) and e.value.filename == str(tmp_path / "missing.obj")
    bad = tmp_path / "bad.obj"
    bad.write_text("this is not a mesh\n")
    with pytest.raises(OSError):
        sightline.load_mesh(bad)
    with pytest.raises(sightline.ParameterError) as e:
        sightline.load_mesh(SCENE, units="furlongs")
    assert e.value.keyword == "units"
    with pytest.raises(TypeError, match="unexpected keyword argument 'max_rnage'"):
        sightline.plan(SCENE, max_rnage=3.0)
    with pytest.raises(TypeError):
        sightline.plan(SCENE, closed="yes")
    with pytest.raises(sightline.ParameterError) as e:
        sightline.plan(sightline.load_mesh(SCENE), scale=2.0)
    assert e.value.keyword == "scale"
    v, t = two_boxes()
    v[5, 1] = np.nan
    with pytest.raises(sightline.GeometryError) as e:
        sightline.Mesh.from_arrays(v, t)
    assert isinstance(e.value, ValueError) and e.value.triangle is not None
    v, t = two_boxes()
    t[3, 0] = -1
    with pytest.raises(sightline.GeometryError) as e:
        sightline.Mesh.from_arrays(v, t)
    assert e.value.triangle == 3
    with pytest.raises(TypeError):
        sightline.Mesh.from_arrays(v, t.astype(float))
    with pytest.raises(ValueError):
        sightline.Mesh.from_arrays(v[:, :2], t)


def test_a_second_thread_runs_while_planning():
    # The helper needs the GIL 40 times, sleeping (without it) between: if plan() held the GIL
    # it could only get it in the progress calls (a few a second), so the plan would finish or
    # run seconds first. With the GIL released it is done at once and its flag stops the plan.
    done = threading.Event()
    started = threading.Event()

    def helper():
        started.wait()
        for _ in range(40):
            time.sleep(0.001)
        done.set()

    def progress(p):
        started.set()
        return not done.is_set()

    t = threading.Thread(target=helper)
    t.start()
    v, tri = grid(50, 50.0)
    try:
        p = sightline.plan(sightline.Mesh.from_arrays(v, tri), progress=progress, time_limit=60,
                           **LONG)
    finally:
        started.set()
        t.join()
    assert p.status == "stopped"
    assert 0 < p.coverage < 0.5


def test_progress_is_called_a_few_times_a_second_and_false_stops_the_plan(tmp_path):
    calls = []

    def progress(p):
        calls.append((time.monotonic(), p.guards, p.coverage, p.elapsed_s))
        return len(calls) < 3

    v, t = grid(50, 50.0)
    p = sightline.plan(sightline.Mesh.from_arrays(v, t), progress=progress, **LONG)
    assert p.status == "stopped" and len(calls) == 3
    assert [c[1] for c in calls] == sorted(c[1] for c in calls) and calls[0][1] >= 1
    assert all(0 < c[2] <= 1 for c in calls)
    # At least 0.25 s apart (the module's rate limit: a lower bound, which load cannot break),
    # the first at the first guard.
    assert all(b[0] - a[0] >= 0.24 for a, b in zip(calls, calls[1:]))
    assert calls[0][1] == 1
    # Stopped: the guards so far, no path; it still writes a valid folder.
    assert len(p.guards) >= calls[-1][1] and len(p.path) == 0
    p.write(tmp_path, render=False)
    assert json.loads((tmp_path / "plan.json").read_text())["status"] == "stopped"


def test_an_exception_in_progress_stops_the_plan_and_is_raised():
    def progress(p):
        raise RuntimeError("from the callback")

    v, t = grid(50, 50.0)
    with pytest.raises(RuntimeError, match="from the callback"):
        sightline.plan(sightline.Mesh.from_arrays(v, t), progress=progress, **LONG)


def test_ctrl_c_interrupts_a_plan():
    def progress(p):
        os.kill(os.getpid(), signal.SIGINT)  # what Ctrl-C sends

    v, t = grid(50, 50.0)
    with pytest.raises(KeyboardInterrupt):
        sightline.plan(sightline.Mesh.from_arrays(v, t), progress=progress, time_limit=60, **LONG)


def test_the_stubs_list_every_plan_keyword():
    stub = (SOURCE / "python" / "sightline.pyi").read_text()
    body = stub[stub.index("def plan("):]
    body = body[:body.index(") -> Union[Plan, FloorPlan]")]
    names = [l.strip().split(":")[0] for l in body.splitlines()[1:] if ":" in l]
    assert names[:2] == ["mesh", "progress"]
    assert names[2:] == sightline.plan_keywords()
    for keyword in sightline.plan_keywords():
        assert f"  {keyword}: " in sightline.plan.__doc__


def test_visibility_of_a_cube_face_and_the_clis_numbers():
    v, t = box((0, 0, 0), (1, 1, 1))
    cube = sightline.Mesh.from_arrays(v, t)
    # From far along +x only the +x face is in front of the viewpoint: a sixth of the surface.
    seen = sightline.visibility(cube, (10, 0.5, 0.5), patch_size=0.1)
    assert seen.fraction == pytest.approx(1 / 6)
    assert seen.seen_area == pytest.approx(1.0) and seen.total_area == pytest.approx(6.0)
    assert seen.patch_area[seen.patch_seen].sum() == pytest.approx(seen.seen_area)
    # A 4 degree camera looking at the face's centre sees part of the face only.
    narrow = sightline.visibility(cube, (10, 0.5, 0.5), patch_size=0.1, fov=(4, 4),
                                  look_at=(1, 0.5, 0.5))
    assert 0 < narrow.seen_area < 1.0 and narrow.yaw == pytest.approx(180.0)
    assert (narrow.patch_seen <= seen.patch_seen).all()
    # The CLI's visibility command gives the same numbers for the same file and flags.
    r = run_cli("visibility", SCENE, "--from", "4,0.5,0.5", "--max-range", 3, "--json")
    assert r.returncode == 0, r.stderr
    j = json.loads(r.stdout)
    py = sightline.visibility(str(SCENE), [4, 0.5, 0.5], max_range=3)
    assert (py.seen_area, py.fraction, int(py.patch_seen.sum()), len(py.patch_seen), py.rays) == \
        (j["seen_area"], j["fraction"], j["patches_seen"], j["patches"], j["rays"])
    with pytest.raises(sightline.ParameterError) as e:
        sightline.visibility(cube, (10, 0.5, 0.5), yaw=10)
    assert e.value.keyword == "yaw" and str(e.value) == "invalid yaw: needs fov or camera"


def test_batch_report_example_writes_a_row_per_mesh(tmp_path):
    meshes = tmp_path / "meshes"
    meshes.mkdir()
    (meshes / "a.obj").write_bytes(SCENE.read_bytes())
    (meshes / "broken.obj").write_text("v 0 0 0\nnot a mesh\n")
    example = SOURCE / "python" / "examples" / "batch_report.py"
    r = subprocess.run([os.sys.executable, example, meshes, tmp_path / "report.csv",
                        "--max-range", "3", "--max-incidence", "45", "--option", "margin=2",
                        "--outdir", tmp_path / "out"],
                       capture_output=True, text=True, timeout=60)
    assert r.returncode == 1, r.stderr  # one mesh failed
    import csv
    rows = list(csv.DictReader(open(tmp_path / "report.csv")))
    assert [pathlib.Path(row["file"]).name for row in rows] == ["a.obj", "broken.obj"]
    good = sightline.plan(SCENE, max_range=3, max_incidence=45, margin=2, seed=1)
    assert rows[0]["status"] == good.status and int(rows[0]["guards"]) == len(good.guards)
    assert float(rows[0]["coverage"]) == pytest.approx(good.coverage, abs=1e-6)
    assert rows[1]["error"] and not rows[1]["status"]
    assert (tmp_path / "out" / "a" / "plan.json").exists()


def test_audit_of_a_plan_matches_the_cli_and_a_face_is_a_sixth_of_a_cube(tmp_path):
    p = sightline.plan(SCENE, max_range=3.0, max_incidence=45, margin=2.0, seed=5)
    p.write(tmp_path, render=False)
    r = run_cli("audit", tmp_path / "plan.json", "--points", 3000, "--seed", 2, "--json")
    assert r.returncode == 0, r.stderr
    j = json.loads(r.stdout)
    a = sightline.audit(p, points=3000, seed=2)
    assert (a.coverage, a.coverable, a.samples, a.viewpoints, a.rays) == \
        (j["coverage"], j["coverable"], j["samples"], j["viewpoints"], j["rays"])
    assert [o["name"] for o in a.objects] == [o["name"] for o in j["objects"]]
    assert a.sample_points.shape == (3000, 3) and a.sample_state.shape == (3000,)
    assert (a.sample_state == 0).mean() == pytest.approx(a.coverage)
    with pytest.raises(sightline.ParameterError) as e:
        sightline.audit(p, max_range=2.0)
    assert e.value.keyword == "max_range"
    # One viewpoint far along +x sees the +x face only: a sixth of the cube's area.
    v, t = box((0, 0, 0), (1, 1, 1))
    cube = sightline.Mesh.from_arrays(v, t)
    face = sightline.audit(cube, np.array([[10.0, 0.5, 0.5]]), points=6000, max_incidence=89)
    assert abs(face.coverage - 1 / 6) <= 4 * face.standard_error + 1e-9
    with pytest.raises(ValueError):
        sightline.audit(cube, np.zeros((2, 4)))


def test_export_writes_the_clis_files_and_splits_into_sorties(tmp_path):
    p = sightline.plan(SCENE, config=SCENE_CONFIG, seed=3)
    # The plan flies under the cubes' base (z < 0): without allow_below_origin it is refused.
    with pytest.raises(sightline.MeshError) as below:
        sightline.export(p, tmp_path / "low", origin=(47.3977, 8.5456, 488), format="qgc")
    assert "below the origin's altitude" in str(below.value)
    one = sightline.export(p, tmp_path / "one", origin=(47.3977, 8.5456, 488), format="qgc",
                           max_flight_time=60, allow_below_origin=True)
    assert one["split"] is False and one["sorties"] == 1
    assert one["photos"] == len(p.guards)
    assert json.loads((tmp_path / "one" / "mission.plan").read_text())["fileType"] == "Plan"
    # The CLI on the same plan.json writes the same mission file.
    r = run_cli("export", tmp_path / "one" / "plan.json", "-o", tmp_path / "cli", "--format", "qgc",
                "--origin", "47.3977,8.5456,488", "--allow-below-origin")
    assert r.returncode == 0, r.stderr
    assert (tmp_path / "cli" / "mission.plan").read_text() == (tmp_path / "one" / "mission.plan").read_text()
    # A limit below the single mission's time splits it (the smallest of a few that every guard
    # alone fits); every guard is photographed once, each sortie within the budget.
    single_min = one["total_flight_time_s"] / 60.0
    split = None
    for frac in (0.5, 0.6, 0.7, 0.8, 0.9):
        try:
            split = sightline.export(tmp_path / "one" / "plan.json", tmp_path / "split",
                                     origin=(47.3977, 8.5456, 488), format="qgc", reserve=0.0,
                                     max_flight_time=frac * single_min, allow_below_origin=True)
            break
        except sightline.MeshError as e:
            assert "cannot be reached and flown back" in str(e)
    assert split is not None and split["split"] is True and split["sorties"] >= 2
    s = json.loads((tmp_path / "split" / "sorties.json").read_text())
    assert split["split"] == s["split"]
    assert sorted(g for r in s["sorties"] for g in r["guards"]) == list(range(len(p.guards)))
    for r in s["sorties"]:
        assert r["flight_time_s"] <= s["limits"]["budget_s"] + 1e-9
    with pytest.raises(sightline.ParameterError) as e:
        sightline.export(p, tmp_path / "bad", origin=(47.3977, 8.5456, 488), reserve=1.5,
                         max_flight_time=1)
    assert e.value.keyword == "reserve"


def test_views_per_point_plans_and_audits_like_the_cli(tmp_path):
    # Photogrammetry coverage: K = 3 views with a 10-45 degree pair; the Plan's coverage is the
    # rule's, and audit() counts the same rule on its own samples.
    p = sightline.plan(str(SCENE), config=SCENE_CONFIG, views_per_point=3,
                       triangulation_angle=(10, 45), no_guard_bound=True, audit_points=0)
    j = json.loads(p.to_json())
    assert j["constraints"]["views_per_point"] == 3
    assert j["constraints"]["triangulation_angle_deg"] == [10.0, 45.0]
    assert p.coverage == j["coverage"]["fraction"]
    assert p.single_view_coverage == j["coverage"]["single_view_fraction"]
    assert p.views_histogram == j["coverage"]["views_histogram"]
    assert p.coverage >= 0.99 * (1 - 1e-9)
    views = p.patch_views
    assert views.shape == (len(p.patch_area),)
    # The area seen three or more times bounds the area meeting the rule.
    assert p.patch_area[views >= 3].sum() / p.patch_area.sum() >= p.coverage - 1e-9
    a = sightline.audit(p, points=20000)
    assert a.views_coverage == pytest.approx(p.coverage, abs=0.01)
    assert len(a.views_histogram) == 11
    single = sightline.plan(str(SCENE), config=SCENE_CONFIG, no_guard_bound=True, audit_points=0)
    assert single.views_histogram is None and len(single.guards) < len(p.guards)
    assert sightline.audit(single).views_coverage is None
    with pytest.raises(sightline.ParameterError, match="triangulation_angle"):
        sightline.plan(str(SCENE), views_per_point=2, triangulation_angle=(50, 40))
