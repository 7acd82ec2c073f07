"""The print-at-home template: the layout cut into overlapping pages of a chosen paper.

Page 1 is the cover (a map of the pages, what to print, the legend); then one page per
printed tile, each with its scale check, name ("row r, column c", "page N of M"), glue
strips, trim lines and numbered alignment triangles. Empty tiles are neither printed nor
numbered. The printer correction factors scale everything drawn, test squares included:
a printer that prints 10 cm as 10.2 cm across is fixed by scale_x = 100 / 102.
"""

from __future__ import annotations

from typing import Optional, List, Tuple

import numpy as np
from reportlab.lib.units import mm as MM_PT
from reportlab.lib.utils import simpleSplit
from reportlab.pdfgen.canvas import Canvas
from shapely.geometry import Point, box

from ..model import Design
from .bill import bill_line
from .furniture import (SQUARE_BOX, alignment_triangle, free_spot_ink, glue_strip, legend, page_name,
                        scale_check, trim_line)
from .layout import GAP_MM, Layout, shelf_layout
from .options import ExportOptions, ExportResult
from .pdf_draw import PageMap, clip_rect, draw_items, visible
from .pieces import PieceDrawing, piece_drawings, seam_allowance_mm
from .scene import Fill, Item, Line, Text
from .tiling import TileGrid, joins_of, tile_grid


def printable_mm(options: ExportOptions) -> Tuple[float, float]:
    """The part of the page one tile shows, in layout mm (divided by the corrections so
    that, once scaled, it fills the paper inside the margins)."""
    w, h = options.paper_size_mm()
    return (w - 2 * options.margin_mm) / options.scale_x, (h - 2 * options.margin_mm) / options.scale_y


def plan_pages(drawings: List[PieceDrawing], options: ExportOptions) -> Tuple[Layout, TileGrid]:
    """The layout and page grid with the fewest printed pages: rows as wide as 1..6 page
    columns are tried, fewest pages first, then least paper area."""
    from .marker import ORDERS, nest

    pw, ph = printable_mm(options)
    ov = options.overlap_mm
    best = None
    widest = max(d.size[0] for d in drawings)
    all_in_a_row = sum(d.size[0] for d in drawings) + GAP_MM * len(drawings)
    for ncols in range(1, 7):
        row_w = ncols * (pw - ov) + ov - 2.0
        if row_w < widest:
            continue
        # rows of pieces (easy to read) and a packed layout (fewer pages); pieces upright
        candidates = [shelf_layout(drawings, row_w)]
        for order in ORDERS:
            packed = nest(drawings, row_w, GAP_MM, allow_mirror=False, allow_turn=False, order_by=order)
            candidates.append(Layout(packed.pieces, max(p.x + p.drawing.size[0] for p in packed.pieces), packed.length))
        for kind, lay in enumerate(candidates):
            grid = tile_grid(lay.width, lay.height, pw, ph, ov, lay.ink(4.0))
            key = (len(grid.printed), grid.rows * grid.cols, kind, ncols)
            if best is None or key < best[0]:
                best = (key, lay, grid)
        if row_w > all_in_a_row:  # wider rows cannot change the layout
            break
    if best is None:  # a piece wider than six pages: one column of rows per piece
        lay = shelf_layout(drawings, widest)
        return lay, tile_grid(lay.width, lay.height, pw, ph, ov, lay.ink(4.0))
    return best[1], best[2]


def _continued_labels(t, grid: TileGrid, lay: Layout, avoid) -> List[Item]:
    """The piece's name on every page that shows a good part of it but not its label, so
    no loose page is a mystery while the tailor puts them together."""
    from shapely.geometry import Polygon

    out: List[Item] = []
    core = grid.core(t)
    ink = None  # the page's pattern ink, computed when a label needs it
    for p in lay.pieces:
        sew = Polygon(p.drawing.sewing @ p.matrix()[:2, :2].T + p.matrix()[:2, 2])
        label_at = [it.pos for it in p.items() if isinstance(it, Text) and it.text == p.drawing.label and it.bold]
        if label_at and box(t.x0, t.y0, t.x1, t.y1).buffer(-15).contains(Point(label_at[0])):
            continue
        part = sew.intersection(core).difference(avoid).buffer(-20.0)
        if part.is_empty or part.area < 2000.0:
            continue
        biggest = max(getattr(part, "geoms", [part]), key=lambda g: g.area)
        if ink is None:
            ink = _ink_shape(visible(lay.items(), t.x0, t.y0, t.x1, t.y1))
        at = _clear_point(biggest, ink, p.drawing.label)
        if at is None:  # no blank spot: the page's name in the margin still says where it is
            continue
        out.append(Text(at, f"{p.drawing.label}", 10.0, "edge", "middle", bold=True))
        out.append(Text((at[0], at[1] - 5.0), f"piece {p.drawing.label}, continued", 3.5, "edge", "middle"))
    return out


def _ink_shape(items: List[Item]):
    """The pattern's ink on a page as one shapely shape: lines grown by 1.5 mm, fills,
    and text boxes (Helvetica estimate), so labels added later can keep clear of it."""
    from shapely.geometry import LineString, Polygon
    from shapely.ops import unary_union

    from .scene import text_width_mm

    parts = []
    for it in items:
        if isinstance(it, Text):
            w = text_width_mm(it.text, it.size_mm) * (1.1 if it.bold else 1.0)
            a = it.pos[0] - (w / 2 if it.anchor == "middle" else w if it.anchor == "end" else 0.0)
            parts.append(box(a - 1, it.pos[1] - 1.5, a + w + 1, it.pos[1] + it.size_mm + 1))
        elif isinstance(it, Fill):
            parts.append(Polygon(it.points).buffer(1.0))
        else:
            pts = [tuple(q) for q in np.asarray(it.points, float)]
            if it.closed:
                pts.append(pts[0])
            if len(pts) >= 2:
                parts.append(LineString(pts).buffer(1.5))
    return unary_union(parts) if parts else None


def _clear_point(area, ink, label: str):
    """A point inside ``area`` (polylabel first, then the nearest of a 5 mm grid) where
    the two-line "continued" label crosses no ink; None when there is none."""
    from shapely.ops import polylabel

    from .scene import text_width_mm

    w = max(text_width_mm(label, 10.0) * 1.1, text_width_mm(f"piece {label}, continued", 3.5)) / 2 + 1.0

    def clear(x, y):
        return ink is None or not box(x - w, y - 7.0, x + w, y + 11.0).intersects(ink)

    c = polylabel(area, tolerance=2.0)
    if clear(c.x, c.y):
        return (c.x, c.y)
    x0, y0, x1, y1 = area.bounds
    grid = [(x, y) for x in np.arange(x0, x1 + 1e-9, 5.0) for y in np.arange(y0, y1 + 1e-9, 5.0)]
    grid.sort(key=lambda q: (q[0] - c.x) ** 2 + (q[1] - c.y) ** 2)
    for x, y in grid:
        if area.contains(Point(x, y)) and clear(x, y):
            return (float(x), float(y))
    return None


NAME_BOX = (75.0, 22.0)  # (w, h) of the page's name and the pointer to the scale check page


def _keep_out(grid: TileGrid, t) -> List:
    """The strips along the page's joins (glue strips, trim margins): furniture never goes
    there, a neighbouring page covers or cuts it away."""
    out = []
    for j, _side in joins_of(grid, t):
        lo, hi = (t.y0, t.y1) if j.kind == "v" else (t.x0, t.x1)
        if j.kind == "v":
            out.append(box(j.at - 1, lo, j.at + grid.overlap + 1, hi))
        else:
            out.append(box(lo, j.at - grid.overlap - 1, hi, j.at + 1))
    return out


def _paper(lay: Optional[Layout]) -> List[np.ndarray]:
    return [p.cut_polygon() for p in lay.pieces] if lay is not None else []


def square_spot(grid: TileGrid, t, items: List[Item], lay: Optional[Layout] = None) -> Tuple[float, float, int]:
    """(x, y, ink) of the scale-check block on page ``t``: off the pieces when the page has
    room, inside a piece's blank paper next, and ``ink`` > 0 when it would cross a line,
    a fill or a text of the pattern (then it belongs on a page of its own)."""
    region = box(t.x0 + 1, t.y0 + 1, t.x1 - 1, t.y1 - 1)
    return free_spot_ink(region, visible(items, t.x0, t.y0, t.x1, t.y1), _keep_out(grid, t), SQUARE_BOX,
                         solid=_paper(lay))


def pages_without_room(grid: TileGrid, items: List[Item], lay: Optional[Layout] = None) -> List[int]:
    """Numbers of the printed pages whose scale check cannot be placed without covering
    the pattern."""
    return [t.number for t in grid.printed if square_spot(grid, t, items, lay)[2] > 0]


def page_items(grid: TileGrid, t, items: List[Item], total: int,
               lay: Optional[Layout] = None, check_ref: Optional[str] = None) -> Tuple[List[Item], List[Item]]:
    """(items under the pieces, items over them) for printed tile ``t``: glue strips under
    the pieces; trim lines, alignment triangles, "continued" labels (when the layout
    ``lay`` is given) and the scale check over them. Also used by the application's
    Print, so printed and exported pages carry the same marks.

    A page with no room for the scale check (every spot would cover a line or a text of
    the pattern) carries, when ``check_ref`` (where the scale check page is: "PDF page
    2") is given, only its name and a pointer to that page, where no ink is; without
    ``check_ref`` the square goes where it covers least."""
    under: List[Item] = []
    over: List[Item] = []
    for j, side in joins_of(grid, t):
        lo, hi = (t.y0, t.y1) if j.kind == "v" else (t.x0, t.x1)
        if side in ("right", "bottom"):
            under += glue_strip(j.kind, j.at, lo, hi, grid.overlap, j.second.number)
        else:
            over += trim_line(j.kind, j.at, lo, hi, j.first.number)
        over += alignment_triangle(j.kind, j.at, j.mid, j.number)
    text = [f"row {t.row + 1}, column {t.col + 1}", f"page {t.number} of {total}"]
    x, y, ink = square_spot(grid, t, items, lay)
    if ink > 0 and check_ref is not None:
        region = box(t.x0 + 1, t.y0 + 1, t.x1 - 1, t.y1 - 1)
        nx, ny, name_ink = free_spot_ink(region, visible(items, t.x0, t.y0, t.x1, t.y1) + over,
                                         _keep_out(grid, t), NAME_BOX, solid=_paper(lay))
        taken = box(nx, ny, nx + NAME_BOX[0], ny + NAME_BOX[1])
        if lay is not None:
            over += _continued_labels(t, grid, lay, taken)
        if name_ink == 0:  # else the copy in the top margin names the page
            over += page_name(nx, ny, text + [f"scale check: {check_ref}"])
        return under, over
    if lay is not None:
        over += _continued_labels(t, grid, lay, box(x, y, x + SQUARE_BOX[0], y + SQUARE_BOX[1]))
    over += scale_check(x, y, text)
    return under, over


def _cover(c: Canvas, design: Design, options: ExportOptions, lay: Layout, grid: TileGrid, drawings,
           check_page: Optional[int] = None) -> None:
    W, H = options.paper_size_mm()
    m = options.margin_mm
    items: List[Item] = []
    total = len(grid.printed)
    title = options.title or f"{design.garment_a.name or 'A'} / {design.garment_b.name or 'B'}"
    items.append(Text((m, H - m - 8), f"Reconfigurable garment pattern: {title}", 7.0, "text", "start", bold=True))
    first = 2 if check_page is None else check_page + 1
    extra = "" if check_page is None else f", the scale check on PDF page {check_page}"
    lines = [
        f"{len(drawings)} pieces, {total} pattern pages on {options.paper.upper()}"
        f"{' landscape' if options.landscape else ''} (this cover{extra}"
        f" + pages 1-{total}: PDF pages {first}-{total + first - 1}).",
        "Print every page at 100% / actual size, no fit to page. Check the 10 cm square on each page"
        + (" (or on the scale check page)." if check_page else "."),
        "Skipped pages (grey on the map) are empty and are not printed.",
        "Trim each page along its dashed line, lay it over the grey glue strip of its neighbour,",
        "match the numbered triangles, and tape or glue.",
    ]
    lines += [bill_line(design)]
    # every line wrapped to the paper (the page count and the bill can run long)
    lines = [t for line in lines for t in simpleSplit(line, "Helvetica", 3.6 * MM_PT, (W - 2 * m) * MM_PT) if t]
    y = H - m - 16
    for t in lines:
        items.append(Text((m, y), t, 3.6, "text", "start"))
        y -= 5.2
    # the map: layout and page grid scaled into the free part of the cover
    # the map under the text (portrait) or in the right part of the page (landscape)
    if W > H:
        map_x0, map_top = W * 0.45, y - 4
        map_w, map_h = W - m - map_x0, map_top - m
    else:
        map_x0, map_top = m, y - 4
        map_w, map_h = W - 2 * m, map_top - (m + 72)
    gx0, gy0 = grid.tiles[0].x0, grid.tiles[-1].y0
    gw = grid.tiles[-1].x1 - gx0
    gh = grid.tiles[0].y1 - gy0
    k = min(map_w / gw, map_h / gh)
    ox, oy = map_x0 + (map_w - gw * k) / 2, map_top - gh * k
    cell_mm = min(grid.page_w - grid.overlap, grid.page_h - grid.overlap) * k  # a page on the map

    def to_map(p):
        p = np.asarray(p, float)
        return np.column_stack([(p[:, 0] - gx0) * k + ox, (p[:, 1] - gy0) * k + oy])

    def cell(t):
        # each page's own part (its core), so the map's cells do not overlap
        x0, y0, x1, y1 = grid.core(t).bounds
        return to_map([[x0, y0], [x1, y0], [x1, y1], [x0, y1]])

    for t in grid.tiles:
        if not t.printed:
            items.append(Fill(cell(t), "glue"))
    for p in lay.pieces:
        items.append(Line(to_map(p.cut_polygon()), "cut", closed=True))
        cx, cy = to_map(p.cut_polygon()).mean(axis=0)
        items.append(Text((float(cx), float(cy) - 2), p.drawing.label, 6.0, "text", "middle", bold=True))
    for t in grid.tiles:
        r = cell(t)
        items.append(Line(r, "grid", closed=True))
        label = f"p{t.number}" if t.printed else "skip"
        fs = min(4.0, 0.28 * cell_mm)
        items.append(Text((float(r[3, 0] + 0.12 * cell_mm), float(r[3, 1] - 1.2 * fs)), label, fs,
                          "flag" if t.printed else "mark", "start", bold=t.printed))
    items += legend(m, m + 32, design.garment_a.name, design.garment_b.name)
    sa = seam_allowance_mm(design, options)
    notes = [
        f"Seam allowance {sa / 10:g} cm is included in every piece.",
        "Notch labels name the seam: A = garment A, B = garment B.",
        "Edge letters (a), (b)... run counter-clockwise from corner 0;",
        "the assembly sheet says which edges to sew.",
    ]
    fx, fy = options.scale_x, options.scale_y
    if (fx, fy) != (1.0, 1.0):
        notes.append(f"Printer correction applied: x {fx:g}, y {fy:g}.")
    for i, t in enumerate(notes):
        items.append(Text((m, m + 2 + 5 * (len(notes) - 1 - i)), t, 3.5, "text", "start"))
    draw_items(c, items, PageMap(offset=(0, 0)))


def scale_page_items(options: ExportOptions, pages: List[int], total: int) -> Tuple[List[Item], List[Item]]:
    """(text in page mm, the scale check block in layout mm with its lower-left at the
    origin) of the scale check page for the pattern pages ``pages``."""
    W, H = options.paper_size_mm()
    m = options.margin_mm
    import textwrap

    listed = ", ".join(str(n) for n in pages)
    width = max(30, int((W - 2 * m) / (0.55 * 3.6)))  # characters per line at 3.6 mm
    words = (f"For pattern pages {listed} of {total}: their pattern leaves no room for the square. "
             "Print this page with the same settings and measure it.")
    text: List[Item] = [Text((m, H - m - 8), "Scale check", 7.0, "text", "start", bold=True)]
    for i, line in enumerate(textwrap.wrap(words, width)):
        text.append(Text((m, H - m - 16 - 5.2 * i), line, 3.6, "text", "start"))
    # the list can be long: it is in the text above, the block only refers to it
    return text, scale_check(0.0, 0.0, ["scale check", "for the pages listed above"])


def _scale_page(c: Canvas, options: ExportOptions, pages: List[int], total: int) -> None:
    """A page of its own with the scale check, for the pattern pages that have no room
    for it (their pattern fills every spot the square would fit)."""
    W, H = options.paper_size_mm()
    items, block = scale_page_items(options, pages, total)
    # the same scale correction as the pattern pages: the square checks the printer
    fx, fy = options.scale_x, options.scale_y
    x0 = (W / fx - SQUARE_BOX[0]) / 2
    y0 = (H / fy - SQUARE_BOX[1]) / 2
    draw_items(c, items, PageMap(offset=(0, 0)))
    draw_items(c, block, PageMap(origin=(-x0, -y0), offset=(0, 0), sx=fx, sy=fy))


def render_tiled(c: Canvas, design: Design, options: ExportOptions, drawings, lay: Layout, grid: TileGrid) -> int:
    """Draws the cover, the scale check page when some pattern page has no room for the
    square, and the pattern pages; returns the number of PDF pages."""
    W, H = options.paper_size_mm()
    c.setPageSize((W * MM_PT, H * MM_PT))
    items = lay.items()
    total = len(grid.printed)
    crowded = pages_without_room(grid, items, lay)
    check_page = 2 if crowded else None
    _cover(c, design, options, lay, grid, drawings, check_page)
    c.showPage()
    if crowded:
        c.setPageSize((W * MM_PT, H * MM_PT))
        _scale_page(c, options, crowded, total)
        c.showPage()
    for t in grid.printed:
        c.setPageSize((W * MM_PT, H * MM_PT))
        pm = PageMap(origin=(t.x0, t.y0), offset=(options.margin_mm, options.margin_mm),
                     sx=options.scale_x, sy=options.scale_y)
        under, over = page_items(grid, t, items, total, lay, f"PDF page {check_page}" if crowded else None)
        c.saveState()
        clip_rect(c, pm, t.x0, t.y0, t.x1, t.y1)
        draw_items(c, under, pm)
        draw_items(c, visible(items, t.x0, t.y0, t.x1, t.y1), pm)
        draw_items(c, over, pm)
        c.restoreState()
        # the page's name once more in the top margin, to sort a stack of pages quickly
        # (printers that cannot print there lose only this copy)
        c.setFont("Helvetica", 7)
        c.setFillColorRGB(0.3, 0.3, 0.3)
        c.drawString(options.margin_mm * MM_PT, (H - options.margin_mm + 3) * MM_PT,
                     f"page {t.number} of {total} - row {t.row + 1}, column {t.col + 1}")
        c.showPage()
    return 1 + (1 if crowded else 0) + total


def export_pdf_tiled(design: Design, path: str, options: ExportOptions) -> ExportResult:
    drawings = piece_drawings(design, options)
    lay, grid = plan_pages(drawings, options)
    c = Canvas(str(path), pageCompression=0)
    c.setTitle(options.title or "reconfig pattern")
    pages = render_tiled(c, design, options, drawings, lay, grid)
    c.save()
    crowded = pages_without_room(grid, lay.items(), lay)
    return ExportResult(
        "pdf-tiled", [str(path)], pages=pages, page_size_mm=options.paper_size_mm(),
        details={"rows": grid.rows, "cols": grid.cols, "printed": len(grid.printed),
                 "skipped": grid.rows * grid.cols - len(grid.printed),
                 "tiles": [(t.row, t.col, t.number) for t in grid.tiles],
                 "layout": lay, "grid": grid,
                 # PDF page of the scale check page (None: every page has its own square)
                 "scale_page": 2 if crowded else None, "crowded": crowded},
    )
