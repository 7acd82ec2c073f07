"""Rebuild a garment from its shared panels (paper Section 4.3, last paragraph).

Each panel is triangulated finely in panel coordinates, placed on its region's
flattening (Placement.apply), and every vertex is lifted into 3D through that
flattening: barycentric coordinates in the flattened triangle holding it, or, for a point
outside the flattening (panel excess), coordinates extrapolated from the nearest
flattened triangle, so the excess continues the surface smoothly instead of folding.
Triangles flipped over or crushed in the flattening (the crease faces the candidate
limits let off) are skipped: extrapolated through them, a point lands metres away.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Dict, Iterable, List, Union

import igl
import numpy as np
from scipy.spatial import Delaunay
from shapely import contains_xy
from shapely.geometry import Polygon

from ..errors import ReconfigError
from ..model import Flattening, Garment, Panel, Segment


@dataclass
class ReconstructedGarment:
    """vertices: (n, 3) float64; faces: (m, 3) int64; face_panel: (m,) int64 panel id."""

    garment: str
    vertices: np.ndarray
    faces: np.ndarray
    face_panel: np.ndarray

    def area(self) -> float:
        v = self.vertices[self.faces]
        return float(0.5 * np.linalg.norm(np.cross(v[:, 1] - v[:, 0], v[:, 2] - v[:, 0]), axis=1).sum())


def triangulate_polygon(poly: np.ndarray, resolution: float):
    """Fine triangulation of a simple polygon: boundary samples every ``resolution``
    metres at most, plus a grid inside kept half a step clear of the boundary (so no
    sliver triangles), Delaunay, and triangles whose centroid is outside dropped.

    Returns (points (n, 2), triangles (m, 3) int64).
    """
    poly = np.asarray(poly, dtype=float)
    k = len(poly)
    boundary = []
    for i in range(k):
        a, b = poly[i], poly[(i + 1) % k]
        steps = max(1, int(np.ceil(np.linalg.norm(b - a) / resolution)))
        t = np.arange(steps)[:, None] / steps
        boundary.append(a + t * (b - a))
    boundary = np.vstack(boundary)
    shape = Polygon(poly)
    lo, hi = poly.min(axis=0), poly.max(axis=0)
    gx = np.arange(lo[0] + resolution / 2, hi[0], resolution)
    gy = np.arange(lo[1] + resolution / 2, hi[1], resolution)
    grid = np.stack(np.meshgrid(gx, gy), axis=-1).reshape(-1, 2)
    inner = shape.buffer(-0.5 * resolution)
    grid = grid[contains_xy(inner, grid[:, 0], grid[:, 1])] if len(grid) and not inner.is_empty else grid[:0]
    pts = np.vstack([boundary, grid])
    tri = Delaunay(pts).simplices
    cent = pts[tri].mean(axis=1)
    keep = contains_xy(shape, cent[:, 0], cent[:, 1])
    return pts, tri[keep].astype(np.int64)


CRUSHED = 0.1  # a flattened face with less than this share of its 3D area is crushed


def _well_laid(flattening: Flattening, garment: Garment) -> np.ndarray:
    """(k,) bool: the flattening's faces that points may be lifted through: all of them but
    those flipped over or crushed (a crease the candidate limits let off, see
    engine.segments.shortfall.failure), whose barycentric coordinates would fling an
    extrapolated point far off the garment; all of them if none is left."""
    t = flattening.uv[flattening.local_faces]
    e1, e2 = t[:, 1] - t[:, 0], t[:, 2] - t[:, 0]
    a2 = 0.5 * (e1[:, 0] * e2[:, 1] - e1[:, 1] * e2[:, 0])
    p = np.asarray(garment.vertices, dtype=float)[flattening.vertex_ids[flattening.local_faces]]
    a3 = 0.5 * np.linalg.norm(np.cross(p[:, 1] - p[:, 0], p[:, 2] - p[:, 0]), axis=1)
    ok = a2 > CRUSHED * a3
    return ok if ok.any() else np.ones(len(ok), dtype=bool)


def lift(flattening: Flattening, garment: Garment, pts: np.ndarray) -> np.ndarray:
    """(n, 2) points in flattening coordinates -> (n, 3) points on (or, outside the
    flattening, extrapolated from) the garment surface."""
    uv = flattening.uv
    tri = flattening.local_faces
    v2 = np.c_[uv, np.zeros(len(uv))]
    p3 = np.c_[pts, np.zeros(len(pts))]
    laid = np.flatnonzero(_well_laid(flattening, garment))
    _, face, _ = igl.point_mesh_squared_distance(p3, v2, tri[laid])
    face = laid[face]
    corners = uv[tri[face]]  # (n, 3, 2)
    a, b, c = corners[:, 0], corners[:, 1], corners[:, 2]
    # barycentric coordinates, unclamped so points outside extrapolate
    e1, e2, d = b - a, c - a, pts - a
    det = e1[:, 0] * e2[:, 1] - e1[:, 1] * e2[:, 0]
    bad = np.abs(det) < 1e-20  # a degenerate flattened triangle: snap to its first corner
    det = np.where(bad, 1.0, det)
    l1 = np.where(bad, 0.0, (d[:, 0] * e2[:, 1] - d[:, 1] * e2[:, 0]) / det)
    l2 = np.where(bad, 0.0, (e1[:, 0] * d[:, 1] - e1[:, 1] * d[:, 0]) / det)
    w = np.c_[1.0 - l1 - l2, l1, l2]
    xyz = garment.vertices[flattening.vertex_ids[tri[face]]]  # (n, 3, 3)
    return np.einsum("nk,nkd->nd", w, xyz)


def _segment_map(segments) -> Dict[int, Segment]:
    if isinstance(segments, dict):
        return segments
    return {s.id: s for s in segments}


def _folded_parts(corners: np.ndarray, placement, flattening: Flattening) -> List[np.ndarray]:
    """The placed panel clipped to its region, in panel coordinates: what shows once the
    excess is folded inward as seam allowance (paper Section 5)."""
    from .rigid import inverse

    region = Polygon(flattening.polygon)
    if not region.is_valid:
        region = region.buffer(0)
    clipped = Polygon(placement.apply(corners)).intersection(region)
    parts = [g for g in getattr(clipped, "geoms", [clipped]) if g.geom_type == "Polygon" and g.area > 0]
    back = inverse(placement)
    out = []
    for g in parts:
        ring = np.asarray(g.exterior.coords)[:-1]
        ring = back.apply(ring)
        x, y = ring[:, 0], ring[:, 1]
        if np.dot(x, np.roll(y, -1)) - np.dot(np.roll(x, -1), y) < 0:
            ring = ring[::-1]
        out.append(ring)
    return out


def reconstruct_garment(garment: Garment, segments: Union[Dict[int, Segment], List[Segment]],
                        panels: Iterable[Panel], side: str, resolution: float = 0.01,
                        fold_excess: bool = False, progress=None, cancel=None) -> ReconstructedGarment:
    """The garment ``side`` ("A" or "B") as sewn from ``panels``: one triangle soup per
    panel (panels are separate pieces of fabric, so their meshes are not welded).

    fold_excess: False (the paper's measure): the whole panel, its excess extrapolated
    past the region; True: the panel clipped to its region, as worn with the excess
    folded in as seam allowance.
    """
    from ..progress import check

    if side not in ("A", "B"):
        raise ReconfigError(f"garment side must be 'A' or 'B', not {side!r}")
    segs = _segment_map(segments)
    panels = list(panels)
    verts, faces, owner = [], [], []
    offset = 0
    for n, p in enumerate(panels):
        check(cancel)
        seg_id = p.seg_a if side == "A" else p.seg_b
        if seg_id not in segs:
            raise ReconfigError(f"panel {p.label} is placed on segment {seg_id} of garment {side}, "
                                "which does not exist")
        placement = p.placement_a if side == "A" else p.placement_b
        corners = np.asarray(p.corners, float)
        shapes = _folded_parts(corners, placement, segs[seg_id].flattening) if fold_excess else [corners]
        if not shapes:
            continue
        tris = [triangulate_polygon(s, resolution) for s in shapes]
        pts = np.vstack([t[0] for t in tris])
        starts = np.cumsum([0] + [len(t[0]) for t in tris[:-1]])
        tri = np.vstack([t[1] + o for t, o in zip(tris, starts)])
        placed = placement.apply(pts)
        if placement.mirror:  # keep the reconstructed faces oriented like the garment's
            tri = tri[:, ::-1]
        verts.append(lift(segs[seg_id].flattening, garment, placed))
        faces.append(tri + offset)
        owner.append(np.full(len(tri), p.id, dtype=np.int64))
        offset += len(pts)
        if progress is not None:
            progress((n + 1) / max(len(panels), 1), f"panel {p.label} rebuilt on garment {side}")
    if not verts:
        return ReconstructedGarment(side, np.zeros((0, 3)), np.zeros((0, 3), np.int64), np.zeros(0, np.int64))
    return ReconstructedGarment(side, np.vstack(verts), np.vstack(faces).astype(np.int64), np.concatenate(owner))
