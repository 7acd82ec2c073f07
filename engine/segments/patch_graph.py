"""The patch adjacency graph of a layout, and its connected patch groups.

Two patches are neighbours when they share a mesh edge (touching at a vertex only is not
a seam). Groups are tuples of patch ids, sorted, so a group has one spelling.
"""

from __future__ import annotations

from typing import Dict, Iterable, Iterator, List, Optional, Sequence, Set, Tuple

import numpy as np

from ..model import Garment
from ..progress import check

Group = Tuple[int, ...]


def patch_adjacency(garment: Garment, face_patch: np.ndarray, edges=None) -> Dict[int, Set[int]]:
    """Neighbour patches of every patch id in ``face_patch`` (m,) (ids 0..max)."""
    from ..geometry.flatten import garment_edges

    fp = np.asarray(face_patch, dtype=np.int64)
    n = int(fp.max(initial=-1)) + 1
    out: Dict[int, Set[int]] = {p: set() for p in range(n)}
    ef = (edges or garment_edges(garment)).edge_faces
    inner = ef[(ef >= 0).all(axis=1)]
    pa, pb = fp[inner[:, 0]], fp[inner[:, 1]]
    diff = pa != pb
    for a, b in np.unique(np.sort(np.stack([pa[diff], pb[diff]], axis=1), axis=1), axis=0):
        out[int(a)].add(int(b))
        out[int(b)].add(int(a))
    return out


def patch_faces(face_patch: np.ndarray) -> List[np.ndarray]:
    """Face ids (sorted, int64) of every patch 0..max."""
    fp = np.asarray(face_patch, dtype=np.int64)
    order = np.argsort(fp, kind="stable")
    n = int(fp.max(initial=-1)) + 1
    bounds = np.searchsorted(fp[order], np.arange(n + 1))
    return [order[bounds[p] : bounds[p + 1]] for p in range(n)]


def group_faces(per_patch: Sequence[np.ndarray], group: Iterable[int]) -> np.ndarray:
    """(k,) int64 sorted face ids of a patch group, from :func:`patch_faces`."""
    parts = [per_patch[p] for p in group]
    return np.sort(np.concatenate(parts)) if parts else np.zeros(0, dtype=np.int64)


def is_connected(adjacency: Dict[int, Set[int]], group: Iterable[int]) -> bool:
    nodes = set(group)
    if not nodes:
        return False
    start = next(iter(nodes))
    seen, stack = {start}, [start]
    while stack:
        for n in adjacency[stack.pop()] & nodes:
            if n not in seen:
                seen.add(n)
                stack.append(n)
    return len(seen) == len(nodes)


def connected_groups(
    adjacency: Dict[int, Set[int]], max_size: int, cancel=None, limit: Optional[int] = None
) -> Iterator[Group]:
    """Every connected group of 1..max_size patches, once each (ESU, Wernicke 2006).

    A group is grown only from its smallest patch v, with patches > v that are neighbours
    of the group but not of the part grown before them: that makes each group's growth
    order unique, so nothing is produced twice and no set of seen groups is needed.
    Stops after ``limit`` groups when given.
    """
    produced = 0
    for v in sorted(adjacency):
        check(cancel)
        stack = [((v,), frozenset(n for n in adjacency[v] if n > v), frozenset(adjacency[v]) | {v})]
        while stack:
            group, extension, closed = stack.pop()
            yield tuple(sorted(group))
            produced += 1
            if limit is not None and produced >= limit:
                return
            if len(group) >= max_size:
                continue
            ext = sorted(extension, reverse=True)
            remaining = set(extension)
            for w in ext:
                remaining.discard(w)
                new_ext = set(remaining)
                new_ext.update(n for n in adjacency[w] if n > v and n not in closed)
                stack.append((group + (w,), frozenset(new_ext), closed | adjacency[w]))


def count_groups(adjacency: Dict[int, Set[int]], max_size: int, budget: int, cancel=None) -> Dict[int, int]:
    """Number of connected groups of each size 1..max_size, counting at most ``budget``
    groups in all (the counts are then lower bounds; their sum reaches the budget)."""
    counts = {s: 0 for s in range(1, max_size + 1)}
    for i, g in enumerate(connected_groups(adjacency, max_size, limit=budget)):
        counts[len(g)] += 1
        if i % 2048 == 0:
            check(cancel)
    return counts


# --- cheap measures of every connected group, without flattening -----------------------


class GroupTable:
    """Connected groups with measures computed from per-patch sums (no flattening).

    groups: the groups (sorted tuples); members: (N, n) float 0/1 patch membership; size: (N,) patches per group; euler: (N,) V - E + F
    of the group's faces (1 for a disk; a ring around a leg has 0); area: (N,) 3D area;
    perimeter: (N,) 3D length of the group's outline; compactness: perimeter^2 / (4 pi area)
    (1 for a round disk, 1.27 for a square, large for long thin groups); curvature: (N,)
    sum over the group's patches and the seams inside it of |integrated Gaussian curvature|
    (angle defect summed over the interior vertices of each patch, of each seam and of each
    seam junction, taken in absolute value per piece), a developability proxy: zero on
    cylinders and cones, large on domes and saddles, which flatten with area distortion.
    """

    def __init__(self, groups, members, size, euler, area, perimeter, curvature):
        self.groups = groups
        self.members = members
        self.size = size
        self.euler = euler
        self.area = area
        self.perimeter = perimeter
        self.compactness = perimeter**2 / np.maximum(4 * np.pi * area, 1e-300)
        self.curvature = curvature


def _angle_defects(garment: Garment, boundary_vertex: np.ndarray) -> np.ndarray:
    """(q,) 2 pi minus the sum of face angles at every vertex; 0 on the garment boundary."""
    v = np.asarray(garment.vertices, dtype=float)
    f = np.asarray(garment.faces, dtype=np.int64)
    p = v[f]
    angles = np.zeros(f.shape)
    for k in range(3):
        a = p[:, (k + 1) % 3] - p[:, k]
        b = p[:, (k + 2) % 3] - p[:, k]
        cos = (a * b).sum(1) / np.maximum(np.linalg.norm(a, axis=1) * np.linalg.norm(b, axis=1), 1e-300)
        angles[:, k] = np.arccos(np.clip(cos, -1.0, 1.0))
    total = np.bincount(f.reshape(-1), weights=angles.reshape(-1), minlength=len(v))
    defect = 2 * np.pi - total
    defect[boundary_vertex] = 0.0
    defect[np.bincount(f.reshape(-1), minlength=len(v)) == 0] = 0.0
    return defect


def group_table(
    garment: Garment,
    face_patch: np.ndarray,
    adjacency: Dict[int, Set[int]],
    max_size: int,
    edges=None,
    cancel=None,
) -> GroupTable:
    """Every connected group of 1..max_size patches with its :class:`GroupTable` measures.

    Each vertex belongs to the set of patches of its faces (one patch inside a patch, two
    on a seam, three or more at a seam junction); a vertex is inside a group when that set
    is a subset of the group. All measures are sums over patches, patch pairs and these
    vertex classes, so a group costs a few small matrix products.
    """
    from ..geometry.flatten import garment_edges

    edges = edges or garment_edges(garment)
    fp = np.asarray(face_patch, dtype=np.int64)
    n = max(int(fp.max(initial=-1)) + 1, len(adjacency))
    f = np.asarray(garment.faces, dtype=np.int64)
    v = np.asarray(garment.vertices, dtype=float)
    groups = list(connected_groups(adjacency, max_size, cancel))
    check(cancel)
    members = np.zeros((len(groups), n), dtype=np.float64)
    for i, g in enumerate(groups):
        members[i, list(g)] = 1.0

    ef = edges.edge_faces
    # edge endpoints, from the face corner k -> k + 1 of the first face using each edge
    fe = edges.face_edges
    ends = np.zeros((len(ef), 2), dtype=np.int64)
    ends[fe.reshape(-1), 0] = f.reshape(-1)
    ends[fe.reshape(-1), 1] = np.roll(f, -1, axis=1).reshape(-1)
    length = np.linalg.norm(v[ends[:, 0]] - v[ends[:, 1]], axis=1)
    pa = fp[ef[:, 0]]
    pb = np.where(ef[:, 1] >= 0, fp[np.maximum(ef[:, 1], 0)], -1)
    inner = (pb >= 0) & (pa != pb)
    shared_len = np.zeros((n, n))
    shared_cnt = np.zeros((n, n))
    np.add.at(shared_len, (pa[inner], pb[inner]), length[inner])
    np.add.at(shared_cnt, (pa[inner], pb[inner]), 1.0)
    shared_len += shared_len.T
    shared_cnt += shared_cnt.T
    outline = (pb < 0) | (pa != pb)  # edges on the outline of their patch(es)
    perim = np.bincount(pa[outline], weights=length[outline], minlength=n)
    perim += np.bincount(pb[inner], weights=length[inner], minlength=n)
    # edges touching each patch: interior edges once, seam edges once on each side
    edge_cnt = np.bincount(pa, minlength=n).astype(float) + np.bincount(pb[inner], minlength=n)
    face_cnt = np.bincount(fp, minlength=n).astype(float)
    cross = np.cross(v[f[:, 1]] - v[f[:, 0]], v[f[:, 2]] - v[f[:, 0]])
    area_p = np.bincount(fp, weights=0.5 * np.linalg.norm(cross, axis=1), minlength=n)

    boundary_vertex = np.zeros(len(v), dtype=bool)
    boundary_vertex[ends[ef[:, 1] < 0].reshape(-1)] = True
    defect = _angle_defects(garment, boundary_vertex)
    # vertex classes: the set of patches around each vertex
    incid = np.zeros((len(v), n), dtype=bool)
    incid[f.reshape(-1), np.repeat(fp, 3)] = True
    used = incid.any(axis=1)
    classes, cls_of = np.unique(incid[used], axis=0, return_inverse=True)
    cls_of = cls_of.reshape(-1)
    cls_count = np.bincount(cls_of, minlength=len(classes)).astype(float)
    cls_curv = np.abs(np.bincount(cls_of, weights=defect[used], minlength=len(classes)))
    cls_size = classes.sum(axis=1)

    touch = members @ classes.T.astype(float)  # (N, C) patches of the group around the class
    inside = touch >= cls_size[None, :] - 0.5
    vcount = (touch > 0.5) @ cls_count
    ecount = members @ edge_cnt - 0.5 * ((members @ shared_cnt) * members).sum(axis=1)
    fcount = members @ face_cnt
    perimeter = members @ perim - ((members @ shared_len) * members).sum(axis=1)
    curvature = inside.astype(float) @ cls_curv
    size = members.sum(axis=1).astype(np.int64)
    euler = np.rint(vcount - ecount + fcount).astype(np.int64)
    return GroupTable(groups, members, size, euler, members @ area_p, perimeter, curvature)
