"""Turning-function distance between closed polygons (Arkin et al. 1991).

A polygon's turning function theta(s) maps normalised arc length s in [0, 1) to the
direction of the edge at s: it starts at the first edge's direction and grows by each
exterior angle, by 2 pi over a counter-clockwise loop, and extends past 1 by
theta(s + 1) = theta(s) + tau (tau = total turning). The distance is

    d(A, B) = sqrt( min_{t, c} integral_0^1 (thetaA(s + t) - thetaB(s) + c)^2 ds ),

invariant to translation, rotation, scale and the choice of starting vertex. For a fixed
shift t the best rotation is c* = -mean(thetaA(. + t) - thetaB), leaving
h(t) = integral f^2 - (integral f)^2 with f(s) = thetaA(s + t) - thetaB(s).

Evaluations:
- :func:`turning_distance_exact` (the reference): integral f^2 is piecewise *linear* in t
  between the critical shifts where a vertex of A meets a vertex of B (its t-derivative
  only changes when a breakpoint crosses another), and integral f is linear in t
  everywhere (the 2 pi jump adds tau * t), so h is concave between events and its minimum
  lies at an event. Evaluating h exactly at all O(nm) events gives the exact optimum.
- :func:`turning_distance_matrix`, small pairs (both polygons with few vertices once their
  straight vertices are dropped: the coarse level, resampled straight-edged outlines),
  exact, all pairs at once. With phi(s) = theta(s) - tau s (periodic when both polygons
  turn by the same tau), phi' = sum_i J_i delta(s - a_i) - tau (J_i the exterior angle at
  vertex a_i), so phi's Fourier coefficients are sum_i J_i exp(-2 pi i k a_i) / (2 pi i k)
  and, summing the series,

      h(t) = var(phiA) + var(phiB) - sum_{i,j} w_ij B2({t - t_ij}),
      t_ij = (a_i - b_j) mod 1,  w_ij = JA_i JB_j,  B2(x) = x^2 - x + 1/6,

  a parabola (curvature -2 tau^2) plus hinges at the events, convex where w_ij > 0. With
  the events of a pair sorted, h at the k-th event is, exactly (c0 = var(phiA) +
  var(phiB); W_k, V_k: running sums of w and w t up to k; tau^2 = sum w, S1 = sum w t,
  S2 = sum w t^2),

      h_k = c0 - tau^2 / 6 - S2 + S1 + t_k (2 S1 - tau^2 - tau^2 t_k) + 2 (t_k W_k - V_k),

  so one sort and two running sums per pair give h at every critical shift: the exact
  optimum, in O(nm log nm) instead of the reference's O(n m^2). Mirroring A only moves
  its vertices to -a_i (the exterior angles stay), so both placements share the weights.
  Compiled (turning_kernels.pair_sweeps: a bucket sort per pair, rows in parallel): the
  coarse level of a 300 x 300 design, both placements, in about 0.1 s (numpy: 0.45 s).
- :func:`turning_distance_matrix`, large pairs (the fine boundaries), within a tolerance
  (1e-3 by default): never below the exact distance, at most the tolerance above it (up to
  rounding, about 1e-13 in h). On N cells of width 1/N (N a power of two, so a * N is
  exact), with cell means of phi and each vertex's cell alpha_i and position x_i in it,

      h(d / N) = hN(d) - (2 / N) sum_{alpha_i - beta_j = d} w_ij (min(x_i, y_j) - x_i y_j)

  exactly, hN(d) = var(phiA) + var(phiB) - (2 / N) sum_k meanA_{k+d} meanB_k
  + tauA sum JA x (1 - x) / N^2 + tauB sum JB y (1 - y) / N^2 - tauA tauB / (6 N^2): the
  grid correlation of the cell means, corrected by the vertex pairs on the diagonal d of
  cells (the cell-mean residuals of two step functions overlap only there). As
  0 <= min(x, y) - x y <= 1/4, h(d / N) >= hN(d) - P(d) / (2 N), P(e) the sum of the
  positive w_ij with alpha_i - beta_j = e; between two grid shifts h is concave but for its
  convex hinges, each dipping below the chord by at most w / (2 N), and the events of cell
  [d / N, (d + 1) / N] lie on the diagonals d and d + 1. Hence over that cell

      h >= min(M(d), M(d + 1)),  M(e) = hN(e) - (P(e - 1) / 2 + P(e) + P(e + 1) / 2) / N,

  and M for all shifts of many pairs is one inverse FFT of three spectrum products (the
  cell means; the cell sums of the positive exterior angles; of the negative ones, as
  convex-convex and concave-concave pairs make P). Every cell next to a shift with
  M < (sqrt(h_best) - tol)^2 is then swept exactly, h_best the best exact value found
  (first against the grid minimum plus a typical slack, then once more if the exact
  minimum calls for it): h at a window's two ends from the identity (the vertex pairs of
  the two end diagonals), and at each event inside from the sorted events,

      h(t0 + u) = h(t0) + s u - tau^2 u^2 + 2 sum_{u_l <= u} w_l (u - u_l),

  s fixed by the far end. Each swept value is h at a real shift and every shift left out
  has h >= (sqrt(h_best) - tol)^2, so 0 <= d_found - d_exact <= tol. A pair whose bound
  leaves more than a quarter of the circle (very jagged polygons) is swept whole.
  Measured on four real designs, all 2 x 90 000 pairs each against the full sweep: max
  error 3e-12 (the optimum is nearly always in the first windows). The windows (about
  1.2 per pair, 5 cells wide, 105 events) are found and swept by compiled kernels
  (turning_kernels.py, in threads): the fine level of a 300 x 300 design with outlines
  of 30-140 vertices takes 1.3-1.6 s wall (2-2.5 s CPU), 160-vertex outlines 2.2 s; the
  numpy sweeps took 4-6 s.
  This is the segment distance's path (segment_distance.LARGE_TOLERANCE).
- ``tolerance=None``: the former estimate on the same grid, both functions sampled (cell
  averages) and the circular cross-correlation for all N shifts from one FFT product; the
  grid optimum is then lowered to the exact value at the critical shifts of the sharpest
  corners near it when that is smaller: not a bound (measured on the same pairs: max error
  7e-3 to 1.3e-2, mean 4e-4 to 1.3e-3, 16-51% of the pairs off by more than 1e-3).
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import List, Optional, Sequence, Tuple

import numpy as np
import scipy.fft

from .turning_kernels import candidate_windows, pair_sweeps, spectrum_products, window_minima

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
    scale = max(float((p.max(axis=0) - p.min(axis=0)).max()), 1e-300)
    edge = np.empty_like(p)
    np.subtract(p[1:], p[:-1], out=edge[:-1])
    np.subtract(p[0], p[-1], out=edge[-1])
    keep = np.hypot(edge[:, 0], edge[:, 1]) > tol * scale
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
    edges = np.empty_like(p)
    np.subtract(p[1:], p[:-1], out=edges[:-1])
    np.subtract(p[0], p[-1], out=edges[-1])
    lengths = np.hypot(edges[:, 0], edges[:, 1])
    direction = np.arctan2(edges[:, 1], edges[:, 0])
    # Exterior angle at the start of each edge, in (-pi, pi].
    turn = np.empty_like(direction)
    np.subtract(direction[1:], direction[:-1], out=turn[1:])
    turn[0] = direction[0] - direction[-1]
    turn = (turn + np.pi) % TWO_PI - np.pi
    values = np.empty_like(direction)
    values[0] = 0.0
    np.cumsum(turn[1:], out=values[1:])
    values += direction[0]
    total = float(turn.sum())
    breaks = np.empty(len(p) + 1)
    breaks[0] = 0.0
    np.cumsum(lengths, out=breaks[1:])
    breaks /= breaks[-1]
    breaks[-1] = 1.0
    return TurningFunction(breaks=breaks, values=values, total=total, jumps=turn)


def _next_index(count: np.ndarray, width: int) -> np.ndarray:
    """(k, width) index of the next vertex, cyclically within each polygon's ``count``."""
    nxt = np.tile(np.arange(1, width + 1), (len(count), 1))
    nxt[np.arange(len(count)), count - 1] = 0
    return np.minimum(nxt, width - 1)


def turning_functions(polys: Sequence[np.ndarray]) -> List[TurningFunction]:
    """[turning_function(p) for p in polys], the arithmetic done for all polygons at once
    (padded to the longest): for a few hundred polygons the per-polygon numpy calls cost
    several times the arithmetic. Same values, same errors."""
    ps = [np.asarray(p, dtype=float).reshape(-1, 2) for p in polys]
    if not ps:
        return []
    count = np.array([len(p) for p in ps])
    if count.min() < 3:
        turning_function(ps[int(np.argmin(count))])  # raises the single-polygon error
    k, width = len(ps), int(count.max())
    rows = np.arange(k)[:, None]
    inside = np.arange(width)[None, :] < count[:, None]
    P = np.zeros((k, width, 2))
    P[inside] = np.concatenate(ps)
    # clean_polygon: drop a vertex whose edge to the next is shorter than tol x the extent.
    lo = np.where(inside[:, :, None], P, np.inf).min(axis=1)
    hi = np.where(inside[:, :, None], P, -np.inf).max(axis=1)
    scale = np.maximum((hi - lo).max(axis=1), 1e-300)
    E = P[rows, _next_index(count, width)] - P
    keep = inside & (np.hypot(E[:, :, 0], E[:, :, 1]) > 1e-12 * scale[:, None])
    count = keep.sum(axis=1)
    if count.min() < 3:
        turning_function(ps[int(np.argmin(count))])
    P = P[rows, np.argsort(~keep, axis=1, kind="stable")]  # kept vertices first, in order
    inside = np.arange(width)[None, :] < count[:, None]
    nxt = _next_index(count, width)
    area = np.where(inside, P[:, :, 0] * P[rows, nxt, 1] - P[rows, nxt, 0] * P[:, :, 1], 0.0).sum(axis=1)
    # Clockwise polygons are reversed (their first count entries).
    rev = np.where((area < 0)[:, None] & inside, count[:, None] - 1 - np.arange(width)[None, :], np.arange(width))
    P = P[rows, rev]
    E = np.where(inside[:, :, None], P[rows, nxt] - P, 0.0)
    lengths = np.hypot(E[:, :, 0], E[:, :, 1])
    direction = np.arctan2(E[:, :, 1], E[:, :, 0])
    turn = np.empty_like(direction)
    turn[:, 1:] = direction[:, 1:] - direction[:, :-1]
    turn[:, 0] = direction[:, 0] - direction[np.arange(k), count - 1]
    turn = np.where(inside, (turn + np.pi) % TWO_PI - np.pi, 0.0)
    values = np.empty_like(direction)
    values[:, 0] = 0.0
    np.cumsum(turn[:, 1:], axis=1, out=values[:, 1:])
    values += direction[:, :1]
    breaks = np.zeros((k, width + 1))
    np.cumsum(lengths, axis=1, out=breaks[:, 1:])
    breaks /= breaks[np.arange(k), count][:, None]
    total = turn.sum(axis=1)
    out = []
    for i, c in enumerate(count):
        b = breaks[i, :c + 1].copy()
        b[-1] = 1.0
        out.append(TurningFunction(breaks=b, values=values[i, :c].copy(), total=float(total[i]),
                                   jumps=turn[i, :c].copy()))
    return out


def mirrored_turning(tf: TurningFunction) -> TurningFunction:
    """The turning function of the mirrored polygon (see :func:`mirror_polygon`), from tf.

    Mirroring reverses the traversal and negates every edge direction, so the exterior
    angles come in reverse order with their signs kept (a convex corner stays convex) and
    the edge lengths are reversed. Equal to turning_function(mirror_polygon(p)) up to the
    starting vertex and a 2 pi multiple in the values, neither of which changes a distance.
    """
    n = tf.n
    widths = np.diff(tf.breaks)
    # Mirrored edge k is the original edge n - 2 - k (mod n) walked backwards.
    widths_m = np.roll(widths[::-1], -1)
    jumps = tf.jumps[::-1].copy()
    breaks = np.empty(n + 1)
    breaks[0] = 0.0
    np.cumsum(widths_m, out=breaks[1:])
    breaks[-1] = 1.0
    values = np.empty(n)
    values[0] = 0.0
    np.cumsum(jumps[1:], out=values[1:])
    values -= tf.values[n - 2]
    return TurningFunction(breaks=breaks, values=values, total=tf.total, jumps=jumps)


def merged_turning(tf: TurningFunction, tol: float = 1e-10) -> TurningFunction:
    """tf without its straight vertices (|exterior angle| <= tol, vertex 0 kept).

    A resampled outline has many: removing them leaves the step function unchanged (each
    value moves by at most the sum of the dropped angles, so a distance moves by at most
    that), while every exact evaluation costs a lookup per breakpoint.
    """
    keep = np.abs(tf.jumps) > tol
    keep[0] = True
    if keep.all():
        return tf
    idx = np.nonzero(keep)[0]
    # A kept vertex's piece runs on to the next kept vertex; the angles dropped in between
    # are added to the next kept one, so the total turning stays the same.
    values = tf.values[idx]
    jumps = np.empty(len(idx))
    jumps[1:] = np.diff(values)
    jumps[0] = values[0] + tf.total - values[-1]
    return TurningFunction(breaks=np.append(tf.breaks[idx], 1.0), values=values, total=tf.total, jumps=jumps)


@dataclass
class Stacked:
    """Many turning functions as padded rows, for per-polygon arithmetic in one pass.

    breaks: (k, w + 1), 1.0 past a function's own end; values, jumps: (k, w), 0 past it
    (zero-width pieces and zero jumps add nothing to any sum); count: (k,); total: (k,).
    """

    breaks: np.ndarray
    values: np.ndarray
    jumps: np.ndarray
    count: np.ndarray
    total: np.ndarray

    @classmethod
    def of(cls, funcs: Sequence[TurningFunction]) -> "Stacked":
        count = np.array([tf.n for tf in funcs], dtype=np.int64)
        width = max(int(count.max(initial=1)), 1)
        breaks = np.ones((len(funcs), width + 1))
        values = np.zeros((len(funcs), width))
        jumps = np.zeros((len(funcs), width))
        for k, tf in enumerate(funcs):
            breaks[k, :tf.n + 1] = tf.breaks
            values[k, :tf.n] = tf.values
            jumps[k, :tf.n] = tf.jumps
        return cls(breaks, values, jumps, count, np.array([tf.total for tf in funcs], dtype=float))

    def moments(self) -> Tuple[np.ndarray, np.ndarray]:
        """((k,) mean, (k,) variance) of phi = theta - tau s, in closed form per piece."""
        b, v, tau = self.breaks, self.values, self.total[:, None]
        w = np.diff(b, axis=1)
        s0, s1 = b[:, :-1], b[:, 1:]
        m1 = np.einsum("ij,ij->i", v, w) - 0.5 * self.total
        m2 = np.sum(v * v * w - v * tau * (s1 ** 2 - s0 ** 2) + tau * tau * (s1 ** 3 - s0 ** 3) / 3.0, axis=1)
        return m1, m2 - m1 * m1

    def sharpest(self, corners: int) -> np.ndarray:
        """(k, corners) arc lengths of each function's sharpest vertices (largest |jump|
        first), NaN past its vertex count."""
        key = np.where(np.arange(self.jumps.shape[1])[None, :] < self.count[:, None], -np.abs(self.jumps), np.inf)
        order = np.argsort(key, axis=1, kind="stable")[:, :corners]
        out = np.take_along_axis(self.breaks, order, axis=1)
        out[np.take_along_axis(key, order, axis=1) == np.inf] = np.nan
        if out.shape[1] < corners:
            out = np.concatenate([out, np.full((len(out), corners - out.shape[1]), np.nan)], axis=1)
        return out


# ---------------------------------------------------------------- exact (the reference)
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


# ---------------------------------------------------------------- exact, batched (small pairs)


@dataclass
class Vertices:
    """The vertices of many polygons, padded to a common count, for the exact sweep.

    pos: (k, n) arc lengths in [0, 1), jump: (k, n) exterior angles, both 0 past a
    polygon's own count (a zero-weight event changes no sum); count: (k,); var: (k,)
    variance of phi; total: (k,) total turning.
    """

    pos: np.ndarray
    jump: np.ndarray
    count: np.ndarray
    var: np.ndarray
    total: np.ndarray

    @classmethod
    def of(cls, funcs: Sequence[TurningFunction]) -> "Vertices":
        st = Stacked.of(funcs)
        inside = np.arange(st.jumps.shape[1])[None, :] < st.count[:, None]
        return cls(np.where(inside, st.breaks[:, :-1], 0.0), st.jumps, st.count, st.moments()[1], st.total)

    def mirrored_pos(self) -> np.ndarray:
        """(k, n) vertex arc lengths of the mirrored polygons, up to a shift of the start:
        mirroring reverses the traversal (s -> -s) and keeps every exterior angle."""
        return (1.0 - self.pos) * (self.pos > 0.0)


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



def full_sweep(A: TurningFunction, B: TurningFunction) -> float:
    """Exact min over t of h for one pair at all its critical shifts (both must turn by the
    same total): turning_kernels.pair_sweeps on one pair."""
    VA, VB = Vertices.of([A]), Vertices.of([B])
    out = np.empty((1, 1, 1))
    pair_sweeps(VA.pos[None], VA.jump, VA.count, VB.pos, VB.jump, VB.count, VA.var[:, None] + VB.var[None, :], out)
    return float(out[0, 0, 0])


# ---------------------------------------------------------------- large pairs: the FFT estimate
class ExactTable:
    """Exact h(t) for many (A, B, t) at once.

    Every A's extended antiderivatives are laid end to end on one axis (polygon k on
    [3k, 3k + 2]) so one np.interp serves all the candidates of a B polygon. By parts,

        integral thetaA(s + t) thetaB(s) ds = sum_j wB_j FA(b_j + t),

    FA the antiderivative of thetaA and wB = (-vB_0, -JB_1, ..., -JB_(m-1), vB_(m-1)) (the
    values of B at both ends, its jumps between), and FA(t), FA(1 + t) also give the
    integral of thetaA over the window.
    """

    def __init__(self, fa: List[TurningFunction], fb: List[TurningFunction]):
        knots, F, G = [], [], []
        for k, tf in enumerate(fa):
            kn, f, g = _extended(tf)
            knots.append(kn + 3.0 * k)
            F.append(f)
            G.append(g)
        self.knots, self.F, self.G = np.concatenate(knots), np.concatenate(F), np.concatenate(G)
        self.breaks = [tf.breaks for tf in fb]
        self.weights = [np.concatenate([[-tf.values[0]], -np.diff(tf.values), [tf.values[-1]]]) for tf in fb]
        w = [np.diff(tf.breaks) for tf in fb]
        self.sb1 = np.array([tf.values @ wk for tf, wk in zip(fb, w)])
        self.sb2 = np.array([(tf.values ** 2) @ wk for tf, wk in zip(fb, w)])

    def __call__(self, ia: np.ndarray, ib: np.ndarray, t: np.ndarray) -> np.ndarray:
        """(q,) exact h for pairs (ia, ib) (q,) at shifts t (q,) in [0, 1)."""
        out = np.empty(len(t))
        order = np.argsort(ib, kind="stable")
        cuts = np.searchsorted(ib[order], np.arange(len(self.breaks) + 1))
        kn, F, G = self.knots, self.F, self.G
        for j in np.nonzero(np.diff(cuts))[0]:
            sel = order[cuts[j]:cuts[j + 1]]
            off = 3.0 * ia[sel] + t[sel]
            Fb = np.interp(off[:, None] + self.breaks[j][None, :], kn, F)  # (q, m + 1)
            sa1 = Fb[:, -1] - Fb[:, 0]
            sa2 = np.interp(off + 1.0, kn, G) - np.interp(off, kn, G)
            out[sel] = sa2 - 2.0 * (Fb @ self.weights[j]) + self.sb2[j] - (sa1 - self.sb1[j]) ** 2
        return np.maximum(out, 0.0)


def _cell_means(st: "Stacked", mean: np.ndarray, N: int) -> np.ndarray:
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


@dataclass
class Sampled:
    """Polygons ready for the FFT search.

    spectra: (k, N // 2 + 1) rfft of the cell averages of phi minus its mean (so the
    inverse FFT of a product is a covariance); var: (k,) exact variance of phi; corners:
    (k, K) arc lengths of the K sharpest vertices, NaN past a polygon's count; merged: the
    turning functions without straight vertices, for the exact evaluations.
    """

    spectra: np.ndarray
    var: np.ndarray
    corners: np.ndarray
    merged: List[TurningFunction]

    @classmethod
    def of(cls, funcs: Sequence[TurningFunction], samples: int, corners: int) -> "Sampled":
        N = int(samples)
        st = Stacked.of(funcs)
        mean, var = st.moments()
        cells = _cell_means(st, mean, N)
        merged = [merged_turning(tf) for tf in funcs]
        # Corners of the merged functions: a straight vertex is no corner (its events are
        # not minima of h), even when a polygon has fewer than ``corners`` real ones.
        return cls(np.fft.rfft(cells, axis=1), var, Stacked.of(merged).sharpest(max(int(corners), 1)), merged)


def _corner_events(d: np.ndarray, ca: np.ndarray, cb: np.ndarray, samples: int):
    """Critical shifts between the corners of A and of B within a cell of the grid shifts.

    d: (r, c) grid shifts (in cells); ca: (r, K) corner arc lengths of the A rows, cb:
    (c, K) of the B columns (NaN: no corner). Returns (row (q,), column (q,), shift (q,)
    in [0, 1)) of the events a - b (mod 1) within one cell of d / N around the circle.
    """
    N = float(samples)
    u = ca[:, None, :] * N - d[:, :, None]  # (r, c, K) in (-N, N), in cells
    u += N * (u < 0.0)
    x = u[:, :, :, None] - (cb * N)[None, :, None, :]  # (r, c, K, K) in (-N, N)
    np.abs(x, out=x)
    with np.errstate(invalid="ignore"):  # NaN corners are never near
        ri, ci, k, l = np.nonzero((x <= 1.0) | (x >= N - 1.0))
    return ri, ci, (ca[ri, k] - cb[ci, l]) % 1.0


# FFT blocks of about this many grid values (A rows x B columns x samples): the product and
# its inverse transform, 4 MB each, are reused from block to block (2^18 to 2^20 measured equal).
GRID_BLOCK = 1 << 19


def _grid_block(SA: Sampled, SB: Sampled, conj_b: np.ndarray, samples: int, rows: np.ndarray,
                scratch: Scratch):
    """The FFT search of A polygons ``rows`` against every B.

    conj_b: (nb, N // 2 + 1) conjugated spectra of SB. Returns (h (r, nb): the grid
    minimum of h, (row (q,), column (q,), shift (q,)): the corner events within a cell of
    each pair's grid optimum, to evaluate exactly).
    """
    N, r, c = int(samples), len(rows), len(SB.var)
    prod = scratch.get("prod", (r, c, N // 2 + 1), complex)
    np.multiply(SA.spectra[rows, None, :], conj_b[None, :, :], out=prod)
    corr = np.fft.irfft(prod, n=N, axis=2, out=scratch.get("corr", (r, c, N)))  # N cov(phiA(. + d / N), phiB)
    d = corr.argmax(axis=2)
    best = np.take_along_axis(corr, d[:, :, None], axis=2)[:, :, 0]
    h = SA.var[rows, None] + SB.var[None, :] - (2.0 / N) * best
    return h, _corner_events(d, SA.corners[rows], SB.corners, N)


def _grid_refined(SA: Sampled, SB: Sampled, samples: int, check_cancel, report, scratch: Scratch) -> np.ndarray:
    """(na, nb) h of every SA polygon against every SB polygon: the FFT grid minimum,
    lowered to the exact value at the corner events within a cell of the grid optimum.
    ``check_cancel()`` runs between row blocks, ``report(pairs)`` after each."""
    N, na, nb = int(samples), len(SA.var), len(SB.var)
    conj_b = np.conj(SB.spectra)
    h = np.empty((na, nb))
    events = []
    step = max(1, GRID_BLOCK // (nb * N))
    for lo in range(0, na, step):
        check_cancel()
        rows = np.arange(lo, min(lo + step, na))
        h[rows], (ri, ci, tq) = _grid_block(SA, SB, conj_b, N, rows, scratch)
        events.append((rows[ri], ci, tq))
        report(len(rows) * nb)
    check_cancel()
    ri, ci, tq = (np.concatenate(x) for x in zip(*events))
    if len(ri):
        # All the candidates at once: the exact evaluation runs B polygon by B polygon.
        he = np.full(h.shape, np.inf)
        np.minimum.at(he, (ri, ci), ExactTable(SA.merged, SB.merged)(ri, ci, tq))
        np.minimum(h, he, out=h)
    return np.maximum(h, 0.0)


# ---------------------------------------------------------------- large pairs: a grid bound, exact local sweeps
# The guarantee of the large pairs: the reported distance is at most this above the exact
# one (never below it).
TOLERANCE = 1e-3
# The bound's inverse FFTs run on every core (scipy.fft threads): a third of the fine
# level's time once its sweeps were compiled.
FFT_WORKERS = -1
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
    return scipy.fft.irfft(prod, n=N, axis=2, overwrite_x=True, workers=FFT_WORKERS)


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
    return scipy.fft.irfft(prod, n=N, axis=1, overwrite_x=True, workers=FFT_WORKERS)


def _large_matrix(GA: Grid, TA: Table, GB: Grid, TB: Table, fa, fb, tol: float, check_cancel, report,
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


# ---------------------------------------------------------------- the matrices
def _unequal_turning(fa: List[TurningFunction], fb: List[TurningFunction], rows: np.ndarray,
                     cols: np.ndarray) -> Tuple[np.ndarray, np.ndarray]:
    """(i (q,), j (q,)): the pairs of rows x cols whose polygons turn by different totals
    (a self-intersecting outline), where phi is not periodic and neither the sweep nor the
    grid applies."""
    ta = np.array([fa[i].total for i in rows])
    tb = np.array([fb[j].total for j in cols])
    i, j = np.nonzero(np.abs(ta[:, None] - tb[None, :]) > 1e-9)
    return rows[i], cols[j]


def _reference_pairs(fa, fb, rows, cols, mirrors, h):
    """Overwrites h[k][i, j] for the pairs of rows x cols with unequal total turning by the
    reference (every critical shift)."""
    i, j = _unequal_turning(fa, fb, rows, cols)
    for k, mir in enumerate(mirrors):
        for a, b in zip(i, j):
            A = mirrored_turning(fa[a]) if mir else fa[a]
            h[k][a, b] = shift_objective(A, fb[b], critical_shifts(A, fb[b])).min()


def _small_pairs(fa, fb, rows, cols, mirrors, h, check_cancel, report, scratch):
    """Fills h[k][rows x cols] (h: one (na, nb) array per flag of ``mirrors``) with the
    exact h of every pair of the small polygons fa[rows], fb[cols]."""
    VA, VB = Vertices.of([fa[i] for i in rows]), Vertices.of([fb[j] for j in cols])
    pos_a = np.stack([VA.mirrored_pos() if mir else VA.pos for mir in mirrors])  # (M, len(rows), n)
    check_cancel()
    hk = np.empty((len(mirrors), len(rows), len(cols)))
    pair_sweeps(pos_a, VA.jump, VA.count, VB.pos, VB.jump, VB.count, VA.var[:, None] + VB.var[None, :], hk)
    cell = np.ix_(rows, cols)
    for k in range(len(mirrors)):
        h[k][cell] = hk[k]
    report(len(rows) * len(cols) * len(mirrors))
    _reference_pairs(fa, fb, rows, cols, mirrors, h)


def _grid_size(samples: int) -> int:
    """The bounded grid's N: ``samples`` rounded up to a power of two (so a * N is exact)."""
    return 1 << max(3, int(samples - 1).bit_length())


def _large_pairs(fa, fb, rows, cols, mirrors, h, samples, corners, tolerance, check_cancel, report, scratch):
    """Fills h[k][rows x cols]: within ``tolerance`` of the exact h (module doc), or the FFT
    estimate when ``tolerance`` is None."""
    fb_cols = [fb[j] for j in cols]
    if tolerance is None:
        SB = Sampled.of(fb_cols, samples, corners)
    else:
        GB = Grid.of(fb_cols, _grid_size(samples))
        TB = Table.of(GB)
    for k, mir in enumerate(mirrors):
        fa_rows = [mirrored_turning(fa[i]) if mir else fa[i] for i in rows]
        if tolerance is None:
            SA = Sampled.of(fa_rows, samples, corners)
            h[k][np.ix_(rows, cols)] = _grid_refined(SA, SB, samples, check_cancel, report, scratch)
        else:
            GA = Grid.of(fa_rows, GB.N)
            h[k][np.ix_(rows, cols)] = _large_matrix(GA, Table.of(GA), GB, TB, fa_rows, fb_cols, float(tolerance),
                                                     check_cancel, report, scratch)
    _reference_pairs(fa, fb, rows, cols, mirrors, h)


def turning_distance_matrices(polys_a: Sequence[np.ndarray], polys_b: Sequence[np.ndarray],
                              mirrors: Sequence[bool] = (False, True), samples: int = 256,
                              refine_max_vertices: int = 16, large_corners: int = 6, progress=None,
                              cancel=None, tolerance: Optional[float] = TOLERANCE) -> List[np.ndarray]:
    """[(na, nb) turning distances for each flag of ``mirrors``]: every polygon of
    ``polys_a`` (mirrored, x -> -x and order reversed, where the flag is set) against every
    polygon of ``polys_b``; see :func:`turning_distance_matrix`. Computing the direct and
    the mirrored matrices together shares the turning functions, the B side and the tiling.
    """
    from ..progress import check

    mirrors = [bool(m) for m in mirrors]
    na, nb = len(polys_a), len(polys_b)
    if na == 0 or nb == 0 or not mirrors:
        return [np.zeros((na, nb)) for _ in mirrors]
    # Straight vertices (resampled edges) change no distance and cost every method time.
    fa = [merged_turning(tf) for tf in turning_functions(polys_a)]
    fb = [merged_turning(tf) for tf in turning_functions(polys_b)]
    small_a = np.array([tf.n for tf in fa]) <= refine_max_vertices
    small_b = np.array([tf.n for tf in fb]) <= refine_max_vertices
    h = [np.empty((na, nb)) for _ in mirrors]
    total, done, shown = na * nb * len(mirrors), 0.0, -1.0

    def report(pairs: float):
        nonlocal done, shown
        done += pairs
        # At most every 1%: a block of the bound is a few hundred pairs.
        finished = done >= total - 1e-6 * total
        if progress is not None and (done / total >= shown + 0.01 or finished) and shown < 1.0:
            shown = 1.0 if finished else done / total
            progress(shown, "turning distances")

    def check_cancel():
        check(cancel)

    scratch = Scratch()
    rows, cols = np.nonzero(small_a)[0], np.nonzero(small_b)[0]
    if len(rows) and len(cols):
        _small_pairs(fa, fb, rows, cols, mirrors, h, check_cancel, report, scratch)
    # Either polygon large: the A rows that are large against every B, the small ones
    # against the large B columns.
    for rows, cols in ((np.nonzero(~small_a)[0], np.arange(nb)), (np.nonzero(small_a)[0], np.nonzero(~small_b)[0])):
        if len(rows) and len(cols):
            _large_pairs(fa, fb, rows, cols, mirrors, h, int(samples), max(1, int(large_corners)), tolerance,
                         check_cancel, report, scratch)
    return [np.sqrt(np.maximum(x, 0.0)) for x in h]


def turning_distance_matrix(polys_a: Sequence[np.ndarray], polys_b: Sequence[np.ndarray], samples: int = 256,
                            mirror: bool = False, refine_max_vertices: int = 16, basins: int = 3,
                            window: float = 3.0, large_corners: int = 6, progress=None,
                            cancel=None, tolerance: Optional[float] = TOLERANCE) -> np.ndarray:
    """(na, nb) turning distances between every polygon of ``polys_a`` and of ``polys_b``.

    mirror: compare each A polygon mirrored (x -> -x, order reversed) instead. Straight
    vertices are dropped first (they change no distance).
    Small pairs (both polygons with <= ``refine_max_vertices`` vertices, e.g. the coarse
    seam-corner polygons): exact, h at every critical shift by the sweep of the module doc
    (equal to :func:`turning_distance_exact` to rounding, about 1e-13).
    Large pairs: with a ``tolerance`` (the default, 1e-3), at most that above the exact
    distance and never below it (rounding aside): the bound on ``samples`` cells (rounded up
    to a power of two) rules shifts out, exact sweeps cover the rest (module doc). With
    ``tolerance=None``, the former estimate: the grid minimum on ``samples`` cells, lowered
    to the exact value at the critical shifts of the ``large_corners`` sharpest vertices of
    each polygon within a cell of the best grid shift when that is smaller (measured error
    up to 1.3e-2, see bench; 6-25x cheaper on real outlines).
    Both assume the polygons of a pair turn by the same total (2 pi for simple counter-
    clockwise boundaries), which makes phi periodic; pairs that turn by different totals are
    evaluated at every critical shift with the reference method instead.
    basins, window: no longer used (the small pairs' former grid refinement); kept so
    existing calls stay valid.
    """
    return turning_distance_matrices(polys_a, polys_b, (mirror,), samples, refine_max_vertices, large_corners,
                                     progress, cancel, tolerance)[0]
