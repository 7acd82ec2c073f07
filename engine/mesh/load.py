"""Loading a garment for the method: read, weld, check, optionally repair, in metres."""

from __future__ import annotations

from dataclasses import replace
from pathlib import Path
from typing import Optional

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
    repair: bool = False,
    target_edge: Optional[float] = None,
    name: Optional[str] = None,
    progress=None,
    cancel=None,
    target_faces: Optional[int] = None,
    working_faces: Optional[int] = WORKING_FACES,
) -> Garment:
    """Read a garment file into a :class:`Garment` in metres, y-up, consistently oriented.

    ``repair`` runs :func:`repair_mesh` (and remeshes when ``target_edge`` in metres or
    ``target_faces`` is given). Raises GarmentError naming the file, the problem and what
    to do when the file cannot be used.
    """
    garment, _ = load_garment_with_report(path, units, repair, target_edge, name, progress, cancel, target_faces,
                                          working_faces)
    return garment


def load_garment_with_report(
    path: str | Path,
    units: str = "auto",
    repair: bool = False,
    target_edge: Optional[float] = None,
    name: Optional[str] = None,
    progress=None,
    cancel=None,
    target_faces: Optional[int] = None,
    working_faces: Optional[int] = WORKING_FACES,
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
    checked = check_raw(raw, units)
    report = checked.report
    check(cancel)
    remesh = target_edge is not None or target_faces is not None
    source_faces = 0
    if (not repair and working_faces is not None and report.faces > working_faces and report.usable):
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
        repaired = replace(report, repaired=True, problems=[], flipped_faces=0, orientable=True,
                           warnings=[w for w in report.warnings if "units" in w or w.startswith("removed")])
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
    )
    if source_faces:
        remember(garment, checked.vertices, checked.faces)
    return garment, report
