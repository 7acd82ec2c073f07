"""Synthetic matching instances for tests and benchmarks: random patch graphs, connected
candidate segments of 1..6 patches, and a distance of the same form as the real D.

Segments made here carry no flattening (``flattening=None``): the program only reads
``patches``. The distance is |log area_a - log area_b| (area = sum of random patch
areas) plus a shape term, the Euclidean distance of random per-segment shape features.
"""

from __future__ import annotations

from typing import List, Tuple

import numpy as np
from scipy.spatial import Delaunay

from ..model import Segment


def random_patch_graph(n_patches: int, rng: np.random.Generator) -> List[set]:
    """Neighbour sets of a planar patch graph (Delaunay of random points)."""
    pts = rng.uniform(0, 1, (n_patches, 2))
    nb = [set() for _ in range(n_patches)]
    for tri in Delaunay(pts).simplices:
        for i in range(3):
            a, b = int(tri[i]), int(tri[(i + 1) % 3])
            nb[a].add(b)
            nb[b].add(a)
    return nb


def random_segments(neighbours: List[set], n_segments: int, max_size: int, rng: np.random.Generator,
                    garment: str = "A") -> List[Segment]:
    """Every single patch, then random connected groups of 2..max_size patches (distinct)."""
    n = len(neighbours)
    groups = [(p,) for p in range(n)]
    seen = set(groups)
    tries = 0
    while len(groups) < n_segments and tries < 200 * n_segments:
        tries += 1
        size = int(rng.integers(2, max_size + 1))
        g = {int(rng.integers(n))}
        while len(g) < size:
            frontier = sorted(set().union(*(neighbours[p] for p in g)) - g)
            if not frontier:
                break
            g.add(int(rng.choice(frontier)))
        key = tuple(sorted(g))
        if key not in seen:
            seen.add(key)
            groups.append(key)
    return [Segment(id=k, garment=garment, patches=g, flattening=None) for k, g in enumerate(groups)]


def synthetic_instance(n_patches: int = 30, n_segments: int = 300, max_size: int = 6, seed: int = 0,
                       shape_weight: float = 0.5) -> Tuple[List[Segment], List[Segment], np.ndarray]:
    """(segments_a, segments_b, D (na, nb)) on two random garments of n_patches each."""
    rng = np.random.default_rng(seed)
    out = []
    for garment in ("A", "B"):
        segs = random_segments(random_patch_graph(n_patches, rng), n_segments, max_size, rng, garment)
        area = rng.uniform(0.5, 1.5, n_patches)
        seg_area = np.array([area[list(s.patches)].sum() for s in segs])
        features = rng.normal(0, 1, (len(segs), 3))
        out.append((segs, seg_area, features))
    (sa, aa, fa), (sb, ab, fb) = out
    D = np.abs(np.log(aa)[:, None] - np.log(ab)[None, :])
    D += shape_weight * np.linalg.norm(fa[:, None, :] - fb[None, :, :], axis=2)
    return sa, sb, D
