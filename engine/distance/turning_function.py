"""Turning functions of closed polygons (Arkin et al. 1991), one at a time or batched.

A polygon's turning function theta(s) maps normalised arc length s in [0, 1) to the
direction of the edge at s: it starts at the first edge's direction and grows by each
exterior angle, by 2 pi over a counter-clockwise loop, and extends past 1 by
theta(s + 1) = theta(s) + tau (tau = total turning). Every distance of this package is
computed from these step functions; the helpers here (mirroring, dropping straight
vertices, padded stacks) exist so each method starts from the same representation.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import List, Sequence, Tuple

import numpy as np

from ..geometry.polygon import TWO_PI, signed_area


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


def turning_function(poly: np.ndarray) -> TurningFunction:
    """Turning function of a closed polygon (n, 2), n >= 3 distinct vertices.

    A clockwise polygon is reversed first, so every simple polygon turns by +2 pi (the
    sweeps and the grid bound rely on equal total turning).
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
