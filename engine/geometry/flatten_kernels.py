"""Compiled inner loops of the flattening and of the polygon reduction (numba,
engine/kernels/jit.py).

Why: one ARAP iteration on a few hundred faces is about 30 small numpy and scipy.sparse
calls (gradients, closest rotations, the weighted scatter) whose overhead, not their
arithmetic, was most of the candidate search (profiled on the bundled pair: 55% of
flatten_faces); here the local step is one pass over the faces. The Visvalingam
reduction of a convex hull was a numpy roll and delete per dropped corner. Both do the
same arithmetic as the numpy code they replace (no fastmath), so results agree to
rounding.
"""

from __future__ import annotations

import numpy as np

from ..kernels.jit import njit


@njit
def arap_local_rhs(uv, local_faces, corner_order, coef, area, rhs, cs, sn):
    """One ARAP local step: the closest rotation R_f to each face's Jacobian, and the
    right-hand side sum_f A_f grad_f^T R_f of the global (Poisson) step.

    uv (q, 2); local_faces (k, 3) int64; coef (k, 2, 3): weight of corner c's value in the
    frame-axis-a gradient of face f; corner_order (k, 3) int64: each face's corners by
    increasing vertex id; area (k,); rhs (q, 2) is overwritten; cs, sn (k,)
    scratch (the rotations). Returns the ARAP energy sum_f A_f |J_f - R_f|^2 of ``uv``.
    The sums run in the order of the sparse products this replaced (gradients over the
    corners by vertex id; the right-hand side over the faces' axis-0 terms, then their
    axis-1 terms), so that the flattenings are the same to the last bit.
    """
    k = local_faces.shape[0]
    rhs[:, :] = 0.0
    energy = 0.0
    for f in range(k):
        g00 = 0.0  # d u / d axis 0
        g01 = 0.0  # d v / d axis 0
        g10 = 0.0  # d u / d axis 1
        g11 = 0.0  # d v / d axis 1
        for j in range(3):
            c = corner_order[f, j]
            v = local_faces[f, c]
            g00 += coef[f, 0, c] * uv[v, 0]
            g01 += coef[f, 0, c] * uv[v, 1]
            g10 += coef[f, 1, c] * uv[v, 0]
            g11 += coef[f, 1, c] * uv[v, 1]
        c0 = g00 + g11
        s0 = g01 - g10
        r = np.hypot(c0, s0)
        if r == 0.0:
            r = 1.0
        c0 = c0 / r
        s0 = s0 / r
        cs[f] = c0
        sn[f] = s0
        energy += area[f] * ((g00 - c0) ** 2 + (g01 - s0) ** 2 + (g10 + s0) ** 2 + (g11 - c0) ** 2)
    # target gradients: axis 0 -> (cs, sn), axis 1 -> (-sn, cs)
    for f in range(k):
        for c in range(3):
            v = local_faces[f, c]
            w = coef[f, 0, c] * area[f]
            rhs[v, 0] += w * cs[f]
            rhs[v, 1] += w * sn[f]
    for f in range(k):
        for c in range(3):
            v = local_faces[f, c]
            w = coef[f, 1, c] * area[f]
            rhs[v, 0] += w * -sn[f]
            rhs[v, 1] += w * cs[f]
    return energy


@njit
def visvalingam(p, k):
    """(n, 2) CCW corners -> (min(n, k), 2): drop the corner of least triangle area (the
    first on ties, as np.argmin) until k remain."""
    cur = p.copy()
    m = cur.shape[0]
    while m > k:
        best = np.inf
        bi = 0
        for i in range(m):
            ip = i - 1 if i > 0 else m - 1
            inx = i + 1 if i + 1 < m else 0
            t = abs((cur[i, 0] - cur[ip, 0]) * (cur[inx, 1] - cur[ip, 1])
                    - (cur[inx, 0] - cur[ip, 0]) * (cur[i, 1] - cur[ip, 1]))
            if t < best:
                best = t
                bi = i
        for j in range(bi, m - 1):
            cur[j, 0] = cur[j + 1, 0]
            cur[j, 1] = cur[j + 1, 1]
        m -= 1
    return cur[:m].copy()
