"""Turning-distance matrices: every polygon of one list against every polygon of another.

Each pair goes to the cheapest method that is exact or within the tolerance: small pairs
(few vertices once straight ones are dropped) to the all-shift sweep (sweep.py), the rest
to the bounded window search (window.py), and the rare pairs whose polygons turn by
different totals (self-intersecting outlines, where phi is not periodic and neither
applies) to the reference (exact.py). The direct and mirrored placements are computed
together so they share the turning functions, the B side and the tiling.
"""

from __future__ import annotations

from typing import List, Sequence, Tuple

import numpy as np

from .exact import critical_shifts, shift_objective
from .sweep import Vertices
from .turning_function import TurningFunction, merged_turning, mirrored_turning, turning_functions
from .turning_kernels import pair_sweeps
from .window import TOLERANCE, Grid, Scratch, Table, grid_size, large_matrix


def _unequal_turning(fa: List[TurningFunction], fb: List[TurningFunction], rows: np.ndarray,
                     cols: np.ndarray) -> Tuple[np.ndarray, np.ndarray]:
    """(i (q,), j (q,)): the pairs of rows x cols whose polygons turn by different totals
    (a self-intersecting outline), where phi is not periodic and neither the sweep nor the
    grid applies."""
    ta = np.array([fa[i].total for i in rows])
    tb = np.array([fb[j].total for j in cols])
    i, j = np.nonzero(np.abs(ta[:, None] - tb[None, :]) > 1e-9)
    return rows[i], cols[j]


def _reference_pairs(fa, fb, rows, cols, mirrors, h):
    """Overwrites h[k][i, j] for the pairs of rows x cols with unequal total turning by the
    reference (every critical shift)."""
    i, j = _unequal_turning(fa, fb, rows, cols)
    for k, mir in enumerate(mirrors):
        for a, b in zip(i, j):
            A = mirrored_turning(fa[a]) if mir else fa[a]
            h[k][a, b] = shift_objective(A, fb[b], critical_shifts(A, fb[b])).min()


def _small_pairs(fa, fb, rows, cols, mirrors, h, check_cancel, report, scratch):
    """Fills h[k][rows x cols] (h: one (na, nb) array per flag of ``mirrors``) with the
    exact h of every pair of the small polygons fa[rows], fb[cols]."""
    VA, VB = Vertices.of([fa[i] for i in rows]), Vertices.of([fb[j] for j in cols])
    pos_a = np.stack([VA.mirrored_pos() if mir else VA.pos for mir in mirrors])  # (M, len(rows), n)
    check_cancel()
    hk = np.empty((len(mirrors), len(rows), len(cols)))
    pair_sweeps(pos_a, VA.jump, VA.count, VB.pos, VB.jump, VB.count, VA.var[:, None] + VB.var[None, :], hk)
    cell = np.ix_(rows, cols)
    for k in range(len(mirrors)):
        h[k][cell] = hk[k]
    report(len(rows) * len(cols) * len(mirrors))
    _reference_pairs(fa, fb, rows, cols, mirrors, h)


def _large_pairs(fa, fb, rows, cols, mirrors, h, samples, tolerance, check_cancel, report, scratch):
    """Fills h[k][rows x cols]: within ``tolerance`` of the exact h (window.py)."""
    fb_cols = [fb[j] for j in cols]
    GB = Grid.of(fb_cols, grid_size(samples))
    TB = Table.of(GB)
    for k, mir in enumerate(mirrors):
        fa_rows = [mirrored_turning(fa[i]) if mir else fa[i] for i in rows]
        GA = Grid.of(fa_rows, GB.N)
        h[k][np.ix_(rows, cols)] = large_matrix(GA, Table.of(GA), GB, TB, fa_rows, fb_cols, float(tolerance),
                                                check_cancel, report, scratch)
    _reference_pairs(fa, fb, rows, cols, mirrors, h)


def turning_distance_matrices(polys_a: Sequence[np.ndarray], polys_b: Sequence[np.ndarray],
                              mirrors: Sequence[bool] = (False, True), samples: int = 256,
                              refine_max_vertices: int = 16, progress=None, cancel=None,
                              tolerance: float = TOLERANCE) -> List[np.ndarray]:
    """[(na, nb) turning distances for each flag of ``mirrors``]: every polygon of
    ``polys_a`` (mirrored, x -> -x and order reversed, where the flag is set) against every
    polygon of ``polys_b``; see :func:`turning_distance_matrix`.
    """
    from ..progress import check

    mirrors = [bool(m) for m in mirrors]
    na, nb = len(polys_a), len(polys_b)
    if na == 0 or nb == 0 or not mirrors:
        return [np.zeros((na, nb)) for _ in mirrors]
    # Straight vertices (resampled edges) change no distance and cost every method time.
    fa = [merged_turning(tf) for tf in turning_functions(polys_a)]
    fb = [merged_turning(tf) for tf in turning_functions(polys_b)]
    small_a = np.array([tf.n for tf in fa]) <= refine_max_vertices
    small_b = np.array([tf.n for tf in fb]) <= refine_max_vertices
    h = [np.empty((na, nb)) for _ in mirrors]
    total, done, shown = na * nb * len(mirrors), 0.0, -1.0

    def report(pairs: float):
        nonlocal done, shown
        done += pairs
        # At most every 1%: a block of the bound is a few hundred pairs.
        finished = done >= total - 1e-6 * total
        if progress is not None and (done / total >= shown + 0.01 or finished) and shown < 1.0:
            shown = 1.0 if finished else done / total
            progress(shown, "turning distances")

    def check_cancel():
        check(cancel)

    scratch = Scratch()
    rows, cols = np.nonzero(small_a)[0], np.nonzero(small_b)[0]
    if len(rows) and len(cols):
        _small_pairs(fa, fb, rows, cols, mirrors, h, check_cancel, report, scratch)
    # Either polygon large: the A rows that are large against every B, the small ones
    # against the large B columns.
    for rows, cols in ((np.nonzero(~small_a)[0], np.arange(nb)), (np.nonzero(small_a)[0], np.nonzero(~small_b)[0])):
        if len(rows) and len(cols):
            _large_pairs(fa, fb, rows, cols, mirrors, h, int(samples), tolerance, check_cancel, report, scratch)
    return [np.sqrt(np.maximum(x, 0.0)) for x in h]


def turning_distance_matrix(polys_a: Sequence[np.ndarray], polys_b: Sequence[np.ndarray], samples: int = 256,
                            mirror: bool = False, refine_max_vertices: int = 16, progress=None,
                            cancel=None, tolerance: float = TOLERANCE) -> np.ndarray:
    """(na, nb) turning distances between every polygon of ``polys_a`` and of ``polys_b``.

    mirror: compare each A polygon mirrored (x -> -x, order reversed) instead. Straight
    vertices are dropped first (they change no distance).
    Small pairs (both polygons with <= ``refine_max_vertices`` vertices, e.g. the coarse
    seam-corner polygons): exact, h at every critical shift (sweep.py; equal to
    :func:`turning_distance_exact` to rounding, about 1e-13).
    Large pairs: at most ``tolerance`` above the exact distance and never below it
    (rounding aside): the bound on ``samples`` cells (rounded up to a power of two) rules
    shifts out, exact sweeps cover the rest (window.py).
    Pairs whose polygons turn by different totals get the reference (exact.py).
    """
    return turning_distance_matrices(polys_a, polys_b, (mirror,), samples, refine_max_vertices, progress, cancel,
                                     tolerance)[0]
