"""Stretches of a panel's sewing line as points on the panel.

A seam stretch is an arc-length interval of one garment's line (engine.model.SeamStretch);
A's and B's lines on a panel differ, so stretches of the two garments are compared as
points in panel coordinates, never by their arc lengths.
"""

from __future__ import annotations

from typing import Tuple

import numpy as np

from ..model import AssemblyPlan, Design, Panel, SeamStretch
from ..sewing.lines import arc_lengths, outline_line


def line_points(design: Design, plan: AssemblyPlan, panel: Panel) -> np.ndarray:
    """(n, 2) metres: the plan's sewing line on ``panel``; its outline (from corner 0) when
    the plan has no lines (an old design or a hand-built plan)."""
    line = plan.line(panel.id)
    return np.asarray((line or outline_line(panel, plan.garment)).points, float)


def at_arc(points: np.ndarray, s: np.ndarray) -> np.ndarray:
    """(k, 2) points at arc lengths ``s`` (k,) of the closed polyline ``points`` (n, 2); wraps."""
    cum = arc_lengths(points)
    s = np.asarray(s, float) % cum[-1]
    i = np.clip(np.searchsorted(cum, s, side="right") - 1, 0, len(points) - 1)
    seg = np.maximum(cum[i + 1] - cum[i], 1e-12)
    a, b = points[i], np.roll(points, -1, axis=0)[i]
    return a + ((s - cum[i]) / seg)[:, None] * (b - a)


def stretch_length(st: SeamStretch, perimeter: float) -> float:
    """Length of a stretch along its line; start == end is the whole loop."""
    d = (st.end - st.start) % perimeter
    return perimeter if d < 1e-9 else d


def stretch_points(points: np.ndarray, st: SeamStretch, step: float = 0.005) -> np.ndarray:
    """(k, 2) points along the stretch every ``step`` metres or closer, both ends included."""
    per = float(arc_lengths(points)[-1])
    length = stretch_length(st, per)
    k = max(2, int(np.ceil(length / step)) + 1)
    return at_arc(points, st.start + np.linspace(0.0, length, k))


def distance_to_polyline(pts: np.ndarray, poly: np.ndarray) -> np.ndarray:
    """(k,) distance from each point (k, 2) to the open polyline ``poly`` (m, 2)."""
    if len(poly) == 1:
        return np.linalg.norm(pts - poly[0], axis=1)
    a, e = poly[:-1], np.diff(poly, axis=0)
    d = pts[:, None, :] - a[None]
    t = np.clip(np.einsum("nkd,kd->nk", d, e) / np.maximum((e ** 2).sum(axis=1), 1e-30), 0.0, 1.0)
    return np.linalg.norm(d - t[..., None] * e[None], axis=-1).min(axis=1)


def project_arc(pts: np.ndarray, points: np.ndarray) -> Tuple[np.ndarray, np.ndarray]:
    """(arc length along the closed polyline ``points`` (n, 2) of the nearest point (k,),
    distance (k,)) for points (k, 2)."""
    cum = arc_lengths(points)
    a = points
    e = np.roll(points, -1, axis=0) - a
    d = pts[:, None, :] - a[None]
    t = np.clip(np.einsum("nkd,kd->nk", d, e) / np.maximum((e ** 2).sum(axis=1), 1e-30), 0.0, 1.0)
    dist = np.linalg.norm(d - t[..., None] * e[None], axis=-1)
    k = np.argmin(dist, axis=1)
    rows = np.arange(len(pts))
    return cum[k] + t[rows, k] * (cum[k + 1] - cum[k]), dist[rows, k]


def bend(pts: np.ndarray) -> float:
    """How far a stretch (k, 2) strays from its chord, over its length: 0 straight, about
    0.2 for a quarter circle. A separating zipper lies flat on a stretch up to a few %."""
    length = float(np.linalg.norm(np.diff(pts, axis=0), axis=1).sum())
    if length <= 1e-9:
        return 0.0
    chord = pts[[0, -1]]
    if np.linalg.norm(chord[1] - chord[0]) < 1e-9:  # a closed loop
        return 1.0
    return float(distance_to_polyline(pts, chord).max() / length)
