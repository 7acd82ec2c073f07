"""Turning-function distance between closed polygons (Arkin et al. 1991).

A polygon's turning function theta(s) maps normalised arc length s in [0, 1) to the
direction of the edge at s: it starts at the first edge's direction and grows by each
exterior angle, by 2 pi over a counter-clockwise loop, and extends past 1 by
theta(s + 1) = theta(s) + tau (tau = total turning). The distance is

    d(A, B) = sqrt( min_{t, c} integral_0^1 (thetaA(s + t) - thetaB(s) + c)^2 ds ),

invariant to translation, rotation, scale and the choice of starting vertex. For a fixed
shift t the best rotation is c* = -mean(thetaA(. + t) - thetaB), leaving
h(t) = integral f^2 - (integral f)^2 with f(s) = thetaA(s + t) - thetaB(s).

Two versions:
- :func:`turning_distance_exact`: integral f^2 is piecewise *linear* in t between the
  critical shifts where a vertex of A meets a vertex of B (its t-derivative only changes
  when a breakpoint crosses another), and integral f is linear in t everywhere (the 2 pi
  jump adds tau * t), so h is concave between events and its minimum lies at an event.
  Evaluating h exactly at all O(mn) events gives the exact optimum.
- :func:`turning_distance_matrix`: for many pairs at once. Both functions are sampled
  (cell averages) at N uniform arc lengths; with phi(s) = theta(s) - tau s (periodic),
  h(t) = var(phiA) + var(phiB) - 2 cov(phiA(. + t), phiB), and the circular
  cross-correlation for all N shifts comes from one FFT product (the integrals of phi
  and phi^2 are exact; only the correlation is sampled). The grid optimum is then
  refined with exact evaluations at nearby events: all vertices of small polygons (the
  coarse level; tested equal to the exact distance), the sharpest corners of large ones.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import List, Optional, Sequence

import numpy as np

TWO_PI = 2.0 * np.pi


@dataclass
class TurningFunction:
    """A step function on [0, 1).

    breaks: (n + 1,) arc-length breakpoints, breaks[0] = 0, breaks[-1] = 1;
    values: (n,) direction of edge i on [breaks[i], breaks[i+1]);
    total: total turning tau (2 pi for a simple counter-clockwise polygon).
    jumps: (n,) exterior angle at vertex i (between edge i-1 and edge i), jumps[0]
    included the wrap from the last edge.
    """

    breaks: np.ndarray
    values: np.ndarray
    total: float
    jumps: np.ndarray

    @property
    def n(self) -> int:
        return int(len(self.values))


def clean_polygon(poly: np.ndarray, tol: float = 1e-12) -> np.ndarray:
    """(n, 2) -> (k, 2): drops repeated vertices (zero-length edges, a closing copy)."""
    p = np.asarray(poly, dtype=float).reshape(-1, 2)
    if len(p) == 0:
        return p
    scale = max(float(np.ptp(p, axis=0).max()), 1e-300)
    nxt = np.roll(p, -1, axis=0)
    keep = np.linalg.norm(nxt - p, axis=1) > tol * scale
    if not keep.any():
        return p[:1]
    return p[keep]


def mirror_polygon(poly: np.ndarray) -> np.ndarray:
    """(n, 2) -> (n, 2): x -> -x, order reversed so the result stays counter-clockwise."""
    p = np.array(poly, dtype=float).reshape(-1, 2)
    p[:, 0] = -p[:, 0]
    return p[::-1].copy()


def signed_area(poly: np.ndarray) -> float:
    """Shoelace area of (n, 2), positive when counter-clockwise."""
    x, y = poly[:, 0], poly[:, 1]
    return 0.5 * float(np.dot(x, np.roll(y, -1)) - np.dot(np.roll(x, -1), y))


def turning_function(poly: np.ndarray) -> TurningFunction:
    """Turning function of a closed polygon (n, 2), n >= 3 distinct vertices.

    A clockwise polygon is reversed first, so every simple polygon turns by +2 pi (the
    FFT version relies on equal total turning).
    """
    p = clean_polygon(poly)
    if len(p) >= 3 and signed_area(p) < 0:
        p = p[::-1]
    if len(p) < 3:
        raise ValueError(f"a turning function needs a polygon of at least 3 distinct vertices, got {len(p)}")
    edges = np.roll(p, -1, axis=0) - p
    lengths = np.linalg.norm(edges, axis=1)
    direction = np.arctan2(edges[:, 1], edges[:, 0])
    # Exterior angle at the start of each edge, in (-pi, pi].
    turn = direction - np.roll(direction, 1)
    turn = (turn + np.pi) % TWO_PI - np.pi
    values = direction[0] + np.concatenate([[0.0], np.cumsum(turn[1:])])
    total = float(turn.sum())
    breaks = np.concatenate([[0.0], np.cumsum(lengths)]) / lengths.sum()
    breaks[-1] = 1.0
    return TurningFunction(breaks=breaks, values=values, total=total, jumps=turn)


# ---------------------------------------------------------------- exact
def _extended(tf: TurningFunction):
    """Knots (2n + 1,) on [0, 2] and the antiderivatives of theta and theta^2 there."""
    b = tf.breaks
    knots = np.concatenate([b[:-1], b + 1.0])
    vals = np.concatenate([tf.values, tf.values + tf.total])
    widths = np.diff(knots)
    F = np.concatenate([[0.0], np.cumsum(vals * widths)])
    G = np.concatenate([[0.0], np.cumsum(vals * vals * widths)])
    return knots, F, G


def shift_objective(A: TurningFunction, B: TurningFunction, t: np.ndarray) -> np.ndarray:
    """h(t) = min_c integral (thetaA(s + t) - thetaB(s) + c)^2 ds, exactly, for shifts t (k,) in [0, 1)."""
    t = np.asarray(t, dtype=float)
    knots, F, G = _extended(A)
    wb = np.diff(B.breaks)
    sb1 = float(B.values @ wb)
    sb2 = float((B.values * B.values) @ wb)
    out = np.empty(t.shape)
    flat_t, flat_out = t.ravel(), out.ravel()
    chunk = max(1, 2_000_000 // (len(B.breaks) + 2))
    for lo in range(0, len(flat_t), chunk):
        tt = flat_t[lo:lo + chunk]
        sa1 = np.interp(1.0 + tt, knots, F) - np.interp(tt, knots, F)
        sa2 = np.interp(1.0 + tt, knots, G) - np.interp(tt, knots, G)
        Fb = np.interp(B.breaks[None, :] + tt[:, None], knots, F)  # (k, m + 1)
        cross = np.diff(Fb, axis=1) @ B.values
        flat_out[lo:lo + chunk] = sa2 - 2.0 * cross + sb2 - (sa1 - sb1) ** 2
    return np.maximum(out, 0.0)


def critical_shifts(A: TurningFunction, B: TurningFunction) -> np.ndarray:
    """(n m,) shifts in [0, 1) where a vertex of A (shifted by -t) lands on a vertex of B."""
    t = (A.breaks[:-1][:, None] - B.breaks[:-1][None, :]) % 1.0
    return np.unique(t.ravel())


def turning_distance_exact(P: np.ndarray, Q: np.ndarray) -> float:
    """Exact turning-function distance between polygons P (n, 2) and Q (m, 2).

    O(n m) candidate shifts, each evaluated exactly in O(m): the optimum is the smallest.
    """
    A, B = turning_function(P), turning_function(Q)
    h = shift_objective(A, B, critical_shifts(A, B))
    return float(np.sqrt(h.min()))


# ---------------------------------------------------------------- fast, batched
@dataclass
class SampledTurning:
    """Turning functions of a list of polygons, ready for batched comparison.

    spectra: (k, N // 2 + 1) complex rfft of the cell-averaged phi = theta - tau s;
    var: (k,) variance of phi over [0, 1) (exact); corners: (k, K) arc lengths of the
    K sharpest vertices (repeats when a polygon has fewer); functions: the exact ones.
    """

    spectra: np.ndarray
    var: np.ndarray
    mean: np.ndarray
    corners: np.ndarray
    functions: List[TurningFunction]
    samples: int
    n_corners: Optional[np.ndarray] = None  # (k,) real (not repeated) entries of each corners row

    def corners_masked(self, idx: np.ndarray, K: int):
        """((len(idx), K) corner arc lengths, (len(idx), K) bool: a real corner, not padding)."""
        c = self.corners[idx, :K]
        if self.n_corners is None:
            return c, None
        return c, np.arange(K)[None, :] < self.n_corners[idx][:, None]


def sample_turning(funcs: Sequence[TurningFunction], samples: int = 256, corners: int = 6) -> SampledTurning:
    """Samples turning functions, periodic part phi = theta - tau s (see module doc)."""
    polys = list(funcs)
    N = int(samples)
    grid = np.arange(N + 1) / N
    cells = np.empty((len(polys), N))
    var = np.empty(len(polys))
    mean = np.empty(len(polys))
    corner_s = np.empty((len(polys), corners))
    for k, tf in enumerate(funcs):
        b, v, tau = tf.breaks, tf.values, tf.total
        w = np.diff(b)
        # Antiderivative of phi = theta - tau s at the breakpoints, then at the grid.
        Phi = np.concatenate([[0.0], np.cumsum(v * w)]) - 0.5 * tau * b * b
        # theta is piecewise constant, so integral theta is piecewise linear: exact interp.
        Ftheta = np.concatenate([[0.0], np.cumsum(v * w)])
        Fg = np.interp(grid, b, Ftheta) - 0.5 * tau * grid * grid
        cells[k] = np.diff(Fg) * N
        m1 = Phi[-1]
        # integral of phi^2 = integral (v - tau s)^2 over each piece, in closed form.
        s0, s1 = b[:-1], b[1:]
        m2 = np.sum(v * v * w - v * tau * (s1 ** 2 - s0 ** 2) + tau * tau * (s1 ** 3 - s0 ** 3) / 3.0)
        mean[k], var[k] = m1, m2 - m1 * m1
        order = np.argsort(-np.abs(tf.jumps))[:corners]
        # Polygons with fewer vertices repeat their last corner: a repeat finds the same
        # events again, harmless, and keeps rows sorted-able without a mask.
        picks = b[:-1][order]
        corner_s[k] = np.concatenate([picks, np.full(corners - len(picks), picks[-1])]) if len(picks) < corners else picks
    spectra = np.fft.rfft(cells, axis=1)
    return SampledTurning(spectra, var, mean, corner_s, list(funcs), N,
                          np.array([min(tf.n, corners) for tf in polys], dtype=np.int64))


class ExactTable:
    """Exact h(t) for many (A, B, t) at once, in a few numpy calls.

    Every A's extended antiderivatives are laid end to end on one axis (polygon k on
    [3k, 3k + 2]) so a single np.interp serves all pairs; B's breakpoints are padded with
    zero-width pieces to a common length.
    """

    def __init__(self, fa: List[TurningFunction], fb: List[TurningFunction]):
        knots, F, G = [], [], []
        base = 0.0
        for k, tf in enumerate(fa):
            kn, f, g = _extended(tf)
            knots.append(kn + 3.0 * k)
            F.append(f + base)  # offsets keep F increasing; only in-polygon differences are used
            G.append(g)
            base = F[-1][-1]
        self.knots, self.F, self.G = np.concatenate(knots), np.concatenate(F), np.concatenate(G)
        mB = max(len(tf.breaks) for tf in fb)
        self.bb = np.ones((len(fb), mB))
        self.bv = np.zeros((len(fb), mB - 1))
        self.sb1 = np.empty(len(fb))
        self.sb2 = np.empty(len(fb))
        self.nb = np.array([len(tf.breaks) for tf in fb], dtype=np.int64)  # breakpoints of each B
        for k, tf in enumerate(fb):
            n = len(tf.breaks)
            self.bb[k, :n] = tf.breaks
            self.bv[k, :n - 1] = tf.values
            w = np.diff(tf.breaks)
            self.sb1[k] = tf.values @ w
            self.sb2[k] = (tf.values ** 2) @ w

    def __call__(self, ia: np.ndarray, ib: np.ndarray, t: np.ndarray) -> np.ndarray:
        """(q,) exact h for pairs (ia, ib) (q,) at shifts t (q,) in [0, 1)."""
        out = np.empty(len(t))
        # Candidates are grouped by B's size so the padding only reaches the group's largest.
        size = self.nb[ib]
        group = np.ceil(np.log(np.maximum(size, 2)) / np.log(1.25)).astype(np.int64)
        for g in np.unique(group):
            idx = np.nonzero(group == g)[0]
            m = int(size[idx].max())
            out[idx] = self._eval(ia[idx], ib[idx], t[idx], m)
        return np.maximum(out, 0.0)

    def _eval(self, ia, ib, t, m):
        out = np.empty(len(t))
        chunk = max(1, 2_000_000 // m)
        kn, F, G = self.knots, self.F, self.G
        bb, bv = self.bb[:, :m], self.bv[:, :m - 1]
        for lo in range(0, len(t), chunk):
            sl = slice(lo, lo + chunk)
            off = 3.0 * ia[sl] + t[sl]
            sa1 = np.interp(off + 1.0, kn, F) - np.interp(off, kn, F)
            sa2 = np.interp(off + 1.0, kn, G) - np.interp(off, kn, G)
            Fb = np.interp(bb[ib[sl]] + off[:, None], kn, F)
            cross = np.einsum("qm,qm->q", Fb[:, 1:] - Fb[:, :-1], bv[ib[sl]])
            out[sl] = sa2 - 2.0 * cross + self.sb2[ib[sl]] - (sa1 - self.sb1[ib[sl]]) ** 2
        return out


def _events_near(t0: np.ndarray, ca: np.ndarray, cb_sorted: np.ndarray, ib: np.ndarray, reach: float):
    """Critical shifts (a_i - b_j) mod 1 within ``reach`` of shifts t0.

    t0: (p, R) shifts per pair; ca: (p, K) A corner arc lengths; cb_sorted: (nb, K) B
    corner arc lengths, each row sorted; ib: (p,) B polygon of each pair. For every A
    corner only the B corners just before and after a_i - t0 can give a nearby event, so
    they are found by one search in all B rows laid end to end (row k offset by 2k).
    Returns (pair index (c,), shift (c,)).
    """
    valid = None
    if isinstance(ca, tuple):  # (corners, mask of real corners): padding finds no events
        ca, valid = ca
    p, R = t0.shape
    K = ca.shape[1]
    nbk = cb_sorted.shape[1]
    flat = (cb_sorted + 2.0 * np.arange(len(cb_sorted))[:, None]).ravel()
    u = (ca[:, None, :] - t0[:, :, None]) % 1.0  # (p, R, K): where a B corner should be
    pos = np.searchsorted(flat, u + 2.0 * ib[:, None, None]) - (ib * nbk)[:, None, None]
    out_p, out_t = [], []
    for k in (pos % nbk, (pos - 1) % nbk):  # the B corners after and before (cyclically)
        b = cb_sorted[ib[:, None, None], k]
        t = (ca[:, None, :] - b) % 1.0
        d = (t - t0[:, :, None] + 0.5) % 1.0 - 0.5
        near = np.abs(d) <= reach
        if valid is not None:
            near &= valid[:, None, :]
        pi, ri, ki = np.nonzero(near)
        out_p.append(pi)
        out_t.append(t[pi, ri, ki])
    return np.concatenate(out_p), np.concatenate(out_t)


def _refine(hg: np.ndarray, ia: np.ndarray, ib: np.ndarray, ca: np.ndarray, cb_sorted: np.ndarray, basins: int,
            window: float, with_grid: bool, exact: "ExactTable") -> np.ndarray:
    """(p,) best exact h over candidate shifts for pairs (ia, ib), inf where none.

    hg: (p, N) grid objective of the pairs; the candidates are the critical shifts
    between the corners ca (p, K) and cb_sorted (rows of B) lying within ``window`` cells
    of one of the ``basins`` lowest local minima of hg, plus (``with_grid``) the grid
    shifts of those minima themselves.
    """
    p, N = hg.shape
    if basins <= 1:
        t0 = (hg.argmin(axis=1) / N)[:, None]
        valid = np.ones((p, 1), dtype=bool)
    else:
        R = min(int(basins), N)
        is_min = (hg <= np.roll(hg, 1, axis=1)) & (hg <= np.roll(hg, -1, axis=1))
        score = np.where(is_min, hg, np.inf)
        top = np.argpartition(score, R - 1, axis=1)[:, :R]
        valid = np.isfinite(np.take_along_axis(score, top, axis=1))
        t0 = top / N
    pi, tq = _events_near(t0, ca, cb_sorted, ib, window / N)
    if with_grid:
        gp, gr = np.nonzero(valid)
        pi, tq = np.concatenate([pi, gp]), np.concatenate([tq, t0[gp, gr]])
    best = np.full(p, np.inf)
    if len(pi):
        np.minimum.at(best, pi, exact(ia[pi], ib[pi], tq))
    return best


def turning_distance_matrix(polys_a: Sequence[np.ndarray], polys_b: Sequence[np.ndarray], samples: int = 256,
                            mirror: bool = False, refine_max_vertices: int = 16, basins: int = 3,
                            window: float = 3.0, large_corners: int = 6, progress=None,
                            cancel=None) -> np.ndarray:
    """(na, nb) turning distances between every polygon of ``polys_a`` and of ``polys_b``.

    mirror: compare each A polygon mirrored (x -> -x, order reversed) instead.
    samples: N, the number of uniform arc-length cells of the FFT search.
    Small pairs (both polygons with <= ``refine_max_vertices`` vertices, e.g. the coarse
    seam-corner polygons): the ``basins`` lowest local minima of the grid objective are
    re-evaluated exactly at the grid shift and at every critical shift within ``window``
    cells; the result is the best exact value, an achievable objective that equals the
    exact optimum whenever the optimum's basin is among those kept (agreement with
    :func:`turning_distance_exact` is tested to 1e-3).
    Large pairs: the grid estimate, lowered to the exact value at the critical shifts of
    the ``large_corners`` sharpest vertices of each polygon near the best grid shift
    when that is smaller (corners aligning is where the objective has its sharpest
    minima, which the grid misses by up to a cell). This is an estimate (see bench for
    its error), not a bound.
    Assumes both polygons turn by the same total (2 pi for simple counter-clockwise
    boundaries), which makes phi periodic.
    """
    from ..progress import check

    na, nb = len(polys_a), len(polys_b)
    if na == 0 or nb == 0:
        return np.zeros((na, nb))
    fa = [turning_function(mirror_polygon(p) if mirror else p) for p in polys_a]
    fb = [turning_function(p) for p in polys_b]
    small_a = np.array([tf.n <= refine_max_vertices for tf in fa])
    small_b = np.array([tf.n <= refine_max_vertices for tf in fb])
    # Corner lists: every vertex of a refined polygon, the sharpest few of the others.
    K = max([tf.n for tf, s in zip(fa, small_a) if s] + [tf.n for tf, s in zip(fb, small_b) if s] + [1])
    KL = max(0, int(large_corners))
    SA = sample_turning(fa, samples, max(K, KL, 1))
    SB = sample_turning(fb, samples, max(K, KL, 1))
    N = SA.samples
    exact = ExactTable(fa, fb)
    cb_small = np.sort(SB.corners[:, :K], axis=1)
    cb_large = np.sort(SB.corners[:, :KL], axis=1) if KL > 0 else None
    h = np.empty((na, nb))
    cB = np.conj(SB.spectra)
    rows = max(1, 1_000_000 // (nb * N))
    # A polygons in order of vertex count: a block's corner arrays are only as wide as
    # its largest small polygon (the coarse level's counts vary from 3 to ~17).
    n_a = np.array([tf.n for tf in fa])
    order = np.argsort(np.where(small_a, n_a, K), kind="stable")
    for lo in range(0, na, rows):
        check(cancel)
        hi = min(na, lo + rows)
        blk = order[lo:hi]
        prod = SA.spectra[blk, None, :] * cB[None, :, :]
        corr = np.fft.irfft(prod, n=N, axis=2) / N  # (r, nb, N): sum_k a[k+d] b[k] / N
        hg = (SA.var[blk, None, None] + SB.var[None, :, None]
              - 2.0 * (corr - SA.mean[blk, None, None] * SB.mean[None, :, None]))
        h[blk] = np.maximum(hg.min(axis=2), 0.0)
        both = small_a[blk, None] & small_b[None, :]
        ra, rb = np.nonzero(both)
        if len(ra):
            ia = blk[ra]
            kb = max(1, min(K, int(n_a[ia].max())))
            h[ia, rb] = _refine(hg[ra, rb], ia, rb, SA.corners_masked(ia, kb), cb_small, basins, window, True,
                                exact)
        ra, rb = np.nonzero(~both)
        if len(ra) and KL > 0:
            ia = blk[ra]
            he = _refine(hg[ra, rb], ia, rb, SA.corners_masked(ia, KL), cb_large, 1, 1.0, False, exact)
            h[ia, rb] = np.minimum(h[ia, rb], he)
        if progress is not None:
            progress(hi / na, "turning distances")
    return np.sqrt(h)
