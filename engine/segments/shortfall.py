"""Why a flattened group is dropped, and the explanation of a garment that yields few
multi-patch candidates: which patches' groups fail, why (overlap, compression,
distortion, not a disk), whether the faces that fail lie on sharp folds, and what to try.

The fold allowance (issue 16, "Pleats, folds and gathers"). The paper's limits judge
the worst face of a group's flattening: one face flipped over, or shrunk past
``max_compression``, drops the group. A pressed crease (a pleat, a fold) is where no
flattening lays the mesh flat: its few faces flip or are crushed, so on a pleated skirt
899 of 900 groups failed and the design had one panel per patch. :func:`failure` lets
such faces off, up to ``fold_allowance`` of the group's 3D area (3%), when they lie on a
sharp fold (a face with a vertex on an edge whose dihedral angle exceeds SHARP_FOLD_DEG).
What the tailor gets: the piece is the flattening's outline, which must still be a simple
polygon (an outline that crosses itself always fails: the piece would lie over itself);
inside it, the let-off faces are where the fabric is folded and pressed anyway, and they
hold at most that share of the area, so the piece is at most about twice it short of
fabric along its creases. Faces off the folds are judged as before, so garments without
sharp folds keep their candidates (the Table-1 pairs' designs are unchanged; letting off
faces anywhere cost the Pants + Leggings pair 0.011 of R_A, bench/RESULTS.md "Pleats").
The measures stay those of the whole flattening: the distortion still weighs every face,
R_A and D_p compare with the region's 3D area, and the reconstruction lifts no point
through a crushed or flipped face (engine.panels.reconstruct).
"""

from __future__ import annotations

import dataclasses
from typing import Any, Dict, List, Optional, Tuple

import numpy as np

from ..geometry.flatten import NEAR_COMPRESSION, NEAR_DISTORTION, SHARP_FOLD_DEG, GarmentEdges, sharp_edges
from ..model import Flattening, Garment, Settings
from .patch_graph import Group

# Fewer multi-patch candidates than this share of the free slots is a shortfall, which
# the stats explain (which patches' groups fail, why, and what to try).
FEW_SHARE = 0.5

BOUNDS = {"budget": "budget of {budget} flattened patch groups (segment_budget)",
           "time": "time limit of {s.segment_time_limit:g} s (segment_time_limit)"}


def _flipped(fl: Flattening) -> np.ndarray:
    """(k,) bool: faces of a flattening flipped over in 2D (signed area <= 0)."""
    uv = fl.uv[fl.local_faces]
    e1, e2 = uv[:, 1] - uv[:, 0], uv[:, 2] - uv[:, 0]
    return e1[:, 0] * e2[:, 1] - e1[:, 1] * e2[:, 0] <= 0


def _strict(fl: Flattening, settings: Settings) -> bool:
    """The paper's rule judges ``fl``: no allowance, or a flattening written before its
    face areas and folds were recorded."""
    return settings.fold_allowance <= 0 or fl.face_areas is None or fl.on_fold is None


def limit_shares(fl: Flattening, settings: Settings) -> Tuple[float, float]:
    """(flipped, broken): the shares of a flattening's 3D area on faces flipped over in
    2D, and on faces that break either worst-face limit (flipped, or shrunk past
    ``max_compression``), wherever they lie. Without face areas (a flattening written
    before they were recorded) a share is 1 when any face breaks the limit, else 0."""
    if fl.face_areas is None:
        flipped = 1.0 if fl.overlapping else 0.0
        return flipped, 1.0 if flipped or fl.compression < settings.max_compression else 0.0
    a = np.asarray(fl.face_areas, dtype=float)
    a = a / max(float(a.sum()), 1e-300)
    flipped = _flipped(fl)
    broken = flipped | (fl.stretch.min(axis=1) < settings.max_compression)
    return float(a[flipped].sum()), float(a[broken].sum())


def _off_folds(fl: Flattening, faces: np.ndarray) -> bool:
    """Some of the faces selected by ``faces`` (k,) bool lie off the sharp folds."""
    return bool((faces & ~np.asarray(fl.on_fold, dtype=bool)).any())


def failure(fl: Optional[Flattening], settings: Settings) -> str:
    """Why a flattened group is dropped ("not_disk", "overlap", "distortion",
    "compression"), checked in that order, or "" when it passes the limits.

    "overlap": the outline crosses itself, or faces flip over in 2D off the sharp folds
    or on more than ``fold_allowance`` of the area; "compression": faces flip or shrink
    past ``max_compression`` off the sharp folds or on more than that share. At
    ``fold_allowance`` 0 (and for flattenings written before face areas and folds were
    recorded) any one such face fails the group: the paper's worst-face rule.
    """
    if fl is None:
        return "not_disk"
    allowance = float(settings.fold_allowance)
    if _strict(fl, settings):
        if fl.overlapping:
            return "overlap"
        if fl.distortion > settings.max_distortion:
            return "distortion"
        return "compression" if fl.compression < settings.max_compression else ""
    if not fl.outline_simple:
        return "overlap"  # the cut piece would lie over itself: no crease makes that up
    flipped, broken = limit_shares(fl, settings)
    if flipped > allowance or _off_folds(fl, _flipped(fl)):
        return "overlap"
    if fl.distortion > settings.max_distortion:
        return "distortion"
    if broken > allowance or _off_folds(fl, fl.stretch.min(axis=1) < settings.max_compression):
        return "compression"
    return ""


def hopeless(fl: Flattening, settings: Settings) -> bool:
    """Whether a flattening fails the distortion or compression limit by more than more
    ARAP iterations could change (flatten.NEAR_DISTORTION, NEAR_COMPRESSION): it fails
    them even with both limits relaxed by those margins. Such a group is dropped whether
    its ARAP ran to convergence or all its iterations (flattener.early_judge)."""
    relaxed = dataclasses.replace(settings, max_distortion=settings.max_distortion + NEAR_DISTORTION,
                                  max_compression=settings.max_compression - NEAR_COMPRESSION)
    return failure(fl, relaxed) in ("distortion", "compression")


_ADVICE = {
    "overlap": "faces of their flattenings flip over, as where the surface folds back on itself (pleats, "
               "folds, gathers){beyond}: try a smaller largest group (segment_max 2 or 3)",
    "compression": "some faces must shrink more than the compression limit ({limit:.2f}){beyond}: half of "
                   "these groups would meet it at max_compression {typical:.2f}",
    "distortion": "they stretch more than the distortion limit ({limit:.2f}): half of these groups would meet "
                  "it at max_distortion {typical:.2f}, or try more patches",
    "not_disk": "they are not disks (a group closes around an opening or holds a hole): try more patches",
}
# what the advice adds when fold_allowance lets part of a group's area off
_BEYOND = {"overlap": ", off the sharp folds or over more than the {a:.0%} of a group's area let off on them "
                      "(fold_allowance), or their outline crosses itself",
           "compression": ", off the sharp folds or over more than the {a:.0%} of a group's area let off on them "
                          "(fold_allowance)"}


def sharp_fold_edges(garment: Garment, edges: GarmentEdges, angle_deg: float = SHARP_FOLD_DEG) -> np.ndarray:
    """(s, 2) int64: the two faces of every interior edge whose dihedral angle exceeds
    ``angle_deg`` (their normals differ by more): the sharp folds of the mesh."""
    return edges.edge_faces[sharp_edges(garment, edges.edge_faces, angle_deg)]


def sharp_fold_faces(garment: Garment, edges: GarmentEdges, angle_deg: float = SHARP_FOLD_DEG) -> np.ndarray:
    """(m,) bool: faces on a sharp fold (an edge of :func:`sharp_fold_edges`)."""
    out = np.zeros(garment.n_faces, dtype=bool)
    out[sharp_fold_edges(garment, edges, angle_deg).reshape(-1)] = True
    return out


def _culprit_faces(fl: Flattening, settings: Settings) -> np.ndarray:
    """(j,) garment ids of the faces of a flattening that break a worst-face limit: flipped
    over in 2D, or shrunk past ``max_compression``."""
    return fl.faces[_flipped(fl) | (fl.stretch.min(axis=1) < settings.max_compression)]


def let_off_compression(fl: Flattening, settings: Settings) -> float:
    """The least negative ``max_compression`` at which a flattening would pass the
    compression test of :func:`failure`: the worst stretch left once its flipped faces and
    then its most shrunk faces on sharp folds, up to ``fold_allowance`` of its area, are
    let off (faces off the folds never are)."""
    if _strict(fl, settings):
        return fl.compression
    a = np.asarray(fl.face_areas, dtype=float)
    a = a / max(float(a.sum()), 1e-300)
    flipped, fold = _flipped(fl), np.asarray(fl.on_fold, dtype=bool)
    worst = fl.stretch.min(axis=1)
    off = ~flipped & ~fold
    kept = float(worst[off].min()) if off.any() else 0.0
    on = ~flipped & fold
    order = np.argsort(worst[on], kind="stable")
    past = np.flatnonzero(a[flipped].sum() + np.cumsum(a[on][order]) > settings.fold_allowance)
    return min(kept, float(worst[on][order][past[0]])) if len(past) else kept


def _allowance_to_pass(failed: Dict[Group, str], results: Dict[Group, Optional[Flattening]],
                       settings: Settings) -> Optional[Tuple[float, int]]:
    """(allowance, passed): a fold_allowance (rounded up to 0.01) that would pass half of
    the failed groups a larger one can pass at all, and how many of them it passes; None
    when none can. Those are the groups that failed on overlap or compression only
    through faces on sharp folds, with an outline that does not cross itself."""
    shares = []
    for g, why in failed.items():
        fl = results[g]
        if why not in ("overlap", "compression") or fl.face_areas is None or fl.on_fold is None:
            continue
        broken = _flipped(fl) | (fl.stretch.min(axis=1) < settings.max_compression)
        if fl.outline_simple and not _off_folds(fl, broken):
            shares.append(limit_shares(fl, settings)[1])
    if not shares:
        return None
    allowance = float(np.ceil(np.median(shares) / 0.01 - 1e-9) * 0.01)
    return allowance, sum(1 for x in shares if x <= allowance)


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
        beyond = _BEYOND.get(main, "").format(a=settings.fold_allowance) if settings.fold_allowance > 0 else ""
        values = [let_off_compression(results[g], settings) if main == "compression" else results[g].distortion
                  for g, w in failed.items() if w == main] if main in ("compression", "distortion") else [0.0]
        advice = advice.format(limit=getattr(settings, f"max_{main}", 0.0), beyond=beyond,
                               typical=_typical(values, 0.05 if main == "compression" else 0.01,
                                                down=main == "compression"))
        msg += (f"; most failed on {main.replace('_', ' ')}: {advice}. The groups of patches "
                f"{', '.join(map(str, worst[:5]))} failed most")
    if culprits and on_folds > 0.5 * len(culprits):
        msg += (f". {100 * on_folds / len(culprits):.0f}% of the {len(culprits)} faces that flip or shrink too "
                f"much lie on sharp folds (dihedral over {SHARP_FOLD_DEG:g} deg; {100 * sharp.mean():.0f}% of "
                "the garment's faces): ")
        judge = ("these limits judge the worst face, so a few faces on each fold fail a whole group"
                 if settings.fold_allowance <= 0 else
                 f"these limits let off only {settings.fold_allowance:.0%} of a group's area (fold_allowance)")
        wanted = _allowance_to_pass(failed, results, settings)
        larger = (f"fold_allowance {wanted[0]:.2f} (it would pass {wanted[1]} of these groups), "
                  if wanted is not None and wanted[0] > settings.fold_allowance else "")
        msg += f"{judge}: try {larger}the limit above, or round the folds of the mesh over a few faces"
    if stopped:
        bound = BOUNDS[stopped].format(budget=budget, s=settings)
        msg += f". The search stopped at its {bound}: a larger one may find more"
    return {"kept": kept, "room": room, "flattened": flattened, "failed": by_reason, "patches": patches,
            "cause": main, "limit_faces": len(culprits), "limit_faces_on_sharp_folds": on_folds,
            "budget_spent": stopped == "budget", "time_limit_hit": stopped == "time", "message": msg + "."}
