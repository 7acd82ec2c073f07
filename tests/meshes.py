"""The test meshes, in one place: open tubes and cylinders (y up, metres), flat grids,
and writing an OBJ file.

Each builder keeps the vertex order, the triangulation and the arithmetic of the test
module it came from (tests compare exact numbers: face counts, areas, stretch), so they
share one ring-by-ring construction (:func:`ring_mesh`) but not one set of parameters.
"""

from __future__ import annotations

from pathlib import Path
from typing import Callable, Optional, Sequence

import numpy as np


# ------------------------------------------------------------------ tubes and cylinders
def ring_mesh(angles: Sequence[float], ys: Sequence[float], radii: Sequence[float], closed: bool = True,
          flip: Optional[Callable[[int], bool]] = None):
    """A tube of rings: vertex ``(r cos a, y, r sin a)`` for each ring (y, r) of ``ys`` and
    ``radii``, for each angle ``a``; quads between consecutive rings, split into
    ``[a, c, b], [b, c, d]`` (a, b on one ring, c, d above them on the next), or into
    ``[a, c, d], [a, d, b]`` where ``flip(i)``. ``closed=False``: the last column of
    vertices is not joined back to the first (a tube cut open along one generator).
    Returns vertices (n, 3) float64, faces (m, 3) int64."""
    cols = len(angles)
    quads = cols if closed else cols - 1
    v = np.array([[r * np.cos(a), y, r * np.sin(a)] for y, r in zip(ys, radii) for a in angles])
    f = []
    for j in range(len(ys) - 1):
        for i in range(quads):
            a, b = j * cols + i, j * cols + (i + 1) % cols
            c, d = a + cols, b + cols
            if flip is not None and flip(i):
                f += [[a, c, d], [a, d, b]]
            else:
                f += [[a, c, b], [b, c, d]]
    return v, np.array(f, dtype=np.int64)


def tube(radius_top: float, radius_bottom: float, height: float, rings: int = 12, around: int = 32,
         y0: float = 0.0):
    """A tapered open tube (a skirt or a sleeveless top without caps) standing on y0,
    rings listed from the top down. Returns vertices (n, 3), faces (m, 3), consistently
    oriented. (The GUI tests' garments.)"""
    ys = np.linspace(y0 + height, y0, rings + 1)
    rs = np.linspace(radius_top, radius_bottom, rings + 1)
    t = np.linspace(0, 2 * np.pi, around, endpoint=False)
    return ring_mesh(t, ys, rs)


def plain_tube(n: int = 24, rows: int = 12, radius: float = 0.2, height: float = 0.6):
    """An open cylinder (a plain skirt): ``rows`` rings of ``n`` vertices from y = 0 up,
    two boundary loops. Returns vertices (n * rows, 3), faces. (The mesh-reading tests.)"""
    th = np.linspace(0, 2 * np.pi, n, endpoint=False)
    return ring_mesh(th, np.linspace(0, height, rows), [radius] * rows)


def cylinder(nu: int = 24, nv: int = 8, r: float = 0.3, h: float = 0.8, closed: bool = True, wrap: float = 1.0):
    """A tube around the y axis as a Garment "tube"; ``closed=False`` cuts it open along
    one generator, ``wrap`` < 1 makes it a part of a tube. (The flattening tests.)"""
    from engine.model import Garment

    cols = nu if closed else nu + 1
    ang = np.arange(cols) * (2 * np.pi * wrap / nu)
    v, f = ring_mesh(ang, [h * j / nv for j in range(nv + 1)], [r] * (nv + 1), closed=closed)
    return Garment("tube", v, f)


def _around(n_around: int) -> np.ndarray:
    return np.arange(n_around) * 2 * np.pi / n_around


def symmetric_cylinder(n_around: int = 40, n_up: int = 16, radius: float = 0.15, height: float = 0.5):
    """An open cylinder about the y axis as a Garment "cylinder" (a developable tube,
    like a straight skirt). Quads are split along opposite diagonals on the two sides of
    x = 0, so that the triangulation itself is mirror-symmetric (n_around a multiple of
    4). (The layout tests.)"""
    from engine.model import Garment

    t = _around(n_around)
    v, f = ring_mesh(t, np.linspace(0.0, height, n_up + 1), [radius] * (n_up + 1),
                 flip=lambda i: not np.cos(t[i] + np.pi / n_around) > 0)
    return Garment("cylinder", v, f)


def write_cylinder_obj(path, n_around: int = 32, n_up: int = 12, radius: float = 0.15, height: float = 0.45) -> Path:
    """An open cylinder from y = 0 up, written as OBJ with 6 decimals. (The layout
    command's tests.)"""
    v, f = ring_mesh(_around(n_around), np.linspace(0, height, n_up + 1), [radius] * (n_up + 1))
    return write_obj(path, v, f, digits=6)


def cylinder_strip(radius: float = 0.2, angle: float = 1.5, h: float = 0.5, nx: int = 24, ny: int = 10,
                   name: str = "strip"):
    """A strip of a vertical cylinder as a Garment, and its per-vertex uv = (radius *
    theta, y): the strip's exact isometric flattening. (The panel tests.)"""
    from engine.model import Garment

    uv, faces = grid(nx, ny, radius * angle, h)
    theta = uv[:, 0] / radius
    v = np.c_[radius * np.sin(theta), uv[:, 1], radius * np.cos(theta)]
    return Garment(name, v, faces), uv


# ------------------------------------------------------------------ flat grids
def grid(nx: int, ny: int, w: float, h: float):
    """(n, 2) vertices of a w x h grid with nx x ny cells (row by row from y = 0), (m, 3)
    faces, counter-clockwise."""
    xs, ys = np.linspace(0, w, nx + 1), np.linspace(0, h, ny + 1)
    uv = np.stack(np.meshgrid(xs, ys), axis=-1).reshape(-1, 2)
    idx = lambda i, j: j * (nx + 1) + i  # noqa: E731
    faces = []
    for j in range(ny):
        for i in range(nx):
            a, b, c, d = idx(i, j), idx(i + 1, j), idx(i + 1, j + 1), idx(i, j + 1)
            faces += [[a, b, c], [a, c, d]]
    return uv, np.array(faces, dtype=np.int64)


def plane(nx: int, ny: int, size=(1.0, 1.0)):
    """:func:`grid` in the z = 0 plane: vertices (n, 3), faces counter-clockwise seen from +z."""
    uv, f = grid(nx, ny, size[0], size[1])
    return np.c_[uv, np.zeros(len(uv))], f


def square_sheet(n: int = 6, size: float = 0.5, offset=(0.0, 0.0, 0.0)):
    """An open square sheet in the x-y plane with n vertices a side: (n * n, 3) vertices,
    2 (n - 1)^2 faces."""
    v, f = plane(n - 1, n - 1, (size, size))
    return v + offset, f


# ------------------------------------------------------------------ files
def grid_tube(around: int, along: int, radius: float = 0.15, height: float = 0.6):
    """An open cylinder: vertices (around * along, 3), faces (2 * around * (along - 1), 3)."""
    t = np.linspace(0.0, 2.0 * np.pi, around, endpoint=False)
    T, Y = np.meshgrid(t, np.linspace(0.0, height, along))
    v = np.stack([radius * np.cos(T).ravel(), Y.ravel(), radius * np.sin(T).ravel()], axis=1)
    j, i = np.meshgrid(np.arange(along - 1), np.arange(around), indexing="ij")
    a, b = j * around + i, j * around + (i + 1) % around
    f = np.concatenate([np.stack([a, b, b + around], -1).reshape(-1, 3),
                        np.stack([a, b + around, a + around], -1).reshape(-1, 3)])
    return v, f


def write_obj(path, vertices, faces, digits: Optional[int] = None) -> Path:
    """An OBJ file of ``vertices`` (rows of any length: bad inputs too) and ``faces``
    (0-based, any length). Coordinates exactly (``repr``), or with ``digits`` decimals."""
    path = Path(path)
    num = repr if digits is None else (lambda c: f"{c:.{digits}f}")
    lines = ["v " + " ".join(num(float(c)) for c in row) for row in np.asarray(vertices, dtype=float)]
    lines += ["f " + " ".join(str(i + 1) for i in f) for f in faces]
    path.write_text("\n".join(lines) + "\n")
    return path


def grid_garment(cells=3, quads_per_cell=2, bend=0.0):
    """A square of cells x cells patches, each quads_per_cell^2 quads; ``bend`` > 0 curls it
    into part of a sphere so that large groups distort."""
    from engine.model import Garment, PatchLayout

    n = cells * quads_per_cell
    xs = np.linspace(0, 1, n + 1)
    v = np.array([[x, y, 0.0] for y in xs for x in xs])
    if bend:
        r = 1.0 / bend
        p = v[:, :2] - 0.5
        th = np.linalg.norm(p, axis=1) / r
        d = np.where(th[:, None] > 0, p / np.maximum(np.linalg.norm(p, axis=1), 1e-12)[:, None], 0)
        v = np.column_stack([0.5 + d[:, 0] * r * np.sin(th), 0.5 + d[:, 1] * r * np.sin(th), r * (1 - np.cos(th))])
    f = []
    for j in range(n):
        for i in range(n):
            a = j * (n + 1) + i
            f += [[a, a + 1, a + n + 2], [a, a + n + 2, a + n + 1]]
    f = np.array(f, dtype=np.int64)
    c = np.array([[x, y] for y in xs for x in xs])[f].mean(axis=1)
    cell = np.minimum((c * cells).astype(int), cells - 1)
    patch = cell[:, 1] * cells + cell[:, 0]
    return Garment("grid", v, f), PatchLayout(face_patch=patch.astype(np.int64), n_patches=cells * cells)
