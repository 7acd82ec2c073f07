"""A CAD-resolution garment: the bundled skirt subdivided to about 77k faces (and, with
--twice, 300k) against the bundled crop top, through the whole method. Prints the load
(remeshing to the working resolution), each step's time and the measures.

    .venv/bin/python bench/bench_large_mesh.py [--levels 2]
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
from engine.pipeline import run_all  # noqa: E402
from engine.measures.report import design_report  # noqa: E402

SAMPLES = ROOT / "resources" / "samples"


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__)
    ap.add_argument("--levels", type=int, default=2, help="times to subdivide (each x4 faces)")
    args = ap.parse_args()
    skirt = trimesh.load(SAMPLES / "skirt.obj", process=False)
    v, f = np.asarray(skirt.vertices), np.asarray(skirt.faces)
    for _ in range(args.levels):
        v, f = trimesh.remesh.subdivide(v, f)
    with tempfile.TemporaryDirectory() as tmp:
        big = Path(tmp) / "skirt_fine.obj"
        trimesh.Trimesh(v, f, process=False).export(big)
        t0 = time.perf_counter()
        ga = load_garment(big, units="m")
        t_load = time.perf_counter() - t0
    gb = load_garment(SAMPLES / "crop_top.obj", units="m")
    t1 = time.perf_counter()
    d = run_all(ga, gb)
    total = time.perf_counter() - t1
    rep = design_report(d)
    m, t = rep["metrics"], rep["timings_s"]
    print("| file faces | working faces | load + remesh s | layout s | segments s | distance s | ip s | fit s | "
          "design s | panels | R_A | D_p |")
    print("|---|---|---|---|---|---|---|---|---|---|---|---|")
    print(f"| {len(f)} | {ga.n_faces} | {t_load:.1f} | {t['layout']:.1f} | {t['segments']:.1f} | {t['distance']:.1f} | "
          f"{t['ip']:.1f} | {t['fit']:.1f} | {total:.1f} | {m['panels']} | {m['R_A']:.3f} | {m['D_p']:.3f} |")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
