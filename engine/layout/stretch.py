"""The stretch test of a patch: flatten it (LSCM, then ARAP local/global iterations), turn
it so the 3D vertical becomes the 2D vertical (the grainline), and measure per-face
stretch along the fabric's two directions.

Stretch of a face along fabric direction t (t = u or v in 2D): a thread of 2D length 1
along t lies on the garment with 3D length |J^-1 t|, J the face's 3D-to-2D map; the stretch
is 2D length / 3D length - 1 = 1 / |J^-1 t| - 1. A face flipped by the flattening gets -1.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import scipy.sparse
import scipy.sparse.linalg

ARAP_ITERATIONS = 12


@dataclass
class PatchFlat:
    """vertex_ids: (q,) garment vertex of each local vertex; local_faces: (k, 3);
    uv: (q, 2) metres, v = grainline; stretch: (k, 2) along u and v."""

    vertex_ids: np.ndarray
    local_faces: np.ndarray
    uv: np.ndarray
    stretch: np.ndarray

    def worst(self) -> np.ndarray:
        """(k,) the larger |stretch| of each face."""
        return np.abs(self.stretch).max(axis=1)


def _local_triangles(x: np.ndarray, f: np.ndarray) -> np.ndarray:
    """(k, 3, 2) each 3D triangle laid in its own plane, corner 0 at the origin."""
    p0, p1, p2 = x[f[:, 0]], x[f[:, 1]], x[f[:, 2]]
    e1, e2 = p1 - p0, p2 - p0
    l1 = np.maximum(np.linalg.norm(e1, axis=1), 1e-300)
    a = e1 / l1[:, None]
    px = np.einsum("ij,ij->i", e2, a)
    py = np.linalg.norm(np.cross(a, e2), axis=1)
    out = np.zeros((len(f), 3, 2))
    out[:, 1, 0] = l1
    out[:, 2, 0] = px
    out[:, 2, 1] = py
    return out


def _vertical_in_triangles(x: np.ndarray, f: np.ndarray) -> np.ndarray:
    """(k, 2) the tangent part of +y in the frame of :func:`_local_triangles`."""
    p0, p1, p2 = x[f[:, 0]], x[f[:, 1]], x[f[:, 2]]
    e1, e2 = p1 - p0, p2 - p0
    a = e1 / np.maximum(np.linalg.norm(e1, axis=1), 1e-300)[:, None]
    n = np.cross(e1, e2)
    n /= np.maximum(np.linalg.norm(n, axis=1), 1e-300)[:, None]
    b = np.cross(n, a)
    return np.stack([a[:, 1], b[:, 1]], axis=1)


def _jacobians(uv: np.ndarray, f: np.ndarray, tri: np.ndarray) -> np.ndarray:
    """(k, 2, 2) map from each local triangle to its 2D image."""
    du = np.stack([uv[f[:, 1]] - uv[f[:, 0]], uv[f[:, 2]] - uv[f[:, 0]]], axis=2)
    dx = np.stack([tri[:, 1], tri[:, 2]], axis=2)
    det = dx[:, 0, 0] * dx[:, 1, 1] - dx[:, 0, 1] * dx[:, 1, 0]
    det = np.where(np.abs(det) > 1e-300, det, 1e-300)
    inv = np.stack(
        [np.stack([dx[:, 1, 1], -dx[:, 0, 1]], axis=1), np.stack([-dx[:, 1, 0], dx[:, 0, 0]], axis=1)], axis=1
    ) / det[:, None, None]
    return du @ inv


def _arap(uv: np.ndarray, f: np.ndarray, tri: np.ndarray, iterations: int) -> np.ndarray:
    q = len(uv)
    # cot of the angle at corner i weights the opposite edge (i+1, i+2)
    cots = np.zeros((len(f), 3))
    for i in range(3):
        a = tri[:, (i + 1) % 3] - tri[:, i]
        b = tri[:, (i + 2) % 3] - tri[:, i]
        cr = a[:, 0] * b[:, 1] - a[:, 1] * b[:, 0]
        cots[:, i] = np.einsum("ij,ij->i", a, b) / np.maximum(np.abs(cr), 1e-12 * (np.einsum("ij,ij->i", a, a) + 1e-300))
    # Obtuse-heavy meshes give negative cotangents; clamping keeps the system definite.
    w = 0.5 * np.clip(cots, 1e-3, 1e3)
    j_idx = np.stack([f[:, 1], f[:, 2], f[:, 0]], axis=1)
    k_idx = np.stack([f[:, 2], f[:, 0], f[:, 1]], axis=1)
    rows = np.concatenate([j_idx.ravel(), k_idx.ravel(), j_idx.ravel(), k_idx.ravel()])
    cols = np.concatenate([j_idx.ravel(), k_idx.ravel(), k_idx.ravel(), j_idx.ravel()])
    vals = np.concatenate([w.ravel(), w.ravel(), -w.ravel(), -w.ravel()])
    lap = scipy.sparse.csc_matrix((vals, (rows, cols)), shape=(q, q))
    free = np.arange(1, q)
    solve = scipy.sparse.linalg.factorized(lap[free][:, free].tocsc())
    # local edge vectors x_j - x_k per (face, corner opposite)
    ex = np.stack([tri[:, 1] - tri[:, 2], tri[:, 2] - tri[:, 0], tri[:, 0] - tri[:, 1]], axis=1)
    for _ in range(iterations):
        eu = np.stack([uv[f[:, 1]] - uv[f[:, 2]], uv[f[:, 2]] - uv[f[:, 0]], uv[f[:, 0]] - uv[f[:, 1]]], axis=1)
        cov = np.einsum("fk,fka,fkb->fab", w, eu, ex)
        uu, _s, vt = np.linalg.svd(cov)
        rot = uu @ vt
        bad = np.linalg.det(rot) < 0
        if bad.any():
            uu[bad, :, 1] *= -1
            rot[bad] = uu[bad] @ vt[bad]
        rx = np.einsum("fab,fkb->fka", rot, ex) * w[:, :, None]
        rhs = np.zeros((q, 2))
        np.add.at(rhs, j_idx.ravel(), rx.reshape(-1, 2))
        np.add.at(rhs, k_idx.ravel(), -rx.reshape(-1, 2))
        rhs_f = rhs[free] - lap[free][:, [0]].toarray() * uv[0]
        new = uv.copy()
        new[free, 0] = solve(rhs_f[:, 0])
        new[free, 1] = solve(rhs_f[:, 1])
        uv = new
    return uv


def _lscm(x: np.ndarray, f: np.ndarray) -> np.ndarray:
    import igl  # heavy import, only when something is flattened

    loops = igl.boundary_loop(f)
    loop = np.asarray(loops if len(loops) else np.arange(len(x)), dtype=np.int64)
    # pin the two loop vertices farthest apart: a well-conditioned conformal map
    a = loop[np.argmax(np.linalg.norm(x[loop] - x[loop[0]], axis=1))]
    b = loop[np.argmax(np.linalg.norm(x[loop] - x[a], axis=1))]
    if a == b:
        b = loop[(np.flatnonzero(loop == a)[0] + len(loop) // 2) % len(loop)]
    d = float(np.linalg.norm(x[b] - x[a]))
    uv, _q = igl.lscm(x, f, np.array([a, b], dtype=np.int64), np.array([[0.0, 0.0], [d, 0.0]]))
    return np.asarray(uv, dtype=np.float64)


def flatten_faces_local(vertices: np.ndarray, faces: np.ndarray, iterations: int = ARAP_ITERATIONS) -> PatchFlat:
    """Flatten a set of garment faces (k, 3) (ids into ``vertices`` (n, 3)) and measure
    its per-face stretch."""
    vertex_ids, inv = np.unique(faces.ravel(), return_inverse=True)
    f = inv.reshape(-1, 3).astype(np.int64)
    x = vertices[vertex_ids]
    tri = _local_triangles(x, f)
    try:
        uv = _lscm(x, f)
        if not np.all(np.isfinite(uv)):
            raise ValueError("LSCM failed")
    except Exception:
        # a patch LSCM cannot handle (e.g. pinched): start ARAP from a projection
        c = x - x.mean(axis=0)
        _u, _s, vt = np.linalg.svd(c, full_matrices=False)
        uv = c @ vt[:2].T
    jac = _jacobians(uv, f, tri)
    if np.sum(np.linalg.det(jac) * 0.5 * np.abs(tri[:, 1, 0] * tri[:, 2, 1])) < 0:
        uv[:, 0] *= -1  # LSCM may return the mirror image
    uv = _arap(uv, f, tri, iterations)
    jac = _jacobians(uv, f, tri)
    # turn so the area-weighted image of +y points along +v
    g = np.einsum("fab,fb->fa", jac, _vertical_in_triangles(x, f))
    area = 0.5 * np.abs(tri[:, 1, 0] * tri[:, 2, 1])
    s = (g * area[:, None]).sum(axis=0)
    if np.linalg.norm(s) > 1e-12 * max(area.sum(), 1e-300):
        ang = np.pi / 2 - np.arctan2(s[1], s[0])
        c, sn = np.cos(ang), np.sin(ang)
        rmat = np.array([[c, -sn], [sn, c]])
        uv = uv @ rmat.T
        jac = rmat[None] @ jac
    uv -= uv.min(axis=0)
    det = np.linalg.det(jac)
    ok = det > 0
    inv_j = np.zeros_like(jac)
    inv_j[ok] = np.linalg.inv(jac[ok])
    lu = np.linalg.norm(inv_j[:, :, 0], axis=1)
    lv = np.linalg.norm(inv_j[:, :, 1], axis=1)
    stretch = np.full((len(f), 2), -1.0)
    stretch[ok, 0] = 1.0 / lu[ok] - 1.0
    stretch[ok, 1] = 1.0 / lv[ok] - 1.0
    return PatchFlat(vertex_ids=vertex_ids, local_faces=f, uv=uv, stretch=stretch)
