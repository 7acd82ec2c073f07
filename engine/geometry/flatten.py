"""Flattening a set of garment faces to the plane, as a tailor would cut it.

The faces must form one topological disk. The map starts from LSCM (two far boundary
vertices pinned), is refined by ARAP (local/global, so fabric lengths are kept rather than
angles; 30 iterations, or fewer at convergence when asked: _Arap.run), then normalised:
orientation preserving (mirrored if needed), total area equal to the 3D area, rotated so
the garment's vertical (+y) runs along +v (the grainline), and moved so its bounding box
starts at (0, 0).

Stretch of a face along u (resp. v) is the length in 2D of a fabric thread lying along u
(resp. v) divided by its length on the garment, minus 1: > 0 the fabric is stretched when
sewn, < 0 it is compressed. With J the 2x2 Jacobian from the face's 3D tangent frame to
(u, v), the thread along u has 3D direction J^-1 e_u, hence
``stretch_u = 1 / |J^-1 e_u| - 1 = |det J| / |row_v(J)| - 1`` and symmetrically for v.

Besides the worst face (``compression``, ``overlapping``), each flattening records what
the candidate limits need to weigh the faces that break them (engine.segments.shortfall):
the 3D area of every face, which faces touch a sharp fold of the garment (a pressed
crease, SHARP_FOLD_DEG), the share of the area flipped over, and whether the outline
alone is a simple polygon.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Callable, Optional, Sequence, Tuple

import igl
import numpy as np
import scipy.sparse
import scipy.sparse.csgraph

from .edges import edge_table
from ..errors import ReconfigError
from ..model import FREE_EDGE, Flattening, Garment

# Corner search when the seam tags give fewer than 3 corners.
MAX_CORNERS = 8
SHARP_TURN = np.radians(50.0)  # extra corners beyond the third must turn at least this much


class NotADiskError(ReconfigError):
    """The faces asked for are not one topological disk (several pieces, a hole, a tube)."""


SHARP_FOLD_DEG = 60.0  # dihedral angle over which an edge is a sharp fold (a pressed crease)
# Rings of faces beside a fold that also count as on it (the fold allowance lets them
# off). Off: a flattening that lays a crease flat crushes the faces next to it too (on the
# exactly developable pleated skirt of bench/developable_pleats.py every face breaking the
# limits lay within 2 rings of a fold vertex), and 1 ring lets 28 / 56 / 57 of its 30
# singles / 68 pairs / 80 triples pass against 24 / 32 / 17; but it moves Table 1 (panels
# 11 -> 10, 13 and 12 on the three shared pairs, R_A up 0.004-0.008) and the pants +
# leggings matching took 21 s instead of 2 (session 8): to be weighed on its own.
FOLD_RINGS = 0


@dataclass
class GarmentEdges:
    """Undirected edges of a garment, built once and shared by many flattenings.

    face_edges: (m, 3) int64, the edge of face corner k -> k + 1; edge_faces: (e, 2) int64,
    the faces on each side of an edge (-1 on the garment's own boundary; the order is that
    of first appearance, not a side). sharp: (e,) bool, interior edges whose dihedral
    angle exceeds SHARP_FOLD_DEG (the sharp folds); fold_vertex: (n,) bool, the vertices
    on them.
    """

    face_edges: np.ndarray
    edge_faces: np.ndarray
    sharp: Optional[np.ndarray] = None
    fold_vertex: Optional[np.ndarray] = None


def sharp_edges(garment: Garment, edge_faces: np.ndarray, angle_deg: float = SHARP_FOLD_DEG) -> np.ndarray:
    """(e,) bool: interior edges whose two faces' normals differ by more than ``angle_deg``."""
    t = np.asarray(garment.vertices, dtype=float)[np.asarray(garment.faces)]
    n = np.cross(t[:, 1] - t[:, 0], t[:, 2] - t[:, 0])
    n /= np.maximum(np.linalg.norm(n, axis=1, keepdims=True), 1e-300)
    inner = (edge_faces >= 0).all(axis=1)
    ef = np.maximum(edge_faces, 0)
    return inner & ((n[ef[:, 0]] * n[ef[:, 1]]).sum(axis=1) < np.cos(np.radians(angle_deg)))


def garment_edges(garment: Garment) -> GarmentEdges:
    edge_verts, face_edges, edge_faces = edge_table(garment.faces)
    sharp = sharp_edges(garment, edge_faces)
    fold_vertex = np.zeros(len(garment.vertices), dtype=bool)
    fold_vertex[edge_verts[sharp].reshape(-1)] = True
    faces = np.asarray(garment.faces, dtype=np.int64)
    for _ in range(FOLD_RINGS):
        fold_vertex[faces[fold_vertex[faces].any(axis=1)].reshape(-1)] = True
    return GarmentEdges(face_edges=face_edges, edge_faces=edge_faces, sharp=sharp, fold_vertex=fold_vertex)


def fold_faces(garment: Garment, face_ids: np.ndarray, edges: GarmentEdges) -> np.ndarray:
    """(k,) bool: faces ``face_ids`` (k,) that touch a sharp fold (a vertex on one). A
    vertex, not only an edge: a flattening that cannot lay a crease flat flips and crushes
    the faces around its vertices, on both sides of the crease edge and beyond its ends."""
    return edges.fold_vertex[np.asarray(garment.faces, dtype=np.int64)[face_ids]].any(axis=1)


@dataclass
class _Disk:
    """The sub-mesh of the faces, checked to be a disk.

    vertex_ids: (q,) garment ids of local vertices; local_faces: (k, 3); loop: (b,) local
    boundary loop following the faces' orientation; loop_next_face: (b,) garment face across
    the edge loop[i] -> loop[i + 1], or -1.
    """

    vertex_ids: np.ndarray
    local_faces: np.ndarray
    loop: np.ndarray
    loop_other_face: np.ndarray


def _extract_disk(garment: Garment, face_ids: np.ndarray, edges: GarmentEdges) -> _Disk:
    faces = np.asarray(garment.faces, dtype=np.int64)[face_ids]
    vertex_ids, inverse = np.unique(faces.reshape(-1), return_inverse=True)
    local = inverse.reshape(-1, 3).astype(np.int64)
    k, q = len(face_ids), len(vertex_ids)

    fe = edges.face_edges[face_ids]  # (k, 3)
    eid, ecount = np.unique(fe.reshape(-1), return_counts=True)
    if np.any(ecount > 2):
        raise NotADiskError("the faces have a non-manifold edge")
    n_edges = len(eid)
    euler = q - n_edges + k
    # Face connectivity through interior edges only: faces touching at a vertex are apart.
    flat = fe.reshape(-1)
    face_of = np.repeat(np.arange(k), 3)
    order = np.argsort(flat, kind="stable")
    fs, ff = flat[order], face_of[order]
    pair = np.nonzero(fs[1:] == fs[:-1])[0]
    adj = scipy.sparse.coo_matrix((np.ones(len(pair)), (ff[pair], ff[pair + 1])), shape=(k, k))
    n_comp, _ = scipy.sparse.csgraph.connected_components(adj, directed=False)
    if n_comp != 1:
        raise NotADiskError(f"the faces form {n_comp} separate pieces")

    # Boundary half-edges, in face orientation: their chain is the boundary loop.
    is_boundary = np.isin(fe, eid[ecount == 1])
    rows, cols = np.nonzero(is_boundary)
    if len(rows) == 0:
        raise NotADiskError("the faces form a closed surface with no boundary")
    start = local[rows, cols]
    end = local[rows, (cols + 1) % 3]
    if len(np.unique(start)) != len(start):
        raise NotADiskError("the boundary touches itself at a vertex")
    if euler != 1:
        raise NotADiskError(f"the faces are not a disk (Euler characteristic {euler}: a hole or a tube)")
    nxt = np.full(q, -1, dtype=np.int64)
    nxt[start] = end
    half_of = np.full(q, -1, dtype=np.int64)
    half_of[start] = np.arange(len(start))
    loop = np.empty(len(start), dtype=np.int64)
    v = int(start.min())  # deterministic start
    for i in range(len(start)):
        loop[i] = v
        v = int(nxt[v])
        if v < 0:
            raise NotADiskError("the boundary is not a closed loop")
        if v == loop[0] and i + 1 < len(start):
            raise NotADiskError("the faces have more than one boundary loop (a hole)")
    if v != loop[0]:
        raise NotADiskError("the boundary is not a closed loop")

    garment_face = face_ids[rows[half_of[loop]]]
    ef = edges.edge_faces[fe[rows[half_of[loop]], cols[half_of[loop]]]]
    other = np.where(ef[:, 0] == garment_face, ef[:, 1], ef[:, 0])
    return _Disk(vertex_ids=vertex_ids, local_faces=local, loop=loop, loop_other_face=other)


def _tangent_frames(p: np.ndarray):
    """p: (k, 3, 3) triangle corners. Returns inverse edge matrices (k, 2, 2) of the
    triangles in their own orthonormal frame, the frames' axes (k, 3) x2, and 3D areas."""
    e1 = p[:, 1] - p[:, 0]
    e2 = p[:, 2] - p[:, 0]
    n = np.cross(e1, e2)
    dbl = np.linalg.norm(n, axis=1)
    l1 = np.linalg.norm(e1, axis=1)
    ax = e1 / np.maximum(l1, 1e-300)[:, None]
    ay = np.cross(n / np.maximum(dbl, 1e-300)[:, None], ax)
    q = np.zeros((len(p), 2, 2))
    q[:, 0, 0] = l1
    q[:, 0, 1] = np.einsum("ij,ij->i", e2, ax)
    q[:, 1, 1] = np.einsum("ij,ij->i", e2, ay)
    det = q[:, 0, 0] * q[:, 1, 1]
    det = np.where(np.abs(det) > 1e-300, det, 1e-300)
    qinv = np.zeros_like(q)
    qinv[:, 0, 0] = q[:, 1, 1] / det
    qinv[:, 0, 1] = -q[:, 0, 1] / det
    qinv[:, 1, 1] = q[:, 0, 0] / det
    return qinv, ax, ay, 0.5 * dbl


def _jacobians(uv: np.ndarray, local_faces: np.ndarray, qinv: np.ndarray) -> np.ndarray:
    """(k, 2, 2) Jacobian of each face from its 3D tangent frame to (u, v)."""
    t = uv[local_faces]
    d = np.stack([t[:, 1] - t[:, 0], t[:, 2] - t[:, 0]], axis=2)  # columns are edges
    return d @ qinv


def _signed_areas(uv: np.ndarray, local_faces: np.ndarray) -> np.ndarray:
    t = uv[local_faces]
    a, b = t[:, 1] - t[:, 0], t[:, 2] - t[:, 0]
    return 0.5 * (a[:, 0] * b[:, 1] - a[:, 1] * b[:, 0])


def _initial_map(v3: np.ndarray, local_faces: np.ndarray, loop: np.ndarray) -> np.ndarray:
    p0 = v3[loop[0]]
    far = loop[int(np.argmax(np.linalg.norm(v3[loop] - p0, axis=1)))]
    d = float(np.linalg.norm(v3[far] - p0)) or 1.0
    b = np.array([loop[0], far], dtype=np.int64)
    bc = np.array([[0.0, 0.0], [d, 0.0]])
    uv, _ = igl.lscm(v3, local_faces, b, bc)
    return np.asarray(uv, dtype=float)


# ARAP work done in this process (calls, iterations), for the benchmarks and the
# candidate search's stats; a worker process counts its own.
ARAP_WORK = {"calls": 0, "iterations": 0}


class _Arap:
    """Local/global ARAP (Liu et al. 2008): per-face closest rotations, then one
    prefactored area-weighted Poisson solve per iteration. Vertex 0 is pinned, which only
    removes the translation null space and so does not bias the result. The rotation is
    taken in closed form (2x2 polar decomposition), without trigonometry or SVD; the local
    step is one compiled pass over the faces (flatten_kernels.arap_local_rhs). The
    factorisation is kept, so that :meth:`run` can go on from where it stopped: n
    iterations and then m more are exactly n + m iterations."""

    def __init__(self, q: int, local_faces: np.ndarray, qinv: np.ndarray, area3: np.ndarray):
        import scipy.sparse.linalg

        diff = np.array([[-1.0, 1.0, 0.0], [-1.0, 0.0, 1.0]])
        # coef[f, a, c]: weight of corner c's value in the frame-axis-a gradient on face f.
        coef = np.einsum("ec,kea->kac", diff, qinv)
        wcoef = coef * area3[:, None, None]
        # Laplacian sum_f A_f grad_f^T grad_f, with vertex 0 (pinned) left out.
        vals = np.einsum("kac,kad->kcd", wcoef, coef).reshape(-1)
        ri = np.repeat(local_faces, 3, axis=1).reshape(-1)
        ci = np.tile(local_faces, (1, 3)).reshape(-1)
        keep = (ri > 0) & (ci > 0)
        lap = scipy.sparse.csc_matrix((vals[keep], (ri[keep] - 1, ci[keep] - 1)), shape=(q - 1, q - 1))
        try:
            self.lu = scipy.sparse.linalg.splu(lap, permc_spec="MMD_AT_PLUS_A")
        except RuntimeError:  # singular system: degenerate triangles; run keeps the start map
            self.lu = None
        pinned = ci == 0
        pin_rows, pin_vals = ri[pinned & (ri > 0)] - 1, vals[pinned & (ri > 0)]
        self.pin = np.bincount(pin_rows, pin_vals, minlength=q - 1)
        self.coef = np.ascontiguousarray(coef)
        self.lf = np.ascontiguousarray(local_faces, dtype=np.int64)
        self.order = np.ascontiguousarray(np.argsort(self.lf, axis=1, kind="stable"), dtype=np.int64)
        self.area = np.ascontiguousarray(area3, dtype=float)
        self.rhs = np.empty((q, 2))
        self.cs, self.sn = np.empty(len(local_faces)), np.empty(len(local_faces))

    def run(self, uv: np.ndarray, iterations: int, tolerance: float = 0.0) -> Tuple[np.ndarray, int]:
        """(uv after the iterations (a copy), iterations done). At most ``iterations``;
        tolerance > 0 stops earlier, at convergence: when an iteration would lower the ARAP
        energy sum_f A_f |J_f - R_f|^2 (measured in the local step) by less than
        ``tolerance`` x the area, i.e. the area-weighted mean squared distance of the
        Jacobians from rotations changed by less than that."""
        from .flatten_kernels import arap_local_rhs

        uv = np.ascontiguousarray(uv, dtype=float).copy()
        if self.lu is None:
            return uv, 0
        stop = float(tolerance) * float(self.area.sum())
        before = np.inf
        done = 0
        ARAP_WORK["calls"] += 1
        for _ in range(int(iterations)):
            energy = arap_local_rhs(uv, self.lf, self.order, self.coef, self.area, self.rhs, self.cs,
                                    self.sn)  # of the current uv
            if stop > 0.0 and before - energy < stop:  # the last iteration gained less than the tolerance
                break
            before = energy
            new = self.lu.solve(self.rhs[1:] - self.pin[:, None] * uv[0][None, :])
            done += 1
            if not np.all(np.isfinite(new)):
                break
            uv[1:] = new
        ARAP_WORK["iterations"] += done
        return uv, done


def _arap(uv: np.ndarray, local_faces: np.ndarray, qinv: np.ndarray, area3: np.ndarray, iterations: int,
          tolerance: float = 0.0) -> np.ndarray:
    """``iterations`` of ARAP from ``uv`` (fewer at convergence when tolerance > 0: see
    :meth:`_Arap.run`)."""
    return _Arap(len(uv), local_faces, qinv, area3).run(uv, iterations, tolerance)[0]


def _turning(poly: np.ndarray) -> np.ndarray:
    """(b,) absolute turning angle at each vertex of a closed polygon, measured between
    points a few vertices away so that mesh-edge jitter does not read as a corner."""
    b = len(poly)
    w = max(1, b // 40)
    prev = poly[(np.arange(b) - w) % b]
    nxt = poly[(np.arange(b) + w) % b]
    d0, d1 = poly - prev, nxt - poly
    cross = d0[:, 0] * d1[:, 1] - d0[:, 1] * d1[:, 0]
    dot = np.einsum("ij,ij->i", d0, d1)
    return np.abs(np.arctan2(cross, dot))


def _corners(poly: np.ndarray, tags: np.ndarray) -> np.ndarray:
    b = len(tags)
    corners = list(np.nonzero(tags != np.roll(tags, 1))[0])
    if len(corners) >= 3 or b < 3:
        return np.array(sorted(corners), dtype=np.int64)
    seg = np.linalg.norm(np.roll(poly, -1, axis=0) - poly, axis=1)
    arc = np.concatenate([[0.0], np.cumsum(seg)[:-1]])
    perimeter = float(seg.sum()) or 1.0
    min_gap = perimeter / 10.0
    turn = _turning(poly)
    for i in np.argsort(-turn, kind="stable"):
        if len(corners) >= MAX_CORNERS or (len(corners) >= 3 and turn[i] < SHARP_TURN):
            break
        gaps = [min(abs(arc[i] - arc[c]), perimeter - abs(arc[i] - arc[c])) for c in corners]
        if all(g >= min_gap for g in gaps):
            corners.append(int(i))
    return np.array(sorted(corners), dtype=np.int64)


def _is_simple(poly: np.ndarray) -> bool:
    from shapely.geometry import LinearRing

    try:
        return bool(LinearRing(poly).is_simple)
    except Exception:  # degenerate rings (all points collinear) are not cuttable shapes
        return False


def flatten_faces(
    garment: Garment,
    face_ids: np.ndarray,
    face_patch: Optional[np.ndarray] = None,
    iterations: int = 30,
    warm_start: Optional[np.ndarray] = None,
    edges: Optional[GarmentEdges] = None,
    tolerance: float = 0.0,
    keep_early: Optional[Callable[[Flattening], bool]] = None,
    screen: Optional[Tuple[float, float]] = None,
) -> Flattening:
    """Flatten garment faces ``face_ids`` (k,) int that form one disk.

    face_patch: (m,) int patch of every garment face, used to tag the boundary with the
    neighbour patch across each edge (all FREE_EDGE when None). iterations: ARAP
    iterations after LSCM (0 = LSCM only). warm_start: (q, 2) start map for the local
    vertices (in ``np.unique`` order of the faces' vertex ids) instead of LSCM. edges:
    :func:`garment_edges` of the garment, to share between many calls. tolerance: ARAP
    stops before ``iterations`` when an iteration lowers its energy by less than this share
    of the area (see :meth:`_Arap.run`; 0: always ``iterations``). keep_early: with a
    tolerance, whether a flattening that stopped early is kept as it is; when it returns
    False the flattening gets the rest of its ``iterations`` and is then exactly the one
    without the tolerance (None: always kept). screen: (distortion, compression): only an
    early flattening whose distortion exceeds the first or whose worst face's stretch is
    below the second is measured in full and judged; the others get the rest of their
    iterations straight away (a cheap test for a keep_early that keeps only such ones).
    Raises :class:`NotADiskError` when the faces are not one disk.
    """
    face_ids = np.unique(np.asarray(face_ids, dtype=np.int64).reshape(-1))
    if len(face_ids) == 0:
        raise NotADiskError("no faces to flatten")
    if edges is None:
        edges = garment_edges(garment)
    disk = _extract_disk(garment, face_ids, edges)
    v3 = np.asarray(garment.vertices, dtype=float)[disk.vertex_ids]
    lf = disk.local_faces

    if warm_start is not None:
        uv = np.array(warm_start, dtype=float).reshape(len(v3), 2)
    else:
        uv = _initial_map(v3, lf, disk.loop)
    qinv, ax, ay, area3 = _tangent_frames(v3[lf])
    if iterations <= 0:
        return _finish(garment, face_ids, face_patch, edges, disk, uv, qinv, ax, ay, area3)
    arap = _Arap(len(uv), lf, qinv, area3)
    raw, done = arap.run(uv, iterations, tolerance)
    placed = None
    if done < iterations and keep_early is not None and screen is not None:
        placed = _placed(raw, lf, qinv, ax, ay, area3)
        if not (placed[3] > screen[0] or float(placed[1].min()) < screen[1]):
            raw, _ = arap.run(raw, iterations - done)  # judged without measuring it all
            return _finish(garment, face_ids, face_patch, edges, disk, raw, qinv, ax, ay, area3)
    fl = _finish(garment, face_ids, face_patch, edges, disk, raw, qinv, ax, ay, area3, placed)
    if done < iterations and keep_early is not None and not keep_early(fl):
        raw, _ = arap.run(raw, iterations - done)  # exactly the full run from here
        fl = _finish(garment, face_ids, face_patch, edges, disk, raw, qinv, ax, ay, area3)
    return fl


# How near a limit a flattening stopped early at convergence gets its full iterations: the
# distortion changes by at most about 0.0005 between convergence and 30 iterations, the
# worst face's stretch by up to about 0.01 (measured on the Table-1 garments).
NEAR_DISTORTION = 0.0025
NEAR_COMPRESSION = 0.03


def near_limits(fl: Flattening, max_distortion: float, max_compression: float) -> bool:
    """Whether the candidate limits could judge ``fl`` otherwise after more ARAP
    iterations: its distortion within NEAR_DISTORTION of max_distortion, a face's stretch
    within NEAR_COMPRESSION of max_compression, or faces flipped or an outline crossing
    itself."""
    return (fl.distortion > max_distortion - NEAR_DISTORTION or fl.compression < max_compression + NEAR_COMPRESSION
            or fl.overlapping)


def _placed(uv: np.ndarray, lf: np.ndarray, qinv: np.ndarray, ax: np.ndarray, ay: np.ndarray,
            area3: np.ndarray) -> Tuple[np.ndarray, np.ndarray, np.ndarray, float]:
    """A map ``uv`` (q, 2) (not changed) normalised: face side up, the 3D area, grainline
    along +v, at the origin; and its measures: (uv, stretch (k, 2), signed areas (k,),
    distortion)."""
    uv = np.array(uv, dtype=float)
    area_3d = float(area3.sum())
    if _signed_areas(uv, lf).sum() < 0:
        uv[:, 0] = -uv[:, 0]  # orientation-reversing map: mirror so the fabric's face side is up
    area2 = np.abs(_signed_areas(uv, lf)).sum()
    if area2 > 0:
        uv *= np.sqrt(area_3d / area2)

    # Grainline: rotate so the area-weighted image of the 3D vertical points to +v. Faces
    # that are nearly horizontal carry a short projected vertical and weigh little.
    jac = _jacobians(uv, lf, qinv)
    up = np.array([0.0, 1.0, 0.0])
    g = np.stack([ax @ up, ay @ up], axis=1)  # (k, 2) vertical in each face frame
    mapped = np.einsum("kij,kj->ki", jac, g) * area3[:, None]
    s = mapped.sum(axis=0)
    if np.linalg.norm(s) > 1e-9 * (np.linalg.norm(mapped, axis=1).sum() + 1e-300):
        theta = np.arctan2(s[0], s[1])  # rotate s onto +v
        c, sn = np.cos(theta), np.sin(theta)
        uv = uv @ np.array([[c, -sn], [sn, c]]).T
    uv -= uv.min(axis=0)

    jac = _jacobians(uv, lf, qinv)
    det = jac[:, 0, 0] * jac[:, 1, 1] - jac[:, 0, 1] * jac[:, 1, 0]
    row_u = np.linalg.norm(jac[:, 0, :], axis=1)
    row_v = np.linalg.norm(jac[:, 1, :], axis=1)
    tiny = 1e-300
    stretch = np.stack([np.abs(det) / np.maximum(row_v, tiny) - 1.0, np.abs(det) / np.maximum(row_u, tiny) - 1.0],
                       axis=1)
    sa = _signed_areas(uv, lf)
    ratio = np.maximum(np.abs(sa), tiny) / np.maximum(area3, tiny)
    distortion = float((area3 * np.abs(np.log(ratio))).sum() / max(area_3d, tiny))
    return uv, stretch, sa, distortion


def _finish(garment: Garment, face_ids: np.ndarray, face_patch: Optional[np.ndarray], edges: GarmentEdges,
            disk: _Disk, uv: np.ndarray, qinv: np.ndarray, ax: np.ndarray, ay: np.ndarray,
            area3: np.ndarray, placed: Optional[tuple] = None) -> Flattening:
    """The flattening of a map ``uv`` (q, 2) of the disk (not changed): normalised (face
    side up, the 3D area, grainline along +v, at the origin) and measured. placed:
    :func:`_placed` of ``uv`` when the caller has it already."""
    lf = disk.local_faces
    uv, stretch, sa, distortion = placed if placed is not None else _placed(uv, lf, qinv, ax, ay, area3)
    area_3d = float(area3.sum())
    tiny = 1e-300
    area_2d = float(np.abs(sa).sum())
    flipped = sa <= 0

    loop, other = disk.loop, disk.loop_other_face
    poly = uv[loop]
    x, y = poly[:, 0], poly[:, 1]
    if 0.5 * float(np.dot(x, np.roll(y, -1)) - np.dot(np.roll(x, -1), y)) < 0:
        # Only when flipped faces dominate the outline; the edge loop[i]->loop[i+1] becomes
        # rev[j+1]->rev[j], so each edge keeps its face across.
        loop = loop[::-1].copy()
        other = np.roll(other[::-1], -1)
        poly = uv[loop]
    if face_patch is None:
        tags = np.full(len(loop), FREE_EDGE, dtype=np.int64)
    else:
        fp = np.asarray(face_patch, dtype=np.int64)
        tags = np.where(other >= 0, fp[np.maximum(other, 0)], FREE_EDGE).astype(np.int64)
    corners = _corners(poly, tags)
    simple = _is_simple(poly)

    return Flattening(
        faces=face_ids,
        vertex_ids=disk.vertex_ids.astype(np.int64),
        local_faces=lf,
        uv=uv,
        stretch=stretch,
        boundary=loop.astype(np.int64),
        boundary_tags=tags,
        corners=corners,
        area_2d=area_2d,
        area_3d=area_3d,
        distortion=distortion,
        compression=float(stretch.min()),
        overlapping=bool(flipped.any()) or not simple,
        outline_simple=simple,
        flipped_share=float(area3[flipped].sum() / max(area_3d, tiny)),
        face_areas=area3,
        on_fold=fold_faces(garment, face_ids, edges) if edges.sharp is not None else None,
    )


def union_warm_start(vertex_ids: np.ndarray, parts: Sequence[Tuple[np.ndarray, np.ndarray]]) -> Optional[np.ndarray]:
    """A start map (q, 2) for the local vertices ``vertex_ids`` (q,) sorted, from flattenings
    of parts covering them: ``parts`` are (vertex_ids (p,), uv (p, 2)) pairs; the first is
    kept as it is and each next one is moved rigidly (Procrustes, no scale: every
    flattening keeps its area) onto the vertices it shares with those placed before.
    None when a part shares fewer than 2 vertices with the ones before it."""
    q = len(vertex_ids)
    uv = np.zeros((q, 2))
    placed = np.zeros(q, dtype=bool)
    for i, (ids, puv) in enumerate(parts):
        pos = np.searchsorted(vertex_ids, ids)
        pos = np.clip(pos, 0, q - 1)
        ok = vertex_ids[pos] == ids
        pos, puv = pos[ok], np.asarray(puv, dtype=float)[ok]
        if i == 0:
            uv[pos] = puv
            placed[pos] = True
            continue
        shared = placed[pos]
        if shared.sum() < 2:
            return None
        src, dst = puv[shared], uv[pos[shared]]
        sc, dc = src.mean(axis=0), dst.mean(axis=0)
        h = (src - sc).T @ (dst - dc)
        u, _, vt = np.linalg.svd(h)
        r = (u @ vt).T
        if np.linalg.det(r) < 0:  # both maps keep orientation: never mirror a part
            u[:, -1] *= -1
            r = (u @ vt).T
        moved = (puv - sc) @ r.T + dc
        new = ~shared
        uv[pos[new]] = moved[new]
        placed[pos[new]] = True
    return uv if placed.all() else None
