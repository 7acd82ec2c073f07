"""Speed and quality of panel fitting, reconstruction and the measures.

Run: .venv/bin/python bench/bench_panels.py                  (synthetic sheets)
     .venv/bin/python bench/bench_panels.py --build NAME A.obj B.obj PATCHES
         decompose + match once, cached as /tmp/tune_NAME.json (real pairs from
         ../shared/garments stay outside the repository)
     .venv/bin/python bench/bench_panels.py /tmp/tune_*.json [--processes 2]
         fit + evaluate only, on cached designs: prints the table
         (panels, R_A, E_rec, E_rec_worn, D_p, fit CPU / wall seconds)
Targets (issue, ~30 patches per garment): R_A >= 0.95, E_rec <= 0.012, D_p <= 1.10; the
fit a few seconds for 10-15 panels (~0.2-0.5 s CPU per panel on an idle core).
CPU time (time.process_time, summed over the panels' own cpu_s when fitted in worker
processes) is the number to compare on a shared, loaded machine.
"""

from __future__ import annotations

import sys
import time
import timeit
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parent.parent
sys.path[:0] = [str(ROOT), str(ROOT / "tests")]

from engine.assembly.plan import assembly_plan  # noqa: E402
from engine.measures.metrics import compute_metrics  # noqa: E402
from engine.model import Design, Garment, Settings  # noqa: E402
from engine.panels import fit_pairs, fit_panel  # noqa: E402
from engine.panels.energy import PanelEnergy, Target  # noqa: E402
from engine.panels.fit import oriented_box  # noqa: E402
from meshes import grid  # noqa: E402
from panel_fixtures import make_segment  # noqa: E402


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
          f"evaluations {p.terms['evaluations']:.0f}, gap ratio A {p.terms['gap_ratio_a']:.4f} "
          f"B {p.terms['gap_ratio_b']:.4f}")
    pairs = []
    for i in range(N_PAIRS):
        _, sa = tapered_sheet(0.3 + 0.02 * i, 0.5, 0.1 + 0.01 * i, 0.02, nx=20, ny=30, seg_id=i, side="A")
        _, sb = tapered_sheet(0.31 + 0.02 * i, 0.48, 0.12, -0.01 * i, nx=20, ny=30, seg_id=i, side="B")
        pairs.append((sa, sb))
    for procs in (1, 2):
        t = time.perf_counter()
        fit_pairs(pairs, s, processes=procs)
        print(f"fit_pairs, {N_PAIRS} pairs, {procs} process(es): {time.perf_counter() - t:.1f} s")
    d = Design(ga, gb, settings=s, segments_a=[a], segments_b=[b], panels=[p])
    t = time.perf_counter()
    m = compute_metrics(d)
    print(f"compute_metrics (2 reconstructions + Chamfer): {time.perf_counter() - t:.2f} s, "
          f"R_A {m['R_A']:.3f} E_rec {m['E_rec']:.5f} D_p {m['D_p']:.3f}")
    t = time.perf_counter()
    assembly_plan(d, "A")
    print(f"assembly_plan: {time.perf_counter() - t:.3f} s")


def build(name, path_a, path_b, patches, time_limit=30.0):
    from engine import pipeline
    from engine.files.design_io import save_design
    from engine.mesh import compare_areas, load_garment, scale_to_area

    ga, gb = load_garment(path_a), load_garment(path_b)
    if compare_areas(ga, gb).warning:
        gb = scale_to_area(gb, ga.area())
    s = Settings(patches_a=patches, patches_b=patches, time_limit=time_limit)
    d = pipeline.find_matches(pipeline.decompose(pipeline.new_design(ga, gb, s)))
    out = f"/tmp/tune_{name}.json"
    save_design(d, out)
    print(f"{out}: {len(d.matches)} matched pairs")


def table(paths, processes=1):
    import dataclasses

    from engine import pipeline
    from engine.files.design_io import load_design
    from engine.panels import fit_pairs

    print(f"{'design':28s} {'panels':>6s} {'R_A':>6s} {'E_rec':>7s} {'E_worn':>7s} {'D_p':>6s} "
          f"{'fit CPU s':>9s} {'wall s':>7s} {'CPU/panel':>9s} {'evals/panel':>11s} {'5-gons':>6s}")
    for path in paths:
        d = load_design(path)
        # the current defaults for the fit (the cached design keeps its layout settings)
        defaults = Settings()
        d = dataclasses.replace(d, settings=dataclasses.replace(
            d.settings, w_gap=defaults.w_gap, fit_iterations=defaults.fit_iterations,
            fit_restarts=defaults.fit_restarts))
        c0, w0 = time.process_time(), time.perf_counter()
        panels = fit_pairs([(d.segments_a[m.a], d.segments_b[m.b]) for m in d.matches], d.settings, processes=processes)
        wall = time.perf_counter() - w0
        cpu = time.process_time() - c0 if processes == 1 else sum(p.terms.get("cpu_s", 0.0) for p in panels)
        m = pipeline.evaluate(d.with_changes(panels=panels)).metrics
        n = max(m["panels"], 1)
        print(f"{Path(path).stem:28s} {m['panels']:6d} {m['R_A']:6.3f} {m['E_rec']:7.4f} "
              f"{m.get('E_rec_worn', float('nan')):7.4f} {m['D_p']:6.3f} {cpu:9.1f} {wall:7.1f} {cpu / n:9.2f} "
              f"{np.mean([p.terms.get('evaluations', 0.0) for p in panels]):11.0f} "
              f"{sum(len(p.corners) == 5 for p in panels):6d}", flush=True)


if __name__ == "__main__":
    args = sys.argv[1:]
    if args and args[0] == "--build":
        build(args[1], args[2], args[3], int(args[4]))
    elif args:
        procs = 1
        if "--processes" in args:
            i = args.index("--processes")
            procs = int(args[i + 1])
            del args[i:i + 2]
        table(args, procs)
    else:
        main()
