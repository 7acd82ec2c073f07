"""Compiled kernels of the turning distance (numba, see engine/kernels/jit.py).

:func:`window_minima` is the exact local sweep of window.py's bounded search: h
at both ends of each window from the grid identity, and at every event inside from the
sorted events. In numpy the same sweep needed ~15 temporaries per event and a padded sort
(180 ns an event: 5 s for the 28 M events of the bundled design's 300 x 300 outlines);
here one pass per window gathers its events into a small buffer and bucket-sorts only
those (u is spread evenly over the window): 1.0 s, of which the sort is a quarter
(np.argsort instead: 2.4 s).
"""

from __future__ import annotations

import numpy as np

from ..kernels.jit import in_parallel, njit


@njit
def _event_buffers(cap):
    """Work buffers for up to ``cap`` events: their t and w, as gathered and sorted, and
    the bucket sort's bucket of each and counts."""
    return (np.empty(cap), np.empty(cap), np.empty(cap), np.empty(cap), np.empty(cap, np.int64),
            np.empty(cap + 1, np.int64))


@njit
def _window_range(xvert, xcell, xstart, yvert, ylook, ystride, N, ix, iy, d0, d1, m0, m1, tau2, out, q0, q1, ymax):
    """window_minima for the windows q0 .. q1 - 1, with its own work buffers."""
    D = 1.0 / N
    cap = 256
    ub, wb, us, ws, bk, cnt = _event_buffers(cap)
    for q in range(q0, q1):
        W = d1[q] - d0[q] + 1
        Wt = W * D
        row = iy[q] * ystride + 2 * N - d0[q]
        shift = d0[q] * D
        a, b = xstart[ix[q]], xstart[ix[q] + 1]
        # Every X vertex's Y range: the cells e = W (first) .. e = 0 (last), contiguous,
        # holding each Y vertex at most once (W + 1 <= N): at most count_X count_Y events.
        total = (b - a) * ymax
        if total > cap:
            cap = 2 * total
            ub, wb, us, ws, bk, cnt = _event_buffers(cap)
        s0 = 0.0
        sW = 0.0
        ne = 0
        for vi in range(a, b):
            r0 = xcell[vi] + row
            rW = r0 - W
            lo, hi = int(ylook[rW, 0]), int(ylook[r0, 1])
            first0, stopW = int(ylook[r0, 0]), int(ylook[rW, 1])
            pos = xvert[0, vi] - shift
            J = xvert[1, vi]
            fx = xvert[2, vi]
            e0 = 0.0
            eW = 0.0
            for j in range(lo, hi):
                w = J * yvert[1, j]
                fy = yvert[2, j]
                c = w * (min(fx, fy) - fx * fy)
                if j >= first0:
                    e0 += c
                if j < stopW:
                    eW += c
                u = pos - yvert[0, j]
                if u >= 0.0 and u < Wt:
                    ub[ne] = u
                    wb[ne] = w
                    ne += 1
            s0 += xvert[3, vi] * ylook[r0, 2] + xvert[4, vi] * ylook[r0, 3] - 2.0 * e0
            sW += xvert[3, vi] * ylook[rW, 2] + xvert[4, vi] * ylook[rW, 3] - 2.0 * eW
        h0 = m0[q] + D * s0
        h1 = m1[q] + D * sW
        best = min(h0, h1)
        if ne:
            t2 = tau2[q]
            _sorted_events(ub, wb, ne, Wt, us, ws, bk, cnt)  # u is spread over [0, Wt)
            wsum = 0.0
            vsum = 0.0
            for k in range(ne):
                wsum += wb[k]
                vsum += wb[k] * ub[k]
            s = (h1 - h0 + t2 * Wt * Wt - 2.0 * (Wt * wsum - vsum)) / Wt
            best = min(best, _lowest_at_events(us, ws, ne, h0, s, t2))
        out[q] = best


def window_minima(xvert, xcell, xstart, yvert, ylook, ystride, N, ix, iy, d0, d1, m0, m1, tau2, ymax, out):
    """Writes out[q], the exact minimum of h over window q, for every q.

    Window q: X polygon ix[q] against Y polygon iy[q] (a window.Grid and a window.Table:
    xvert (5, V) pos, jump, frac, jplus, jminus; xcell (V,); xstart (kx + 1,); yvert (3, 3V')
    arc length, jump, frac of the extended copies; ylook (ky S, 4), S = ystride), the
    shifts d0[q] / N .. (d1[q] + 1) / N (d0 < N, d1 - d0 < N - 1); m0, m1: (q,) the bound
    M at d0 and d1 + 1; tau2: (q,) tauX tauY; ymax: the most vertices of a Y polygon. See
    window.py's module doc for the identity.
    """
    in_parallel(len(ix), lambda q0, q1: _window_range(xvert, xcell, xstart, yvert, ylook, ystride, N, ix, iy, d0, d1,
                                                       m0, m1, tau2, out, q0, q1, ymax))


@njit
def _row_runs(M, k, low, high, e, gap, cell, r0, r1):
    """The windows of row k (see candidate_windows) into r0, r1 (N // 2 + 2,); their count."""
    N = M.shape[1]
    any_ = False
    prev = N - 1
    for d in range(N):
        m = M[k, d]
        if (m < high and m >= low) or d == e:
            cell[d] = True
            cell[prev] = True
            any_ = True
        prev = d
    if not any_:
        return 0
    n = 0
    start = -1
    last = -1
    for c in range(N):
        if not cell[c]:
            continue
        cell[c] = False
        if start >= 0 and c - last <= gap + 1:
            last = c
            continue
        if start >= 0:
            r0[n] = start
            r1[n] = last
            n += 1
        start = c
        last = c
    r0[n] = start
    r1[n] = last
    n += 1
    # The first run continues the last one across N: one window, starting at the last.
    if n > 1 and r0[0] + N - r1[n - 1] - 1 <= gap:
        r1[n - 1] = r1[0] + N
        for i in range(n - 1):
            r0[i] = r0[i + 1]
            r1[i] = r1[i + 1]
        n -= 1
    return n


@njit
def _run_buffers(N):
    """_row_runs' work buffers for a bound of N shifts: the candidate cells, and the runs'
    starts and ends (at most N / 2 + 1 runs)."""
    return np.zeros(N, np.bool_), np.empty(N // 2 + 2, np.int64), np.empty(N // 2 + 2, np.int64)


@njit
def _count_runs(M, lo, hi, extra, gap, k0, k1, count):
    """count[k + 1] = the number of windows of row k, for rows k0 .. k1 - 1."""
    cell, r0, r1 = _run_buffers(M.shape[1])
    for k in range(k0, k1):
        count[k + 1] = _row_runs(M, k, lo[k], hi[k], extra[k], gap, cell, r0, r1)


@njit
def _fill_runs(M, lo, hi, extra, gap, k0, k1, first, wp, w0, w1):
    """The windows of rows k0 .. k1 - 1 into wp, w0, w1 from first[k] on."""
    cell, r0, r1 = _run_buffers(M.shape[1])
    for k in range(k0, k1):
        n = _row_runs(M, k, lo[k], hi[k], extra[k], gap, cell, r0, r1)
        q = first[k]
        for i in range(n):
            wp[q + i] = k
            w0[q + i] = r0[i]
            w1[q + i] = r1[i]


def candidate_windows(M, lo, hi, extra, gap):
    """The windows to sweep, from the bound M (p, N) of p pairs.

    Grid point d of pair k is a candidate when lo[k] <= M[k, d] < hi[k], or d == extra[k]
    (-1: none); point d bounds cells d - 1 and d. Runs of candidate cells closer than
    ``gap`` + 1 become one window, cyclically (a pair's first run continues its last
    across N when the gap between them is small: d0 < N, d1 may pass N).
    Returns (pair (q,), d0 (q,), d1 (q,)) int64, by pair then d0. Two passes over row
    ranges in threads, count then fill (output arrays that grow inside a loop cost 10x
    in numba).
    """
    p = M.shape[0]
    count = np.zeros(p + 1, np.int64)
    in_parallel(p, lambda k0, k1: _count_runs(M, lo, hi, extra, gap, k0, k1, count), min_part=256)
    first = np.cumsum(count)
    total = int(first[-1])
    wp, w0, w1 = np.empty(total, np.int64), np.empty(total, np.int64), np.empty(total, np.int64)
    in_parallel(p, lambda k0, k1: _fill_runs(M, lo, hi, extra, gap, k0, k1, first, wp, w0, w1), min_part=256)
    return wp, w0, w1


@njit
def _products(xs, ys, rows, const, out, r0, r1):
    """out[i, j] = sum_s xs[s, rows[i]] * ys[s, j] (spectra), out[i, j, 0] += const[i, j],
    for i in r0 .. r1 - 1."""
    S, _, F = xs.shape
    c = ys.shape[1]
    for i in range(r0, r1):
        a = rows[i]
        for j in range(c):
            for f in range(F):
                v = xs[0, a, f] * ys[0, j, f]
                for t in range(1, S):
                    v += xs[t, a, f] * ys[t, j, f]
                out[i, j, f] = v
            out[i, j, 0] += const[i, j]


def spectrum_products(xs, ys, rows, const, out):
    """The bound's spectrum (window._bound_block) for A polygons ``rows``: xs (3, ka, F),
    ys (3, kb, F) complex, const (r, kb), out (r, kb, F); rows in threads."""
    in_parallel(len(rows), lambda r0, r1: _products(xs, ys, rows, const, out, r0, r1), min_part=1)


@njit
def _lowest_at_events(ts, ws, n, h0, s, t2):
    """min over the sorted events k < n of h0 + t_k (s - t2 t_k) + 2 (t_k W_k - V_k), with
    W_k, V_k the running sums of w and w t: h at every event (sweep.py's module doc)."""
    best = np.inf
    wk = 0.0
    vk = 0.0
    for k in range(n):
        t = ts[k]
        wk += ws[k]
        vk += ws[k] * t
        h = h0 + t * (s - t2 * t) + 2.0 * (t * wk - vk)
        if h < best:
            best = h
    return best


@njit
def _sorted_events(t, w, n, span, ts, ws, bk, cnt):
    """ts, ws[:n] = t, w[:n] sorted by t in [0, span): n buckets (the events are spread
    about evenly), then an insertion sort of what is left out of order."""
    scale = n / span
    cnt[:n + 1] = 0
    for k in range(n):
        c = int(t[k] * scale)
        if c >= n:
            c = n - 1
        bk[k] = c
        cnt[c + 1] += 1
    for k in range(n):
        cnt[k + 1] += cnt[k]
    for k in range(n):
        c = bk[k]
        p = cnt[c]
        cnt[c] = p + 1
        ts[p] = t[k]
        ws[p] = w[k]
    for k in range(1, n):
        u = ts[k]
        x = ws[k]
        p = k - 1
        while p >= 0 and ts[p] > u:
            ts[p + 1] = ts[p]
            ws[p + 1] = ws[p]
            p -= 1
        ts[p + 1] = u
        ws[p + 1] = x


def pair_sweeps(pos_a, jump_a, count_a, pos_b, jump_b, count_b, c0, out):
    """out[k, i, j] = the exact min over t of h for A polygon i (in placement k) against B
    polygon j, from all their critical shifts (sweep.py's module doc: h_k at the sorted
    events t = (a - b) mod 1, weights w = JA JB).

    pos_a: (M, ra, n) vertex arc lengths of the A polygons in M placements sharing
    jump_a: (ra, n); count_a: (ra,) vertices in use; pos_b, jump_b: (rb, m), count_b:
    (rb,); c0: (ra, rb) var(phiA) + var(phiB). Both polygons of a pair must turn by the
    same total. Rows of A in parallel (threads: the kernel releases the GIL).
    """
    in_parallel(pos_a.shape[1], lambda i0, i1: _pair_rows(pos_a, jump_a, count_a, pos_b, jump_b, count_b, c0, out,
                                                           i0, i1))


@njit
def _pair_rows(pos_a, jump_a, count_a, pos_b, jump_b, count_b, c0, out, i0, i1):
    """pair_sweeps for the A rows i0 .. i1 - 1."""
    M, ra, n = pos_a.shape
    rb, m = pos_b.shape
    L = n * m
    for i in range(i0, i1):
        t, w, ts, ws, bk, cnt = _event_buffers(L)
        na = count_a[i]
        for k in range(M):
            for j in range(rb):
                nb = count_b[j]
                e = 0
                tau2 = 0.0
                s1 = 0.0
                s2 = 0.0
                for a in range(na):
                    pa = pos_a[k, i, a]
                    ja = jump_a[i, a]
                    for b in range(nb):
                        x = pa - pos_b[j, b]
                        if x < 0.0:
                            x += 1.0
                        if x >= 1.0:
                            x -= 1.0
                        y = ja * jump_b[j, b]
                        t[e] = x
                        w[e] = y
                        tau2 += y
                        s1 += y * x
                        s2 += y * x * x
                        e += 1
                if e == 0:
                    out[k, i, j] = max(c0[i, j], 0.0)
                    continue
                _sorted_events(t, w, e, 1.0, ts, ws, bk, cnt)
                const = c0[i, j] - tau2 / 6.0 - s2 + s1
                out[k, i, j] = max(_lowest_at_events(ts, ws, e, const, 2.0 * s1 - tau2, tau2), 0.0)
