"""Seam-aware segment distance D of paper Section 4.2.1.

D(a, b) = (1 - lam) d(fine_a, fine_b) + lam d(coarse_a, coarse_b) + beta |log area_a - log area_b|

with d the turning-function distance, fine = the flattened boundary (all vertices),
coarse = the seam end points only, area = the flattening's 2D area. When the fabric has
no face side a panel may be cut face down, so each pair is also compared with A's
polygons mirrored (both levels together, so one pair is either mirrored or not) and the
smaller shape distance kept.
"""

from __future__ import annotations

from typing import Optional, Sequence, Tuple

import numpy as np

from ..model import Segment
from ..progress import CancelFlag, ProgressFn, SubProgress, check, no_progress
from .turning import clean_polygon, turning_distance_matrix

# FFT grid sizes. The coarse level is refined exactly around the grid's basins, and a
# finer grid means fewer nearby events to evaluate (measured faster than 128 overall).
COARSE_SAMPLES = 256
FINE_SAMPLES = 256
# Coarse polygons of real designs have up to ~20 corners: all of them take the exact
# refinement (the default limit of 16 sent ~10% of real coarse polygons to the grid
# estimate, off by up to 4e-3), and a window of 5 cells finds the events the default 3
# missed (measured on 15 000 real coarse pairs: max error vs exact 1e-3 at one pair,
# < 1e-11 at the others; before: 4e-3, 5% of pairs off by > 1e-6).
COARSE_REFINE_MAX_VERTICES = 32
COARSE_WINDOW = 5.0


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


def shape_distance(fine_a, coarse_a, fine_b, coarse_b, lam: float, mirror: bool,
                   progress: Optional[ProgressFn] = None, cancel: Optional[CancelFlag] = None) -> np.ndarray:
    """(na, nb) D_shape = (1 - lam) fine + lam coarse, A mirrored when ``mirror``."""
    progress = progress or no_progress
    d_fine = turning_distance_matrix(fine_a, fine_b, samples=FINE_SAMPLES, mirror=mirror,
                                     progress=SubProgress(progress, 0.0, 0.7, "fine: "), cancel=cancel)
    check(cancel)
    d_coarse = turning_distance_matrix(coarse_a, coarse_b, samples=COARSE_SAMPLES, mirror=mirror,
                                       refine_max_vertices=COARSE_REFINE_MAX_VERTICES, window=COARSE_WINDOW,
                                       progress=SubProgress(progress, 0.7, 1.0, "coarse: "), cancel=cancel)
    return (1.0 - lam) * d_fine + lam * d_coarse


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
    split = 0.5 if allow_mirror else 1.0
    shape = shape_distance(fa, ca, fb, cb, lam, False, SubProgress(progress, 0.0, split, "direct "), cancel)
    mirrored = np.zeros((na, nb), dtype=bool)
    if allow_mirror:
        check(cancel)
        shape_m = shape_distance(fa, ca, fb, cb, lam, True, SubProgress(progress, split, 1.0, "mirrored "), cancel)
        # Ties go to the direct placement: no reason to cut a panel face down.
        mirrored = shape_m < shape - 1e-12
        shape = np.where(mirrored, shape_m, shape)
    D = shape + beta * scale_distance(area_a, area_b)
    progress(1.0, f"{na} x {nb} segment distances")
    return D, mirrored


def distance_matrix(segments_a: Sequence[Segment], segments_b: Sequence[Segment], lam: float = 0.2,
                    beta: float = 1.0, allow_mirror: bool = True, progress: Optional[ProgressFn] = None,
                    cancel: Optional[CancelFlag] = None) -> np.ndarray:
    """(na, nb) segment distances D (see module doc)."""
    return distance_matrix_with_mirror(segments_a, segments_b, lam, beta, allow_mirror, progress, cancel)[0]
