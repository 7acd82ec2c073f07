"""The shared panels in 2D: each panel, garment A's and garment B's sewing lines on it
(engine.assembly.sewing.lines; the regions' outlines as placed when the design has no assembly
plans yet), its label and grainline. Hovering a seam's stretch shows its two lengths and
lights up the panel it is sewn to. Drag a corner to edit a panel.

Scene units are millimetres with y pointing down (Qt); panel coordinates are metres
with v up (the grainline), hence :func:`to_scene`.
"""

from __future__ import annotations

from typing import Dict, List, Optional

import numpy as np
from PySide6.QtCore import QPointF, QRectF, Qt, Signal
from PySide6.QtGui import QBrush, QColor, QPainter, QPainterPath, QPen, QPolygonF
from PySide6.QtWidgets import (QGraphicsEllipseItem, QGraphicsItem, QGraphicsPathItem, QGraphicsPolygonItem,
                               QGraphicsScene, QGraphicsSimpleTextItem, QGraphicsView, QMenu, QWidget)

from engine.model import Design, Panel, Placement

from . import colors, scene
from . import units as units_module

MM = 1000.0  # scene units per metre
GAP_MM = 80.0  # space between panels
HANDLE_PX = 9  # corner handles keep this size on screen whatever the zoom


def to_scene(uv: np.ndarray) -> np.ndarray:
    uv = np.asarray(uv, dtype=float).reshape(-1, 2)
    return np.column_stack([uv[:, 0] * MM, -uv[:, 1] * MM])


def from_scene(xy: np.ndarray) -> np.ndarray:
    xy = np.asarray(xy, dtype=float).reshape(-1, 2)
    return np.column_stack([xy[:, 0] / MM, -xy[:, 1] / MM])


def outline_on_panel(placement: Placement, polygon: np.ndarray) -> np.ndarray:
    """A segment's flattened outline (segment coordinates) in panel coordinates:
    the placement maps panel -> segment, so apply its inverse."""
    inv = np.linalg.inv(placement.matrix())
    pts = np.asarray(polygon, dtype=float)
    return pts @ inv[:2, :2].T + inv[:2, 2]


def _polygon(points: np.ndarray) -> QPolygonF:
    return QPolygonF([QPointF(float(x), float(y)) for x, y in points])


def panel_fill(row: int) -> QColor:
    """The panel's match colour, light enough that the sewing lines read over it (the
    views draw the match in this colour at full strength)."""
    if row < 0:
        return QColor(colors.PANEL_FILL)
    c = QColor(colors.hex_color(colors.categorical(row)))
    c.setAlpha(110)
    return c


def panel_summary(design: Design, panel: Panel, units) -> str:
    """What hovering a panel tells: its area, how it covers each garment's region, and the
    seams sewn to it in each garment, in the window's units."""
    from shapely.geometry import Polygon

    lines = [f"Panel {panel.label}: region A{panel.seg_a} of garment A, B{panel.seg_b} of garment B"
             + (" (corners edited by hand)" if panel.edited else ""),
             f"area {units.area_text(Polygon(panel.corners).area)}"]
    for side, gap, excess in (("A", panel.gap_a, panel.excess_a), ("B", panel.gap_b, panel.excess_b)):
        lines.append(f"garment {side}: region left uncovered {units.area_text(gap)}, "
                     f"panel beyond the region {units.area_text(excess)}")
    labels = {p.id: p.label for p in design.panels}
    for side in ("A", "B"):
        plan = design.assembly.get(side)
        if plan is None:
            continue
        seams = []
        for seam in plan.seams:
            for st, other in ((seam.first, seam.second), (seam.second, seam.first)):
                if st.panel == panel.id:
                    seams.append(f"{seam.label} to panel {labels.get(other.panel, other.panel)}")
        lines.append(f"seams in {side}: " + (", ".join(seams) if seams else "none"))
    return "\n".join(lines)


def nice_length(metres: float) -> float:
    """The largest 1, 2 or 5 times a power of ten not above ``metres``."""
    if metres <= 0:
        return 0.0
    e = 10 ** np.floor(np.log10(metres))
    for k in (5, 2, 1):
        if k * e <= metres:
            return float(k * e)
    return float(e)


class CornerHandle(QGraphicsEllipseItem):
    """A draggable panel corner. Reports the move when the mouse is released."""

    def __init__(self, canvas: "PanelCanvas", panel_item: "PanelItem", index: int, pos: QPointF):
        r = HANDLE_PX / 2
        super().__init__(-r, -r, 2 * r, 2 * r, panel_item)
        self.canvas, self.panel_item, self.index = canvas, panel_item, index
        self.setPos(pos)
        self.setBrush(QBrush(QColor("#ffffff")))
        self.setPen(QPen(QColor("#333333"), 1.5))
        self.setFlag(QGraphicsItem.GraphicsItemFlag.ItemIsMovable)
        self.setFlag(QGraphicsItem.GraphicsItemFlag.ItemIgnoresTransformations)
        self.setFlag(QGraphicsItem.GraphicsItemFlag.ItemSendsGeometryChanges)
        self.setCursor(Qt.CursorShape.SizeAllCursor)
        self.setZValue(10)
        self.setToolTip(f"Panel {panel_item.panel.label}, corner {index}: drag to edit")
        self._moved = False

    def itemChange(self, change, value):
        if change == QGraphicsItem.GraphicsItemChange.ItemPositionHasChanged:
            self._moved = True
            self.panel_item.update_outline()
        return super().itemChange(change, value)

    def mouseReleaseEvent(self, event):
        super().mouseReleaseEvent(event)
        if self._moved:
            self._moved = False
            self.canvas.corner_released(self.panel_item)


def stretch_points(points: np.ndarray, start: float, length: float, step: float = 0.005) -> np.ndarray:
    """(n, 2) scene points along a closed line (metres, panel coordinates) from arc
    length ``start`` for ``length``."""
    from engine.geometry.polyline import points_at

    n = max(2, int(np.ceil(length / step)) + 1)
    return to_scene(points_at(np.asarray(points, float), start + np.linspace(0.0, 1.0, n) * length))


class SeamItem(QGraphicsPathItem):
    """A seam's stretch on one panel: invisible until hovered, then drawn bold, with the
    panel it is sewn to lit up on the canvas."""

    def __init__(self, panel_item: "PanelItem", side: str, label: str, other: int, pts: np.ndarray):
        path = QPainterPath(QPointF(*pts[0]))
        for x, y in pts[1:]:
            path.lineTo(QPointF(float(x), float(y)))
        super().__init__(path, panel_item)
        self.panel_item, self.side, self.label, self.other = panel_item, side, label, other
        self.colour = colors.SIDE_A if side == "A" else colors.SIDE_B
        self._pen(False)
        self.setAcceptHoverEvents(True)
        self.setZValue(4)
        self.setData(0, f"seam_{label}")

    def _pen(self, on: bool) -> None:
        c = QColor(self.colour)
        c.setAlpha(255 if on else 1)  # nearly transparent: hoverable, not seen
        pen = QPen(c, 6.0 if on else 8.0)
        pen.setCosmetic(True)
        self.setPen(pen)

    def shape(self):
        from PySide6.QtGui import QPainterPathStroker

        stroker = QPainterPathStroker()
        stroker.setWidth(max(6.0, 8.0 / max(self.panel_item.canvas.transform().m11(), 1e-6)))
        return stroker.createStroke(self.path())

    def hoverEnterEvent(self, event):
        self._pen(True)
        self.panel_item.canvas.seam_hovered.emit(self.side, self.label, self.panel_item.panel.id, self.other)
        super().hoverEnterEvent(event)

    def hoverLeaveEvent(self, event):
        self._pen(False)
        self.panel_item.canvas.seam_hovered.emit(self.side, "", self.panel_item.panel.id, self.other)
        super().hoverLeaveEvent(event)


class PanelItem(QGraphicsPathItem):
    """One panel at an offset in the scene, with its outlines, label and grainline."""

    def __init__(self, canvas: "PanelCanvas", design: Design, panel: Panel, row: int, editable: bool):
        super().__init__()
        self.panel = panel
        pts = to_scene(panel.corners)
        self.body = QGraphicsPolygonItem(_polygon(pts), self)
        self.row = row
        self.body.setBrush(QBrush(panel_fill(row)))
        edge = colors.hex_color(colors.categorical(row)) if row >= 0 else "#555555"
        self.body.setPen(QPen(QColor(edge), 2.5))
        self.body.setZValue(0)
        self.canvas = canvas
        for side, placement, seg_id, color in (("A", panel.placement_a, panel.seg_a, colors.SIDE_A),
                                               ("B", panel.placement_b, panel.seg_b, colors.SIDE_B)):
            segs = scene.segments(design, side)
            plan = design.assembly.get(side)
            line = plan.line(panel.id) if plan is not None else None
            if line is not None:
                self._sewing_line(design, side, line, color)
            elif 0 <= seg_id < len(segs):
                outline = to_scene(outline_on_panel(placement, segs[seg_id].flattening.polygon))
                item = QGraphicsPolygonItem(_polygon(outline), self)
                pen = QPen(QColor(color), 1.5, Qt.PenStyle.DashLine)
                pen.setCosmetic(True)
                item.setPen(pen)
                item.setZValue(1)
                item.setData(0, f"outline_{side}")
        # Grainline: a vertical arrow through the panel's centre (v is the grain).
        lo, hi = pts.min(axis=0), pts.max(axis=0)
        cx, h = (lo[0] + hi[0]) / 2, hi[1] - lo[1]
        y0, y1 = hi[1] - 0.2 * h, lo[1] + 0.2 * h
        path = QPainterPath(QPointF(cx, y0))
        path.lineTo(QPointF(cx, y1))
        a = max(min(h * 0.06, 30.0), 6.0)
        path.moveTo(QPointF(cx - a / 2, y1 + a))
        path.lineTo(QPointF(cx, y1))
        path.lineTo(QPointF(cx + a / 2, y1 + a))
        grain = QGraphicsPathItem(path, self)
        pen = QPen(QColor("#444444"), 1.2)
        pen.setCosmetic(True)
        grain.setPen(pen)
        grain.setZValue(2)
        # Short on the canvas (labels keep their size when zoomed out); the rest in the tooltip.
        label = QGraphicsSimpleTextItem(panel.label + ("*" if panel.edited else ""), self)
        self.body.setToolTip(panel_summary(design, panel, canvas.units))
        label.setFlag(QGraphicsItem.GraphicsItemFlag.ItemIgnoresTransformations)
        label.setPos(QPointF(lo[0], hi[1] + 8))
        label.setZValue(3)
        self.handles: List[CornerHandle] = []
        if editable:
            self.handles = [CornerHandle(canvas, self, i, QPointF(*p)) for i, p in enumerate(pts)]

    def _sewing_line(self, design: Design, side: str, line, color: str) -> None:
        """Garment ``side``'s sewing line (A dashed, B dotted, as printed) and one hover
        item per seam stretch on it."""
        pts = to_scene(line.points)
        item = QGraphicsPolygonItem(_polygon(pts), self)
        pen = QPen(QColor(color), 1.5, Qt.PenStyle.DashLine if side == "A" else Qt.PenStyle.DotLine)
        pen.setCosmetic(True)
        item.setPen(pen)
        item.setZValue(1)
        item.setData(0, f"sewing_{side}")
        labels = {p.id: p.label for p in design.panels}
        for seam in design.assembly[side].seams:
            for st, other, mine, theirs in ((seam.first, seam.second, seam.length_first, seam.length_second),
                                            (seam.second, seam.first, seam.length_second, seam.length_first)):
                if st.panel != self.panel.id:
                    continue
                stretch = SeamItem(self, side, seam.label, other.panel, stretch_points(line.points, st.start, mine))
                stretch.setToolTip(
                    f"Seam {seam.label} of garment {side}: sewn to panel {labels.get(other.panel, other.panel)}\n"
                    f"this side {mine * 100:.1f} cm, the other {theirs * 100:.1f} cm "
                    f"({seam.mismatch * 100:.1f}% to ease)"
                    + (f"\nthe fabric stops {seam.gap * 100:.1f} cm short of the seam line"
                       if seam.gap > 0.005 else ""))

    def update_outline(self) -> None:
        self.body.setPolygon(QPolygonF([h.pos() for h in self.handles]))

    def corners(self) -> np.ndarray:
        """(k, 2) metres: the corners as they are now on the canvas."""
        return from_scene(np.array([[h.pos().x(), h.pos().y()] for h in self.handles]))

    def set_highlight(self, on: bool) -> None:
        pen = self.body.pen()
        pen.setWidthF(5.0 if on else 2.5)
        self.body.setPen(pen)


class PanelCanvas(QGraphicsView):
    """Signals: corners_edited(panel_id, corners (k, 2) metres); panel_clicked(panel id);
    seam_hovered(garment, seam label ("" on leaving), panel id, the panel it is sewn to).

    Each panel keeps its place on the canvas while its pair of regions (seg_a, seg_b)
    survives edits and re-solves; new pairs go below. A legend (what A, B and the fill
    mean) and a scale bar stay in the view's lower corners whatever the zoom."""

    corners_edited = Signal(int, object)
    refit_requested = Signal(int)
    panel_clicked = Signal(int)  # a click (no drag) on a panel: its id
    # (garment, seam label or "" when the pointer left it, this panel id, the other panel id)
    seam_hovered = Signal(str, str, int, int)

    def __init__(self, parent: Optional[QWidget] = None):
        super().__init__(parent)
        self.setScene(QGraphicsScene(self))
        self.setRenderHint(QPainter.RenderHint.Antialiasing)
        self.setDragMode(QGraphicsView.DragMode.ScrollHandDrag)  # drag the background to pan
        self.setTransformationAnchor(QGraphicsView.ViewportAnchor.AnchorUnderMouse)
        self.setBackgroundBrush(QBrush(QColor("#fbfbf8")))
        # the legend and scale bar are painted over the scene: repaint whole frames so
        # scrolling never drags a stale copy of them along
        self.setViewportUpdateMode(QGraphicsView.ViewportUpdateMode.FullViewportUpdate)
        self.setAlignment(Qt.AlignmentFlag.AlignHCenter | Qt.AlignmentFlag.AlignTop)
        self.items_by_panel: Dict[int, PanelItem] = {}
        self.editable = True
        self._empty_text = None
        self.units = units_module.get(units_module.DEFAULT)
        self.names = ("A", "B")
        # (seg_a, seg_b) -> scene position of that pair's panel, and the garments they
        # belong to (other garments: everything is laid out afresh)
        self._places: Dict[tuple, QPointF] = {}
        self._places_for = None
        self._press = None
        self.seam_hovered.connect(self._light_partner)
        self.show_design(None, [])

    def _light_partner(self, side: str, label: str, panel_id: int, other: int) -> None:
        """While a seam is hovered, the two panels it joins are drawn bold."""
        for pid in (panel_id, other):
            item = self.items_by_panel.get(pid)
            if item is not None:
                item.set_highlight(bool(label))

    def show_design(self, design: Optional[Design], table: List[scene.Row], editable: bool = True) -> None:
        s = self.scene()
        s.clear()
        self.items_by_panel = {}
        self.editable = editable
        if design is None or not design.panels:
            self.setSceneRect(QRectF())  # back to the items' extent
            self.setAlignment(Qt.AlignmentFlag.AlignCenter)  # the message in the middle
            text = s.addSimpleText("No panels yet: run Fit panels.")
            text.setBrush(QBrush(QColor("#777777")))
            self.resetTransform()  # a message, not geometry: show it at its own size
            self.centerOn(text)
            return
        self.setAlignment(Qt.AlignmentFlag.AlignHCenter | Qt.AlignmentFlag.AlignTop)
        by_row = scene.panel_rows(design, table)
        self.names = (design.garment_a.name or "A", design.garment_b.name or "B")
        items = []
        for panel, row in zip(design.panels, by_row):
            item = PanelItem(self, design, panel, int(row), editable)
            s.addItem(item)
            self.items_by_panel[panel.id] = item
            items.append(item)
        self._place(design, items)
        self.fit_all()

    def _place(self, design: Design, items: List["PanelItem"]) -> None:
        """Panels whose pair was shown before go back to their place (unless the panel
        grew into a neighbour); the others are laid out in rows below."""
        owner = (id(design.garment_a), id(design.garment_b))
        if owner != self._places_for:
            self._places, self._places_for = {}, owner
        kept, new = [], []
        taken = []
        for it in items:
            pos = self._places.get((it.panel.seg_a, it.panel.seg_b))
            if pos is not None:
                it.setPos(pos)
                rect = it.mapRectToScene(it.childrenBoundingRect())
                if not any(rect.intersects(o) for o in taken):
                    taken.append(rect)
                    kept.append(it)
                    continue
            new.append(it)
        top = max((r.bottom() for r in taken), default=None)
        self._arrange(new, 0.0 if top is None else top + GAP_MM * 1.5)
        for it in items:
            self._places[(it.panel.seg_a, it.panel.seg_b)] = it.pos()

    @staticmethod
    def _arrange(items: List["PanelItem"], y: float = 0.0) -> None:
        """Lay the panels out in rows from scene height ``y`` down (about twice as many
        columns as rows, to suit a wide dock), each row as tall as its tallest panel."""
        if not items:
            return
        # Tallest first, so panels of a size share a row and small ones are not dwarfed.
        items = sorted(items, key=lambda it: -it.childrenBoundingRect().height())
        cols = max(1, int(np.ceil(np.sqrt(2 * len(items)))))
        for start in range(0, len(items), cols):
            row = items[start:start + cols]
            boxes = [it.childrenBoundingRect() for it in row]
            x = 0.0
            for it, box in zip(row, boxes):
                it.setPos(x - box.left(), y - box.top())
                x += box.width() + GAP_MM
            y += max(b.height() for b in boxes) + GAP_MM * 1.5

    def highlight_row(self, design: Optional[Design], table: List[scene.Row], row: int) -> None:
        if design is None:
            return
        by_row = scene.panel_rows(design, table)
        for panel, r in zip(design.panels, by_row):
            item = self.items_by_panel.get(panel.id)
            if item is not None:
                item.set_highlight(row >= 0 and int(r) == row)

    def set_units(self, units) -> None:
        """Lengths and areas in the window's unit (hover text and the scale bar)."""
        self.units = units
        self.viewport().update()

    # -- clicks: a press and release on one panel without a drag selects its match
    def mousePressEvent(self, event):
        item = self.panel_at(event.position().toPoint())
        on_handle = isinstance(self.itemAt(event.position().toPoint()), CornerHandle)
        self._press = (event.position(), item) if (item is not None and not on_handle
                                                    and event.button() == Qt.MouseButton.LeftButton) else None
        super().mousePressEvent(event)

    def mouseReleaseEvent(self, event):
        super().mouseReleaseEvent(event)
        press, self._press = self._press, None
        if press is None or event.button() != Qt.MouseButton.LeftButton:
            return
        moved = (event.position() - press[0]).manhattanLength()
        if moved <= 4 and self.panel_at(event.position().toPoint()) is press[1]:
            self.panel_clicked.emit(press[1].panel.id)

    # -- legend and scale bar, drawn over the scene in view pixels
    def scale_bar(self) -> tuple:
        """(length in metres, length in pixels, its text) of the scale bar at this zoom:
        a round length about a sixth of the view wide."""
        px_per_m = self.transform().m11() * MM
        if px_per_m <= 0 or not self.items_by_panel:
            return 0.0, 0.0, ""
        want = self.units.to_metres(nice_length(self.units.length(self.viewport().width() / 6 / px_per_m)))
        text = f"{self.units.length(want):g} {self.units.name}"
        return want, want * px_per_m, text

    LEGEND_PX = 8  # margin of the legend and the scale bar from the view's edges

    def legend_rows(self) -> List[tuple]:
        """(pen colour or None for the fill swatch, pen style, text) of each legend entry."""
        return [(colors.SIDE_A, Qt.PenStyle.DashLine, f"A: {self.names[0]}"),
                (colors.SIDE_B, Qt.PenStyle.DotLine, f"B: {self.names[1]}"),
                (None, None, "fill: match colour")]

    def legend_height(self) -> int:
        return self.fontMetrics().height() + 8

    def drawForeground(self, painter: QPainter, rect) -> None:
        if not self.items_by_panel:
            return
        painter.save()
        painter.resetTransform()  # view pixels from here on
        m = self.LEGEND_PX
        vh = self.viewport().height()
        fm = painter.fontMetrics()
        entries = self.legend_rows()
        # one line along the bottom: a sewing line sample (or a swatch) and its words
        width = sum(28 + fm.horizontalAdvance(t) + 12 for _, _, t in entries) + 4
        h = self.legend_height()
        top = vh - m - h
        painter.setPen(QPen(QColor("#bbbbbb"), 1))
        painter.setBrush(QBrush(QColor(255, 255, 255, 225)))
        painter.drawRect(m, top, width, h)
        x = m + 6
        y = top + h / 2
        for colour, style, text in entries:
            if colour is None:
                edge = QColor(colors.hex_color(colors.categorical(0)))
                painter.setPen(QPen(edge, 1.5))
                painter.setBrush(QBrush(panel_fill(0)))
                painter.drawRect(x, int(y - 5), 20, 10)
            else:
                painter.setPen(QPen(QColor(colour), 2, style))
                painter.drawLine(x, int(y), x + 20, int(y))
            painter.setPen(QPen(QColor("#222222")))
            painter.drawText(x + 26, int(y + fm.ascent() / 2 - 1), text)
            x += 28 + fm.horizontalAdvance(text) + 12
        metres, px, text = self.scale_bar()
        if px > 0:
            x1 = self.viewport().width() - m - 4
            x0 = x1 - px
            y = vh - m - 6
            painter.setPen(QPen(QColor("#222222"), 2))
            painter.drawLine(int(round(x0)), y, int(round(x1)), y)
            painter.drawLine(int(round(x0)), y - 5, int(round(x0)), y + 1)
            painter.drawLine(int(round(x1)), y - 5, int(round(x1)), y + 1)
            painter.drawText(int(round((x0 + x1) / 2 - fm.horizontalAdvance(text) / 2)), y - 6, text)
        painter.restore()

    def scrollContentsBy(self, dx: int, dy: int) -> None:
        super().scrollContentsBy(dx, dy)
        self.viewport().update()  # the overlay is fixed to the view, not to the scene

    def corner_released(self, item: PanelItem) -> None:
        self.corners_edited.emit(item.panel.id, item.corners())

    def fit_all(self) -> None:
        rect = self.scene().itemsBoundingRect()
        if rect.isValid() and not rect.isEmpty():
            self.fitInView(rect.adjusted(-20, -20, 20, 20), Qt.AspectRatioMode.KeepAspectRatio)
            if self.items_by_panel:
                # room below the panels for the legend and the scale bar, so they cover
                # none; the panel labels keep their pixel size, so their height is added
                # in pixels too (twice: the second fit starts from the first's zoom)
                below = self.legend_height() + 2 * self.LEGEND_PX + self.fontMetrics().height() + 4
                for _ in range(2):
                    k = max(self.transform().m11(), 1e-9)
                    room = rect.adjusted(-20, -20, 20, 20 + below / k)
                    # the scene is the panels and that room; top-aligned, so when the
                    # width sets the zoom the spare height is below, where the legend is
                    self.setSceneRect(room)
                    self.fitInView(room, Qt.AspectRatioMode.KeepAspectRatio)

    def panel_at(self, pos) -> Optional[PanelItem]:
        item = self.itemAt(pos)
        while item is not None and not isinstance(item, PanelItem):
            item = item.parentItem()
        return item

    def contextMenuEvent(self, event):
        item = self.panel_at(event.pos())
        if item is None or not self.editable:
            return
        menu = QMenu(self)
        act = menu.addAction(f"Refit panel {item.panel.label} (undo the hand edits)")
        act.setEnabled(item.panel.edited)
        act.triggered.connect(lambda: self.refit_requested.emit(item.panel.id))
        menu.exec(event.globalPos())
        menu.deleteLater()  # a child of the canvas: one per right-click otherwise

    def wheelEvent(self, event):
        factor = 1.2 if event.angleDelta().y() > 0 else 1 / 1.2
        self.scale(factor, factor)
        self.viewport().update()

    def keyPressEvent(self, event):
        if event.key() == Qt.Key.Key_F:
            self.fit_all()
        elif event.key() in (Qt.Key.Key_Plus, Qt.Key.Key_Equal):
            self.scale(1.2, 1.2)
        elif event.key() == Qt.Key.Key_Minus:
            self.scale(1 / 1.2, 1 / 1.2)
        else:
            super().keyPressEvent(event)
