"""Rigid alignment of one polygon onto another, maximising their overlap area.

Search: mirror x a set of coarse rotations, each with the centroids matched, scored by the
shapely intersection area; the best few are refined by Nelder-Mead over (angle, tx, ty).
Rotations may be limited to windows around given base angles (the grain policy of
:mod:`engine.panels.place`), or left free (``windows=None``: 24 angles over the circle).
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Optional, Sequence

import numpy as np
import shapely
from scipy.optimize import minimize
from shapely.geometry import Polygon

from ..model import Placement

# Refinement outside an angle window costs this much overlap-ratio per radian.
_WINDOW_SLOPE = 10.0


@dataclass
class Alignment:
    """placement maps the moving polygon onto the target; overlap in m^2."""

    placement: Placement
    overlap: float
    moving_area: float
    target_area: float


def _poly(pts: np.ndarray):
    g = Polygon(pts)
    return g if g.is_valid else shapely.make_valid(g)


def _overlap(moving: np.ndarray, target_geom, pl: Placement) -> float:
    try:
        return float(_poly(pl.apply(moving)).intersection(target_geom).area)
    except shapely.errors.GEOSException:
        return 0.0


def _centroid_placement(moving_c, target_c, mirror: bool, angle: float) -> Placement:
    p = Placement(mirror, angle, (0.0, 0.0))
    moved = p.apply(moving_c[None])[0]
    t = target_c - moved
    return Placement(mirror, angle, (float(t[0]), float(t[1])))


def align_polygons(
    moving: np.ndarray,
    target: np.ndarray,
    allow_mirror: bool = True,
    windows: Optional[Sequence[float]] = (0.0, np.pi),
    half_width: float = np.radians(15.0),
    initial: Sequence[Placement] = (),
    n_refine: int = 2,
    maxiter: int = 150,
) -> Alignment:
    """Best rigid placement of ``moving`` (k, 2) onto ``target`` (n, 2).

    windows: base angles (radians) around which rotations within +-half_width are allowed,
    or None for any rotation. initial: extra candidate placements (e.g. a known frame).
    """
    moving = np.asarray(moving, dtype=float)
    target = np.asarray(target, dtype=float)
    tgeom = _poly(target)
    shapely.prepare(tgeom)
    mgeom = _poly(moving)
    mc = np.array(mgeom.centroid.coords[0])
    tc = np.array(tgeom.centroid.coords[0])
    scale = np.sqrt(max(tgeom.area, mgeom.area, 1e-12))

    if windows is None:
        bases, offsets = np.arange(24) * (2 * np.pi / 24), np.array([0.0])
    else:
        bases = np.asarray(windows, dtype=float)
        offsets = np.linspace(-half_width, half_width, 5)
    mirrors = (False, True) if allow_mirror else (False,)

    cands = []  # (overlap, Placement, base)
    for m in mirrors:
        for b in bases:
            for o in offsets:
                pl = _centroid_placement(mc, tc, m, b + o)
                cands.append((_overlap(moving, tgeom, pl), pl, b))
    for pl in initial:
        if pl.mirror and not allow_mirror:
            continue
        base = pl.angle
        if windows is not None:
            base = bases[np.argmin([abs(_wrap(pl.angle - b)) for b in bases])]
        cands.append((_overlap(moving, tgeom, pl), pl, base))
    cands.sort(key=lambda c: -c[0])

    best = cands[0]
    norm = max(min(tgeom.area, mgeom.area), 1e-12)
    for ov0, pl0, base in cands[:n_refine]:
        def neg_overlap(x, pl0=pl0, base=base):
            angle = pl0.angle + x[0]
            pen = 0.0
            if windows is not None:
                excess = abs(_wrap(angle - base)) - half_width
                if excess > 0:
                    pen = _WINDOW_SLOPE * excess
            pl = Placement(pl0.mirror, angle, (pl0.translation[0] + x[1] * scale, pl0.translation[1] + x[2] * scale))
            return -_overlap(moving, tgeom, pl) / norm + pen

        # stops at 1e-4 (radians, and shares of the size: 0.03 mm on a 30 cm panel) or an
        # overlap gain below 1e-6 of the area: far below cutting precision
        simplex = np.array([[0, 0, 0], [np.radians(3), 0, 0], [0, 0.05, 0], [0, 0, 0.05]], dtype=float)
        res = minimize(neg_overlap, np.zeros(3), method="Nelder-Mead",
                       options=dict(initial_simplex=simplex, maxiter=maxiter, xatol=1e-4, fatol=1e-6))
        x = res.x
        angle = pl0.angle + x[0]
        if windows is not None and abs(_wrap(angle - base)) > half_width:
            continue  # never hand back a placement outside the allowed rotations
        pl = Placement(pl0.mirror, float(angle), (pl0.translation[0] + x[1] * scale, pl0.translation[1] + x[2] * scale))
        ov = _overlap(moving, tgeom, pl)
        if ov > best[0]:
            best = (ov, pl, base)
    pl = best[1]
    plain = Placement(bool(pl.mirror), float(pl.angle), (float(pl.translation[0]), float(pl.translation[1])))
    return Alignment(plain, float(best[0]), float(mgeom.area), float(tgeom.area))


def _wrap(a: float) -> float:
    return float((a + np.pi) % (2 * np.pi) - np.pi)
