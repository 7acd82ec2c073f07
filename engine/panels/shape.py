"""Validity of a panel polygon: simple, counter-clockwise, no edge below the minimum.

Fitting turns violations into penalties (Nelder-Mead has no constraints); ``problems``
lists them for the designer when a hand-edited panel is checked.
"""

from __future__ import annotations

from typing import List

import numpy as np

from ..geometry.polygon import ensure_ccw, signed_area

# Added to the energy of a self-crossing or clockwise polygon: far above any real energy
# (a real panel scores a few units at worst), so the simplex always backs away from it.
INVALID_PENALTY = 1.0e3
# Weight of the squared relative shortfall of an edge below min_edge.
SHORT_EDGE_WEIGHT = 10.0


def edge_lengths(poly: np.ndarray) -> np.ndarray:
    """(k, 2) -> (k,) length of the edge from corner i to corner i+1."""
    e = np.concatenate((poly[1:], poly[:1])) - poly
    return np.hypot(e[:, 0], e[:, 1])


def _orient(ax, ay, bx, by, cx, cy) -> float:
    return (bx - ax) * (cy - ay) - (by - ay) * (cx - ax)


def _segments_touch(a, b, c, d) -> bool:
    d1 = _orient(*a, *b, *c)
    d2 = _orient(*a, *b, *d)
    d3 = _orient(*c, *d, *a)
    d4 = _orient(*c, *d, *b)
    if d1 * d2 > 0 or d3 * d4 > 0:
        return False
    # all-collinear case: the products vanish, so also require overlapping boxes
    return (min(a[0], b[0]) <= max(c[0], d[0]) and min(c[0], d[0]) <= max(a[0], b[0])
            and min(a[1], b[1]) <= max(c[1], d[1]) and min(c[1], d[1]) <= max(a[1], b[1]))


def is_simple(poly: np.ndarray) -> bool:
    """True if no two non-adjacent edges of the closed polygon touch or cross.

    Plain Python on purpose: panels have 4 or 5 corners, where numpy's call overhead
    dominates; O(k^2) is fine for any hand-drawn outline too.
    """
    pts = [(float(x), float(y)) for x, y in np.asarray(poly, dtype=float)]
    k = len(pts)
    if k < 3:
        return False
    for i in range(k):
        a, b = pts[i], pts[(i + 1) % k]
        for j in range(i + 2, k):
            if i == 0 and j == k - 1:
                continue  # edge k-1 is adjacent to edge 0
            if _segments_touch(a, b, pts[j], pts[(j + 1) % k]):
                return False
    return True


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


# Outline simplification used for the many overlap areas of fitting and placement: far
# below cutting precision (~1 mm), yet it cuts a mesh boundary's hundreds of vertices
# to tens, and shapely's overlay cost with them.
FIT_TOLERANCE = 5e-4  # metres, for areas (gap, overlap)
# metres, for the gap / excess areas inside the fitting energy only (evaluated hundreds of
# times; 1 mm = cutting precision, areas move by ~0.1%, the overlay is ~30% cheaper). The
# gaps and excesses reported for a fitted panel use the full outline.
ENERGY_TOLERANCE = 1e-3
# metres, for turning functions: mesh-edge zigzags below half a millimetre are noise for
# a 4- or 5-gon panel, and each dropped vertex saves k critical shifts per evaluation
TURN_TOLERANCE = 5e-4


def simplified(poly: np.ndarray, tolerance: float) -> np.ndarray:
    """(n, 2) -> (m, 2) CCW outline within ``tolerance`` metres of the input (Douglas-
    Peucker, topology preserving); the input itself if simplification would break it."""
    from shapely.geometry import Polygon

    p = ensure_ccw(np.asarray(poly, dtype=float))
    if len(p) <= 8:
        return p
    g = Polygon(p).simplify(tolerance, preserve_topology=True)
    if g.is_empty or g.geom_type != "Polygon" or not g.is_valid:
        return p
    out = np.asarray(g.exterior.coords)[:-1]
    return ensure_ccw(out) if len(out) >= 3 else p
