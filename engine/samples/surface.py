"""From an implicit solid and its openings to a clean garment surface.

Sample the solid on a grid, take its boundary (marching tetrahedra), cut the openings,
keep the one piece that is the garment, and remesh it into near-equilateral triangles
of a chosen edge length.
"""

from __future__ import annotations

from typing import Sequence

import numpy as np
import pymeshlab
from scipy.sparse import coo_matrix
from scipy.sparse.csgraph import connected_components

from .clip import Cut, EllipsoidCut, clip
from .implicit import Field
from .isosurface import march


def sample_grid(field: Field, lo: np.ndarray, hi: np.ndarray, spacing: float) -> tuple[np.ndarray, np.ndarray]:
    """Field values (nx, ny, nz) on the grid covering the box lo..hi (3,), and its origin (3,)."""
    lo = np.asarray(lo, float) - 2 * spacing
    hi = np.asarray(hi, float) + 2 * spacing
    counts = np.ceil((hi - lo) / spacing).astype(int) + 1
    axes = [lo[i] + spacing * np.arange(counts[i]) for i in range(3)]
    values = np.empty(tuple(counts))
    yz = np.stack(np.meshgrid(axes[1], axes[2], indexing="ij"), axis=-1).reshape(-1, 2)
    # One x slab at a time keeps memory flat for fine grids.
    for i, x in enumerate(axes[0]):
        pts = np.column_stack([np.full(len(yz), x), yz])
        values[i] = field(pts).reshape(counts[1], counts[2])
    return values, lo


def largest_piece(vertices: np.ndarray, faces: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """The connected component with the most faces, unused vertices dropped."""
    n = len(vertices)
    e = np.concatenate([faces[:, [0, 1]], faces[:, [1, 2]]])
    graph = coo_matrix((np.ones(len(e)), (e[:, 0], e[:, 1])), shape=(n, n))
    _, label = connected_components(graph, directed=False)
    face_label = label[faces[:, 0]]
    best = np.bincount(face_label).argmax()
    faces = faces[face_label == best]
    used = np.unique(faces)
    remap = np.full(n, -1, dtype=np.int64)
    remap[used] = np.arange(len(used))
    return vertices[used], remap[faces]


def remesh(vertices: np.ndarray, faces: np.ndarray, edge: float, iterations: int = 12) -> tuple[np.ndarray, np.ndarray]:
    """Isotropic remeshing to edge length ``edge`` metres, staying on the input surface."""
    ms = pymeshlab.MeshSet()
    ms.add_mesh(pymeshlab.Mesh(vertex_matrix=vertices, face_matrix=faces))
    ms.meshing_isotropic_explicit_remeshing(
        iterations=iterations,
        targetlen=pymeshlab.PureValue(edge),
        featuredeg=60.0,  # the surface is smooth: only the cut openings are real features
        checksurfdist=False,  # reprojection keeps it on the surface; the check costs 5x the time
    )
    m = ms.current_mesh()
    return np.asarray(m.vertex_matrix(), float), np.asarray(m.face_matrix(), np.int64)


def garment_surface(
    field: Field,
    lo: Sequence[float],
    hi: Sequence[float],
    cuts: Sequence[Cut | EllipsoidCut],
    target_faces: int = 5000,
    spacing: float = 0.008,
) -> tuple[np.ndarray, np.ndarray]:
    """Surface of ``field`` inside the box lo..hi, openings removed, remeshed to about
    ``target_faces`` triangles.

    Returns vertices (n, 3) float64 metres and faces (m, 3) int64, outward oriented.
    """
    values, origin = sample_grid(field, np.asarray(lo), np.asarray(hi), spacing)
    v, f = march(values, origin, spacing)
    v, f = clip(v, f, cuts)
    v, f = largest_piece(v, f)
    tri = v[f]
    area = 0.5 * np.linalg.norm(np.cross(tri[:, 1] - tri[:, 0], tri[:, 2] - tri[:, 0]), axis=1).sum()
    # An equilateral triangle of edge L has area L^2 sqrt(3) / 4.
    edge = float(np.sqrt(area / (target_faces * np.sqrt(3) / 4)))
    v, f = remesh(v, f, edge)
    v, f = largest_piece(v, f)
    # Round so that the file written with '%.6f' reads back as the very same mesh.
    return np.round(v, 6) + 0.0, f
