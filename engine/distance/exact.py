"""The exact turning distance of one pair, by evaluating every critical shift (the reference).

    d(A, B) = sqrt( min_{t, c} integral_0^1 (thetaA(s + t) - thetaB(s) + c)^2 ds )

is invariant to translation, rotation, scale and the starting vertex. For a fixed shift t
the best rotation is c* = -mean(thetaA(. + t) - thetaB), leaving
h(t) = integral f^2 - (integral f)^2 with f(s) = thetaA(s + t) - thetaB(s). integral f^2
is piecewise linear in t between the critical shifts (a vertex of A meeting one of B) and
integral f is linear in t, so h is concave between them and its minimum lies at one: h at
all O(nm) of them, each in O(m), is the exact optimum. Too slow for whole matrices, it is
what the fast methods (sweep.py, window.py) are checked against, and it serves the rare
pairs whose polygons turn by different totals.
"""

from __future__ import annotations

import numpy as np

from .turning_function import TurningFunction, turning_function


def _extended(tf: TurningFunction):
    """Knots (2n + 1,) on [0, 2] and the antiderivatives of theta and theta^2 there."""
    b = tf.breaks
    knots = np.concatenate([b[:-1], b + 1.0])
    vals = np.concatenate([tf.values, tf.values + tf.total])
    widths = np.diff(knots)
    F = np.concatenate([[0.0], np.cumsum(vals * widths)])
    G = np.concatenate([[0.0], np.cumsum(vals * vals * widths)])
    return knots, F, G


def shift_objective(A: TurningFunction, B: TurningFunction, t: np.ndarray) -> np.ndarray:
    """h(t) = min_c integral (thetaA(s + t) - thetaB(s) + c)^2 ds, exactly, for shifts t (k,) in [0, 1)."""
    t = np.asarray(t, dtype=float)
    knots, F, G = _extended(A)
    wb = np.diff(B.breaks)
    sb1 = float(B.values @ wb)
    sb2 = float((B.values * B.values) @ wb)
    out = np.empty(t.shape)
    flat_t, flat_out = t.ravel(), out.ravel()
    chunk = max(1, 2_000_000 // (len(B.breaks) + 2))
    for lo in range(0, len(flat_t), chunk):
        tt = flat_t[lo:lo + chunk]
        sa1 = np.interp(1.0 + tt, knots, F) - np.interp(tt, knots, F)
        sa2 = np.interp(1.0 + tt, knots, G) - np.interp(tt, knots, G)
        Fb = np.interp(B.breaks[None, :] + tt[:, None], knots, F)  # (k, m + 1)
        cross = np.diff(Fb, axis=1) @ B.values
        flat_out[lo:lo + chunk] = sa2 - 2.0 * cross + sb2 - (sa1 - sb1) ** 2
    return np.maximum(out, 0.0)


def critical_shifts(A: TurningFunction, B: TurningFunction) -> np.ndarray:
    """(n m,) shifts in [0, 1) where a vertex of A (shifted by -t) lands on a vertex of B."""
    t = (A.breaks[:-1][:, None] - B.breaks[:-1][None, :]) % 1.0
    return np.unique(t.ravel())


def turning_distance_exact(P: np.ndarray, Q: np.ndarray) -> float:
    """Exact turning-function distance between polygons P (n, 2) and Q (m, 2).

    O(n m) candidate shifts, each evaluated exactly in O(m): the optimum is the smallest.
    """
    A, B = turning_function(P), turning_function(Q)
    h = shift_objective(A, B, critical_shifts(A, B))
    return float(np.sqrt(h.min()))

