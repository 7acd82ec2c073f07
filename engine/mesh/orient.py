"""Consistent face orientation: neighbour faces must run their shared edge in opposite
directions, and each piece's normals point away from its centre (out of the body)."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import scipy.sparse
import scipy.sparse.csgraph

from .topology import edge_table


@dataclass
class Orientation:
    """faces: (m, 3) int64, re-oriented; flipped: faces whose order was reversed;
    orientable: False when no consistent orientation exists (a Moebius-like strip) or
    non-manifold edges leave it undefined there."""

    faces: np.ndarray
    flipped: int
    orientable: bool


def orient_faces(vertices: np.ndarray, faces: np.ndarray) -> Orientation:
    """Make the orientation of (m, 3) faces consistent over manifold edges.

    vertices: (n, 3) float, only used to choose the outward side of each piece.
    """
    f = np.asarray(faces, dtype=np.int64).reshape(-1, 3).copy()
    m = len(f)
    if m == 0:
        return Orientation(f, 0, True)
    t = edge_table(f)
    # Sign of each face edge along its undirected edge: +1 if it runs i -> j with i < j.
    sign = np.where(f < np.roll(f, -1, axis=1), 1, -1).ravel()
    eid = t.face_edges.ravel()
    face_of = np.repeat(np.arange(m), 3)
    manifold = t.face_count[eid] == 2
    order = np.argsort(eid[manifold], kind="stable")
    occ = np.nonzero(manifold)[0][order]
    a, b = occ[0::2], occ[1::2]
    fa, fb = face_of[a], face_of[b]
    # Same sign means the two faces run the edge the same way: one must flip.
    must_differ = sign[a] == sign[b]
    # Double cover: node f = face f as it is, node m + f = face f flipped. A shared edge
    # links the states that agree there. A piece is orientable exactly when no face is
    # linked to its own flipped state; then its states split into two components, one
    # per orientation, and we keep, for every face, its state in the same one.
    x = np.where(must_differ, m + fb, fb)
    rows = np.r_[fa, m + fa]
    cols = np.r_[x, np.where(must_differ, fb, m + fb)]
    graph = scipy.sparse.coo_matrix((np.ones(len(rows)), (rows, cols)), shape=(2 * m, 2 * m))
    _, lab = scipy.sparse.csgraph.connected_components(graph, directed=False)
    as_is, flipped = lab[:m], lab[m:]
    orientable = bool((as_is != flipped).all())
    flip = as_is > flipped
    _, piece = np.unique(np.minimum(as_is, flipped), return_inverse=True)
    n_piece = int(piece.max() + 1)
    # Outward: normals point away from the piece's centre on (area-weighted) average.
    p = np.asarray(vertices, dtype=np.float64)[f]
    normals = np.cross(p[:, 1] - p[:, 0], p[:, 2] - p[:, 0])
    normals[flip] *= -1
    centres = p.mean(axis=1)
    area = 0.5 * np.linalg.norm(normals, axis=1)
    weight = np.bincount(piece, weights=area, minlength=n_piece) + 1e-300
    c = np.stack([np.bincount(piece, weights=area * centres[:, k], minlength=n_piece) for k in range(3)], axis=1)
    c /= weight[:, None]
    outward = np.bincount(piece, weights=np.einsum("ij,ij->i", centres - c[piece], normals), minlength=n_piece)
    turn = outward < 0
    flip ^= turn[piece]
    f[flip] = f[flip][:, ::-1]
    return Orientation(f, int(flip.sum()), orientable)
