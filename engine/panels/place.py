"""Best rigid placement of a panel on a segment's flattening, respecting the grain.

Grain policy (what a tailor needs): flattenings have v = the 3D vertical, and a panel's v
axis is its straight grain. A panel may be placed
- turned by up to GRAIN_TOLERANCE (15 degrees) either way: a knit or woven piece a few
  degrees off grain still hangs and stretches nearly as designed;
- upside down (180 degrees, same tolerance): the straight grain stays on the same line;
  only napped or one-way prints care, and those are the designer's call;
- face down (mirrored in x), when Settings.allow_mirror: the grain stays vertical.
It is never turned near 90 degrees: that puts the cross grain vertical, which changes how
the piece stretches and hangs, so the two garments would not fit the same way.
"""

from __future__ import annotations

from typing import Sequence, Tuple

import numpy as np
import shapely
from shapely.geometry import Polygon

from ..model import Panel, Placement, Segment
from .align import align_polygons
from ..geometry.polygon import signed_area
from .shape import FIT_TOLERANCE, simplified

GRAIN_TOLERANCE = np.radians(15.0)
MAX_COVER_LOSS = 0.002  # share of a region's area the seam-aware nudge may uncover
GRAIN_WINDOWS = (0.0, np.pi)


def align_on_grain(moving: np.ndarray, target: np.ndarray, allow_mirror: bool = True,
                   initial: Sequence[Placement] = ()):
    """align_polygons restricted to the grain policy above."""
    return align_polygons(moving, target, allow_mirror=allow_mirror, windows=GRAIN_WINDOWS,
                          half_width=GRAIN_TOLERANCE, initial=initial)


def cover_areas(corners: np.ndarray, placement: Placement, target: np.ndarray) -> Tuple[float, float, float]:
    """(intersection, gap, excess) areas, m^2, of the placed panel against a (n, 2)
    segment polygon: gap = segment left uncovered, excess = panel outside the segment."""
    pg = Polygon(placement.apply(corners))
    tg = Polygon(target)
    if not pg.is_valid:
        pg = shapely.make_valid(pg)
    if not tg.is_valid:
        tg = shapely.make_valid(tg)
    inter = float(pg.intersection(tg).area)
    return inter, max(float(tg.area - inter), 0.0), max(float(pg.area - inter), 0.0)


def covered_area(panel: Panel, segment: Segment, side: str) -> float:
    """3D area of ``segment`` (the panel's region in garment ``side``) that the placed
    panel covers: R_A's part of one region (engine/measures/metrics.py)."""
    placement = panel.placement_a if side == "A" else panel.placement_b
    poly = segment.flattening.polygon
    inter, _, _ = cover_areas(np.asarray(panel.corners, float), placement, poly)
    return segment.flattening.area_3d * inter / Polygon(poly).area


def area_ratio(panel: Panel, segment: Segment) -> float:
    """area(panel) / area3d(region): D_p's term of one panel and region."""
    return abs(signed_area(np.asarray(panel.corners, float))) / segment.flattening.area_3d


def seam_aware(corners: np.ndarray, segment: Segment, placement: Placement, pts: np.ndarray, w_gap: float,
               w_reach: float, reach: float, maxiter: int = 120) -> Placement:
    """Nudge a placement (angle within the grain window it is in, translation) so the
    panel reaches more of the region's seam edges: minimises w_gap * uncovered share +
    w_reach * E_reach's R (panels/energy.py). The panel's shape, and so D_p, is unchanged;
    a placement that maximises overlap can leave a long seam just out of reach while a
    shift of a few millimetres brings it in. ``pts``: the segment's seam points (m, 2)
    (energy.seam_points). Returns the better of the two."""
    from scipy.optimize import minimize

    from .energy import reach_ratio

    if w_reach <= 0 or len(pts) == 0:
        return placement
    target = Polygon(segment.flattening.polygon)
    if not target.is_valid:
        target = shapely.make_valid(target)
    area = max(target.area, 1e-12)
    corners = np.asarray(corners, float)
    base = min(GRAIN_WINDOWS, key=lambda b: abs((placement.angle - b + np.pi) % (2 * np.pi) - np.pi))
    scale = float(np.sqrt(area))

    def placed(x) -> Placement:
        return Placement(placement.mirror, placement.angle + x[0],
                         (placement.translation[0] + x[1] * scale, placement.translation[1] + x[2] * scale))

    first = placement.apply(corners)
    inter0 = float(Polygon(first[::-1] if placement.mirror else first).intersection(target).area)

    def cost(x) -> float:
        off = abs((placement.angle + x[0] - base + np.pi) % (2 * np.pi) - np.pi) - GRAIN_TOLERANCE
        pl = placed(x)
        poly = pl.apply(corners)
        if pl.mirror:
            poly = poly[::-1]
        try:
            inter = float(Polygon(poly).intersection(target).area)
        except shapely.errors.GEOSException:
            return np.inf
        lost = max(inter0 - inter, 0.0) / area  # coverage is R_A: give up at most MAX_COVER_LOSS of it
        return (w_gap * (1.0 - inter / area) + w_reach * reach_ratio(pts, poly, reach) + 10.0 * max(off, 0.0)
                + 1e3 * max(lost - MAX_COVER_LOSS, 0.0))

    simplex = np.array([[0, 0, 0], [np.radians(2), 0, 0], [0, 0.02, 0], [0, 0, 0.02]], dtype=float)
    res = minimize(cost, np.zeros(3), method="Nelder-Mead",
                   options=dict(initial_simplex=simplex, maxiter=maxiter, xatol=1e-4, fatol=1e-5))
    out = placed(res.x)
    within = abs((out.angle - base + np.pi) % (2 * np.pi) - np.pi) <= GRAIN_TOLERANCE
    return out if within and res.fun < cost(np.zeros(3)) else placement


def place_panel(corners: np.ndarray, segment: Segment, allow_mirror: bool = True,
                initial: Sequence[Placement] = ()) -> Tuple[Placement, float, float]:
    """Place a (k, 2) panel on ``segment``'s flattening to cover as much of it as possible.

    Returns (placement: panel coords -> flattening coords, gap_area, excess_area) in m^2.
    ``initial``: extra candidate placements to consider (e.g. the frame the panel was
    fitted in), so re-placing a fitted panel never does worse than its fitting frame.
    """
    target = segment.flattening.polygon
    al = align_on_grain(np.asarray(corners, float), simplified(target, FIT_TOLERANCE), allow_mirror, initial)
    _, gap, excess = cover_areas(corners, al.placement, target)  # reported on the full outline
    return al.placement, gap, excess
