"""The matching program by segment, in LP reduced costs: what the enumeration searches.

With the LP's row duals y, every cover x costs exactly S + rc . x (S = sum y,
rc = cost - rows^T y >= 0), so the enumeration works on rc by segment pair and on each
segment's patches as a bitmask (covering is then a few integer operations a step).
Oriented is the same program seen from the garment whose partitions are enumerated.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import TYPE_CHECKING, Any, Dict, List, Optional, Tuple

import numpy as np

from .incumbent import _side_sets
from .program import Program, Relaxation

if TYPE_CHECKING:  # built and cached on Oriented by the searches, which import this module
    from .compiled import PairLists, PatchLists
    from .python_search import Pairs

TOL = 1e-6  # absolute optimality tolerance, as HiGHS's in mip.py

Partition = Tuple[float, Tuple[int, ...]]  # (sum of r over its segments, local segment ids)


@dataclass
class ReducedProgram:
    """The program by segment, in LP reduced costs.

    S: sum of the LP row duals (every cover costs S + its reduced costs); rc: (sa, sb)
    reduced cost of the pair (local A segment i, local B segment j), clipped at 0, inf
    where that pair is no column; col: (sa, sb) its column index, -1 where none;
    masks_a, masks_b: per local segment, the bitmask of its free patches (cover rows of
    its garment, numbered from 0); n_a, n_b: free patches per garment; tol: pruning slack.
    """

    S: float
    rc: np.ndarray
    col: np.ndarray
    masks_a: List[int]
    masks_b: List[int]
    n_a: int
    n_b: int
    tol: float
    seg_a: Optional[np.ndarray] = None  # (sa,) segment id of each local A segment
    seg_b: Optional[np.ndarray] = None
    cost: Optional[np.ndarray] = None  # (sa, sb) cost of each pair, nan where no column
    free_a: Optional[np.ndarray] = None  # the programs' free patches (cover rows)
    free_b: Optional[np.ndarray] = None


def reduced_program(prog: Program, lp: Relaxation) -> ReducedProgram:
    """The reduced-cost view of ``prog`` under the LP's duals."""
    seg_a, ia = np.unique(prog.pair_a, return_inverse=True)
    seg_b, ib = np.unique(prog.pair_b, return_inverse=True)
    rc = np.full((len(seg_a), len(seg_b)), np.inf)
    rc[ia, ib] = np.maximum(lp.reduced, 0.0)
    col = np.full(rc.shape, -1, dtype=np.int64)
    col[ia, ib] = np.arange(prog.n_columns)
    sets_a, sets_b = _side_sets(prog, "A"), _side_sets(prog, "B")
    masks_a = [sum(1 << p for p in sets_a[int(s)]) for s in seg_a]
    masks_b = [sum(1 << p for p in sets_b[int(s)]) for s in seg_b]
    n_a, n_b = len(prog.free_a), len(prog.free_b)
    # Clipping negative reduced costs (LP tolerance) raises each pair's by at most this much.
    clipped = max(0.0, -float(lp.reduced.min(initial=0.0)))
    cost = np.full(rc.shape, np.nan)
    cost[ia, ib] = prog.cost
    return ReducedProgram(float(lp.dual), rc, col, masks_a, masks_b, n_a, n_b, TOL + min(n_a, n_b) * clipped,
                          seg_a, seg_b, cost, np.asarray(prog.free_a).copy(), np.asarray(prog.free_b).copy())


def _bits(mask: int) -> List[int]:
    out, p = [], 0
    while mask:
        if mask & 1:
            out.append(p)
        mask >>= 1
        p += 1
    return out


@dataclass
class Oriented:
    """The program seen from the garment whose partitions are enumerated ("this").

    rc: (s_this, s_other) reduced costs; r: (s_this,) = rc.min(1); masks/bits/n: per
    garment, the segments' patch bitmasks and patch lists and the free patch count.

    No bound on the patches left to cover is used: the LP duals already price them at 0
    (the LP optimum covers both garments fractionally with reduced cost 0), so the only
    pruning is the reduced-cost sum so far.
    """

    side: str
    rc: np.ndarray
    r: np.ndarray
    masks: List[int]
    bits: List[List[int]]
    n: int
    masks_o: List[int]
    bits_o: List[List[int]]
    n_o: int
    largest_o: int  # patches in the other garment's largest segment
    # partitions()'s bounds on completing a set of covered patches: valid at every level.
    # A numba typed dict (int64 -> float64) once the compiled search used it, else a dict.
    memo: Any = field(default_factory=dict)
    # Per segment of this garment: its pairs sorted by excess (built on first use by
    # python_search.pairs_of).
    pairs: Dict[int, "Pairs"] = field(default_factory=dict)
    # The compiled searches' lists (built on first use): PatchLists of this garment's
    # segments by patch (partitions), PairLists of every segment's pairs (cheapest_partner).
    patch_lists: Optional["PatchLists"] = None
    pair_lists: Optional["PairLists"] = None
    partner_memo: Any = None  # cheapest_partner's memo (typed dict), cleared by each search


def orient(red: ReducedProgram, side: str) -> Oriented:
    """The program seen from garment ``side``."""
    rc = red.rc if side == "A" else red.rc.T
    (m, n), (mo, no) = ((red.masks_a, red.n_a), (red.masks_b, red.n_b))[::1 if side == "A" else -1]
    bits_o = [_bits(x) for x in mo]
    return Oriented(side, rc, rc.min(axis=1), m, [_bits(x) for x in m], n, mo, bits_o, no,
                    max((len(b) for b in bits_o), default=1))

