"""Exact search of the matching program by enumerating one garment's partitions.

Why: on the real designs (30 patches, 300 x 300 candidates) the LP bound is 5-8% below
the optimum and HiGHS's branch and cut is slow on the ~10^4 columns that reduced-cost
fixing keeps. The program has a structure HiGHS does not see: a cover is a partition P_A
of garment A's free patches, a partition P_B of B's with as many segments, and a
one-to-one assignment between them.

The bound (exact, reduced.py): every cover x costs S + rc . x with rc >= 0. Let
r_A(a) = min_b rc(a, b); a cover whose reduced costs sum to at most G uses a partition
P_A with sum_{a in P_A} r_A(a) <= G, and likewise for B. Those partitions are few (10^2
to 10^3 on the real designs at G = the true gap, for the garment with fewer), so for a
level G:

1. enumerate every partition of one garment (the one with fewer) with sum r <= G
   (partitions());
2. for each, the cheapest first, search the other garment's partition and the assignment
   together (cheapest_partner(), in the excess rc(a, b) - r(a) >= 0);
3. the cheapest cover found with reduced-cost sum <= G is optimal, since every other cover
   sums to more than G; when there is none, S + G is a lower bound.

G grows (see COUNT_GROWTH) from a small first level up to the incumbent's reduced-cost
sum, where finding nothing better proves the incumbent optimal; each level reuses the
bounds of the one before. Out of nodes, time or on cancel, the last completed level's
bound stands and solve.py goes on with HiGHS; with no cover found at all, complete() (a
HEURISTIC) pairs two cheap partitions. Reduced costs are clipped at 0 and pruning allows
TOL (plus the clipped amount): "optimal" means within 1e-6, as HiGHS's. The searches
themselves are in compiled.py (and python_search.py).
"""

from __future__ import annotations

import time
from dataclasses import dataclass
from typing import Callable, Dict, List, Optional, Tuple

import numpy as np
from scipy.optimize import linear_sum_assignment

from .budget import Budget, OutOfBudget
from .compiled import Partners, cheapest_partner, partitions
from .program import Program, Relaxation
from .reduced import Oriented, Partition, ReducedProgram, orient, reduced_program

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
# Depth-first nodes per call, both phases (0.1-1.7 us a node compiled). The real designs
# at 30 + 30 patches (the defaults) are proven in 0.08-0.32 million (bundled pair 0.32,
# skirt + leggings 0.15, pants + leggings 0.25, shirt T-pose + shirtfront 0.08); at 50 + 50
# patches 12 million (12-20 s) proved nothing, where HiGHS on the segment formulation
# (mip.py) then proves them: past this the time goes to HiGHS.
NODE_LIMIT = 2_000_000
SIDE_TRIAL_NODES = 20_000  # first node budget when trying which garment has fewer partitions
# The completion heuristic (complete): share of the time kept for it when there is no
# incumbent, partitions paired per segment count, nodes for each of its three searches.
COMPLETION_RESERVE = 0.2
COMPLETION_PAIRS = 3
COMPLETION_NODES = 100_000


def _fewer_partitions(sides: Dict[str, Oriented], gap: float, tol: float, budget: Budget,
                      prefer: Optional[str], retry: bool) -> Tuple[Oriented, List[Partition], bool]:
    """The garment with fewer partitions at this gap, its partitions (sorted by r), and
    whether the other garment's enumeration completed too.

    prefer: the garment chosen at the previous level, enumerated first; the other is then
    tried with half the nodes that took (at least SIDE_TRIAL_NODES), unless it failed at
    the previous level (``retry`` false) and this one was cheap. Without one, both
    are tried with node budgets growing by 4 until one completes (the other may explode:
    on skirt + leggings A has 1.6 million where B has 1,300). Raises OutOfBudget.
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
            except OutOfBudget:
                theirs = None
            budget.spend(child)
            if budget.stopped:
                raise OutOfBudget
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
            except OutOfBudget:
                pass
            budget.spend(child)
        if done:
            side = min(done, key=lambda s: len(done[s]))
            return sides[side], sorted(done[side]), len(done) == 2
        if budget.used >= budget.limit or budget.stopped:
            raise OutOfBudget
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


def complete(sides: Dict[str, Oriented], side: str, parts: List[Partition], gap: float, tol: float,
             budget: Budget) -> Optional[Tuple[float, List[Tuple[int, int]]]]:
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
           on_bound: Optional[Callable[[float], None]] = None, node_limit: int = NODE_LIMIT,
           beat: Optional[Callable[[], None]] = None) -> EnumerationResult:
    """Prove ``incumbent`` (column indices, or None) optimal or find the optimum; see module doc.

    on_better(chosen, cost) on each better cover; on_bound(bound) after each level;
    beat() at every look at the clock (about every 10 ms), for the caller's progress.
    Costs are without the fixed pairs' (as prog.cost). Without an incumbent the levels
    stop COMPLETION_RESERVE of the time early, for the completion heuristic (complete)
    if they found no cover.
    """
    red = reduced_program(prog, lp)
    start = time.perf_counter()
    best = None if incumbent is None else np.asarray(incumbent, dtype=np.int64)
    reserve = COMPLETION_RESERVE * max(0.0, deadline - start) if best is None else 0.0
    budget = Budget(node_limit, deadline - reserve, cancel, beat)
    sides = {s: orient(red, s) for s in ("A", "B")}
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

    def better(value: float, o: Oriented, pairs: List[Tuple[int, int]]) -> None:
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
            if Partners.fits(o, max((len(part) for _, part in parts), default=0)):
                # The loop below, compiled (one kernel call for the whole level).
                # (as max(base, known) and max(known, low) below, inlined: 10^5 partitions)
                side, look = o.side, known.get
                level = Partners(o, parts, [v if (v := look((side, part), base)) > base else base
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
        except OutOfBudget:
            if cancel is not None and cancel.is_set():
                return result("cancelled")
            if best is None and last is not None:
                extra = Budget(3 * COMPLETION_NODES, deadline, cancel, beat)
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
