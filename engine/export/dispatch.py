"""``export_design(design, fmt, path, options)``: one entry point for every format."""

from __future__ import annotations

import os
from typing import Callable, Dict, Optional

from ..errors import ReconfigError
from ..model import Design
from .options import ExportOptions, ExportResult


def _tiled(d, p, o):
    from .pdf_tiled import export_pdf_tiled
    return export_pdf_tiled(d, p, o)


def _sheet(d, p, o):
    from .pdf_sheet import export_pdf_sheet
    return export_pdf_sheet(d, p, o)


def _svg(d, p, o):
    from .svg import export_svg
    return export_svg(d, p, o)


def _dxf(d, p, o):
    from .dxf import export_dxf
    return export_dxf(d, p, o)


def _assembly(d, p, o):
    from .assembly_pdf import export_assembly
    return export_assembly(d, p, o)


def _marker(d, p, o):
    from .marker import export_marker
    return export_marker(d, p, o)


FORMATS: Dict[str, Callable[[Design, str, ExportOptions], ExportResult]] = {
    "pdf-tiled": _tiled, "pdf-sheet": _sheet, "svg": _svg, "dxf": _dxf,
    "assembly": _assembly, "marker": _marker,
}


def export_design(design: Design, fmt: str, path: str | os.PathLike,
                  options: Optional[ExportOptions] = None) -> ExportResult:
    """Write ``design`` as ``fmt`` (one of :data:`FORMATS`) to ``path``."""
    options = options or ExportOptions()
    if fmt not in FORMATS:
        raise ReconfigError(f"export format '{fmt}': use one of {', '.join(FORMATS)}.")
    options.validate()
    folder = os.path.dirname(os.path.abspath(path))
    if not os.path.isdir(folder):
        raise ReconfigError(f"cannot write {path}: the folder {folder} does not exist.")
    try:
        return FORMATS[fmt](design, str(path), options)
    except PermissionError:
        raise ReconfigError(f"cannot write {path}: permission denied.") from None
