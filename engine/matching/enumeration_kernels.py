"""Compiled kernels of the partition enumeration (numba, see engine/kernels/jit.py).

The two depth-first searches of the enumeration, :func:`partitions_run` (compiled.partitions())
and :func:`partner_run` (compiled.cheapest_partner()), written as loops over an explicit stack
so that they can stop and resume: numba cannot read the clock or a cancel flag, so each
call runs until its node count reaches ``pause_at`` (counted exactly as the Python
recursion counts ticks: one node per visited state, counted on entry, before its work),
and returns with the whole search state kept in the caller's arrays; the caller looks at
its budget and calls again to resume where it stopped. The Python recursions in
python_search.py are the reference (and the fallback past 62 patches): the kernels take the
same steps in the same order, with the same floating point operations, so they find the
same covers with the same sums, bit for bit.

State arrays (all owned by the caller, int64 masks and counters, float64 costs):

- ``ist`` (int64): [mode, depth, nodes used, pause_at, count out / found, partition,
  partition state]. mode -1 starts a fresh search (the kernel pushes the root); 0: the
  top frame is to be counted; 1: it was counted, its entry work is to do; 2: a child just
  returned ``fst[RET]`` to the top frame; 3: the top frame's loop over its choices goes
  on. partners_run: the partition it is at (ist[Q]) and whether its search is under way.
- ``fst`` (float64): [value returned by the last frame popped, best excess so far, best
  cover's reduced-cost sum, root bound, better cover's sum] (the last three partners_run's).
- frames: one row per depth in ``fi`` (int64) and ``ff`` (float64), columns below.

Return value: DONE (the root returned; its bound in fst[RET]), PAUSED (ist[USED] reached
ist[PAUSE_AT]; the top frame was counted but not worked on), FULL (partitions_run: its
output buffer is full; drain it, set ist[COUNT] to 0 and resume), FOUND (partners_run: a
better cover; record it and resume) or STOP (partners_run: the ranking bound ended the
level). Signatures never vary (int64 masks and counters, float64 costs, C arrays), so
one compilation, cached on disk, serves every call.
"""

from __future__ import annotations

import numpy as np
from numba import types
from numba.typed import Dict

from ..kernels.jit import njit

DONE, PAUSED, FULL, FOUND, STOP = 0, 1, 2, 3, 4
# ist (Q, QSTATE: partners_run's partition and whether its search is under way)
MODE, DEPTH, USED, PAUSE_AT, COUNT, Q, QSTATE = 0, 1, 2, 3, 4, 5, 6
IST_SIZE = 7
# fst (BEST_RC, ROOT, VALUE: partners_run's best cover so far, root bound, cover found)
RET, BEST, BEST_RC, ROOT, VALUE = 0, 1, 2, 3, 4
FST_SIZE = 5
# partitions_run frames: fi [cov, j, end], ff [tot, low]
P_COV, P_J, P_END = 0, 1, 2
P_TOT, P_LOW = 0, 1
# partner_run frames: fi [cov, used, unused, key, i, j, end, p], ff [t, need, lim, low, others]
C_COV, C_USED, C_UNUSED, C_KEY, C_I, C_J, C_END, C_P = 0, 1, 2, 3, 4, 5, 6, 7
C_T, C_NEED, C_LIM, C_LOW, C_OTHERS = 0, 1, 2, 3, 4
C_NI, C_NF = 8, 5


@njit
def new_memo():
    """An empty memo (int64 -> float64), made here (cached) rather than by numba.typed in Python."""
    return Dict.empty(key_type=types.int64, value_type=types.float64)


@njit
def memo_from_arrays(keys, values):
    out = Dict.empty(key_type=types.int64, value_type=types.float64)
    for q in range(keys.shape[0]):
        out[keys[q]] = values[q]
    return out


@njit
def memo_to_arrays(memo):
    keys = np.empty(len(memo), np.int64)
    values = np.empty(len(memo), np.float64)
    q = 0
    for key, value in memo.items():
        keys[q] = key
        values[q] = value
        q += 1
    return keys, values


@njit(inline="always")
def _popcount(x):
    """Set bits of x (0 <= x < 2^63)."""
    x = x - ((x >> 1) & 0x5555555555555555)
    x = (x & 0x3333333333333333) + ((x >> 2) & 0x3333333333333333)
    x = (x + (x >> 4)) & 0x0F0F0F0F0F0F0F0F
    x = x + (x >> 8)
    x = x + (x >> 16)
    x = x + (x >> 32)
    return x & 0x7F


@njit(inline="always")
def _lowest(x):
    """Index of the lowest set bit of x (0 < x < 2^63)."""
    return _popcount((x & -x) - 1)


@njit
def partitions_run(bp_off, bp_r, bp_m, bp_i, full, limit, memo, fi, ff, chosen, out_tot, out_seg, out_end,
                   ist, fst):
    """compiled.partitions' search: every exact cover of ``full`` with sum r <= limit.

    by patch p: bp_r, bp_m, bp_i[bp_off[p]:bp_off[p + 1]] are (r, mask, local id) of the
    usable segments holding p, cheapest first. memo: cov -> bound on completing cov
    (persists across calls). chosen[d]: the segment chosen at depth d. Found covers go to
    out_tot[c] and out_seg[out_end[c - 1]:out_end[c]] (from 0 for c = 0), c < ist[COUNT].
    """
    mode = ist[MODE]
    d = ist[DEPTH]
    used = ist[USED]
    pause_at = ist[PAUSE_AT]
    n_out = ist[COUNT]
    ret = fst[RET]
    cap = out_tot.shape[0]
    status = DONE
    if mode == -1:
        fi[0, P_COV] = 0
        ff[0, P_TOT] = 0.0
        d = 1
        mode = 0
    while True:
        if mode == 0:  # count the node (the Python recursion's tick)
            used += 1
            mode = 1
            if used >= pause_at:
                status = PAUSED
                break
        elif mode == 1:  # entry: a cover, a memoised dead end, or the loop's start
            top = d - 1
            cov = fi[top, P_COV]
            tot = ff[top, P_TOT]
            if cov == full:
                at = out_end[n_out - 1] if n_out > 0 else 0
                if n_out == cap or at + top > out_seg.shape[0]:
                    status = FULL
                    break
                out_tot[n_out] = tot
                for q in range(top):
                    out_seg[at + q] = chosen[q]
                out_end[n_out] = at + top
                n_out += 1
                ret = 0.0
                d -= 1
                mode = 2
            else:
                known = memo.get(cov, -np.inf)
                if known > limit - tot:
                    ret = known
                    d -= 1
                    mode = 2
                else:
                    p = _lowest(~cov & full)
                    fi[top, P_J] = bp_off[p]
                    fi[top, P_END] = bp_off[p + 1]
                    ff[top, P_LOW] = np.inf
                    mode = 3
            if d == 0:
                break
        elif mode == 2:  # the child of the top frame's current choice returned ret
            top = d - 1
            j = fi[top, P_J]
            v = bp_r[j] + ret
            if v < ff[top, P_LOW]:
                ff[top, P_LOW] = v
            fi[top, P_J] = j + 1
            mode = 3
        else:  # the top frame's loop: the next segment that fits, or done
            top = d - 1
            cov = fi[top, P_COV]
            tot = ff[top, P_TOT]
            j = fi[top, P_J]
            end = fi[top, P_END]
            low = ff[top, P_LOW]
            pushed = False
            while j < end:
                ri = bp_r[j]
                if tot + ri > limit:
                    if ri < low:
                        low = ri  # sorted: every later segment costs at least this
                    break
                m = bp_m[j]
                if m & cov:
                    j += 1
                    continue
                chosen[top] = bp_i[j]
                fi[top, P_J] = j
                ff[top, P_LOW] = low
                fi[d, P_COV] = cov | m
                ff[d, P_TOT] = tot + ri
                d += 1
                mode = 0
                pushed = True
                break
            if not pushed:
                memo[cov] = low
                ret = low
                d -= 1
                mode = 2
                if d == 0:
                    break
    ist[MODE] = mode
    ist[DEPTH] = d
    ist[USED] = used
    ist[COUNT] = n_out
    fst[RET] = ret
    return status


@njit
def partner_run(part, bp_off, bp_e, bp_m, bp_b, ch_off, ch_e, ch_m, n_o, full, all_used, largest, memo,
                fi, ff, own, pos, pairs, best, ist, fst):
    """compiled.cheapest_partner's search for the partition ``part`` (k local segments).

    For segment a and patch p of the other garment, bp_e, bp_m, bp_b[bp_off[a n_o + p]:
    bp_off[a n_o + p + 1]] are (excess, mask, other segment) of a's pairs holding p,
    cheapest first; ch_e, ch_m[ch_off[a]:ch_off[a + 1]] all of a's pairs, cheapest first.
    memo: (cov | used << n_o) -> bound, cleared on a fresh start. own[d, i], pos[d, i]:
    partner i's cheapest fitting excess at depth d and its index in ch_*; pairs[d] =
    (partner, other segment) chosen at depth d; best: the pairs of the best cover
    (ist[COUNT] = 1 once one is found, its excess in fst[BEST], which starts as the
    pruning limit).
    """
    k = part.shape[0]
    mode = ist[MODE]
    d = ist[DEPTH]
    used = ist[USED]
    pause_at = ist[PAUSE_AT]
    found = ist[COUNT]
    ret = fst[RET]
    best0 = fst[BEST]
    status = DONE
    if mode == -1:
        memo.clear()
        fi[0, C_COV] = 0
        fi[0, C_USED] = 0
        fi[0, C_UNUSED] = k
        ff[0, C_T] = 0.0
        d = 1
        mode = 0
    while True:
        if mode == 0:  # count the node (the Python recursion's tick)
            used += 1
            mode = 1
            if used >= pause_at:
                status = PAUSED
                break
        elif mode == 1:  # entry
            top = d - 1
            cov = fi[top, C_COV]
            usedm = fi[top, C_USED]
            t = ff[top, C_T]
            if cov == full:
                if usedm != all_used:
                    ret = np.inf
                else:
                    if t <= best0:
                        best0 = t
                        found = 1
                        for q in range(top):
                            best[q, 0] = pairs[q, 0]
                            best[q, 1] = pairs[q, 1]
                    ret = 0.0
                d -= 1
                mode = 2
            else:
                unused = fi[top, C_UNUSED]
                key = cov | (usedm << n_o)
                lim = best0 - t
                known = memo.get(key, np.nan)  # nan: not known (never > lim)
                if known > lim:
                    ret = known
                    d -= 1
                    mode = 2
                else:
                    free = ~cov & full
                    n_free = _popcount(free)
                    if n_free < unused or n_free > unused * largest:
                        memo[key] = np.inf
                        ret = np.inf
                        d -= 1
                        mode = 2
                    else:
                        need = 0.0
                        pruned = False
                        for i in range(k):
                            own[top, i] = 0.0
                            if not (usedm >> i) & 1:
                                a = part[i]
                                # cov only grows down the stack: the parent's cheapest
                                # fitting pair is where the scan starts (all before clash).
                                c = pos[top - 1, i] if top > 0 else ch_off[a]
                                stop = ch_off[a + 1]
                                while c < stop and ch_m[c] & cov:
                                    c += 1
                                pos[top, i] = c
                                if c < stop:
                                    need += ch_e[c]
                                    own[top, i] = ch_e[c]
                                else:
                                    need = np.inf
                                if need > lim:
                                    memo[key] = need
                                    ret = need
                                    pruned = True
                                    break
                        if pruned:
                            d -= 1
                            mode = 2
                        else:
                            fi[top, C_KEY] = key
                            fi[top, C_P] = _lowest(free)
                            fi[top, C_I] = -1
                            fi[top, C_J] = 0
                            fi[top, C_END] = 0
                            ff[top, C_NEED] = need
                            ff[top, C_LIM] = lim
                            ff[top, C_LOW] = np.inf
                            mode = 3
            if d == 0:
                break
        elif mode == 2:  # the child of the top frame's current choice returned ret
            top = d - 1
            j = fi[top, C_J]
            sub = bp_e[j] + ret
            if sub < ff[top, C_LOW]:
                ff[top, C_LOW] = sub
            ff[top, C_LIM] = best0 - ff[top, C_T]
            fi[top, C_J] = j + 1
            mode = 3
        else:  # the top frame's loop over (unassigned partner i, its pairs holding p)
            top = d - 1
            cov = fi[top, C_COV]
            usedm = fi[top, C_USED]
            t = ff[top, C_T]
            need = ff[top, C_NEED]
            lim = ff[top, C_LIM]
            low = ff[top, C_LOW]
            others = ff[top, C_OTHERS]
            i = fi[top, C_I]
            j = fi[top, C_J]
            end = fi[top, C_END]
            pushed = False
            while True:
                if j >= end:  # the next unassigned partner
                    i += 1
                    while i < k and (usedm >> i) & 1:
                        i += 1
                    if i >= k:
                        break
                    others = need - own[top, i]
                    cell = part[i] * n_o + fi[top, C_P]
                    j = bp_off[cell]
                    end = bp_off[cell + 1]
                    continue
                e = bp_e[j]
                if e + others > lim:
                    if e + others < low:
                        low = e + others  # sorted: every later pair of this partner costs at least this
                    j = end
                    continue
                m = bp_m[j]
                if m & cov:
                    j += 1
                    continue
                pairs[top, 0] = i
                pairs[top, 1] = bp_b[j]
                fi[top, C_I] = i
                fi[top, C_J] = j
                fi[top, C_END] = end
                ff[top, C_LOW] = low
                ff[top, C_OTHERS] = others
                fi[d, C_COV] = cov | m
                fi[d, C_USED] = usedm | (1 << i)
                fi[d, C_UNUSED] = fi[top, C_UNUSED] - 1
                ff[d, C_T] = t + e
                d += 1
                mode = 0
                pushed = True
                break
            if not pushed:
                if need > low:
                    low = need
                memo[fi[top, C_KEY]] = low
                ret = low
                d -= 1
                mode = 2
                if d == 0:
                    break
    ist[MODE] = mode
    ist[DEPTH] = d
    ist[USED] = used
    ist[COUNT] = found
    fst[RET] = ret
    fst[BEST] = best0
    return status


@njit(inline="always")
def _numpy_sum(a, n):
    """float(a[:n].sum()) as numpy computes it (pairwise: 8 partial sums from 8 values on;
    n <= 128), bit for bit, so that the root bound is python_search.cheapest_partner_py's."""
    if n < 8:
        res = 0.0
        for i in range(n):
            res += a[i]
        return 0.0 + res
    r0, r1, r2, r3, r4, r5, r6, r7 = a[0], a[1], a[2], a[3], a[4], a[5], a[6], a[7]
    i = 8
    stop = n - n % 8
    while i < stop:
        r0 += a[i]
        r1 += a[i + 1]
        r2 += a[i + 2]
        r3 += a[i + 3]
        r4 += a[i + 4]
        r5 += a[i + 5]
        r6 += a[i + 6]
        r7 += a[i + 7]
        i += 8
    res = ((r0 + r1) + (r2 + r3)) + ((r4 + r5) + (r6 + r7))
    while i < n:
        res += a[i]
        i += 1
    return 0.0 + res


@njit
def root_bound(share, part, n_o, mins):
    """The root share bound of ``part``: sum over p of min over its segments a of share[a, p]."""
    for p in range(n_o):
        m = share[part[0], p]
        for i in range(1, part.shape[0]):
            v = share[part[i], p]
            if v < m:
                m = v
        mins[p] = m
    return _numpy_sum(mins, n_o)


@njit
def partners_run(order, parts_off, parts_seg, bases, bounds, lows, gap, tol, share, mins, bp_off, bp_e, bp_m, bp_b,
                 ch_off, ch_e, ch_m, n_o, full, largest, memo, fi, ff, own, pos, pairs, best, ist, fst):
    """enumeration.search's loop over one level's ranked partitions, with partner_run each.

    Partition c: parts_seg[parts_off[c]:parts_off[c + 1]], its r-sum bases[c] and ranking
    bound bounds[c]; they are searched in ``order``: the q-th is c = order[q]. From q =
    ist[Q] on: stops (STOP) at the first with bounds[c] > min(gap, best) + tol, best =
    fst[BEST_RC]; else its root bound may prune it, else its cheapest partner is searched
    with that limit; either way lows[q] gets its bound (as cheapest_partner's). Returns
    FOUND after a partition whose cover is cheaper than best - 1e-12 (its sum in
    fst[VALUE], its pairs in best[:k], ist[Q] is the next q: the caller records it, sets
    fst[BEST_RC] and resumes), PAUSED within a search, STOP or DONE.
    """
    nq = order.shape[0]
    q = ist[Q]
    status = DONE
    while q < nq:
        c = order[q]
        part = parts_seg[parts_off[c]:parts_off[c + 1]]
        k = part.shape[0]
        base = bases[c]
        if ist[QSTATE] == 0:
            best_rc = fst[BEST_RC]
            limit = gap
            if best_rc < gap:
                limit = best_rc
            if bounds[c] > limit + tol:
                status = STOP
                break
            root = root_bound(share, part, n_o, mins) if k > 0 else 0.0
            if base + root > limit + tol:
                lows[q] = base + root
                q += 1
                continue
            fst[ROOT] = root
            fst[BEST] = limit - base + tol
            ist[MODE] = -1
            ist[COUNT] = 0
            ist[QSTATE] = 1
        got = partner_run(part, bp_off, bp_e, bp_m, bp_b, ch_off, ch_e, ch_m, n_o, full, (1 << k) - 1, largest,
                          memo, fi, ff, own, pos, pairs, best, ist, fst)
        if got == PAUSED:
            status = PAUSED
            break
        low = fst[RET]
        if fst[ROOT] > low:
            low = fst[ROOT]
        lows[q] = base + low
        ist[QSTATE] = 0
        q += 1
        if ist[COUNT] == 1:
            value = base + fst[BEST]
            if value < fst[BEST_RC] - 1e-12:
                fst[VALUE] = value
                status = FOUND
                break
    ist[Q] = q
    return status


@njit
def pair_lists_fill(a, b, e, masks_o, n_o, n_seg, off, out_e, out_m, out_b, share):
    """compiled._pair_lists' lists from the pairs (a[t], b[t], e[t]) sorted by (a, e, b):
    off (n_seg n_o + 1,) and out_* by (segment, patch), each cheapest first; share
    (n_seg, n_o), min over a's pairs (a, b) holding p of e / |b|, inf where none."""
    cells = n_seg * n_o
    for c in range(cells + 1):
        off[c] = 0
    for t in range(a.shape[0]):
        m = masks_o[b[t]]
        while m:
            p = _lowest(m)
            off[a[t] * n_o + p + 1] += 1
            m &= m - 1
    for c in range(cells):
        off[c + 1] += off[c]
    at = off[:cells].copy()
    for t in range(a.shape[0]):
        m = masks_o[b[t]]
        each = e[t] / _popcount(m) if m else 0.0
        while m:
            p = _lowest(m)
            c = a[t] * n_o + p
            q = at[c]
            out_e[q] = e[t]
            out_m[q] = masks_o[b[t]]
            out_b[q] = b[t]
            at[c] = q + 1
            if each < share[a[t], p]:
                share[a[t], p] = each
            m &= m - 1
