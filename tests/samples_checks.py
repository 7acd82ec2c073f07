"""Mesh checks shared by the sample-garment tests (topology, triangle quality)."""

from __future__ import annotations

from collections import defaultdict

import numpy as np
import trimesh
from scipy.sparse import coo_matrix
from scipy.sparse.csgraph import connected_components


def n_components(faces: np.ndarray) -> int:
    m = trimesh.Trimesh(np.zeros((faces.max() + 1, 3)), faces, process=False)
    return int(trimesh.graph.connected_components(m.face_adjacency, nodes=np.arange(len(faces)), min_len=1).__len__())


def edge_face_counts(faces: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Unique undirected edges (k, 2) and how many faces use each (k,)."""
    e = np.sort(np.concatenate([faces[:, [0, 1]], faces[:, [1, 2]], faces[:, [2, 0]]]), axis=1)
    return np.unique(e, axis=0, return_counts=True)


def directed_edges_unique(faces: np.ndarray) -> bool:
    """Consistent orientation: no directed edge is used twice."""
    d = np.concatenate([faces[:, [0, 1]], faces[:, [1, 2]], faces[:, [2, 0]]])
    return len(np.unique(d, axis=0)) == len(d)


def vertex_manifold(faces: np.ndarray) -> bool:
    """Every vertex's faces form one fan (faces linked through shared edges)."""
    around = defaultdict(list)
    for fi, f in enumerate(faces):
        for v in f:
            around[int(v)].append(fi)
    for v, fs in around.items():
        # Link edges: for each face, the two other corners; a fan is one connected link.
        link = [tuple(int(x) for x in faces[fi] if x != v) for fi in fs]
        nodes = {x for e in link for x in e}
        adj = defaultdict(set)
        for a, b in link:
            adj[a].add(b)
            adj[b].add(a)
        start = next(iter(nodes))
        seen, stack = {start}, [start]
        while stack:
            for w in adj[stack.pop()]:
                if w not in seen:
                    seen.add(w)
                    stack.append(w)
        if seen != nodes:
            return False
    return True


def boundary_loops(faces: np.ndarray) -> int:
    edges, counts = edge_face_counts(faces)
    b = edges[counts == 1]
    if len(b) == 0:
        return 0
    n = int(faces.max()) + 1
    g = coo_matrix((np.ones(len(b)), (b[:, 0], b[:, 1])), shape=(n, n))
    _, label = connected_components(g, directed=False)
    return len(np.unique(label[np.unique(b)]))


def min_angles_deg(vertices: np.ndarray, faces: np.ndarray) -> np.ndarray:
    """(m,) smallest corner angle of each face, degrees."""
    t = vertices[faces]
    out = []
    for i in range(3):
        u = t[:, (i + 1) % 3] - t[:, i]
        w = t[:, (i + 2) % 3] - t[:, i]
        c = (u * w).sum(1) / (np.linalg.norm(u, axis=1) * np.linalg.norm(w, axis=1))
        out.append(np.degrees(np.arccos(np.clip(c, -1, 1))))
    return np.min(out, axis=0)
