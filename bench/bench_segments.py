"""Candidate segments on real garments: groups enumerated and kept, coverage, time, and
their effect on the matching.

Usage: .venv/bin/python bench/bench_segments.py [--patches 30] [--serial] [names or paths...]
       .venv/bin/python bench/bench_segments.py --match [A B] [--design CACHED.json]
           [--units-a cm --units-b m] [--time-limit 30]
The first form prints, per garment, the groups counted/flattened/kept, the kept candidates
per size and the coverage (min/mean over patches of the candidates of that size holding the
patch). --match runs decompose + find_matches on a pair (default: the bundled skirt +
crop top) and prints objective, LP bound, pairs (= panels) and the size mix of the pairs;
with --design, the layouts come from that saved design and its own candidates are matched
again as the "cached" row (the before of a change), next to the candidates computed now.
Uses engine.layout.compute_layout when it exists, else a k-means layout of face centroids
(patches of k-means are not always disks; those are reported, not hidden).
"""

from __future__ import annotations

import argparse
import sys
import time
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))

from engine.model import Garment, PatchLayout, Settings  # noqa: E402
from engine.segments.candidates import coverage, enumerate_segments  # noqa: E402

GARMENTS = ROOT.parent / "shared" / "garments"
SAMPLES = ROOT / "resources" / "samples"
SIZES = range(1, 7)
DEFAULT = ["skirt_fixed.obj", "shirt_tpose.obj", "leggins.ply", "pants_02703.obj"]
CM = {"skirt_fixed.obj"}


def load(name: str) -> Garment:
    try:
        from engine.mesh import load_garment  # type: ignore

        # a path (e.g. resources/samples/pleated_skirt.obj), else a shared garment's name
        return load_garment(name if Path(name).is_file() else str(GARMENTS / name))
    except ImportError:
        import trimesh

        mesh = trimesh.load(str(GARMENTS / name), process=True, force="mesh")
        scale = 0.01 if name in CM else 1.0
        return Garment(name, np.asarray(mesh.vertices, float) * scale, np.asarray(mesh.faces, np.int64), scale=scale)


def kmeans_layout(garment: Garment, k: int, seed: int = 0) -> PatchLayout:
    from scipy.cluster.vq import kmeans2

    c = garment.vertices[garment.faces].mean(axis=1)
    _, labels = kmeans2(c, k, seed=seed, minit="++", iter=30)
    used = np.unique(labels)
    remap = np.full(k, -1)
    remap[used] = np.arange(len(used))
    return PatchLayout(face_patch=remap[labels].astype(np.int64), n_patches=len(used))


def layout_for(garment: Garment, k: int, settings: Settings) -> tuple[PatchLayout, str]:
    try:
        from engine.layout import compute_layout  # type: ignore

        return compute_layout(garment, k, settings), "compute_layout"
    except ImportError:
        return kmeans_layout(garment, k), "k-means"


def check_flattenings(g: Garment, layout: PatchLayout, segments) -> None:
    """Warm-started candidates against a cold LSCM + 30 ARAP flattening, and the time of
    flatten_faces on the largest kept segment."""
    from engine.geometry.flatten import flatten_faces, garment_edges

    edges = garment_edges(g)
    multi = [s for s in segments if len(s.patches) > 1]
    sample = multi[:: max(1, len(multi) // 15)][:15]
    diffs = []
    for seg in sample:
        cold = flatten_faces(g, seg.flattening.faces, layout.face_patch, edges=edges)
        diffs.append(abs(cold.distortion - seg.flattening.distortion))
    big = max(segments, key=lambda s: len(s.flattening.faces))
    times = []
    for _ in range(3):
        t = time.perf_counter()
        fl = flatten_faces(g, big.flattening.faces, layout.face_patch, edges=edges)
        times.append(time.perf_counter() - t)
    print(f"    warm vs cold distortion on {len(sample)} kept groups: max diff {max(diffs, default=0):.4f}; "
          f"largest kept segment {len(big.flattening.faces)} faces, {len(big.patches)} patches: "
          f"flatten_faces {min(times):.3f} s, distortion {fl.distortion:.4f}, compression {fl.compression:.3f}")


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("names", nargs="*", default=None)
    ap.add_argument("--patches", type=int, default=30)
    ap.add_argument("--serial", action="store_true")
    ap.add_argument("--max-size", type=int, default=6)
    ap.add_argument("--match", action="store_true", help="candidates and matching on a pair of garments")
    ap.add_argument("--design", default=None, help="with --match: a saved design giving layouts and the 'cached' row")
    ap.add_argument("--units-a", default="auto")
    ap.add_argument("--units-b", default="auto")
    ap.add_argument("--time-limit", type=float, default=30.0)
    args = ap.parse_args()
    if args.match:
        match_bench(args)
        return
    args.names = args.names or DEFAULT
    settings = Settings(segment_max=args.max_size)
    print(f"{'garment':22s} {'faces':>6s} {'layout':>14s} {'patches':>7s} {'counted':>8s} {'enum':>6s} {'disk':>6s} "
          f"{'kept':>5s} {'d_dist':>6s} {'d_comp':>6s} {'d_ovl':>6s} {'d_cap':>6s} {'maxK':>4s} {'wrk':>3s} {'time_s':>7s}")
    for name in args.names:
        g = load(name)
        t = time.perf_counter()
        layout, how = layout_for(g, args.patches, settings)
        t_layout = time.perf_counter() - t
        res = enumerate_segments(g, layout, settings, parallel=not args.serial)
        s = res.stats
        print(f"{name:22s} {g.n_faces:6d} {how + f' {t_layout:.1f}s':>14s} {layout.n_patches:7d} {s['counted']:8d} {s['enumerated']:6d} {s['disk']:6d} "
              f"{s['kept']:5d} {s['dropped_distortion']:6d} {s['dropped_compression']:6d} {s['dropped_overlap']:6d} {s['dropped_cap']:6d} "
              f"{s['max_size']:4d} {s['workers']:3d} {s['time_s']:7.2f}")
        print("    " + size_line(res.segments, layout.n_patches))
        print(f"    search: {s['flattened']} groups flattened ({s['flattened'] - layout.n_patches} multi-patch), "
              f"budget {s['budget']}" + (", spent" if s["budget_spent"] else ", not reached")
              + (", stopped on the time limit" if s.get("time_limit_hit") else ""))
        for note in s["notes"]:
            print("    note:", note)
        if s.get("shortfall"):
            print("    few candidates:", s["shortfall"]["message"])
        check_flattenings(g, layout, res.segments)


def size_line(segments, n_patches: int) -> str:
    """Kept per size and coverage min/mean per size."""
    cov = coverage(segments, n_patches)
    parts = [f"{k}:{sum(1 for x in segments if len(x.patches) == k)} cov {cov[k][0]}/{cov[k][1]:.1f}" for k in sorted(cov)]
    return "kept by size (count, coverage min/mean): " + ", ".join(parts)


def match_row(label: str, design, t_seg: float, t_match: float) -> None:
    from collections import Counter

    mix = Counter((len(design.segments_a[m.a].patches), len(design.segments_b[m.b].patches)) for m in design.matches)
    sizes = lambda segs: "/".join(str(sum(1 for x in segs if len(x.patches) == k)) for k in SIZES)  # noqa: E731
    covs = []
    for segs, lay in ((design.segments_a, design.layout_a), (design.segments_b, design.layout_b)):
        cov = {k: v for k, v in coverage(segs, lay.n_patches).items() if k > 1}
        covs.append(f"{min((v[0] for v in cov.values()), default=0)}/{np.mean([v[1] for v in cov.values()]) if cov else 0:.1f}")
    ip = design.ip
    num = lambda x: "-" if x is None else f"{x:.3f}"  # noqa: E731  (no solution within the time limit)
    print(f"{label:8s} {sizes(design.segments_a):>22s} {sizes(design.segments_b):>22s} {covs[0]:>8s} {covs[1]:>8s} "
          f"{t_seg:7.1f} {t_match:7.1f} {num(ip.objective):>7s} {num(ip.bound):>7s} {ip.status:>9s} {len(design.matches):5d}  "
          + " ".join(f"{a}-{b}:{c}" for (a, b), c in sorted(mix.items())))


def match_bench(args) -> None:
    """Candidates and matching on one pair, as in `reconfig design`."""
    from engine.files.design_io import load_design
    from engine.mesh import compare_areas, load_garment, scale_to_area
    from engine.pipeline import decompose, find_matches, new_design

    print(f"{'rows':8s} {'A kept by size 1..6':>22s} {'B kept by size 1..6':>22s} {'covA':>8s} {'covB':>8s} "
          f"{'seg_s':>7s} {'match_s':>7s} {'object':>7s} {'bound':>7s} {'status':>9s} {'pairs':>5s}  pair sizes A-B:count")
    print("  (cov: min over sizes 2..6 of the min over patches / mean over sizes of the mean; times are wall seconds)")
    if args.design:
        cached = load_design(args.design)
        settings = cached.settings
        settings.time_limit = args.time_limit
        base = cached.with_changes(matches=[], decisions=[], panels=[], ip=None)
        t = time.perf_counter()
        before = find_matches(base)
        match_row("cached", before, float("nan"), time.perf_counter() - t)
        t = time.perf_counter()
        segs = {}
        for lab, g, lay in (("A", cached.garment_a, cached.layout_a), ("B", cached.garment_b, cached.layout_b)):
            segs[lab] = enumerate_segments(g, lay, settings, garment_label=lab, parallel=not args.serial).segments
        t_seg = time.perf_counter() - t
        now = cached.with_changes(segments_a=segs["A"], segments_b=segs["B"], matches=[], decisions=[], panels=[],
                    distance=None, mirrored=None, ip=None, stale=[])
    else:
        names = args.names or [str(SAMPLES / "skirt.obj"), str(SAMPLES / "crop_top.obj")]
        paths = [n if Path(n).exists() else str(GARMENTS / n) for n in names]
        ga = load_garment(paths[0], units=args.units_a)
        gb = load_garment(paths[1], units=args.units_b)
        if compare_areas(ga, gb).warning:
            gb = scale_to_area(gb, ga.area())  # as `reconfig design --scale-to-match`
        settings = Settings(patches_a=args.patches, patches_b=args.patches, time_limit=args.time_limit)
        t = time.perf_counter()
        now = decompose(new_design(ga, gb, settings))
        t_seg = now.timings_s.get("segments", time.perf_counter() - t)
    t = time.perf_counter()
    after = find_matches(now)
    match_row("now", after, t_seg, time.perf_counter() - t)


if __name__ == "__main__":
    main()
