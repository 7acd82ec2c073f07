"""What the reconstruction view draws besides the rebuilt garment, in plain numpy: the
input garment as a faint ghost with its gaps (the parts no panel covers) marked, each
panel's number at the centre of its region, and the small offsets that stop the
panels and the ghost from fighting over one depth (flicker).

Why offsets: the garment as worn lies on the input surface itself, and whole panels
(full excess) overlap their neighbours past their regions; the GPU then picks one
surface or the other per pixel and per frame. Each panel is lifted along its normals by
its own small step instead, so one panel is always on top, the same one every frame.
"""

from __future__ import annotations

from typing import List, Tuple

import numpy as np

LIFT_M = 0.0006  # the as-worn garment floats this far off the ghost
STEP_M = 0.0006  # whole panels: one more step per panel (three layers, repeating)
GHOST_RGB = (0.78, 0.79, 0.82)
GAP_RGB = (0.86, 0.12, 0.12)  # where no panel reaches: red on the ghost
GHOST_OPACITY = 0.22
LABEL_OUT_M = 0.015  # panel numbers float this far off the fabric


def vertex_normals(vertices: np.ndarray, faces: np.ndarray) -> np.ndarray:
    """(n, 3) unit normals, each the area-weighted mean of its faces' normals."""
    v = np.asarray(vertices, float)
    f = np.asarray(faces, np.int64)
    fn = np.cross(v[f[:, 1]] - v[f[:, 0]], v[f[:, 2]] - v[f[:, 0]])
    out = np.zeros_like(v)
    for k in range(3):
        np.add.at(out, f[:, k], fn)
    n = np.linalg.norm(out, axis=1, keepdims=True)
    return out / np.where(n > 0, n, 1.0)


def layered(vertices: np.ndarray, faces: np.ndarray, face_panel: np.ndarray, full_excess: bool) -> np.ndarray:
    """The vertices lifted off the garment: as worn by LIFT_M; whole panels by LIFT_M plus
    STEP_M for every layer (panel order, three layers), so overlapping excess never
    shares a depth with its neighbour. Panels are separate triangle soups, so each
    vertex belongs to one panel."""
    v = np.asarray(vertices, float)
    if not len(v):
        return v
    f = np.asarray(faces, np.int64)
    lift = np.full(len(v), LIFT_M)
    if full_excess:
        panel_of_vertex = np.zeros(len(v), np.int64)
        panel_of_vertex[f.ravel()] = np.repeat(np.asarray(face_panel, np.int64), 3)
        ranks = {p: i for i, p in enumerate(np.unique(face_panel))}
        lift += STEP_M * (1 + np.array([ranks.get(int(p), 0) % 3 for p in panel_of_vertex]))
    return v + vertex_normals(v, f) * lift[:, None]


def panel_labels(vertices: np.ndarray, faces: np.ndarray, face_panel: np.ndarray,
                 labels: dict) -> List[Tuple[str, np.ndarray]]:
    """(label, point) per panel: the centre of the faces it covers, moved to the nearest
    of its faces so the number sits on the fabric (a curved panel's mean point lies
    inside the body), then LABEL_OUT_M outwards so the fabric does not hide it (labels
    behind the garment are hidden by depth)."""
    v = np.asarray(vertices, float)
    f = np.asarray(faces, np.int64)
    if not len(f):
        return []
    tri = v[f]
    centres = tri.mean(axis=1)
    area = 0.5 * np.linalg.norm(np.cross(tri[:, 1] - tri[:, 0], tri[:, 2] - tri[:, 0]), axis=1)
    # the garment's axis (y up): outwards is away from it, at the label's height
    middle_xz = (centres * area[:, None]).sum(axis=0) / max(area.sum(), 1e-12)
    out = []
    for pid in np.unique(face_panel):
        mine = np.flatnonzero(face_panel == pid)
        w = area[mine]
        c = (centres[mine] * w[:, None]).sum(axis=0) / max(w.sum(), 1e-12)
        nearest = mine[np.argmin(np.linalg.norm(centres[mine] - c, axis=1))]
        middle = np.array([middle_xz[0], centres[nearest, 1], middle_xz[2]])
        n = np.cross(tri[nearest, 1] - tri[nearest, 0], tri[nearest, 2] - tri[nearest, 0])
        n = n / max(np.linalg.norm(n), 1e-12)
        if np.dot(n, centres[nearest] - middle) < 0:  # outwards, whatever the faces' order
            n = -n
        out.append((str(labels.get(int(pid), pid)), centres[nearest] + n * LABEL_OUT_M))
    return out


def gap_faces(garment_vertices: np.ndarray, garment_faces: np.ndarray, rec_vertices: np.ndarray,
              reach: float) -> np.ndarray:
    """(m,) bool: the input faces whose centre is farther than ``reach`` from every
    reconstructed vertex (no panel covers them)."""
    from scipy.spatial import cKDTree

    gv = np.asarray(garment_vertices, float)
    centres = gv[np.asarray(garment_faces, np.int64)].mean(axis=1)
    if not len(rec_vertices):
        return np.ones(len(centres), bool)
    d, _ = cKDTree(np.asarray(rec_vertices, float)).query(centres, k=1)
    return d > reach


def ghost_rgb(gaps: np.ndarray) -> np.ndarray:
    """(m, 3) uint8: the ghost's colour per face, gaps in red."""
    out = np.empty((len(gaps), 3), float)
    out[:] = GHOST_RGB
    out[gaps] = GAP_RGB
    return (out * 255).round().astype(np.uint8)
