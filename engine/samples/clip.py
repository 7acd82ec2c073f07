"""Openings: cut a closed surface where a garment has its neck, hem, sleeve ends...

An opening is the part of the surface on the far side of a plane, optionally limited to
a ball around the opening (so the plane of a sleeve end does not also cut the torso it
passes through). The cut follows the plane exactly: triangles that straddle it are split.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Sequence

import numpy as np


@dataclass(frozen=True)
class Cut:
    """Remove the surface where (p - point) . normal > 0 and |p - point| < radius.

    normal points into the removed side (need not be unit length).
    """

    point: tuple[float, float, float]
    normal: tuple[float, float, float]
    radius: float = float("inf")

    def removal(self, p: np.ndarray) -> np.ndarray:
        """(n, 3) -> (n,) positive where removed, in metres near the plane."""
        n = np.asarray(self.normal, float)
        n = n / np.linalg.norm(n)
        q = p - np.asarray(self.point, float)
        side = q @ n
        if np.isinf(self.radius):
            return side
        return np.minimum(side, self.radius - np.linalg.norm(q, axis=1))


@dataclass(frozen=True)
class EllipsoidCut:
    """Remove the surface inside the ellipsoid of this centre and semi-axes (x, y, z).

    Its intersection with a smooth surface is a smooth loop, which makes a rounded
    opening (an armhole) where a plane would leave a flat one.
    """

    centre: tuple[float, float, float]
    axes: tuple[float, float, float]

    def removal(self, p: np.ndarray) -> np.ndarray:
        """(n, 3) -> (n,) positive inside, about metres near the ellipsoid."""
        axes = np.asarray(self.axes, float)
        rho = np.linalg.norm((p - np.asarray(self.centre, float)) / axes, axis=1)
        return (1.0 - rho) * float(axes.min())


def clip(vertices: np.ndarray, faces: np.ndarray, cuts: Sequence[Cut | EllipsoidCut]) -> tuple[np.ndarray, np.ndarray]:
    """The surface with every cut's region removed, orientation kept.

    vertices: (n, 3); faces: (m, 3). Returns new (n', 3), (m', 3).
    """
    h = np.max(np.stack([c.removal(vertices) for c in cuts]), axis=0)
    h = np.where(h == 0.0, -1e-12, h)  # on the plane counts as kept: no zero-length edges
    keep = h < 0
    n_keep = keep[faces].sum(axis=1)

    # Rotate each straddling face so its odd-one-out corner comes first.
    odd_kept = n_keep == 1
    straddle = (n_keep == 1) | (n_keep == 2)
    fs = faces[straddle]
    lone = np.where(odd_kept[straddle][:, None], keep[fs], ~keep[fs]).argmax(axis=1)
    rot = (lone[:, None] + np.arange(3)[None]) % 3
    fs = np.take_along_axis(fs, rot, axis=1)  # (s, 3): a = odd corner, b, c

    # New vertices on the straddling edges a-b and c-a, shared with the neighbour face.
    ends = np.concatenate([fs[:, [0, 1]], fs[:, [2, 0]]])
    lo, hi = ends.min(axis=1), ends.max(axis=1)
    key = lo * len(vertices) + hi
    uniq, inv = np.unique(key, return_inverse=True)
    ua, ub = uniq // len(vertices), uniq % len(vertices)
    t = h[ua] / (h[ua] - h[ub])
    new_v = vertices[ua] + t[:, None] * (vertices[ub] - vertices[ua])
    base = len(vertices)
    ab = base + inv[: len(fs)]
    ca = base + inv[len(fs) :]
    a, b, c = fs.T
    single = odd_kept[straddle]
    tri_one = np.stack([a, ab, ca], axis=1)[single]
    quad = ~single
    tri_two = np.concatenate(
        [np.stack([ab, b, c], axis=1)[quad], np.stack([ab, c, ca], axis=1)[quad]]
    )
    out_f = np.concatenate([faces[n_keep == 3], tri_one, tri_two])
    out_v = np.concatenate([vertices, new_v])
    used = np.unique(out_f)
    remap = np.full(len(out_v), -1, dtype=np.int64)
    remap[used] = np.arange(len(used))
    return out_v[used], remap[out_f]
