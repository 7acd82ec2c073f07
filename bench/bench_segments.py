"""Candidate segments on real garments: groups enumerated and kept, and the time taken.

Usage: .venv/bin/python bench/bench_segments.py [--patches 30] [--serial] [names...]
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
from engine.segments import enumerate_segments  # noqa: E402

GARMENTS = ROOT.parent / "shared" / "garments"
DEFAULT = ["skirt_fixed.obj", "shirt_tpose.obj", "leggins.ply", "pants_02703.obj"]
CM = {"skirt_fixed.obj"}


def load(name: str) -> Garment:
    try:
        from engine.mesh import load_garment  # type: ignore

        return load_garment(str(GARMENTS / name))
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
    from engine.flatten import flatten_faces, garment_edges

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
    ap.add_argument("names", nargs="*", default=DEFAULT)
    ap.add_argument("--patches", type=int, default=30)
    ap.add_argument("--serial", action="store_true")
    ap.add_argument("--max-size", type=int, default=6)
    args = ap.parse_args()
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
        for note in s["notes"]:
            print("    note:", note)
        check_flattenings(g, layout, res.segments)


if __name__ == "__main__":
    main()
