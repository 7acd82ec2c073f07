"""Reading a garment file for the application.

Uses ``engine.mesh.load_garment`` (which checks the mesh and explains problems). Until
the engine provides it, a minimal trimesh reader keeps the window usable; it does no
checking beyond "is it a non-empty triangle mesh".
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from engine.errors import GarmentError
from engine.model import Garment

from . import engine_api

UNITS = ("auto", "m", "cm", "mm", "in")
_SCALE = {"m": 1.0, "cm": 0.01, "mm": 0.001, "in": 0.0254}
FILE_FILTER = "Meshes (*.obj *.ply *.off *.stl *.glb *.gltf);;All files (*)"


def _guess_units(height: float) -> str:
    # A garment is 0.2 - 2 m tall; the same garment in cm or mm is 100x / 1000x that.
    if height > 300:
        return "mm"
    if height > 3:
        return "cm"
    return "m"


def _load_with_trimesh(path: Path, units: str) -> Garment:
    import trimesh

    try:
        mesh = trimesh.load(str(path), force="mesh", process=False)
    except Exception as exc:  # trimesh raises many types for unreadable files
        raise GarmentError(f"{path.name}: cannot read this file ({exc}).") from None
    faces = np.asarray(getattr(mesh, "faces", np.zeros((0, 3))), dtype=np.int64)
    vertices = np.asarray(getattr(mesh, "vertices", np.zeros((0, 3))), dtype=np.float64)
    if len(faces) == 0 or len(vertices) == 0:
        raise GarmentError(f"{path.name}: the file has no triangles; a garment must be a surface mesh.")
    if units == "auto":
        units = _guess_units(float(np.ptp(vertices[:, 1])))
    scale = _SCALE[units]
    return Garment(name=path.stem, vertices=vertices * scale, faces=faces,
                   source=str(path), units=units, scale=scale)


def load_garment(path, units: str = "auto") -> Garment:
    """Read ``path`` as a Garment in metres. Raises GarmentError naming the file."""
    path = Path(path)
    if not path.is_file():
        raise GarmentError(f"{path}: no such file.")
    if units not in UNITS:
        raise GarmentError(f"unknown units {units!r}; use one of {', '.join(UNITS)}.")
    fn = engine_api.function("engine.mesh", "load_garment")
    if fn is not None:
        return fn(str(path), units=units)
    return _load_with_trimesh(path, units)
