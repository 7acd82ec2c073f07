"""Straightening patch boundaries, in two ways.

:func:`smooth_boundaries`: faces on a boundary move to a neighbour patch when that
shortens the seams, seams running along the cross field counting as shorter.

This is iterated conditional modes on the labelling with a cut cost per mesh edge of
length x (1 + ALIGN_WEIGHT x misalignment), misalignment = (1 - cos 4(edge angle - field
angle)) / 2 (0 along either field direction, 1 at 45 degrees). It removes the saw teeth
a graph-distance partition leaves and turns seams towards principal curvature lines. A
move that would leave a patch in pieces is repaired afterwards by :func:`repair_pieces`.

:func:`straighten_seams`: each seam re-traced as the cheapest mesh-edge path between its
two end points, the two patches then re-cut along it.
"""

from __future__ import annotations

import numpy as np
import scipy.sparse
import scipy.sparse.csgraph

from ..model import FREE_EDGE, Garment
from ..progress import check
from .crossfield import CrossField, edge_angles
from .dual_graph import DualGraph
from .frames import FaceFrames
from .seams import seams_from_labels

ALIGN_WEIGHT = 1.0
SWEEPS = 8


def cut_costs(graph: DualGraph, frames: FaceFrames, field: CrossField) -> np.ndarray:
    """(e,) cost of cutting along each mesh edge (0 on the garment boundary: it is cut anyway)."""
    ie = graph.interior
    f, g = graph.edge_faces[ie].T
    af, ag = edge_angles(graph, frames)
    mis = 0.25 * ((1 - np.cos(4 * (af - field.theta[f]))) + (1 - np.cos(4 * (ag - field.theta[g]))))
    out = np.zeros(len(graph.edge_len))
    out[ie] = graph.edge_len[ie] * (1.0 + ALIGN_WEIGHT * mis)
    return out


def smooth_boundaries(
    graph: DualGraph, labels: np.ndarray, costs: np.ndarray, sweeps: int = SWEEPS, cancel=None
) -> np.ndarray:
    """(m,) labels after moving boundary faces to lower the total cut cost."""
    lab = labels.copy()
    fe = graph.face_edges
    ef = graph.edge_faces
    m = graph.n_faces
    other = np.where(ef[fe, 0] == np.arange(m)[:, None], ef[fe, 1], ef[fe, 0])  # (m, 3)
    c = costs[fe]  # (m, 3)
    sizes = np.bincount(lab)
    for _ in range(sweeps):
        check(cancel)
        nb = np.where(other >= 0, lab[np.maximum(other, 0)], lab[:, None])
        cand = np.flatnonzero(np.any(nb != lab[:, None], axis=1))
        moved = 0
        for fi in cand:
            o = other[fi]
            own = lab[fi]
            best, best_cost = own, None
            nbl = [lab[x] if x >= 0 else -1 for x in o]
            for lbl in sorted(set(l for l in nbl if l >= 0)):
                cost = sum(c[fi, k] for k in range(3) if o[k] >= 0 and nbl[k] != lbl)
                if best_cost is None or cost < best_cost - 1e-15 or (lbl == own and cost <= best_cost + 1e-15):
                    best, best_cost = lbl, cost
            if best != own and sizes[own] > 1:
                lab[fi] = best
                sizes[own] -= 1
                sizes[best] += 1
                moved += 1
        if moved == 0:
            break
    return lab


def repair_pieces(graph: DualGraph, labels: np.ndarray) -> np.ndarray:
    """(m,) labels where every patch is one edge-connected piece: the smaller pieces of a
    patch join the neighbour patch they share the longest boundary with."""
    lab = labels.copy()
    ie = graph.interior
    a, b = graph.edge_faces[ie].T
    m = graph.n_faces
    for _ in range(20):
        same = lab[a] == lab[b]
        adj = scipy.sparse.coo_matrix((np.ones(int(same.sum())), (a[same], b[same])), shape=(m, m))
        _n, comp = scipy.sparse.csgraph.connected_components(adj, directed=False)
        area = np.bincount(comp, weights=graph.areas)
        comp_label = np.zeros(_n, dtype=np.int64)
        comp_label[comp] = lab
        # the main piece of each label is its largest (ties: lowest component id)
        order = np.lexsort((np.arange(_n), -area, comp_label))
        main = np.zeros(_n, dtype=bool)
        first = np.ones(_n, dtype=bool)
        first[1:] = comp_label[order][1:] != comp_label[order][:-1]
        main[order[first]] = True
        stray = ~main
        if not stray.any():
            return lab
        # longest boundary from each stray piece to another label
        cross = ~same & stray[comp[a]]
        cross_b = ~same & stray[comp[b]]
        src = np.concatenate([comp[a][cross], comp[b][cross_b]])
        dst = np.concatenate([lab[b][cross], lab[a][cross_b]])
        w = np.concatenate([graph.edge_len[ie][cross], graph.edge_len[ie][cross_b]])
        if len(src) == 0:
            return lab
        key = src * (lab.max() + 2) + dst
        uk, inv = np.unique(key, return_inverse=True)
        tot = np.bincount(inv, weights=w)
        ks, kd = uk // (lab.max() + 2), uk % (lab.max() + 2)
        order = np.lexsort((kd, -tot, ks))
        firstk = np.ones(len(order), dtype=bool)
        firstk[1:] = ks[order][1:] != ks[order][:-1]
        target = np.full(_n, -1, dtype=np.int64)
        target[ks[order][firstk]] = kd[order][firstk]
        move = stray[comp] & (target[comp] >= 0)
        if not move.any():
            return lab
        lab = np.where(move, target[comp], lab)
    return lab


# Weight of field misalignment in the straightened seams' path cost: small, so that a
# seam crossing the field diagonally runs straight rather than as an aligned staircase
# (a staircase of aligned edges costs sqrt(2) times the straight length).
PATH_ALIGN_WEIGHT = 0.3


def faces_form_disk(faces: np.ndarray) -> bool:
    """Whether faces (k, 3) (assumed edge-connected) form a disk: V - E + F = 1 and no
    boundary vertex used twice."""
    if len(faces) == 0:
        return False
    half = np.stack([faces, np.roll(faces, -1, axis=1)], axis=2).reshape(-1, 2)
    und = np.sort(half, axis=1)
    _e, inv, cnt = np.unique(und, axis=0, return_inverse=True, return_counts=True)
    n_v = len(np.unique(faces))
    if n_v - len(_e) + len(faces) != 1:
        return False
    starts = half[cnt[inv.reshape(-1)] == 1, 0]
    return len(np.unique(starts)) == len(starts)


def straighten_seams(
    graph: DualGraph, labels: np.ndarray, frames: FaceFrames, field: CrossField, cancel=None
) -> np.ndarray:
    """(m,) labels with every seam between two patches replaced by the cheapest mesh-edge
    path between its two end points inside the two patches (cost: length x (1 +
    PATH_ALIGN_WEIGHT x field misalignment)). A replacement is kept only when both patches
    stay disks; seams that close on themselves, or pairs sharing several runs, are kept."""
    lab = labels.copy()
    ie = graph.interior
    f0, f1 = graph.edge_faces[ie].T
    af, ag = edge_angles(graph, frames)
    mis = 0.25 * ((1 - np.cos(4 * (af - field.theta[f0]))) + (1 - np.cos(4 * (ag - field.theta[f1]))))
    cost = graph.edge_len[ie] * (1.0 + PATH_ALIGN_WEIGHT * mis)
    ev = graph.edge_verts[ie]
    nv = len(graph.vertices)
    g = Garment("", graph.vertices, graph.faces)
    seams = [s for s in seams_from_labels(g, lab, graph) if s.patch_b != FREE_EDGE]
    runs: dict = {}
    for s in seams:
        runs[(s.patch_a, s.patch_b)] = runs.get((s.patch_a, s.patch_b), 0) + 1
    all_ef = graph.edge_faces
    for s in seams:
        check(cancel)
        p, q = s.patch_a, s.patch_b
        a, b = int(s.vertices[0]), int(s.vertices[-1])
        if a == b or runs[(p, q)] != 1 or len(s.vertices) < 4:
            continue
        in_r = (lab == p) | (lab == q)
        e_in = in_r[f0] & in_r[f1]
        # vertices on the boundary of p u q must not be used (except the end points)
        bd = np.zeros(nv, dtype=bool)
        outer = in_r[all_ef[:, 0]] ^ np.where(all_ef[:, 1] >= 0, in_r[np.maximum(all_ef[:, 1], 0)], False)
        bd[graph.edge_verts[outer].ravel()] = True
        bd[a] = bd[b] = False
        ok = e_in & ~bd[ev[:, 0]] & ~bd[ev[:, 1]]
        if not ok.any():
            continue
        w = scipy.sparse.coo_matrix((cost[ok], (ev[ok, 0], ev[ok, 1])), shape=(nv, nv)).tocsr()
        dist, pred = scipy.sparse.csgraph.dijkstra(w, directed=False, indices=a, return_predecessors=True)
        if not np.isfinite(dist[b]):
            continue
        path = [b]
        while path[-1] != a:
            path.append(int(pred[path[-1]]))
        pv = np.asarray(path[::-1], dtype=np.int64)
        if np.array_equal(pv, s.vertices) or np.array_equal(pv, s.vertices[::-1]):
            continue
        # cut p u q along the path: two pieces expected
        pk = np.sort(np.stack([pv[:-1], pv[1:]], axis=1), axis=1)
        ek = np.sort(ev, axis=1)
        key = ek[:, 0] * nv + ek[:, 1]
        on_path = np.isin(key, pk[:, 0] * nv + pk[:, 1])
        keep = e_in & ~on_path
        faces_r = np.flatnonzero(in_r)
        loc = np.full(len(lab), -1, dtype=np.int64)
        loc[faces_r] = np.arange(len(faces_r))
        adj = scipy.sparse.coo_matrix(
            (np.ones(int(keep.sum())), (loc[f0[keep]], loc[f1[keep]])), shape=(len(faces_r), len(faces_r))
        )
        n_c, comp = scipy.sparse.csgraph.connected_components(adj, directed=False)
        if n_c != 2:
            continue
        was_p = lab[faces_r] == p
        side_p = 0 if np.count_nonzero(was_p & (comp == 0)) >= np.count_nonzero(was_p & (comp == 1)) else 1
        new_p = faces_r[comp == side_p]
        new_q = faces_r[comp != side_p]
        if not (faces_form_disk(graph.faces[new_p]) and faces_form_disk(graph.faces[new_q])):
            continue
        lab[new_p] = p
        lab[new_q] = q
    return lab
