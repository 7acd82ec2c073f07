"""Stretches of a panel's sewing line as points on the panel.

A seam stretch is an arc-length interval of one garment's line (engine.model.SeamStretch);
A's and B's lines on a panel differ, so stretches of the two garments are compared as
points in panel coordinates, never by their arc lengths.
"""

from __future__ import annotations

import numpy as np

from ...model import AssemblyPlan, Design, Panel, SeamStretch
from ...geometry.polyline import arc_lengths, distance_to_polyline, points_at
from ..sewing.lines import line_of


def line_points(design: Design, plan: AssemblyPlan, panel: Panel) -> np.ndarray:
    """(n, 2) metres: the plan's sewing line on ``panel``; its outline (from corner 0) when
    the plan has no lines (an old design or a hand-built plan)."""
    return np.asarray(line_of(plan, panel).points, float)


def stretch_length(st: SeamStretch, perimeter: float) -> float:
    """Length of a stretch along its line; start == end is the whole loop."""
    d = (st.end - st.start) % perimeter
    return perimeter if d < 1e-9 else d


def stretch_points(points: np.ndarray, st: SeamStretch, step: float = 0.005) -> np.ndarray:
    """(k, 2) points along the stretch every ``step`` metres or closer, both ends included."""
    per = float(arc_lengths(points)[-1])
    length = stretch_length(st, per)
    k = max(2, int(np.ceil(length / step)) + 1)
    return points_at(points, st.start + np.linspace(0.0, length, k))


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


