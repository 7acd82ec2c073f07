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

import numpy as np

N_CELLS = 256
TWO_PI = 2.0 * np.pi


def turning_cells(poly: np.ndarray, n: int = N_CELLS) -> np.ndarray:
    """(k, 2) counter-clockwise polygon -> (n,) cell averages of its turning function.

    The function starts at the direction of the edge leaving vertex 0 and gains the
    signed exterior angle at each vertex, so a simple CCW polygon ends 2 pi higher.
    """
    p = np.asarray(poly, dtype=float)
    e = np.roll(p, -1, axis=0) - p
    lengths = np.hypot(e[:, 0], e[:, 1])
    keep = lengths > 1e-12 * max(lengths.max(), 1e-300)
    e, lengths = e[keep], lengths[keep]
    ang = np.arctan2(e[:, 1], e[:, 0])
    turns = np.diff(ang)
    turns = (turns + np.pi) % TWO_PI - np.pi
    theta = ang[0] + np.concatenate(([0.0], np.cumsum(turns)))
    s = np.concatenate(([0.0], np.cumsum(lengths))) / lengths.sum()
    integral = np.concatenate(([0.0], np.cumsum(theta * np.diff(s))))
    grid = np.linspace(0.0, 1.0, n + 1)
    return np.diff(np.interp(grid, s, integral)) * n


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
        cross = self.shifted @ f / n
        d2 = np.mean(f * f) + self.mean_sq - 2.0 * cross - (np.mean(f) - self.mean) ** 2
        return float(np.sqrt(max(d2.min(), 0.0)))


def turning_distance(p: np.ndarray, q: np.ndarray, n: int = N_CELLS) -> float:
    """Turning distance between two (k, 2) CCW polygons (one-off convenience)."""
    return TurningTarget.of(q, n).distance(p)
