"""Why a pleated or gathered skirt's patch groups fail the candidate limits (issue 16,
"Pleats, folds and gathers").

Usage: .venv/bin/python bench/pleat_failures.py [--patches 30] [--iterations 30] [meshes...]
(default: the bundled pleated_skirt.obj, gathered_skirt.obj and, as the control,
straight_skirt.obj).

Per garment: the share of faces on sharp folds (an edge with a dihedral angle over
segments.SHARP_FOLD_DEG) and how many sharp edges the patch layout leaves inside patches
against on its seams; then, for the single patches, every pair of neighbour patches and
80 seeded random triples: how many fail on overlap (faces flipped in 2D, or an outline
that crosses itself), compression (the worst face) and distortion (the area-weighted
mean), how many of the faces that break a worst-face limit lie on sharp folds, and how
many groups would pass if the worst 3% of a group's area were let off those two tests,
and how many pass the engine's limits with its fold allowance (faces on sharp folds up
to settings.fold_allowance of the area let off: engine.segments.shortfall.failure).
"""

from __future__ import annotations

import argparse
import dataclasses
import sys
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))

from engine.geometry.flatten import NotADiskError, flatten_faces, garment_edges  # noqa: E402
from engine.layout import compute_layout  # noqa: E402
from engine.mesh import load_garment  # noqa: E402
from engine.model import Settings  # noqa: E402
from engine.segments.patch_graph import group_faces, patch_adjacency, patch_faces  # noqa: E402
from engine.segments.shortfall import _culprit_faces, failure, sharp_fold_edges, sharp_fold_faces  # noqa: E402

SAMPLES = ROOT / "resources" / "samples"
LET_OFF = 0.03  # share of a group's area let off the worst-face tests in the "lenient" count


def groups_to_try(adjacency, n_patches: int, triples: int = 80, seed: int = 0):
    """Single patches, every pair of neighbours, ``triples`` seeded random connected triples."""
    pairs = sorted({tuple(sorted((p, q))) for p in adjacency for q in adjacency[p]})
    tri = sorted({tuple(sorted((p, q, r)))
                  for p, q in pairs for r in adjacency[p] | adjacency[q] if r not in (p, q)})
    pick = np.random.default_rng(seed).choice(len(tri), min(triples, len(tri)), replace=False)
    return {"single patches": [(p,) for p in range(n_patches)], "pairs": pairs,
            "triples": [tri[i] for i in sorted(pick)]}


def lenient_pass(fl, settings: Settings, area: np.ndarray) -> bool:
    """The limits with the worst LET_OFF of the group's area let off the flip and
    compression tests. area: (m,) garment face areas."""
    from engine.geometry.flatten import _is_simple

    a = area[fl.faces] / area[fl.faces].sum()
    uv = fl.uv[fl.local_faces]
    e1, e2 = uv[:, 1] - uv[:, 0], uv[:, 2] - uv[:, 0]
    flipped = e1[:, 0] * e2[:, 1] - e1[:, 1] * e2[:, 0] <= 0
    worst = fl.stretch.min(axis=1)
    order = np.argsort(worst)
    kth = worst[order][min(np.searchsorted(np.cumsum(a[order]), LET_OFF), len(order) - 1)]
    return (_is_simple(fl.polygon) and a[flipped].sum() <= LET_OFF and kth >= settings.max_compression
            and fl.distortion <= settings.max_distortion)


def analyse(garment, face_patch, groups, settings: Settings, sharp: np.ndarray, iterations: int) -> str:
    """One line of counts for ``groups`` (tuples of patch ids)."""
    edges = garment_edges(garment)
    per = patch_faces(face_patch)
    area = garment.face_areas()
    why = {"": 0, "overlap": 0, "compression": 0, "distortion": 0, "not_disk": 0}
    culprits, on_folds, lenient, allowed, dist = 0, 0, 0, 0, []
    worst_face = dataclasses.replace(settings, fold_allowance=0.0)  # the columns: the paper's rule
    for g in groups:
        try:
            fl = flatten_faces(garment, group_faces(per, g), face_patch, iterations=iterations, edges=edges)
        except NotADiskError:
            why["not_disk"] += 1
            continue
        why[failure(fl, worst_face)] += 1
        allowed += not failure(fl, settings)
        dist.append(fl.distortion)
        bad = _culprit_faces(fl, settings)
        culprits += len(bad)
        on_folds += int(sharp[bad].sum())
        lenient += lenient_pass(fl, settings, area)
    return (f"{len(groups):4d} groups: pass {why['']:4d}, overlap {why['overlap']:4d}, compression "
            f"{why['compression']:4d}, distortion {why['distortion']:3d}, not a disk {why['not_disk']:3d}; "
            f"median distortion {np.median(dist) if dist else float('nan'):.4f}; faces past the worst-face limits "
            f"{culprits}, on sharp folds {100 * on_folds / max(culprits, 1):.0f}%; pass with {LET_OFF:.0%} let off "
            f"{lenient}; pass with fold_allowance {settings.fold_allowance:g} {allowed}")


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("meshes", nargs="*",
                    default=[str(SAMPLES / f"{k}_skirt.obj") for k in ("pleated", "gathered", "straight")])
    ap.add_argument("--patches", type=int, default=30)
    ap.add_argument("--iterations", type=int, default=30, help="ARAP iterations (the engine's: 30)")
    args = ap.parse_args()
    settings = Settings()
    for path in args.meshes:
        g = load_garment(path)
        layout = compute_layout(g, args.patches, settings)
        if layout.vertices is not None:  # flatten the cut the engine flattens (seams slid onto smooth lines)
            g = dataclasses.replace(g, vertices=np.asarray(layout.vertices, dtype=float))
        fp = np.asarray(layout.face_patch)
        edges = garment_edges(g)
        sharp = sharp_fold_faces(g, edges)
        sharp_edges = sharp_fold_edges(g, edges)
        inside = int((fp[sharp_edges[:, 0]] == fp[sharp_edges[:, 1]]).sum())
        print(f"{Path(path).name}: {g.n_faces} faces, {layout.n_patches} patches; faces on sharp folds "
              f"{100 * sharp.mean():.1f}%; sharp edges: {inside} inside patches, "
              f"{len(sharp_edges) - inside} on seams")
        adjacency = patch_adjacency(g, fp, edges)
        for label, groups in groups_to_try(adjacency, layout.n_patches).items():
            print(f"  {label:15s} " + analyse(g, fp, groups, settings, sharp, args.iterations))


if __name__ == "__main__":
    main()
