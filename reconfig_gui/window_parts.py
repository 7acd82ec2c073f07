"""The main window's widgets: the two garment views, the review docks and the status bar.

Each builder puts its widgets on the window as attributes (``w.views``, ``w.match_table``,
``w.progress_bar``...) and connects their signals to the window's parts (``w.links``,
``w.edits``, ``w.step_runner``), which must exist before the builders run.
"""

from __future__ import annotations

from typing import Dict

from PySide6.QtCore import Qt
from PySide6.QtWidgets import QDockWidget, QLabel, QProgressBar, QPushButton, QSplitter, QTabWidget, QUndoView, QWidget

from . import window_actions
from .log_dock import LogView
from .match_table import MatchTable
from .metrics_panel import MetricsPanel
from .panel_canvas import PanelCanvas
from .settings_dock import SettingsPanel
from .status_notes import StatusNotes
from .viewport import GarmentView

SIDES = ("A", "B")


def build_views(w) -> None:
    w.views: Dict[str, GarmentView] = {}
    splitter = QSplitter(Qt.Orientation.Horizontal)
    for side in SIDES:
        view = GarmentView(f"Garment {side}: none (File > Open garment {side})")
        view.setObjectName(f"view{side}")
        view.face_picked.connect(lambda face, key, s=side: w.links.on_face_picked(s, face, key))
        view.face_shift_picked.connect(lambda face, s=side: w.links.on_face_shift_picked(s, face))
        view.face_hovered.connect(lambda face, key, s=side: w.links.on_face_hovered(s, face, key))
        view.context_requested.connect(lambda pos, s=side: window_actions.show_view_menu(w, s, pos))
        view.camera_changed.connect(lambda s=side: w.links.on_camera_changed(s))
        splitter.addWidget(view)
        w.views[side] = view
    w.setCentralWidget(splitter)


def _dock(w, title: str, name: str, widget: QWidget, area) -> QDockWidget:
    dock = QDockWidget(title, w)
    dock.setObjectName(name)  # saveState needs names
    dock.setWidget(widget)
    w.addDockWidget(area, dock)
    return dock


def build_docks(w) -> None:
    L, R, B = (Qt.DockWidgetArea.LeftDockWidgetArea, Qt.DockWidgetArea.RightDockWidgetArea,
               Qt.DockWidgetArea.BottomDockWidgetArea)
    w.settings_panel = SettingsPanel(units=w.display_units)
    w.settings_panel.setting_changed.connect(w.edits.on_setting_changed)
    w.settings_dock = _dock(w, "Settings", "settingsDock", w.settings_panel, L)
    w.match_table = MatchTable(units=w.display_units)
    w.match_table.row_selected.connect(w.links.on_row_selected)
    w.match_table.decision_requested.connect(w.edits.on_decision)
    w.matches_dock = _dock(w, "Matches", "matchesDock", w.match_table, R)
    # Metrics/history and panels/log share a dock each through a QTabWidget: tabified
    # QDockWidgets left stray, visible tab bars behind with Qt 6.12.
    w.metrics_panel = MetricsPanel()
    w.undo_view = QUndoView(w.document.undo_stack)
    w.undo_view.setEmptyLabel("(opened)")
    w.review_tabs = QTabWidget()
    w.review_tabs.setDocumentMode(True)
    w.review_tabs.addTab(w.metrics_panel, "Metrics")
    w.review_tabs.addTab(w.undo_view, "History")
    w.metrics_dock = _dock(w, "Metrics and history", "metricsDock", w.review_tabs, R)
    w.panel_canvas = PanelCanvas()
    w.panel_canvas.corners_edited.connect(w.edits.on_corners_edited)
    w.panel_canvas.refit_requested.connect(w.edits.on_refit)
    w.panel_canvas.seam_hovered.connect(w.links.on_seam_hovered)
    w.panel_canvas.panel_clicked.connect(w.links.on_panel_clicked)
    w.panel_canvas.set_units(w.display_units)
    w.log = LogView()
    w.bottom_tabs = QTabWidget()
    w.bottom_tabs.setDocumentMode(True)
    w.bottom_tabs.addTab(w.panel_canvas, "Panels")
    w.bottom_tabs.addTab(w.log, "Log")
    w.panels_dock = _dock(w, "Panels and log", "panelsDock", w.bottom_tabs, B)


def build_status_bar(w) -> None:
    bar = w.statusBar()
    # A native window of its own: repaints of a window holding OpenGL viewports are
    # composed through OpenGL as a whole (slow with software GL); the progress bar's
    # repaints then stay out of that composition and the GUI thread stays free.
    bar.setAttribute(Qt.WidgetAttribute.WA_NativeWindow)
    w.stale_label = QLabel()
    w.stale_label.setObjectName("staleLabel")
    w.stale_label.setStyleSheet("background: #ffd98a; color: #5a3a00; padding: 1px 6px;")
    w.stale_label.hide()
    # The step's message in a label of fixed size beside the bar (drawn inside the bar,
    # it overlapped the bar's own percentage and was cut off). Fixed size: changing its
    # text then does not re-lay out the window, which with OpenGL viewports costs a
    # frame per report. Long messages are elided; the whole one is in the tooltip.
    w.progress_label = QLabel()
    w.progress_label.setObjectName("progressLabel")
    w.progress_label.setFixedSize(300, bar.fontMetrics().height() + 4)
    w.progress_bar = QProgressBar()
    w.progress_bar.setObjectName("progressBar")
    w.progress_bar.setFixedWidth(120)
    w.progress_bar.setRange(0, 1000)
    w.progress_bar.setTextVisible(True)
    w.progress_bar.setFormat("%p%")
    w.cancel_button = QPushButton("Cancel")
    w.cancel_button.setObjectName("cancelButton")
    w.cancel_button.clicked.connect(w.cancel_task)
    w.notes = StatusNotes(bar, w)
    for widget in (w.stale_label, w.progress_label, w.progress_bar, w.cancel_button):
        bar.addPermanentWidget(widget)
    for widget in (w.progress_label, w.progress_bar, w.cancel_button):
        widget.hide()
