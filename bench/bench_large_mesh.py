"""A CAD-resolution garment: the bundled skirt remeshed to a sixteenth of --faces (default
120k) and subdivided twice (or, with --levels N and --faces 0, subdivided N times), against
the bundled crop top, through the whole method. Prints the load (remeshing to the working
resolution), the full mesh read again and its faces mapped to the working copy's
(engine.mesh.full, engine.mesh.transfer), each step's time and the measures on the full
mesh and on the working copy.

    .venv/bin/python bench/bench_large_mesh.py [--faces 120000] [--levels 2] [--remesh-only]

--remesh-only prints just the remesh to the working resolution, in this process and in
the child process a large load uses (engine.mesh.repair), and whether they agree.
"""

from __future__ import annotations

import argparse
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))

import numpy as np  # noqa: E402
import trimesh  # noqa: E402

from engine.mesh import load_garment  # noqa: E402
from engine.mesh.repair import repair_mesh  # noqa: E402
from engine.mesh.transfer import map_faces  # noqa: E402
from engine.mesh.validate import WORKING_FACES  # noqa: E402
from engine.pipeline import run_all  # noqa: E402
from engine.measures.report import design_report  # noqa: E402

SAMPLES = ROOT / "resources" / "samples"


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__)
    ap.add_argument("--faces", type=int, default=120_000,
                    help="about this many faces in the file (0: --levels subdivisions of the skirt as it is)")
    ap.add_argument("--levels", type=int, default=2, help="times to subdivide (each x4 faces)")
    ap.add_argument("--remesh-only", action="store_true", help="only time the remesh, in-process and in a child")
    args = ap.parse_args()
    skirt = trimesh.load(SAMPLES / "skirt.obj", process=False)
    v, f = np.asarray(skirt.vertices), np.asarray(skirt.faces)
    levels = args.levels
    if args.faces:  # a coarser or finer skirt first, so that two subdivisions land near --faces
        # (the remesh lands about 7% under its target)
        v, f = repair_mesh(v, f, target_faces=max(round(args.faces / 16 * 1.07), 500), in_child=False)
        levels = 2
    for _ in range(levels):
        v, f = trimesh.remesh.subdivide(v, f)
    if args.remesh_only:
        return remesh_rows(v, f)
    with tempfile.TemporaryDirectory() as tmp:  # kept to the end: the measures read the full mesh again
        big = Path(tmp) / "skirt_fine.obj"
        trimesh.Trimesh(v, f, process=False).export(big)
        t0 = time.perf_counter()
        ga = load_garment(big, units="m")
        t_load = time.perf_counter() - t0
        t_read, t_map = full_mesh_times(ga)
        gb = load_garment(SAMPLES / "crop_top.obj", units="m")
        t1 = time.perf_counter()
        d = run_all(ga, gb)
        total = time.perf_counter() - t1
        rep = design_report(d)
        t_full, t_working = measure_times(d)
    m, t = rep["metrics"], rep["timings_s"]
    fa = m["full_mesh"]["A"]
    print("| file faces | working faces | load + remesh s | full mesh read s | transfer s | layout s | segments s | "
          "distance s | ip s | fit s | design s | load + design s | panels | R_A full / working (A) | "
          "E_rec full / working (A) | area working / full | offset max mm | D_p | measures s full / working only |")
    print("|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|")
    print(f"| {len(f)} | {ga.n_faces} | {t_load:.1f} | {t_read:.1f} | {t_map:.2f} | {t['layout']:.1f} | "
          f"{t['segments']:.1f} | {t['distance']:.1f} | {t['ip']:.1f} | {t['fit']:.1f} | {total:.1f} | "
          f"{t_load + total:.1f} | {m['panels']} | {fa['R_A_full']:.3f} / {fa['R_A_working']:.3f} | "
          f"{fa['E_rec_full']:.5f} / {fa['E_rec_working']:.5f} | {fa['area_ratio']:.4f} | "
          f"{1000 * fa['offset_max']:.2f} | {m['D_p']:.3f} | {t_full:.1f} / {t_working:.1f} |")
    return 0


def measure_times(design) -> tuple:
    """(s for the measures with the full mesh, its file already read; s for them on the working
    copy only, as before the full mesh was carried back): what the full surface adds to Fit."""
    import dataclasses

    from engine.measures.metrics import compute_metrics

    t0 = time.perf_counter()
    compute_metrics(design)
    t1 = time.perf_counter()
    working = design.with_changes(garment_a=dataclasses.replace(design.garment_a, source_faces=0))
    compute_metrics(working)
    return t1 - t0, time.perf_counter() - t1


def full_mesh_times(garment) -> tuple:
    """(s to read and check the file again, s to map its faces to the working copy's), cold."""
    from engine.mesh.read import read_mesh
    from engine.mesh.validate import check_raw

    t0 = time.perf_counter()
    checked = check_raw(read_mesh(garment.source), garment.units)
    t1 = time.perf_counter()
    map_faces(checked.vertices, checked.faces, garment.vertices, garment.faces)
    t2 = time.perf_counter()
    return t1 - t0, t2 - t1


def remesh_rows(v: np.ndarray, f: np.ndarray) -> int:
    """The remesh of (V (n, 3), F (m, 3)) to WORKING_FACES, here and in a child, timed."""
    print("| file faces | working faces | in-process s | child s | identical |")
    print("|---|---|---|---|---|")
    t0 = time.perf_counter()
    here = repair_mesh(v, f, target_faces=WORKING_FACES, in_child=False)
    t1 = time.perf_counter()
    there = repair_mesh(v, f, target_faces=WORKING_FACES, in_child=True)
    t2 = time.perf_counter()
    same = all(a.dtype == b.dtype and a.tobytes() == b.tobytes() for a, b in zip(here, there))
    print(f"| {len(f)} | {len(here[1])} | {t1 - t0:.1f} | {t2 - t1:.1f} | {'yes' if same else 'NO'} |")
    return 0 if same else 1


if __name__ == "__main__":
    raise SystemExit(main())
