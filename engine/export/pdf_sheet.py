"""The copy-shop file: every piece on one large page (A0, or a plotter roll of a given
width with the length needed), with the scale check and a title."""

from __future__ import annotations

from typing import List, Tuple

from reportlab.lib.units import mm as MM_PT
from reportlab.pdfgen.canvas import Canvas

from ..errors import ReconfigError
from ..model import Design
from .furniture import SQUARE_BOX, scale_check
from .layout import Layout, shelf_layout
from .options import PAPERS_MM, ExportOptions, ExportResult
from .pdf_draw import PageMap, draw_items
from .pieces import PieceDrawing, piece_drawings
from .scene import Item, Text

ROLLS_MM = {"roll610": 610.0, "roll914": 914.0, "roll1067": 1067.0}
SHEET_MARGIN = 15.0


def plan_sheet(drawings: List[PieceDrawing], options: ExportOptions) -> Tuple[Layout, Tuple[float, float], str]:
    """(layout, page size mm, sheet name): A0 portrait when everything fits, else the
    narrowest roll that takes the widest piece, as long as needed."""
    room_for_check = SQUARE_BOX[0] + 15.0
    choices = [options.sheet] if options.sheet != "auto" else ["a0", "roll914", "roll1067"]
    for name in choices:
        if name == "a0":
            w, h = PAPERS_MM["a0"]
        elif name in ROLLS_MM:
            w, h = ROLLS_MM[name], None
        else:
            raise ReconfigError(f"sheet '{name}': use a0, roll610, roll914, roll1067 or auto.")
        lay = shelf_layout(drawings, w - 2 * SHEET_MARGIN - room_for_check)
        if lay.width > w - 2 * SHEET_MARGIN - room_for_check + 1e-6:
            continue
        need_h = max(lay.height, SQUARE_BOX[1] + 30) + 2 * SHEET_MARGIN + 20.0
        if h is None:
            return lay, (w, need_h), name
        if need_h <= h:
            return lay, (w, h), name
    raise ReconfigError("the pieces do not fit the chosen sheet: choose a wider roll (--sheet roll1067).")


def draw_sheet(c: Canvas, lay: Layout, size: Tuple[float, float], title: str, options: ExportOptions) -> None:
    """One page of ``size`` mm with the layout at its lower-left, the check at its right."""
    w, h = size
    c.setPageSize((w * MM_PT, h * MM_PT))
    pm = PageMap(origin=(0.0, 0.0), offset=(SHEET_MARGIN, SHEET_MARGIN), sx=options.scale_x, sy=options.scale_y)
    items: List[Item] = lay.items()
    x_check = lay.width + 15.0
    items += scale_check(x_check, 0.0, ["scale check", f"sheet {w:.0f} x {h:.0f} mm"])
    items.append(Text((0.0, h - 2 * SHEET_MARGIN - 6), title, 8.0, "text", "start", bold=True))
    draw_items(c, items, pm)
    c.showPage()


def export_pdf_sheet(design: Design, path: str, options: ExportOptions) -> ExportResult:
    drawings = piece_drawings(design, options)
    lay, size, name = plan_sheet(drawings, options)
    c = Canvas(str(path), pageCompression=0)
    title = (options.title or f"{design.garment_a.name} / {design.garment_b.name}") + \
        f" - {len(drawings)} pieces - print at 100%, actual size"
    draw_sheet(c, lay, size, title, options)
    c.save()
    return ExportResult("pdf-sheet", [str(path)], pages=1, page_size_mm=size, details={"sheet": name})
