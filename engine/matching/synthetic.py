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
    """Every single patch, every neighbour pair, then random connected groups of 3..max_size
    patches (distinct), smaller ones likelier, as a distortion-ranked candidate list is."""
    n = len(neighbours)
    groups = [(p,) for p in range(n)]
    groups += sorted({tuple(sorted((a, b))) for a in range(n) for b in neighbours[a]})
    groups = groups[:n_segments]
    seen = set(groups)
    tries = 0
    sizes = np.arange(3, max_size + 1)
    weights = 1.0 / (sizes - 1.0) ** 2
    weights /= weights.sum()
    while len(groups) < n_segments and tries < 200 * n_segments:
        tries += 1
        size = int(rng.choice(sizes, p=weights)) if max_size >= 3 else 2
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


def voronoi_garment(n_patches: int, n_segments: int, max_size: int, rng: np.random.Generator, garment: str):
    """Patches = Voronoi cells of random points in a random rectangle; segments as in
    :func:`random_segments`; returns (segments, fine polygons, coarse polygons, areas).

    fine: the group's outline resampled to about 3 vertices per corner-to-corner edge
    unit length of 0.02 (~100-300 vertices); coarse: its corners.
    """
    import shapely
    from shapely.geometry import MultiPoint, box
    from shapely.ops import unary_union

    w, h = rng.uniform(0.6, 1.4), rng.uniform(0.6, 1.4)
    pts = rng.uniform(0, 1, (n_patches, 2)) * [w, h]
    frame = box(0, 0, w, h)
    cells_raw = shapely.voronoi_polygons(MultiPoint(pts), extend_to=frame)
    cells = [None] * n_patches
    for c in cells_raw.geoms:
        k = int(np.argmin([c.distance(shapely.Point(p)) for p in pts]))
        cells[k] = c.intersection(frame)
    neighbours = [set() for _ in range(n_patches)]
    for a in range(n_patches):
        for b in range(a + 1, n_patches):
            if cells[a].intersection(cells[b]).length > 1e-9:
                neighbours[a].add(b)
                neighbours[b].add(a)
    segs = random_segments(neighbours, n_segments, max_size, rng, garment)
    fine, coarse, areas = [], [], []
    for s in segs:
        g = unary_union([cells[p] for p in s.patches])
        if g.geom_type != "Polygon":
            g = g.convex_hull
        g = shapely.geometry.polygon.orient(shapely.Polygon(g.exterior), 1.0).simplify(1e-9)
        corners = np.asarray(g.exterior.coords)[:-1]
        dense = np.asarray(g.segmentize(g.length / 200.0).exterior.coords)[:-1]
        coarse.append(corners)
        fine.append(dense)
        areas.append(g.area)
    return segs, fine, coarse, np.array(areas)


def voronoi_instance(n_patches: int = 30, n_segments: int = 300, max_size: int = 6, seed: int = 0,
                     lam: float = 0.2, beta: float = 1.0):
    """(segments_a, segments_b, D, polygons) with D the paper's segment distance between
    the outlines of Voronoi-cell groups on two random garments (no mirroring).

    polygons: dict with "fine_a", "coarse_a", "area_a", and the same for b.
    """
    from ..distance.segment_distance import scale_distance
    from ..distance.matrices import turning_distance_matrix

    rng = np.random.default_rng(seed)
    sa, fa, ca, aa = voronoi_garment(n_patches, n_segments, max_size, rng, "A")
    sb, fb, cb, ab = voronoi_garment(n_patches, n_segments, max_size, rng, "B")
    D = ((1 - lam) * turning_distance_matrix(fa, fb) + lam * turning_distance_matrix(ca, cb)
         + beta * scale_distance(aa, ab))
    return sa, sb, D, dict(fine_a=fa, coarse_a=ca, area_a=aa, fine_b=fb, coarse_b=cb, area_b=ab)
