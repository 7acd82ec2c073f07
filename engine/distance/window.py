"""Large pairs (the fine boundaries): a grid bound rules shifts out, exact sweeps cover the rest.

The result is never below the exact distance and at most ``tol`` above it (rounding
aside, about 1e-13 in h), at a fraction of sweeping every critical shift.

On N cells of width 1/N (N a power of two, so a * N is exact), with cell means of phi and
each vertex's cell alpha_i and position x_i in it, exactly

    h(d / N) = hN(d) - (2 / N) sum_{alpha_i - beta_j = d} w_ij (min(x_i, y_j) - x_i y_j),
    hN(d) = var(phiA) + var(phiB) - (2 / N) sum_k meanA_{k+d} meanB_k
            + tauA sum JA x (1 - x) / N^2 + tauB sum JB y (1 - y) / N^2 - tauA tauB / (6 N^2):

the grid correlation of the cell means, corrected by the vertex pairs on the diagonal d
of cells (w_ij = JA_i JB_j as in sweep.py). As 0 <= min(x, y) - x y <= 1/4,
h(d / N) >= hN(d) - P(d) / (2 N), P(e) the sum of the positive w_ij with
alpha_i - beta_j = e; between two grid shifts h is concave but for its convex hinges,
each dipping below the chord by at most w / (2 N), and the events of the cell
[d / N, (d + 1) / N] lie on the diagonals d and d + 1. Hence over that cell

    h >= min(M(d), M(d + 1)),  M(e) = hN(e) - (P(e - 1) / 2 + P(e) + P(e + 1) / 2) / N.

M for every shift of many pairs is one inverse FFT of three spectrum products (the cell
means; the cell sums of the positive and of the negative exterior angles). Every cell next to a shift with
M < (sqrt(h_best) - tol)^2 is then swept exactly (turning_kernels.window_minima): h at a
window's ends from the identity above, and inside from the sorted events,

    h(t0 + u) = h(t0) + s u - tau^2 u^2 + 2 sum_{u_l <= u} w_l (u - u_l).

h_best is first the grid minimum plus a typical slack, then, where the exact minimum calls
for it, a second pass. Every shift left out has h >= (sqrt(h_best) - tol)^2, hence
0 <= d_found - d_exact <= tol. A pair whose candidate cells cover more than
FULL_SWEEP_FRACTION of the circle (very jagged polygons) is swept whole (sweep.py).
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import List, Sequence, Tuple

import numpy as np
import scipy.fft

from ..geometry.polygon import TWO_PI
from ..kernels.jit import in_parallel
from .sweep import full_sweep
from .turning_function import Stacked, TurningFunction
from .turning_kernels import candidate_windows, spectrum_products, window_minima

# The guarantee of the large pairs: the reported distance is at most this above the exact
# one (never below it).
TOLERANCE = 1e-3
# The bound's inverse FFTs run on every core, a third of the fine level's time once its
# sweeps were compiled: in the engine's kernel threads (kernels.jit.in_parallel, one
# scipy.fft worker each, the GIL released), never in scipy.fft's own thread pool
# (workers > 1). That pool's fork handler joins its threads, and once in a while one of
# them never wakes: the next fork of a process pool (the panel fit, the flattening) then
# hangs for ever (seen on pants + leggings, bench_designs.py). Our pool is stopped
# before any fork (kernels.jit.sole_thread).
FFT_ROWS_PER_THREAD = 64  # fewer rows than this per thread: one thread
# FFT blocks of about this many grid values (A rows x B columns x N); the products are
# reused from block to block. 2^20 (16 MB a block) rather than 2^18: a quarter of the
# kernel calls, measured 10-15% less CPU on the fine level of the bundled design.
BOUND_BLOCK = 1 << 20
# Candidate cells closer than this many cells are swept as one window (the cells between
# cost less than a second window's vertex pass).
WINDOW_GAP = 1
# A pair whose candidate cells cover more than this fraction of the circle (the grid bound
# is too loose: very jagged polygons) is swept whole instead.
FULL_SWEEP_FRACTION = 0.25
# First threshold: the grid minimum plus this times (sum of the positive angles of A x of
# B + the same for the negative ones) / N, a typical gap between the bound and the exact
# minimum; a pair whose exact minimum lands higher gets a second pass. Measured on real
# outlines at N = 256 and 512: half this doubles the second passes (7% of the pairs), twice
# it the swept cells, both about 15% slower.
SLACK_FACTOR = 1.0 / 32.0


class Scratch:
    """Work arrays reused from block to block (one per call, so threads never share one):
    a fresh array of a few MB costs a page fault per 4 kB on every block (measured: 40% of
    the exact sweep's time)."""

    def __init__(self):
        self._arrays = {}

    def get(self, name: str, shape: Tuple[int, ...], dtype=float) -> np.ndarray:
        """An uninitialised array of ``shape``, the same memory on every call with ``name``."""
        size = 1
        for k in shape:
            size *= int(k)
        a = self._arrays.get(name)
        if a is None or a.size < size or a.dtype != np.dtype(dtype):
            a = self._arrays[name] = np.empty(max(size, 1), dtype=dtype)
        return a[:size].reshape(shape)


def _cell_means(st: Stacked, mean: np.ndarray, N: int) -> np.ndarray:
    """(k, N) mean over each of N equal arc-length cells of phi - mean(phi), phi = theta - tau s,
    for the stacked turning functions (mean: (k,) their means of phi)."""
    grid = np.arange(N + 1) / N
    # theta is piecewise constant, so its antiderivative is piecewise linear: exact interp.
    Ftheta = np.zeros_like(st.breaks)
    np.cumsum(st.values * np.diff(st.breaks, axis=1), axis=1, out=Ftheta[:, 1:])
    Fg = np.empty((len(st.count), N + 1))
    for k, c in enumerate(st.count):
        Fg[k] = np.interp(grid, st.breaks[k, :c + 1], Ftheta[k, :c + 1])
    Fg -= 0.5 * st.total[:, None] * grid[None, :] ** 2
    return np.diff(Fg, axis=1) * N - mean[:, None]


def _ragged(counts: np.ndarray) -> Tuple[np.ndarray, np.ndarray]:
    """(owner (T,), first (k,)) for counts (k,): entry t belongs to item owner[t], item k's
    entries start at first[k] (T = counts.sum())."""
    first = np.cumsum(counts) - counts
    return np.repeat(np.arange(len(counts)), counts), first


def _cell_sums(count: np.ndarray, cell: np.ndarray, values: np.ndarray, N: int) -> np.ndarray:
    """(k, N) sums of ``values`` (V,) per polygon and cell (polygon k owns count[k] entries)."""
    out = np.zeros((len(count), N))
    np.add.at(out, (np.repeat(np.arange(len(count)), count), cell), values)
    return out


@dataclass
class Grid:
    """Turning functions on N uniform cells of arc length (N a power of two: a * N is exact).

    spec: (3, k, N // 2 + 1) rfft of, per cell: the mean of phi (minus its overall mean),
    the sum of the positive exterior angles of its vertices, the sum of the negative ones
    (as positive numbers); smooth: (2, k, N) the last two smoothed by [1/2, 1, 1/2]
    (cyclically); base: (k,) var(phi) + tau / N^2 sum J x (1 - x) (the constant of the
    grid identity, module doc); total, count: (k,); start: (k + 1,); pos, jump, frac: (V,)
    vertex arc lengths, exterior angles and positions within their cell, cell: (V,) int;
    polygon k's vertices are start[k]:start[k + 1]; tv: (2, k) sums of the positive and of
    the negative exterior angles per polygon; vert: (5, V) pos, jump, frac and the positive
    and negative parts of jump, stacked (one gather moves them all).
    """

    N: int
    spec: np.ndarray
    smooth: np.ndarray
    base: np.ndarray
    total: np.ndarray
    count: np.ndarray
    start: np.ndarray
    pos: np.ndarray
    jump: np.ndarray
    frac: np.ndarray
    cell: np.ndarray
    tv: np.ndarray
    vert: np.ndarray

    @classmethod
    def of(cls, funcs: Sequence[TurningFunction], N: int) -> "Grid":
        st = Stacked.of(funcs)
        mean, var = st.moments()
        cells = _cell_means(st, mean, N)
        inside = np.arange(st.jumps.shape[1])[None, :] < st.count[:, None]
        pos, jump = st.breaks[:, :-1][inside], st.jumps[inside]
        cell = np.floor(pos * N).astype(np.int64)
        frac = pos * N - cell
        jplus, jminus = np.maximum(jump, 0.0), np.maximum(-jump, 0.0)
        sums = np.stack([_cell_sums(st.count, cell, jplus, N), _cell_sums(st.count, cell, jminus, N)])
        smooth = 0.5 * np.roll(sums, 1, axis=2) + sums + 0.5 * np.roll(sums, -1, axis=2)
        spec = np.fft.rfft(np.concatenate([cells[None], sums]), axis=2)
        corner = np.bincount(np.repeat(np.arange(len(funcs)), st.count), jump * frac * (1.0 - frac), len(funcs))
        base = var + st.total * corner / (N * N)
        return cls(N, spec, smooth, base, st.total, st.count, np.concatenate([[0], np.cumsum(st.count)]), pos, jump,
                   frac, cell, sums.sum(axis=2), np.stack([pos, jump, frac, jplus, jminus]))


@dataclass
class Table:
    """A Grid's polygons laid out for lookups by cell, as the B side of the bound and the
    table side of the local sweeps.

    cspec: (3, k, N // 2 + 1) conjugate spectra scaled so that the inverse FFT of
    sum_c specA[c] * cspec[c] is the bound M (module doc); each polygon's vertices appear
    three times, at arc lengths pos - 2, pos - 1, pos (vert: (3, 3V) arc length, exterior
    angle, position in the cell), so the vertices of any run of up to 2N cells are one
    contiguous range; look: (k * S, 4), S = 3N + 1: at row k S + c + 2N, for the extended
    cell c in [-2N, N) of polygon k, its first vertex, the next cell's first vertex (as
    floats, exact) and Grid.smooth there; base, total, count: (k,) as in the Grid.
    """

    cspec: np.ndarray
    base: np.ndarray
    total: np.ndarray
    count: np.ndarray
    vert: np.ndarray
    look: np.ndarray
    stride: int

    @classmethod
    def of(cls, g: Grid) -> "Table":
        N, k = g.N, len(g.count)
        cspec = np.conj(g.spec)
        cspec[0] *= -2.0 / N
        cspec[1:] *= -(1.0 / N) * (1.0 + np.cos(TWO_PI * np.arange(N // 2 + 1) / N))  # [1/2, 1, 1/2]
        owner, first = _ragged(3 * g.count)
        rank = np.arange(len(owner)) - first[owner]
        m = g.count[owner]
        src = g.start[:-1][owner] + rank % m
        copy = rank // m - 2
        xcell = g.cell[src] + copy * N
        S = 3 * N + 1
        cnt = np.zeros((k, S), dtype=np.int64)
        np.add.at(cnt, (owner, xcell + 2 * N + 1), 1)
        ptr = np.cumsum(cnt, axis=1).reshape(-1) + np.repeat(3 * g.start[:-1], S)
        q = np.zeros((k, S, 2))
        q[:, :3 * N] = np.tile(g.smooth, 3).transpose(1, 2, 0)
        look = np.empty((k * S, 4))
        look[:, 0] = ptr
        look[:-1, 1] = ptr[1:]
        look[-1, 1] = ptr[-1]
        look[:, 2:] = q.reshape(-1, 2)
        return cls(cspec, g.base, g.total, g.count, np.stack([g.pos[src] + copy, g.jump[src], g.frac[src]]), look, S)


def _bound_block(X: Grid, Y: Table, rows: np.ndarray, scratch: Scratch) -> np.ndarray:
    """(r, c, N) the bound M(d) of X polygons ``rows`` against every Y polygon, for every
    grid shift d / N: the minimum of h over a cell is at least min(M(d), M(d + 1))."""
    N, r, c = X.N, len(rows), Y.cspec.shape[1]
    prod = scratch.get("prod", (r, c, N // 2 + 1), complex)
    # The constant of the grid identity, through the zero frequency (irfft divides by N).
    const = N * (X.base[rows, None] + Y.base[None, :] - X.total[rows, None] * Y.total[None, :] / (6.0 * N * N))
    spectrum_products(X.spec, Y.cspec, rows.astype(np.int64), const, prod)
    return _irfft_rows(prod.reshape(r * c, -1), N).reshape(r, c, N)


def _sweep_windows(GA: Grid, TA: Table, GB: Grid, TB: Table, ia, ib, d0, d1, m0, m1, scratch: Scratch) -> np.ndarray:
    """(q,) exact minima of the windows (A polygon ia, B polygon ib, cells d0 .. d1, bound
    m0, m1 at both ends), each swept from its polygon with fewer vertices (h_AB(t) =
    h_BA(-t)): turning_kernels.window_minima."""
    N = GA.N
    out = np.empty(len(ia))
    flip = GA.count[ia] > GB.count[ib]
    for side in (False, True):
        sel = np.nonzero(flip == side)[0]
        if not len(sel):
            continue
        if side:  # cells d0 .. d1 of t are -d1 - 1 .. -d0 - 1 of -t
            X, Y, ix, iy = GB, TA, ib[sel], ia[sel]
            e0 = (N - 1 - d1[sel]) % N
            e1, n0, n1 = e0 + (d1[sel] - d0[sel]), m1[sel], m0[sel]
        else:
            X, Y, ix, iy = GA, TB, ia[sel], ib[sel]
            e0, e1, n0, n1 = d0[sel], d1[sel], m0[sel], m1[sel]
        got = np.empty(len(sel))
        window_minima(X.vert, X.cell, X.start, Y.vert, Y.look, Y.stride, N, ix.astype(np.int64),
                      iy.astype(np.int64), e0.astype(np.int64), e1.astype(np.int64), n0, n1,
                      X.total[ix] * Y.total[iy], max(1, int(Y.count.max())), got)
        out[sel] = got
    return out


def _full_sweeps(fa: List[TurningFunction], fb: List[TurningFunction], ia: np.ndarray, ib: np.ndarray,
                 scratch: Scratch) -> np.ndarray:
    """(q,) exact min of h of pairs (fa[ia], fb[ib]) at all their critical shifts."""
    return np.array([full_sweep(fa[a], fb[b]) for a, b in zip(ia, ib)])


def _bound_pairs(GA: Grid, TB: Table, ia: np.ndarray, ib: np.ndarray) -> np.ndarray:
    """(q, N) the bound M of the pairs (ia, ib) (q,), as in :func:`_bound_block`."""
    N = GA.N
    prod = GA.spec[0][ia] * TB.cspec[0][ib] + GA.spec[1][ia] * TB.cspec[1][ib] + GA.spec[2][ia] * TB.cspec[2][ib]
    prod[:, 0] += N * (GA.base[ia] + TB.base[ib] - GA.total[ia] * TB.total[ib] / (6.0 * N * N))
    return _irfft_rows(prod, N)


def _irfft_rows(spectra: np.ndarray, N: int) -> np.ndarray:
    """(q, N) the inverse real FFTs of the rows of ``spectra`` (q, N // 2 + 1) complex
    (overwritten), in the kernel threads (see FFT_ROWS_PER_THREAD's comment). Each row's
    transform is the same whichever thread does it."""
    out = np.empty((len(spectra), N))

    def run(lo: int, hi: int) -> None:
        out[lo:hi] = scipy.fft.irfft(spectra[lo:hi], n=N, axis=1, overwrite_x=True, workers=1)

    in_parallel(len(spectra), run, min_part=FFT_ROWS_PER_THREAD)
    return out


def large_matrix(GA: Grid, TA: Table, GB: Grid, TB: Table, fa, fb, tol: float, check_cancel, report,
                  scratch: Scratch) -> np.ndarray:
    """(na, nb) h of every A polygon against every B polygon, each within ``tol`` in
    distance of the exact minimum (module doc). ``check_cancel()`` runs between blocks,
    ``report(pairs)`` after each (half a pair for the bound, half for the sweeps)."""
    N, na, nb = GA.N, len(GA.count), len(GB.count)
    thr = np.empty(na * nb)
    found = []  # per block: (pair, d0, d1, M at d0, M at d1 + 1)
    step = max(1, BOUND_BLOCK // (nb * N))
    for lo in range(0, na, step):
        check_cancel()
        rows = np.arange(lo, min(lo + step, na))
        M = _bound_block(GA, TB, rows, scratch).reshape(-1, N)
        pairs = np.arange(len(M))
        dmin = M.argmin(axis=1)
        # A first threshold with room for the usual gap between the bound and the exact
        # minimum; a pair whose exact minimum lands above it gets a second pass below.
        slack = (SLACK_FACTOR / N) * (np.outer(GA.tv[0][rows], GB.tv[0]) + np.outer(GA.tv[1][rows], GB.tv[1])).ravel()
        t = _threshold(M[pairs, dmin] + slack, tol)
        wp, d0, d1 = candidate_windows(M, np.full(len(M), -np.inf), t, dmin, WINDOW_GAP)
        found.append((wp + lo * nb, d0, d1, M[wp, d0], M[wp, (d1 + 1) % N]))
        thr[lo * nb:lo * nb + len(M)] = t
        report(0.5 * len(M))
    best = np.full(na * nb, np.inf)
    swept = np.zeros(na * nb, dtype=bool)
    _sweep_candidates(GA, TA, GB, TB, fa, fb, *(np.concatenate(x) for x in zip(*found)), best, swept, check_cancel,
                      report, scratch)
    # Second pass: the grid points between the first threshold and the one the exact
    # minimum found calls for.
    need = _threshold(best, tol)
    fail = np.nonzero((need > thr) & ~swept)[0]
    if len(fail):
        M = _bound_pairs(GA, TB, fail // nb, fail % nb)
        wq, d0, d1 = candidate_windows(M, thr[fail], need[fail], np.full(len(fail), -1), WINDOW_GAP)
        if len(wq):
            _sweep_candidates(GA, TA, GB, TB, fa, fb, fail[wq], d0, d1, M[wq, d0], M[wq, (d1 + 1) % N], best, swept,
                              check_cancel, lambda pairs: None, scratch)
    return best.reshape(na, nb)


def _sweep_candidates(GA, TA, GB, TB, fa, fb, wp, d0, d1, m0, m1, best, swept, check_cancel, report,
                      scratch: Scratch):
    """Lowers best (na nb,) to the exact minima of the windows (pair wp = a nb + b, cells
    d0 .. d1, bound m0, m1 at both ends); a pair whose windows cover more than
    FULL_SWEEP_FRACTION of the circle is swept whole instead (and flagged in ``swept``)."""
    N, nb = GA.N, len(GB.count)
    width = np.bincount(wp, d1 - d0 + 1, len(best))
    whole = np.nonzero((width > FULL_SWEEP_FRACTION * N) & ~swept)[0]
    keep = ~np.isin(wp, whole) & ~swept[wp]
    wp, d0, d1, m0, m1 = wp[keep], d0[keep], d1[keep], m0[keep], m1[keep]
    chunk = max(1, len(wp) // 8 + 1)
    for lo in range(0, len(wp), chunk):
        check_cancel()
        s = slice(lo, lo + chunk)
        hw = _sweep_windows(GA, TA, GB, TB, wp[s] // nb, wp[s] % nb, d0[s], d1[s], m0[s], m1[s], scratch)
        np.minimum.at(best, wp[s], hw)
        report(0.5 * len(best) * (min(lo + chunk, len(wp)) - lo) / len(wp))
    if not len(wp):
        report(0.5 * len(best))
    if len(whole):
        best[whole] = _full_sweeps(fa, fb, whole // nb, whole % nb, scratch)
        swept[whole] = True


def _threshold(h: np.ndarray, tol: float) -> np.ndarray:
    """(k,) the level below which a grid point must be swept: (sqrt(h) - tol)^2, plus a
    margin for the rounding of the bound (about 1e-13)."""
    return np.maximum(np.sqrt(np.maximum(h, 0.0)) - tol, 0.0) ** 2 + 1e-11


def grid_size(samples: int) -> int:
    """The bounded grid's N: ``samples`` rounded up to a power of two (so a * N is exact)."""
    return 1 << max(3, int(samples - 1).bit_length())

