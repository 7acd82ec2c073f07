"""Do the two sides of every seam meet on the garment?

Each side's stretch of sewing line is put back on the garment: panel coordinates ->
its placement on the region's flattening -> the flattening's triangle under it -> the
same barycentric point on the garment in 3D. A seam meets when its two ends land within
MEET_TOLERANCE of each other and every point of each side within MEET_TOLERANCE of the
other side (the two curves' Hausdorff distance): whatever the two sides differ in
length is eased in between the notches, so points at equal shares need not coincide.
Where a line runs on the panel's edge instead of the garment's own line (the fabric does
not reach it) the two sides come apart by about that gap.
"""

from __future__ import annotations

from typing import Dict

import igl
import numpy as np

from ...model import Design, Placement, Segment, SewingLine, SewnSeam
from ...geometry.polyline import distance_to_polyline, points_at

MEET_TOLERANCE = 0.005  # metres
SAMPLES = 41


def to_garment(points: np.ndarray, placement: Placement, seg: Segment, vertices: np.ndarray) -> np.ndarray:
    """(n, 2) panel coordinates -> (n, 3) points on the garment through region ``seg``."""
    fl = seg.flattening
    uv = np.asarray(fl.uv, float)
    faces = np.asarray(fl.local_faces, np.int64)
    q = placement.apply(points)
    v3 = np.c_[uv, np.zeros(len(uv))]
    _, face, near = igl.point_mesh_squared_distance(np.c_[q, np.zeros(len(q))], v3, faces)
    tri = uv[faces[face]]  # (n, 3, 2)
    a, b, c = tri[:, 0], tri[:, 1], tri[:, 2]
    p = near[:, :2]
    v0, v1, v2 = b - a, c - a, p - a
    den = v0[:, 0] * v1[:, 1] - v1[:, 0] * v0[:, 1]
    den = np.where(np.abs(den) < 1e-30, 1e-30, den)
    wb = (v2[:, 0] * v1[:, 1] - v1[:, 0] * v2[:, 1]) / den
    wc = (v0[:, 0] * v2[:, 1] - v2[:, 0] * v0[:, 1]) / den
    wa = 1.0 - wb - wc
    gv = np.asarray(vertices, float)[np.asarray(fl.vertex_ids, np.int64)[faces[face]]]  # (n, 3, 3)
    return wa[:, None] * gv[:, 0] + wb[:, None] * gv[:, 1] + wc[:, None] * gv[:, 2]


def _side_points(seam: SewnSeam, first: bool, line: SewingLine, shares: np.ndarray) -> np.ndarray:
    st, length = (seam.first, seam.length_first) if first else (seam.second, seam.length_second)
    g = shares if (first or seam.aligned) else 1.0 - shares
    return points_at(np.asarray(line.points, float), st.start + g * length)


def seam_gaps_3d(design: Design, side: str, seams, lines: Dict[int, SewingLine]) -> Dict[str, float]:
    """Seam label -> largest 3D distance between its two sides (metres)."""
    segs = design.segments_a if side == "A" else design.segments_b
    vertices = design.cut_garment(side).vertices
    panels = {p.id: p for p in design.panels}
    shares = np.linspace(0.0, 1.0, SAMPLES)
    out = {}
    for seam in seams:
        pts = []
        for first, st in ((True, seam.first), (False, seam.second)):
            p = panels[st.panel]
            placement = p.placement_a if side == "A" else p.placement_b
            seg = segs[p.seg_a if side == "A" else p.seg_b]
            pts.append(to_garment(_side_points(seam, first, lines[st.panel], shares), placement, seg, vertices))
        ends = max(float(np.linalg.norm(pts[0][0] - pts[1][0])), float(np.linalg.norm(pts[0][-1] - pts[1][-1])))
        out[seam.label] = max(ends, float(distance_to_polyline(pts[0], pts[1]).max()),
                              float(distance_to_polyline(pts[1], pts[0]).max()))
    return out
