"""Fit one shared panel to a matched pair of segments (paper Section 4.3).

1. Align s_B onto s_A (mirror x rotation x translation maximising overlap, within the
   grain policy of place.py), so both live in A's flattening frame.
2. Start from the oriented bounding box of the union of the aligned pair (4 corners; the
   5-gon splits its longest edge).
3. Nelder-Mead (adaptive) on the corner coordinates for the 4-gon and the 5-gon, from the
   start and from a few jittered copies of the best so far; the 5-gon is kept only if its
   energy is lower by more than PREFER_SIMPLER (a simpler piece is easier to cut and sew);
   the 5-gon is not tried when the 4-gon's energy is already below GOOD_ENOUGH.
4. Re-place the final panel on each segment (place_panel, seeded with the fitting frame)
   and report the energy terms, gaps and excesses of those placements.
Panel coordinates: A's frame shifted so the panel's bounding box starts at (0, 0); v is
the grainline; corner 0 is the bottom-left corner.
"""

from __future__ import annotations

import time
import zlib
from typing import Optional

import numpy as np
import shapely
from scipy.optimize import minimize
from shapely.geometry import Polygon

from ..model import Panel, Placement, Segment, Settings
from .energy import PanelEnergy, Target, combine
from .place import align_on_grain, place_panel
from .rigid import applied_ccw, compose, inverse, translation
from .shape import FIT_TOLERANCE, canonical_order, ensure_ccw, simplified, validity_penalty

PREFER_SIMPLER = 1e-6
GOOD_ENOUGH = 1e-3  # a 4-gon below this energy is kept without trying the 5-gon
JITTER = 0.03  # restart jitter, as a share of the pair's size (sqrt of area)


def _ccw(poly: np.ndarray) -> np.ndarray:
    return ensure_ccw(np.asarray(poly, dtype=float))


def oriented_box(pts_a: np.ndarray, pts_b: np.ndarray) -> np.ndarray:
    """(4, 2) CCW minimum-area rectangle around both polygons."""
    u = shapely.union(Polygon(pts_a).buffer(0), Polygon(pts_b).buffer(0))
    box = np.array(shapely.oriented_envelope(u).exterior.coords)[:-1]
    return canonical_order(box)


def split_longest(poly: np.ndarray) -> np.ndarray:
    """(k, 2) -> (k+1, 2): a corner added at the middle of the longest edge."""
    e = np.roll(poly, -1, axis=0) - poly
    i = int(np.argmax(np.hypot(e[:, 0], e[:, 1])))
    mid = poly[i] + 0.5 * e[i]
    return np.insert(poly, i + 1, mid, axis=0)


def _minimise(energy: PanelEnergy, x0: np.ndarray, size: float, maxiter: int):
    n = x0.size
    simplex = np.vstack([x0, x0 + np.eye(n) * (0.05 * size)])
    res = minimize(energy, x0, method="Nelder-Mead",
                   options=dict(adaptive=True, maxiter=maxiter, initial_simplex=simplex,
                                xatol=1e-4 * size, fatol=1e-6))
    return res.x, float(res.fun)


def _optimise(energy: PanelEnergy, start: np.ndarray, size: float, rng, restarts: int,
              maxiter: int, deadline: Optional[float]):
    best_x, best_f = _minimise(energy, start.ravel(), size, maxiter)
    for _ in range(restarts):
        if deadline is not None and time.monotonic() > deadline:
            break
        x0 = best_x + rng.normal(0.0, JITTER * size, best_x.shape)
        if validity_penalty(x0.reshape(-1, 2), energy.settings.min_edge) >= 1e3:
            continue
        x, f = _minimise(energy, x0, size, maxiter)
        if f < best_f:
            best_x, best_f = x, f
    return best_x.reshape(-1, 2), best_f


def pair_seed(seg_a: Segment, seg_b: Segment) -> int:
    """Restart seed from the pair itself, so serial and parallel runs agree."""
    return zlib.crc32(f"{seg_a.garment}{seg_a.id}-{seg_b.garment}{seg_b.id}".encode())


def fit_panel(seg_a: Segment, seg_b: Segment, settings: Settings, panel_id: int = 0, label: str = "1",
              fixed_corners: Optional[np.ndarray] = None, restarts: Optional[int] = None,
              maxiter: Optional[int] = None, time_budget: Optional[float] = None) -> Panel:
    """A panel for the pair (seg_a of A, seg_b of B), with its placement on both.

    fixed_corners: (k, 2) corners drawn by the designer: kept as they are, only placed.
    restarts, maxiter: default to settings.fit_restarts / settings.fit_iterations.
    time_budget: seconds after which no further jittered restart is started.
    """
    t0 = time.monotonic()
    restarts = settings.fit_restarts if restarts is None else restarts
    maxiter = settings.fit_iterations if maxiter is None else maxiter
    fa, fb = seg_a.flattening, seg_b.flattening
    fine_a, coarse_a = _ccw(fa.polygon), _ccw(fa.coarse_polygon)
    fine_b, coarse_b = _ccw(fb.polygon), _ccw(fb.coarse_polygon)
    info = {}

    if fixed_corners is not None:
        corners = ensure_ccw(np.asarray(fixed_corners, dtype=float))
        frame_a, frame_b = (), ()
        edited = True
    else:
        # B's flattening coords -> A's frame
        b_to_a = align_on_grain(simplified(fine_b, FIT_TOLERANCE), simplified(fine_a, FIT_TOLERANCE),
                                settings.allow_mirror).placement
        ta = Target.of(fine_a, coarse_a)
        tb = Target.of(applied_ccw(b_to_a, fine_b), applied_ccw(b_to_a, coarse_b))
        energy = PanelEnergy(ta, tb, settings)
        box = oriented_box(fine_a, tb.fine)
        size = float(np.sqrt(Polygon(box).area))
        rng = np.random.default_rng(pair_seed(seg_a, seg_b))
        deadline = None if time_budget is None else t0 + time_budget
        best = None
        for start in (box, split_longest(box)):
            if best is not None and best[1] < GOOD_ENOUGH:
                break  # a 5th corner cannot pay for itself on a near-perfect 4-gon
            c, f = _optimise(energy, start, size, rng, restarts, maxiter, deadline)
            info[f"energy_{len(start)}"] = f
            if best is None or f < best[1] - PREFER_SIMPLER:
                best = (c, f)
        info["evaluations"] = float(energy.evaluations)
        in_a = canonical_order(best[0])
        origin = in_a.min(axis=0)
        corners = in_a - origin
        frame_a = (translation(origin),)
        frame_b = (compose(inverse(b_to_a), frame_a[0]),)
        edited = False

    pl_a, gap_a, exc_a = place_panel(corners, seg_a, settings.allow_mirror, frame_a)
    pl_b, gap_b, exc_b = place_panel(corners, seg_b, settings.allow_mirror, frame_b)
    terms = panel_terms(corners, pl_a, pl_b, fine_a, coarse_a, fine_b, coarse_b, settings)
    terms.update(info)
    terms["time_s"] = time.monotonic() - t0
    return Panel(id=panel_id, label=label, corners=corners, seg_a=seg_a.id, seg_b=seg_b.id,
                 placement_a=pl_a, placement_b=pl_b, energy=terms["total"], terms=terms,
                 gap_a=gap_a, gap_b=gap_b, excess_a=exc_a, excess_b=exc_b, edited=edited)


def panel_terms(corners, pl_a: Placement, pl_b: Placement, fine_a, coarse_a, fine_b, coarse_b,
                settings: Settings) -> dict:
    """Energy terms of a panel as actually placed on each segment (turning distance is
    rotation invariant, but a mirrored placement compares the mirrored outline)."""
    ta, tb = Target.of(fine_a, coarse_a), Target.of(fine_b, coarse_b)
    on_a, on_b = applied_ccw(pl_a, corners), applied_ccw(pl_b, corners)
    pen = validity_penalty(np.asarray(corners, float), settings.min_edge)
    return combine(ta.distance(on_a, settings), tb.distance(on_b, settings),
                   ta.gap_ratio(on_a), tb.gap_ratio(on_b), pen, settings.w_gap).as_dict()
