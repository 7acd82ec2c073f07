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

from ..model import Placement, Segment
from .align import align_polygons
from .shape import FIT_TOLERANCE, simplified

GRAIN_TOLERANCE = np.radians(15.0)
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
