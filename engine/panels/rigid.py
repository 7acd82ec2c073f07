"""Composition and inversion of rigid placements (engine.model.Placement).

A Placement is x' = R(angle) M x + t with M = diag(-1, 1) when mirrored.
"""

from __future__ import annotations

import numpy as np

from ..model import Placement


def from_matrix(h: np.ndarray) -> Placement:
    """(3, 3) or (2, 3) rigid transform (possibly with a reflection) -> Placement."""
    lin = np.asarray(h, dtype=float)[:2, :2]
    mirror = bool(np.linalg.det(lin) < 0)
    rot = lin @ np.diag([-1.0, 1.0]) if mirror else lin
    angle = float(np.arctan2(rot[1, 0], rot[0, 0]))
    return Placement(mirror=mirror, angle=angle, translation=(float(h[0][2]), float(h[1][2])))


def compose(outer: Placement, inner: Placement) -> Placement:
    """The placement applying ``inner`` first, then ``outer``."""
    return from_matrix(outer.matrix() @ inner.matrix())


def inverse(p: Placement) -> Placement:
    return from_matrix(np.linalg.inv(p.matrix()))


def translation(t) -> Placement:
    return Placement(False, 0.0, (float(t[0]), float(t[1])))


def applied_ccw(p: Placement, pts: np.ndarray) -> np.ndarray:
    """Apply a placement to a CCW polygon and keep it CCW (a mirror reverses the order)."""
    out = p.apply(pts)
    return out[::-1].copy() if p.mirror else out
