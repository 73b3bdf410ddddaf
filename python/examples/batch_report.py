#!/usr/bin/env python3
"""Plan every mesh in a folder and write one CSV row per mesh (standard library only).

    PYTHONPATH=build/python python3 python/examples/batch_report.py MESH_FOLDER report.csv \
        --max-range 3 --max-incidence 45 --option margin=10 --outdir out/batch

Each mesh is planned with the same keywords (any `sightline plan` flag through --option
KEY=VALUE); a file that cannot be loaded or planned gets a row with its error instead of
stopping the batch. With --outdir each plan's folder is written as `sightline plan` would.
The `# %%` cells run one by one in editors that know them (VS Code, Spyder, Jupytext).
"""
# %% Setup
import argparse
import csv
import pathlib
import statistics
import sys
import time

import sightline

MESH_SUFFIXES = {".obj", ".stl", ".ply", ".off", ".gltf", ".glb", ".fbx", ".dae", ".3ds", ".3mf"}
COLUMNS = ["file", "triangles", "surface_area_m2", "closed", "status", "guards", "coverage",
           "coverage_of_reachable", "path_length_m", "plan_seconds", "error"]


def value(text):
    """'3' -> 3, '2.5' -> 2.5, 'true' -> True, anything else stays a string."""
    for convert in (int, float):
        try:
            return convert(text)
        except ValueError:
            pass
    return {"true": True, "false": False}.get(text.lower(), text)


def parse_args(argv):
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("folder", type=pathlib.Path, help="folder of meshes (searched recursively)")
    p.add_argument("csv", type=pathlib.Path, help="report to write")
    p.add_argument("--max-range", type=float)
    p.add_argument("--max-incidence", type=float)
    p.add_argument("--seed", type=int, default=1)
    p.add_argument("--threads", type=int, default=0)
    p.add_argument("--option", action="append", default=[], metavar="KEY=VALUE",
                   help="any other plan() keyword, e.g. margin=10 or fov=84,62")
    p.add_argument("--outdir", type=pathlib.Path, help="write each plan's folder under this one")
    return p.parse_args(argv)


def plan_keywords(args):
    keywords = {"max_range": args.max_range, "max_incidence": args.max_incidence,
                "seed": args.seed, "threads": args.threads, "no_render": True}
    for item in args.option:
        key, _, text = item.partition("=")
        keywords[key.replace("-", "_")] = value(text)
    return keywords


# %% One mesh -> one row
def report_row(path, keywords, outdir):
    row = {"file": str(path)}
    t0 = time.perf_counter()
    try:
        mesh = sightline.load_mesh(path)
        row.update(triangles=len(mesh), surface_area_m2=f"{mesh.area:.6g}", closed=mesh.closed)
        plan = sightline.plan(mesh, **keywords)
        row.update(status=plan.status, guards=len(plan.guards),
                   coverage=f"{plan.coverage:.6f}",
                   coverage_of_reachable=f"{plan.coverage_of_reachable:.6f}",
                   path_length_m=f"{plan.path_length:.6g}")
        if outdir is not None:
            plan.write(outdir / path.stem)
    except (OSError, ValueError) as e:  # MeshError, ParameterError, GeometryError
        row["error"] = str(e)
    row["plan_seconds"] = f"{time.perf_counter() - t0:.3f}"
    return row


# %% The batch
def main(argv=None):
    args = parse_args(sys.argv[1:] if argv is None else argv)
    keywords = plan_keywords(args)
    meshes = sorted(p for p in args.folder.rglob("*") if p.suffix.lower() in MESH_SUFFIXES)
    rows = []
    for i, path in enumerate(meshes, 1):
        rows.append(report_row(path, keywords, args.outdir))
        r = rows[-1]
        print(f"[{i}/{len(meshes)}] {path.name}: {r.get('status') or 'error: ' + r['error']}",
              file=sys.stderr)
    with open(args.csv, "w", newline="") as f:
        writer = csv.DictWriter(f, fieldnames=COLUMNS)
        writer.writeheader()
        writer.writerows(rows)

    # %% Summary
    planned = [r for r in rows if not r.get("error")]
    if planned:
        cov = [float(r["coverage"]) for r in planned]
        print(f"{len(planned)} of {len(rows)} meshes planned; coverage median "
              f"{statistics.median(cov):.4f}, min {min(cov):.4f}; "
              f"{sum(float(r['plan_seconds']) for r in planned):.1f} s in total", file=sys.stderr)
    return 0 if len(planned) == len(rows) else 1


if __name__ == "__main__":
    sys.exit(main())
