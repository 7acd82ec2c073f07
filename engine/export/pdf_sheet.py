"""The copy-shop file: every piece on one large page (A0, or a plotter roll of a given
width with the length needed), with the scale check, the legend and a title."""

from __future__ import annotations

from typing import List, Tuple

from reportlab.lib.units import mm as MM_PT
from reportlab.pdfgen.canvas import Canvas
from shapely.geometry import box

from ..errors import ReconfigError
from ..model import Design
from .furniture import SQUARE_BOX, free_spot, legend, scale_check
from .layout import GAP_MM, Layout, shelf_layout
from .marker import nest
from .options import PAPERS_MM, ExportOptions, ExportResult
from .pdf_draw import PageMap, draw_items
from .pieces import PieceDrawing, piece_drawings
from .scene import Fill, Item, Text

ROLLS_MM = {"roll610": 610.0, "roll914": 914.0, "roll1067": 1067.0}
SHEET_MARGIN = 15.0
TITLE_MM = 20.0
BLOCK = (max(SQUARE_BOX[0], 80.0), SQUARE_BOX[1] + 42.0)  # scale check with the legend above


def _layout(drawings: List[PieceDrawing], room: float) -> Layout:
    """Rows of pieces, or packed when that saves paper; pieces upright either way."""
    lay = shelf_layout(drawings, room)
    packed = nest(drawings, room, GAP_MM, allow_mirror=False, allow_turn=False)
    if packed.length < lay.height - 1.0:
        lay = Layout(packed.pieces, max(p.x + p.drawing.size[0] for p in packed.pieces), packed.length)
    return lay


def plan_sheet(drawings: List[PieceDrawing],
               options: ExportOptions) -> Tuple[Layout, Tuple[float, float], Tuple[float, float], str]:
    """(layout, page size mm, lower-left of the check block, sheet name): A0 portrait when
    everything fits, else the narrowest roll that takes the widest piece, as long as needed.
    The check block goes in free room among the pieces, else above them."""
    choices = [options.sheet] if options.sheet != "auto" else ["a0", "roll914", "roll1067"]
    for name in choices:
        if name == "a0":
            w, h = PAPERS_MM["a0"]
        elif name in ROLLS_MM:
            w, h = ROLLS_MM[name], None
        else:
            raise ReconfigError(f"sheet '{name}': use a0, roll610, roll914, roll1067 or auto.")
        room = w - 2 * SHEET_MARGIN
        if max(d.size[0] for d in drawings) > room or BLOCK[0] > room:
            continue
        lay = _layout(drawings, room)
        area = box(0, 0, room, max(lay.height, BLOCK[1]))
        # outside every piece: on one big sheet the check is cut away, not kept with a piece
        solid = [Fill(p.cut_polygon(), "cut") for p in lay.pieces]
        x, y = free_spot(area, lay.items() + solid, [], BLOCK, res=4.0)
        if box(x, y, x + BLOCK[0], y + BLOCK[1]).intersects(lay.ink(2.0)):
            x, y = 0.0, lay.height + 10.0  # no room among the pieces: above them
        used = max(lay.height, y + BLOCK[1])
        need_h = used + 2 * SHEET_MARGIN + TITLE_MM
        if h is None:
            return lay, (w, need_h), (x, y), name
        if need_h <= h:
            return lay, (w, h), (x, y), name
    raise ReconfigError(
        f"the pieces do not fit on {' or '.join(choices)}: choose a wider or longer sheet "
        "(--sheet roll914 or roll1067)."
    )


def draw_sheet(c: Canvas, lay: Layout, size: Tuple[float, float], at: Tuple[float, float], title: str,
               options: ExportOptions, names: Tuple[str, str] = ("", "")) -> None:
    """One page of ``size`` mm with the layout under the title, at the left, and the check
    block at ``at`` (layout coordinates). On a sheet taller than the layout (A0) the free
    room is left at the bottom, where the copy shop can cut it off, not between the title
    and the pieces."""
    w, h = size
    c.setPageSize((w * MM_PT, h * MM_PT))
    used = max(lay.height, at[1] + BLOCK[1])
    lift = max(0.0, h - 2 * SHEET_MARGIN - TITLE_MM - used)
    pm = PageMap(origin=(0.0, 0.0), offset=(SHEET_MARGIN, SHEET_MARGIN + lift), sx=options.scale_x,
                 sy=options.scale_y)
    items: List[Item] = lay.items()
    x, y = at
    items += scale_check(x, y, ["scale check", f"sheet {w:.0f} x {h:.0f} mm"])
    items += legend(x, y + SQUARE_BOX[1] + 4.0, *names)
    items.append(Text((0.0, h - 2 * SHEET_MARGIN - 8 - lift), title, 8.0, "text", "start", bold=True))
    draw_items(c, items, pm)
    c.showPage()


def export_pdf_sheet(design: Design, path: str, options: ExportOptions) -> ExportResult:
    drawings = piece_drawings(design, options)
    lay, size, at, name = plan_sheet(drawings, options)
    c = Canvas(str(path), pageCompression=0)
    title = (options.title or f"{design.garment_a.name} / {design.garment_b.name}") + \
        f" - {len(drawings)} pieces - print at 100%, actual size"
    draw_sheet(c, lay, size, at, title, options, (design.garment_a.name, design.garment_b.name))
    c.save()
    return ExportResult("pdf-sheet", [str(path)], pages=1, page_size_mm=size, details={"sheet": name, "layout": lay})
