"""Mesh repair with pymeshlab: duplicates, non-manifold spots, stray pieces, and an
optional isotropic remesh to a target edge length or face count.

A large repair runs in a child process: pymeshlab's remesh is one C call of seconds (a
100k-face CAD export) that can neither report progress nor be stopped, and split into
shorter calls it would re-project onto its own output and drift from the input surface.
"""

from __future__ import annotations

import math
import multiprocessing
import threading
from typing import Optional, Tuple

import numpy as np

from ..errors import GarmentError
from ..progress import check, no_progress
from . import topology
from .validate import WORKING_FACES

REMESH_ITERATIONS = 10
# Repairs with more work than this (the faces read plus, when remeshing, the faces made)
# run in a child process; smaller ones take well under a second, less than starting one.
CHILD_WORK_FACES = WORKING_FACES
# Far beyond any mesh the method can use (100k faces remesh in about 6 s): a child still
# running then is stuck, not slow.
CHILD_TIMEOUT_S = 600.0
# The progress bar's time estimate, from 100k -> 17.6k faces in 5.8 s and 36k -> 19.6k in
# 3.3 s on 2 cores; only its shape matters, the bar never reaches the end on it.
SECONDS_PER_FACE_READ = 4.2e-5
SECONDS_PER_FACE_MADE = 9.1e-5


def edge_for_face_count(area: float, target_faces: int) -> float:
    """Edge length (metres) of equilateral triangles tiling ``area`` m^2 in ``target_faces``."""
    return float(np.sqrt(4.0 * area / (np.sqrt(3.0) * max(int(target_faces), 1))))


def repair_mesh(
    vertices: np.ndarray,
    faces: np.ndarray,
    target_edge: Optional[float] = None,
    target_faces: Optional[int] = None,
    progress=None,
    cancel=None,
    in_child: Optional[bool] = None,
) -> Tuple[np.ndarray, np.ndarray]:
    """Repair a mesh and optionally remesh it; returns (V (n, 3) float64, F (m, 3) int64).

    vertices: (n, 3) float, metres; faces: (m, 3) int. Removes duplicate vertices and
    faces, null faces, unreferenced vertices and stray pieces (< 1% of the faces or the area), repairs
    non-manifold edges (splitting them, or removing their faces when splitting leaves
    several pieces) and non-manifold vertices (splitting them), then, when
    ``target_edge`` (metres) or ``target_faces`` is given, remeshes isotropically.

    in_child: run pymeshlab in a child process (None: when the work is over
    CHILD_WORK_FACES faces); the result is the same, bit for bit. There, ``progress``
    (fraction, message) hears the elapsed time every 0.2 s and a set ``cancel`` kills the
    child and raises Cancelled. Raises GarmentError when the result is not one manifold
    piece with faces, or when the child crashes or runs past CHILD_TIMEOUT_S.
    """
    progress = progress or no_progress
    v = np.asarray(vertices, dtype=np.float64)
    f = np.asarray(faces, dtype=np.int32).reshape(-1, 3)
    _check_arguments(f, target_edge, target_faces)
    check(cancel)
    made = _faces_made(v, f, target_edge, target_faces)
    label = f"repairing and remeshing to about {made} faces" if made else "repairing"
    if in_child is None:
        # pymeshlab run outside the main thread (the app's loading worker) corrupts the heap
        # (glibc aborts at exit: "malloc_consolidate(): unaligned fastbin chunk"), so there
        # even a small repair runs in a child. A daemonic process (a pool's worker) may not
        # start children of its own.
        off_main = threading.current_thread() is not threading.main_thread()
        in_child = ((len(f) + made > CHILD_WORK_FACES or off_main)
                    and not multiprocessing.current_process().daemon)
    if not in_child:
        progress(0.0, label)
        return _repair(v, f, target_edge, target_faces)
    expected_s = SECONDS_PER_FACE_READ * len(f) + SECONDS_PER_FACE_MADE * made

    def tick(elapsed_s: float) -> None:
        # Saturating, so a slower machine than the estimate's sees a slowing bar, never a full one.
        progress(min(0.95, 1.0 - math.exp(-elapsed_s / max(expected_s, 0.1))), f"{label}: {elapsed_s:.0f} s")

    # Here, not at the top: engine.parallel brings numba, which reading a mesh does not need.
    from ..parallel import ChildDied, ChildTimedOut, run_in_process

    progress(0.0, label)
    advice = ("repair the mesh in a mesh editor" if not made else
              f"reduce the mesh to about {made} faces in a mesh editor (decimate)") + " and open that"
    try:
        return run_in_process(_repair, (v, f, target_edge, target_faces), tick=tick, cancel=cancel,
                              timeout_s=CHILD_TIMEOUT_S, preload=[__name__, "pymeshlab"])
    except ChildDied as exc:
        raise GarmentError(
            f"repair: the {'repair and remesh' if made else 'repair'} process stopped before it finished ({exc.how}): "
            "pymeshlab crashed on this mesh, the computer ran out of memory, or the process was ended from outside. "
            "Try again; "
            f"if it happens again, {advice}."
        ) from None
    except ChildTimedOut:
        raise GarmentError(
            f"repair: {label} ran for more than {_duration(CHILD_TIMEOUT_S)} and was stopped; "
            f"{advice}."
        ) from None


def _duration(seconds: float) -> str:
    return f"{seconds / 60:.0f} minutes" if seconds >= 120 else f"{seconds:.0f} s"


def _check_arguments(f: np.ndarray, target_edge: Optional[float], target_faces: Optional[int]) -> None:
    if len(f) == 0:
        raise GarmentError("repair: the mesh has no faces; there is nothing to repair.")
    if target_edge is not None and not (np.isfinite(target_edge) and target_edge > 0):
        raise GarmentError(f"repair: target edge length {target_edge!r} must be a positive length in metres.")
    if target_faces is not None and int(target_faces) < 4:
        raise GarmentError(f"repair: target face count {target_faces!r} must be at least 4.")


def _faces_made(v: np.ndarray, f: np.ndarray, target_edge: Optional[float], target_faces: Optional[int]) -> int:
    """About how many faces the remesh makes (0: no remesh), for choosing where to run it
    and for the progress estimate."""
    if target_edge is None:
        return 0 if target_faces is None else int(target_faces)
    p = v[f]
    area = 0.5 * np.linalg.norm(np.cross(p[:, 1] - p[:, 0], p[:, 2] - p[:, 0]), axis=1).sum()
    return int(round(4.0 * area / (math.sqrt(3.0) * float(target_edge) ** 2)))


def _repair(v: np.ndarray, f: np.ndarray, target_edge: Optional[float],
            target_faces: Optional[int]) -> Tuple[np.ndarray, np.ndarray]:
    """repair_mesh's work, here or in its child process: v (n, 3) float64, f (m, 3) int32."""
    import pymeshlab  # heavy: only when repairing

    _check_arguments(f, target_edge, target_faces)
    # Splitting the vertices of a non-manifold edge frees a fin as its own stray piece,
    # which is then dropped, leaving the sheet whole; when that leaves several real pieces
    # (two sheets crossing), removing faces on the edge instead keeps one piece.
    ms = None
    for method in ("Split Vertices", "Remove Faces"):
        ms = _cleaned(pymeshlab, v, f, method)
        m = ms.current_mesh()
        if topology.face_components(m.face_matrix(), m.vertex_number())[0] == 1:
            break
    if target_edge is None and target_faces is not None:
        m = ms.current_mesh()
        pv, pf = m.vertex_matrix(), m.face_matrix()
        p = pv[pf]
        area = 0.5 * np.linalg.norm(np.cross(p[:, 1] - p[:, 0], p[:, 2] - p[:, 0]), axis=1).sum()
        target_edge = edge_for_face_count(area, target_faces)
    if target_edge is not None:
        ms.meshing_isotropic_explicit_remeshing(
            iterations=REMESH_ITERATIONS,
            targetlen=pymeshlab.PureValue(float(target_edge)),
            # Keep the surface where it was: the garment's shape is the input.
            checksurfdist=True,
            maxsurfdist=pymeshlab.PureValue(float(target_edge) * 0.5),
        )
        ms.meshing_remove_unreferenced_vertices()
    m = ms.current_mesh()
    out_v = np.asarray(m.vertex_matrix(), dtype=np.float64)
    out_f = np.asarray(m.face_matrix(), dtype=np.int64)
    _verify(out_v, out_f)
    return out_v, out_f


def _cleaned(pymeshlab, v: np.ndarray, f: np.ndarray, non_manifold_edge_method: str):
    """A MeshSet holding the mesh with duplicates, null faces, non-manifold spots and
    stray pieces removed."""
    ms = pymeshlab.MeshSet()
    ms.add_mesh(pymeshlab.Mesh(vertex_matrix=v, face_matrix=f))
    ms.meshing_remove_duplicate_vertices()
    ms.meshing_remove_duplicate_faces()
    ms.meshing_remove_null_faces()
    ms.meshing_remove_unreferenced_vertices()
    # Edges first: splitting vertices at a pinch cannot fix an edge with three faces.
    ms.meshing_repair_non_manifold_edges(method=non_manifold_edge_method)
    ms.meshing_repair_non_manifold_vertices(vertdispratio=0)
    ms.meshing_remove_unreferenced_vertices()
    n_faces = ms.current_mesh().face_number()
    if n_faces == 0:
        raise GarmentError("repair: no faces are left after removing the broken ones.")
    # Stray pieces by faces or by area, and closed pieces (an avatar) beside an open one
    # (topology.extra_piece_faces): pymeshlab's own filter counts faces only, and keeps a
    # finely tessellated button.
    m = ms.current_mesh()
    mv, mf = m.vertex_matrix(), m.face_matrix()
    stray = topology.extra_piece_faces(mv, mf)
    if stray.any():
        ms = pymeshlab.MeshSet()
        ms.add_mesh(pymeshlab.Mesh(vertex_matrix=mv, face_matrix=mf[~stray]))
        ms.meshing_remove_unreferenced_vertices()
    return ms


def _verify(v: np.ndarray, f: np.ndarray) -> None:
    if len(f) == 0:
        raise GarmentError("repair: no faces are left; the mesh is too broken to repair automatically.")
    t = topology.analyse(f, len(v))
    if t.n_components != 1:
        raise GarmentError(
            f"repair: the result has {t.n_components} separate pieces; the method needs one connected "
            "garment. Join the pieces in a mesh editor, or open one piece on its own."
        )
    if t.non_manifold_edges or t.non_manifold_vertices:
        raise GarmentError(
            f"repair: {t.non_manifold_edges} non-manifold edges and {t.non_manifold_vertices} non-manifold "
            "vertices remain; fix them in a mesh editor."
        )
