"""Smooth cut lines: slide the vertices of every seam along the surface onto a smooth curve.

A patch layout labels faces, so each seam is a path of mesh edges. On an isotropic mesh
such a path zig-zags by about half an edge around the curve it stands for (the edges
meet at 60 degrees), which costs three times over downstream:
- the flattened region outlines are saw-toothed, so no 4- or 5-sided panel can follow
  them: the teeth alone left 4-9% of a single patch's area as gap or excess;
- the teeth make a seam up to ~15% longer than the curve a tailor sews, so the two sides
  of a seam on the assembly sheets disagree in length;
- the turning function of a saw-toothed outline is mostly noise, which blunts the
  segment distance.

The cut a tailor makes is the smooth curve, so that is what the layout should carry. Each
seam's interior vertices are smoothed along the seam (Jacobi steps of the chain
Laplacian, end points pinned) and projected back onto the input surface after every
step, so the garment's shape does not change; a few relaxation steps of the vertices
next to the seams then even out the triangles the move squeezed, again on the surface.
Any face that would flip or collapse moves its vertices back towards where they were (the
surface stays a valid embedding with the same faces). Garment free edges (hems, openings) never move.

Only vertex positions change: the faces, the labels, the seams' vertex lists and the
patch topology stay as the layout made them.
"""

from __future__ import annotations

from typing import List, Optional

import igl
import numpy as np

from ..model import Seam
from ..progress import CancelFlag, check

SEAM_STEPS = 12  # chain-Laplacian steps: diffusion over ~3-4 edges, the zig-zag's scale
SEAM_RATE = 0.5
RELAX_RINGS = 2  # rings of neighbouring vertices relaxed after the seams moved
RELAX_STEPS = 4
MIN_AREA_SHARE = 0.2  # a face may not shrink below this share of its area
MIN_NORMAL_COS = 0.5  # nor turn by more than 60 degrees
BACKOFF_ROUNDS = 8


def _project(points: np.ndarray, vertices: np.ndarray, faces: np.ndarray) -> np.ndarray:
    """(k, 3) -> (k, 3) closest points on the input surface."""
    if len(points) == 0:
        return points
    _, _, closest = igl.point_mesh_squared_distance(points, vertices, faces)
    return np.asarray(closest, dtype=float)


def _seam_chains(seams: List[Seam], free: np.ndarray):
    """(prev (k,), vertex (k,), next (k,)) int64: every seam-interior vertex that may move,
    with its two neighbours along its seam. A closed seam keeps its first vertex pinned."""
    prev, mid, nxt = [], [], []
    for s in seams:
        if s.patch_b < 0:
            continue
        v = np.asarray(s.vertices, dtype=np.int64)
        if len(v) < 3:
            continue
        prev.append(v[:-2])
        mid.append(v[1:-1])
        nxt.append(v[2:])
    if not mid:
        e = np.zeros(0, dtype=np.int64)
        return e, e, e
    prev, mid, nxt = np.concatenate(prev), np.concatenate(mid), np.concatenate(nxt)
    # A vertex on two seams (a pinch) or on the garment edge is pinned like a corner.
    counts = np.bincount(mid, minlength=len(free))
    ok = (counts[mid] == 1) & ~free[mid]
    return prev[ok], mid[ok], nxt[ok]


def _face_check(vertices: np.ndarray, faces: np.ndarray, ref_normals: np.ndarray, ref_areas: np.ndarray) -> np.ndarray:
    """(m,) bool: faces that flipped, turned too far or collapsed against the input."""
    v = vertices[faces]
    n = np.cross(v[:, 1] - v[:, 0], v[:, 2] - v[:, 0])
    area = 0.5 * np.linalg.norm(n, axis=1)
    cos = np.einsum("ij,ij->i", n, ref_normals) / np.maximum(2.0 * area * np.linalg.norm(ref_normals, axis=1), 1e-300)
    return (area < MIN_AREA_SHARE * ref_areas) | (cos < MIN_NORMAL_COS)


def _rings(faces: np.ndarray, seed: np.ndarray, rings: int, n: int) -> np.ndarray:
    """(n,) bool: vertices within ``rings`` face-rings of the seed vertices."""
    mask = np.zeros(n, dtype=bool)
    mask[seed] = True
    for _ in range(rings):
        touched = mask[faces].any(axis=1)
        mask[faces[touched].ravel()] = True
    return mask


def _uniform_laplacian_targets(vertices: np.ndarray, faces: np.ndarray, movable: np.ndarray) -> np.ndarray:
    """(n, 3) mean of each vertex's edge neighbours (edges counted once per face side)."""
    n = len(vertices)
    a = faces.ravel()
    b = np.roll(faces, -1, axis=1).ravel()
    src = np.concatenate([a, b])
    dst = np.concatenate([b, a])
    keep = movable[src]
    src, dst = src[keep], dst[keep]
    acc = np.zeros((n, 3))
    np.add.at(acc, src, vertices[dst])
    cnt = np.bincount(src, minlength=n).astype(float)
    out = vertices.copy()
    has = cnt > 0
    out[has] = acc[has] / cnt[has, None]
    return out


def smooth_seams(vertices: np.ndarray, faces: np.ndarray, seams: List[Seam],
                 cancel: Optional[CancelFlag] = None) -> np.ndarray:
    """(n, 3) vertex positions with every seam slid onto a smooth curve (module doc).

    vertices: (n, 3) float the input surface; faces: (m, 3) int64; seams: the layout's
    seams (patch-to-patch ones move, garment free edges stay).
    """
    v0 = np.asarray(vertices, dtype=float)
    f = np.asarray(faces, dtype=np.int64)
    n = len(v0)
    free = np.zeros(n, dtype=bool)
    bnd = igl.boundary_facets(f)
    bnd = bnd[0] if isinstance(bnd, tuple) else bnd
    if len(bnd):
        free[np.asarray(bnd, dtype=np.int64).ravel()] = True
    prev, mid, nxt = _seam_chains(seams, free)
    if len(mid) == 0:
        return v0.copy()
    e0 = v0[f]
    ref_normals = np.cross(e0[:, 1] - e0[:, 0], e0[:, 2] - e0[:, 0])
    ref_areas = 0.5 * np.linalg.norm(ref_normals, axis=1)

    v = v0.copy()
    for _ in range(SEAM_STEPS):
        check(cancel)
        target = 0.5 * (v[prev] + v[nxt])
        v[mid] = _project((1.0 - SEAM_RATE) * v[mid] + SEAM_RATE * target, v0, f)

    # Relax the vertices next to the seams (not the seams, corners or free edges).
    pinned = free.copy()
    pinned[np.concatenate([prev, mid, nxt])] = True
    for s in seams:
        pinned[np.asarray(s.vertices, dtype=np.int64)[[0, -1]]] = True
    near = _rings(f, mid, RELAX_RINGS, n) & ~pinned
    idx = np.nonzero(near)[0]
    for _ in range(RELAX_STEPS):
        check(cancel)
        target = _uniform_laplacian_targets(v, f, near)
        v[idx] = _project(0.5 * v[idx] + 0.5 * target[idx], v0, f)

    # Vertices of a face that flipped or collapsed go half way back (on the surface),
    # round after round; the last round puts what is still bad fully back.
    for round_ in range(BACKOFF_ROUNDS + 1):
        bad = _face_check(v, f, ref_normals, ref_areas)
        if not bad.any():
            break
        back = np.unique(f[bad].ravel())
        if round_ == BACKOFF_ROUNDS:
            v[back] = v0[back]
        else:
            v[back] = _project(0.5 * (v[back] + v0[back]), v0, f)
    return v
