"""A fast turning-function distance for one panel against fixed targets.

Panel fitting evaluates D(panel, segment) hundreds of times per Nelder-Mead run against
the same two segments, so the segment side is precomputed once (every cyclic shift of its
turning function, as a matrix) and each evaluation costs one matrix-vector product.

Turning functions are sampled as *cell averages* over N equal arc-length cells rather
than point samples: point samples of a step function make the energy piecewise constant in
the corner positions, which stalls Nelder-Mead; cell averages move continuously.
The distance is Arkin et al.'s L2 distance with arc length normalised to 1, minimised over
the start shift (N discrete shifts of the target) and the rotation (closed form).
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import lru_cache

import numpy as np

N_CELLS = 128
TWO_PI = 2.0 * np.pi


def turning_cells(poly: np.ndarray, n: int = N_CELLS) -> np.ndarray:
    """(k, 2) counter-clockwise polygon -> (n,) cell averages of its turning function.

    The function starts at the direction of the edge leaving vertex 0 and gains the
    signed exterior angle at each vertex, so a simple CCW polygon ends 2 pi higher.
    (Written with few numpy calls: it runs once per energy evaluation.)
    """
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


@dataclass
class TurningTarget:
    """Every cyclic shift of a target's turning function.

    shifted: (n, n), row k = the target started k cells later (with the 2 pi step for
    the part that wrapped); mean: (n,) and mean_sq: (n,) per shift.
    """

    shifted: np.ndarray
    mean: np.ndarray
    mean_sq: np.ndarray

    @classmethod
    def of(cls, poly: np.ndarray, n: int = N_CELLS) -> "TurningTarget":
        g = turning_cells(poly, n)
        idx = np.arange(n)[:, None] + np.arange(n)[None, :]
        shifted = g[idx % n] + TWO_PI * (idx >= n)
        return cls(shifted, shifted.mean(axis=1), (shifted**2).mean(axis=1))

    def distance(self, poly: np.ndarray) -> float:
        """Turning distance from a (k, 2) CCW polygon to this target, in radians."""
        return self.distance_cells(turning_cells(poly, self.shifted.shape[0]))

    def distance_cells(self, f: np.ndarray) -> float:
        n = f.shape[0]
        fm = f.sum() / n
        d2 = (f @ f) / n + self.mean_sq - (2.0 / n) * (self.shifted @ f) - (fm - self.mean) ** 2
        return float(np.sqrt(max(d2.min(), 0.0)))


def turning_distance(p: np.ndarray, q: np.ndarray, n: int = N_CELLS) -> float:
    """Turning distance between two (k, 2) CCW polygons (one-off convenience)."""
    return TurningTarget.of(q, n).distance(p)
