"""Benchmark of the patch layout (step 1) on the real garments and the samples.

For each garment: patch count (request 30), share of faces within +-2.5% and +-5%
stretch, worst stretch, corners per patch (max / mean), time. Then the published
SIGGRAPH 2022 wetsuit layout (its 50 connected components) measured by the same stretch
code beside ours at 50 patches on the same wetsuit.

    .venv/bin/python bench/bench_layout.py [--patches 30] [--only NAME] [--png-dir DIR] [--symmetric]
"""

from __future__ import annotations

import argparse
import sys
import time
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))

from engine.layout import compute_layout, layout_stats  # noqa: E402
from engine.layout.picture import render_layout  # noqa: E402
from engine.mesh import load_garment, weld_vertices  # noqa: E402
from engine.errors import SettingsError  # noqa: E402
from engine.model import Garment, PatchLayout, Settings  # noqa: E402

GARMENTS = ROOT.parent / "shared" / "garments"
SAMPLES = ROOT / "resources" / "samples"
UNITS = {"skirt_fixed.obj": "cm", "leggins.ply": "m", "shirt_tpose.obj": "m", "shirt_robert.obj": "m",
         "pants_02703.obj": "m"}


def row(name: str, faces: int, req: int, stats: dict, seconds: float, cpu: float) -> str:
    return (
        f"{name:<24} {faces:>6} {req:>4} {stats['n_patches']:>4} {100 * stats['within_2.5pct']:>7.1f} "
        f"{100 * stats['within_5pct']:>7.1f} {100 * stats['worst_stretch']:>7.1f} {stats['corners_max']:>4} "
        f"{stats['corners_mean']:>5.1f} {'yes' if stats['all_disks'] else 'NO':>5} {seconds:>7.2f} {cpu:>6.2f}"
        + ("" if "mirror_agreement" not in stats else f" {100 * stats['mirror_agreement']:>6.1f}")
    )


HEADER = (
    f"{'garment':<24} {'faces':>6} {'req':>4} {'got':>4} {'<=2.5%':>7} {'<=5%':>7} {'worst%':>7} "
    f"{'cmax':>4} {'cmean':>5} {'disks':>5} {'time_s':>7} {'cpu_s':>6}"
)
SYM_HEADER = " mirror%"  # share of faces whose mirror face is in the mirror patch


def read_obj_in_order(path: Path) -> tuple[np.ndarray, np.ndarray]:
    """(n, 3) vertices and (m, 3) faces in file order (the per-face ids follow it; a scene
    loader may regroup faces by object)."""
    verts, faces = [], []
    with open(path) as fh:
        for line in fh:
            if line.startswith("v "):
                verts.append([float(x) for x in line.split()[1:4]])
            elif line.startswith("f "):
                ids = [int(t.split("/")[0]) - 1 for t in line.split()[1:]]
                for k in range(1, len(ids) - 1):
                    faces.append([ids[0], ids[k], ids[k + 1]])
    return np.asarray(verts), np.asarray(faces, dtype=np.int64)


def wetsuit_reference() -> tuple[Garment, PatchLayout]:
    ref = GARMENTS / "reference-layouts"
    vertices, faces = read_obj_in_order(ref / "wetsuit_patch.obj")
    ids = np.loadtxt(ref / "wetsuit_patch.txt", dtype=np.int64)
    face_patch = ids[1 : 1 + int(ids[0])]
    # the published file splits vertices along seams: weld them so seams are shared edges
    w = weld_vertices(vertices, faces)
    g = Garment("wetsuit_patch", w.vertices, w.faces)
    _u, face_patch = np.unique(face_patch, return_inverse=True)
    return g, PatchLayout(face_patch=face_patch.astype(np.int64), n_patches=int(face_patch.max()) + 1)


def main() -> int:
    ap = argparse.ArgumentParser()
    ap.add_argument("--patches", type=int, default=30)
    ap.add_argument("--only", default=None)
    ap.add_argument("--png-dir", default=None)
    ap.add_argument("--symmetric", action="store_true",
                    help="mirror-symmetric layouts (garments symmetric about x = 0)")
    args = ap.parse_args()
    inputs = [(GARMENTS / n, u) for n, u in UNITS.items()]
    inputs += [(p, "auto") for p in sorted(SAMPLES.glob("*.obj"))]
    print("time_s: wall clock (layout + final statistics); cpu_s: this process's CPU time")
    print(HEADER + (SYM_HEADER if args.symmetric else ""))
    for path, units in inputs:
        if args.only and args.only not in path.name or not path.exists():
            continue
        g = load_garment(path, units=units)
        t, c = time.perf_counter(), time.process_time()
        try:
            lay = compute_layout(g, args.patches, Settings(symmetric=args.symmetric))
        except SettingsError as exc:
            print(f"{path.stem:<24} {g.n_faces:>6} {args.patches:>4}  skipped: {exc}")
            continue
        dt, dc = time.perf_counter() - t, time.process_time() - c
        print(row(path.stem, g.n_faces, args.patches, lay.stats, dt, dc), flush=True)
        if args.png_dir:
            render_layout(g.vertices, g.faces, lay.face_patch, Path(args.png_dir) / f"{path.stem}.png")
    if (GARMENTS / "reference-layouts").is_dir() and (not args.only or "wetsuit" in args.only) and not args.symmetric:
        print("\nwetsuit: published SIGGRAPH 2022 layout vs ours, same stretch code")
        print(HEADER)
        rg, rl = wetsuit_reference()
        t, c = time.perf_counter(), time.process_time()
        rs = layout_stats(rg, rl)
        print(row("published (50)", rg.n_faces, 50, rs, time.perf_counter() - t, time.process_time() - c))
        g = load_garment(GARMENTS / "reference-layouts" / "wetsuit.obj", units="m")
        t, c = time.perf_counter(), time.process_time()
        lay = compute_layout(g, 50, Settings())
        print(row("ours (50)", g.n_faces, 50, lay.stats, time.perf_counter() - t, time.process_time() - c))
        if args.png_dir:
            render_layout(g.vertices, g.faces, lay.face_patch, Path(args.png_dir) / "wetsuit_ours.png")
            render_layout(rg.vertices, rg.faces, rl.face_patch, Path(args.png_dir) / "wetsuit_published.png")
    return 0


if __name__ == "__main__":
    sys.exit(main())
