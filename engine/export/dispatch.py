"""``export_design(design, fmt, path, options)``: one entry point for every format."""

from __future__ import annotations

import os
import tempfile
from typing import Callable, Dict, Optional

from ..errors import ReconfigError
from ..model import Design
from ..progress import CancelFlag, ProgressFn, SubProgress, check, no_progress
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


def _guide(d, p, o):
    from .guide_pdf import export_guide
    return export_guide(d, p, o)


def _marker(d, p, o, progress=None, cancel=None):
    from .marker import export_marker
    return export_marker(d, p, o, progress, cancel)


FORMATS: Dict[str, Callable[[Design, str, ExportOptions], ExportResult]] = {
    "pdf-tiled": _tiled, "pdf-sheet": _sheet, "svg": _svg, "dxf": _dxf,
    "assembly": _assembly, "marker": _marker, "guide": _guide,
}
# formats that take long enough to report progress and watch cancel themselves
LONG_FORMATS = {"marker"}


def export_design(design: Design, fmt: str, path: str | os.PathLike, options: Optional[ExportOptions] = None,
                  progress: Optional[ProgressFn] = None, cancel: Optional[CancelFlag] = None) -> ExportResult:
    """Write ``design`` as ``fmt`` (one of :data:`FORMATS`) to ``path``.

    Single-file formats are written to a temporary file in the same folder and renamed,
    so a failed or cancelled export never leaves half a pattern where a good one was.
    The marker writes ``path`` and its sibling (.pdf and .svg) directly.
    """
    options = options or ExportOptions()
    report = progress or no_progress
    if fmt not in FORMATS:
        raise ReconfigError(f"export format '{fmt}': use one of {', '.join(FORMATS)}.")
    options.validate()
    path = str(path)
    folder = os.path.dirname(os.path.abspath(path))
    if not os.path.isdir(folder):
        raise ReconfigError(f"cannot write {path}: the folder {folder} does not exist.")
    check(cancel)
    report(0.0, f"exporting {fmt}")
    target = path
    if fmt != "marker":
        fd, target = tempfile.mkstemp(prefix=".export-", suffix=os.path.splitext(path)[1], dir=folder)
        os.close(fd)
    try:
        if fmt in LONG_FORMATS:
            result = FORMATS[fmt](design, target, options, progress=SubProgress(report, 0.0, 0.99), cancel=cancel)
        else:
            result = FORMATS[fmt](design, target, options)
        check(cancel)
        if target != path:
            umask = os.umask(0)  # mkstemp made it private (0600); an export is a document
            os.umask(umask)
            os.chmod(target, 0o666 & ~umask)
            os.replace(target, path)
            result.paths = [path if p == target else p for p in result.paths]
    except PermissionError:
        raise ReconfigError(f"cannot write {path}: permission denied.") from None
    finally:
        if target != path and os.path.exists(target):
            os.unlink(target)
    report(1.0, f"wrote {', '.join(result.paths)}")
    return result
