"""Garment import and validation: reading mesh files, units, checks, repair and areas.

Public API:
- :func:`load_garment` -> :class:`engine.model.Garment` (metres, y-up, oriented)
- :func:`inspect_mesh` -> :class:`MeshReport`
- :func:`repair_mesh`, :func:`compare_areas`, :func:`scale_to_area`
"""

from .areas import AREA_TOLERANCE, AreaComparison, compare_areas, scale_to_area
from .load import load_garment, load_garment_with_report
from .read import SUPPORTED_SUFFIXES, read_mesh, weld_vertices
from .repair import repair_mesh
from .units import UNIT_CHOICES, UNIT_SCALES, choose_units
from .validate import MeshReport, inspect_mesh

__all__ = [
    "AREA_TOLERANCE", "AreaComparison", "MeshReport", "SUPPORTED_SUFFIXES", "UNIT_CHOICES", "UNIT_SCALES",
    "choose_units", "compare_areas", "inspect_mesh", "load_garment", "load_garment_with_report", "read_mesh",
    "repair_mesh", "scale_to_area", "weld_vertices",
]
