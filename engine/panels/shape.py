"""Validity of a panel polygon: simple, counter-clockwise, no edge below the minimum.

Fitting turns violations into penalties (Nelder-Mead has no constraints); ``problems``
lists them for the designer when a hand-edited panel is checked.
"""

from __future__ import annotations

from typing import List

import numpy as np

# Added to the energy of a self-crossing or clockwise polygon: far above any real energy
# (a real panel scores a few units at worst), so the simplex always backs away from it.
INVALID_PENALTY = 1.0e3
# Weight of the squared relative shortfall of an edge below min_edge.
SHORT_EDGE_WEIGHT = 10.0


def signed_area(poly: np.ndarray) -> float:
    x, y = poly[:, 0], poly[:, 1]
    return 0.5 * float(np.dot(x, np.roll(y, -1)) - np.dot(np.roll(x, -1), y))


def edge_lengths(poly: np.ndarray) -> np.ndarray:
    """(k, 2) -> (k,) length of the edge from corner i to corner i+1."""
    e = np.roll(poly, -1, axis=0) - poly
    return np.hypot(e[:, 0], e[:, 1])


def _cross(o, a, b):
    return (a[..., 0] - o[..., 0]) * (b[..., 1] - o[..., 1]) - (a[..., 1] - o[..., 1]) * (b[..., 0] - o[..., 0])


def is_simple(poly: np.ndarray) -> bool:
    """True if no two non-adjacent edges of the closed polygon touch or cross."""
    p = np.asarray(poly, dtype=float)
    k = len(p)
    if k < 3:
        return False
    i, j = np.triu_indices(k, 2)
    keep = ~((i == 0) & (j == k - 1))  # edge k-1 is adjacent to edge 0
    i, j = i[keep], j[keep]
    a, b = p[i], p[(i + 1) % k]
    c, d = p[j], p[(j + 1) % k]
    d1, d2 = _cross(a, b, c), _cross(a, b, d)
    d3, d4 = _cross(c, d, a), _cross(c, d, b)
    crossing = (d1 * d2 <= 0) & (d3 * d4 <= 0)
    # collinear non-overlapping edges give all-zero products: check bounding boxes
    def overlap(u, v, w, z, ax):
        return (np.minimum(u[:, ax], v[:, ax]) <= np.maximum(w[:, ax], z[:, ax])) & (
            np.minimum(w[:, ax], z[:, ax]) <= np.maximum(u[:, ax], v[:, ax])
        )
    crossing &= overlap(a, b, c, d, 0) & overlap(a, b, c, d, 1)
    return not bool(crossing.any())


def ensure_ccw(poly: np.ndarray) -> np.ndarray:
    p = np.asarray(poly, dtype=float)
    return p[::-1].copy() if signed_area(p) < 0 else p.copy()


def validity_penalty(poly: np.ndarray, min_edge: float) -> float:
    """0 for a valid panel; INVALID_PENALTY (plus a slope) for clockwise or crossing
    polygons; a smooth penalty for edges shorter than ``min_edge`` metres."""
    area = signed_area(poly)
    if area <= 0.0 or not is_simple(poly):
        return INVALID_PENALTY * (1.0 + abs(area))
    short = np.maximum(0.0, min_edge - edge_lengths(poly)) / max(min_edge, 1e-12)
    return SHORT_EDGE_WEIGHT * float(np.sum(short**2))


def problems(poly: np.ndarray, min_edge: float) -> List[str]:
    """Human-readable reasons the panel cannot be cut as it is (empty when it can)."""
    out = []
    p = np.asarray(poly, dtype=float)
    if len(p) < 3:
        return [f"a panel needs at least 3 corners, it has {len(p)}"]
    if not is_simple(p):
        out.append("the panel outline crosses itself")
    if signed_area(p) <= 0:
        out.append("the corners go clockwise (or the panel has no area)")
    lengths = edge_lengths(p)
    for i in np.flatnonzero(lengths < min_edge):
        out.append(f"edge {i}-{(i + 1) % len(p)} is {lengths[i] * 100:.1f} cm, shorter than {min_edge * 100:.1f} cm")
    return out


def canonical_order(poly: np.ndarray) -> np.ndarray:
    """Roll a CCW polygon so corner 0 is its bottom-left corner (smallest u + v), so a
    panel's corner numbering (and seam arc lengths measured from it) is reproducible."""
    p = ensure_ccw(poly)
    return np.roll(p, -int(np.argmin(p[:, 0] + p[:, 1])), axis=0)
