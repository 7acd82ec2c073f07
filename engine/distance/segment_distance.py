"""Seam-aware segment distance D of paper Section 4.2.1.

D(a, b) = (1 - lam) d(fine_a, fine_b) + lam d(coarse_a, coarse_b) + beta |log area_a - log area_b|

with d the turning-function distance, fine = the flattened boundary (all vertices),
coarse = the seam end points only, area = the flattening's 2D area. When the fabric has
no face side a panel may be cut face down, so each pair is also compared with A's
polygons mirrored (both levels together, so one pair is either mirrored or not) and the
smaller shape distance kept.
"""

from __future__ import annotations

from typing import List, Optional, Sequence, Tuple

import numpy as np

from ..model import Segment
from ..progress import CancelFlag, ProgressFn, SubProgress, check, no_progress
from .matrices import turning_distance_matrices
from .turning_function import clean_polygon

# FFT grid sizes, for the pairs with a large polygon: every fine pair, and the coarse pairs
# whose coarse level fell back to the fine boundary (see _polygons).
COARSE_SAMPLES = 256
FINE_SAMPLES = 256
# The large pairs' accuracy: every large pair within this of the exact distance
# (window.py; measured max error 2.2e-13 on four real designs; the whole 300 x 300 matrix
# in 1.6-1.9 s wall, 2.3-2.7 s for outlines of twice the vertices).
LARGE_TOLERANCE = 1e-3
# Coarse polygons of real designs have up to ~20 corners: every pair with both polygons up
# to this size is exact (all critical shifts, see sweep.py). Measured on the coarse
# pairs of three real designs and a synthetic one, 2 x 90 000 pairs each: max error 2.4e-13
# against an independent exact sweep, 2.1e-13 against turning_distance_exact on 5 000 of
# them.
COARSE_REFINE_MAX_VERTICES = 32
# The same for the fine level, counted once straight vertices are dropped: a resampled
# straight-edged outline (the synthetic instances: 200 vertices, 3-29 corners) is exact at
# the cost of its corner polygon.
FINE_REFINE_MAX_VERTICES = 32


def scale_distance(areas_a: np.ndarray, areas_b: np.ndarray) -> np.ndarray:
    """(na,), (nb,) positive areas -> (na, nb) |log area_a - log area_b|."""
    la = np.log(np.asarray(areas_a, dtype=float))
    lb = np.log(np.asarray(areas_b, dtype=float))
    return np.abs(la[:, None] - lb[None, :])


def _polygons(segments: Sequence[Segment]):
    fine = [np.asarray(s.flattening.polygon, dtype=float) for s in segments]
    # A boundary with fewer than 3 distinct seam end points has no coarse shape of its
    # own: its coarse level is the fine boundary.
    coarse = [c if len(clean_polygon(c)) >= 3 else f
              for c, f in zip((np.asarray(s.flattening.coarse_polygon, dtype=float) for s in segments), fine)]
    areas = np.array([s.flattening.area_2d for s in segments], dtype=float)
    bad = [s.id for s, a in zip(segments, areas) if not (a > 0)]
    if bad:
        raise ValueError(f"segments {bad} of garment {segments[0].garment} have no positive flattened area")
    return fine, coarse, areas


def shape_distances(fine_a, coarse_a, fine_b, coarse_b, lam: float, mirrors: Sequence[bool] = (False, True),
                    progress: Optional[ProgressFn] = None, cancel: Optional[CancelFlag] = None) -> List[np.ndarray]:
    """[(na, nb) D_shape = (1 - lam) fine + lam coarse for each flag of ``mirrors``], A
    mirrored where the flag is set. Both placements of a level are computed together,
    sharing the turning functions and the B side."""
    progress = progress or no_progress
    # The two levels take about the same time (measured 0.4-1.0 s each on 300 x 300).
    d_fine = turning_distance_matrices(fine_a, fine_b, mirrors, samples=FINE_SAMPLES,
                                       refine_max_vertices=FINE_REFINE_MAX_VERTICES,
                                       progress=SubProgress(progress, 0.0, 0.5, "fine: "), cancel=cancel,
                                       tolerance=LARGE_TOLERANCE)
    check(cancel)
    d_coarse = turning_distance_matrices(coarse_a, coarse_b, mirrors, samples=COARSE_SAMPLES,
                                         refine_max_vertices=COARSE_REFINE_MAX_VERTICES,
                                         progress=SubProgress(progress, 0.5, 1.0, "coarse: "), cancel=cancel,
                                         tolerance=LARGE_TOLERANCE)
    return [(1.0 - lam) * f + lam * c for f, c in zip(d_fine, d_coarse)]


def shape_distance(fine_a, coarse_a, fine_b, coarse_b, lam: float, mirror: bool,
                   progress: Optional[ProgressFn] = None, cancel: Optional[CancelFlag] = None) -> np.ndarray:
    """(na, nb) D_shape = (1 - lam) fine + lam coarse, A mirrored when ``mirror``."""
    return shape_distances(fine_a, coarse_a, fine_b, coarse_b, lam, (mirror,), progress, cancel)[0]


def distance_matrix_with_mirror(segments_a: Sequence[Segment], segments_b: Sequence[Segment], lam: float = 0.2,
                                beta: float = 1.0, allow_mirror: bool = True,
                                progress: Optional[ProgressFn] = None,
                                cancel: Optional[CancelFlag] = None) -> Tuple[np.ndarray, np.ndarray]:
    """(D (na, nb) float, mirrored (na, nb) bool): segment distances and which pairs were
    taken with A's panel mirrored (always False when ``allow_mirror`` is false)."""
    progress = progress or no_progress
    na, nb = len(segments_a), len(segments_b)
    if na == 0 or nb == 0:
        return np.zeros((na, nb)), np.zeros((na, nb), dtype=bool)
    fa, ca, area_a = _polygons(segments_a)
    fb, cb, area_b = _polygons(segments_b)
    shapes = shape_distances(fa, ca, fb, cb, lam, (False, True) if allow_mirror else (False,), progress, cancel)
    shape = shapes[0]
    mirrored = np.zeros((na, nb), dtype=bool)
    if allow_mirror:
        # Ties go to the direct placement: no reason to cut a panel face down.
        mirrored = shapes[1] < shape - 1e-12
        shape = np.where(mirrored, shapes[1], shape)
    D = shape + beta * scale_distance(area_a, area_b)
    progress(1.0, f"{na} x {nb} segment distances")
    return D, mirrored


def distance_matrix(segments_a: Sequence[Segment], segments_b: Sequence[Segment], lam: float = 0.2,
                    beta: float = 1.0, allow_mirror: bool = True, progress: Optional[ProgressFn] = None,
                    cancel: Optional[CancelFlag] = None) -> np.ndarray:
    """(na, nb) segment distances D (see module doc)."""
    return distance_matrix_with_mirror(segments_a, segments_b, lam, beta, allow_mirror, progress, cancel)[0]
