"""Fit one shared panel to a matched pair of segments (paper Section 4.3).

1. Align s_B onto s_A (mirror x rotation x translation maximising overlap, within the
   grain policy of place.py), so both live in A's flattening frame.
2. Start from the best (lowest energy) of a few candidate 4-gons (initial_panels): the
   paper's oriented bounding box of the aligned pair's union, the boxes of the
   intersection and of each region, and 4-gon reductions of those outlines. A start
   near the optimum is most of the speed: Nelder-Mead then needs a few hundred
   evaluations, not thousands.
3. Nelder-Mead (adaptive) on the corner coordinates, stopped by tolerance (FATOL on the
   energy, XATOL on the corners), then one polishing run from a fresh small simplex;
   Settings.fit_restarts jittered restarts on top (default none). The 5-gon is tried only
   when the 4-gon is poor (poor_fit: a large gap/excess share or turning misfit), from
   5-gons grown out of the fitted 4-gon or the paper's split box; it is kept only if its
   energy is lower by more than PREFER_SIMPLER (a simpler piece is easier to cut and sew).
4. Re-place the final panel on each segment (place_panel, seeded with the fitting frame)
   and report the energy terms, gaps and excesses of those placements.
Panel coordinates: A's frame shifted so the panel's bounding box starts at (0, 0); v is
the grainline; corner 0 is the bottom-left corner.
"""

from __future__ import annotations

import time
import zlib
from typing import List, Optional

import numpy as np
import shapely
from scipy.optimize import minimize
from shapely.geometry import Polygon

from ..geometry.polygon import ensure_ccw, reduce_polygon
from ..model import Panel, Placement, Segment, Settings
from .energy import PanelEnergy, Target, combine, fit_reach, reach_ratio, seam_points
from .place import align_on_grain, cover_areas, place_panel, seam_aware
from .rigid import applied_ccw, compose, inverse, translation
from .shape import FIT_TOLERANCE, canonical_order, simplified, validity_penalty

PREFER_SIMPLER = 1e-6
GOOD_ENOUGH = 1e-3  # a 4-gon below this energy is kept without trying the 5-gon
# The 5-gon is tried only when the 4-gon is poor: more than this share of a region left
# uncovered or covered in excess (gap + excess ratio, worse side), or a turning misfit.
POOR_MISFIT = 0.06
POOR_TURN = 0.25  # radians, turning part of e_A or e_B
JITTER = 0.03  # restart jitter, as a share of the pair's size (sqrt of area)
SIMPLEX = 0.04  # initial simplex step, as a share of the pair's size
POLISH = 0.01  # simplex of the polishing restart (from the converged point)
FATOL = 2e-4  # energy tolerance of the Nelder-Mead stop
XATOL = 2e-3  # corner tolerance, as a share of the pair's size (about 0.5 mm)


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


def _outline(g) -> Optional[np.ndarray]:
    """Exterior ring of the largest polygon of a shapely geometry, (n, 2) CCW."""
    if g is None or g.is_empty:
        return None
    polys = [x for x in getattr(g, "geoms", [g]) if x.geom_type == "Polygon" and x.area > 0]
    if not polys:
        return None
    big = max(polys, key=lambda x: x.area)
    return ensure_ccw(np.asarray(big.exterior.coords)[:-1])


def initial_panels(ta: Target, tb: Target, k: int = 4) -> List[np.ndarray]:
    """Candidate starting k-gons for the aligned pair: the paper's oriented bounding box
    of the union (its longest edge split for k = 5), the boxes of the intersection and of
    each region, and k-gon reductions of the union, the intersection and each outline.
    The energy picks among them; they cost one evaluation each."""
    union = shapely.union(ta.geom, tb.geom)
    inter = shapely.intersection(ta.geom, tb.geom)
    out = []
    for g in (union, inter, ta.geom, tb.geom):
        if g.is_empty or g.area <= 0:
            continue
        box = np.array(shapely.oriented_envelope(g).exterior.coords)[:-1]
        if len(box) == 4:
            box = canonical_order(box)
            out.append(box if k == 4 else split_longest(box))
    for g in (union, inter, ta.geom, tb.geom):
        ring = _outline(g)
        if ring is not None and len(ring) >= k:
            out.append(reduce_polygon(simplified(ring, FIT_TOLERANCE), k))
    return out


def _minimise(energy: PanelEnergy, x0: np.ndarray, size: float, maxiter: int, step: float = SIMPLEX):
    """One Nelder-Mead run: at most ``maxiter`` iterations and as many evaluations."""
    n = x0.size
    simplex = np.vstack([x0, x0 + np.eye(n) * (step * size)])
    res = minimize(energy, x0, method="Nelder-Mead",
                   options=dict(adaptive=True, maxiter=maxiter, maxfev=maxiter, initial_simplex=simplex,
                                xatol=XATOL * size, fatol=FATOL))
    return res.x, float(res.fun)


def _descend(energy: PanelEnergy, x0: np.ndarray, size: float, maxiter: int):
    """Nelder-Mead from x0, then one polishing run from a fresh small simplex around the
    result (a collapsed simplex is Nelder-Mead's usual way of stalling in 8-10
    dimensions); stops when the polish gains less than FATOL."""
    x, f = _minimise(energy, x0, size, maxiter)
    x2, f2 = _minimise(energy, x, size, max(maxiter // 2, 1), POLISH)
    return (x2, f2) if f2 < f else (x, f)


def _finish(energy: PanelEnergy, best, size: float, maxiter: int):
    """_descend from a partly converged (corners, energy): the rest of the run, then the
    polish; never worse than ``best``."""
    x, f = _descend(energy, best[0].ravel(), size, max(maxiter - maxiter // 2, 1))
    return (x.reshape(-1, 2), f) if f < best[1] else best


def _best_start(energy: PanelEnergy, starts: List[np.ndarray]) -> Optional[np.ndarray]:
    best, best_f = None, np.inf
    for s in starts:
        f = energy(np.asarray(s, float).ravel())
        if f < best_f:
            best, best_f = np.asarray(s, float), f
    return best


def _optimise(energy: PanelEnergy, start: np.ndarray, size: float, rng, restarts: int,
              maxiter: int, deadline: Optional[float], polish: bool = True):
    if polish:
        best_x, best_f = _descend(energy, start.ravel(), size, maxiter)
    else:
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


def five_gon_starts(energy: PanelEnergy, quad: np.ndarray) -> List[np.ndarray]:
    """5-gons grown from a fitted 4-gon: a corner inserted on each edge, at the middle,
    pushed out or in along the edge normal by a few shares of the edge length."""
    out = []
    k = len(quad)
    for i in range(k):
        a, b = quad[i], quad[(i + 1) % k]
        e = b - a
        normal = np.array([e[1], -e[0]])  # outward for a CCW polygon
        for t in (-0.1, 0.0, 0.1, 0.2):
            out.append(np.insert(quad, i + 1, a + 0.5 * e + t * normal, axis=0))
    return out


def poor_fit(terms) -> bool:
    """True when a fitted 4-gon leaves enough misfit for a 5th corner to be worth trying."""
    misfit = max(terms.gap_ratio_a + terms.excess_ratio_a, terms.gap_ratio_b + terms.excess_ratio_b)
    return misfit > POOR_MISFIT or max(terms.e_a, terms.e_b) > POOR_TURN + misfit


def pair_seed(seg_a: Segment, seg_b: Segment) -> int:
    """Restart seed from the pair itself, so serial and parallel runs agree."""
    return zlib.crc32(f"{seg_a.garment}{seg_a.id}-{seg_b.garment}{seg_b.id}".encode())


def _search(energy: PanelEnergy, ta: Target, tb: Target, size: float, rng, restarts: int, maxiter: int,
            deadline: Optional[float], info: dict):
    """The 4-gon, and the 5-gon where the 4-gon is poor, from the best candidate starts
    (module doc, steps 2-3); returns (corners (k, 2), energy) and notes both energies
    in ``info``."""
    start4 = _best_start(energy, initial_panels(ta, tb, 4))
    if start4 is None:
        start4 = oriented_box(ta.fine, tb.fine)
    # a first, shorter 4-gon run: enough to judge it (poor_fit) and to seed the 5-gon;
    # the 4-gon is run to convergence only if it is the one kept
    best = _optimise(energy, start4, size, rng, restarts, max(maxiter // 2, 1), deadline, polish=False)
    if best[1] >= GOOD_ENOUGH and poor_fit(energy.terms(best[0])) and (deadline is None or time.monotonic() < deadline):
        # a 5th corner only where the 4-gon is poor: grown from the fitted 4-gon, or
        # the paper's split box, whichever starts lower
        start5 = _best_start(energy, five_gon_starts(energy, best[0]) + initial_panels(ta, tb, 5))
        c, f = _optimise(energy, start5, size, rng, restarts, maxiter, deadline)
        info["energy_5"] = f
        # the 5-gon must beat the 4-gon (a 5-gon can always mimic one): against the
        # short run first, against the finished 4-gon only when that is close
        four = best if f < best[1] - 0.05 * abs(best[1]) else _finish(energy, best, size, maxiter)
        if f >= four[1] - PREFER_SIMPLER:  # the 4-gon stays
            best = four
        else:
            info["energy_4"] = four[1]
            best = (c, f)
    else:
        best = _finish(energy, best, size, maxiter)
    return best


def fit_panel(seg_a: Segment, seg_b: Segment, settings: Settings, panel_id: int = 0, label: str = "1",
              fixed_corners: Optional[np.ndarray] = None, restarts: Optional[int] = None,
              maxiter: Optional[int] = None, time_budget: Optional[float] = None,
              gap_weights=None, start: Optional[np.ndarray] = None) -> Panel:
    """A panel for the pair (seg_a of A, seg_b of B), with its placement on both.

    fixed_corners: (k, 2) corners drawn by the designer: kept as they are, only placed.
    restarts, maxiter: default to settings.fit_restarts / settings.fit_iterations.
    gap_weights: (w_A, w_B), the gap weight of each region (panels/gap_weights.py);
    settings.w_gap for both when None.
    time_budget: seconds after which no further jittered restart is started.
    start: (k, 2) corners in seg_a's flattening frame (a panel fitted before, as placed
    on seg_a): a warm start; the fit only descends from it, keeping its corner count.
    """
    t0, c0 = time.monotonic(), time.process_time()
    restarts = settings.fit_restarts if restarts is None else restarts
    maxiter = settings.fit_iterations if maxiter is None else maxiter
    fa, fb = seg_a.flattening, seg_b.flattening
    fine_a, coarse_a = _ccw(fa.polygon), _ccw(fa.coarse_polygon)
    fine_b, coarse_b = _ccw(fb.polygon), _ccw(fb.coarse_polygon)
    seams_a, seams_b = seam_points(fa), seam_points(fb)  # E_reach's points, each region's frame
    info = {}

    if fixed_corners is not None:
        corners = ensure_ccw(np.asarray(fixed_corners, dtype=float))
        frame_a, frame_b = (), ()
        edited = True
    else:
        # B's flattening coords -> A's frame
        b_to_a = align_on_grain(simplified(fine_b, FIT_TOLERANCE), simplified(fine_a, FIT_TOLERANCE),
                                settings.allow_mirror).placement
        ta = Target.of(fine_a, coarse_a, seams_a)
        tb = Target.of(applied_ccw(b_to_a, fine_b), applied_ccw(b_to_a, coarse_b), b_to_a.apply(seams_b))
        energy = PanelEnergy(ta, tb, settings, gap_weights=gap_weights)
        size = float(np.sqrt(max(ta.area, tb.area)))
        rng = np.random.default_rng(pair_seed(seg_a, seg_b))
        deadline = None if time_budget is None else t0 + time_budget
        if start is not None:
            x, f = _descend(energy, ensure_ccw(np.asarray(start, float)).ravel(), size, maxiter)
            best = (x.reshape(-1, 2), f)
        else:
            best = _search(energy, ta, tb, size, rng, restarts, maxiter, deadline, info)
        info.setdefault("energy_4", best[1] if len(best[0]) == 4 else np.nan)
        info["evaluations"] = float(energy.evaluations)
        in_a = canonical_order(best[0])
        origin = in_a.min(axis=0)
        corners = in_a - origin
        frame_a = (translation(origin),)
        frame_b = (compose(inverse(b_to_a), frame_a[0]),)
        edited = False

    pl_a = _place(corners, seg_a, settings, frame_a, gap_weights, 0, seams_a)
    pl_b = _place(corners, seg_b, settings, frame_b, gap_weights, 1, seams_b)
    _, gap_a, exc_a = cover_areas(corners, pl_a, fa.polygon)
    _, gap_b, exc_b = cover_areas(corners, pl_b, fb.polygon)
    terms = panel_terms(corners, pl_a, pl_b, fine_a, coarse_a, fine_b, coarse_b, settings, gap_weights,
                        (seams_a, seams_b))
    terms.update(info)
    terms["time_s"] = time.monotonic() - t0
    terms["cpu_s"] = time.process_time() - c0
    return Panel(id=panel_id, label=label, corners=corners, seg_a=seg_a.id, seg_b=seg_b.id,
                 placement_a=pl_a, placement_b=pl_b, energy=terms["total"], terms=terms,
                 gap_a=gap_a, gap_b=gap_b, excess_a=exc_a, excess_b=exc_b, edited=edited)


def _place(corners, seg: Segment, settings: Settings, frame, gap_weights, side: int, seams: np.ndarray) -> Placement:
    """The best-overlap placement (place.py), then nudged to reach the seam points
    ``seams`` (m, 2) of the segment."""
    pl, _, _ = place_panel(corners, seg, settings.allow_mirror, frame)
    w_gap = settings.w_gap if gap_weights is None else gap_weights[side]
    return seam_aware(corners, seg, pl, seams, w_gap, settings.w_reach, fit_reach(settings))


def panel_terms(corners, pl_a: Placement, pl_b: Placement, fine_a, coarse_a, fine_b, coarse_b,
                settings: Settings, gap_weights=None, seams=(None, None)) -> dict:
    """Energy terms of a panel as actually placed on each segment (turning distance is
    rotation invariant, but a mirrored placement compares the mirrored outline);
    ``seams``: each segment's seam points (energy.seam_points), for E_reach."""
    ta, tb = Target.of(fine_a, coarse_a), Target.of(fine_b, coarse_b)
    on_a, on_b = applied_ccw(pl_a, corners), applied_ccw(pl_b, corners)
    pen = validity_penalty(np.asarray(corners, float), settings.min_edge)
    reach = fit_reach(settings)
    r = reach_ratio(seams[0], on_a, reach) + reach_ratio(seams[1], on_b, reach)
    return combine(ta.distance(on_a, settings), tb.distance(on_b, settings),
                   ta.gap_ratio(on_a), tb.gap_ratio(on_b), pen, settings.w_gap if gap_weights is None else gap_weights,
                   ta.excess_ratio(on_a), tb.excess_ratio(on_b), None, r, settings.w_reach).as_dict()
