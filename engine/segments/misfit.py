"""How far a segment's outline is from a simple panel: a cheap estimate for the matching.

The integer program of the paper scores a pair only by how alike the two outlines are
(turning distance + scale). Two alike outlines can still both be L-shaped, lobed or
crescent-like, and then no 4- or 5-sided panel covers them: measured on the bundled pair,
the best 4/5-gon left 4-9% of a single patch and 10-27% of a 6-patch segment as gap plus
excess, and the matching happily picked the worst of them (largest segments, fewest
pairs). The misfit of a segment is

    m(s) = min over candidate k-gons q of  area(s xor q) / area(s)

over a few candidates that cost no optimisation: the minimum-area bounding rectangle and
the Visvalingam reductions of the convex hull to 4 and 5 corners. It is an upper bound on
the best k-gon's misfit that follows it closely (correlation 0.88 against a Nelder-Mead
fit of every k-gon, 43 segments of the bundled skirt). The matching adds
w_misfit (m(a) + m(b)) to each pair's D (pipeline.find_matches).
"""

from __future__ import annotations

import dataclasses
from typing import List, Sequence

import numpy as np
import shapely
from shapely.geometry import Polygon

from ..geometry.polygon import reduce_polygon
from ..model import Segment

PAIR_GRID = 64  # raster cells per side for pair_mismatch (64^2 cells, ~1% of an extent)


def _candidates(g) -> list:
    """Candidate simple panels (shapely polygons) for the valid polygon g."""
    out = [shapely.oriented_envelope(g)]
    hull = np.asarray(shapely.convex_hull(g).exterior.coords)[:-1]
    for k in (4, 5):
        if len(hull) >= k:
            out.append(Polygon(reduce_polygon(hull, k)))
    return [q for q in out if q.geom_type == "Polygon" and q.area > 0]


def outline_misfit(polygon: np.ndarray) -> float:
    """m(s) of the module doc for a (n, 2) outline; 1.0 for a degenerate one."""
    g = Polygon(np.asarray(polygon, dtype=float))
    if not g.is_valid:
        g = shapely.make_valid(g)
        polys = [x for x in getattr(g, "geoms", [g]) if x.geom_type == "Polygon"]
        if not polys:
            return 1.0
        g = max(polys, key=lambda x: x.area)
    area = g.area
    if not area > 0:
        return 1.0
    cands = _candidates(g)
    if not cands:
        return 1.0
    inter = shapely.area(shapely.intersection(np.array(cands, dtype=object), g))
    sym = (area - inter) + (shapely.area(np.array(cands, dtype=object)) - inter)
    return float(np.clip(sym.min() / area, 0.0, 1.0))


def _rasters(segments: Sequence[Segment], cell: float, size: int) -> np.ndarray:
    """(k, size * size) float32 occupancy of each outline on a size x size grid of
    ``cell``-wide squares centred on its area centroid (grain frame: v up)."""
    half = 0.5 * size * cell
    c = (np.arange(size) + 0.5) * cell - half
    gx, gy = np.meshgrid(c, c, indexing="xy")
    out = np.zeros((len(segments), size * size), dtype=np.float32)
    for k, s in enumerate(segments):
        g = Polygon(np.asarray(s.flattening.polygon, dtype=float))
        if not g.is_valid:
            g = shapely.make_valid(g)
        if g.is_empty or not g.area > 0:
            continue
        ctr = np.asarray(g.centroid.coords[0])
        out[k] = shapely.contains_xy(g, gx.ravel() + ctr[0], gy.ravel() + ctr[1])
    return out


def pair_mismatch(segments_a: Sequence[Segment], segments_b: Sequence[Segment], allow_mirror: bool = True,
                  size: int = PAIR_GRID) -> np.ndarray:
    """(na, nb) share of the two outlines outside their overlap, area(a xor b) /
    (area a + area b), with b laid on a centroid to centroid in the best orientation a
    panel may take (upright or upside down, and face down when ``allow_mirror``; never
    turned a quarter, see panels/place.py).

    The turning distance is blind to rotation, so it pairs a tall region with a wide one
    that no grain-true panel can serve; this term sees it. All pairs at once: each outline
    is rasterised on a common grid (cell = the largest extent / (size - 2)), and the
    overlaps of every pair in every orientation are four matrix products.
    """
    na, nb = len(segments_a), len(segments_b)
    if na == 0 or nb == 0:
        return np.zeros((na, nb))
    extent = max(float(np.ptp(np.asarray(s.flattening.polygon, dtype=float), axis=0).max())
                 for s in list(segments_a) + list(segments_b))
    cell = 2.0 * extent / (size - 2)  # centroids need not be central: room on every side
    ra, rb = _rasters(segments_a, cell, size), _rasters(segments_b, cell, size)
    grid_b = rb.reshape(nb, size, size)
    orientations = [grid_b, grid_b[:, ::-1, ::-1]]  # upright, upside down
    if allow_mirror:
        orientations += [grid_b[:, :, ::-1], grid_b[:, ::-1, :]]  # face down, both
    inter = np.zeros((na, nb), dtype=np.float32)
    for o in orientations:
        np.maximum(inter, ra @ o.reshape(nb, -1).T, out=inter)
    area_a, area_b = ra.sum(axis=1), rb.sum(axis=1)
    total = np.maximum(area_a[:, None] + area_b[None, :], 1.0)
    return np.clip((total - 2.0 * inter) / total, 0.0, 1.0).astype(float)


def segment_misfits(segments: Sequence[Segment]) -> np.ndarray:
    """(len(segments),) m(s) of each segment's flattened outline (Segment.misfit when
    already measured)."""
    return np.array([s.misfit if s.misfit is not None else outline_misfit(s.flattening.polygon)
                     for s in segments], dtype=float)


def with_misfits(segments: Sequence[Segment]) -> List[Segment]:
    """The segments with Segment.misfit measured where it is missing."""
    return [s if s.misfit is not None else dataclasses.replace(s, misfit=outline_misfit(s.flattening.polygon))
            for s in segments]
