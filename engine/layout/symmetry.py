"""Mirror symmetry about x = 0: lay out the half x >= 0, then copy it to the other half.

Faces are paired by their centroids (x negated) rather than by vertex ids, so the two
halves need not share a numbering, only a shape; the seam along x = 0 becomes a seam
between each patch and its mirror image. The result is exactly symmetric when the
triangulation is (a mirrored mesh); otherwise the pairing is approximate and the disk
repair that follows may break exact symmetry for a few patches.
"""

from __future__ import annotations

import numpy as np
from scipy.spatial import cKDTree

from ..errors import SettingsError
from .dual_graph import DualGraph

# Median centroid-to-mirror distance allowed, in mean edge lengths.
SYMMETRY_TOLERANCE = 0.5


def mirror_map(graph: DualGraph) -> np.ndarray:
    """(m,) for each face the face nearest its mirror image; SettingsError when the garment
    is not symmetric about x = 0."""
    c = graph.centroids
    mirrored = c * np.array([-1.0, 1.0, 1.0])
    dist, idx = cKDTree(c).query(mirrored)
    scale = float(graph.edge_len.mean())
    if float(np.median(dist)) > SYMMETRY_TOLERANCE * scale or not (c[:, 0] >= 0).any() or not (c[:, 0] < 0).any():
        raise SettingsError(
            "the garment is not mirror-symmetric about x = 0 (its halves differ by "
            f"{float(np.median(dist)) / scale:.1f} edge lengths): turn off 'symmetric' or centre the garment first."
        )
    return idx.astype(np.int64)


def symmetric_labels(
    labels: np.ndarray, mirror: np.ndarray, half: np.ndarray, graph: DualGraph | None = None
) -> np.ndarray:
    """(m,) labels of the whole garment from ``labels`` (m,) set on ``half`` (m,) bool.

    Patch p of the half has mirror patch p + n. Faces whose mirror face is not in the half
    (small asymmetries near x = 0) take a neighbour's label."""
    n = int(labels[half].max()) + 1
    out = labels.copy()
    other = ~half
    src = mirror[other]
    ok = half[src]
    out[np.flatnonzero(other)[ok]] = labels[src[ok]] + n
    out[np.flatnonzero(other)[~ok]] = -1
    if graph is not None and (out < 0).any():
        out = fill_unlabelled(graph, out)
    return out


def fill_unlabelled(graph: DualGraph, labels: np.ndarray) -> np.ndarray:
    """Give faces labelled -1 the label of an edge neighbour, until none is left."""
    out = labels.copy()
    ie = graph.interior
    a, b = graph.edge_faces[ie].T
    for _ in range(len(out)):
        todo = out < 0
        if not todo.any():
            break
        take = np.full(len(out), -1, dtype=np.int64)
        sel = todo[a] & ~todo[b]
        take[a[sel]] = out[b[sel]]
        sel = todo[b] & ~todo[a]
        take[b[sel]] = out[a[sel]]
        if not (take >= 0).any():
            out[todo] = 0  # a piece with no labelled face at all
            break
        out = np.where(todo & (take >= 0), take, out)
    return out


def mirror_agreement(labels: np.ndarray, mirror: np.ndarray) -> float:
    """Share of faces whose mirror face lies in their patch's mirror patch (the patch most
    of the patch's mirrored faces fall in): 1.0 for an exactly symmetric layout."""
    n = int(labels.max()) + 1
    pair = labels * n + labels[mirror]
    counts = np.bincount(pair, minlength=n * n).reshape(n, n)
    best = counts.argmax(axis=1)
    return float(np.mean(labels[mirror] == best[labels]))
