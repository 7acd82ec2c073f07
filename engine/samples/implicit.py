"""Implicit solids a garment is wrapped around: tubes of elliptical section and their
smooth union. Each solid is a function (n, 3) points -> (n,) values, negative inside,
zero on the surface, scaled to roughly metres near the surface (so one blend radius
works for every part).
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Callable, Sequence

import numpy as np
from scipy.interpolate import PchipInterpolator

Field = Callable[[np.ndarray], np.ndarray]


@dataclass
class ProfileTube:
    """A vertical tube: at height y its section is the ellipse centred (cx, cz) with
    semi-axes a (along x) and b (along z).

    ys: (k,) increasing heights; cx, cz, a, b: (k,) values there, interpolated with a
    monotone cubic so the surface has no overshoot between sections. Beyond the last
    sections the tube ends in half-ellipsoids of height cap_low / cap_high.
    """

    ys: Sequence[float]
    cx: Sequence[float]
    cz: Sequence[float]
    a: Sequence[float]
    b: Sequence[float]
    cap_low: float = 0.05
    cap_high: float = 0.05

    def __post_init__(self) -> None:
        ys = np.asarray(self.ys, float)
        self._lo, self._hi = float(ys[0]), float(ys[-1])
        self._interp = PchipInterpolator(ys, np.stack([self.cx, self.cz, self.a, self.b], axis=1), axis=0)

    def __call__(self, p: np.ndarray) -> np.ndarray:
        y = p[:, 1]
        yc = np.clip(y, self._lo, self._hi)
        cx, cz, a, b = self._interp(yc).T
        below = np.maximum(self._lo - y, 0.0) / self.cap_low
        above = np.maximum(y - self._hi, 0.0) / self.cap_high
        rho = np.sqrt(((p[:, 0] - cx) / a) ** 2 + ((p[:, 2] - cz) / b) ** 2 + below**2 + above**2)
        return (rho - 1.0) * np.sqrt(a * b)

    def at(self, y: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
        """cx, cz, a, b (each (n,)) of the sections at heights y (n,), clamped to the tube's span."""
        return tuple(self._interp(np.clip(y, self._lo, self._hi)).T)

    def bounds(self) -> tuple[np.ndarray, np.ndarray]:
        """(3,), (3,) corners of a box holding the solid."""
        y = np.linspace(self._lo, self._hi, 200)
        cx, cz, a, b = self._interp(y).T
        lo = np.array([(cx - a).min(), self._lo - self.cap_low, (cz - b).min()])
        hi = np.array([(cx + a).max(), self._hi + self.cap_high, (cz + b).max()])
        return lo, hi


@dataclass
class SegmentTube:
    """A tube along the segment p0 -> p1 with elliptical sections whose semi-axes go
    linearly from (a0, b0) to (a1, b1); a is measured along ``up`` (made orthogonal to
    the axis), b across. Ends are half-ellipsoids, so an uncut end is closed and round.
    """

    p0: Sequence[float]
    p1: Sequence[float]
    a0: float
    b0: float
    a1: float
    b1: float
    up: Sequence[float] = (0.0, 1.0, 0.0)

    def __post_init__(self) -> None:
        self._p0 = np.asarray(self.p0, float)
        axis = np.asarray(self.p1, float) - self._p0
        self._len = float(np.linalg.norm(axis))
        self._d = axis / self._len
        up = np.asarray(self.up, float)
        e1 = up - (up @ self._d) * self._d
        self._e1 = e1 / np.linalg.norm(e1)
        self._e2 = np.cross(self._d, self._e1)

    def __call__(self, p: np.ndarray) -> np.ndarray:
        q = p - self._p0
        s = q @ self._d
        t = np.clip(s / self._len, 0.0, 1.0)
        a = self.a0 + (self.a1 - self.a0) * t
        b = self.b0 + (self.b1 - self.b0) * t
        overshoot = (s - t * self._len) / np.minimum(a, b)
        rho = np.sqrt((q @ self._e1 / a) ** 2 + (q @ self._e2 / b) ** 2 + overshoot**2)
        return (rho - 1.0) * np.sqrt(a * b)

    def bounds(self) -> tuple[np.ndarray, np.ndarray]:
        """(3,), (3,) corners of a box holding the solid."""
        r = max(self.a0, self.b0, self.a1, self.b1)
        ends = np.stack([self._p0 - r * self._d, self._p0 + (self._len + r) * self._d])
        return ends.min(axis=0) - r, ends.max(axis=0) + r


def union_bounds(parts: Sequence, margin: float) -> tuple[np.ndarray, np.ndarray]:
    """Box (3,), (3,) holding every part (and their mirror images in x), grown by margin."""
    boxes = [p.bounds() for p in parts]
    lo = np.min([b[0] for b in boxes], axis=0)
    hi = np.max([b[1] for b in boxes], axis=0)
    w = max(abs(lo[0]), abs(hi[0]))
    lo[0], hi[0] = -w, w
    return lo - margin, hi + margin


def smooth_union(fields: Sequence[Field], blend: float) -> Field:
    """The union of solids with fillets of about ``blend`` metres where they meet
    (polynomial smooth minimum), so a sleeve or a leg grows out of the torso without a crease."""

    def field(p: np.ndarray) -> np.ndarray:
        d = fields[0](p)
        for f in fields[1:]:
            e = f(p)
            h = np.clip(0.5 + 0.5 * (e - d) / blend, 0.0, 1.0)
            d = e * (1 - h) + d * h - blend * h * (1 - h)
        return d

    return field


def union(fields: Sequence[Field]) -> Field:
    """The plain union of solids that do not touch (no fillet that could bridge them)."""
    return lambda p: np.min(np.stack([f(p) for f in fields]), axis=0)
