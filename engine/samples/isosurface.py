"""The zero level set of a sampled field as a triangle mesh (marching tetrahedra).

Tetrahedra rather than cubes because every sign pattern of a tetrahedron has exactly one
surface piece: the result is manifold and watertight with no ambiguity table, and each
cube's six tetrahedra (Kuhn split along the main diagonal) agree with the neighbour
cubes on shared faces.
"""

from __future__ import annotations

from itertools import permutations

import numpy as np

# Corner c of a cube sits at offset ((c >> 0) & 1, (c >> 1) & 1, (c >> 2) & 1).
_BIT = {0: 1, 1: 2, 2: 4}
_TETS = np.array(
    [[0, _BIT[i], _BIT[i] | _BIT[j], 7] for i, j, _ in permutations(range(3))], dtype=np.int64
)  # (6, 4)


def _case_triangles(inside: tuple[bool, bool, bool, bool]) -> list[list[tuple[int, int]]]:
    """Triangles, as triples of tetrahedron edges (inside corner, outside corner)."""
    ins = [i for i in range(4) if inside[i]]
    out = [i for i in range(4) if not inside[i]]
    if len(ins) in (0, 4):
        return []
    if len(ins) == 1:
        return [[(ins[0], o) for o in out]]
    if len(ins) == 3:
        return [[(i, out[0]) for i in ins]]
    (i0, i1), (o0, o1) = ins, out
    return [[(i0, o0), (i0, o1), (i1, o1)], [(i0, o0), (i1, o1), (i1, o0)]]


_CASES = [_case_triangles(tuple(bool(m >> k & 1) for k in range(4))) for m in range(16)]


def march(values: np.ndarray, origin: np.ndarray, spacing: float) -> tuple[np.ndarray, np.ndarray]:
    """Surface where ``values`` crosses zero, normals towards positive values.

    values: (nx, ny, nz) field samples at origin + spacing * (i, j, k).
    Returns vertices (n, 3) float64 and faces (m, 3) int64.
    """
    f = np.where(values == 0.0, 1e-12, values)  # a sample exactly on the surface would pinch it
    nx, ny, nz = f.shape
    neg = f < 0
    # Cubes whose eight corners do not all have the same sign.
    corner_views = [
        neg[dx : nx - 1 + dx, dy : ny - 1 + dy, dz : nz - 1 + dz]
        for dz in (0, 1)
        for dy in (0, 1)
        for dx in (0, 1)
    ]
    any_in = np.logical_or.reduce(corner_views)
    all_in = np.logical_and.reduce(corner_views)
    ci, cj, ck = np.nonzero(any_in & ~all_in)
    base = (ci * ny + cj) * nz + ck  # flat index of each active cube's corner 0
    offsets = np.array([((c & 1) * ny + (c >> 1 & 1)) * nz + (c >> 2 & 1) for c in range(8)])
    tet_ids = (base[:, None, None] + offsets[_TETS][None]).reshape(-1, 4)  # (t, 4) grid ids
    flat = f.ravel()
    tet_vals = flat[tet_ids]
    pattern = ((tet_vals < 0) * np.array([1, 2, 4, 8])).sum(axis=1)

    edge_a, edge_b = [], []  # per triangle corner: the grid ids of its edge's ends
    for m in range(1, 15):
        sel = tet_ids[pattern == m]
        for tri in _CASES[m]:
            edge_a.append(np.stack([sel[:, i] for i, _ in tri], axis=1))
            edge_b.append(np.stack([sel[:, o] for _, o in tri], axis=1))
    ga = np.concatenate(edge_a)  # (m, 3) inside corner of each triangle corner's edge
    gb = np.concatenate(edge_b)
    key = ga.astype(np.int64) * flat.size + gb
    uniq, inverse = np.unique(key.ravel(), return_inverse=True)
    ua, ub = uniq // flat.size, uniq % flat.size
    fa, fb = flat[ua], flat[ub]
    t = fa / (fa - fb)

    def position(g: np.ndarray) -> np.ndarray:
        i, rem = np.divmod(g, ny * nz)
        j, k = np.divmod(rem, nz)
        return origin + spacing * np.stack([i, j, k], axis=1).astype(float)

    pa, pb = position(ua), position(ub)
    verts = pa + t[:, None] * (pb - pa)
    faces = inverse.reshape(-1, 3).astype(np.int64)
    # Orient each triangle from its tetrahedron's inside corners to its outside corners.
    tri = verts[faces]
    normal = np.cross(tri[:, 1] - tri[:, 0], tri[:, 2] - tri[:, 0])
    outward = (position(gb.ravel()) - position(ga.ravel())).reshape(-1, 3, 3).sum(axis=1)
    flip = (normal * outward).sum(axis=1) < 0
    faces[flip] = faces[flip][:, ::-1]
    return verts, faces
