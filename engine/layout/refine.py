"""Refining a partition: disks only, patches that fail the stretch test split, neighbours
that pass together merged back towards the requested count, too many corners removed.

Every operation works on a labelling (m,) int64 and returns a new one; labels are kept
compact (0..n-1). The metric is the field-aware face graph of :mod:`.metric`, so splits
follow the cross field too.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Callable, Dict, List, Optional, Tuple

import numpy as np
import scipy.sparse
import scipy.sparse.csgraph

from ..progress import check
from .boundaries import faces_form_disk, repair_pieces
from .dual_graph import DualGraph
from .partition import compact_labels, farthest_point_seeds, lloyd_partition
from .patch_stretch import StretchCache
from .patch_topology import corners_per_patch, patch_boundaries, patch_topology

MAX_CORNERS = 8
SPLIT_ITERATIONS = 6
# Refinement flattens with fewer ARAP iterations than the final statistics and seams move a
# little afterwards: aim this share of the allowed failing faces, not all of it.
FAIL_MARGIN = 0.6
RETREAT_CANDIDATES = 3
RETREAT_LAYERS = 3


@dataclass
class RefineContext:
    """What the refinement steps share: the garment's graph, metric (m, m) sparse,
    free_faces (m,) bool, the stretch cache and the limits."""

    graph: DualGraph
    metric: scipy.sparse.csr_matrix
    free_faces: np.ndarray
    stretch: StretchCache
    limit: float
    share: float
    angles: np.ndarray
    min_faces: int


def split_patch(ctx: RefineContext, labels: np.ndarray, p: int) -> np.ndarray:
    """Split patch p in two by a small Lloyd relaxation inside it; the new half gets a new
    label (n). Returns labels unchanged when p is too small to split."""
    idx = np.flatnonzero(labels == p)
    if len(idx) < max(4, ctx.min_faces):
        return labels
    sub = ctx.metric[idx][:, idx].tocsr()
    # faces on p's boundary: garment edge or a metric step leaving p
    outside = np.ones(len(labels), dtype=bool)
    outside[idx] = False
    leaves = np.asarray((ctx.metric[idx] @ outside.astype(float)) > 0).ravel()
    local_free = ctx.free_faces[idx] | leaves
    start = int(np.argmax(local_free)) if local_free.any() else 0
    seeds = farthest_point_seeds(sub, 2, start=start)
    if len(seeds) < 2:
        return labels
    halves = lloyd_partition(sub, 2, local_free, iterations=SPLIT_ITERATIONS, seeds=seeds)
    out = labels.copy()
    out[idx[halves == 1]] = labels.max() + 1
    return out


def tidy(ctx: RefineContext, labels: np.ndarray) -> np.ndarray:
    return compact_labels(repair_pieces(ctx.graph, labels))


def enforce_disks(ctx: RefineContext, labels: np.ndarray, cancel=None, max_rounds: int = 40) -> np.ndarray:
    """Split (or absorb enclosed islands of) patches until every patch is a disk."""
    lab = tidy(ctx, labels)
    for _ in range(max_rounds):
        check(cancel)
        top = patch_topology(ctx.graph, lab)
        bad = np.flatnonzero(~top.is_disk)
        if len(bad) == 0:
            return lab
        changed = False
        for p in bad:
            # an island: a neighbour whose only contact is p and no free edge -> join p
            island = _islands_in(ctx, lab, int(p))
            if island:
                for q in island:
                    lab[lab == q] = p
                changed = True
                continue
            new = split_patch(ctx, lab, int(p))
            if new is not lab:
                lab = new
                changed = True
        lab = tidy(ctx, lab)
        if not changed:
            return lab
    return lab


def _islands_in(ctx: RefineContext, lab: np.ndarray, p: int) -> List[int]:
    ef = ctx.graph.edge_faces
    la = lab[ef[:, 0]]
    lb = np.where(ef[:, 1] >= 0, lab[np.maximum(ef[:, 1], 0)], -1)
    out = []
    for q in np.unique(np.concatenate([lb[la == p], la[lb == p]])):
        if q < 0 or q == p:
            continue
        touch = np.concatenate([lb[la == q], la[lb == q]])
        touch = touch[touch != q]
        if len(touch) and np.all(touch == p):
            out.append(int(q))
    return out


def neighbour_pairs(graph: DualGraph, lab: np.ndarray) -> List[Tuple[int, int]]:
    ie = graph.interior
    a = lab[graph.edge_faces[ie, 0]]
    b = lab[graph.edge_faces[ie, 1]]
    d = a != b
    pairs = np.unique(np.stack([np.minimum(a[d], b[d]), np.maximum(a[d], b[d])], axis=1), axis=0)
    return [(int(x), int(y)) for x, y in pairs]


def _over(ctx: RefineContext, lab: np.ndarray, n: int) -> np.ndarray:
    return np.array([ctx.stretch.measure(np.flatnonzero(lab == p)).n_over(ctx.limit) for p in range(n)])


def refine_stretch(
    ctx: RefineContext,
    labels: np.ndarray,
    target: int,
    max_count: int,
    progress: Optional[Callable] = None,
    cancel=None,
) -> np.ndarray:
    """Split the worst patch while the garment's share of faces within the limit is below
    the target share (and the count allows); then merge neighbour pairs whose union is a
    disk with at most MAX_CORNERS corners and that keep the garment within the target (or
    do not add failing faces), smallest damage first, down to the requested count."""
    lab = labels
    m = len(lab)
    allowed_over = int(np.floor(FAIL_MARGIN * (1.0 - ctx.share) * m))
    while True:
        check(cancel)
        n = int(lab.max()) + 1
        over = _over(ctx, lab, n)
        if over.sum() <= allowed_over or n >= max_count:
            break
        worst = int(np.argmax(over))
        if over[worst] == 0:
            break
        new = split_patch(ctx, lab, worst)
        if new is lab:
            break
        lab = enforce_disks(ctx, new, cancel)
        if progress:
            progress(None, f"split patch {worst}: {n + 1} patches")
    return merge_down(ctx, lab, target, progress, cancel)


def merge_down(
    ctx: RefineContext, lab: np.ndarray, target: int, progress=None, cancel=None, force: bool = False
) -> np.ndarray:
    """Merge neighbour pairs, smallest union first, while the count exceeds ``target``.

    A pair is merged when its union is a disk with at most MAX_CORNERS corners and either
    adds no failing face or keeps the garment within the target share. Pairs are tried
    smallest first (which also evens out patch sizes), so only a few unions are flattened
    per merge instead of every neighbour pair. ``force`` drops the stretch condition (to
    bring a count back within its tolerance: disks and corners still hold)."""
    m = len(lab)
    allowed_over = int(np.floor(FAIL_MARGIN * (1.0 - ctx.share) * m))
    rejected: set = set()
    while int(lab.max()) + 1 > target:
        check(cancel)
        n = int(lab.max()) + 1
        over = _over(ctx, lab, n)
        total = int(over.sum())
        size = np.bincount(lab, minlength=n)
        pairs = sorted(neighbour_pairs(ctx.graph, lab), key=lambda pq: (size[pq[0]] + size[pq[1]], pq))
        merged = False
        for p, q in pairs:
            ids = np.flatnonzero((lab == p) | (lab == q))
            key = ids.tobytes()
            if key in rejected:
                continue
            res = ctx.stretch.measure(ids)
            extra = res.n_over(ctx.limit) - over[p] - over[q] if res.worst is not None else None
            if extra is None or (not force and extra > 0 and total + extra > allowed_over):
                rejected.add(key)
                continue
            trial = lab.copy()
            trial[trial == q] = p
            trial = compact_labels(trial)
            newp = int(trial[ids[0]])
            if (not patch_topology(ctx.graph, trial).is_disk[newp]
                    or _corner_count(ctx, trial, [newp])[newp] > MAX_CORNERS):
                rejected.add(key)
                continue
            lab = trial
            merged = True
            if progress:
                progress(None, f"merged two patches: {n - 1} patches")
            break
        if not merged:
            break
    return lab


def _corner_count(ctx: RefineContext, lab: np.ndarray, only=None) -> np.ndarray:
    """(n,) corners per patch; with ``only`` (k,) int, counted for those patches only
    (0 elsewhere)."""
    n = int(lab.max()) + 1
    sel = None if only is None else np.asarray(sorted(set(int(x) for x in only)), dtype=np.int64)
    return corners_per_patch(patch_boundaries(ctx.graph, lab, ctx.angles, only=sel), n)


def _excess(ctx: RefineContext, lab: np.ndarray, only=None) -> int:
    return int(np.maximum(_corner_count(ctx, lab, only) - MAX_CORNERS, 0).sum())


def _touching(ctx: RefineContext, lab: np.ndarray, patches) -> np.ndarray:
    """(k,) the given patches and every patch sharing an edge with one of them."""
    ie = ctx.graph.interior
    a = lab[ctx.graph.edge_faces[ie, 0]]
    b = lab[ctx.graph.edge_faces[ie, 1]]
    sel = np.isin(a, patches) | np.isin(b, patches)
    return np.unique(np.concatenate([np.asarray(patches, dtype=np.int64), a[sel], b[sel]]))


def enforce_corners(
    ctx: RefineContext, labels: np.ndarray, max_count: int, cancel=None, rounds: int = 30
) -> np.ndarray:
    """Patches with more than MAX_CORNERS corners: first let the neighbour with the shortest
    run along it retreat (its faces touching the patch join the patch, a few layers deep),
    else split the patch."""
    lab = labels
    for _ in range(rounds):
        check(cancel)
        corners = _corner_count(ctx, lab)
        bad = np.flatnonzero(corners > MAX_CORNERS)
        if len(bad) == 0:
            return lab
        p = int(bad[np.argmax(corners[bad])])
        excess = int(np.maximum(corners - MAX_CORNERS, 0).sum())
        trial = _retreat_shortest(ctx, lab, p, excess)
        if trial is not None:
            trial = compact_labels(trial)
        if trial is None and int(lab.max()) + 1 < max_count:
            t2 = enforce_disks(ctx, split_patch(ctx, lab, p), cancel)
            if int(np.maximum(_corner_count(ctx, t2) - MAX_CORNERS, 0).sum()) < excess:
                trial = t2
        if trial is None:
            return lab
        lab = trial
    return lab


def is_disk_patch(graph: DualGraph, ids: np.ndarray) -> bool:
    """Whether faces ``ids`` (k,) are one edge-connected disk."""
    if len(ids) == 0:
        return False
    inside = np.zeros(graph.n_faces, dtype=bool)
    inside[ids] = True
    ef = graph.edge_faces[np.unique(graph.face_edges[ids])]
    ef = ef[(ef[:, 1] >= 0) & inside[ef[:, 0]] & inside[np.maximum(ef[:, 1], 0)]]
    loc = np.full(graph.n_faces, -1, dtype=np.int64)
    loc[ids] = np.arange(len(ids))
    adj = scipy.sparse.coo_matrix((np.ones(len(ef)), (loc[ef[:, 0]], loc[ef[:, 1]])), shape=(len(ids), len(ids)))
    n_c, _ = scipy.sparse.csgraph.connected_components(adj, directed=False)
    return n_c == 1 and faces_form_disk(graph.faces[ids])


def _retreat_shortest(ctx: RefineContext, lab: np.ndarray, p: int, excess: int) -> Optional[np.ndarray]:
    """Labels where one neighbour q of p gave up its faces along p (up to RETREAT_LAYERS layers), so
    the corner excess of the patches around falls; None when no neighbour can."""
    graph = ctx.graph
    ef = graph.edge_faces
    ie = graph.interior
    a, b = ef[ie].T
    la, lb = lab[a], lab[b]
    runs: Dict[int, float] = {}
    sel = (la == p) & (lb != p)
    for y, ln in zip(lb[sel], graph.edge_len[ie][sel]):
        runs[int(y)] = runs.get(int(y), 0.0) + ln
    sel = (lb == p) & (la != p)
    for x, ln in zip(la[sel], graph.edge_len[ie][sel]):
        runs[int(x)] = runs.get(int(x), 0.0) + ln
    # the shortest runs are the ones a retreat can remove; longer ones would need a redesign
    for q, _len in sorted(runs.items(), key=lambda kv: (kv[1], kv[0]))[:RETREAT_CANDIDATES]:
        around = _touching(ctx, lab, [p, q])
        before = _excess(ctx, lab, around)
        trial = lab.copy()
        for _layer in range(RETREAT_LAYERS):
            ta, tb = trial[a], trial[b]
            grab = np.unique(np.concatenate([a[(ta == q) & (tb == p)], b[(tb == q) & (ta == p)]]))
            if len(grab) == 0 or np.count_nonzero(trial == q) - len(grab) < ctx.min_faces:
                break
            trial[grab] = p
            # only p and q changed: check just them (labels keep their numbers, no compaction)
            if not (is_disk_patch(graph, np.flatnonzero(trial == p))
                    and is_disk_patch(graph, np.flatnonzero(trial == q))):
                continue
            if _excess(ctx, trial, _touching(ctx, trial, [p, q])) < before:
                return trial.copy()
    return None
