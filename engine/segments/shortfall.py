"""Why a flattened group is dropped, and the explanation of a garment that yields few
multi-patch candidates: which patches' groups fail, why (overlap, compression,
distortion, not a disk), whether the faces that fail lie on sharp folds, and what to try."""

from __future__ import annotations

from typing import Any, Dict, List, Optional

import numpy as np

from ..geometry.flatten import GarmentEdges
from ..model import Flattening, Garment, Settings
from .patch_graph import Group

# Fewer multi-patch candidates than this share of the free slots is a shortfall, which
# the stats explain (which patches' groups fail, why, and what to try).
FEW_SHARE = 0.5

BOUNDS = {"budget": "budget of {budget} flattened patch groups (segment_budget)",
           "time": "time limit of {s.segment_time_limit:g} s (segment_time_limit)"}


def failure(fl: Optional[Flattening], settings: Settings) -> str:
    """Why a flattened group is dropped ("not_disk", "overlap", "distortion",
    "compression"), checked in that order, or "" when it passes the limits."""
    if fl is None:
        return "not_disk"
    if fl.overlapping:
        return "overlap"
    if fl.distortion > settings.max_distortion:
        return "distortion"
    if fl.compression < settings.max_compression:
        return "compression"
    return ""


SHARP_FOLD_DEG = 60.0  # dihedral angle over which an edge is a sharp fold (a pressed crease)

_ADVICE = {
    "overlap": "faces of their flattenings flip over, as where the surface folds back on itself (pleats, "
               "folds, gathers): try a smaller largest group (segment_max 2 or 3)",
    "compression": "some faces must shrink more than the compression limit ({limit:.2f}): half of these groups "
                   "would meet it at max_compression {typical:.2f}",
    "distortion": "they stretch more than the distortion limit ({limit:.2f}): half of these groups would meet "
                  "it at max_distortion {typical:.2f}, or try more patches",
    "not_disk": "they are not disks (a group closes around an opening or holds a hole): try more patches",
}


def sharp_fold_edges(garment: Garment, edges: GarmentEdges, angle_deg: float = SHARP_FOLD_DEG) -> np.ndarray:
    """(s, 2) int64: the two faces of every interior edge whose dihedral angle exceeds
    ``angle_deg`` (their normals differ by more): the sharp folds of the mesh."""
    t = np.asarray(garment.vertices, dtype=float)[np.asarray(garment.faces)]
    n = np.cross(t[:, 1] - t[:, 0], t[:, 2] - t[:, 0])
    n /= np.maximum(np.linalg.norm(n, axis=1, keepdims=True), 1e-300)
    ef = edges.edge_faces[(edges.edge_faces >= 0).all(axis=1)]
    return ef[(n[ef[:, 0]] * n[ef[:, 1]]).sum(axis=1) < np.cos(np.radians(angle_deg))]


def sharp_fold_faces(garment: Garment, edges: GarmentEdges, angle_deg: float = SHARP_FOLD_DEG) -> np.ndarray:
    """(m,) bool: faces on a sharp fold (an edge of :func:`sharp_fold_edges`)."""
    out = np.zeros(garment.n_faces, dtype=bool)
    out[sharp_fold_edges(garment, edges, angle_deg).reshape(-1)] = True
    return out


def _culprit_faces(fl: Flattening, settings: Settings) -> np.ndarray:
    """(j,) garment ids of the faces of a flattening that break a worst-face limit: flipped
    over in 2D, or shrunk past ``max_compression``."""
    uv = fl.uv[fl.local_faces]
    e1, e2 = uv[:, 1] - uv[:, 0], uv[:, 2] - uv[:, 0]
    flipped = e1[:, 0] * e2[:, 1] - e1[:, 1] * e2[:, 0] <= 0
    return fl.faces[flipped | (fl.stretch.min(axis=1) < settings.max_compression)]


def _typical(values: List[float], step: float, down: bool) -> float:
    """The median of ``values`` rounded outwards to ``step`` (down for compression, up
    for distortion): a limit at which about half of those groups would pass."""
    m = float(np.median(values)) / step
    return (np.floor(m) if down else np.ceil(m)) * step


def shortfall(failed: Dict[Group, str], results: Dict[Group, Optional[Flattening]], sharp: np.ndarray,
              kept: int, room: int, n_patches: int, settings: Settings, flattened: int,
              stopped: str, budget: int) -> Optional[Dict[str, Any]]:
    """The explanation of a garment that yields few multi-patch candidates (fewer than
    FEW_SHARE of the room), or None.

    failed: multi-patch group -> reason (see :func:`failure`); results: their
    flattenings; sharp: (m,) bool faces on sharp folds (:func:`sharp_fold_faces`);
    flattened: multi-patch groups flattened; stopped: "budget" or "time" when the search
    stopped on that bound, else "". Returns counts of the dropped groups by
    reason, the patches whose groups failed most (worst first, with counts by reason),
    the faces that broke the worst-face limits and how many lie on sharp folds, and a
    message saying what to try.
    """
    if room <= 0 or kept >= FEW_SHARE * room:
        return None
    by_reason = {k: 0 for k in ("overlap", "compression", "distortion", "not_disk")}
    per_patch = np.zeros((n_patches, len(by_reason)), dtype=np.int64)
    col = {k: i for i, k in enumerate(by_reason)}
    culprits: set = set()
    for g, why in failed.items():
        by_reason[why] += 1
        per_patch[list(g), col[why]] += 1
        if why in ("overlap", "compression"):
            culprits.update(int(f) for f in _culprit_faces(results[g], settings))
    worst = [int(p) for p in np.argsort(-per_patch.sum(axis=1), kind="stable")[:8] if per_patch[p].sum() > 0]
    patches = [{"patch": p, **{k: int(per_patch[p, col[k]]) for k in by_reason}} for p in worst]
    on_folds = int(sharp[list(culprits)].sum()) if culprits else 0
    main = max(by_reason, key=lambda k: by_reason[k]) if failed else None
    total = sum(by_reason.values())
    parts = ", ".join(f"{by_reason[k]} {k.replace('_', ' ')}" for k in by_reason if by_reason[k])
    msg = (f"only {kept} multi-patch candidate{'' if kept == 1 else 's'} for {room} free slots, so the design "
           f"will have about one panel per patch: {total} of the {flattened} multi-patch groups flattened "
           f"failed the limits "
           f"({parts or 'none'})")
    if main:
        advice = _ADVICE[main]
        if main in ("compression", "distortion"):
            values = [getattr(results[g], main) for g, w in failed.items() if w == main]
            advice = advice.format(limit=getattr(settings, f"max_{main}"),
                                   typical=_typical(values, 0.05 if main == "compression" else 0.01,
                                                    down=main == "compression"))
        msg += (f"; most failed on {main.replace('_', ' ')}: {advice}. The groups of patches "
                f"{', '.join(map(str, worst[:5]))} failed most")
    if culprits and on_folds > 0.5 * len(culprits):
        msg += (f". {100 * on_folds / len(culprits):.0f}% of the {len(culprits)} faces that flip or shrink too "
                f"much lie on sharp folds (dihedral over {SHARP_FOLD_DEG:g} deg; {100 * sharp.mean():.0f}% of "
                "the garment's faces): these limits judge the worst face, so a few faces on each fold fail a "
                "whole group: try the limit above, or round the folds of the mesh over a few faces")
    if stopped:
        bound = BOUNDS[stopped].format(budget=budget, s=settings)
        msg += f". The search stopped at its {bound}: a larger one may find more"
    return {"kept": kept, "room": room, "flattened": flattened, "failed": by_reason, "patches": patches,
            "cause": main, "limit_faces": len(culprits), "limit_faces_on_sharp_folds": on_folds,
            "budget_spent": stopped == "budget", "time_limit_hit": stopped == "time", "message": msg + "."}
