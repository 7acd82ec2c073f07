"""Exact turning distances of one panel against fixed targets, many times over.

Panel fitting evaluates D(panel, segment) hundreds of times per Nelder-Mead run against
the same four outlines (fine and coarse, of both regions), so each target's side is laid
out once (its step function's antiderivatives over two turns) and each evaluation is one
vectorised pass over every critical shift (a panel vertex meeting a target vertex). The
distance is Arkin et al.'s L2 distance with arc length normalised to 1, minimised over
the start shift and the rotation (closed form); for a fixed shift the objective is
concave between critical shifts (Arkin et al.), so the minimum over them is exact: no
grid, no quantisation, and the energy moves continuously with the corners, which
Nelder-Mead needs.

Why not engine.distance.turning_function: it computes the same step function with
rounding-level differences (breaks as cumsum(l) / L, each target's own total turning),
and those take Nelder-Mead down other paths: on the 30 + 30 designs the bundled pair's
D_p went 1.085 -> 1.093 and skirt + leggings' R_A 0.955 -> 0.946 when the fit used it
(tried and reverted, session 8). Sharing one implementation means accepting such a move
in the published measures once, on purpose.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..geometry.polygon import TWO_PI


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


def step_function(poly: np.ndarray):
    """(k, 2) CCW polygon -> (breaks (k+1,) in [0, 1], values (k,) edge directions): its
    exact turning function, starting at the direction of the edge leaving vertex 0."""
    lengths, theta = _edges_and_turning(poly)
    breaks = np.zeros(len(lengths) + 1)
    np.cumsum(lengths / lengths.sum(), out=breaks[1:])
    breaks[-1] = 1.0
    return breaks, theta


@dataclass
class TurningTarget:
    """A target's turning function, ready for many distance queries.

    breaks: (v+1,) its step function's breakpoints; knots (2v+1,), F, G (2v+1,): the
    antiderivatives of theta and theta^2 over two turns, for exact shifts.
    """

    breaks: np.ndarray
    knots: np.ndarray
    F: np.ndarray
    G: np.ndarray

    @classmethod
    def of(cls, poly: np.ndarray) -> "TurningTarget":
        breaks, values = step_function(poly)
        total = TWO_PI  # a simple CCW polygon
        knots = np.concatenate([breaks[:-1], breaks + 1.0])
        vals = np.concatenate([values, values + total])
        w = np.diff(knots)
        F = np.concatenate([[0.0], np.cumsum(vals * w)])
        G = np.concatenate([[0.0], np.cumsum(vals * vals * w)])
        return cls(breaks, knots, F, G)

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
