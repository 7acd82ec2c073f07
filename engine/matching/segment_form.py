"""The matching program with a binary per segment and the pairs continuous (for HiGHS).

The pair-column program (program.py) has one binary m_q per allowed pair and one
exact-cover row per patch. Here each segment of A gets a binary y_a (and of B, z_b), the
cover rows are written on them (sum_{a covers p} y_a = 1, likewise for B), and the pairs
are linked by sum_b m_ab = y_a, sum_a m_ab = z_b with 0 <= m <= 1 continuous. The two
programs have the same covers and the same optimum: once y and z are integral, the m
polytope is a bipartite transportation polytope with 0/1 supplies (totally unimodular),
so its vertices are assignments between the selected segments, and decode() takes one
by the Hungarian method whatever point HiGHS returns. The LP relaxation is the same too
(substitute y and z), so nothing is lost; what is gained is where HiGHS branches and cuts:
on 600 segment binaries instead of ~25,000 pair binaries, which decides "segment a is a
panel" at once, and on the cover rows of each garment alone, where its clique cuts work.

Measured on the 50 + 50 patch programs (bench/bench_matching_large.py, one HiGHS thread,
CPU seconds): pants + leggings proven optimal in 26 s from the optimum as start (24,887
columns after reduced-cost fixing) where the pair form's split by pair count needed
~50 s for each of its two hardest counts; skirt + leggings in 7.7 s.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Optional, Tuple

import numpy as np
from scipy import sparse
from scipy.optimize import linear_sum_assignment


@dataclass
class SegmentForm:
    """The segment formulation of q pair columns.

    seg_a, seg_b: (q,) the local A / B segment (0..n_a-1, 0..n_b-1) of each column (a
    segment's columns all cover the same rows of its garment);
    model columns: the q pairs, then the n_a segments of A, then the n_b of B.
    """

    seg_a: np.ndarray
    seg_b: np.ndarray
    n_a: int
    n_b: int
    n_rows_a: int  # cover rows of A's patches (they come first in the pair program's rows)

    @property
    def n_columns(self) -> int:
        return len(self.seg_a) + self.n_a + self.n_b

    def arrays(self, cost: np.ndarray, rows: sparse.spmatrix, count: Optional[Tuple[int, int]]
               ) -> Tuple[np.ndarray, sparse.csc_matrix, np.ndarray, np.ndarray, np.ndarray]:
        """(objective (n,), constraint matrix (m, n) csc, row bounds lo (m,) and hi (m,),
        integrality (n,)).

        rows: (r, q) the pair program's cover rows; count: (lo, hi) on the number of pairs.
        """
        q, na, nb, n_rows_a = len(self.seg_a), self.n_a, self.n_b, self.n_rows_a
        cols = sparse.csc_matrix(rows)
        # A segment's patches: the A rows of any of its columns (the first).
        first_a = np.zeros(na, np.int64)
        first_a[self.seg_a] = np.arange(q)  # any column of the segment will do
        first_b = np.zeros(nb, np.int64)
        first_b[self.seg_b] = np.arange(q)
        cover_a = cols[:n_rows_a][:, first_a]  # (r_a, na)
        cover_b = cols[n_rows_a:][:, first_b]  # (r_b, nb)
        ra, rb = cover_a.shape[0], cover_b.shape[0]
        zero = sparse.csr_matrix
        link_a = sparse.csr_matrix((np.ones(q), (self.seg_a, np.arange(q))), shape=(na, q))
        link_b = sparse.csr_matrix((np.ones(q), (self.seg_b, np.arange(q))), shape=(nb, q))
        blocks = [
            [zero((ra, q)), cover_a, zero((ra, nb))],
            [zero((rb, q)), zero((rb, na)), cover_b],
            [link_a, -sparse.identity(na), zero((na, nb))],
            [link_b, zero((nb, na)), -sparse.identity(nb)],
        ]
        lo = [np.ones(ra + rb), np.zeros(na + nb)]
        hi = list(lo)
        if count is not None:
            blocks.append([zero((1, q)), sparse.csr_matrix(np.ones((1, na))), zero((1, nb))])
            lo.append([float(count[0])])
            hi.append([float(count[1])])
        A = sparse.csc_matrix(sparse.bmat(blocks))
        A.sort_indices()
        obj = np.concatenate([np.asarray(cost, dtype=np.float64), np.zeros(na + nb)])
        integrality = np.concatenate([np.zeros(q, np.int32), np.ones(na + nb, np.int32)])
        return obj, A, np.concatenate(lo).astype(np.float64), np.concatenate(hi).astype(np.float64), integrality

    def subset(self, cols: np.ndarray) -> "SegmentForm":
        """The formulation of the columns ``cols`` alone."""
        return segment_form(self.seg_a[cols], self.seg_b[cols], self.n_rows_a)

    def start(self, chosen: np.ndarray) -> np.ndarray:
        """(n,) the model point of a cover given as pair column indices."""
        q = len(self.seg_a)
        x = np.zeros(self.n_columns)
        chosen = np.asarray(chosen, dtype=np.int64)
        x[chosen] = 1.0
        x[q + self.seg_a[chosen]] = 1.0
        x[q + self.n_a + self.seg_b[chosen]] = 1.0
        return x

    def decode(self, x: np.ndarray, cost: np.ndarray) -> Optional[np.ndarray]:
        """Pair column indices of the cover at model point x: the segments its y and z
        select, matched at least cost among the columns (None when they cannot be)."""
        q = len(self.seg_a)
        x = np.asarray(x, dtype=float)
        ya = np.nonzero(x[q:q + self.n_a] > 0.5)[0]
        zb = np.nonzero(x[q + self.n_a:] > 0.5)[0]
        if len(ya) != len(zb):
            return None
        if len(ya) == 0:
            return np.zeros(0, np.int64)
        pos_a = np.full(self.n_a, -1)
        pos_a[ya] = np.arange(len(ya))
        pos_b = np.full(self.n_b, -1)
        pos_b[zb] = np.arange(len(zb))
        inside = np.nonzero((pos_a[self.seg_a] >= 0) & (pos_b[self.seg_b] >= 0))[0]
        big = 1e9
        C = np.full((len(ya), len(zb)), big)
        col = np.full(C.shape, -1, dtype=np.int64)
        C[pos_a[self.seg_a[inside]], pos_b[self.seg_b[inside]]] = np.asarray(cost)[inside]
        col[pos_a[self.seg_a[inside]], pos_b[self.seg_b[inside]]] = inside
        r, c = linear_sum_assignment(C)
        if np.any(C[r, c] >= big):
            return None
        return np.sort(col[r, c])


def segment_form(pair_a: np.ndarray, pair_b: np.ndarray, n_rows_a: int) -> SegmentForm:
    """The segment formulation of columns pairing segments pair_a[k] of A with pair_b[k] of B
    (their cover rows: A's n_rows_a patches, then B's)."""
    ua, ia = np.unique(np.asarray(pair_a), return_inverse=True)
    ub, ib = np.unique(np.asarray(pair_b), return_inverse=True)
    return SegmentForm(ia.astype(np.int64), ib.astype(np.int64), len(ua), len(ub), int(n_rows_a))
