"""The enumeration's two depth-first searches as Python recursions.

They serve the garments the compiled searches (compiled.py) cannot take: more free
patches than an int64 mask holds, or a cheapest_partner memo key past 63 bits (about 40
free patches and a partition of 24 segments). They are also the tests' reference: the
kernels take the same steps in the same order with the same arithmetic, so both find the
same partitions, covers, sums and bounds bit for bit and count the same nodes.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Dict, List, Optional, Sequence, Tuple

import numpy as np

from .budget import Budget, OutOfBudget
from .reduced import Oriented, Partition


def partitions_py(o: Oriented, gap: float, tol: float, budget: Budget,
                  anytime: bool = False) -> List[Partition]:
    """compiled.partitions() as a recursion: every exact cover of this garment's patches
    by its segments with sum r <= gap + tol.

    Returns [(sum r, (local segment ids))]. Depth first on the lowest uncovered patch,
    segments in order of r. Raises OutOfBudget, unless ``anytime``: then returns those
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
    except OutOfBudget:
        if not anytime:
            raise
    return out


@dataclass
class Pairs:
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


def pairs_of(o: Oriented, a: int) -> Pairs:
    """Segment a's Pairs, cached on ``o`` (a partition search touches a few hundred); the
    recursion's (the compiled search reads compiled.pair_lists, the same lists as arrays)."""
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
        got = o.pairs[a] = Pairs(by_patch, [(float(e[b]), o.masks_o[b]) for b in order], share)
    return got


def cheapest_partner_py(o: Oriented, part: Sequence[int], base: float, limit: float, tol: float,
                        budget: Budget, anytime: bool = False
                        ) -> Tuple[Optional[Tuple[float, List[Tuple[int, int]]]], float]:
    """compiled.cheapest_partner() as a recursion: the other garment's cheapest partition
    with its assignment to ``part``.

    part: k segments of this garment, base = sum of their r. Returns (found, bound):
    found = (reduced-cost sum, [(this, other)]) of the cheapest cover using exactly
    ``part`` on this side with sum <= limit + tol, or None; bound = a lower bound on the
    reduced-cost sum of every cover using ``part`` (kept across levels: a partition whose
    bound exceeds the next level's limit is not searched again).

    Depth first on the other garment's lowest uncovered patch, each step a segment b
    holding it and an unassigned partner a, in the excess e = rc(a, b) - r(a) >= 0 (base
    counts r(a)). Before any search, the per-patch share bound (Pairs.share) may prune
    the whole partition. Bound on what is left: each unassigned partner takes at least its
    cheapest pair that still fits (a per-patch share bound at every node as well cost
    more time than it saved), and a step giving partner i a pair of excess e is pruned
    when e plus the other partners' cheapest fitting pairs exceeds the limit (measured on
    pants + leggings, both: 1.43 M -> 0.86 M second-stage nodes). States (uncovered
    patches, unassigned partners) reached again by another assignment are cut by a memo
    of their bound. Raises OutOfBudget, unless
    ``anytime``: then the best cover found so far is returned.
    """
    k = len(part)
    lists = [pairs_of(o, a) for a in part]
    # Root bound (see Pairs.share): prunes a partition before any search.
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
    except OutOfBudget:
        if not anytime:
            raise
        low = -np.inf
    low = max(low, root)
    if best[1] is None:
        return None, base + low
    return (base + best[0], [(int(part[i]), int(b)) for i, b in best[1]]), base + low
