"""Loading a garment for the method: read, weld, check, optionally repair, in metres."""

from __future__ import annotations

from dataclasses import replace
from pathlib import Path
from typing import Optional

import numpy as np

from ..errors import GarmentError
from ..model import Garment
from ..progress import SubProgress, check, no_progress
from .full import file_digest, remember
from .orient import orient_faces
from .read import read_mesh
from .repair import repair_mesh
from .validate import WORKING_FACES, MeshReport, check_raw, check_surface


def load_garment(
    path: str | Path,
    units: str = "auto",
    repair: bool | str = False,
    target_edge: Optional[float] = None,
    name: Optional[str] = None,
    progress=None,
    cancel=None,
    target_faces: Optional[int] = None,
    working_faces: Optional[int] = WORKING_FACES,
    up: str = "auto",
) -> Garment:
    """Read a garment file into a :class:`Garment` in metres, y-up, consistently oriented.

    ``up``: the file's up axis ("y", "z", "x"), or "auto": guessed from the garment's
    openings (engine.mesh.upright), so a Z-up export is turned to y up with a warning.

    ``repair`` runs :func:`repair_mesh` (and remeshes when ``target_edge`` in metres or
    ``target_faces`` is given); ``"auto"`` runs it only when the mesh as read is unusable
    for problems repair fixes (MeshReport.repairable), as the front ends open garments:
    a shirt with a button, or one cut into touching pieces, opens with a warning saying
    what repair did instead of a refusal the user could only act on in another program.
    Raises GarmentError naming the file, the problem and what to do when the file cannot
    be used.
    """
    garment, _ = load_garment_with_report(path, units, repair, target_edge, name, progress, cancel, target_faces,
                                          working_faces, up)
    return garment


def load_garment_with_report(
    path: str | Path,
    units: str = "auto",
    repair: bool | str = False,
    target_edge: Optional[float] = None,
    name: Optional[str] = None,
    progress=None,
    cancel=None,
    target_faces: Optional[int] = None,
    working_faces: Optional[int] = WORKING_FACES,
    up: str = "auto",
) -> tuple[Garment, MeshReport]:
    """As :func:`load_garment`, also returning the report (warnings) of what was loaded.

    A usable mesh with more than ``working_faces`` faces (None: no limit) is remeshed to
    about that many, as repair would with ``target_faces``; Garment.source_faces keeps
    the file's count (and its size and digest) so the window and the measures can read the
    full mesh again and carry the results back to it (engine.mesh.full)."""
    progress = progress or no_progress
    progress(0.0, f"reading {Path(path).name}")
    raw = read_mesh(path)
    check(cancel)
    progress(0.3, "welding and checking")
    checked = check_raw(raw, units, up)
    report = checked.report
    check(cancel)
    remesh = target_edge is not None or target_faces is not None
    source_faces = 0
    auto = repair == "auto"
    if auto:
        repair = report.repairable
        if repair:
            progress(0.33, "repairing the mesh")
    if (working_faces is not None and report.faces > working_faces and not remesh
            and ((not repair and report.usable) or (auto and repair))):
        progress(0.35, f"{report.faces} faces: remeshing a working copy of about {working_faces}")
        repair, target_faces, remesh, source_faces = True, int(working_faces), True, report.faces
    elif remesh and not repair:
        raise GarmentError(
            f"{raw.path}: a target edge length or face count only applies when repairing; "
            "load it with repair to remesh it."
        )
    # Problems repair cannot touch: stop before spending time on it.
    closed = not report.boundary_loops and not report.non_manifold_edges
    fatal = bool(report.non_finite_vertices) or report.faces == 0 or report.units == "?" or closed
    if repair and not fatal:
        progress(0.4, "repairing" + (" and remeshing" if remesh else ""))
        try:
            v, f = repair_mesh(checked.vertices, checked.faces, target_edge=target_edge, target_faces=target_faces,
                               progress=SubProgress(progress, 0.4, 0.9), cancel=cancel)
        except GarmentError as exc:
            raise GarmentError(f"{raw.path}: {exc}") from None
        check(cancel)
        progress(0.9, "checking the repaired mesh")
        # What was read stays (counts, units, removed faces); the surface is checked anew.
        repaired = replace(report, repaired=True, problems=[], fixable={}, flipped_faces=0, orientable=True,
                           warnings=[w for w in report.warnings if "units" in w or w.startswith("removed")])
        if auto:
            # what was wrong (each fixable problem's first clause); what repair did follows
            wrong = "; it ".join(report.fixable.values())
            repaired.warnings.insert(0, f"repaired when opened: as read, it {wrong}.")
        if source_faces:
            repaired.warnings.append(
                f"{source_faces} faces: more than the method needs, so it works on a copy remeshed to {len(f)} "
                f"faces ({len(v)} vertices), the surface kept within half an edge length of the file's; its "
                "results are carried back to the file's faces for the views, the reconstruction error and the areas."
            )
        else:
            repaired.warnings.append(
                f"repair{' and remeshing' if remesh else ''} changed {report.vertices} vertices / {report.faces} "
                f"faces to {len(v)} / {len(f)}."
            )
        stray = _stray_pieces(checked.vertices, checked.faces)
        if stray:
            repaired.warnings.append(stray)
            if repaired.file_pieces is not None:  # the pieces left that touched along edges, if any
                repaired.file_pieces = max(1, repaired.file_pieces - (report.components - 1))
        check_surface(repaired, v, f)
        repaired.working_faces = len(f) if source_faces else 0
        o = orient_faces(v, f)
        repaired.flipped_faces, repaired.orientable = o.flipped, o.orientable
        if not o.orientable:
            repaired.problems.append("cannot be oriented consistently (it is a Moebius-like surface); "
                                     "fix it in a mesh editor.")
        report, vertices, faces = repaired, v, o.faces
    else:
        vertices, faces = checked.vertices, checked.faces
    if not report.usable:
        raise GarmentError(report.error_message())
    digest, size = "", 0
    if source_faces:  # the full mesh is read again for display and measures (engine.mesh.full)
        digest, size = file_digest(raw.path), Path(raw.path).stat().st_size
    progress(1.0, "loaded")
    garment = Garment(
        name=name or Path(raw.path).stem,
        vertices=vertices,
        faces=faces,
        source=str(raw.path),
        units=report.units,
        scale=report.scale,
        source_faces=source_faces,
        source_digest=digest,
        source_size=size,
        up=report.up,
    )
    if source_faces:
        remember(garment, checked.vertices, checked.faces)
    return garment, report


def _stray_pieces(vertices, faces) -> str:
    """What repair removes as extra pieces of (n, 3) vertices and (m, 3) faces (stray and
    closed ones, topology.extra_piece_faces), as a warning ("" when none), so that no part
    of the file goes without a word."""
    from .topology import closed_piece_faces, extra_piece_faces, face_components, stray_piece_faces

    extra = extra_piece_faces(vertices, faces)
    if not extra.any():
        return ""
    p = vertices[faces]
    area = 0.5 * np.linalg.norm(np.cross(p[:, 1] - p[:, 0], p[:, 2] - p[:, 0]), axis=1)
    closed = extra & closed_piece_faces(faces, len(vertices)) & ~stray_piece_faces(vertices, faces)
    said = []
    for mask, what in ((extra & ~closed, "small separate piece"), (closed, "closed piece")):
        if mask.any():
            n = face_components(faces[mask], len(vertices))[0]
            share = 100 * area[mask].sum() / max(area.sum(), 1e-300)
            said.append(f"{n} {what}{'s' if n > 1 else ''} ({int(mask.sum())} faces, {share:.2g}% of the area)")
    what = ["export debris or trims such as buttons"] if (extra & ~closed).any() else []
    what += ["a body or avatar exported with the garment, or a closed trim"] if closed.any() else []
    return "removed " + " and ".join(said) + f" ({'; '.join(what)}), keeping the garment itself."
