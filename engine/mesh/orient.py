"""Consistent face orientation: neighbour faces must run their shared edge in opposite
directions, and each piece's normals point away from its centre (out of the body)."""

from __future__ import annotations

from collections import deque
from dataclasses import dataclass

import numpy as np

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
    nbr: list[list[tuple[int, bool]]] = [[] for _ in range(m)]
    for x, y, d in zip(fa.tolist(), fb.tolist(), must_differ.tolist()):
        nbr[x].append((y, d))
        nbr[y].append((x, d))
    flip = np.full(m, -1, dtype=np.int8)
    piece = np.full(m, -1, dtype=np.int64)
    orientable = True
    n_piece = 0
    for seed in range(m):
        if flip[seed] >= 0:
            continue
        flip[seed] = 0
        piece[seed] = n_piece
        queue = deque([seed])
        while queue:
            x = queue.popleft()
            for y, d in nbr[x]:
                want = flip[x] ^ int(d)
                if flip[y] < 0:
                    flip[y] = want
                    piece[y] = n_piece
                    queue.append(y)
                elif flip[y] != want:
                    orientable = False
        n_piece += 1
    flip = flip.astype(bool)
    # Outward: normals point away from the piece's centre on (area-weighted) average.
    p = np.asarray(vertices, dtype=np.float64)[f]
    normals = np.cross(p[:, 1] - p[:, 0], p[:, 2] - p[:, 0])
    normals[flip] *= -1
    centres = p.mean(axis=1)
    area = 0.5 * np.linalg.norm(normals, axis=1)
    for k in range(n_piece):
        sel = piece == k
        c = np.average(centres[sel], axis=0, weights=area[sel] + 1e-300)
        if np.einsum("ij,ij->", centres[sel] - c, normals[sel]) < 0:
            flip[sel] = ~flip[sel]
    f[flip] = f[flip][:, ::-1]
    return Orientation(f, int(flip.sum()), orientable)
