"""Printing the tiled template through the system's print dialog, at 100 % scale.

:func:`plan_print` (engine only, no Qt: run it in a worker) lays the pieces out and cuts
the layout into pages exactly as the tiled PDF does (engine.export's ``plan_pages``),
and lists what each page carries: the pieces' lines and labels, glue strips, trim lines,
alignment triangles and the 10 cm / 4 in scale check. :func:`paint_pages` (GUI thread)
paints them with a QPainter on a QPrinter in full-page mode, in the printer's own device
pixels per millimetre, so that 10 cm on the layout is 10 cm on paper (times the
printer correction factors, as in the PDF).
"""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass
from typing import List, Optional, Tuple

import numpy as np

from engine.export.options import ExportOptions
from engine.model import Design


@dataclass
class PrintPage:
    number: int
    row: int
    col: int
    rect_mm: Tuple[float, float, float, float]  # the layout part shown: x0, y0, x1, y1
    items: list  # scene items (engine.export.scene) in layout mm, in drawing order


@dataclass
class PrintPlan:
    paper_mm: Tuple[float, float]  # (width, height) as the paper lies
    options: ExportOptions
    pages: List[PrintPage]
    rows: int
    cols: int
    pieces: List[np.ndarray]  # cut polygons (n, 2) in layout mm, for previews
    labels: List[Tuple[str, Tuple[float, float]]]  # piece label and where to write it
    tiles: List[Tuple[int, int, Tuple[float, float, float, float], Optional[int]]]  # row, col, rect, number


def plan_layout(design: Design, options: ExportOptions):
    """(layout, tile grid) of the tiled print, as the tiled PDF lays them out."""
    from engine.export.pdf_tiled import plan_pages
    from engine.export.pieces import piece_drawings

    options.validate()
    drawings = piece_drawings(design, options)
    if not drawings:
        from engine.errors import SettingsError

        raise SettingsError("the design has no panels to print: fit the panels first")
    return plan_pages(drawings, options)


def page_items(grid, t, items, total: int, lay=None, check_ref: Optional[str] = None) -> Tuple[list, list]:
    """(under, over) furniture of printed tile ``t``, exactly as on the PDF's pages."""
    from engine.export.pdf_tiled import page_items as engine_page_items

    return engine_page_items(grid, t, items, total, lay, check_ref)


def scale_page(options: ExportOptions, pages: List[int], total: int) -> PrintPage:
    """The scale check page (number 0) for the pattern pages without room for it, in
    the layout millimetres paint_pages maps to paper: its text at the paper's top left,
    the squares in the middle of the sheet, corrected like the pattern pages."""
    from engine.export.furniture import SQUARE_BOX
    from engine.export.pdf_tiled import scale_page_items
    from engine.export.scene import transform, translation

    W, H = options.paper_size_mm()
    m, sx, sy = options.margin_mm, options.scale_x, options.scale_y
    text, block = scale_page_items(options, pages, total)
    # paint_pages draws layout (x, y) at paper ((x - 0) * sx + m, (y - 0) * sy + m)
    text = [dataclasses.replace(t, pos=((t.pos[0] - m) / sx, (t.pos[1] - m) / sy)) for t in text]
    bx = ((W - SQUARE_BOX[0] * sx) / 2 - m) / sx
    by = ((H - SQUARE_BOX[1] * sy) / 2 - m) / sy
    items = text + transform(block, translation(bx, by))
    return PrintPage(0, -1, -1, (0.0, 0.0, (W - 2 * m) / sx, (H - 2 * m) / sy), items)


def plan_print(design: Design, options: ExportOptions, with_items: bool = True) -> PrintPlan:
    """Everything needed to print (or preview) the tiled template. Engine work: call it
    in a worker. ``with_items=False`` skips the page furniture (enough for a preview)."""
    from engine.export.pdf_draw import visible

    from engine.export.pdf_tiled import pages_without_room

    lay, grid = plan_layout(design, options)
    items = lay.items() if with_items else []
    total = len(grid.printed)
    pages = []
    if with_items:
        # as in the PDF: pages whose pattern leaves no room for the scale check point to
        # a scale check page of its own, printed first
        crowded = pages_without_room(grid, items, lay)
        if crowded:
            pages.append(scale_page(options, crowded, total))
        for t in grid.printed:
            under, over = page_items(grid, t, items, total, lay, "the first printed sheet" if crowded else None)
            pages.append(PrintPage(t.number, t.row, t.col, (t.x0, t.y0, t.x1, t.y1),
                                   under + visible(items, t.x0, t.y0, t.x1, t.y1) + over))
    from shapely.geometry import Polygon
    from shapely.ops import polylabel

    labels = []
    for p in lay.pieces:
        shape = Polygon(p.cut_polygon()).buffer(0)  # the label inside the piece, however concave
        shape = max(getattr(shape, "geoms", [shape]), key=lambda g: g.area)
        at = polylabel(shape, tolerance=2.0)
        labels.append((p.drawing.label, (float(at.x), float(at.y))))
    return PrintPlan(paper_mm=options.paper_size_mm(), options=options, pages=pages, rows=grid.rows,
                     cols=grid.cols, pieces=[p.cut_polygon() for p in lay.pieces], labels=labels,
                     tiles=[(t.row, t.col, (t.x0, t.y0, t.x1, t.y1), t.number) for t in grid.tiles])


def options_for_printer(options: ExportOptions, paper_mm: Tuple[float, float]) -> ExportOptions:
    """The options with the paper the print dialog chose (width x height as it lies)."""
    w, h = paper_mm
    return dataclasses.replace(options, paper=f"{w:.2f}x{h:.2f}", landscape=False)


def setup_printer(printer, options: ExportOptions) -> None:
    """Paper and orientation of ``options`` on ``printer``; full page, no margins (the
    template keeps its own margins), so the painter's origin is the paper's corner."""
    from PySide6.QtCore import QMarginsF, QSizeF
    from PySide6.QtGui import QPageLayout, QPageSize

    ids = {"a4": QPageSize.PageSizeId.A4, "letter": QPageSize.PageSizeId.Letter,
           "a3": QPageSize.PageSizeId.A3, "a0": QPageSize.PageSizeId.A0}
    w, h = options.paper_size_mm()
    key = options.paper.strip().lower()
    size = (QPageSize(ids[key]) if key in ids else
            QPageSize(QSizeF(min(w, h), max(w, h)), QPageSize.Unit.Millimeter, "Custom",
                      QPageSize.SizeMatchPolicy.ExactMatch))
    orientation = QPageLayout.Orientation.Landscape if w > h else QPageLayout.Orientation.Portrait
    printer.setFullPage(True)
    printer.setPageLayout(QPageLayout(size, orientation, QMarginsF(0, 0, 0, 0), QPageLayout.Unit.Millimeter))


def printer_paper_mm(printer) -> Tuple[float, float]:
    from PySide6.QtPrintSupport import QPrinter

    r = printer.paperRect(QPrinter.Unit.Millimeter)
    return float(r.width()), float(r.height())


def paint_pages(printer, plan: PrintPlan, progress=None) -> int:
    """Paint every page of ``plan`` on ``printer`` (GUI thread); returns the page count."""
    from PySide6.QtCore import QPointF, QRectF, Qt
    from PySide6.QtGui import QBrush, QColor, QFont, QFontMetricsF, QPainter, QPainterPath, QPen, QPolygonF
    from PySide6.QtPrintSupport import QPrinter

    from engine.export.scene import STYLES, Fill, Line, Text

    o = plan.options
    W, H = plan.paper_mm
    paper_px = printer.paperRect(QPrinter.Unit.DevicePixel)
    k = paper_px.width() / W  # device pixels per paper millimetre
    m = o.margin_mm
    sx, sy = o.scale_x, o.scale_y

    def colour(rgb):
        return QColor.fromRgbF(*rgb)

    painter = QPainter()
    if not painter.begin(printer):
        raise RuntimeError("the printer could not be opened (is the output file writable?)")
    try:
        painter.setRenderHint(QPainter.RenderHint.Antialiasing, True)
        for i, page in enumerate(plan.pages):
            if i:
                printer.newPage()
            if progress is not None:
                progress(i, len(plan.pages))
            x0, y0, x1, y1 = page.rect_mm

            def to_px(pts):
                p = np.asarray(pts, float).reshape(-1, 2)
                X = ((p[:, 0] - x0) * sx + m) * k
                Y = (H - ((p[:, 1] - y0) * sy + m)) * k
                return QPolygonF([QPointF(float(a), float(b)) for a, b in zip(X, Y)])

            painter.save()
            clip = to_px([[x0, y0], [x1, y1]])
            painter.setClipRect(QRectF(clip[0], clip[1]).normalized())
            for it in page.items:
                st = STYLES[it.role]
                if isinstance(it, Line):
                    width = max(st.width_mm * k * (sx + sy) / 2, 1.0)
                    pen = QPen(colour(st.colour), width)
                    pen.setJoinStyle(Qt.PenJoinStyle.MiterJoin)
                    pen.setCapStyle(Qt.PenCapStyle.FlatCap)
                    if st.dash_mm:
                        pen.setDashPattern([st.dash_mm[0] * k / width, st.dash_mm[1] * k / width])
                    painter.setPen(pen)
                    painter.setBrush(Qt.BrushStyle.NoBrush)
                    poly = to_px(it.points)
                    if it.closed:
                        painter.drawPolygon(poly)
                    else:
                        painter.drawPolyline(poly)
                elif isinstance(it, Fill):
                    painter.setPen(Qt.PenStyle.NoPen)
                    painter.setBrush(QBrush(colour(st.colour)))
                    painter.drawPolygon(to_px(it.points))
                elif isinstance(it, Text):
                    at = to_px([it.pos])[0]
                    font = QFont("Helvetica")
                    font.setStyleHint(QFont.StyleHint.SansSerif)
                    font.setPixelSize(max(1, int(round(it.size_mm * k))))
                    font.setBold(it.bold)
                    width = QFontMetricsF(font).horizontalAdvance(it.text)
                    dx = -width / 2 if it.anchor == "middle" else -width if it.anchor == "end" else 0.0
                    path = QPainterPath()
                    path.addText(QPointF(dx, 0), font, it.text)
                    painter.save()
                    painter.translate(at)
                    painter.scale(sx, sy)
                    painter.setPen(Qt.PenStyle.NoPen)
                    painter.setBrush(QBrush(colour(st.colour)))
                    painter.drawPath(path)
                    painter.restore()
            painter.restore()
            # the page's name in the top margin, as on the PDF's pages
            font = QFont("Helvetica")
            font.setPixelSize(max(1, int(round(2.5 * k))))
            painter.setFont(font)
            painter.setPen(QColor(77, 77, 77))
            total = sum(1 for p in plan.pages if p.number > 0)
            painter.drawText(QPointF(m * k, (m - 3) * k),
                             "scale check page" if page.number == 0 else
                             f"page {page.number} of {total} - row {page.row + 1}, column {page.col + 1}")
    finally:
        painter.end()
    return len(plan.pages)
