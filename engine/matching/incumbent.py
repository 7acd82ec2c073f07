"""A quick feasible matching to start from (an upper bound for reduced-cost fixing).

LP-guided greedy: take pair columns in order of LP value (then reduced cost) while they
do not clash; cover what is left of each garment with the largest remaining segments
that fit (single patches last); equalise the two segment counts by splitting segments
into single patches; then match the two selections one to one at least cost
(Hungarian). Fails (returns None) when single-patch candidates are missing where they
are needed or the assignment would need a disallowed pair; the caller then searches
with CP-SAT instead.
"""

from __future__ import annotations

from typing import Callable, Dict, List, Optional, Set

import numpy as np
from scipy.optimize import linear_sum_assignment

from .program import Program, Relaxation


def _side_sets(prog: Program, side: str):
    """Per allowed segment of one side: its free patches (as row indices)."""
    n_a = len(prog.free_a)
    seg_of_col = prog.pair_a if side == "A" else prog.pair_b
    segs, first = np.unique(seg_of_col, return_index=True)  # each segment's first column
    cols = prog.rows.tocsc()
    out: Dict[int, frozenset] = {}
    for s, k in zip(segs.tolist(), first.tolist()):
        r = cols.indices[cols.indptr[k]:cols.indptr[k + 1]]
        r = r[r < n_a] if side == "A" else r[r >= n_a] - n_a
        out[int(s)] = frozenset(int(x) for x in r)
    return out


def _fill(uncovered: Set[int], chosen: List[int], patches: Dict[int, frozenset]) -> bool:
    """Cover ``uncovered`` exactly with unused segments lying inside it, largest first."""
    used = set(chosen)
    by_size = sorted(patches, key=lambda s: -len(patches[s]))
    for s in by_size:
        if s not in used and patches[s] and patches[s] <= uncovered:
            chosen.append(s)
            used.add(s)
            uncovered -= patches[s]
            if not uncovered:
                return True
    return not uncovered


def _equalise(chosen: List[int], target: int, patches: Dict[int, frozenset]) -> bool:
    """Split chosen segments into single patches until there are ``target`` of them."""
    single = {next(iter(p)): s for s, p in patches.items() if len(p) == 1}
    while len(chosen) < target:
        need = target - len(chosen)
        fits = [s for s in chosen if 1 < len(patches[s]) <= need + 1 and all(p in single for p in patches[s])]
        if not fits:
            return False
        s = max(fits, key=lambda s: len(patches[s]))
        chosen.remove(s)
        chosen.extend(single[p] for p in patches[s])
    return len(chosen) == target


def assign_pieces(prog: Program, chosen_a: List[int], chosen_b: List[int]) -> Optional[np.ndarray]:
    """Match two equal-sized selections of segments one to one at least cost (Hungarian)
    over the allowed pair columns: their column indices, or None when the assignment
    would need a pair that is not allowed."""
    col = {(int(a), int(b)): k for k, (a, b) in enumerate(zip(prog.pair_a, prog.pair_b))}
    big = 1e9
    C = np.full((len(chosen_a), len(chosen_b)), big)
    for i, a in enumerate(chosen_a):
        for j, b in enumerate(chosen_b):
            k = col.get((a, b))
            if k is not None:
                C[i, j] = prog.cost[k]
    r, c = linear_sum_assignment(C)
    if np.any(C[r, c] >= big):
        return None
    return np.array(sorted(col[(chosen_a[i], chosen_b[j])] for i, j in zip(r, c)), dtype=np.int64)


def greedy_incumbent(prog: Program, lp: Relaxation, first: Optional[np.ndarray] = None) -> Optional[np.ndarray]:
    """Column indices of a feasible matching, or None (see module doc).

    first: columns to take before the LP order (the designer's previous solution, so a
    re-solve after a decision starts from a repair of it).
    """
    pa, pb = _side_sets(prog, "A"), _side_sets(prog, "B")
    order = np.lexsort((lp.reduced, -np.round(lp.x, 9)))
    if first is not None and len(first):
        order = np.concatenate([np.asarray(first, dtype=np.int64), order])
    first_set = set() if first is None else set(int(k) for k in first)
    used_a: Set[int] = set()
    used_b: Set[int] = set()
    chosen_a: List[int] = []
    chosen_b: List[int] = []
    for k in order:
        if lp.x[k] <= 1e-9 and len(chosen_a) > 0 and (first is None or k not in first_set):
            break
        a, b = int(prog.pair_a[k]), int(prog.pair_b[k])
        if pa[a] & used_a or pb[b] & used_b or a in chosen_a or b in chosen_b:
            continue
        chosen_a.append(a)
        chosen_b.append(b)
        used_a |= pa[a]
        used_b |= pb[b]
    if not _fill(set(range(len(prog.free_a))) - used_a, chosen_a, pa):
        return None
    if not _fill(set(range(len(prog.free_b))) - used_b, chosen_b, pb):
        return None
    target = max(len(chosen_a), len(chosen_b))
    if not (_equalise(chosen_a, target, pa) and _equalise(chosen_b, target, pb)):
        return None
    return assign_pieces(prog, chosen_a, chosen_b)


def lp_dive(prog: Program, lp: Relaxation, deadline: float, cancel=None,
            beat: Optional[Callable[[], None]] = None) -> Optional[np.ndarray]:
    """Column indices of a feasible matching by LP diving, or None. beat(): after each LP.

    Repeatedly fix the column of largest LP value (cheapest on ties), drop the rows it
    covers and every column clashing with it, and re-solve the LP on what is left; stop
    as soon as the LP optimum is integral. None when a dive ends infeasible or time runs out.
    """
    import dataclasses
    import time

    from .program import relax

    rows = prog.rows.tocsc()
    alive_cols = np.arange(prog.n_columns)
    alive_rows = np.arange(prog.rows.shape[0])
    chosen: List[int] = []
    x = lp.x
    while True:
        if time.perf_counter() > deadline or (cancel is not None and cancel.is_set()):
            return None
        support = np.nonzero(x > 1e-9)[0]
        if np.all(np.abs(x[support] - 1.0) < 1e-7):
            chosen.extend(int(alive_cols[k]) for k in support)
            return np.array(sorted(chosen), dtype=np.int64)
        k = support[np.lexsort((prog.cost[alive_cols[support]], -x[support]))[0]]
        col = int(alive_cols[k])
        chosen.append(col)
        hit = rows.indices[rows.indptr[col]:rows.indptr[col + 1]]
        alive_rows = np.setdiff1d(alive_rows, hit)
        if len(alive_rows) == 0:
            return np.array(sorted(chosen), dtype=np.int64)
        clash = np.asarray(prog.rows[hit][:, alive_cols].sum(axis=0)).ravel() > 0
        alive_cols = alive_cols[~clash]
        if len(alive_cols) == 0:
            return None
        sub = dataclasses.replace(prog, pair_a=prog.pair_a[alive_cols], pair_b=prog.pair_b[alive_cols],
                                  cost=prog.cost[alive_cols], rows=prog.rows[alive_rows][:, alive_cols].tocsr())
        r = relax(sub, cancel=cancel)
        if beat is not None:
            beat()
        if r.status != "optimal":
            return None
        x = r.x


def singles_incumbent(prog: Program) -> Optional[np.ndarray]:
    """Column indices of a plain feasible matching, or None: mostly single patches.

    The side with more free patches first merges disjoint small segments (cheapest best
    partner first) until both sides have the same number of pieces; then the pieces are
    matched one to one at least cost (Hungarian). Far from optimal, but it exists on
    almost every real instance, so the solver always has an answer to improve and to
    fix columns against, even when the LP-guided greedy cannot complete a cover.
    """
    pa, pb = _side_sets(prog, "A"), _side_sets(prog, "B")
    best_partner_a: Dict[int, float] = {}
    best_partner_b: Dict[int, float] = {}
    for a, b, c in zip(prog.pair_a, prog.pair_b, prog.cost):
        best_partner_a[int(a)] = min(best_partner_a.get(int(a), np.inf), float(c))
        best_partner_b[int(b)] = min(best_partner_b.get(int(b), np.inf), float(c))

    def pieces(patches: Dict[int, frozenset], n: int, target: int, cheap: Dict[int, float]) -> Optional[List[int]]:
        single = {next(iter(p)): s for s, p in patches.items() if len(p) == 1}
        chosen: List[int] = []
        used: Set[int] = set()
        need = n - target  # pieces to remove by merging
        merged = (s for s, p in patches.items() if len(p) > 1)
        for s in sorted(merged, key=lambda s: (len(patches[s]), cheap.get(s, np.inf))):
            if need <= 0:
                break
            p = patches[s]
            if len(p) - 1 <= need and not (p & used):
                chosen.append(s)
                used |= p
                need -= len(p) - 1
        if need != 0:
            return None
        for patch in range(n):
            if patch not in used:
                if patch not in single:
                    return None
                chosen.append(single[patch])
        return chosen

    n_a, n_b = len(prog.free_a), len(prog.free_b)
    target = min(n_a, n_b)
    chosen_a = pieces(pa, n_a, target, best_partner_a)
    chosen_b = pieces(pb, n_b, target, best_partner_b)
    if chosen_a is None or chosen_b is None or len(chosen_a) != len(chosen_b):
        return None
    return assign_pieces(prog, chosen_a, chosen_b)
