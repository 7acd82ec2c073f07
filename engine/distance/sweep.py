"""Exact h at every critical shift of many pairs at once, by one sort per pair.

For the small pairs (few vertices once straight ones are dropped: the coarse level) and
for the pairs the window search sweeps whole. With phi(s) = theta(s) - tau s (periodic
when both polygons turn by the same tau), phi' = sum_i J_i delta(s - a_i) - tau (J_i the
exterior angle at vertex a_i), and summing phi's Fourier series gives

    h(t) = var(phiA) + var(phiB) - sum_{i,j} w_ij B2({t - t_ij}),
    t_ij = (a_i - b_j) mod 1,  w_ij = JA_i JB_j,  B2(x) = x^2 - x + 1/6:

a parabola plus hinges at the events. With a pair's events sorted, h at the k-th one is

    h_k = c0 - tau^2 / 6 - S2 + S1 + t_k (2 S1 - tau^2 - tau^2 t_k) + 2 (t_k W_k - V_k)

(c0 = var(phiA) + var(phiB); W_k, V_k running sums of w and w t up to k; S1 = sum w t,
S2 = sum w t^2, tau^2 = sum w), so the exact optimum costs O(nm log nm) instead of the
reference's O(n m^2) (exact.py). Mirroring A only moves its vertices to -a_i, so both
placements share the weights. The sums run in turning_kernels.pair_sweeps.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Sequence

import numpy as np

from .turning_function import Stacked, TurningFunction
from .turning_kernels import pair_sweeps


@dataclass
class Vertices:
    """The vertices of many polygons, padded to a common count, for the exact sweep.

    pos: (k, n) arc lengths in [0, 1), jump: (k, n) exterior angles, both 0 past a
    polygon's own count (a zero-weight event changes no sum); count: (k,); var: (k,)
    variance of phi; total: (k,) total turning.
    """

    pos: np.ndarray
    jump: np.ndarray
    count: np.ndarray
    var: np.ndarray
    total: np.ndarray

    @classmethod
    def of(cls, funcs: Sequence[TurningFunction]) -> "Vertices":
        st = Stacked.of(funcs)
        inside = np.arange(st.jumps.shape[1])[None, :] < st.count[:, None]
        return cls(np.where(inside, st.breaks[:, :-1], 0.0), st.jumps, st.count, st.moments()[1], st.total)

    def mirrored_pos(self) -> np.ndarray:
        """(k, n) vertex arc lengths of the mirrored polygons, up to a shift of the start:
        mirroring reverses the traversal (s -> -s) and keeps every exterior angle."""
        return (1.0 - self.pos) * (self.pos > 0.0)


def full_sweep(A: TurningFunction, B: TurningFunction) -> float:
    """Exact min over t of h for one pair at all its critical shifts (both must turn by the
    same total): turning_kernels.pair_sweeps on one pair."""
    VA, VB = Vertices.of([A]), Vertices.of([B])
    out = np.empty((1, 1, 1))
    pair_sweeps(VA.pos[None], VA.jump, VA.count, VB.pos, VB.jump, VB.count, VA.var[:, None] + VB.var[None, :], out)
    return float(out[0, 0, 0])

