"""Hand-built garments and flattenings for the panel, reconstruction, metrics, assembly and
export tests and bench/bench_panels.py: planar sheets, whose flattening is the identity
(the cylinder strips, whose flattening is the unrolled strip, are in meshes.py). Checked
by tests/engine/panels/test_panels_meshes.py."""

from __future__ import annotations

import numpy as np

from engine.model import FREE_EDGE, Flattening, Garment, Segment
from meshes import grid


def flat_sheet(w=0.4, h=0.6, nx=8, ny=12, name="sheet"):
    """A flat garment in the z = 0 plane (y up), and its per-vertex uv = (x, y)."""
    uv, faces = grid(nx, ny, w, h)
    return Garment(name, np.c_[uv, np.zeros(len(uv))], faces), uv


def _tri_areas(p, f):
    e1, e2 = p[f[:, 1]] - p[f[:, 0]], p[f[:, 2]] - p[f[:, 0]]
    if p.shape[1] == 2:
        return 0.5 * np.abs(e1[:, 0] * e2[:, 1] - e1[:, 1] * e2[:, 0])
    return 0.5 * np.linalg.norm(np.cross(e1, e2), axis=1)


def make_flattening(garment: Garment, face_ids, face_patch, uv_all) -> Flattening:
    """Flattening of garment faces ``face_ids`` with vertex uv taken from ``uv_all``
    (q_all, 2); boundary tags from ``face_patch`` (m,) across each boundary edge."""
    face_ids = np.asarray(face_ids, dtype=np.int64)
    gf = garment.faces[face_ids]
    vids, local = np.unique(gf, return_inverse=True)
    local = local.reshape(-1, 3)
    half = {}
    for f in gf:
        for k in range(3):
            half[(int(f[k]), int(f[(k + 1) % 3]))] = True
    owner = {}
    for fi, f in enumerate(garment.faces):
        for k in range(3):
            owner[(int(f[k]), int(f[(k + 1) % 3]))] = fi
    nxt = {a: b for (a, b) in half if (b, a) not in half}
    start = min(nxt)
    loop = [start]
    while nxt[loop[-1]] != start:
        loop.append(nxt[loop[-1]])
    tags = []
    for i, a in enumerate(loop):
        b = loop[(i + 1) % len(loop)]
        other = owner.get((b, a))
        tags.append(FREE_EDGE if other is None else int(face_patch[other]))
    tags = np.array(tags, dtype=np.int64)
    corners = np.flatnonzero(tags != np.roll(tags, 1)).astype(np.int64)
    pos = {int(v): i for i, v in enumerate(vids)}
    boundary = np.array([pos[a] for a in loop], dtype=np.int64)
    uv = np.asarray(uv_all, float)[vids]
    a2 = float(_tri_areas(uv, local).sum())
    a3 = float(_tri_areas(garment.vertices, gf).sum())
    return Flattening(face_ids, vids.astype(np.int64), local.astype(np.int64), uv, np.zeros((len(gf), 2)),
                      boundary, tags, corners, a2, a3, 0.0, 0.0)


def make_segment(garment, face_ids, face_patch, uv_all, seg_id, side, patches) -> Segment:
    return Segment(seg_id, side, tuple(patches), make_flattening(garment, face_ids, face_patch, uv_all))


def polygon_segment(poly, seg_id=0, side="A") -> Segment:
    """A segment whose flattening is a fan-triangulated convex polygon, 3D = 2D."""
    poly = np.asarray(poly, float)
    n = len(poly)
    faces = np.array([[0, i, i + 1] for i in range(1, n - 1)], dtype=np.int64)
    g = Garment("poly", np.c_[poly, np.zeros(n)], faces)
    return make_segment(g, np.arange(len(faces)), np.zeros(len(faces), np.int64), poly, seg_id, side, (0,))


def split_sheet(w=0.4, h=0.6, nx=8, ny=12):
    """A flat sheet cut at x = w/2 into patch 0 (left) and patch 1 (right), each its own
    segment: (garment, uv, face_patch, [segment 0, segment 1])."""
    g, uv = flat_sheet(w, h, nx, ny)
    cent = uv[g.faces].mean(axis=1)
    face_patch = (cent[:, 0] > w / 2).astype(np.int64)
    segs = [make_segment(g, np.flatnonzero(face_patch == p), face_patch, uv, p, "A", (p,)) for p in (0, 1)]
    return g, uv, face_patch, segs
