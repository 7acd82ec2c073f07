"""Arc-length geometry on a panel's boundary: the model's seam and notch positions are
arc lengths from corner 0, counter-clockwise; the tailor reads edges as letters a, b, c...
from corner 0 (edge a runs from corner 0 to corner 1)."""

from __future__ import annotations

from typing import List, Tuple

import numpy as np


def edge_letter(i: int) -> str:
    return "abcdefghijklmnopqrstuvwxyz"[i] if i < 26 else f"e{i}"


def edge_lengths(poly: np.ndarray) -> np.ndarray:
    """poly (k, 2) -> (k,) length of edge i (corner i to corner i+1)."""
    return np.linalg.norm(np.roll(poly, -1, axis=0) - poly, axis=1)


def perimeter(poly: np.ndarray) -> float:
    return float(edge_lengths(poly).sum())


def outward_normals(poly: np.ndarray) -> np.ndarray:
    """(k, 2) unit outward normal of each edge of a counter-clockwise polygon."""
    d = np.roll(poly, -1, axis=0) - poly
    n = np.stack([d[:, 1], -d[:, 0]], axis=1)
    return n / np.maximum(np.linalg.norm(n, axis=1, keepdims=True), 1e-12)


def locate(poly: np.ndarray, s: float) -> Tuple[int, float]:
    """Arc length s -> (edge index, parameter t in [0, 1]); s wraps around the perimeter."""
    lens = edge_lengths(poly)
    s = float(s) % float(lens.sum())
    start = np.concatenate([[0.0], np.cumsum(lens)[:-1]])
    i = int(np.searchsorted(start, s, side="right") - 1)
    i = min(max(i, 0), len(lens) - 1)
    return i, (s - start[i]) / max(lens[i], 1e-12)


def point_and_normal(poly: np.ndarray, s: float, corner_tol: float) -> Tuple[np.ndarray, np.ndarray, np.ndarray, bool]:
    """(point (2,), outward normal (2,), tangent (2,), at_corner) at arc length s.

    Within ``corner_tol`` of a corner the normal is the corner's outward bisector, the
    direction a mitred cut corner points, so a notch at a corner cuts into the corner.
    """
    k = len(poly)
    lens = edge_lengths(poly)
    normals = outward_normals(poly)
    i, t = locate(poly, s)
    p = poly[i] + t * (poly[(i + 1) % k] - poly[i])
    tangent = (poly[(i + 1) % k] - poly[i]) / max(lens[i], 1e-12)
    if t * lens[i] <= corner_tol or (1 - t) * lens[i] <= corner_tol:
        c = i if t * lens[i] <= corner_tol else (i + 1) % k
        n = normals[c - 1] + normals[c]
        n = n / max(np.linalg.norm(n), 1e-12)
        return poly[c].copy(), n, tangent, True
    return p, normals[i], tangent, False


def edges_of_stretch(poly: np.ndarray, start: float, end: float, tol: float) -> List[int]:
    """Indices of the edges a boundary stretch [start, end] (CCW, may wrap) runs along,
    ignoring overlaps shorter than ``tol`` at its ends."""
    lens = edge_lengths(poly)
    per = float(lens.sum())
    length = (end - start) % per
    if length < tol:
        length = per if abs(end - start) > tol else 0.0
    out: List[int] = []
    cum = np.concatenate([[0.0], np.cumsum(lens)])
    for lap in (0.0, per):
        for i in range(len(lens)):
            a, b = cum[i] + lap, cum[i + 1] + lap
            lo, hi = max(a, start % per), min(b, start % per + length)
            if hi - lo > tol and i not in out:
                out.append(i)
    return out
