"""A fast turning-function distance for one panel against fixed targets.

Panel fitting evaluates D(panel, segment) hundreds of times per Nelder-Mead run against
the same two segments, so the segment side is precomputed once (every cyclic shift of its
turning function, as a matrix) and each evaluation costs one matrix-vector product.

Turning functions are sampled as *cell averages* over N equal arc-length cells rather
than point samples: point samples of a step function make the energy piecewise constant in
the corner positions, which stalls Nelder-Mead; cell averages move continuously.
The distance is Arkin et al.'s L2 distance with arc length normalised to 1, minimised over
the start shift and the rotation (closed form). The shift is found in two stages: the N
grid shifts on cell averages pick the best few basins, then the exact objective is
evaluated at the critical shifts (a panel vertex meeting a target vertex) near them. For
a fixed shift the objective is concave between critical shifts (Arkin et al.), so the
exact minimum of a basin sits on one of them: grid quantisation (error ~ sqrt(1/N)
radians, far too coarse for fitting) disappears.
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import lru_cache

import numpy as np

from ..geometry.polygon import TWO_PI

N_CELLS = 128
SMALL_TARGET = 16  # targets with at most this many vertices are always solved exactly


def _edges_and_turning(poly) -> tuple:
    """(k, 2) closed polygon -> (lengths (e,), theta (e,)): the length of each edge
    (zero-length edges dropped) and its direction, unwrapped so that it accumulates
    the signed exterior angles."""
    p = np.asarray(poly, dtype=float)
    e = np.empty_like(p)
    e[:-1] = p[1:] - p[:-1]
    e[-1] = p[0] - p[-1]
    lengths = np.hypot(e[:, 0], e[:, 1])
    if lengths.min() <= 1e-12 * lengths.max():
        keep = lengths > 1e-12 * lengths.max()
        e, lengths = e[keep], lengths[keep]
    ang = np.arctan2(e[:, 1], e[:, 0])
    theta = np.empty_like(ang)
    theta[0] = ang[0]
    theta[1:] = ang[0] + np.cumsum((np.diff(ang) + np.pi) % TWO_PI - np.pi)
    return lengths, theta


def turning_cells(poly: np.ndarray, n: int = N_CELLS) -> np.ndarray:
    """(k, 2) counter-clockwise polygon -> (n,) cell averages of its turning function.

    The function starts at the direction of the edge leaving vertex 0 and gains the
    signed exterior angle at each vertex, so a simple CCW polygon ends 2 pi higher.
    (Written with few numpy calls: it runs once per energy evaluation.)
    """
    lengths, theta = _edges_and_turning(poly)
    k = len(lengths)
    s = np.zeros(k + 1)
    integral = np.zeros(k + 1)
    total = lengths.sum()
    np.cumsum(lengths / total, out=s[1:])
    np.cumsum(theta * lengths / total, out=integral[1:])
    vals = np.interp(_grid(n), s, integral)
    return (vals[1:] - vals[:-1]) * n


@lru_cache(maxsize=8)
def _grid(n: int) -> np.ndarray:
    return np.linspace(0.0, 1.0, n + 1)


def step_function(poly: np.ndarray):
    """(k, 2) CCW polygon -> (breaks (k+1,) in [0, 1], values (k,) edge directions),
    the exact turning function, consistent with turning_cells."""
    lengths, theta = _edges_and_turning(poly)
    breaks = np.zeros(len(lengths) + 1)
    np.cumsum(lengths / lengths.sum(), out=breaks[1:])
    breaks[-1] = 1.0
    return breaks, theta


@dataclass
class TurningTarget:
    """A target's turning function, ready for many distance queries.

    shifted: (n, n), row k = the target's cell averages started k cells later (with the
    2 pi step for the part that wrapped); mean, mean_sq: (n,) per shift.
    breaks: (v+1,) and values (v,): its exact step function; knots (2v+1,), F, G
    (2v+1,): antiderivatives of theta and theta^2 over two turns, for exact shifts.
    """

    shifted: np.ndarray
    mean: np.ndarray
    mean_sq: np.ndarray
    breaks: np.ndarray
    knots: np.ndarray
    F: np.ndarray
    G: np.ndarray
    ext: np.ndarray  # (3v,) vertex arc lengths over three turns, sorted, for look-ups
    max_per_window: int = 8

    @classmethod
    def of(cls, poly: np.ndarray, n: int = N_CELLS) -> "TurningTarget":
        g = turning_cells(poly, n)
        idx = np.arange(n)[:, None] + np.arange(n)[None, :]
        shifted = g[idx % n] + TWO_PI * (idx >= n)
        breaks, values = step_function(poly)
        total = TWO_PI  # a simple CCW polygon
        knots = np.concatenate([breaks[:-1], breaks + 1.0])
        vals = np.concatenate([values, values + total])
        w = np.diff(knots)
        F = np.concatenate([[0.0], np.cumsum(vals * w)])
        G = np.concatenate([[0.0], np.cumsum(vals * vals * w)])
        b = breaks[:-1]
        ext = np.concatenate([b - 1.0, b, b + 1.0])
        # most target vertices a window (2 x 1.5 cells, distance_cells' default) can hold
        per = int(np.max(np.searchsorted(ext, b + 3.0 / n) - np.arange(len(b)) - len(b))) + 1
        return cls(shifted, shifted.mean(axis=1), (shifted**2).mean(axis=1), breaks, knots, F, G, ext, per)

    def distance(self, poly: np.ndarray) -> float:
        """Turning distance from a (k, 2) CCW polygon to this target, in radians."""
        return self.distance_cells(turning_cells(poly, self.shifted.shape[0]), step_function(poly))

    def exact_objective(self, breaks: np.ndarray, values: np.ndarray, t: np.ndarray) -> np.ndarray:
        """h(t) = min over rotation of int (theta_target(s + t) - theta(s))^2 ds, exactly,
        for shifts t (q,) in [0, 1), against a polygon's step function (breaks, values).

        Over one turn theta(s + 1) = theta(s) + 2 pi, so the target's integrals over
        [t, 1 + t] need F at t only: int theta = F(1) + 2 pi t and
        int theta^2 = G(1) + 4 pi F(t) + 4 pi^2 t.
        """
        kn, F, G = self.knots, self.F, self.G
        v = len(self.breaks) - 1
        Ft = np.interp(t, kn, F)
        sa1 = F[v] + TWO_PI * t
        sa2 = G[v] + 2.0 * TWO_PI * Ft + TWO_PI**2 * t
        wb = np.diff(breaks)
        sb1, sb2 = values @ wb, (values * values) @ wb
        # queries laid out break-major, so each run of them is as ordered as t is:
        # np.interp's guessed binary search is ~8x faster on ordered queries
        Fb = np.interp((breaks[:, None] + t[None, :]).ravel(), kn, F).reshape(len(breaks), len(t))
        cross = values @ np.diff(Fb, axis=0)
        return sa2 - 2.0 * cross + sb2 - (sa1 - sb1) ** 2

    def exact_distance(self, step) -> float:
        """Distance from a polygon's exact step function (breaks, values), minimised over
        every critical shift (a polygon vertex meeting a target vertex): exact, and the
        cheapest way for a 4- or 5-gon panel against a target of up to a few hundred
        vertices (one vectorised call of v x k shifts, no grid)."""
        breaks, values = step
        t = np.sort(((self.breaks[:-1][:, None] - breaks[:-1][None, :]) % 1.0).ravel())
        return float(np.sqrt(max(self.exact_objective(breaks, values, t).min(), 0.0)))

    def distance_cells(self, f: np.ndarray, step=None, basins: int = 4, window: float = 1.5) -> float:
        """Distance from cell averages ``f`` (n,); with the polygon's exact ``step``
        function, refined exactly at the critical shifts within ``window`` cells of the
        ``basins`` best grid shifts."""
        if step is not None and len(self.breaks) <= SMALL_TARGET + 1:
            # few vertices (a corner polygon): every critical shift, no grid needed
            breaks, values = step
            t = ((self.breaks[:-1][:, None] - breaks[:-1][None, :]) % 1.0).ravel()
            return float(np.sqrt(max(self.exact_objective(breaks, values, t).min(), 0.0)))
        n = f.shape[0]
        fm = f.sum() / n
        d2 = (f @ f) / n + self.mean_sq - (2.0 / n) * (self.shifted @ f) - (fm - self.mean) ** 2
        if step is None:
            return float(np.sqrt(max(d2.min(), 0.0)))
        breaks, values = step
        # the best few grid shifts (neighbours of the best included: cheap, and the
        # windows below then cover its whole basin)
        centres = np.argpartition(d2, basins)[:basins] / n if n > basins else np.arange(n) / n
        # target vertices landing within the window of each polygon vertex, per centre
        src = np.broadcast_to(breaks[:-1], (len(centres), len(breaks) - 1)).ravel()
        x = (src + np.repeat(centres, len(breaks) - 1)) % 1.0
        w = window / n
        lo = np.searchsorted(self.ext, x - w)
        k = min(self.max_per_window, len(self.ext))
        idx = np.minimum(lo[:, None] + np.arange(k)[None, :], len(self.ext) - 1)
        near = self.ext[idx]
        keep = near <= (x + w)[:, None]
        t = ((near - src[:, None]) % 1.0)[keep]
        h = self.exact_objective(breaks, values, np.concatenate([t, centres]))
        return float(np.sqrt(max(h.min(), 0.0)))


def turning_distance(p: np.ndarray, q: np.ndarray, n: int = N_CELLS) -> float:
    """Turning distance between two (k, 2) CCW polygons (one-off convenience)."""
    return TurningTarget.of(q, n).distance(p)


class TurningSet:
    """Exact turning distances from one polygon to several fixed targets in one
    vectorised pass (what one panel energy evaluation needs: fine and coarse outlines of
    both regions).

    The targets' antiderivatives are laid side by side on one axis (target g on
    [OFFSET g, OFFSET g + 2)), so a single np.interp over ordered queries serves them
    all; every critical shift of every target is evaluated, as in
    TurningTarget.exact_distance, so the result is the same, only cheaper.
    """

    OFFSET = 10.0

    def __init__(self, targets):
        self.targets = list(targets)
        g = len(self.targets)
        self.knots = np.concatenate([t.knots + self.OFFSET * i for i, t in enumerate(self.targets)])
        self.F = np.concatenate([t.F for t in self.targets])
        self.vertex_breaks = [t.breaks[:-1] for t in self.targets]
        self.F1 = np.array([t.F[len(t.breaks) - 1] for t in self.targets])
        self.G1 = np.array([t.G[len(t.breaks) - 1] for t in self.targets])
        self.sizes = np.array([len(b) for b in self.vertex_breaks])
        self.n = g
        self._by_k = {}

    def _layout(self, k: int):
        """Per shift: its target's offset, F(1), G(1); group starts (for k panel edges)."""
        if k not in self._by_k:
            counts = self.sizes * k
            rep = lambda a: np.repeat(a, counts)
            starts = np.concatenate([[0], np.cumsum(counts)[:-1]])
            self._by_k[k] = (rep(self.OFFSET * np.arange(self.n)), rep(self.F1), rep(self.G1), starts)
        return self._by_k[k]

    def distances(self, step) -> np.ndarray:
        """(g,) turning distances from the polygon with step function ``step``."""
        breaks, values = step
        k = len(values)
        off, F1, G1, starts = self._layout(k)
        b0 = breaks[:-1]
        t = np.concatenate([np.sort(((vb[:, None] - b0[None, :]) % 1.0).ravel()) for vb in self.vertex_breaks])
        q = t + off
        kn, F = self.knots, self.F
        Ft = np.interp(q, kn, F)
        sa1 = F1 + TWO_PI * t
        sa2 = G1 + 2.0 * TWO_PI * Ft + TWO_PI**2 * t
        wb = np.diff(breaks)
        sb1, sb2 = values @ wb, (values * values) @ wb
        Fb = np.interp((breaks[:, None] + q[None, :]).ravel(), kn, F).reshape(len(breaks), len(q))
        cross = values @ np.diff(Fb, axis=0)
        h = sa2 - 2.0 * cross + sb2 - (sa1 - sb1) ** 2
        return np.sqrt(np.maximum(np.minimum.reduceat(h, starts), 0.0))
