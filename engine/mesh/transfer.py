"""Carrying results on a garment's working copy back to the full mesh it was remeshed from.

A garment with more faces than the method needs is worked on as a remeshed copy
(engine.mesh.load); everything the method makes per face (patch labels, segment and
panel regions) is a label of the copy's faces. Both meshes are the same surface to
within half an edge length, so each full face takes the label of the working face
nearest its centroid (exact point-to-triangle distance over an AABB tree, libigl), and
the full face's area then counts for that label: the labels' areas agree to the few
per cent the two tessellations differ along the labels' borders.
"""

from __future__ import annotations

from dataclasses import dataclass

import igl
import numpy as np


@dataclass
class FaceTransfer:
    """The map from a full mesh's faces to the working copy's.

    working_face: (m_full,) int64, the working face nearest each full face's centroid.
    offset: (m_full,) float64 metres, that centroid's distance to the working surface
    (how far the copy is from the file's surface there).
    full_areas: (m_full,) float64 m^2, each full face's area.
    n_working: faces of the working copy (labels passed in must have this length).
    """

    working_face: np.ndarray
    offset: np.ndarray
    full_areas: np.ndarray
    n_working: int

    @property
    def n_full(self) -> int:
        return int(len(self.working_face))

    def labels(self, per_working_face: np.ndarray) -> np.ndarray:
        """(m_full, ...) the working copy's per-face values ``per_working_face``
        ((n_working, ...), any dtype: labels, colours, keys) on the full mesh's faces."""
        values = np.asarray(per_working_face)
        if len(values) != self.n_working:
            raise ValueError(f"{len(values)} values for a working copy of {self.n_working} faces")
        return values[self.working_face]

    def full_faces(self, working_faces: np.ndarray) -> np.ndarray:
        """(k,) int64 the full faces mapped onto any of ``working_faces`` ((j,) int ids)."""
        hit = np.zeros(self.n_working, dtype=bool)
        hit[np.asarray(working_faces, dtype=np.int64)] = True
        return np.flatnonzero(hit[self.working_face])

    def area_of(self, working_faces: np.ndarray) -> float:
        """Full-mesh area (m^2) of the region the working faces ``working_faces`` cover."""
        return float(self.full_areas[self.full_faces(working_faces)].sum())


def face_areas(vertices: np.ndarray, faces: np.ndarray) -> np.ndarray:
    """(m,) float64 areas of faces (m, 3) int of vertices (n, 3) float."""
    t = np.asarray(vertices, float)[np.asarray(faces, np.int64)]
    return 0.5 * np.linalg.norm(np.cross(t[:, 1] - t[:, 0], t[:, 2] - t[:, 0]), axis=1)


def map_faces(full_vertices: np.ndarray, full_faces: np.ndarray, working_vertices: np.ndarray,
              working_faces: np.ndarray) -> FaceTransfer:
    """Map each face of the full mesh (V (n, 3) float, F (m, 3) int) to the working face
    (of V' (n', 3), F' (m', 3)) nearest its centroid."""
    fv = np.asarray(full_vertices, dtype=np.float64)
    ff = np.asarray(full_faces, dtype=np.int64)
    wv = np.ascontiguousarray(working_vertices, dtype=np.float64)
    wf = np.ascontiguousarray(working_faces, dtype=np.int64)
    centroids = np.ascontiguousarray(fv[ff].mean(axis=1))
    sq, nearest, _ = igl.point_mesh_squared_distance(centroids, wv, wf)
    return FaceTransfer(working_face=np.asarray(nearest, dtype=np.int64), offset=np.sqrt(np.maximum(sq, 0.0)),
                        full_areas=face_areas(fv, ff), n_working=len(wf))


def surface_distance(points: np.ndarray, vertices: np.ndarray, faces: np.ndarray) -> np.ndarray:
    """(k,) float64 metres: the distance of each point (k, 3) to the surface (V (n, 3), F (m, 3))."""
    p = np.ascontiguousarray(points, dtype=np.float64).reshape(-1, 3)
    sq, _, _ = igl.point_mesh_squared_distance(p, np.ascontiguousarray(vertices, dtype=np.float64),
                                               np.ascontiguousarray(faces, dtype=np.int64))
    return np.sqrt(np.maximum(sq, 0.0))
