"""The matching program on real designs: first solve and re-solve after one rejection.

Instances: designs after decompose at 30 patches per garment, 300 candidates each
(pants + leggings, skirt + leggings, two shirts, the bundled skirt + crop top). Each is
read from its design file when present, else decomposed from the meshes and saved there
(20-60 s each); D is cached beside it (``<design>.D.npy``) unless ``--fresh-distance``.

Per instance and run it prints status, objective, bound, gap, the time to the first
cover (a cover found by the search, not the singles fallback), the time to the proof
(when optimal), wall and CPU seconds (this process, HiGHS in its threads), and the
history. Targets (issue): proven optimal < 10 s, re-solve after one rejection < 3 s.
The machine is shared: os.getloadavg() is printed, quote CPU seconds and medians.

    .venv/bin/python bench/bench_matching_real.py [--names pantsleg30 ...] [--time-limit 30] [--repeat 1]
        [--cost D|pipeline]
"""

from __future__ import annotations

import argparse
import os
import statistics
import sys
import time
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent.parent))

from engine.matching import solve_matching  # noqa: E402
from engine.model import REJECTED  # noqa: E402

REPO = Path(__file__).resolve().parent.parent
G = Path("/work/shared/garments")
S = REPO / "resources/samples"
# name: (design file, (mesh A, units), (mesh B, units))
INSTANCES = {
    "pantsleg30": ("/tmp/m_pantsleg30.json", (G / "pants_02703.obj", "m"), (G / "leggins.ply", "m")),
    "skirtleg30": ("/tmp/m_skirtleg30.json", (G / "skirt_fixed.obj", "cm"), (G / "leggins.ply", "m")),
    "shirts30": ("/tmp/m_shirts30.json", (G / "shirt_tpose.obj", "m"), (G / "shirt_robert.obj", "m")),
    "sample30": ("/tmp/m_sample30.json", (S / "skirt.obj", "auto"), (S / "crop_top.obj", "auto")),
}


def cpu() -> float:
    """CPU seconds of this process (HiGHS runs in its threads) and its finished children."""
    t = os.times()
    return t.user + t.system + t.children_user + t.children_system


def load(name: str, fresh_distance: bool):
    """(design, D (na, nb)) of one instance; decomposes and saves the design when absent."""
    from engine import pipeline
    from engine.files.design_io import load_design, save_design
    from engine.distance import distance_matrix_with_mirror
    from engine.mesh import compare_areas, load_garment, scale_to_area
    from engine.model import Settings

    path, (ma, ua), (mb, ub) = INSTANCES[name]
    if Path(path).exists():
        d = load_design(path)
    else:
        print(f"{name}: decomposing {ma.name} + {mb.name} ...", flush=True)
        ga, gb = load_garment(str(ma), units=ua), load_garment(str(mb), units=ub)
        if compare_areas(ga, gb).warning:
            gb = scale_to_area(gb, ga.area())
        d = pipeline.decompose(pipeline.new_design(ga, gb, Settings(patches_a=30, patches_b=30)))
        save_design(d, path)
    cache = Path(path).with_suffix(".D.npy")
    if cache.exists() and not fresh_distance:
        D = np.load(cache)
    else:
        s = d.settings
        D, _ = distance_matrix_with_mirror(d.segments_a, d.segments_b, lam=s.lam, beta=s.beta,
                                           allow_mirror=s.allow_mirror)
        np.save(cache, D)
    return d, D


def pipeline_cost(d, D, path: str, fresh: bool) -> np.ndarray:
    """(na, nb) what pipeline.find_matches minimises: D plus the misfit terms (cached)."""
    from engine.matching.cost import matching_cost

    cache = Path(path).with_suffix(".C.npy")
    if cache.exists() and not fresh:
        return np.load(cache)
    C = matching_cost(d, D)
    np.save(cache, C)
    return C


def run(d, D, time_limit: float, decisions=None, hint=None):
    """One solve: (result, wall s, CPU s)."""
    t0, c0 = time.perf_counter(), cpu()
    res = solve_matching(d.segments_a, d.segments_b, d.layout_a.n_patches, d.layout_b.n_patches, D,
                         decisions=decisions, hint=hint, time_limit=time_limit)
    return res, time.perf_counter() - t0, cpu() - c0


def row(name: str, label: str, res, wall: float, used: float) -> dict:
    ip = res.ip
    first = res.history[0][0] if res.history else None
    return {"name": name, "run": label, "status": ip.status, "objective": ip.objective, "gap": ip.gap,
            "first": first, "proof": ip.time_s if ip.status == "optimal" else None, "wall": wall, "cpu": used,
            "pairs": len(res.matches)}


def show(r: dict) -> str:
    f = lambda v, fmt: "-" if v is None else format(v, fmt)  # noqa: E731
    return (f"{r['name']:>10} {r['run']:>8} {r['status']:>9} {f(r['objective'], '.4f'):>9} "
            f"{f(None if r['gap'] is None else 100 * r['gap'], '.2f'):>6}% {f(r['first'], '.2f'):>6} "
            f"{f(r['proof'], '.2f'):>6} {r['wall']:>6.2f} {r['cpu']:>6.2f} {r['pairs']:>5}")


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--names", nargs="*", default=list(INSTANCES))
    ap.add_argument("--time-limit", type=float, default=30.0)
    ap.add_argument("--repeat", type=int, default=1)
    ap.add_argument("--fresh-distance", action="store_true")
    ap.add_argument("--cost", choices=("D", "pipeline"), default="D",
                    help="D alone (the paper's objective) or D + w_misfit terms (what find_matches solves)")
    args = ap.parse_args()
    print(f"load average {os.getloadavg()[0]:.1f} on {os.cpu_count()} cores, time limit {args.time_limit:.0f} s, "
          f"cost {args.cost}")
    rows = []
    for name in args.names:
        d, D = load(name, args.fresh_distance)
        if args.cost == "pipeline":
            D = pipeline_cost(d, D, INSTANCES[name][0], args.fresh_distance)
        for rep in range(args.repeat):
            res, wall, used = run(d, D, args.time_limit)
            rows.append(row(name, "first", res, wall, used))
            print(show(rows[-1]), flush=True)
            print("    history (s, objective, bound):",
                  ", ".join(f"({t:.2f}, {o:.4f}, {b:.4f})" for t, o, b in res.history), flush=True)
            bad = (res.matches[0].a, res.matches[0].b)
            res2, wall, used = run(d, D, args.time_limit, {bad: REJECTED}, res.matches)
            rows.append(row(name, "re-solve", res2, wall, used))
            print(show(rows[-1]), f"(rejected A{bad[0]}-B{bad[1]})", flush=True)
    print()
    print(f"{'instance':>10} {'run':>8} {'status':>9} {'objective':>9} {'gap':>7} {'first':>6} {'proof':>6} "
          f"{'wall':>6} {'CPU':>6} {'pairs':>5}")
    for r in rows:
        print(show(r))
    if args.repeat > 1:
        print("\nmedians (wall, CPU):")
        for name in args.names:
            for label in ("first", "re-solve"):
                sel = [r for r in rows if r["name"] == name and r["run"] == label]
                print(f"{name:>10} {label:>8} {statistics.median(r['wall'] for r in sel):6.2f} "
                      f"{statistics.median(r['cpu'] for r in sel):6.2f}")


if __name__ == "__main__":
    main()
