"""Patches grown from seeds over the field-aware face graph (a geodesic Lloyd relaxation).

Seeds start by farthest-point sampling (deterministic: the first seed is the face farthest
from face 0); each iteration assigns every face to its nearest seed (one multi-source
Dijkstra) and moves each seed to its patch's inner-most face (the face farthest from the
patch boundary), which makes patches compact without needing centroids on a curved surface.
"""

from __future__ import annotations

from typing import Optional

import numpy as np
import scipy.sparse
import scipy.sparse.csgraph

from ..progress import check

LLOYD_ITERATIONS = 12


def nearest_seed(metric: scipy.sparse.csr_matrix, seeds: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """(m,) index into ``seeds`` of each face's nearest seed, and (m,) the distance."""
    dist, _pred, src = scipy.sparse.csgraph.dijkstra(
        metric, directed=False, indices=np.asarray(seeds, dtype=np.int64), min_only=True, return_predecessors=True
    )
    lookup = np.full(metric.shape[0], -1, dtype=np.int64)
    lookup[seeds] = np.arange(len(seeds))
    label = np.where(src >= 0, lookup[np.maximum(src, 0)], -1)
    return label, dist


def farthest_point_seeds(
    metric: scipy.sparse.csr_matrix, k: int, start: int = 0, mask: Optional[np.ndarray] = None
) -> np.ndarray:
    """(k,) face ids, each the farthest (in the metric) from those before; restricted to
    faces where ``mask`` (m,) bool is true when given."""
    m = metric.shape[0]
    allowed = np.ones(m, dtype=bool) if mask is None else mask
    d0 = scipy.sparse.csgraph.dijkstra(metric, directed=False, indices=start)
    d0 = np.where(allowed & np.isfinite(d0), d0, -1.0)
    seeds = [int(np.argmax(d0))]
    best = scipy.sparse.csgraph.dijkstra(metric, directed=False, indices=seeds[0])
    for _ in range(1, k):
        cand = np.where(allowed, best, -1.0)
        # unreachable faces (another piece) are the farthest of all
        cand = np.where(np.isinf(cand), np.finfo(float).max, cand)
        s = int(np.argmax(cand))
        if cand[s] <= 0:
            break
        seeds.append(s)
        best = np.minimum(best, scipy.sparse.csgraph.dijkstra(metric, directed=False, indices=s))
    return np.asarray(seeds, dtype=np.int64)


def inner_faces(metric: scipy.sparse.csr_matrix, labels: np.ndarray, free_faces: np.ndarray) -> np.ndarray:
    """(n,) for each label 0..n-1 the face farthest from its patch boundary (ties: lowest id).

    free_faces: (m,) bool, faces touching the garment's own boundary."""
    coo = metric.tocoo()
    same = labels[coo.row] == labels[coo.col]
    inside = scipy.sparse.csr_matrix((coo.data[same], (coo.row[same], coo.col[same])), shape=metric.shape)
    boundary = free_faces.copy()
    boundary[coo.row[~same]] = True
    src = np.flatnonzero(boundary)
    n = int(labels.max()) + 1
    if len(src) == 0:
        d = np.zeros(len(labels))
    else:
        d = scipy.sparse.csgraph.dijkstra(inside, directed=False, indices=src, min_only=True)
    d = np.where(np.isfinite(d), d, 0.0)
    order = np.lexsort((np.arange(len(labels)), -d, labels))  # by label, then deepest, then id
    first = np.ones(len(order), dtype=bool)
    first[1:] = labels[order][1:] != labels[order][:-1]
    out = np.full(n, -1, dtype=np.int64)
    out[labels[order][first]] = order[first]
    return out


def lloyd_partition(
    metric: scipy.sparse.csr_matrix,
    n_patches: int,
    free_faces: np.ndarray,
    iterations: int = LLOYD_ITERATIONS,
    seeds: Optional[np.ndarray] = None,
    cancel=None,
) -> np.ndarray:
    """(m,) int64 labels in [0, n) of a relaxed geodesic Voronoi partition."""
    if seeds is None:
        seeds = farthest_point_seeds(metric, n_patches)
    labels, _ = nearest_seed(metric, seeds)
    for _ in range(iterations):
        check(cancel)
        new = inner_faces(metric, labels, free_faces)
        new = new[new >= 0]
        if np.array_equal(np.sort(new), np.sort(seeds)):
            break
        seeds = new
        labels, _ = nearest_seed(metric, seeds)
    return compact_labels(labels)


def compact_labels(labels: np.ndarray) -> np.ndarray:
    """Renumber labels 0..n-1 in order of each label's lowest face id (deterministic)."""
    _u, first = np.unique(labels, return_index=True)
    order = np.argsort(first, kind="stable")
    remap = np.empty(len(_u), dtype=np.int64)
    remap[order] = np.arange(len(_u))
    return remap[np.searchsorted(_u, labels)]
