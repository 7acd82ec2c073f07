"""Arc length on closed polylines: the one place the sewing lines, the seams, the
connectors, the exports and the window find a point at an arc length or the arc length
of the nearest point. A closed polyline is (n, 2) points, not repeated at the end; arc
length runs from point 0 in the points' order and wraps."""

from __future__ import annotations

from typing import Tuple

import numpy as np


def arc_lengths(points: np.ndarray) -> np.ndarray:
    """(n, 2) closed polyline -> (n + 1,) arc length at each point, the last = perimeter."""
    e = np.linalg.norm(np.roll(points, -1, axis=0) - points, axis=1)
    return np.concatenate(([0.0], np.cumsum(e)))


def points_at(points: np.ndarray, s, cum: np.ndarray = None) -> np.ndarray:
    """(k, 2) points at arc lengths ``s`` (k,) of a closed polyline (wraps); ``cum`` its
    arc_lengths when already known."""
    cum = arc_lengths(points) if cum is None else cum
    s = np.asarray(s, float) % cum[-1]
    i = np.clip(np.searchsorted(cum, s, side="right") - 1, 0, len(points) - 1)
    seg = np.maximum(cum[i + 1] - cum[i], 1e-30)
    a, b = points[i], np.roll(points, -1, axis=0)[i]
    return a + ((s - cum[i]) / seg)[:, None] * (b - a)


def point_at(points: np.ndarray, s: float) -> Tuple[np.ndarray, np.ndarray]:
    """(point (2,), unit tangent (2,)) at arc length ``s`` (wraps) of a closed polyline."""
    cum = arc_lengths(points)
    s = float(s) % float(cum[-1])
    i = int(np.clip(np.searchsorted(cum, s, side="right") - 1, 0, len(points) - 1))
    a, b = points[i], points[(i + 1) % len(points)]
    seg = max(cum[i + 1] - cum[i], 1e-12)
    return a + (s - cum[i]) / seg * (b - a), (b - a) / seg


def project(pts: np.ndarray, points: np.ndarray, cum: np.ndarray = None) -> Tuple[np.ndarray, np.ndarray]:
    """Nearest points of a closed polyline (n, 2) to points (k, 2): (arc length of each
    (k,), distance (k,)); ``cum`` its arc_lengths when already known."""
    cum = arc_lengths(points) if cum is None else cum
    return _nearest_on_edges(pts, points, np.roll(points, -1, axis=0) - points, cum)


def project_open(pts: np.ndarray, poly: np.ndarray) -> Tuple[np.ndarray, np.ndarray]:
    """Nearest points of the open polyline ``poly`` (m, 2) to ``pts`` (k, 2): (arc length
    along ``poly`` of each (k,), distance (k,))."""
    if len(poly) == 1:
        return np.zeros(len(pts)), np.linalg.norm(pts - poly[0], axis=1)
    e = np.diff(poly, axis=0)
    cum = np.concatenate(([0.0], np.cumsum(np.linalg.norm(e, axis=1))))
    return _nearest_on_edges(pts, poly[:-1], e, cum)


def _nearest_on_edges(pts: np.ndarray, a: np.ndarray, e: np.ndarray, cum: np.ndarray):
    """Over the edges starting at ``a`` (n, 2) along ``e`` (n, 2), with arc lengths
    ``cum`` (n + 1,) at their ends: (arc length of the nearest point to each of ``pts``
    (k, 2) (k,), its distance (k,))."""
    d = pts[:, None, :] - a[None]
    t = np.clip(np.einsum("nkd,kd->nk", d, e) / np.maximum((e ** 2).sum(axis=1), 1e-30), 0.0, 1.0)
    dist = np.linalg.norm(d - t[..., None] * e[None], axis=-1)
    k = np.argmin(dist, axis=1)
    rows = np.arange(len(pts))
    return cum[k] + t[rows, k] * (cum[k + 1] - cum[k]), dist[rows, k]


def distance_to_polyline(pts: np.ndarray, poly: np.ndarray) -> np.ndarray:
    """(k,) distance from each point (k, d) to the open polyline ``poly`` (m, d), any d."""
    if len(poly) == 1:
        return np.linalg.norm(pts - poly[0], axis=1)
    a, e = poly[:-1], np.diff(poly, axis=0)
    d = pts[:, None, :] - a[None]
    t = np.clip(np.einsum("nkd,kd->nk", d, e) / np.maximum((e ** 2).sum(axis=1), 1e-30), 0.0, 1.0)
    return np.linalg.norm(d - t[..., None] * e[None], axis=-1).min(axis=1)
