"""Exact turning distances of one panel against fixed targets, many times over.

Panel fitting evaluates D(panel, segment) hundreds of times per Nelder-Mead run against
the same four outlines (fine and coarse, of both regions). The turning functions are the
distance package's (engine.distance.turning_function, Arkin et al.'s, arc length
normalised to 1); this module only lays the targets' side out once, so that each
evaluation is one vectorised pass over every critical shift (a panel vertex meeting a
target vertex) of every target. For a fixed shift the objective is concave between
critical shifts (Arkin et al., see engine.distance.exact), so the minimum over them is the
exact distance: no grid, no quantisation, and the energy moves continuously with the
corners, which Nelder-Mead needs.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Sequence

import numpy as np

from ..distance.exact import extended
from ..distance.turning_function import TurningFunction, turning_function


@dataclass
class TurningTarget:
    """A target's turning function, ready for many distance queries.

    breaks: (v + 1,) its step function's breakpoints; total: its total turning (2 pi for
    the simple CCW outlines the fit uses); knots (2v + 1,), F, G (2v + 1,): the
    antiderivatives of theta and theta^2 over two turns (distance.exact.extended).
    """

    breaks: np.ndarray
    total: float
    knots: np.ndarray
    F: np.ndarray
    G: np.ndarray

    @classmethod
    def of(cls, poly: np.ndarray) -> "TurningTarget":
        """From a (k, 2) CCW polygon."""
        tf = turning_function(poly)
        knots, F, G = extended(tf)
        return cls(tf.breaks, tf.total, knots, F, G)

    def exact_distance(self, tf: TurningFunction) -> float:
        """Turning distance from a polygon's turning function ``tf``, in radians, minimised
        over every critical shift: exact, and the cheapest way for a 4- or 5-gon panel
        against a target of up to a few hundred vertices."""
        return float(TurningSet([self]).distances(tf)[0])


class TurningSet:
    """Exact turning distances from one polygon to several fixed targets in one
    vectorised pass (what one panel energy evaluation needs: fine and coarse outlines of
    both regions).

    The targets' antiderivatives are laid side by side on one axis (target g on
    [OFFSET g, OFFSET g + 2)), so a single np.interp over ordered queries serves them
    all. For a target over one turn theta(s + 1) = theta(s) + tau, so its integrals over
    [t, 1 + t] need F at t only: int theta = F(1) + tau t and
    int theta^2 = G(1) + 2 tau F(t) + tau^2 t.
    """

    OFFSET = 10.0

    def __init__(self, targets: Sequence[TurningTarget]):
        self.targets = list(targets)
        g = len(self.targets)
        self.knots = np.concatenate([t.knots + self.OFFSET * i for i, t in enumerate(self.targets)])
        self.F = np.concatenate([t.F for t in self.targets])
        self.vertex_breaks = [t.breaks[:-1] for t in self.targets]
        self.F1 = np.array([t.F[len(t.breaks) - 1] for t in self.targets])
        self.G1 = np.array([t.G[len(t.breaks) - 1] for t in self.targets])
        self.tau = np.array([t.total for t in self.targets])
        self.sizes = np.array([len(b) for b in self.vertex_breaks])
        self.n = g
        self._by_k = {}

    def _layout(self, k: int):
        """Per shift: its target's offset, F(1), G(1), tau; group starts (for k panel edges)."""
        if k not in self._by_k:
            counts = self.sizes * k
            rep = lambda a: np.repeat(a, counts)
            starts = np.concatenate([[0], np.cumsum(counts)[:-1]])
            self._by_k[k] = (rep(self.OFFSET * np.arange(self.n)), rep(self.F1), rep(self.G1), rep(self.tau), starts)
        return self._by_k[k]

    def distances(self, tf: TurningFunction) -> np.ndarray:
        """(g,) turning distances from the polygon with turning function ``tf``."""
        breaks, values = tf.breaks, tf.values
        k = len(values)
        off, F1, G1, tau, starts = self._layout(k)
        b0 = breaks[:-1]
        t = np.concatenate([np.sort(((vb[:, None] - b0[None, :]) % 1.0).ravel()) for vb in self.vertex_breaks])
        q = t + off
        kn, F = self.knots, self.F
        Ft = np.interp(q, kn, F)
        sa1 = F1 + tau * t
        sa2 = G1 + 2.0 * tau * Ft + tau * tau * t
        wb = np.diff(breaks)
        sb1, sb2 = values @ wb, (values * values) @ wb
        # queries laid out break-major, so each run of them is as ordered as t is:
        # np.interp's guessed binary search is ~8x faster on ordered queries
        Fb = np.interp((breaks[:, None] + q[None, :]).ravel(), kn, F).reshape(len(breaks), len(q))
        cross = values @ np.diff(Fb, axis=0)
        h = sa2 - 2.0 * cross + sb2 - (sa1 - sb1) ** 2
        return np.sqrt(np.maximum(np.minimum.reduceat(h, starts), 0.0))
