"""The enumeration's searches, compiled (enumeration_kernels.py), and when they apply.

Both depth-first searches visit ~10^6 nodes a re-solve: 3-10 us a node in Python, 0.1-0.6
us compiled. numba reads neither the clock nor the cancel flag, so the kernels are
resumable: each call runs until its node count reaches a pause (CHUNK_NODES on, never past
the first multiple of CHECK_EVERY beyond the node limit), keeps its stack in the caller's
arrays, and _run looks at the budget between calls, so the search stops at the same node
as the Python recursion on a node limit and at most a chunk later on time or cancel.
One kernel call searches a whole level's ranked partitions (Partners), returning to
Python only for a better cover. partitions() and cheapest_partner() fall back to the
recursions (python_search.py) where the int64 masks or memo keys would overflow.
"""

from __future__ import annotations

from dataclasses import dataclass
from itertools import chain
from typing import Callable, List, Optional, Sequence, Tuple

import numpy as np

from . import enumeration_kernels as _k
from . import python_search
from .budget import CHECK_EVERY, Budget, OutOfBudget
from .reduced import Oriented, Partition

MAX_COMPILED_PATCHES = 62  # int64 masks: a garment with more free patches is searched in Python
MAX_KEY_BITS = 63  # cheapest_partner's memo key cov | used << n_o must fit in an int64
CHUNK_NODES = 64 * CHECK_EVERY  # nodes a kernel runs between two looks at the clock (~10 ms)
OUT_ROWS = 4096  # partitions a kernel call buffers before handing them over


def _typed_memo(memo):
    """``memo`` as the typed dict the compiled search needs (the same object if it is one)."""
    if not isinstance(memo, dict):
        return memo
    if not memo:
        return _k.new_memo()
    return _k.memo_from_arrays(np.fromiter(memo.keys(), np.int64, len(memo)),
                               np.fromiter(memo.values(), np.float64, len(memo)))


def _pause_at(budget: Budget) -> int:
    """The node count at which the next kernel call pauses: a multiple of CHECK_EVERY, at
    most CHUNK_NODES on, and never past the one where Budget.tick would find the node
    limit exceeded (so that node limits stop the search exactly where Python's does)."""
    u = budget.used
    over = (max(int(budget.limit), u) // CHECK_EVERY + 1) * CHECK_EVERY
    return min(over, (u // CHECK_EVERY + CHUNK_NODES // CHECK_EVERY) * CHECK_EVERY)


def _run(kernel, args: tuple, ist: np.ndarray, budget: Budget, drain=None, found=None) -> None:
    """Runs ``kernel(*args)`` (its state in args, ``ist`` among them) to the end in chunks.

    Between chunks, as Budget.tick at a multiple of CHECK_EVERY: raises OutOfBudget past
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
        else:
            budget.check()  # raises OutOfBudget
            ist[_k.PAUSE_AT] = _pause_at(budget)


@dataclass
class PatchLists:
    """partitions()'s by_patch lists as CSR arrays: by patch p, (r, mask, local id) of the
    usable segments holding p in order of r at r[off[p]:off[p + 1]] etc."""

    off: np.ndarray
    r: np.ndarray
    mask: np.ndarray
    seg: np.ndarray


def _patch_lists(o: Oriented) -> PatchLists:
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
        got = o.patch_lists = PatchLists(off, np.ascontiguousarray(r[seg]), masks[seg], seg)
    return got


@dataclass
class PairLists:
    """Every segment's python_search.Pairs as CSR arrays. For segment a and patch p of the
    other garment, (e, mask, b) of a's pairs holding p, cheapest first (as Pairs.by_patch),
    at e[off[a n_o + p]:off[a n_o + p + 1]] etc.; all of a's pairs, cheapest first (as
    Pairs.cheapest), at ch_e[ch_off[a]:ch_off[a + 1]]; share: (segments, n_o) as Pairs.share."""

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


def _pair_lists(o: Oriented) -> PairLists:
    """The PairLists of all segments at once (vectorised python_search.pairs_of), cached on ``o``."""
    got = o.pair_lists
    if got is None:
        s, n_o = o.rc.shape[0], o.n_o
        e = o.rc - o.r[:, None]  # as python_search.pairs_of, row by row
        a, b = np.nonzero(np.isfinite(e))
        ev = e[a, b]
        order = np.lexsort((b, ev, a))  # by segment, then e, ties by b: pairs_of's stable argsort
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
        got = o.pair_lists = PairLists(off, out_e, out_m, out_b, ch_off, np.ascontiguousarray(ev), masks_o[b],
                                        share)
    return got


def partitions(o: Oriented, gap: float, tol: float, budget: Budget, anytime: bool = False) -> List[Partition]:
    """Every exact cover of this garment's patches by its segments with sum r <= gap + tol.

    Returns [(sum r, (local segment ids))]. Depth first on the lowest uncovered patch,
    segments in order of r, dead ends memoised in ``o.memo`` (valid at every level).
    Raises OutOfBudget, unless ``anytime``: then returns those found so far. Compiled
    (enumeration_kernels.partitions_run) up to MAX_COMPILED_PATCHES patches, else
    python_search.partitions_py; the same results and node counts.
    """
    if o.n > MAX_COMPILED_PATCHES:
        if not isinstance(o.memo, dict):  # the compiled search's typed dict
            keys, values = _k.memo_to_arrays(o.memo)
            o.memo = dict(zip(keys.tolist(), values.tolist()))
        return python_search.partitions_py(o, gap, tol, budget, anytime)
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
    except OutOfBudget:
        if not anytime:
            raise
    drain()
    return out


class Partners:
    """The compiled search of a list of partitions' cheapest partners (partners_run): the
    ranked loop of one level in search(), or one partition for cheapest_partner().

    parts: [(r-sum, partition)] sorted; bounds: each one's ranking bound (at least its
    r-sum); they are searched in order of (bound, r-sum, partition), as search()'s
    sorted ranking. gap: the level; best_rc: the best cover's reduced-cost sum so far.
    """

    def __init__(self, o: Oriented, parts: Sequence[Partition], bounds: Sequence[float], gap: float,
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
    def fits(o: Oriented, k: int) -> bool:
        """Whether the compiled search can take partitions of up to k segments on ``o``."""
        return o.n_o <= MAX_COMPILED_PATCHES and o.n_o + k <= MAX_KEY_BITS

    def pairs(self, q: int) -> List[Tuple[int, int]]:
        """The pairs of the cover in ``best`` (the q-th partition searched's), as (this, other)."""
        part = self.parts[self.order[q]][1]
        return [(int(part[i]), int(b)) for i, b in self.best[:len(part)].tolist()]

    def run(self, budget: Budget, on_found: Callable[[float, int], None]) -> None:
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


def cheapest_partner(o: Oriented, part: Sequence[int], base: float, limit: float, tol: float, budget: Budget,
                     anytime: bool = False) -> Tuple[Optional[Tuple[float, List[Tuple[int, int]]]], float]:
    """The other garment's cheapest partition with its assignment to ``part``.

    part: k segments of this garment, base = sum of their r. Returns (found, bound):
    found = (reduced-cost sum, [(this, other)]) of the cheapest cover using exactly
    ``part`` on this side with sum <= limit + tol, or None; bound = a lower bound on the
    reduced-cost sum of every cover using ``part`` (kept across levels). The search is
    python_search.cheapest_partner_py's (see there), compiled (enumeration_kernels.partner_run)
    when the other garment has at most MAX_COMPILED_PATCHES patches and the memo key fits
    in MAX_KEY_BITS; the same results and node counts. Raises OutOfBudget, unless
    ``anytime``: then the best cover found so far is returned, with the root share bound
    (-inf from the search, as python_search.cheapest_partner_py's).
    """
    part = tuple(part)
    if not Partners.fits(o, len(part)):
        return python_search.cheapest_partner_py(o, part, base, limit, tol, budget, anytime)
    search = Partners(o, [(base, part)], [-np.inf], limit, tol, np.inf)
    got: List = []
    try:
        search.run(budget, lambda value, q: got.append((value, search.pairs(q))))
    except OutOfBudget:
        if not anytime:
            raise
        fst = search.fst
        if search.ist[_k.COUNT]:
            got.append((base + float(fst[_k.BEST]), search.pairs(0)))
        # The search stopped within its partner search (the only place it pauses): its bound
        # is -inf and the root bound's stands.
        return (got[0] if got else None), base + float(fst[_k.ROOT])
    return (got[0] if got else None), search.done()[0][1]

