"""Reading a triangle mesh file (OBJ, PLY, OFF, STL, glTF/GLB) and welding its vertices.

Files are read with trimesh without its own processing, so that the counts we report are
the file's; scenes (several objects, glTF nodes) are concatenated with their transforms.
The OBJ reader splits a vertex wherever its normal or UV changes, which cuts the surface
along those lines; :func:`weld_vertices` joins them again before any topology is computed.
Welding by position also joins pieces that the file itself keeps apart but that touch
along their edges (a garment already cut into panels). So that such a file is not taken
for one garment by accident, :attr:`RawMesh.index_faces` keeps the faces in the file's own
vertex numbering (OBJ ``v`` lines, PLY/OFF vertex lists) to count the pieces the file has.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path
from typing import Optional

import numpy as np
import scipy.sparse
import scipy.sparse.csgraph
from scipy.spatial import cKDTree

from ..errors import GarmentError

SUPPORTED_SUFFIXES = (".obj", ".ply", ".off", ".stl", ".gltf", ".glb")

# Relative to the bounding-box diagonal: far below any real edge, far above float noise
# of coordinates written with 6+ significant digits.
WELD_TOLERANCE = 1e-7
# Binary PLY, STL and glTF store float32: a vertex moved by a node transform lands a few
# float32 steps (relative to the coordinate's size) from its twin, which can exceed the
# tolerance above when the garment sits far from the origin.
FLOAT32_STEPS = 8


@dataclass
class RawMesh:
    """A mesh as read from a file, before welding.

    vertices: (n, 3) float64 in file units; faces: (m, 3) int64 (m may be 0: a point cloud).
    index_faces: (k, 3) int64 faces in the file's own vertex numbering, with
    n_index_vertices vertices, or None for formats without one (STL, glTF).
    """

    path: str
    vertices: np.ndarray
    faces: np.ndarray
    file_format: str
    index_faces: Optional[np.ndarray] = None
    n_index_vertices: int = 0


@dataclass
class WeldResult:
    """vertices: (q, 3) float64; faces: (m, 3) int64 into them; index_map: (n,) int64, the
    welded vertex of each input vertex."""

    vertices: np.ndarray
    faces: np.ndarray
    index_map: np.ndarray
    tolerance: float


@dataclass
class CleanResult:
    """A mesh with degenerate and duplicate faces and unreferenced vertices removed.

    vertices: (q, 3) float64; faces: (k, 3) int64; the counts say what was removed.
    """

    vertices: np.ndarray
    faces: np.ndarray
    n_degenerate: int
    n_duplicate: int
    n_unreferenced: int


def read_mesh(path: str | Path) -> RawMesh:
    """Read a mesh file, raising GarmentError (naming the file) when it cannot be read."""
    import trimesh  # heavy import, only when a file is read

    p = Path(path)
    if not p.exists():
        raise GarmentError(f"{p}: no such file. Check the path and choose an existing mesh file.")
    if not p.is_file():
        raise GarmentError(f"{p}: is not a file. Choose a mesh file ({', '.join(SUPPORTED_SUFFIXES)}).")
    suffix = p.suffix.lower()
    if suffix not in SUPPORTED_SUFFIXES:
        raise GarmentError(
            f"{p}: unsupported file type '{suffix or '(none)'}'. "
            f"Save the garment as one of {', '.join(SUPPORTED_SUFFIXES)}."
        )
    if p.stat().st_size == 0:
        raise GarmentError(f"{p}: the file is empty. Export the garment again from its modelling program.")
    try:  # apart from the parsing, so a permissions problem is not called a damaged file
        with open(p, "rb") as fh:
            fh.read(1)
    except PermissionError as exc:
        raise GarmentError(
            f"{p}: this user may not read the file ({exc.strerror}). Change its permissions, or copy it "
            "to a folder of yours and open the copy."
        ) from None
    except OSError as exc:
        raise GarmentError(f"{p}: cannot be read ({exc.strerror or exc}). Check the disk or copy the file "
                           "and open the copy.") from None
    try:
        loaded = trimesh.load(str(p), process=False)
    except Exception as exc:  # trimesh raises many kinds on damaged files
        raise GarmentError(
            f"{p}: cannot be read as a {suffix[1:].upper()} mesh ({type(exc).__name__}: {exc}). "
            "The file may be damaged or in another format; export it again."
        ) from None
    vertices, faces = _geometry_of(loaded)
    if len(vertices) == 0:
        raise GarmentError(
            f"{p}: contains no vertices. The file may be damaged or in another format; export it again."
        )
    if len(faces) and (faces.min() < 0 or faces.max() >= len(vertices)):
        raise GarmentError(
            f"{p}: its faces refer to vertices that are not in the file (indices up to {int(faces.max())}, "
            f"{len(vertices)} vertices). The file is damaged; export it again."
        )
    raw = RawMesh(str(p), vertices, faces, suffix[1:])
    if suffix in (".ply", ".off"):
        # trimesh keeps these formats' vertex lists as they are when not processing.
        raw.index_faces, raw.n_index_vertices = faces, len(vertices)
    elif suffix == ".obj" and len(faces):
        # The reader only ever splits OBJ vertices, so when its mesh is one piece the
        # file's is too, and the slow second pass over the file is not needed.
        from .topology import face_components

        if face_components(faces, len(vertices))[0] == 1:
            raw.index_faces, raw.n_index_vertices = faces, len(vertices)
        else:
            raw.index_faces, raw.n_index_vertices = _obj_index_faces(p)
    return raw


def _obj_index_faces(path: Path) -> tuple[Optional[np.ndarray], int]:
    """(k, 3) faces of an OBJ file by ``v`` index (polygons as fans), and the ``v`` count."""
    n_v = 0
    tris: list[tuple[int, int, int]] = []
    try:
        with open(path, "r", errors="replace") as fh:
            for line in fh:
                head = line[:2]
                if head == "v ":
                    n_v += 1
                elif head == "f ":
                    ids = [int(token.partition("/")[0]) for token in line.split()[1:]]
                    ids = [k - 1 if k > 0 else n_v + k for k in ids]  # negative = relative
                    tris.extend((ids[0], ids[i], ids[i + 1]) for i in range(1, len(ids) - 1))
    except (OSError, ValueError):
        return None, 0  # trimesh read it; a quirk here only loses the piece count
    f = np.asarray(tris, dtype=np.int64).reshape(-1, 3)
    if len(f) and (f.min() < 0 or f.max() >= n_v):
        return None, 0
    return f, n_v


def _geometry_of(loaded) -> tuple[np.ndarray, np.ndarray]:
    """(n, 3) vertices and (m, 3) faces of whatever trimesh returned (mesh, scene, cloud)."""
    import trimesh

    if isinstance(loaded, trimesh.Scene):
        parts = []
        # dump() applies each node's transform, so glTF hierarchies land where they show.
        for geom in loaded.dump(concatenate=False):
            parts.append(_geometry_of(geom))
        if not parts:
            return np.zeros((0, 3)), np.zeros((0, 3), dtype=np.int64)
        offset, vs, fs = 0, [], []
        for v, f in parts:
            vs.append(v)
            fs.append(f + offset)
            offset += len(v)
        return np.vstack(vs), np.vstack(fs)
    vertices = np.asarray(getattr(loaded, "vertices", np.zeros((0, 3))), dtype=np.float64).reshape(-1, 3)
    faces = getattr(loaded, "faces", None)
    if faces is None or not isinstance(loaded, trimesh.Trimesh):
        faces = np.zeros((0, 3), dtype=np.int64)
    faces = np.asarray(faces, dtype=np.int64).reshape(-1, 3)
    return vertices, faces


def weld_vertices(vertices: np.ndarray, faces: np.ndarray, rel_tol: float = WELD_TOLERANCE) -> WeldResult:
    """Merge vertices closer than ``rel_tol`` times the bounding-box diagonal (or than a
    few float32 steps of the largest coordinate, when that is more).

    vertices: (n, 3) float; faces: (m, 3) int. Closeness is transitive (chains of close
    vertices become one), which is what a file split by normals or UVs needs.
    """
    v = np.asarray(vertices, dtype=np.float64)
    f = np.asarray(faces, dtype=np.int64)
    if len(v) == 0:
        return WeldResult(v.copy(), f.copy(), np.zeros(0, dtype=np.int64), 0.0)
    diag = float(np.linalg.norm(v.max(axis=0) - v.min(axis=0)))
    float32_step = float(np.finfo(np.float32).eps) * float(np.abs(v).max())
    tol = max(rel_tol * diag, FLOAT32_STEPS * float32_step) if rel_tol > 0 else 0.0
    # Exact duplicates first: cheap and usually almost all of the work.
    uniq, inverse = np.unique(v, axis=0, return_inverse=True)
    inverse = inverse.reshape(-1)
    if tol > 0 and len(uniq) > 1:
        pairs = cKDTree(uniq).query_pairs(tol, output_type="ndarray")
        if len(pairs):
            n = len(uniq)
            graph = scipy.sparse.coo_matrix((np.ones(len(pairs)), (pairs[:, 0], pairs[:, 1])), shape=(n, n))
            _, labels = scipy.sparse.csgraph.connected_components(graph, directed=False)
            # Keep, for each cluster, its first member's coordinates.
            first = np.full(labels.max() + 1, -1, dtype=np.int64)
            order = np.arange(n)[::-1]
            first[labels[order]] = order
            uniq = uniq[first]
            inverse = labels[inverse]
    # Renumber in order of first use in the file so output is stable and readable.
    first_use = np.full(len(uniq), len(v), dtype=np.int64)
    np.minimum.at(first_use, inverse, np.arange(len(v)))
    order = np.argsort(first_use, kind="stable")
    rank = np.empty_like(order)
    rank[order] = np.arange(len(order))
    index_map = rank[inverse]
    return WeldResult(uniq[order], index_map[f] if len(f) else f.copy(), index_map, tol)


def clean_faces(vertices: np.ndarray, faces: np.ndarray, rel_area: float = 1e-14) -> CleanResult:
    """Remove degenerate faces (a repeated vertex, or area below ``rel_area`` * diag^2),
    duplicate faces (same three vertices in any order) and unreferenced vertices.

    vertices: (n, 3) float; faces: (m, 3) int.
    """
    v = np.asarray(vertices, dtype=np.float64)
    f = np.asarray(faces, dtype=np.int64).reshape(-1, 3)
    if len(f):
        repeated = (f[:, 0] == f[:, 1]) | (f[:, 1] == f[:, 2]) | (f[:, 0] == f[:, 2])
        p = v[f]
        area2 = np.linalg.norm(np.cross(p[:, 1] - p[:, 0], p[:, 2] - p[:, 0]), axis=1)
        diag = float(np.linalg.norm(v.max(axis=0) - v.min(axis=0))) if len(v) else 0.0
        degenerate = repeated | (area2 <= 2 * rel_area * diag * diag)
    else:
        degenerate = np.zeros(0, dtype=bool)
    f = f[~degenerate]
    n_before = len(f)
    if len(f):
        _, keep = np.unique(np.sort(f, axis=1), axis=0, return_index=True)
        f = f[np.sort(keep)]
    n_duplicate = n_before - len(f)
    used = np.zeros(len(v), dtype=bool)
    used[f.ravel()] = True
    remap = np.cumsum(used) - 1
    return CleanResult(v[used], remap[f] if len(f) else f, int(degenerate.sum()), n_duplicate, int((~used).sum()))
