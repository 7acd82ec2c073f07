"""Speed of the segment distance and the matching program (paper Section 4.2).

Instances: two random "garments" of 30 patches (Voronoi cells of random points in a
rectangle), 300 candidate segments each (every patch, every neighbour pair, then random
connected groups of 3-6 patches); fine outline ~200 vertices, coarse = its corners.

Prints: distance matrix time (both levels, direct and mirrored), the fast distance's
error against the exact one on a sample (fine level: the production setting
segment_distance.LARGE_TOLERANCE and the guaranteed tolerance 1e-3, direct and
mirrored), the IP's time to proven optimum (or its gap at the time limit), its history,
and a re-solve after rejecting one chosen pair.
Targets: distance 300 x 300 < 2 s; IP optimal < 10 s; re-solve < 3 s.
Also prints os.getloadavg(): on a shared machine wall times are inflated by the load.

Real instances first (designs after decompose: the bundled skirt + crop top at 30 and
20 patches, the real skirt + leggings at 30), from /tmp/tune_*.json when present, else
decomposed from the meshes: distance matrix time, IP to proven optimum with its gap over
time, re-solve after rejecting one chosen pair.

    .venv/bin/python bench/bench_matching.py [--seeds 0 1] [--time-limit 30] [--real [NAMES]]
        [--distance-only] [--repeat N] [--fine-pairs N] [--guaranteed]

--distance-only skips the IPs (distance time and errors only); --repeat N reports the
median distance time of N runs; --fine-pairs N sets the n x n sample of the fine-level
error (real instances too; default 12); --guaranteed also times the whole matrix with
every large pair within 1e-3 (LARGE_TOLERANCE = 1e-3).
"""

from __future__ import annotations

import argparse
import os
import sys
import time
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent.parent))

from engine.distance import segment_distance  # noqa: E402
from engine.distance.segment_distance import (COARSE_REFINE_MAX_VERTICES, FINE_REFINE_MAX_VERTICES,  # noqa: E402
                                              FINE_SAMPLES, scale_distance,
                                              shape_distances)
from engine.distance import turning_distance_exact  # noqa: E402
from engine.matching import solve_matching  # noqa: E402
from engine.matching.synthetic import synthetic_instance, voronoi_garment  # noqa: E402
from engine.model import REJECTED  # noqa: E402


def distances(fa, ca, aa, fb, cb, ab, lam=0.2, beta=1.0, repeat=1):
    """(D, wall s, CPU s): both levels, direct and mirrored together as the pipeline does;
    the times are medians over ``repeat`` runs."""
    walls, cpus = [], []
    for _ in range(max(1, repeat)):
        t0, c0 = time.perf_counter(), time.process_time()
        direct, mirrored = shape_distances(fa, ca, fb, cb, lam, (False, True))
        D = np.minimum(direct, mirrored) + beta * scale_distance(aa, ab)
        walls.append(time.perf_counter() - t0)
        cpus.append(time.process_time() - c0)
    return D, float(np.median(walls)), float(np.median(cpus))


def exact_fine(fa, fb, mirror=False):
    """(n, m) exact turning distances by the full sweep of every critical shift (the
    small-pair method, itself checked against turning_distance_exact to 2e-13), on the
    turning functions without their straight vertices: fast enough for 200-vertex outlines."""
    from engine.distance.sweep import full_sweep
    from engine.distance.turning_function import merged_turning, mirrored_turning, turning_functions

    ta = [merged_turning(t) for t in turning_functions(fa)]
    ta = [mirrored_turning(t) for t in ta] if mirror else ta
    tb = [merged_turning(t) for t in turning_functions(fb)]
    out = np.empty((len(ta), len(tb)))
    for i, A in enumerate(ta):
        for j, B in enumerate(tb):
            out[i, j] = full_sweep(A, B)
    return np.sqrt(np.maximum(out, 0.0))


def fine_error(fa, fb, n=12):
    """{setting: (max |err|, most negative err, mean |err|)} of the fine level on n x n
    pairs, direct and mirrored, for the production setting and the guaranteed one; and
    the mean exact distance."""
    from engine.distance import turning_distance_matrices

    exact = [exact_fine(fa[:n], fb[:n], m) for m in (False, True)]
    out = {}
    for label, tol in (("production", segment_distance.LARGE_TOLERANCE), ("guaranteed 1e-3", 1e-3)):
        fast = turning_distance_matrices(fa[:n], fb[:n], (False, True), samples=FINE_SAMPLES,
                                         refine_max_vertices=FINE_REFINE_MAX_VERTICES, tolerance=tol)
        e = np.concatenate([(f - x).ravel() for f, x in zip(fast, exact)])
        out[label] = (float(np.abs(e).max()), float(e.min()), float(np.abs(e).mean()))
    return out, float(np.mean(exact))


def print_fine_error(fa, fb, n):
    errs, dmean = fine_error(fa, fb, n)
    for label, (emax, emin, emean) in errs.items():
        print(f"  fine-level {label} vs exact ({n} x {n}, direct + mirrored): max |err| {emax:.2e}, most negative "
              f"{emin:.1e}, mean {emean:.2e} (mean d {dmean:.3f})")
    return errs["production"][0]


def coarse_error(ca, cb, n=40):
    """(max, mean) |fast - exact| of the coarse level on n x n pairs, direct and mirrored."""
    from engine.distance import mirror_polygon, turning_distance_matrices

    fast = turning_distance_matrices(ca[:n], cb[:n], (False, True), refine_max_vertices=COARSE_REFINE_MAX_VERTICES)
    e = np.concatenate([(f - np.array([[turning_distance_exact(mirror_polygon(a) if m else a, b) for b in cb[:n]]
                                       for a in ca[:n]])).ravel() for f, m in zip(fast, (False, True))])
    return float(np.abs(e).max()), float(np.abs(e).mean())


def ip_run(sa, sb, D, time_limit, label):
    t0 = time.perf_counter()
    res = solve_matching(sa, sb, 30, 30, D, time_limit=time_limit)
    t1 = time.perf_counter() - t0
    print(f"  {label}: status {res.ip.status}, objective {res.ip.objective:.4f}, bound {res.ip.bound:.4f}, "
          f"gap {100 * res.ip.gap:.2f}%, {t1:.2f} s, {len(res.matches)} pairs, "
          f"columns {res.stats.get('columns')} -> {res.stats.get('kept_columns')}, LP {res.stats.get('lp_s', 0):.2f} s")
    print("    history (s, objective, bound):", ", ".join(f"({t:.2f}, {o:.3f}, {b:.3f})" for t, o, b in res.history))
    bad = (res.matches[0].a, res.matches[0].b)
    t0 = time.perf_counter()
    res2 = solve_matching(sa, sb, 30, 30, D, decisions={bad: REJECTED}, hint=res.matches, time_limit=time_limit)
    t2 = time.perf_counter() - t0
    print(f"  re-solve after rejecting (A{bad[0]}, B{bad[1]}): status {res2.ip.status}, objective "
          f"{res2.ip.objective:.4f}, gap {100 * res2.ip.gap:.2f}%, {t2:.2f} s")
    return res.ip.status, t1, res2.ip.status, t2


REPO = Path(__file__).resolve().parent.parent
GARMENTS = Path("/work/shared/garments")
# Real instances: (name, design file made by bench_panels.py build, or the meshes to build it from).
REAL = [
    ("sample30", "/tmp/tune_sample30.json", (REPO / "resources/samples/skirt.obj", "auto"),
     (REPO / "resources/samples/crop_top.obj", "auto"), 30),
    ("sample20", "/tmp/tune_sample20.json", (REPO / "resources/samples/skirt.obj", "auto"),
     (REPO / "resources/samples/crop_top.obj", "auto"), 20),
    ("skirtleg30", "/tmp/tune_skirtleg30.json", (GARMENTS / "skirt_fixed.obj", "cm"),
     (GARMENTS / "leggins.ply", "m"), 30),
]


def real_instance(name, path, mesh_a, mesh_b, patches):
    """(segments_a, segments_b, n_a, n_b, settings) of a decomposed real design: the
    design file when present, else decompose the meshes (slow: minutes)."""
    from engine import pipeline
    from engine.files.design_io import load_design
    from engine.model import Settings

    if Path(path).exists():
        d = load_design(path)
    else:
        from engine.mesh import compare_areas, load_garment, scale_to_area

        if not (Path(mesh_a[0]).exists() and Path(mesh_b[0]).exists()):
            return None
        print(f"{name}: {path} absent, decomposing {mesh_a[0].name} + {mesh_b[0].name} ...", flush=True)
        ga, gb = load_garment(str(mesh_a[0]), units=mesh_a[1]), load_garment(str(mesh_b[0]), units=mesh_b[1])
        if compare_areas(ga, gb).warning:
            gb = scale_to_area(gb, ga.area())
        d = pipeline.decompose(pipeline.new_design(ga, gb, Settings(patches_a=patches, patches_b=patches)))
    return d.segments_a, d.segments_b, d.layout_a.n_patches, d.layout_b.n_patches, d.settings


def cpu() -> float:
    """CPU seconds of this process and its finished children (HiGHS runs in forked children)."""
    t = os.times()
    return t.user + t.system + t.children_user + t.children_system


def real_matrix_time(sa, sb, st, repeat):
    """(D, median wall s, median CPU s) of the production distance matrix."""
    from engine.distance import distance_matrix_with_mirror

    walls, cpus = [], []
    for _ in range(max(1, repeat)):
        t0, c0 = time.perf_counter(), cpu()
        D, _ = distance_matrix_with_mirror(sa, sb, lam=st.lam, beta=st.beta, allow_mirror=st.allow_mirror)
        walls.append(time.perf_counter() - t0)
        cpus.append(cpu() - c0)
    return D, float(np.median(walls)), float(np.median(cpus))


def real_run(name, inst, time_limit, distance_only=False, repeat=1, fine_pairs=12, guaranteed=False):
    sa, sb, na, nb, st = inst
    D, wall, used = real_matrix_time(sa, sb, st, repeat)
    print(f"{name}: {len(sa)} x {len(sb)} segments, {na} + {nb} patches")
    print(f"  distance matrix: {wall:.2f} s wall, {used:.2f} s CPU" + (f" (median of {repeat})" if repeat > 1 else ""))
    if guaranteed:
        kept = segment_distance.LARGE_TOLERANCE
        segment_distance.LARGE_TOLERANCE = 1e-3
        try:
            _, gwall, gused = real_matrix_time(sa, sb, st, 1)
        finally:
            segment_distance.LARGE_TOLERANCE = kept
        print(f"  distance matrix, every large pair within 1e-3: {gwall:.2f} s wall, {gused:.2f} s CPU")
    if fine_pairs:
        fine = [np.asarray(s.flattening.polygon, dtype=float) for s in sa], \
            [np.asarray(s.flattening.polygon, dtype=float) for s in sb]
        print_fine_error(*fine, fine_pairs)
    out = [name, used]
    if distance_only:
        return out + [""] + [float("nan")] * 2 + [""] + [float("nan")] * 2
    first = None  # the first solve's result, which the re-solve rejects a pair of
    for label, dec, hint in (("IP", None, None), ("re-solve", "reject", None)):
        if dec == "reject":
            bad = (first.matches[0].a, first.matches[0].b)
            dec, hint = {bad: REJECTED}, first.matches
        t0, c0 = time.perf_counter(), cpu()
        res = solve_matching(sa, sb, na, nb, D, decisions=dec, hint=hint, time_limit=time_limit)
        wall, used = time.perf_counter() - t0, cpu() - c0
        print(f"  {label}: {res.ip.status}, objective {res.ip.objective:.4f}, bound {res.ip.bound:.4f}, gap "
              f"{100 * res.ip.gap:.2f}%, {wall:.2f} s wall, {used:.2f} s CPU, columns {res.stats.get('columns')} -> "
              f"{res.stats.get('kept_columns')}, LP bound {res.stats.get('lp_bound', float('nan')):.4f}")
        print("    gap over time (s, objective, bound):",
              ", ".join(f"({t:.2f}, {o:.4f}, {b:.4f})" for t, o, b in res.history))
        if label == "IP":
            first = res
        out += [res.ip.status, wall, used]
    return out


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--seeds", type=int, nargs="+", default=[0])
    ap.add_argument("--time-limit", type=float, default=30.0)
    ap.add_argument("--real", nargs="*", default=None, help="real instances only (names; none = all)")
    ap.add_argument("--distance-only", action="store_true", help="time the distance matrix only, no IP")
    ap.add_argument("--repeat", type=int, default=1, help="distance timings: median of this many runs")
    ap.add_argument("--fine-pairs", type=int, default=12, help="fine-level error sample: n x n pairs (0: none)")
    ap.add_argument("--guaranteed", action="store_true", help="also time the matrix with LARGE_TOLERANCE = 1e-3")
    args = ap.parse_args()
    import os

    print(f"load average {os.getloadavg()[0]:.1f} on {os.cpu_count()} cores")
    real_rows = []
    for name, path, ma, mb, patches in REAL:
        if args.real and name not in args.real:
            continue
        inst = real_instance(name, path, ma, mb, patches)
        if inst is None:
            print(f"{name}: neither {path} nor its meshes found, skipped")
            continue
        real_rows.append(real_run(name, inst, args.time_limit, args.distance_only, args.repeat, args.fine_pairs,
                                  args.guaranteed))
    if real_rows:
        print(f"{'real':>10} {'dist CPU':>8} | {'IP':>9} {'wall':>6} {'CPU':>6} | "
              f"{'re-solve':>9} {'wall':>6} {'CPU':>6}")
        for r in real_rows:
            print(f"{r[0]:>10} {r[1]:>8.2f} | {r[2]:>9} {r[3]:>6.2f} {r[4]:>6.2f} | "
                  f"{r[5]:>9} {r[6]:>6.2f} {r[7]:>6.2f}")
    if args.real is not None:
        return
    rows = []
    for seed in args.seeds:
        rng = np.random.default_rng(seed)
        sa, fa, ca, aa = voronoi_garment(30, 300, 6, rng, "A")
        sb, fb, cb, ab = voronoi_garment(30, 300, 6, rng, "B")
        D, t_dist, cpu_dist = distances(fa, ca, aa, fb, cb, ab, repeat=args.repeat)
        cmax, cmean = coarse_error(ca, cb)
        print(f"seed {seed}: {len(sa)} x {len(sb)} segments, fine {np.mean([len(f) for f in fa]):.0f} vertices, "
              f"coarse {np.mean([len(c) for c in ca]):.1f}")
        print(f"  distance matrix (fine + coarse, direct + mirrored): {t_dist:.2f} s wall, {cpu_dist:.2f} s CPU"
              + (f" (median of {args.repeat})" if args.repeat > 1 else ""))
        emax = print_fine_error(fa, fb, args.fine_pairs) if args.fine_pairs else float("nan")
        print(f"  coarse-level fast vs exact (40 x 40, direct + mirrored): max |err| {cmax:.2e}, mean {cmean:.2e}")
        if args.distance_only:
            rows.append((seed, cpu_dist, emax) + ("", float("nan")) * 4)
            continue
        v = ip_run(sa, sb, D, args.time_limit, "IP, Voronoi instance")
        sa2, sb2, D2 = synthetic_instance(30, 300, seed=seed)
        s = ip_run(sa2, sb2, D2, args.time_limit, "IP, synthetic-distance instance")
        rows.append((seed, cpu_dist, emax) + v + s)
    print()
    print("(dist s = CPU seconds of the distance matrix: the machine is shared, wall time varies)")
    print(f"{'seed':>4} {'dist s':>7} {'fine err':>9} | {'voronoi IP':>12} {'s':>6} {'re-solve':>10} {'s':>6} | "
          f"{'synthetic IP':>12} {'s':>6} {'re-solve':>10} {'s':>6}")
    for r in rows:
        print(f"{r[0]:>4} {r[1]:>7.2f} {r[2]:>9.1e} | {r[3]:>12} {r[4]:>6.2f} {r[5]:>10} {r[6]:>6.2f} | "
              f"{r[7]:>12} {r[8]:>6.2f} {r[9]:>10} {r[10]:>6.2f}")


if __name__ == "__main__":
    main()
