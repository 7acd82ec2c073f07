"""The shared panels in 2D: each panel, the outlines of its segment in A and in B as
placed on it, its label and grainline. Drag a corner to edit a panel.

Scene units are millimetres with y pointing down (Qt); panel coordinates are metres
with v up (the grainline), hence :func:`to_scene`.
"""

from __future__ import annotations

from typing import Dict, List, Optional

import numpy as np
from PySide6.QtCore import QPointF, Qt, Signal
from PySide6.QtGui import QBrush, QColor, QPainter, QPainterPath, QPen, QPolygonF
from PySide6.QtWidgets import (QGraphicsEllipseItem, QGraphicsItem, QGraphicsPathItem, QGraphicsPolygonItem,
                               QGraphicsScene, QGraphicsSimpleTextItem, QGraphicsView, QMenu, QWidget)

from engine.model import Design, Panel, Placement

from . import colors, scene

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


class PanelItem(QGraphicsPathItem):
    """One panel at an offset in the scene, with its outlines, label and grainline."""

    def __init__(self, canvas: "PanelCanvas", design: Design, panel: Panel, row: int, editable: bool):
        super().__init__()
        self.panel = panel
        pts = to_scene(panel.corners)
        self.body = QGraphicsPolygonItem(_polygon(pts), self)
        self.body.setBrush(QBrush(QColor(colors.PANEL_FILL)))
        edge = colors.hex_color(colors.categorical(row)) if row >= 0 else "#555555"
        self.body.setPen(QPen(QColor(edge), 2.5))
        self.body.setZValue(0)
        for side, placement, seg_id, color in (("A", panel.placement_a, panel.seg_a, colors.SIDE_A),
                                               ("B", panel.placement_b, panel.seg_b, colors.SIDE_B)):
            segs = scene.segments(design, side)
            if 0 <= seg_id < len(segs):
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
        self.body.setToolTip(f"Panel {panel.label}: segment A{panel.seg_a} of A, B{panel.seg_b} of B"
                             + (", corners edited by hand" if panel.edited else "")
                             + f"\ngap A {panel.gap_a:.4f} m², B {panel.gap_b:.4f} m²; "
                             f"excess A {panel.excess_a:.4f} m², B {panel.excess_b:.4f} m²")
        label.setFlag(QGraphicsItem.GraphicsItemFlag.ItemIgnoresTransformations)
        label.setPos(QPointF(lo[0], hi[1] + 8))
        label.setZValue(3)
        self.handles: List[CornerHandle] = []
        if editable:
            self.handles = [CornerHandle(canvas, self, i, QPointF(*p)) for i, p in enumerate(pts)]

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
    """Signals: corners_edited(panel_id, corners (k, 2) metres)."""

    corners_edited = Signal(int, object)
    refit_requested = Signal(int)

    def __init__(self, parent: Optional[QWidget] = None):
        super().__init__(parent)
        self.setScene(QGraphicsScene(self))
        self.setRenderHint(QPainter.RenderHint.Antialiasing)
        self.setDragMode(QGraphicsView.DragMode.ScrollHandDrag)  # drag the background to pan
        self.setTransformationAnchor(QGraphicsView.ViewportAnchor.AnchorUnderMouse)
        self.setBackgroundBrush(QBrush(QColor("#fbfbf8")))
        self.items_by_panel: Dict[int, PanelItem] = {}
        self.editable = True
        self._empty_text = None
        self.show_design(None, [])

    def show_design(self, design: Optional[Design], table: List[scene.Row], editable: bool = True) -> None:
        s = self.scene()
        s.clear()
        self.items_by_panel = {}
        self.editable = editable
        if design is None or not design.panels:
            text = s.addSimpleText("No panels yet: run Fit panels.")
            text.setBrush(QBrush(QColor("#777777")))
            self.resetTransform()  # a message, not geometry: show it at its own size
            self.centerOn(text)
            return
        by_row = scene.panel_rows(design, table)
        items = []
        for panel, row in zip(design.panels, by_row):
            item = PanelItem(self, design, panel, int(row), editable)
            s.addItem(item)
            self.items_by_panel[panel.id] = item
            items.append(item)
        self._arrange(items)
        self.fit_all()

    @staticmethod
    def _arrange(items: List["PanelItem"]) -> None:
        """Lay the panels out in rows (about twice as many columns as rows, to suit a
        wide dock), each row as tall as its tallest panel."""
        # Tallest first, so panels of a size share a row and small ones are not dwarfed.
        items = sorted(items, key=lambda it: -it.childrenBoundingRect().height())
        cols = max(1, int(np.ceil(np.sqrt(2 * len(items)))))
        y = 0.0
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

    def corner_released(self, item: PanelItem) -> None:
        self.corners_edited.emit(item.panel.id, item.corners())

    def fit_all(self) -> None:
        rect = self.scene().itemsBoundingRect()
        if rect.isValid() and not rect.isEmpty():
            self.fitInView(rect.adjusted(-20, -20, 20, 20), Qt.AspectRatioMode.KeepAspectRatio)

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

    def wheelEvent(self, event):
        factor = 1.2 if event.angleDelta().y() > 0 else 1 / 1.2
        self.scale(factor, factor)

    def keyPressEvent(self, event):
        if event.key() == Qt.Key.Key_F:
            self.fit_all()
        elif event.key() in (Qt.Key.Key_Plus, Qt.Key.Key_Equal):
            self.scale(1.2, 1.2)
        elif event.key() == Qt.Key.Key_Minus:
            self.scale(1 / 1.2, 1 / 1.2)
        else:
            super().keyPressEvent(event)
