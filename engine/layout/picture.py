"""A picture of a patch layout without any 3D library: front and back orthographic views
drawn with PIL by the painter's algorithm (faces sorted far to near), flat-shaded in one
colour per patch, with the seams drawn on top."""

from __future__ import annotations

from pathlib import Path

import numpy as np

from .dual_graph import DualGraph, build_dual_graph


def patch_colours(n: int) -> np.ndarray:
    """(n, 3) float in [0, 1]: well-separated hues (golden-angle steps), fixed per id."""
    h = (np.arange(n) * 0.618033988749895) % 1.0
    s = 0.55 + 0.35 * ((np.arange(n) * 7) % 3) / 2
    v = 0.95 - 0.2 * ((np.arange(n) * 5) % 2)
    i = np.floor(h * 6).astype(int) % 6
    fr = h * 6 - np.floor(h * 6)
    p, q, t = v * (1 - s), v * (1 - fr * s), v * (1 - (1 - fr) * s)
    table = [(v, t, p), (q, v, p), (p, v, t), (p, q, v), (t, p, v), (v, p, q)]
    out = np.zeros((n, 3))
    for k in range(6):
        sel = i == k
        out[sel] = np.stack([table[k][0][sel], table[k][1][sel], table[k][2][sel]], axis=1)
    return out


def render_layout(
    vertices: np.ndarray, faces: np.ndarray, face_patch: np.ndarray, path: str | Path, size: int = 600
) -> None:
    """Write a PNG with the garment seen from the front (-z looking) and from the back."""
    from PIL import Image, ImageDraw

    graph: DualGraph = build_dual_graph(vertices, faces)
    v = np.asarray(vertices, dtype=float)
    v = v - 0.5 * (v.min(axis=0) + v.max(axis=0))
    ext = max(float(np.ptp(v[:, 0])), float(np.ptp(v[:, 1])), 1e-12)
    scale = 0.9 * size / ext
    cols = patch_colours(int(face_patch.max()) + 1)
    img = Image.new("RGB", (2 * size, size), (255, 255, 255))
    draw = ImageDraw.Draw(img)
    light = np.array([0.3, 0.4, 1.0]) / np.linalg.norm([0.3, 0.4, 1.0])
    ef = graph.edge_faces
    is_seam = (ef[:, 1] < 0) | (face_patch[ef[:, 0]] != face_patch[np.maximum(ef[:, 1], 0)])
    face_seams = is_seam[graph.face_edges]  # (m, 3): side k of face f is a seam
    for view, sign in enumerate((1.0, -1.0)):  # front: camera on +z; back: on -z, x mirrored
        x = sign * v[:, 0] * scale + size * (view + 0.5)
        y = -v[:, 1] * scale + size * 0.5
        fdepth = (sign * v[:, 2])[faces].mean(axis=1)
        nz = np.abs(np.einsum("ij,j->i", graph.normals * np.array([sign, 1.0, sign]), light))
        shade = 0.35 + 0.65 * nz
        for fi in np.argsort(fdepth, kind="stable"):
            c = tuple(int(255 * k) for k in cols[face_patch[fi]] * shade[fi])
            tri = faces[fi]
            pts = [(float(x[j]), float(y[j])) for j in tri]
            draw.polygon(pts, fill=c, outline=c)
            # a face's seams are drawn with it, so nearer faces hide them (painter's order)
            for k in np.flatnonzero(face_seams[fi]):
                a, b = tri[k], tri[(k + 1) % 3]
                draw.line([(float(x[a]), float(y[a])), (float(x[b]), float(y[b]))], fill=(20, 20, 20), width=2)
    img.save(str(path))
