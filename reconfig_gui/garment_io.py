"""Reading a garment file for the application.

Uses ``engine.mesh.load_garment``, which checks the mesh and explains problems; this
module adds the checks on the window's own inputs (the path, the units menu).
"""

from __future__ import annotations

from pathlib import Path
from typing import List, Tuple

from engine.errors import GarmentError
from engine.mesh import UNIT_CHOICES
from engine.mesh.upright import UP_CHOICES
from engine.mesh import load_garment_with_report as _engine_load_garment_with_report
from engine.mesh.full import full_surface
from engine.model import Garment

UNITS = UNIT_CHOICES  # the units menu: the engine's list, "auto" first
UPS = UP_CHOICES  # the up-axis menu, likewise
FILE_FILTER = "Meshes (*.obj *.ply *.off *.stl *.glb *.gltf);;All files (*)"


def load_garment_with_warnings(path, units: str = "auto", progress=None, cancel=None,
                               up: str = "auto") -> Tuple[Garment, List[str]]:
    """``path`` read as a Garment in metres (GarmentError naming the file), with what the
    engine warns about on reading it (a units guess another unit would also fit, a repair
    done on opening, a remeshed copy), for the window's log. A mesh whose only problems repair fixes (a button, touching
    pieces, non-manifold spots) is repaired, as the engine's message on it promises.
    ``up``: the file's up axis, or "auto" (a Z-up export is turned to y up, with a warning)."""
    path = Path(path)
    if not path.is_file():
        raise GarmentError(f"{path}: no such file.")
    if units not in UNITS:
        raise GarmentError(f"unknown units {units!r}; use one of {', '.join(UNITS)}.")
    garment, report = _engine_load_garment_with_report(str(path), units=units, repair="auto", progress=progress,
                                                       cancel=cancel, up=up)
    if garment.source_faces:
        # Here in the loading worker, not on the first redraw: the views show the full mesh
        # (engine.mesh.full keeps it), and reading and mapping 120k faces takes seconds.
        if progress is not None:
            progress(1.0, f"mapping the {garment.source_faces} faces of the file to the working copy")
        full_surface(garment)
    return garment, list(report.warnings)
