"""Benchmark of garment import: inspect and load times on the real garments, repair and
remesh times, and a large synthetic garment for scaling.

    .venv/bin/python bench/bench_mesh_import.py [--large-faces 200000]
"""

from __future__ import annotations

import argparse
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))

from engine.errors import GarmentError  # noqa: E402
from engine.mesh import inspect_mesh, load_garment, repair_mesh  # noqa: E402

GARMENTS = ROOT.parent / "shared" / "garments"


def timed(fn, *args, **kw):
    t = time.perf_counter()
    out = fn(*args, **kw)
    return out, time.perf_counter() - t


def tube(n: int, rows: int, radius=0.25, height=0.7):
    th = np.linspace(0, 2 * np.pi, n, endpoint=False)
    ys = np.linspace(0, height, rows)
    v = np.stack([np.tile(radius * np.cos(th), rows), np.repeat(ys, n), np.tile(radius * np.sin(th), rows)], axis=1)
    j, i = np.meshgrid(np.arange(rows - 1), np.arange(n), indexing="ij")
    a = (j * n + i).ravel()
    b = (j * n + (i + 1) % n).ravel()
    f = np.concatenate([np.stack([a, a + n, b], 1), np.stack([b, a + n, b + n], 1)])
    return v, f


def main() -> int:
    ap = argparse.ArgumentParser()
    ap.add_argument("--large-faces", type=int, default=200_000)
    args = ap.parse_args()
    files = sorted(p for p in GARMENTS.glob("*") if p.suffix in (".obj", ".ply")) if GARMENTS.is_dir() else []
    if files:
        inspect_mesh(files[0])  # warm the imports (trimesh, scipy) outside the timings
    print(f"{'file':30s} {'read V':>7s} {'welded':>7s} {'faces':>6s} {'units':>5s} {'area m2':>8s} "
          f"{'usable':>6s} {'inspect s':>9s} {'load s':>7s} {'repair s':>8s} {'remesh 2cm':>10s} {'faces':>6s}")
    for p in files:
        r, t_inspect = timed(inspect_mesh, p)
        t_load = t_rep = t_rem = float("nan")
        n_rem = 0
        try:
            g, t_load = timed(load_garment, p)
            _, t_rep = timed(repair_mesh, g.vertices, g.faces)
            (_, rf), t_rem = timed(repair_mesh, g.vertices, g.faces, target_edge=0.02)
            n_rem = len(rf)
        except GarmentError:
            pass
        print(f"{p.name:30s} {r.file_vertices:7d} {r.vertices:7d} {r.faces:6d} {r.units:>5s} {r.surface_area:8.4f} "
              f"{'yes' if r.usable else 'NO':>6s} {t_inspect:9.3f} {t_load:7.3f} {t_rep:8.3f} {t_rem:10.3f} {n_rem:6d}")
    import trimesh

    n = int(np.sqrt(args.large_faces / 2))
    v, f = tube(n, n + 1)
    with tempfile.TemporaryDirectory() as tmp:
        print()
        print(f"{'synthetic tube':30s} {'faces':>7s} {'format':>6s} {'file MB':>7s} {'inspect s':>9s} {'load s':>7s}")
        for ext in ("ply", "obj", "stl"):
            path = Path(tmp) / f"tube.{ext}"
            trimesh.Trimesh(v, f, process=False).export(path)
            r, t_inspect = timed(inspect_mesh, path)
            _, t_load = timed(load_garment, path)
            print(f"{'':30s} {r.faces:7d} {ext:>6s} {path.stat().st_size / 1e6:7.1f} {t_inspect:9.3f} {t_load:7.3f}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
