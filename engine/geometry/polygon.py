"""Plane polygons as (n, 2) corner arrays: orientation and reduction, for the steps that
outline a region (the segments' misfit estimate) and the panels fitted to them."""

from __future__ import annotations

import numpy as np

TWO_PI = 2.0 * np.pi  # one full turn, for the turning functions (distance/ and panels/turning.py)


def signed_area(poly: np.ndarray) -> float:
    """(n, 2) -> shoelace area, positive when counter-clockwise."""
    x, y = poly[:, 0], poly[:, 1]
    xn, yn = np.concatenate((x[1:], x[:1])), np.concatenate((y[1:], y[:1]))
    return 0.5 * float(x @ yn - xn @ y)


def ensure_ccw(poly: np.ndarray) -> np.ndarray:
    """(n, 2) -> the same corners, counter-clockwise (a copy)."""
    p = np.asarray(poly, dtype=float)
    return p[::-1].copy() if signed_area(p) < 0 else p.copy()


def reduce_polygon(poly: np.ndarray, k: int) -> np.ndarray:
    """(n, 2) CCW -> (k, 2): Visvalingam-Whyatt, dropping the corner of least triangle
    area until k remain (area-preserving in spirit: a k-gon tracing the outline)."""
    p = ensure_ccw(np.asarray(poly, dtype=float))
    if len(p) <= k:
        return p
    from .flatten_kernels import visvalingam  # numba on first use only: the window imports this module

    return visvalingam(np.ascontiguousarray(p), int(k))
