"""Topology of the patches of a labelling: pieces, boundary loops, disks, corners.

A patch is a disk when its faces are connected through edges, its Euler characteristic
V - E + F is 1 and no vertex is visited twice by its boundary (a pinch), the same test
engine.geometry.flatten applies before flattening. A corner is a boundary vertex where the
neighbour across the boundary changes (the garment's free edge counts as a neighbour), or
a sharp turn: a geodesic turning above SHARP_TURN, summed over a few edges either side so
that the zig-zag of mesh edges does not count.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import List

import numpy as np
import scipy.sparse
import scipy.sparse.csgraph

from ..model import FREE_EDGE
from .dual_graph import DualGraph

SHARP_TURN = np.radians(60.0)
TURN_WINDOW_EDGES = 3.0  # half-window of the turning sum, at least this many edge lengths
TURN_WINDOW_SHARE = 1.0 / 12.0  # ... and at least this share of the loop's perimeter
# Neighbour changes closer than this many mesh edges are one corner of the cut piece: a
# four-patch junction resolves on a triangle mesh into two junctions an edge apart.
CORNER_MERGE_EDGES = 2.0


@dataclass
class PatchTopology:
    """Per patch (n,): pieces (edge-connected components), euler, pinched (a boundary
    vertex used twice), loops (boundary loops: 2 - euler for one piece), is_disk."""

    pieces: np.ndarray
    euler: np.ndarray
    pinched: np.ndarray
    loops: np.ndarray

    @property
    def is_disk(self) -> np.ndarray:
        return (self.pieces == 1) & (self.euler == 1) & ~self.pinched


def patch_topology(graph: DualGraph, labels: np.ndarray, n: int | None = None) -> PatchTopology:
    labels = np.asarray(labels, dtype=np.int64)
    n = int(labels.max()) + 1 if n is None else n
    f = graph.faces
    n_faces = np.bincount(labels, minlength=n)
    # vertices: unique (label, vertex) pairs
    lv = np.unique(labels[:, None] * (len(graph.vertices) + 1) + f, axis=None)
    n_verts = np.bincount(lv // (len(graph.vertices) + 1), minlength=n)
    ef = graph.edge_faces
    la = labels[ef[:, 0]]
    lb = np.where(ef[:, 1] >= 0, labels[np.maximum(ef[:, 1], 0)], -1)
    n_edges = np.bincount(la, minlength=n) + np.bincount(lb[(lb >= 0) & (lb != la)], minlength=n)
    euler = n_verts - n_edges + n_faces

    ie = graph.interior
    a, b = ef[ie].T
    same = labels[a] == labels[b]
    m = graph.n_faces
    adj = scipy.sparse.coo_matrix((np.ones(int(same.sum())), (a[same], b[same])), shape=(m, m))
    _nc, comp = scipy.sparse.csgraph.connected_components(adj, directed=False)
    pieces = np.bincount(np.unique(labels * m + comp) // m, minlength=n)

    start, _end, owner, _tag = boundary_half_edges(graph, labels)
    key = owner * (len(graph.vertices) + 1) + start
    _u, cnt = np.unique(key, return_counts=True)
    pinched = np.zeros(n, dtype=bool)
    pinched[(_u[cnt > 1] // (len(graph.vertices) + 1))] = True
    loops = np.where(pieces == 1, 2 - euler, -1)
    return PatchTopology(pieces=pieces, euler=euler, pinched=pinched, loops=loops)


def boundary_half_edges(graph: DualGraph, labels: np.ndarray, faces: np.ndarray | None = None):
    """Directed boundary edges of every patch (or of the faces ``faces`` (k,) only),
    following the faces' orientation.

    Returns start, end, owner (patch), tag (patch across or FREE_EDGE), each (h,) int64."""
    fid = np.arange(graph.n_faces) if faces is None else np.asarray(faces, dtype=np.int64)
    f = graph.faces[fid]
    fe = graph.face_edges[fid]
    ef = graph.edge_faces
    other = np.where(ef[fe, 0] == fid[:, None], ef[fe, 1], ef[fe, 0])  # (k, 3)
    tag = np.where(other >= 0, labels[np.maximum(other, 0)], FREE_EDGE)
    own = labels[fid][:, None]
    rows, cols = np.nonzero(tag != own)
    return f[rows, cols], f[rows, (cols + 1) % 3], labels[fid][rows], tag[rows, cols]


def corner_angles(graph: DualGraph) -> np.ndarray:
    """(m, 3) interior angle of each face at each corner."""
    v = graph.vertices[graph.faces]
    out = np.zeros(graph.faces.shape)
    for k in range(3):
        a = v[:, (k + 1) % 3] - v[:, k]
        b = v[:, (k + 2) % 3] - v[:, k]
        out[:, k] = np.arctan2(np.linalg.norm(np.cross(a, b), axis=1), np.einsum("ij,ij->i", a, b))
    return out


@dataclass
class PatchBoundary:
    """One boundary loop of a patch: vertices (b,) in order, tags (b,) neighbour across the
    edge vertices[i] -> vertices[i+1], corners (c,) positions in the loop."""

    patch: int
    vertices: np.ndarray
    tags: np.ndarray
    corners: np.ndarray


def patch_boundaries(
    graph: DualGraph, labels: np.ndarray, angles: np.ndarray | None = None, only: np.ndarray | None = None
) -> List[PatchBoundary]:
    """Every boundary loop of every patch (or of the patches ``only`` (k,) int);
    pinched patches have their loops split at the pinch."""
    if angles is None:
        angles = corner_angles(graph)
    nv = len(graph.vertices) + 1
    sel_faces = np.ones(len(labels), dtype=bool)
    if only is not None:
        sel_faces = np.isin(labels, only)
        start, end, owner, tag = boundary_half_edges(graph, labels, np.flatnonzero(sel_faces))
    else:
        start, end, owner, tag = boundary_half_edges(graph, labels)
    # angle sum of each patch's faces at each of its vertices
    key_all = labels[sel_faces, None] * nv + graph.faces[sel_faces]
    keys, inv = np.unique(key_all.ravel(), return_inverse=True)
    angle_sum = np.bincount(inv, weights=angles[sel_faces].ravel())
    out: List[PatchBoundary] = []
    if len(start) == 0:
        return out
    key = owner * nv + start
    order = np.argsort(key, kind="stable")
    start, end, owner, tag, key = start[order], end[order], owner[order], tag[order], key[order]
    # successor of each half-edge: the one of the same patch leaving its end vertex (at a
    # pinch the first such; a pinched patch is no disk and its loops only need to exist)
    succ = np.searchsorted(key, owner * nv + end)
    succ = np.minimum(succ, len(key) - 1)
    succ = np.where(key[succ] == owner * nv + end, succ, -1).tolist()
    used = [False] * len(key)
    s_l, t_l = start.tolist(), tag.tolist()
    own_l = owner.tolist()
    for i0 in range(len(key)):
        if used[i0]:
            continue
        loop_v, loop_t = [], []
        i = i0
        while i >= 0 and not used[i]:
            used[i] = True
            loop_v.append(s_l[i])
            loop_t.append(t_l[i])
            i = succ[i]
        p = own_l[i0]
        lv = np.asarray(loop_v, dtype=np.int64)
        lt = np.asarray(loop_t, dtype=np.int64)
        turn = np.pi - angle_sum[np.searchsorted(keys, p * nv + lv)]
        out.append(PatchBoundary(p, lv, lt, _corners(graph.vertices[lv], lt, turn)))
    return out


def _corners(points: np.ndarray, tags: np.ndarray, turn: np.ndarray) -> np.ndarray:
    b = len(tags)
    change = np.flatnonzero(tags != np.roll(tags, 1))
    if b < 3:
        return change
    seg = np.linalg.norm(np.roll(points, -1, axis=0) - points, axis=1)
    arc = np.concatenate([[0.0], np.cumsum(seg)])
    total = arc[-1]
    med = float(np.median(seg))
    h = max(TURN_WINDOW_EDGES * med, TURN_WINDOW_SHARE * total)
    # windowed turning: sum over vertices within arc distance h (cyclic)
    ext_arc = np.concatenate([arc[:-1] - total, arc[:-1], arc[:-1] + total])
    csum = np.concatenate([[0.0], np.cumsum(np.tile(turn, 3))])
    lo = np.searchsorted(ext_arc, arc[:-1] + total - h, side="left")
    hi = np.searchsorted(ext_arc, arc[:-1] + total + h, side="right")
    wturn = np.abs(csum[hi] - csum[lo])
    corners = []
    for i in change:
        if corners:
            gap = arc[i] - arc[corners[-1]]
            if gap <= CORNER_MERGE_EDGES * med + 1e-12:
                continue
        corners.append(int(i))
    if len(corners) > 1 and total - (arc[corners[-1]] - arc[corners[0]]) <= CORNER_MERGE_EDGES * med + 1e-12:
        corners.pop()
    # sharp turns, strongest first, each blocking the arc within h of it
    blocked = np.zeros(b, dtype=bool)
    starts = arc[:-1]

    def block(i: int) -> None:
        d = np.abs(starts - starts[i])
        blocked[np.minimum(d, total - d) <= h] = True

    for i in corners:
        block(i)
    cand = np.flatnonzero(wturn >= SHARP_TURN - 1e-9)
    # all vertices within h of a sharp vertex see its turn: the strongest window first, and
    # among equal windows the vertex that turns most itself (the corner, not its neighbours)
    for i in cand[np.lexsort((-np.abs(turn[cand]), -np.round(wturn[cand], 9)))]:
        if not blocked[i]:
            corners.append(int(i))
            block(int(i))
    return np.asarray(sorted(corners), dtype=np.int64)


def corners_per_patch(boundaries: List[PatchBoundary], n: int) -> np.ndarray:
    out = np.zeros(n, dtype=np.int64)
    for pb in boundaries:
        out[pb.patch] += len(pb.corners)
    return out
