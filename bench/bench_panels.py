"""Speed of panel fitting, reconstruction and the measures on synthetic garments.

Run: .venv/bin/python bench/bench_panels.py
Targets (2 cores, unloaded): one energy evaluation < 0.5 ms for a 200-vertex boundary;
one panel fit (defaults: 300 iterations, 2 restarts, 4- and 5-gon) < 3 s; 8 pairs on 2
processes < 15 s (the paper reports 1.3-2.5 min of fitting for 7-16 panels).
"""

from __future__ import annotations

import sys
import time
import timeit
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parent.parent
sys.path[:0] = [str(ROOT), str(ROOT / "tests")]

from engine.assembly import assembly_plan  # noqa: E402
from engine.metrics import compute_metrics  # noqa: E402
from engine.model import Design, Garment, Settings  # noqa: E402
from engine.panels import fit_panel, fit_panels  # noqa: E402
from engine.panels.energy import PanelEnergy, Target  # noqa: E402
from engine.panels.fit import oriented_box  # noqa: E402
from test_panels_meshes import grid, make_segment  # noqa: E402


N_PAIRS = 8


def tapered_sheet(w, h, taper, bulge, nx=40, ny=60, seg_id=0, side="A"):
    """A flat panel-like sheet: narrower at the top by ``taper``, a curved side."""
    uv, faces = grid(nx, ny, w, h)
    t = uv[:, 1] / h
    x = uv[:, 0] * (1 - taper * t) + bulge * np.sin(np.pi * t) * (uv[:, 0] / w)
    pts = np.c_[x, uv[:, 1]]
    g = Garment(f"sheet{seg_id}", np.c_[pts, np.zeros(len(pts))], faces)
    return g, make_segment(g, np.arange(len(faces)), np.zeros(len(faces), np.int64), pts, seg_id, side, (0,))


def main():
    s = Settings()
    ga, a = tapered_sheet(0.4, 0.6, 0.2, 0.03)
    gb, b = tapered_sheet(0.42, 0.58, 0.1, -0.02, seg_id=0, side="B")
    print(f"boundary vertices: {len(a.flattening.boundary)} and {len(b.flattening.boundary)}")
    e = PanelEnergy(Target.of(a.flattening.polygon, a.flattening.coarse_polygon),
                    Target.of(b.flattening.polygon, b.flattening.coarse_polygon), s)
    box = oriented_box(a.flattening.polygon, b.flattening.polygon).ravel()
    n = 300
    per = timeit.timeit(lambda: e(box), number=n) / n
    print(f"energy evaluation: {per * 1e3:.3f} ms")
    t = time.perf_counter()
    p = fit_panel(a, b, s)
    print(f"fit_panel: {time.perf_counter() - t:.2f} s, {len(p.corners)} corners, energy {p.energy:.4f}, "
          f"evaluations {p.terms['evaluations']:.0f}, gap ratio A {p.terms['gap_ratio_a']:.4f} B {p.terms['gap_ratio_b']:.4f}")
    pairs = []
    for i in range(N_PAIRS):
        _, sa = tapered_sheet(0.3 + 0.02 * i, 0.5, 0.1 + 0.01 * i, 0.02, nx=20, ny=30, seg_id=i, side="A")
        _, sb = tapered_sheet(0.31 + 0.02 * i, 0.48, 0.12, -0.01 * i, nx=20, ny=30, seg_id=i, side="B")
        pairs.append((sa, sb))
    for procs in (1, 2):
        t = time.perf_counter()
        fit_panels(pairs, s, processes=procs)
        print(f"fit_panels, {N_PAIRS} pairs, {procs} process(es): {time.perf_counter() - t:.1f} s")
    d = Design(ga, gb, settings=s, segments_a=[a], segments_b=[b], panels=[p])
    t = time.perf_counter()
    m = compute_metrics(d)
    print(f"compute_metrics (2 reconstructions + Chamfer): {time.perf_counter() - t:.2f} s, "
          f"R_A {m['R_A']:.3f} E_rec {m['E_rec']:.5f} D_p {m['D_p']:.3f}")
    t = time.perf_counter()
    assembly_plan(d, "A")
    print(f"assembly_plan: {time.perf_counter() - t:.3f} s")


if __name__ == "__main__":
    main()
