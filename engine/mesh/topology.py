"""Topology of a triangle mesh: edges, pieces, non-manifold spots and boundary loops.

All functions take faces: (m, 3) int64 indices into n vertices and work on the
combinatorics only (except lengths), so they are valid before and after orientation.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import List

import numpy as np
import scipy.sparse
import scipy.sparse.csgraph


@dataclass
class EdgeTable:
    """Undirected edges of a mesh.

    edges: (e, 2) int64, sorted pairs (i < j); face_count: (e,) int64 faces using each edge;
    face_edges: (m, 3) int64, the edge id of face edge k, from corner k to corner k + 1.
    """

    edges: np.ndarray
    face_count: np.ndarray
    face_edges: np.ndarray


@dataclass
class Topology:
    """What the rest of the engine needs to know about a mesh's shape as a surface.

    component_faces: (m,) int64 piece of each face (pieces joined through shared vertices).
    boundary_loops: each loop's vertex ids, (k,) int64, in order along the loop.
    """

    n_components: int
    component_faces: np.ndarray
    n_edges: int
    non_manifold_edges: int
    non_manifold_vertices: int
    boundary_loops: List[np.ndarray] = field(default_factory=list)


def edge_table(faces: np.ndarray) -> EdgeTable:
    f = np.asarray(faces, dtype=np.int64).reshape(-1, 3)
    half = np.stack([f, np.roll(f, -1, axis=1)], axis=2).reshape(-1, 2)
    und = np.sort(half, axis=1)
    # One int64 key per edge: 1-D unique is many times faster than unique over rows.
    base = np.int64(und.max() + 1) if len(und) else np.int64(1)
    keys, inverse, counts = np.unique(und[:, 0] * base + und[:, 1], return_inverse=True, return_counts=True)
    edges = np.stack([keys // base, keys % base], axis=1)
    return EdgeTable(edges.reshape(-1, 2), counts, inverse.reshape(-1, 3))


def face_components(faces: np.ndarray, n_vertices: int) -> tuple[int, np.ndarray]:
    """Pieces of the mesh: faces linked through shared vertices. Returns (count, (m,) label)."""
    f = np.asarray(faces, dtype=np.int64).reshape(-1, 3)
    m = len(f)
    if m == 0:
        return 0, np.zeros(0, dtype=np.int64)
    rows = np.repeat(np.arange(m), 3)
    inc = scipy.sparse.coo_matrix((np.ones(3 * m), (rows, f.ravel())), shape=(m, n_vertices)).tocsr()
    # Bipartite face-vertex graph: its components are the pieces.
    graph = scipy.sparse.bmat([[None, inc], [inc.T, None]])
    _, labels = scipy.sparse.csgraph.connected_components(graph, directed=False)
    face_labels = labels[:m]
    _, face_labels = np.unique(face_labels, return_inverse=True)
    return int(face_labels.max() + 1), face_labels.astype(np.int64)


def count_non_manifold_vertices(faces: np.ndarray, n_vertices: int, table: EdgeTable | None = None) -> int:
    """Vertices whose incident faces do not form a single fan (a bow-tie or a pinch).

    Faces around a vertex are linked when they share an edge at that vertex; a manifold
    vertex has exactly one such group. Faces on a non-manifold edge are linked too, so the
    ends of such an edge are counted there, not here.
    """
    f = np.asarray(faces, dtype=np.int64).reshape(-1, 3)
    if len(f) == 0:
        return 0
    t = table or edge_table(f)
    n = 3 * len(f)
    # One node per face corner; face edge k runs from corner k to corner k + 1.
    corner_vertex = f.ravel()
    start = np.arange(n)
    stop = (start // 3) * 3 + (start % 3 + 1) % 3
    edge_ids = t.face_edges.ravel()
    order = np.argsort(edge_ids, kind="stable")
    sorted_ids = edge_ids[order]
    is_first = np.r_[True, sorted_ids[1:] != sorted_ids[:-1]]
    first_of = order[np.maximum.accumulate(np.where(is_first, np.arange(n), 0))]
    # Link every occurrence of an edge to its first occurrence, corner to same-vertex corner.
    occ, ref = order[~is_first], first_of[~is_first]
    same = corner_vertex[start[occ]] == corner_vertex[start[ref]]
    links_a = np.stack([start[occ], np.where(same, start[ref], stop[ref])], axis=1)
    links_b = np.stack([stop[occ], np.where(same, stop[ref], start[ref])], axis=1)
    links = np.vstack([links_a, links_b])
    graph = scipy.sparse.coo_matrix((np.ones(len(links)), (links[:, 0], links[:, 1])), shape=(n, n))
    _, labels = scipy.sparse.csgraph.connected_components(graph, directed=False)
    groups = np.unique(corner_vertex * np.int64(n) + labels)
    per_vertex = np.bincount(groups // n, minlength=n_vertices)
    return int((per_vertex > 1).sum())


def boundary_loops(faces: np.ndarray, table: EdgeTable | None = None) -> List[np.ndarray]:
    """Loops of boundary edges (edges used by one face), each as ordered vertex ids.

    Where loops touch at a vertex the walk still closes every loop, taking the turns in
    the order the edges come; the lengths and the count stay right.
    """
    t = table or edge_table(faces)
    be = t.edges[t.face_count == 1]
    if len(be) == 0:
        return []
    adjacency: dict[int, list[int]] = {}
    for k, (a, b) in enumerate(be):
        adjacency.setdefault(int(a), []).append(k)
        adjacency.setdefault(int(b), []).append(k)
    used = np.zeros(len(be), dtype=bool)
    loops: List[np.ndarray] = []
    for start_edge in range(len(be)):
        if used[start_edge]:
            continue
        used[start_edge] = True
        start, cur = int(be[start_edge, 0]), int(be[start_edge, 1])
        loop = [start]
        while cur != start:
            loop.append(cur)
            nxt = next((k for k in adjacency[cur] if not used[k]), None)
            if nxt is None:  # an open chain (only on broken input): stop here
                break
            used[nxt] = True
            a, b = be[nxt]
            cur = int(b) if a == cur else int(a)
        loops.append(np.asarray(loop, dtype=np.int64))
    return loops


def loop_length(vertices: np.ndarray, loop: np.ndarray) -> float:
    """Length of a closed loop of vertex ids; vertices: (n, 3) float."""
    p = vertices[loop]
    return float(np.linalg.norm(p - np.roll(p, -1, axis=0), axis=1).sum())


def analyse(faces: np.ndarray, n_vertices: int) -> Topology:
    f = np.asarray(faces, dtype=np.int64).reshape(-1, 3)
    t = edge_table(f)
    n_comp, labels = face_components(f, n_vertices)
    return Topology(
        n_components=n_comp,
        component_faces=labels,
        n_edges=int(len(t.edges)),
        non_manifold_edges=int((t.face_count > 2).sum()),
        non_manifold_vertices=count_non_manifold_vertices(f, n_vertices, t),
        boundary_loops=boundary_loops(f, t),
    )


# Pieces smaller than this share of the faces or of the surface area are scan or export
# debris, or trims (a button, a bead), not garment. The area matters because CAD exports
# tessellate such trims finely: a 12 mm button of 80 faces on a 5k-face shirt is 1.6% of
# the faces but 0.04% of the area.
STRAY_PIECE_SHARE = 0.01


def stray_piece_faces(vertices: np.ndarray, faces: np.ndarray, share: float = STRAY_PIECE_SHARE) -> np.ndarray:
    """(m,) bool: the faces of pieces with less than ``share`` of the faces or of the area.

    vertices: (n, 3) float; faces: (m, 3) int. A mesh of one piece has none; when every
    piece is that small (a triangle soup), none are stray either: there is no garment to
    keep them apart from."""
    f = np.asarray(faces, dtype=np.int64).reshape(-1, 3)
    n_pieces, label = face_components(f, len(vertices))
    if n_pieces < 2:
        return np.zeros(len(f), dtype=bool)
    p = np.asarray(vertices, dtype=np.float64)[f]
    area = 0.5 * np.linalg.norm(np.cross(p[:, 1] - p[:, 0], p[:, 2] - p[:, 0]), axis=1)
    piece_faces = np.bincount(label, minlength=n_pieces)
    piece_area = np.bincount(label, weights=area, minlength=n_pieces)
    small = (piece_faces < share * len(f)) | (piece_area < share * max(float(area.sum()), 1e-300))
    if small.all():
        return np.zeros(len(f), dtype=bool)
    return small[label]


def closed_piece_faces(faces: np.ndarray, n_vertices: int) -> np.ndarray:
    """(m,) bool: the faces of pieces with no boundary edge (closed surfaces: a body or
    avatar exported with the garment, a closed trim). faces: (m, 3) int."""
    f = np.asarray(faces, dtype=np.int64).reshape(-1, 3)
    n_pieces, label = face_components(f, n_vertices)
    if n_pieces == 0:
        return np.zeros(0, dtype=bool)
    t = edge_table(f)
    open_face = (t.face_count[t.face_edges] == 1).any(axis=1)
    has_opening = np.zeros(n_pieces, dtype=bool)
    has_opening[label[open_face]] = True
    return ~has_opening[label]


def extra_piece_faces(vertices: np.ndarray, faces: np.ndarray) -> np.ndarray:
    """(m,) bool: the faces that are not the garment in a mesh of several pieces: stray
    pieces (:func:`stray_piece_faces`) and closed ones (:func:`closed_piece_faces`), as
    long as an open piece is left; none when nothing would be."""
    f = np.asarray(faces, dtype=np.int64).reshape(-1, 3)
    extra = stray_piece_faces(vertices, f)
    if face_components(f, len(vertices))[0] > 1:
        extra = extra | closed_piece_faces(f, len(vertices))
    return extra if not extra.all() else np.zeros(len(f), dtype=bool)
