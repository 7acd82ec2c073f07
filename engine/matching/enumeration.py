"""Exact search of the matching program by enumerating one garment's partitions.

Why: on the real designs (30 patches, 300 x 300 candidates) the LP bound is 5-8% below
the optimum and HiGHS's branch and cut is slow on the ~10^4 columns that reduced-cost
fixing keeps (on pants + leggings its presolve alone took 35 s on 7,000 columns, and its
heuristics found no cover at all in 2 s slices). The program has a structure HiGHS does
not see: a cover is a partition P_A of garment A's free patches, a partition P_B of B's
with as many segments, and a one-to-one assignment between them.

The bound (exact): with the LP's row duals y, every cover x costs exactly
S + rc . x (S = sum y, rc = cost - rows^T y >= 0, the LP reduced costs). Let
r_A(a) = min_b rc(a, b) over the allowed pairs of segment a; a cover whose reduced costs
sum to at most G then uses a partition P_A with sum_{a in P_A} r_A(a) <= G, and likewise
for B. Those partitions are few (10^2 to 10^3 on the real designs at G = the true gap,
for the garment with fewer), so for a level G:

1. enumerate every partition of one garment (the one with fewer) with sum r <= G: depth
   first on the lowest uncovered patch, segments in order of r (no estimate of what is
   left helps: the LP prices every garment's own cover at 0), dead ends memoised;
2. for each of them, the cheapest first, search the other garment's partition and the
   assignment together: depth first on the other garment's lowest uncovered patch, each
   step choosing a segment b and a still unassigned partner a, in the excess
   rc(a, b) - r(a) >= 0 (the partition's own bound already counts r(a)), pruned by each
   unassigned partner's cheapest pair that still fits;
3. the cheapest cover found with reduced-cost sum <= G is optimal, since every other cover
   sums to more than G; when there is none, S + G is a lower bound.

G grows (by at most GROWTH, see COUNT_GROWTH: about x3 partitions a level) from a
small first level up to the incumbent's reduced-cost sum, where
finding nothing better proves the incumbent optimal; each level reuses the bounds of the
one before. Measured (pants + leggings, after the LP): 5 levels, 0.2 M nodes, 1 s; the
last level costs more than all before it. Out of nodes, time or on cancel, the last
completed level's bound stands and solve.py goes on with HiGHS; with no cover found at
all, complete() (a HEURISTIC) pairs two cheap partitions. Tolerances: reduced costs are
clipped at 0 and pruning allows TOL (plus the clipped amount): "optimal" means within
1e-6, as HiGHS's.

Compiled (enumeration_kernels.py, numba): both depth-first searches visit ~10^6 nodes a
re-solve, and in Python each node cost 3-10 us (4-5 s a re-solve); compiled, 0.1-0.6 us.
The kernels are the Python recursions (_partitions_py, _cheapest_partner_py: the reference
in tests, and the fallback past MAX_COMPILED_PATCHES free patches, the int64 masks' limit,
or a cheapest_partner memo key past 63 bits) made iterative on explicit stacks in numpy
arrays, with the same steps in the same order and the same floating point operations, so
they find the same partitions, covers, sums and bounds bit for bit, and count the same
nodes (one per visited state, as _Budget.tick). One kernel call searches a whole level's
ranked partitions (partners_run: search()'s loop over them, with the root share bound),
returning to Python only for a better cover (on_better). The partitions() memo is a typed
dict (int64 -> float64) on _Oriented and persists across levels, as before. Budget: numba
reads neither the clock nor the cancel flag, so the kernels are resumable: each call runs
until its node count reaches a pause (CHUNK_NODES on, ~10 ms, and never past the first
multiple of CHECK_EVERY beyond the node limit, where _Budget.tick would raise), keeps its
stack in the caller's arrays, and _run looks at the node limit, deadline and cancel flag
between calls (raising _OutOfBudget at most a chunk later than the Python search did on
time or cancel, and at the same node on the node limit), then resumes it.
"""

from __future__ import annotations

import time
from dataclasses import dataclass, field
from itertools import chain
from typing import Any, Callable, Dict, List, Optional, Sequence, Tuple

import numpy as np
from scipy.optimize import linear_sum_assignment

from . import enumeration_kernels as _k
from .incumbent import _side_sets
from .program import Program, Relaxation

TOL = 1e-6  # absolute optimality tolerance, as HiGHS's in mip.py
GROWTH = 1.6  # largest factor between the reduced-cost gaps of two levels
# The partition count grows steeply with the gap (measured ~gap^4 to gap^6 on the real
# designs), so a fixed factor of 1.6 could make the last level ~10-16x dearer than the
# one that would just do: after two levels on the same garment the next gap is chosen so
# that the count grows by about COUNT_GROWTH (extrapolating that power law), never by a
# factor below MIN_GROWTH nor above GROWTH. Only the level sequence changes: each level
# is still exact.
COUNT_GROWTH = 3.0
MIN_GROWTH = 1.1
FIRST_GAP = 0.01  # first level's gap, relative to the LP bound (the real designs' is 5-8%)
# Depth-first nodes per call, both phases: ~2-6 s compiled (0.1-0.6 us a node; it was
# 25-60 s of Python at 2-5 us); the time share solve.py gives (ENUMERATION_SHARE) is what
# binds (4 M, before, stopped pants + leggings and the bundled pair at ~10 s of their 15 s
# share, a few levels short, in Python).
NODE_LIMIT = 12_000_000
SIDE_TRIAL_NODES = 20_000  # first node budget when trying which garment has fewer partitions
CHECK_EVERY = 1024  # nodes between looks at the clock and the cancel flag (Python searches;
# the compiled ones look every CHUNK_NODES, at the same multiples of CHECK_EVERY)
# The completion heuristic (complete): share of the time kept for it when there is no
# incumbent, partitions paired per segment count, nodes for each of its three searches.
COMPLETION_RESERVE = 0.2
COMPLETION_PAIRS = 3
COMPLETION_NODES = 100_000

Partition = Tuple[float, Tuple[int, ...]]  # (sum of r over its segments, local segment ids)


class _OutOfBudget(Exception):
    """Raised from deep in a search when nodes, time or the designer's patience run out."""


class _Budget:
    """Counts search nodes; raises _OutOfBudget past ``limit``, the deadline or on cancel."""

    def __init__(self, limit: int, deadline: float, cancel=None):
        self.limit, self.deadline, self.cancel = limit, deadline, cancel
        self.used = 0

    def tick(self) -> None:
        self.used += 1
        if self.used % CHECK_EVERY == 0 and (
                self.used > self.limit or time.perf_counter() > self.deadline
                or (self.cancel is not None and self.cancel.is_set())):
            raise _OutOfBudget

    def child(self, limit: int) -> "_Budget":
        """A budget of at most ``limit`` nodes drawn from this one (settle with ``spend``)."""
        return _Budget(min(limit, self.limit - self.used), self.deadline, self.cancel)

    def spend(self, child: "_Budget") -> None:
        self.used += child.used

    @property
    def stopped(self) -> bool:
        return time.perf_counter() > self.deadline or (self.cancel is not None and self.cancel.is_set())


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
class _Oriented:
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
    # Per segment of this garment: its pairs sorted by excess (built on first use, see _pairs_of).
    pairs: Dict[int, "_Pairs"] = field(default_factory=dict)
    # The compiled searches' lists (built on first use): _PatchLists of this garment's
    # segments by patch (partitions), _PairLists of every segment's pairs (cheapest_partner).
    patch_lists: Optional["_PatchLists"] = None
    pair_lists: Optional["_PairLists"] = None
    partner_memo: Any = None  # cheapest_partner's memo (typed dict), cleared by each search


def _orient(red: ReducedProgram, side: str) -> _Oriented:
    """The program seen from garment ``side``."""
    rc = red.rc if side == "A" else red.rc.T
    (m, n), (mo, no) = ((red.masks_a, red.n_a), (red.masks_b, red.n_b))[::1 if side == "A" else -1]
    bits_o = [_bits(x) for x in mo]
    return _Oriented(side, rc, rc.min(axis=1), m, [_bits(x) for x in m], n, mo, bits_o, no,
                     max((len(b) for b in bits_o), default=1))


def _partitions_py(o: _Oriented, gap: float, tol: float, budget: _Budget,
                   anytime: bool = False) -> List[Partition]:
    """partitions() in Python (the reference, and the search past MAX_COMPILED_PATCHES):
    every exact cover of this garment's patches by its segments with sum r <= gap + tol.

    Returns [(sum r, (local segment ids))]. Depth first on the lowest uncovered patch,
    segments in order of r. Raises _OutOfBudget, unless ``anytime``: then returns those
    found so far.
    """
    full = (1 << o.n) - 1
    usable = [i for i in range(len(o.masks)) if o.masks[i] and np.isfinite(o.r[i])]
    by_patch: List[List[Tuple[float, int, int]]] = [[] for _ in range(o.n)]
    for i in sorted(usable, key=lambda i: o.r[i]):
        for p in o.bits[i]:
            by_patch[p].append((float(o.r[i]), o.masks[i], i))
    limit = gap + tol
    out: List[Partition] = []
    chosen: List[int] = []
    tick = budget.tick
    # memo[cov]: a lower bound on the r-sum of any completion of ``cov`` (exact when one
    # was found). Dead ends recur along many paths and levels: pruned on the next visit.
    memo = o.memo

    def rec(cov: int, tot: float) -> float:
        """Emit every completion of ``cov`` within the limit; return a bound on its cost."""
        tick()
        if cov == full:
            out.append((tot, tuple(chosen)))
            return 0.0
        if memo.get(cov, -np.inf) > limit - tot:
            return memo[cov]
        free = ~cov & full
        p = (free & -free).bit_length() - 1
        low = np.inf
        for ri, m, i in by_patch[p]:
            if tot + ri > limit:
                low = min(low, ri)  # sorted: every later segment costs at least this
                break
            if m & cov:
                continue
            chosen.append(i)
            low = min(low, ri + rec(cov | m, tot + ri))
            chosen.pop()
        memo[cov] = low
        return low

    try:
        rec(0, 0.0)
    except _OutOfBudget:
        if not anytime:
            raise
    return out


@dataclass
class _Pairs:
    """One segment a's pairs with the other garment, by excess e = rc(a, b) - r(a).

    by_patch: per patch p of the other garment, [(e, mask of b, b)] over the b holding p,
    cheapest first; cheapest: [(e, mask of b)] over all b, cheapest first.
    """

    by_patch: List[List[Tuple[float, int, int]]]
    cheapest: List[Tuple[float, int]]
    # (n_o,): per patch p of the other garment, min over the b holding p of e / |b|
    # (inf where none): a partition's excess is at least the sum over p of the least
    # share among its segments (each pair's excess spread evenly over b's patches).
    share: np.ndarray


def _pairs_of(o: _Oriented, a: int) -> _Pairs:
    """Segment a's _Pairs, cached on ``o`` (a partition search touches a few hundred); the
    Python search's (the compiled one reads _pair_lists, the same lists as arrays)."""
    got = o.pairs.get(a)
    if got is None:
        e = o.rc[a] - o.r[a]
        order = [int(j) for j in np.argsort(e, kind="stable") if np.isfinite(e[j])]
        by_patch: List[List[Tuple[float, int, int]]] = [[] for _ in range(o.n_o)]
        share = np.full(o.n_o, np.inf)
        for b in order:
            item = (float(e[b]), o.masks_o[b], b)
            if o.bits_o[b]:
                each = float(e[b]) / len(o.bits_o[b])
            for p in o.bits_o[b]:
                by_patch[p].append(item)
                if each < share[p]:
                    share[p] = each
        got = o.pairs[a] = _Pairs(by_patch, [(float(e[b]), o.masks_o[b]) for b in order], share)
    return got


def _cheapest_partner_py(o: _Oriented, part: Sequence[int], base: float, limit: float, tol: float,
                         budget: _Budget, anytime: bool = False
                         ) -> Tuple[Optional[Tuple[float, List[Tuple[int, int]]]], float]:
    """cheapest_partner() in Python (the reference, and the search past MAX_COMPILED_PATCHES
    or a memo key past 63 bits): the other garment's cheapest partition with its assignment to ``part``.

    part: k segments of this garment, base = sum of their r. Returns (found, bound):
    found = (reduced-cost sum, [(this, other)]) of the cheapest cover using exactly
    ``part`` on this side with sum <= limit + tol, or None; bound = a lower bound on the
    reduced-cost sum of every cover using ``part`` (kept across levels: a partition whose
    bound exceeds the next level's limit is not searched again).

    Depth first on the other garment's lowest uncovered patch, each step a segment b
    holding it and an unassigned partner a, in the excess e = rc(a, b) - r(a) >= 0 (base
    counts r(a)). Before any search, the per-patch share bound (_Pairs.share) may prune
    the whole partition. Bound on what is left: each unassigned partner takes at least its
    cheapest pair that still fits (a per-patch share bound at every node as well cost
    more time than it saved), and a step giving partner i a pair of excess e is pruned
    when e plus the other partners' cheapest fitting pairs exceeds the limit (measured on
    pants + leggings, both: 1.43 M -> 0.86 M second-stage nodes). States (uncovered patches, unassigned partners) reached again by another
    assignment are cut by a memo of their bound. Raises _OutOfBudget, unless
    ``anytime``: then the best cover found so far is returned.
    """
    k = len(part)
    lists = [_pairs_of(o, a) for a in part]
    # Root bound (see _Pairs.share): prunes a partition before any search.
    root = float(np.min([x.share for x in lists], axis=0).sum()) if lists else 0.0
    if base + root > limit + tol:
        return None, base + root
    by_patch = [x.by_patch for x in lists]
    cheapest = [x.cheapest for x in lists]
    n_o = o.n_o
    largest = o.largest_o
    full, all_used = (1 << n_o) - 1, (1 << k) - 1
    best: List = [limit - base + tol, None]  # best excess sum (the pruning limit) and its pairs
    pairs: List[Tuple[int, int]] = []
    memo: Dict[int, float] = {}  # (uncovered, unassigned) -> bound on the excess to complete
    tick = budget.tick

    def rec(cov: int, used: int, t: float, unused: int) -> float:
        """Search the completions of this state; return a bound on their excess."""
        tick()
        if cov == full:
            if used != all_used:
                return np.inf
            if t <= best[0]:
                best[0], best[1] = t, list(pairs)
            return 0.0
        key = cov | (used << n_o)
        known = memo.get(key)
        lim = best[0] - t
        if known is not None and known > lim:
            return known
        n_free = (~cov & full).bit_count()
        if n_free < unused or n_free > unused * largest:  # each unassigned partner takes 1..largest patches
            memo[key] = np.inf
            return np.inf
        need = 0.0
        own = [0.0] * k  # each unassigned partner's cheapest pair that still fits
        for i in range(k):
            if not used >> i & 1:
                for e, m in cheapest[i]:
                    if not m & cov:
                        need += e
                        own[i] = e
                        break
                else:
                    need = np.inf
                if need > lim:
                    memo[key] = need
                    return need
        free = ~cov & full
        p = (free & -free).bit_length() - 1
        low = np.inf
        for i in range(k):
            bit = 1 << i
            if used & bit:
                continue
            # The other unassigned partners still need at least this once i takes a pair
            # (cov only grows, so their cheapest pair that fits only gets dearer).
            others = need - own[i]
            for e, m, b in by_patch[i][p]:
                if e + others > lim:
                    if e + others < low:
                        low = e + others  # sorted: every later pair of this partner costs at least this
                    break
                if m & cov:
                    continue
                pairs.append((i, b))
                sub = e + rec(cov | m, used | bit, t + e, unused - 1)
                pairs.pop()
                if sub < low:
                    low = sub
                lim = best[0] - t
        low = max(low, need)
        memo[key] = low
        return low

    try:
        low = rec(0, 0, 0.0, k)
    except _OutOfBudget:
        if not anytime:
            raise
        low = -np.inf
    low = max(low, root)
    if best[1] is None:
        return None, base + low
    return (base + best[0], [(int(part[i]), int(b)) for i, b in best[1]]), base + low


# ---- The compiled searches (enumeration_kernels.py) -----------------------------------
# Same steps, order and arithmetic as _partitions_py and _cheapest_partner_py, so the same
# results bit for bit; they run in chunks of nodes and the budget is looked at between
# chunks (see _run).

MAX_COMPILED_PATCHES = 62  # int64 masks: a garment with more free patches is searched in Python
MAX_KEY_BITS = 63  # cheapest_partner's memo key cov | used << n_o must fit in an int64
CHUNK_NODES = 64 * CHECK_EVERY  # nodes a kernel runs between two looks at the clock (~10 ms)
OUT_ROWS = 4096  # partitions a kernel call buffers before handing them over
USE_KERNELS = True  # False: the Python searches everywhere (tests compare both)


def _typed_memo(memo):
    """``memo`` as the typed dict the compiled search needs (the same object if it is one)."""
    if not isinstance(memo, dict):
        return memo
    if not memo:
        return _k.new_memo()
    return _k.memo_from_arrays(np.fromiter(memo.keys(), np.int64, len(memo)),
                               np.fromiter(memo.values(), np.float64, len(memo)))


def _pause_at(budget: _Budget) -> int:
    """The node count at which the next kernel call pauses: a multiple of CHECK_EVERY, at
    most CHUNK_NODES on, and never past the one where _Budget.tick would find the node
    limit exceeded (so that node limits stop the search exactly where Python's does)."""
    u = budget.used
    over = (max(int(budget.limit), u) // CHECK_EVERY + 1) * CHECK_EVERY
    return min(over, (u // CHECK_EVERY + CHUNK_NODES // CHECK_EVERY) * CHECK_EVERY)


def _run(kernel, args: tuple, ist: np.ndarray, budget: _Budget, drain=None, found=None) -> None:
    """Runs ``kernel(*args)`` (its state in args, ``ist`` among them) to the end in chunks.

    Between chunks, as _Budget.tick at a multiple of CHECK_EVERY: raises _OutOfBudget past
    the node limit, the deadline or on cancel. ``drain`` takes a full output buffer,
    ``found`` a better cover (partners_run). budget.used follows the kernel's count.
    """
    ist[_k.PAUSE_AT] = _pause_at(budget)
    while True:
        ist[_k.USED] = budget.used
        status = kernel(*args)
        budget.used = int(ist[_k.USED])
        if status == _k.DONE or status == _k.STOP:
            return
        if status == _k.FULL:
            drain()  # and on to the same pause
        elif status == _k.FOUND:
            found()
        elif (budget.used > budget.limit or time.perf_counter() > budget.deadline
              or (budget.cancel is not None and budget.cancel.is_set())):
            raise _OutOfBudget
        else:
            ist[_k.PAUSE_AT] = _pause_at(budget)


@dataclass
class _PatchLists:
    """partitions()'s by_patch lists as CSR arrays: by patch p, (r, mask, local id) of the
    usable segments holding p in order of r at r[off[p]:off[p + 1]] etc."""

    off: np.ndarray
    r: np.ndarray
    mask: np.ndarray
    seg: np.ndarray


def _patch_lists(o: _Oriented) -> _PatchLists:
    got = o.patch_lists
    if got is None:
        r = np.asarray(o.r, dtype=np.float64)
        masks = np.array(o.masks, dtype=np.int64).reshape(-1)
        usable = np.array([i for i in range(len(o.masks)) if o.masks[i] and np.isfinite(o.r[i])], dtype=np.int64)
        order = usable[np.argsort(r[usable], kind="stable")]  # as sorted(usable, key=r): stable
        rank, p = np.nonzero((masks[order][:, None] >> np.arange(o.n)) & 1)
        by = np.lexsort((rank, p))  # by patch, each in order of r
        seg = order[rank[by]]
        off = np.zeros(o.n + 1, dtype=np.int64)
        np.cumsum(np.bincount(p, minlength=o.n), out=off[1:])
        got = o.patch_lists = _PatchLists(off, np.ascontiguousarray(r[seg]), masks[seg], seg)
    return got


@dataclass
class _PairLists:
    """Every segment's _Pairs as CSR arrays. For segment a and patch p of the other
    garment, (e, mask, b) of a's pairs holding p, cheapest first (as _Pairs.by_patch), at
    e[off[a n_o + p]:off[a n_o + p + 1]] etc.; all of a's pairs, cheapest first (as
    _Pairs.cheapest), at ch_e[ch_off[a]:ch_off[a + 1]]; share: (segments, n_o) as _Pairs.share."""

    off: np.ndarray
    e: np.ndarray
    mask: np.ndarray
    b: np.ndarray
    ch_off: np.ndarray
    ch_e: np.ndarray
    ch_mask: np.ndarray
    share: np.ndarray


def _popcounts(masks: np.ndarray) -> np.ndarray:
    """Set bits of each mask."""
    return np.array([bin(int(m)).count("1") for m in masks], dtype=np.int64)


def _pair_lists(o: _Oriented) -> _PairLists:
    """The _PairLists of all segments at once (vectorised _pairs_of), cached on ``o``."""
    got = o.pair_lists
    if got is None:
        s, n_o = o.rc.shape[0], o.n_o
        e = o.rc - o.r[:, None]  # as _pairs_of, row by row
        a, b = np.nonzero(np.isfinite(e))
        ev = e[a, b]
        order = np.lexsort((b, ev, a))  # by segment, then e, ties by b: _pairs_of's stable argsort
        a, b, ev = a[order], b[order], ev[order]
        masks_o = np.array(o.masks_o, dtype=np.int64).reshape(-1)
        ch_off = np.zeros(s + 1, dtype=np.int64)
        np.cumsum(np.bincount(a, minlength=s), out=ch_off[1:])
        size = int(np.bincount(b, minlength=len(masks_o)) @ _popcounts(masks_o)) if len(b) else 0
        off = np.empty(s * n_o + 1, dtype=np.int64)
        out_e, out_m, out_b = np.empty(size), np.empty(size, dtype=np.int64), np.empty(size, dtype=np.int64)
        share = np.full((s, n_o), np.inf)
        _k.pair_lists_fill(a.astype(np.int64), b.astype(np.int64), np.ascontiguousarray(ev), masks_o, n_o, s,
                           off, out_e, out_m, out_b, share)
        got = o.pair_lists = _PairLists(off, out_e, out_m, out_b, ch_off, np.ascontiguousarray(ev), masks_o[b],
                                        share)
    return got


def partitions(o: _Oriented, gap: float, tol: float, budget: _Budget, anytime: bool = False) -> List[Partition]:
    """Every exact cover of this garment's patches by its segments with sum r <= gap + tol.

    Returns [(sum r, (local segment ids))]. Depth first on the lowest uncovered patch,
    segments in order of r, dead ends memoised in ``o.memo`` (valid at every level).
    Raises _OutOfBudget, unless ``anytime``: then returns those found so far. Compiled
    (enumeration_kernels.partitions_run) up to MAX_COMPILED_PATCHES patches, else
    _partitions_py; the same results and node counts.
    """
    if not USE_KERNELS or o.n > MAX_COMPILED_PATCHES:
        if not isinstance(o.memo, dict):  # the compiled search's typed dict
            keys, values = _k.memo_to_arrays(o.memo)
            o.memo = dict(zip(keys.tolist(), values.tolist()))
        return _partitions_py(o, gap, tol, budget, anytime)
    lists = _patch_lists(o)
    o.memo = _typed_memo(o.memo)
    n = o.n
    fi = np.empty((n + 2, 3), dtype=np.int64)
    ff = np.empty((n + 2, 2))
    chosen = np.empty(n + 1, dtype=np.int64)
    out_tot = np.empty(OUT_ROWS)
    out_seg = np.empty(OUT_ROWS * max(n, 1) // 2 + n, dtype=np.int64)
    out_end = np.empty(OUT_ROWS, dtype=np.int64)
    ist = np.zeros(_k.IST_SIZE, dtype=np.int64)
    ist[_k.MODE], ist[_k.USED] = -1, budget.used
    fst = np.zeros(_k.FST_SIZE)
    out: List[Partition] = []

    def drain() -> None:
        c = int(ist[_k.COUNT])
        if c:
            ends = out_end[:c].tolist()
            segs = out_seg[:ends[-1]].tolist()
            parts = map(tuple, map(segs.__getitem__, map(slice, [0] + ends[:-1], ends)))
            out.extend(zip(out_tot[:c].tolist(), parts))
            ist[_k.COUNT] = 0

    args = (lists.off, lists.r, lists.mask, lists.seg, (1 << n) - 1, float(gap + tol), o.memo, fi, ff, chosen,
            out_tot, out_seg, out_end, ist, fst)
    try:
        _run(_k.partitions_run, args, ist, budget, drain)
    except _OutOfBudget:
        if not anytime:
            raise
    drain()
    return out


class _Partners:
    """The compiled search of a list of partitions' cheapest partners (partners_run): the
    ranked loop of one level in search(), or one partition for cheapest_partner().

    parts: [(r-sum, partition)] sorted; bounds: each one's ranking bound (at least its
    r-sum); they are searched in order of (bound, r-sum, partition), as search()'s
    sorted ranking. gap: the level; best_rc: the best cover's reduced-cost sum so far.
    """

    def __init__(self, o: _Oriented, parts: Sequence[Partition], bounds: Sequence[float], gap: float,
                 tol: float, best_rc: float):
        self.o, self.parts = o, parts
        nq = len(parts)
        bases_, parts_ = zip(*parts) if nq else ((), ())
        bases = np.array(bases_, dtype=np.float64)
        bounds = np.array(bounds, dtype=np.float64)
        # parts is sorted: a stable sort by (bound, r-sum) orders ties by partition.
        self.order = np.lexsort((bases, bounds))
        lens = np.fromiter(map(len, parts_), dtype=np.int64, count=nq)
        off = np.zeros(nq + 1, dtype=np.int64)
        np.cumsum(lens, out=off[1:])
        flat = np.fromiter(chain.from_iterable(parts_), dtype=np.int64, count=int(off[-1]))
        k = max(1, int(lens.max(initial=1)))
        lists = _pair_lists(o)
        if o.partner_memo is None:
            o.partner_memo = _k.new_memo()
        self.lows = np.empty(nq)
        self.best = np.empty((k, 2), dtype=np.int64)
        self.ist = np.zeros(_k.IST_SIZE, dtype=np.int64)
        self.fst = np.zeros(_k.FST_SIZE)
        self.fst[_k.BEST_RC] = best_rc
        self.args = (self.order, off, flat, bases, bounds, self.lows, float(gap), float(tol), lists.share,
                     np.empty(max(1, o.n_o)), lists.off, lists.e, lists.mask, lists.b, lists.ch_off, lists.ch_e,
                     lists.ch_mask, o.n_o, (1 << o.n_o) - 1, o.largest_o, o.partner_memo,
                     np.empty((k + 2, _k.C_NI), dtype=np.int64), np.empty((k + 2, _k.C_NF)),
                     np.empty((k + 2, k)), np.empty((k + 2, k), dtype=np.int64),
                     np.empty((k + 2, 2), dtype=np.int64), self.best, self.ist, self.fst)

    @staticmethod
    def fits(o: _Oriented, k: int) -> bool:
        """Whether the compiled search can take partitions of up to k segments on ``o``."""
        return USE_KERNELS and o.n_o <= MAX_COMPILED_PATCHES and o.n_o + k <= MAX_KEY_BITS

    def pairs(self, q: int) -> List[Tuple[int, int]]:
        """The pairs of the cover in ``best`` (the q-th partition searched's), as (this, other)."""
        part = self.parts[self.order[q]][1]
        return [(int(part[i]), int(b)) for i, b in self.best[:len(part)].tolist()]

    def run(self, budget: _Budget, on_found: Callable[[float, int], None]) -> None:
        """Searches from the current partition on; on_found(value, q) on each better cover."""
        def found() -> None:
            value = float(self.fst[_k.VALUE])
            on_found(value, int(self.ist[_k.Q]) - 1)
            self.fst[_k.BEST_RC] = value
        _run(_k.partners_run, self.args, self.ist, budget, found=found)

    def done(self) -> List[Tuple[Tuple[int, ...], float]]:
        """(partition, bound as cheapest_partner's) of those searched to the end, in order."""
        parts, n = self.parts, int(self.ist[_k.Q])
        return [(parts[c][1], low) for c, low in zip(self.order[:n].tolist(), self.lows[:n].tolist())]


def cheapest_partner(o: _Oriented, part: Sequence[int], base: float, limit: float, tol: float, budget: _Budget,
                     anytime: bool = False) -> Tuple[Optional[Tuple[float, List[Tuple[int, int]]]], float]:
    """The other garment's cheapest partition with its assignment to ``part``.

    part: k segments of this garment, base = sum of their r. Returns (found, bound):
    found = (reduced-cost sum, [(this, other)]) of the cheapest cover using exactly
    ``part`` on this side with sum <= limit + tol, or None; bound = a lower bound on the
    reduced-cost sum of every cover using ``part`` (kept across levels). The search is
    _cheapest_partner_py's (see there), compiled (enumeration_kernels.partner_run) when
    the other garment has at most MAX_COMPILED_PATCHES patches and the memo key fits in
    MAX_KEY_BITS; the same results and node counts. Raises _OutOfBudget, unless
    ``anytime``: then the best cover found so far is returned, with the root share bound
    (-inf from the search, as _cheapest_partner_py's).
    """
    part = tuple(part)
    if not _Partners.fits(o, len(part)):
        return _cheapest_partner_py(o, part, base, limit, tol, budget, anytime)
    search = _Partners(o, [(base, part)], [-np.inf], limit, tol, np.inf)
    got: List = []
    try:
        search.run(budget, lambda value, q: got.append((value, search.pairs(q))))
    except _OutOfBudget:
        if not anytime:
            raise
        fst = search.fst
        if search.ist[_k.COUNT]:
            got.append((base + float(fst[_k.BEST]), search.pairs(0)))
        # The search stopped within its partner search (the only place it pauses): its bound
        # is -inf and the root bound's stands.
        return (got[0] if got else None), base + float(fst[_k.ROOT])
    return (got[0] if got else None), search.done()[0][1]


def _fewer_partitions(sides: Dict[str, _Oriented], gap: float, tol: float, budget: _Budget,
                      prefer: Optional[str], retry: bool) -> Tuple[_Oriented, List[Partition], bool]:
    """The garment with fewer partitions at this gap, its partitions (sorted by r), and
    whether the other garment's enumeration completed too.

    prefer: the garment chosen at the previous level, enumerated first; the other is then
    tried with half the nodes that took (at least SIDE_TRIAL_NODES), unless it failed at
    the previous level (``retry`` false) and this one was cheap. Without one, both
    are tried with node budgets growing by 4 until one completes (the other may explode:
    on skirt + leggings A has 1.6 million where B has 1,300). Raises _OutOfBudget.
    """
    if prefer is not None:
        first = budget.child(budget.limit)
        try:
            mine = partitions(sides[prefer], gap, tol, first)
        finally:
            budget.spend(first)
        other = "B" if prefer == "A" else "A"
        if retry or first.used > 2 * SIDE_TRIAL_NODES:
            # A garment that failed at the previous level rarely becomes the cheaper one:
            # a smaller trial (measured: 0.9 M of 4 M nodes went to such trials on pants).
            child = budget.child(max(SIDE_TRIAL_NODES, first.used // (2 if retry else 8)))
            try:
                theirs = partitions(sides[other], gap, tol, child)
            except _OutOfBudget:
                theirs = None
            budget.spend(child)
            if budget.stopped:
                raise _OutOfBudget
            if theirs is not None:
                if len(theirs) < len(mine):
                    return sides[other], sorted(theirs), True
                return sides[prefer], sorted(mine), True
        return sides[prefer], sorted(mine), False
    trial = SIDE_TRIAL_NODES
    while True:
        done = {}
        for side in ("A", "B"):
            child = budget.child(trial)
            try:
                done[side] = partitions(sides[side], gap, tol, child)
            except _OutOfBudget:
                pass
            budget.spend(child)
        if done:
            side = min(done, key=lambda s: len(done[s]))
            return sides[side], sorted(done[side]), len(done) == 2
        if budget.used >= budget.limit or budget.stopped:
            raise _OutOfBudget
        trial *= 4


@dataclass
class EnumerationResult:
    status: str  # "optimal", "infeasible", "bounded" (out of budget) or "cancelled"
    chosen: Optional[np.ndarray]  # column indices of the best cover known (the incumbent if none better)
    bound: float  # lower bound on the cost (without the fixed pairs), -inf if none proven
    levels: int  # levels completed
    nodes: int


def _columns(red: ReducedProgram, side: str, pairs: List[Tuple[int, int]]) -> np.ndarray:
    cols = [red.col[i, j] if side == "A" else red.col[j, i] for i, j in pairs]
    return np.array(sorted(int(c) for c in cols), dtype=np.int64)


def _cheapest_by_count(parts: List[Partition], n: int) -> Dict[int, List[Partition]]:
    """The n cheapest partitions of each segment count."""
    out: Dict[int, List[Partition]] = {}
    for base, part in sorted(parts):
        got = out.setdefault(len(part), [])
        if len(got) < n:
            got.append((base, part))
    return out


def complete(sides: Dict[str, _Oriented], side: str, parts: List[Partition], gap: float, tol: float,
             budget: _Budget) -> Optional[Tuple[float, List[Tuple[int, int]]]]:
    """HEURISTIC (never a proof): a cover made of two cheap partitions with as many segments.

    ``parts``: the partitions of garment ``side`` found at the last completed level. The
    other garment's partitions are listed at the same gap (then at any cost) within the
    budget; for each segment count both have, the COMPLETION_PAIRS cheapest of each are
    matched one to one at least reduced cost (Hungarian), and the best cover's partner
    side is then improved by cheapest_partner within what is left of the budget. Used
    when the levels found no cover at all (the synthetic instances, where HiGHS's
    restricted programs found none either). Returns (reduced-cost sum, pairs as
    (segment of ``side``, segment of the other)) or None.
    """
    o = sides[side]
    other = sides["B" if side == "A" else "A"]
    mine = _cheapest_by_count(parts, COMPLETION_PAIRS)
    best = None
    for other_gap in (gap, np.inf):
        child = budget.child(COMPLETION_NODES)
        theirs = _cheapest_by_count(partitions(other, other_gap, tol, child, anytime=True), COMPLETION_PAIRS)
        budget.spend(child)
        for k in set(mine) & set(theirs):
            for base, part in mine[k]:
                for _, their in theirs[k]:
                    sub = o.rc[np.ix_(part, their)]
                    rows, cols = linear_sum_assignment(np.where(np.isfinite(sub), sub, 1e18))
                    value = float(sub[rows, cols].sum())
                    if np.isfinite(value) and (best is None or value < best[0]):
                        best = (value, [(int(part[i]), int(their[j])) for i, j in zip(rows, cols)], base, part)
        if best is not None:
            break
    if best is None:
        return None
    value, pairs, base, part = best
    child = budget.child(COMPLETION_NODES)
    found, _ = cheapest_partner(o, part, base, value, tol, child, anytime=True)
    budget.spend(child)
    if found is not None and found[0] < value:
        return found
    return value, pairs


def _growth(counts: List[Tuple[str, float, int]]) -> float:
    """The factor to the next level's gap (see COUNT_GROWTH) from the levels so far."""
    if len(counts) < 2:
        return GROWTH
    (s0, g0, n0), (s1, g1, n1) = counts[-2:]
    if s0 != s1 or n0 < 1 or n1 <= n0 or g1 <= g0:
        return GROWTH
    power = np.log(n1 / n0) / np.log(g1 / g0)
    return float(min(GROWTH, max(MIN_GROWTH, COUNT_GROWTH ** (1.0 / power))))


def search(prog: Program, lp: Relaxation, incumbent: Optional[np.ndarray], deadline: float, cancel=None,
           on_better: Optional[Callable[[np.ndarray, float], None]] = None,
           on_bound: Optional[Callable[[float], None]] = None, node_limit: int = NODE_LIMIT) -> EnumerationResult:
    """Prove ``incumbent`` (column indices, or None) optimal or find the optimum; see module doc.

    on_better(chosen, cost) on each better cover; on_bound(bound) after each level.
    Costs are without the fixed pairs' (as prog.cost). Without an incumbent the levels
    stop COMPLETION_RESERVE of the time early, for the completion heuristic (complete)
    if they found no cover.
    """
    red = reduced_program(prog, lp)
    start = time.perf_counter()
    best = None if incumbent is None else np.asarray(incumbent, dtype=np.int64)
    reserve = COMPLETION_RESERVE * max(0.0, deadline - start) if best is None else 0.0
    budget = _Budget(node_limit, deadline - reserve, cancel)
    sides = {s: _orient(red, s) for s in ("A", "B")}
    finite = red.rc[np.isfinite(red.rc)]
    # No cover has a larger reduced-cost sum: a level this wide that finds nothing proves infeasibility.
    cap = min(red.n_a, red.n_b) * float(finite.max(initial=0.0)) + red.tol
    if best is None:
        best_rc = np.inf
    else:
        best_rc = float(red.rc[np.isin(red.col, best)].sum())
    top = min(cap, best_rc)
    gap = min(top, max(FIRST_GAP * abs(red.S), 1e-3))
    proven = -np.inf  # every cover's reduced-cost sum exceeds this
    known: Dict[Tuple[str, Tuple[int, ...]], float] = {}  # partition -> bound on its covers' sum
    prefer: Optional[str] = None  # the garment enumerated at the previous level
    retry = True  # the other garment's enumeration completed at the previous level
    last = None  # (garment, partitions) of the last completed level
    levels = 0
    counts: List[Tuple[str, float, int]] = []  # (garment, gap, partitions) per completed level

    def result(status: str) -> EnumerationResult:
        chosen = None if status == "infeasible" else best
        if status == "optimal":
            return EnumerationResult(status, best, float(prog.cost[best].sum()), levels, budget.used)
        if status == "infeasible":
            return EnumerationResult(status, None, np.inf, levels, budget.used)
        return EnumerationResult(status, chosen, bound(), levels, budget.used)

    def better(value: float, o: _Oriented, pairs: List[Tuple[int, int]]) -> None:
        nonlocal best, best_rc
        best_rc, best = value, _columns(red, o.side, pairs)
        if on_better is not None:
            on_better(best, float(prog.cost[best].sum()))

    def bound() -> float:
        return red.S + proven - red.tol if np.isfinite(proven) else -np.inf

    while True:
        try:
            o, parts, retry = _fewer_partitions(sides, gap, red.tol, budget, prefer, retry)
            prefer = o.side
            # Most promising first: by the best bound known on the partition's covers (an
            # earlier level's search, else its own r-sum), so that a good cover lowers the
            # limit for the rest early.
            if _Partners.fits(o, max((len(part) for _, part in parts), default=0)):
                # The loop below, compiled (one kernel call for the whole level).
                # (as max(base, known) and max(known, low) below, inlined: 10^5 partitions)
                side, look = o.side, known.get
                level = _Partners(o, parts, [v if (v := look((side, part), base)) > base else base
                                             for base, part in parts], gap, red.tol, best_rc)
                try:
                    level.run(budget, lambda value, q: better(value, o, level.pairs(q)))
                finally:
                    for part, low in level.done():
                        key = (side, part)
                        old = look(key, -np.inf)
                        known[key] = low if low > old else old
            else:
                ranked = sorted((max(base, known.get((o.side, part), base)), base, part) for base, part in parts)
                for low_bound, base, part in ranked:
                    limit = min(gap, best_rc)
                    if low_bound > limit + red.tol:
                        break  # sorted: no later partition can do better
                    found, low = cheapest_partner(o, part, base, limit, red.tol, budget)
                    known[(o.side, part)] = max(known.get((o.side, part), -np.inf), low)
                    if found is not None and found[0] < best_rc - 1e-12:
                        better(found[0], o, found[1])
        except _OutOfBudget:
            if cancel is not None and cancel.is_set():
                return result("cancelled")
            if best is None and last is not None:
                extra = _Budget(3 * COMPLETION_NODES, deadline, cancel)
                found = complete(sides, last[0].side, last[1], proven, red.tol, extra)
                budget.used += extra.used
                if found is not None:
                    better(found[0], last[0], found[1])
            return result("bounded")
        levels += 1
        last = (o, parts)
        counts.append((o.side, gap, len(parts)))
        if best is not None and best_rc <= gap + red.tol:
            return result("optimal")
        proven = gap
        if on_bound is not None:
            on_bound(bound())
        if gap >= cap:
            return result("infeasible")
        gap = min(top, gap * _growth(counts))
