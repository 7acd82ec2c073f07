"""File > Export templates: formats, paper and print options, a preview of the pages,
and printing through the system's print dialog at 100 % scale.

The preview and the print plan are engine work (piece drawings, layout, page grid): the
dialog runs them in its own TaskRunner (the window's runner is idle while the modal
dialog is up) and draws the result on the GUI thread.
"""

from __future__ import annotations

import traceback
from pathlib import Path
from typing import Dict, List, Optional, Tuple

from PySide6.QtCore import QPointF, QRectF, Qt, QTimer, Signal
from PySide6.QtGui import QBrush, QColor, QFont, QPainter, QPen, QPolygonF
from PySide6.QtWidgets import (QCheckBox, QComboBox, QDialog, QDialogButtonBox, QDoubleSpinBox, QFileDialog,
                               QFormLayout, QGraphicsScene, QGraphicsView, QGroupBox, QHBoxLayout, QLabel,
                               QLineEdit, QPushButton, QVBoxLayout, QWidget)

from engine.errors import ReconfigError
from engine.export import ExportOptions
from engine.settings import SCHEMA

from .error_dialog import show_error
from .workers import TaskRunner

# File name ending of each engine export format.
SUFFIX = {"pdf-tiled": "-tiled.pdf", "pdf-sheet": "-sheet.pdf", "svg": ".svg", "dxf": ".dxf",
          "assembly": "-assembly.pdf", "marker": "-marker.pdf", "guide": "-guide.pdf"}
LABELS = {"pdf-tiled": "PDF, tiled on home-printer pages", "pdf-sheet": "PDF, one large sheet",
          "svg": "SVG", "dxf": "DXF (AAMA layers)", "assembly": "Assembly instructions (PDF)",
          "marker": "Fabric marker (PDF)", "guide": "Reconfiguration guide, A to B and back (PDF)"}
PAPERS = ("a4", "letter", "a3", "a0")
PAPER_TITLES = {"a4": "A4 (210 × 297 mm)", "letter": "Letter (8.5 × 11 in)", "a3": "A3 (297 × 420 mm)",
                "a0": "A0 (841 × 1189 mm)", "custom": "Custom…"}
PREVIEW_DELAY_MS = 250


def output_paths(folder: str, name: str, formats: List[str]) -> Dict[str, str]:
    return {f: str(Path(folder) / f"{name}{SUFFIX.get(f, '.' + f)}") for f in formats}


def _spin(lo: float, hi: float, value: float, step: float, decimals: int, suffix: str, name: str) -> QDoubleSpinBox:
    s = QDoubleSpinBox()
    s.setObjectName(name)
    s.setRange(lo, hi)
    s.setDecimals(decimals)
    s.setSingleStep(step)
    s.setValue(value)
    s.setSuffix(suffix)
    s.setKeyboardTracking(False)
    return s


class PagePreview(QGraphicsView):
    """The pieces' cut lines and the page grid over them, at a small scale (1 scene unit = 1 mm)."""

    def __init__(self, parent: Optional[QWidget] = None):
        super().__init__(parent)
        self.setObjectName("pagePreview")
        self.setScene(QGraphicsScene(self))
        self.setRenderHint(QPainter.RenderHint.Antialiasing)
        self.setMinimumSize(420, 320)
        self.setBackgroundBrush(QColor("#f3f3f3"))
        self.page_rects: List[QRectF] = []
        self.piece_count = 0

    def show_plan(self, plan) -> None:
        sc = self.scene()
        sc.clear()
        self.page_rects = []
        flip = lambda x, y: QPointF(x, -y)  # noqa: E731 - layout y is up, the scene's down
        for row, col, (x0, y0, x1, y1), number in plan.tiles:
            rect = QRectF(flip(x0, y1), flip(x1, y0))
            if number is None:
                pen = QPen(QColor("#b0b0b0"), 0, Qt.PenStyle.DashLine)
                sc.addRect(rect, pen, QBrush(Qt.BrushStyle.NoBrush)).setZValue(1)
            else:
                pen = QPen(QColor("#2e86ab"), 0)
                pen.setCosmetic(True)
                # over the pieces: the designer sees where the joins cut them
                sc.addRect(rect, pen, QBrush(QColor(46, 134, 171, 30))).setZValue(1)
                label = sc.addSimpleText(str(number))
                label.setZValue(2)
                label.setFont(QFont("Sans", 28))
                label.setBrush(QColor("#2e86ab"))
                label.setPos(rect.topLeft() + QPointF(6, 4))
                self.page_rects.append(rect)
        self.piece_count = len(plan.pieces)
        for poly, (label, at) in zip(plan.pieces, plan.labels):
            pen = QPen(QColor("black"), 0)
            pen.setCosmetic(True)
            sc.addPolygon(QPolygonF([flip(x, y) for x, y in poly]), pen, QBrush(QColor("#f4e9d8")))
            t = sc.addSimpleText(label)
            t.setFont(QFont("Sans", 18, QFont.Weight.Bold))
            t.setPos(flip(*at) - QPointF(t.boundingRect().width() / 2, t.boundingRect().height() / 2))
        self.fit()

    def show_message(self, text: str) -> None:
        sc = self.scene()
        sc.clear()
        self.page_rects = []
        self.piece_count = 0
        t = sc.addSimpleText(text)
        t.setBrush(QColor("#8a1c1c"))
        self.fit()

    def fit(self) -> None:
        r = self.scene().itemsBoundingRect()
        if not r.isEmpty():
            self.fitInView(r.adjusted(-20, -20, 20, 20), Qt.AspectRatioMode.KeepAspectRatio)

    def resizeEvent(self, event) -> None:
        super().resizeEvent(event)
        self.fit()


class ExportDialog(QDialog):
    """Signals: preview_ready(plan) after each preview; printed(pages) after a print."""

    preview_ready = Signal(object)
    printed = Signal(int)

    def __init__(self, formats, folder: str = "", parent: Optional[QWidget] = None, design=None, units=None):
        super().__init__(parent)
        self.setObjectName("exportDialog")
        self.setWindowTitle("Export templates")
        self.design = design
        self.runner = TaskRunner(self)
        self.plan = None
        self._pending = False
        self._pending_print = None
        self.last_error = ""
        self.checks: Dict[str, QCheckBox] = {}
        seam = SCHEMA["seam_allowance"]
        seam_m = float(getattr(getattr(design, "settings", None), "seam_allowance", seam.default) or 0.0)
        # The seam allowance and the fabric width in the window's length unit (the settings
        # show the same seam allowance); paper sizes and margins stay in mm, as printers say.
        from . import units as units_module

        self.units = u = units or units_module.get(units_module.DEFAULT)
        fine = {"cm": 2, "mm": 1, "in": 3}.get(u.name, 2)

        # formats
        fmt_box = QGroupBox("Formats")
        box = QVBoxLayout(fmt_box)
        for f in formats:
            c = QCheckBox(LABELS.get(f, f))
            c.setObjectName(f"format_{f}")
            c.setChecked(f in ("pdf-tiled", "svg", "assembly"))
            self.checks[f] = c
            box.addWidget(c)

        # paper and print
        form = QFormLayout()
        self.paper = QComboBox()
        self.paper.setObjectName("paper")
        for key in PAPERS + ("custom",):
            self.paper.addItem(PAPER_TITLES[key], key)
        self.custom_w = _spin(100, 5000, 600, 10, 0, " mm", "customWidth")
        self.custom_h = _spin(100, 5000, 900, 10, 0, " mm", "customHeight")
        custom = QHBoxLayout()
        custom.addWidget(self.custom_w)
        custom.addWidget(QLabel("×"))
        custom.addWidget(self.custom_h)
        self.orientation = QComboBox()
        self.orientation.setObjectName("orientation")
        self.orientation.addItems(["Portrait", "Landscape"])
        self.margin = _spin(0, 50, 10, 1, 1, " mm", "margin")
        self.overlap = _spin(0, 30, 10, 1, 1, " mm", "overlap")
        self.seam = _spin(u.length(seam.range[0]), u.length(seam.range[1]), u.length(seam_m), u.length(seam.increment),
                          fine, f" {u.name}", "seamAllowance")
        self.fabric_width = _spin(u.length(0.2), u.length(3.0), u.length(1.5), u.length(0.05), max(fine - 2, 0),
                                  f" {u.name}", "fabricWidth")
        self.marker_seconds = _spin(0, 600, 20, 5, 0, " s", "markerSeconds")
        self.marker_seconds.setToolTip("How long the marker's nester (sparrow) may search for a shorter lay; "
                                       "0 s: the instant bottom-left fill")
        self.scale_x = _spin(0.8, 1.2, 1.0, 0.001, 3, "", "scaleX")
        self.scale_y = _spin(0.8, 1.2, 1.0, 0.001, 3, "", "scaleY")
        for s in (self.scale_x, self.scale_y):
            s.setToolTip("Printer correction: print once, measure the 10 cm square, enter 100 / measured mm")
        scales = QHBoxLayout()
        scales.addWidget(QLabel("across"))
        scales.addWidget(self.scale_x)
        scales.addWidget(QLabel("down"))
        scales.addWidget(self.scale_y)
        form.addRow("Paper", self.paper)
        form.addRow("Custom size", custom)
        form.addRow("Orientation", self.orientation)
        form.addRow("Margins", self.margin)
        form.addRow("Glue overlap", self.overlap)
        form.addRow("Seam allowance", self.seam)
        form.addRow("Fabric width (marker)", self.fabric_width)
        form.addRow("Nesting time (marker)", self.marker_seconds)
        form.addRow("Printer correction", scales)
        self.folder = QLineEdit(folder or str(Path.home()))
        browse = QPushButton("Browse…")
        browse.clicked.connect(self._browse)
        row = QHBoxLayout()
        row.addWidget(self.folder, 1)
        row.addWidget(browse)
        form.addRow("Folder", row)
        self.error_label = QLabel()
        self.error_label.setObjectName("optionsError")
        self.error_label.setStyleSheet("color: #a00000;")
        self.error_label.setWordWrap(True)

        left = QVBoxLayout()
        left.addWidget(fmt_box)
        left.addLayout(form)
        left.addWidget(self.error_label)
        left.addStretch(1)

        # preview
        self.preview = PagePreview()
        self.summary = QLabel("Preview: …")
        self.summary.setObjectName("previewSummary")
        self.summary.setWordWrap(True)
        right = QVBoxLayout()
        right.addWidget(QLabel("<b>Tiled pages</b> (blue: printed, dashed: empty, skipped)"))
        right.addWidget(self.preview, 1)
        right.addWidget(self.summary)

        self.buttons = QDialogButtonBox(QDialogButtonBox.StandardButton.Cancel)
        self.export_button = self.buttons.addButton("Export", QDialogButtonBox.ButtonRole.AcceptRole)
        self.export_button.setObjectName("exportButton")
        self.print_button = self.buttons.addButton("Print…", QDialogButtonBox.ButtonRole.ActionRole)
        self.print_button.setObjectName("printButton")
        self.print_button.setToolTip("Print the tiled pages through the system's print dialog, at 100 % scale")
        self.buttons.accepted.connect(self.accept)
        self.buttons.rejected.connect(self.reject)
        self.print_button.clicked.connect(self.ask_print)

        body = QHBoxLayout()
        body.addLayout(left, 0)
        body.addLayout(right, 1)
        layout = QVBoxLayout(self)
        layout.addLayout(body, 1)
        layout.addWidget(self.buttons)
        self.resize(1100, 680)

        self._timer = QTimer(self)
        self._timer.setSingleShot(True)
        self._timer.setInterval(PREVIEW_DELAY_MS)
        self._timer.timeout.connect(self.update_preview)
        self.paper.currentIndexChanged.connect(self._options_changed)
        self.orientation.currentIndexChanged.connect(self._options_changed)
        for s in (self.custom_w, self.custom_h, self.margin, self.overlap, self.seam, self.fabric_width,
                  self.scale_x, self.scale_y):
            s.valueChanged.connect(self._options_changed)
        for c in self.checks.values():
            c.toggled.connect(lambda _=False: self._check_valid())
        self.runner.failed.connect(self._preview_failed)
        self.runner.finished.connect(self._after_preview)
        self._options_changed()

    # -- options ---------------------------------------------------------------------
    def paper_text(self) -> str:
        key = self.paper.currentData()
        return f"{self.custom_w.value():g}x{self.custom_h.value():g}" if key == "custom" else key

    def options(self, paper: Optional[str] = None):
        """The ExportOptions the fields describe (not validated)."""
        return ExportOptions(
            paper=paper or self.paper_text(), landscape=self.orientation.currentIndex() == 1,
            margin_mm=self.margin.value(), overlap_mm=self.overlap.value(),
            seam_allowance_m=self.units.to_metres(self.seam.value()),
            fabric_width_mm=1000.0 * self.units.to_metres(self.fabric_width.value()),
            marker_seconds=self.marker_seconds.value(), scale_x=self.scale_x.value(), scale_y=self.scale_y.value())

    def set_paper(self, key: str) -> None:
        self.paper.setCurrentIndex(self.paper.findData(key))

    def _options_changed(self, *_) -> None:
        custom = self.paper.currentData() == "custom"
        self.custom_w.setEnabled(custom)
        self.custom_h.setEnabled(custom)
        if self._check_valid():
            self._timer.start()

    def _check_valid(self) -> bool:
        try:
            self.options().validate()
        except ReconfigError as exc:
            self.error_label.setText(str(exc))
            self.export_button.setEnabled(False)
            self.print_button.setEnabled(False)
            return False
        self.error_label.setText("" if any(c.isChecked() for c in self.checks.values())
                                 else "Choose at least one format to export.")
        self.export_button.setEnabled(any(c.isChecked() for c in self.checks.values()))
        self.print_button.setEnabled(self.design is not None and bool(self.design.panels))
        return True

    # -- preview ---------------------------------------------------------------------
    def update_preview(self) -> None:
        """Plan the pages in a worker and draw them (no-op without a design)."""
        if self.design is None or not self.design.panels:
            return
        if self.runner.busy():
            self._pending = True
            return
        from .print_pages import plan_print

        design, options = self.design, self.options()
        self.summary.setText("Preview: laying the pieces out…")
        self.runner.run("Preview", lambda progress, cancel: plan_print(design, options, with_items=False),
                        self._preview_done)

    def _after_preview(self, title: str) -> None:
        printer, self._pending_print = self._pending_print, None
        if printer is not None:
            self.print_to(printer)
        elif self._pending:
            self._pending = False
            self.update_preview()

    def _preview_done(self, plan) -> None:
        self.plan = plan
        self.preview.show_plan(plan)
        printed = sum(1 for t in plan.tiles if t[3] is not None)
        w, h = plan.paper_mm
        self.summary.setText(f"{printed} printed page(s) of {w:.0f} × {h:.0f} mm in a {plan.rows} × {plan.cols} "
                             f"grid ({plan.rows * plan.cols - printed} empty, skipped); {len(plan.pieces)} piece(s). "
                             "Each page carries a 10 cm test square where the pattern leaves room; "
                             "pages without room point to a scale check page of its own.")
        self.preview_ready.emit(plan)

    def _preview_failed(self, title: str, message: str, details: str) -> None:
        self.last_error = message
        if title == "Preview":
            self.preview.show_message(message)
            self.summary.setText(f"Preview failed: {message}")
        else:
            show_error(self, f"{title} failed", message, details)

    # -- printing --------------------------------------------------------------------
    def ask_print(self) -> None:
        from PySide6.QtPrintSupport import QPrintDialog, QPrinter

        from .print_pages import setup_printer

        printer = QPrinter(QPrinter.PrinterMode.HighResolution)
        try:
            setup_printer(printer, self.options())
        except ReconfigError as exc:
            show_error(self, "Cannot print", str(exc))
            return
        dialog = QPrintDialog(printer, self)
        dialog.setWindowTitle("Print the tiled template (at 100 %, no fit to page)")
        accepted = dialog.exec() == QDialog.DialogCode.Accepted
        dialog.deleteLater()
        if accepted:
            self.print_to(printer)
        self._printer = printer  # alive until the worker is done

    def print_to(self, printer) -> None:
        """Plan the pages for ``printer``'s paper in a worker, then paint them at true
        scale (GUI thread). Emits printed(pages) when done; errors show a message."""
        from .print_pages import options_for_printer, paint_pages, plan_print, printer_paper_mm

        if self.design is None:
            return
        if self.runner.busy():  # a preview is being planned: print right after it
            self._pending_print = printer
            return
        design = self.design
        options = options_for_printer(self.options(), printer_paper_mm(printer))
        self._printer = printer

        def done(plan) -> None:
            try:
                n = paint_pages(printer, plan)
            except Exception as exc:
                show_error(self, "Printing failed", str(exc), traceback.format_exc())
                return
            self.summary.setText(f"Sent {n} page(s) to {printer.printerName() or printer.outputFileName()}. "
                                 "Check that the 10 cm square measures 10 cm.")
            self.printed.emit(n)

        self.runner.run("Print", lambda progress, cancel: plan_print(design, options), done)

    # -- misc ------------------------------------------------------------------------
    def _browse(self) -> None:
        folder = QFileDialog.getExistingDirectory(self, "Export to", self.folder.text())
        if folder:
            self.folder.setText(folder)

    def formats(self) -> List[str]:
        return [f for f, c in self.checks.items() if c.isChecked()]

    def choice(self) -> Tuple[str, List[str], object]:
        """(folder, formats, ExportOptions)."""
        return self.folder.text(), self.formats(), self.options()

    def done(self, result: int) -> None:  # noqa: D401 - QDialog.done
        self._timer.stop()
        self.runner.shutdown(2000)
        super().done(result)
