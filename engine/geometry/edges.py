"""The edge table of a triangle mesh, shared by the flattening and the layout."""

from __future__ import annotations

from typing import Tuple

import numpy as np


def edge_table(faces: np.ndarray) -> Tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Unique undirected edges of faces (m, 3) int.

    Returns edge_verts (e, 2) int64 (lo, hi), sorted lexicographically; face_edges (m, 3)
    int64, the edge of each face's side i -> i+1; edge_faces (e, 2) int64, the faces on
    either side, -1 on a boundary. A non-manifold edge (3+ faces) keeps its first face and
    its last one: the loader rejects such garments, this only keeps the table well formed.
    """
    f = np.asarray(faces, dtype=np.int64)
    m = len(f)
    a = f.reshape(-1)
    b = np.roll(f, -1, axis=1).reshape(-1)
    lo, hi = np.minimum(a, b), np.maximum(a, b)
    n = int(f.max(initial=0)) + 1
    uniq, inverse = np.unique(lo * n + hi, return_inverse=True)
    inverse = inverse.reshape(-1)
    face_of_half = np.repeat(np.arange(m, dtype=np.int64), 3)
    edge_faces = np.full((len(uniq), 2), -1, dtype=np.int64)
    order = np.argsort(inverse, kind="stable")
    inv_sorted = inverse[order]
    first = np.ones(len(order), dtype=bool)
    first[1:] = inv_sorted[1:] != inv_sorted[:-1]
    edge_faces[inv_sorted[first], 0] = face_of_half[order[first]]
    second = ~first
    edge_faces[inv_sorted[second], 1] = face_of_half[order[second]]
    edge_verts = np.stack([uniq // n, uniq % n], axis=1).astype(np.int64)
    return edge_verts, inverse.reshape(m, 3).astype(np.int64), edge_faces
