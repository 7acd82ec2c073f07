"""The face adjacency (dual) graph of a garment, with the edge geometry the layout needs.

Every later step (field solve, region growing, topology checks, seams) works on faces and
the mesh edges between them, so this is computed once per garment.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import scipy.sparse

from ..geometry.edges import edge_table


@dataclass
class DualGraph:
    """Edges of a triangle mesh seen from its faces.

    edge_verts: (e, 2) int64 vertex ids of each undirected edge (sorted);
    edge_faces: (e, 2) int64 the two faces of an edge, second = -1 on the garment boundary;
    edge_len: (e,) float64 metres; face_edges: (m, 3) int64 edge id of face side k
    (corner k to corner k + 1); centroids, normals: (m, 3); areas: (m,);
    interior: (i,) int64 ids of edges with two faces.
    """

    vertices: np.ndarray
    faces: np.ndarray
    edge_verts: np.ndarray
    edge_faces: np.ndarray
    edge_len: np.ndarray
    face_edges: np.ndarray
    centroids: np.ndarray
    normals: np.ndarray
    areas: np.ndarray
    interior: np.ndarray

    @property
    def n_faces(self) -> int:
        return int(len(self.faces))

    def adjacency(self, weights: np.ndarray | None = None) -> scipy.sparse.csr_matrix:
        """(m, m) symmetric sparse matrix over interior edges; ``weights`` (i,) per interior
        edge, 1 when omitted."""
        a, b = self.edge_faces[self.interior].T
        w = np.ones(len(a)) if weights is None else np.asarray(weights, dtype=float)
        m = self.n_faces
        return scipy.sparse.coo_matrix(
            (np.concatenate([w, w]), (np.concatenate([a, b]), np.concatenate([b, a]))), shape=(m, m)
        ).tocsr()


def build_dual_graph(vertices: np.ndarray, faces: np.ndarray) -> DualGraph:
    """Build the dual graph of a manifold triangle mesh (n, 3) / (m, 3)."""
    v = np.asarray(vertices, dtype=np.float64)
    f = np.asarray(faces, dtype=np.int64)
    edges, face_edges, edge_faces = edge_table(f)
    tri = v[f]
    cr = np.cross(tri[:, 1] - tri[:, 0], tri[:, 2] - tri[:, 0])
    dbl = np.linalg.norm(cr, axis=1)
    normals = cr / np.maximum(dbl, 1e-300)[:, None]
    return DualGraph(
        vertices=v,
        faces=f,
        edge_verts=edges.astype(np.int64),
        edge_faces=edge_faces,
        edge_len=np.linalg.norm(v[edges[:, 1]] - v[edges[:, 0]], axis=1),
        face_edges=face_edges,
        centroids=tri.mean(axis=1),
        normals=normals,
        areas=0.5 * dbl,
        interior=np.flatnonzero(edge_faces[:, 1] >= 0),
    )
