"""The main window: two garment viewports side by side, the steps, and the review docks.

The window owns the Document (the current design and its undo stack) and a TaskRunner
(one engine step at a time in a worker thread). Views never change the design
themselves: they emit what the designer asked for; the window turns it into a new
design, pushes it on the undo stack, and every view redraws from ``document.changed``.
"""

from __future__ import annotations

import dataclasses
import traceback
from pathlib import Path
from typing import Dict, List, Optional

import numpy as np
from PySide6.QtCore import QPoint, QSettings, Qt, QTimer
from PySide6.QtGui import QAction, QActionGroup, QCursor, QKeySequence
from PySide6.QtWidgets import (QDockWidget, QFileDialog, QLabel, QMainWindow, QMenu, QMessageBox, QProgressBar,
                               QPushButton, QSplitter, QTabWidget, QToolTip, QUndoView, QWidget)

from engine import pipeline
from engine import edits
from engine.errors import OutputError, ReconfigError
from engine.export import FORMATS, ExportOptions, export_design
from engine.model import Design, Garment, Settings
from engine.progress import SubProgress, check

from . import camera_scale, history, layout, messages, scene, session, steps, undo
from . import units as units_module
from .document import Document
from .error_dialog import show_error
from .export_dialog import ExportDialog, output_paths
from .garment_io import load_garment
from .log_dock import LogView
from .match_table import MatchTable
from .metrics_panel import MetricsPanel
from .open_dialog import ask_garment_file
from .panel_canvas import PanelCanvas
from .help_menu import HelpMenu
from .recent import DESIGNS, add_recent, last_folder, recent_files, remember_folder
from .settings_dock import SettingsPanel
from .status_notes import StatusNotes
from .viewport import GarmentView
from .workers import TaskRunner

SIDES = ("A", "B")
# The mode each step's result is best looked at in.
MODE_AFTER = {steps.DECOMPOSE: scene.PATCHES, steps.MATCH: scene.SEGMENTS, steps.FIT: scene.SEGMENTS}


class MainWindow(QMainWindow):
    def __init__(self, qsettings: Optional[QSettings] = None, recovery_dir: Optional[Path] = None,
                 autosave_ms: int = session.AUTOSAVE_MS, units: str = "auto"):
        super().__init__()
        self.setObjectName("MainWindow")
        self.qsettings = qsettings if qsettings is not None else QSettings()
        self.units = units  # how garment files without units are read
        # How the window shows lengths and areas (the engine keeps metres).
        self.display_units = units_module.load(self.qsettings)
        self.document = Document(self)
        self.runner = TaskRunner(self)
        self.garments: Dict[str, Optional[Garment]] = {"A": None, "B": None}
        self.settings = Settings()  # used until both garments are open; then design.settings
        self.mode = scene.INPUT
        self.rows: List[scene.Row] = []
        self._shown: Dict[str, tuple] = {}  # side -> (mesh identity, mode) last drawn
        self._selected_row = -1
        self._closing = False
        self.task_text = ""
        self._recon_cache: dict = {}
        self._pair_colors: Dict[tuple, int] = {}  # (seg_a, seg_b) -> colour, see scene.with_stable_colors
        self.ask_before_close = True
        # The designer's patch selection (shift-click in Patches mode): one garment at a time.
        self.patch_selection: Dict[str, set] = {"A": set(), "B": set()}
        self._selection_layouts: Dict[str, object] = {"A": None, "B": None}
        self.hover_text = ""
        self._syncing_cameras = False
        self.view_errors = {"A": "", "B": ""}  # why a view could not show its mode ("" if it could)
        self.context_menu: Optional[QMenu] = None
        self.export_dialog: Optional[ExportDialog] = None

        # Size first: docks tabified in a window that is resized afterwards leave stray
        # tab bars behind (seen with Qt 6.12).
        self.resize(1600, 1000)
        self._build_views()
        self._build_docks()
        self._build_status_bar()
        self._build_actions()
        self._build_menus_and_toolbars()
        layout.set_minimum_sizes(self)
        layout.reset(self)
        self.autosaver = session.Autosaver(lambda: self.document.design, self.document.is_dirty,
                                           recovery_dir, autosave_ms, self)
        # Its own small label: the autosave must not overwrite a confirmation (status_notes).
        self.autosaver.saved.connect(self.notes.autosaved)
        self.autosaver.failed.connect(self.log.log)
        self.history_writer = history.BackgroundWriter(self)
        self.history_writer.failed.connect(lambda text: self.log.log(messages.plain(text)))

        self.document.changed.connect(self._refresh)
        self.document.undo_stack.cleanChanged.connect(self._update_title)
        self.document.undo_stack.indexChanged.connect(self._update_actions)
        self.runner.started.connect(self._task_started)
        self.runner.progress.connect(self._task_progress)
        self.runner.finished.connect(self._task_finished)
        self.runner.failed.connect(self._task_failed)
        self.runner.cancelled.connect(self._task_cancelled)
        self.runner.succeeded.connect(lambda t, _: self.log.log(f"{t}: done in {self.runner.elapsed():.2f} s"))

        geometry = self.qsettings.value("window/geometry")
        if geometry is not None:
            self.restoreGeometry(geometry)
        state = self.qsettings.value("window/state")
        # A saved layout is the designer's; without one, lay out once shown (showEvent).
        self._layout_pending = state is None or not self.restoreState(state)
        self._refresh()

    # ------------------------------------------------------------------ building
    def _build_views(self) -> None:
        self.views: Dict[str, GarmentView] = {}
        splitter = QSplitter(Qt.Orientation.Horizontal)
        for side in SIDES:
            view = GarmentView(f"Garment {side}: none (File > Open garment {side})")
            view.setObjectName(f"view{side}")
            view.face_picked.connect(lambda face, key, s=side: self._on_face_picked(s, face, key))
            view.face_shift_picked.connect(lambda face, s=side: self._on_face_shift_picked(s, face))
            view.face_hovered.connect(lambda face, key, s=side: self._on_face_hovered(s, face, key))
            view.context_requested.connect(lambda pos, s=side: self._show_view_menu(s, pos))
            view.camera_changed.connect(lambda s=side: self._on_camera_changed(s))
            splitter.addWidget(view)
            self.views[side] = view
        self.setCentralWidget(splitter)

    def _dock(self, title: str, name: str, widget: QWidget, area) -> QDockWidget:
        dock = QDockWidget(title, self)
        dock.setObjectName(name)  # saveState needs names
        dock.setWidget(widget)
        self.addDockWidget(area, dock)
        return dock

    def _build_docks(self) -> None:
        L, R, B = (Qt.DockWidgetArea.LeftDockWidgetArea, Qt.DockWidgetArea.RightDockWidgetArea,
                   Qt.DockWidgetArea.BottomDockWidgetArea)
        self.settings_panel = SettingsPanel(units=self.display_units)
        self.settings_panel.setting_changed.connect(self._on_setting_changed)
        self.settings_dock = self._dock("Settings", "settingsDock", self.settings_panel, L)
        self.match_table = MatchTable(units=self.display_units)
        self.match_table.row_selected.connect(self._on_row_selected)
        self.match_table.decision_requested.connect(self._on_decision)
        self.matches_dock = self._dock("Matches", "matchesDock", self.match_table, R)
        # Metrics/history and panels/log share a dock each through a QTabWidget: tabified
        # QDockWidgets left stray, visible tab bars behind with Qt 6.12.
        self.metrics_panel = MetricsPanel()
        self.undo_view = QUndoView(self.document.undo_stack)
        self.undo_view.setEmptyLabel("(opened)")
        self.review_tabs = QTabWidget()
        self.review_tabs.setDocumentMode(True)
        self.review_tabs.addTab(self.metrics_panel, "Metrics")
        self.review_tabs.addTab(self.undo_view, "History")
        self.metrics_dock = self._dock("Metrics and history", "metricsDock", self.review_tabs, R)
        self.panel_canvas = PanelCanvas()
        self.panel_canvas.corners_edited.connect(self._on_corners_edited)
        self.panel_canvas.refit_requested.connect(self._on_refit)
        self.panel_canvas.seam_hovered.connect(self._on_seam_hovered)
        self.panel_canvas.panel_clicked.connect(self._on_panel_clicked)
        self.panel_canvas.set_units(self.display_units)
        self.log = LogView()
        self.bottom_tabs = QTabWidget()
        self.bottom_tabs.setDocumentMode(True)
        self.bottom_tabs.addTab(self.panel_canvas, "Panels")
        self.bottom_tabs.addTab(self.log, "Log")
        self.panels_dock = self._dock("Panels and log", "panelsDock", self.bottom_tabs, B)

    def show_tab(self, widget: QWidget) -> None:
        """Bring the review tab holding ``widget`` (panel canvas, log, metrics, history) forward."""
        for tabs in (self.review_tabs, self.bottom_tabs):
            if tabs.indexOf(widget) >= 0:
                tabs.setCurrentWidget(widget)

    def _build_status_bar(self) -> None:
        bar = self.statusBar()
        # A native window of its own: repaints of a window holding OpenGL viewports are
        # composed through OpenGL as a whole (slow with software GL); the progress bar's
        # repaints then stay out of that composition and the GUI thread stays free.
        bar.setAttribute(Qt.WidgetAttribute.WA_NativeWindow)
        self.stale_label = QLabel()
        self.stale_label.setObjectName("staleLabel")
        self.stale_label.setStyleSheet("background: #ffd98a; color: #5a3a00; padding: 1px 6px;")
        self.stale_label.hide()
        # The step's message in a label of fixed size beside the bar (drawn inside the bar,
        # it overlapped the bar's own percentage and was cut off). Fixed size: changing its
        # text then does not re-lay out the window, which with OpenGL viewports costs a
        # frame per report. Long messages are elided; the whole one is in the tooltip.
        self.progress_label = QLabel()
        self.progress_label.setObjectName("progressLabel")
        self.progress_label.setFixedSize(300, bar.fontMetrics().height() + 4)
        self.progress_bar = QProgressBar()
        self.progress_bar.setObjectName("progressBar")
        self.progress_bar.setFixedWidth(120)
        self.progress_bar.setRange(0, 1000)
        self.progress_bar.setTextVisible(True)
        self.progress_bar.setFormat("%p%")
        self.cancel_button = QPushButton("Cancel")
        self.cancel_button.setObjectName("cancelButton")
        self.cancel_button.clicked.connect(self.cancel_task)
        self.notes = StatusNotes(bar, self)
        for w in (self.stale_label, self.progress_label, self.progress_bar, self.cancel_button):
            bar.addPermanentWidget(w)
        for w in (self.progress_label, self.progress_bar, self.cancel_button):
            w.hide()

    def _action(self, text: str, slot, shortcut=None, tip: str = "", name: str = "") -> QAction:
        act = QAction(text, self)
        act.setObjectName(name or text)
        if shortcut:
            act.setShortcut(QKeySequence(shortcut))
        act.setStatusTip(tip)
        act.setToolTip(tip or text)
        act.triggered.connect(slot)
        return act

    def _build_actions(self) -> None:
        self.act_open = {s: self._action(f"Open garment {s}…", lambda _=False, s=s: self.ask_open_garment(s),
                                         f"Ctrl+Shift+{s}",
                                         f"Open the mesh of garment {s}", f"open{s}") for s in SIDES}
        # Ctrl+O, the usual key for opening one's work, opens a design; garments have their own.
        self.act_open_session = self._action("Open design…", self.ask_open_session, QKeySequence.StandardKey.Open,
                                             "Open a saved design (session)", "openSession")
        self.act_save = self._action("Save design", self.save_session, QKeySequence.StandardKey.Save,
                                     "Save the design", "save")
        self.act_save_as = self._action("Save design as…", self.save_session_as, QKeySequence.StandardKey.SaveAs,
                                        "Save the design to a new file", "saveAs")
        self.act_export = self._action("Export templates…", self.ask_export, "Ctrl+E",
                                       "Export the panels as cutting templates", "export")
        self.act_quit = self._action("Quit", self.close, QKeySequence.StandardKey.Quit, "", "quit")
        self.act_step = {
            steps.DECOMPOSE: self._action("Decompose", lambda: self.run_step(steps.DECOMPOSE), "F5",
                                          "Cut both garments into patches and list candidate segments", "decompose"),
            steps.MATCH: self._action("Find matches", lambda: self.run_step(steps.MATCH), "F6",
                                      "Find the regions both garments can share (integer program)", "match"),
            steps.FIT: self._action("Fit panels", lambda: self.run_step(steps.FIT), "F7",
                                    "Fit one shared panel per matched pair", "fit"),
        }
        self.act_cancel = self._action("Cancel", self.cancel_task, "Esc", "Stop the running step", "cancel")
        self.act_undo = self._action("Undo", self.document.undo_stack.undo, QKeySequence.StandardKey.Undo, "", "undo")
        self.act_redo = self._action("Redo", self.document.undo_stack.redo, "Ctrl+Shift+Z", "", "redo")
        self.act_reset_camera = self._action("Reset cameras", self.reset_cameras, "Home", "", "resetCamera")
        self.act_link_cameras = self._action("Link cameras", self._link_cameras_toggled, "Ctrl+L",
                                             "Turn and zoom both garments together", "linkCameras")
        self.act_link_cameras.setCheckable(True)
        self.act_fit_each = self._action("Fit each view", self._fit_each_toggled, None,
                                         "Zoom each garment to fill its own view (off: both at one scale, "
                                         "so their sizes compare)", "fitEachView")
        self.act_fit_each.setCheckable(True)
        self.act_full_excess = self._action("Whole panels in the reconstruction", self._full_excess_toggled, None,
                                            "Show each panel whole, its excess past the region included "
                                            "(off: the garment as worn, the excess folded in)", "fullExcess")
        self.act_full_excess.setCheckable(True)
        self.act_full_excess.setChecked(str(self.qsettings.value("view/full_excess", "false")).lower() == "true")
        self.act_fit_each.setChecked(str(self.qsettings.value("view/fit_each", "false")).lower() == "true")
        self.act_seams = self._action("Seams: sewn once / connector", self._show_connector_seams, None,
                                      "Draw the seams sewn for both garments thin and dark, the ones that "
                                      "open and close (connectors) thick and red", "showConnectorSeams")
        self.act_seams.setCheckable(True)
        self.act_reset_layout = self._action("Reset layout", lambda: layout.reset(self), None,
                                             "Put every panel back in its place at its default size", "resetLayout")
        self.act_make_segment = self._action(
            "Make candidate segment", self.make_candidate_segment, "Ctrl+G",
            "Add the selected patches (shift-click in Patches mode) as one candidate segment", "makeSegment")
        self.act_clear_selection = self._action("Clear patch selection", self.clear_patch_selection, None,
                                                "Forget the selected patches", "clearSelection")
        self.mode_group = QActionGroup(self)
        self.act_mode = {}
        for i, mode in enumerate(scene.MODES):
            act = self._action(scene.MODE_TITLES[mode], lambda _=False, m=mode: self.set_mode(m),
                               f"Ctrl+{i + 1}", f"Show {scene.MODE_TITLES[mode].lower()} in both views", f"mode_{mode}")
            act.setCheckable(True)
            self.mode_group.addAction(act)
            self.act_mode[mode] = act
        self.act_mode[scene.INPUT].setChecked(True)
        self.units_group = QActionGroup(self)
        self.act_units = {}
        for name, u in units_module.UNITS.items():
            act = self._action(u.title, lambda _=False, n=name: self.set_display_units(n), None,
                               f"Show lengths in {u.title.lower()} and areas in {u.area_name}", f"units_{name}")
            act.setCheckable(True)
            act.setChecked(name == self.display_units.name)
            self.units_group.addAction(act)
            self.act_units[name] = act

    def _build_menus_and_toolbars(self) -> None:
        m = self.menuBar().addMenu("&File")
        m.addAction(self.act_open["A"])
        m.addAction(self.act_open["B"])
        self.recent_menu = {s: m.addMenu(f"Recent as garment {s}") for s in SIDES}
        for s in SIDES:
            self.recent_menu[s].aboutToShow.connect(lambda s=s: self._fill_recent(s))
        m.addSeparator()
        m.addAction(self.act_open_session)
        self.recent_designs_menu = m.addMenu("Open recent design")
        self.recent_designs_menu.setObjectName("recentDesigns")
        self.recent_designs_menu.aboutToShow.connect(self._fill_recent_designs)
        for act in (self.act_save, self.act_save_as):
            m.addAction(act)
        m.addSeparator()
        m.addAction(self.act_export)
        m.addSeparator()
        m.addAction(self.act_quit)
        m = self.menuBar().addMenu("&Edit")
        m.addAction(self.act_undo)
        m.addAction(self.act_redo)
        m.addSeparator()
        m.addAction(self.act_make_segment)
        m.addAction(self.act_clear_selection)
        m.addSeparator()
        # The review keys (A, R, L, Delete) live on the table's actions; on the window too,
        # so they act wherever the focus is in it (a click in a 3D view takes the focus).
        for act in self.match_table.actions.values():
            self.addAction(act)
            m.addAction(act)
        m = self.menuBar().addMenu("&Run")
        for act in self.act_step.values():
            m.addAction(act)
        m.addSeparator()
        m.addAction(self.act_cancel)
        m = self.menuBar().addMenu("&View")
        for act in self.act_mode.values():
            m.addAction(act)
        m.addSeparator()
        m.addAction(self.act_reset_camera)
        m.addAction(self.act_link_cameras)
        m.addAction(self.act_seams)
        m.addAction(self.act_fit_each)
        m.addAction(self.act_full_excess)
        m.addSeparator()
        units_menu = m.addMenu("Lengths in")
        for act in self.act_units.values():
            units_menu.addAction(act)
        m.addSeparator()
        for dock in (self.settings_dock, self.matches_dock, self.metrics_dock, self.panels_dock):
            m.addAction(dock.toggleViewAction())
        m.addAction(self.act_reset_layout)

        # Short toolbar words (the menus keep the full ones) so that at 1280 px wide both
        # toolbars fit and nothing hides behind the overflow chevron.
        for act, short in ((self.act_open["A"], "Open A"), (self.act_open["B"], "Open B"),
                           (self.act_make_segment, "Make segment"), (self.act_export, "Export"),
                           (self.act_mode[scene.INPUT], "Input"), (self.act_mode[scene.SEGMENTS], "Segments"),
                           *((a, steps.TITLES[s]) for s, a in self.act_step.items())):
            act.setIconText(short)
        self.help_menu = HelpMenu(self)
        tb = self.steps_toolbar = self.addToolBar("Steps")
        tb.setObjectName("stepsToolbar")
        tb.setToolButtonStyle(Qt.ToolButtonStyle.ToolButtonTextOnly)
        tb.addAction(self.act_open["A"])
        tb.addAction(self.act_open["B"])
        tb.addSeparator()
        for act in self.act_step.values():
            tb.addAction(act)
        tb.addSeparator()
        tb.addAction(self.act_make_segment)
        tb.addSeparator()
        tb.addAction(self.act_export)
        tb.addSeparator()
        tb.addAction(self.act_undo)
        tb.addAction(self.act_redo)
        tb = self.view_toolbar = self.addToolBar("View")
        tb.setObjectName("viewToolbar")
        tb.setToolButtonStyle(Qt.ToolButtonStyle.ToolButtonTextOnly)
        for act in self.act_mode.values():
            tb.addAction(act)

    # ------------------------------------------------------------------ garments
    def ask_open_garment(self, side: str) -> None:
        recent = recent_files(self.qsettings)
        folder = last_folder(self.qsettings, "garments", str(Path(recent[0]).parent) if recent else "")
        chosen = ask_garment_file(self, side, folder, self.units)
        if chosen:
            remember_folder(self.qsettings, "garments", chosen[0])
            self.open_garments({side: chosen[0]}, chosen[1])

    def _fill_recent_designs(self) -> None:
        menu = self.recent_designs_menu
        menu.clear()
        files = recent_files(self.qsettings, DESIGNS)
        if not files:
            menu.addAction("(none)").setEnabled(False)
        for path in files:
            menu.addAction(Path(path).name, lambda p=path: self.confirm_discard() and self.open_session(p)).setToolTip(path)

    def _fill_recent(self, side: str) -> None:
        menu = self.recent_menu[side]
        menu.clear()
        files = recent_files(self.qsettings)
        if not files:
            menu.addAction("(none)").setEnabled(False)
        for path in files:
            menu.addAction(Path(path).name, lambda p=path, s=side: self.open_garments({s: p}, self.units)).setToolTip(path)

    def open_garments(self, paths: Dict[str, str], units: Optional[str] = None) -> bool:
        """Read the garment files ({"A": path, ...}) in a worker; show them when read.
        Returns False when another step is running."""
        if self.runner.busy():
            self.statusBar().showMessage(f"Wait for '{self.runner.title()}' to finish or cancel it.", 5000)
            return False
        units = units or self.units
        paths = {s: str(p) for s, p in paths.items()}

        def job(progress, cancel):
            out = {}
            for i, (side, path) in enumerate(paths.items()):
                progress(i / len(paths), f"reading {Path(path).name}")
                try:
                    out[side] = load_garment(path, units)
                except ReconfigError as exc:
                    # Which garment, which file, and the engine's reason in plain words.
                    raise type(exc)(messages.garment_not_read(side, path, str(exc))) from exc
            return out

        names = " and ".join(Path(p).name for p in paths.values())
        self.runner.run(f"Open {names}", job, self._garments_loaded)
        return True

    def _garments_loaded(self, loaded: Dict[str, Garment]) -> None:
        for side, g in loaded.items():
            self.garments[side] = g
            add_recent(self.qsettings, g.source or g.name)
            self.log.log(f"garment {side}: {g.name}, {len(g.vertices)} vertices, {g.n_faces} faces, "
                         f"read in {g.units} (area {self.display_units.area_text(g.area())})")
        if self.garments["A"] is not None and self.garments["B"] is not None:
            settings = self.document.design.settings if self.document.design else self.settings
            design = pipeline.new_design(self.garments["A"], self.garments["B"], settings)
            if self.document.design is None:
                self.document.reset(design)  # nothing to save yet: the meshes are on disk
            else:
                undo.push(self.document, design, "Open " + ", ".join(f"{s}: {g.name}" for s, g in loaded.items()))
        else:
            self._refresh()

    # ------------------------------------------------------------------ steps
    def step_enabled(self, step: str) -> bool:
        return not self.runner.busy() and steps.can_run(self.document.design, step)

    def run_step(self, step: str) -> None:
        if not self.step_enabled(step):
            return
        fn = steps.ENGINE_FUNCTION[step]
        design = self.document.design
        title = steps.TITLES[step]

        def done(new: Design) -> None:
            undo.push(self.document, new, title)
            if MODE_AFTER.get(step) in scene.available_modes(new):
                self.set_mode(MODE_AFTER[step])
            if step == steps.FIT:
                self.show_tab(self.panel_canvas)

        self.runner.run(title, self._with_reconstructions(
            lambda progress, cancel: fn(design, progress=progress, cancel=cancel)), self._unwrap(done))

    def _with_reconstructions(self, job):
        """Wrap a worker job that returns a design so that the worker also rebuilds both
        garments from its panels: the reconstruction view then never computes on the GUI
        thread. The cache is filled on the GUI thread, when the result arrives."""
        def run(progress, cancel):
            new = job(progress, cancel)
            recon = {}
            if isinstance(new, Design) and new.panels:
                progress(None, "rebuilding both garments from the panels")
                # as the view shows it by default (scene.reconstruction's key): as worn
                recon = {(id(new), side, False): pipeline.reconstruct(new, side, fold_excess=True)
                         for side in ("A", "B")}
            return new, recon

        return run

    def _unwrap(self, on_result):
        def done(result):
            new, recon = result
            self._recon_cache.update(recon)
            on_result(new)

        return done

    def run_task(self, title: str, fn, on_result=None) -> None:
        """Run any ``fn(progress, cancel)`` with the step UI (progress, cancel, errors)."""
        self.runner.run(title, fn, on_result)

    def cancel_task(self) -> None:
        if self.runner.busy():
            self._set_task_text(f"{self.runner.title()}: cancelling…")
            self.runner.cancel()

    def _task_started(self, title: str) -> None:
        self.log.log(f"{title}…")
        self.notes.clear_notice()  # the designer moved on; and the bar needs the room
        self._set_task_text(title)
        # Determinate from the start: the busy animation repaints the window non-stop,
        # and with OpenGL viewports every repaint composes the whole window.
        self.progress_bar.setRange(0, 1000)
        self.progress_bar.setValue(0)
        for w in (self.progress_label, self.progress_bar, self.cancel_button):
            w.show()
        self._update_actions()

    def _task_progress(self, fraction: float, message: str) -> None:
        if fraction >= 0:  # unknown (-1): keep the bar where it is, the message says more
            self.progress_bar.setValue(int(round(1000 * min(max(fraction, 0.0), 1.0))))
        if message:
            self._set_task_text(f"{self.runner.title()}: {message}")

    def _set_task_text(self, text: str) -> None:
        self.task_text = text
        label = self.progress_label
        room = label.width() - label.contentsMargins().left() - label.contentsMargins().right() - 4
        label.setText(label.fontMetrics().elidedText(text, Qt.TextElideMode.ElideRight, room))
        label.setToolTip(text)

    def _task_finished(self, title: str) -> None:
        for w in (self.progress_label, self.progress_bar, self.cancel_button):
            w.hide()
        self._update_actions()

    def _task_failed(self, title: str, message: str, details: str) -> None:
        self.log.log(f"{title} failed: {message}")
        show_error(self, f"{title} failed", message, details)

    def _task_cancelled(self, title: str) -> None:
        self.log.log(f"{title}: cancelled; the design is as it was")
        self.statusBar().showMessage(f"{title} cancelled.", 5000)

    # ------------------------------------------------------------------ designer actions
    def _on_setting_changed(self, name: str, value) -> None:
        design = self.document.design
        if design is None:
            self.settings = dataclasses.replace(self.settings, **{name: value})
            return
        new_settings = dataclasses.replace(design.settings, **{name: value})
        new = edits.with_settings(design, new_settings)
        label = name.replace("_", " ")
        undo.push(self.document, new, f"Set {label} = {value}", merge_key=name)

    def _on_decision(self, row_ids: List[int], status: str) -> None:
        design = self.document.design
        if design is None or self.runner.busy():
            return
        new = design
        try:
            for i in row_ids:
                r = self.rows[i]
                new = scene.with_decision(new, r.a, r.b, status)
        except ReconfigError as exc:
            show_error(self, "Cannot record the decision", str(exc), traceback.format_exc())
            return
        verb = {"accepted": "Accept", "rejected": "Reject", "locked": "Lock", "proposed": "Clear"}[status]
        pairs = ", ".join(f"A{self.rows[i].a}–B{self.rows[i].b}" for i in row_ids)
        undo.push(self.document, new, f"{verb} {pairs}")
        self.log.log(f"{verb} {pairs}")

    def _on_corners_edited(self, panel_id: int, corners) -> None:
        design = self.document.design
        if design is None or self.runner.busy():
            self._refresh()  # put the drawn corners back where the design has them
            return
        label = next((p.label for p in design.panels if p.id == panel_id), str(panel_id))
        self.runner.run(f"Edit panel {label}",
                        self._with_reconstructions(
                            lambda progress, cancel: edits.set_panel_corners(design, panel_id, corners)),
                        self._unwrap(lambda new: undo.push(self.document, new, f"Move corners of panel {label}")))

    def _on_refit(self, panel_id: int) -> None:
        design = self.document.design
        if design is None or self.runner.busy():
            return
        label = next((p.label for p in design.panels if p.id == panel_id), str(panel_id))
        self.runner.run(f"Refit panel {label}",
                        self._with_reconstructions(lambda progress, cancel: edits.refit_panel(design, panel_id)),
                        self._unwrap(lambda new: undo.push(self.document, new, f"Refit panel {label}")))

    def _on_face_picked(self, side: str, face: int, key: int) -> None:
        if self.mode == scene.PATCHES:  # a plain click starts a new patch selection
            patch = self._patch_of(side, face)
            self._set_patch_selection(side, set() if patch < 0 else {patch})
        if key >= 0:
            self.match_table.select_row(key)
        else:
            self.match_table.select_row(-1)
            self._on_row_selected(-1)

    # -- patch selection and hand-made segments
    def _patch_of(self, side: str, face: int) -> int:
        design = self.document.design
        lay = scene.layout(design, side) if design is not None else None
        if lay is None or not (0 <= face < len(lay.face_patch)):
            return -1
        return int(lay.face_patch[face])

    def _on_face_shift_picked(self, side: str, face: int) -> None:
        """Shift-click: add the patch under the mouse to the selection, or take it out."""
        if self.mode != scene.PATCHES:
            self.statusBar().showMessage("Shift-click selects patches in Patches mode (View > Patches).", 5000)
            return
        patch = self._patch_of(side, face)
        if patch < 0:
            return
        chosen = set(self.patch_selection[side])
        chosen.symmetric_difference_update({patch})
        self._set_patch_selection(side, chosen)

    def select_patches(self, side: str, patches) -> None:
        """Select these patches of garment ``side`` (what shift-clicks build up)."""
        self._set_patch_selection(side, {int(p) for p in patches})

    def _set_patch_selection(self, side: str, patches: set) -> None:
        other = "B" if side == "A" else "A"
        self.patch_selection = {side: set(patches), other: set()}
        design = self.document.design
        for s in SIDES:
            self._selection_layouts[s] = scene.layout(design, s) if design is not None else None
        self._show_patch_selection()
        self._update_actions()
        chosen = sorted(patches)
        if chosen:
            self.statusBar().showMessage(f"Garment {side}: patches {', '.join(map(str, chosen))} selected "
                                         "(shift-click adds or removes; Make candidate segment adds them)", 8000)

    def clear_patch_selection(self) -> None:
        self._set_patch_selection("A", set())

    def selected_patches(self):
        """(side, sorted patches) of the current selection, or (None, [])."""
        for s in SIDES:
            if self.patch_selection[s]:
                return s, sorted(self.patch_selection[s])
        return None, []

    def _show_patch_selection(self) -> None:
        design = self.document.design
        for side, view in self.views.items():
            if not view.has_mesh():
                continue
            faces = np.zeros(0, dtype=np.int64)
            lay = scene.layout(design, side) if design is not None else None
            if self.mode == scene.PATCHES and lay is not None and self.patch_selection[side]:
                faces = np.flatnonzero(np.isin(lay.face_patch, sorted(self.patch_selection[side])))
            if len(faces) or len(view.marked_faces()):
                view.mark_faces(faces)

    def _show_hand_made(self) -> None:
        design = self.document.design
        for side, view in self.views.items():
            groups = []
            if design is not None and self.mode in (scene.PATCHES, scene.SEGMENTS):
                groups = [np.asarray(seg.flattening.faces) for seg in scene.segments(design, side)
                          if getattr(seg, "hand_made", False)]
            if view.has_mesh() and (groups or view.outlines()):
                view.set_outlines(groups)

    def make_candidate_segment(self) -> None:
        """Add the selected patches as one candidate segment (engine in a worker; undoable)."""
        design = self.document.design
        side, patches = self.selected_patches()
        if design is None or self.runner.busy():
            return
        if not patches:
            show_error(self, "No patches selected",
                       "Shift-click the patches of one garment in Patches mode first, then make the segment.")
            return
        before = len(scene.segments(design, side))

        def job(progress, cancel):
            progress(None, f"flattening patches {', '.join(map(str, patches))} of garment {side}")
            return edits.add_hand_segment(design, side, patches)

        def done(new: Design) -> None:
            segs = scene.segments(new, side)
            seg = next((g for g in segs if tuple(sorted(g.patches)) == tuple(patches)), segs[-1])
            what = "added" if len(segs) > before else "already a candidate; marked hand-made"
            undo.push(self.document, new, f"Make segment {side}{seg.id} from patches {patches}")
            self.log.log(f"hand-made segment {side}{seg.id} {what} (garment {side}, patches {patches}, "
                         f"area {self.display_units.area_text(seg.area)}); run Find matches to use it")
            self.statusBar().showMessage(f"Segment {side}{seg.id} {what}: run Find matches to use it.", 8000)
            self.clear_patch_selection()

        self.runner.run(f"Make candidate segment ({side}: patches {patches})", job, done)

    def _show_view_menu(self, side: str, global_pos: QPoint) -> None:
        menu = QMenu(self)
        menu.setObjectName(f"viewMenu{side}")
        menu.setAttribute(Qt.WidgetAttribute.WA_DeleteOnClose)
        menu.addAction(self.act_make_segment)
        menu.addAction(self.act_clear_selection)
        menu.addSeparator()
        menu.addAction(self.act_reset_camera)
        menu.addAction(self.act_link_cameras)
        menu.addAction(self.act_fit_each)
        self.context_menu = menu
        menu.popup(global_pos)

    # -- hover
    def describe_face(self, side: str, face: int, key: int) -> str:
        """What the mouse rests on: patch, segment and match, area and distance D."""
        design = self.document.design
        g = self.garments.get(side)
        if g is None or face < 0:
            return ""
        parts = [f"Garment {side}"]
        patch = self._patch_of(side, face)
        if patch >= 0 and self.mode == scene.PATCHES:
            lay = scene.layout(design, side)
            area = float(g.face_areas()[lay.face_patch == patch].sum())
            parts.append(f"patch {patch}: area {self.display_units.area_text(area)}")
        if design is not None and 0 <= key < len(self.rows):
            r = self.rows[key]
            seg_id = r.a if side == "A" else r.b
            segs = scene.segments(design, side)
            area = segs[seg_id].area if 0 <= seg_id < len(segs) else float("nan")
            parts.append(f"match {key + 1} (A{r.a}–B{r.b}, {r.status}): segment {side}{seg_id}, "
                         f"area {self.display_units.area_text(area)}, shape difference {r.distance:.3f}")
        elif design is not None and self.mode != scene.INPUT:
            parts.append("not in any match")
        if len(parts) == 1:
            parts.append(f"face {face}")
        return " · ".join(parts)

    def _on_face_hovered(self, side: str, face: int, key: int) -> None:
        self._hovered = (side, face) if face >= 0 else None
        text = self.describe_face(side, face, key)
        self.hover_text = text
        view = self.views[side]
        if text:
            self.statusBar().showMessage(text, 10000)
            QToolTip.showText(QCursor.pos(), text, view.plotter.interactor)
        else:
            self.statusBar().clearMessage()
            QToolTip.hideText()

    # -- linked cameras
    def _link_cameras_toggled(self, on: bool) -> None:
        if on:
            self._on_camera_changed("A")

    def _on_camera_changed(self, side: str) -> None:
        if not self.act_link_cameras.isChecked() or self._syncing_cameras or self._closing:
            return
        other = "B" if side == "A" else "A"
        self._syncing_cameras = True
        try:
            self.views[other].follow_camera(self.views[side])
        finally:
            self._syncing_cameras = False

    def _on_seam_hovered(self, side: str, label: str, panel_id: int, other: int) -> None:
        """A seam hovered on the canvas lights up the two panels it joins in that
        garment's view; leaving it gives the view back the selected match."""
        view = self.views.get(side)
        design = self.document.design
        if view is None or design is None:
            return
        if not label:
            view.highlight(None if self._selected_row < 0 else [self._selected_row])
            return
        rows = scene.panel_rows(design, self.rows)
        ids = [p.id for p in design.panels]
        keys = [int(rows[ids.index(pid)]) for pid in (panel_id, other) if pid in ids and rows[ids.index(pid)] >= 0]
        view.highlight(keys or None)

    def _on_panel_clicked(self, panel_id: int) -> None:
        """A panel clicked on the canvas selects its match: in the table, and through
        the table's selection in both views and on the canvas."""
        design = self.document.design
        if design is None:
            return
        ids = [p.id for p in design.panels]
        if panel_id not in ids:
            return
        row = int(scene.panel_rows(design, self.rows)[ids.index(panel_id)])
        self.match_table.select_row(row)
        if row < 0:
            self.statusBar().showMessage("This panel's match is no longer in the table.", 5000)

    def _on_row_selected(self, row: int) -> None:
        self._selected_row = row
        for view in self.views.values():
            view.highlight(None if row < 0 else [row])
        self.panel_canvas.highlight_row(self.document.design, scene.by_color(self.rows), self._canvas_row())

    def _canvas_row(self) -> int:
        """The selected row as the panel canvas numbers rows: by colour (scene.by_color),
        since the canvas colours a panel by its row number."""
        if not 0 <= self._selected_row < len(self.rows):
            return -1
        return scene.color_id(self.rows[self._selected_row], self._selected_row)

    def set_display_units(self, name: str) -> None:
        """Show lengths in ``name`` (cm, mm, in) everywhere, and remember it."""
        self.display_units = units_module.get(name)
        units_module.save(self.qsettings, self.display_units)
        self.act_units[self.display_units.name].setChecked(True)
        self.settings_panel.set_units(self.display_units)
        self.match_table.set_units(self.display_units)
        self.panel_canvas.set_units(self.display_units)
        self._refresh()

    def set_mode(self, mode: str) -> None:
        if mode not in scene.available_modes(self.document.design):
            mode = scene.INPUT
        self.mode = mode
        self.act_mode[mode].setChecked(True)
        self._draw_views()

    def _show_reconstruction_extras(self, side: str, view, design, mode: str, full: bool) -> None:
        """In the reconstruction view: the input garment as a ghost (gaps in red) and each
        panel's number on it; in the other views neither."""
        if mode != scene.RECONSTRUCTION or design is None:
            if view.has_ghost() or view.labels():
                view.set_ghost(None)
                view.set_labels(None)
                view.plotter.render()
            return
        gv, gf, grgb, labels = scene.reconstruction_extras(design, side, self._recon_cache, full)
        view.set_ghost(gv, gf, grgb)
        view.set_labels(labels)
        view.plotter.render()

    def _full_excess_toggled(self, on: bool) -> None:
        self.qsettings.setValue("view/full_excess", "true" if on else "false")
        if self.mode == scene.RECONSTRUCTION:
            self._draw_views()

    def reset_cameras(self) -> None:
        """Front views; both garments at one scale unless View > Fit each view is on."""
        self._syncing_cameras = True
        try:
            for view in self.views.values():
                if view.has_mesh():
                    view.reset_camera()
            if not self.act_fit_each.isChecked():
                camera_scale.match_scale(list(self.views.values()))
            for view in self.views.values():
                view.plotter.render()
        finally:
            self._syncing_cameras = False

    def _fit_each_toggled(self, on: bool) -> None:
        self.qsettings.setValue("view/fit_each", "true" if on else "false")
        self.reset_cameras()

    # ------------------------------------------------------------------ sessions
    def ask_open_session(self) -> None:
        if not self.confirm_discard():
            return
        path, _ = QFileDialog.getOpenFileName(self, "Open design", last_folder(self.qsettings, "designs"),
                                              session.FILE_FILTER)
        if path:
            self.open_session(path)

    def open_session(self, path: str, offer_history: bool = True) -> bool:
        if self.runner.busy():
            self.statusBar().showMessage(f"Wait for '{self.runner.title()}' to finish or cancel it.", 5000)
            return False
        self.history_writer.wait()  # a history still being written may be this design's
        try:
            design = session.open_session(path)
        except ReconfigError as exc:
            show_error(self, "Cannot open the design", messages.plain(str(exc)), traceback.format_exc())
            return False
        self.garments = {"A": design.garment_a, "B": design.garment_b}
        self.document.reset(design, path)
        self.undo_view.setEmptyLabel("(opened)")
        self.log.log(f"opened {path}")
        add_recent(self.qsettings, path, DESIGNS)
        remember_folder(self.qsettings, "designs", path)
        steps_kept = history.count(path)
        if offer_history and steps_kept:
            answer = QMessageBox.question(
                self, "Restore the undo history?",
                f"This design was saved with its last {steps_kept} step(s) of undo history.\n"
                "Restore them, so that Undo can go back through them?",
                QMessageBox.StandardButton.Yes | QMessageBox.StandardButton.No)
            if answer == QMessageBox.StandardButton.Yes:
                self.restore_history(path)
        return True

    def restore_history(self, path: str) -> int:
        """Rebuild the undo stack from the history saved beside ``path`` (history.py);
        the open design stays the current one. Returns the number of steps restored."""
        from PySide6.QtWidgets import QApplication

        QApplication.setOverrideCursor(Qt.CursorShape.WaitCursor)  # a second or so per step of a real design
        try:
            self.history_writer.wait()
            saved = history.load(path)
        except (OSError, ValueError, ReconfigError) as exc:
            self.log.log(f"undo history of {path} not restored: {messages.plain(str(exc))}")
            return 0
        finally:
            QApplication.restoreOverrideCursor()
        if not saved:
            return 0
        current = self.document.design
        stack = self.document.undo_stack
        stack.clear()
        # One redraw at the end, not one per step pushed.
        self.document.blockSignals(True)
        try:
            for i, (text, before) in enumerate(saved):
                after = saved[i + 1][1] if i + 1 < len(saved) else current
                stack.push(undo.DesignCommand(self.document, after, text, old=before))
        finally:
            self.document.blockSignals(False)
        stack.setClean()
        self.undo_view.setEmptyLabel("(oldest step kept)")
        self.document.changed.emit()
        self.log.log(f"restored {len(saved)} undo step(s) saved with {path}")
        return len(saved)

    def save_session(self) -> bool:
        if not self.document.path():
            return self.save_session_as()
        return self.save_session_to(self.document.path())

    def save_session_as(self) -> bool:
        if self.document.design is None:
            return False
        start = str(Path(last_folder(self.qsettings, "designs")) / "design.json")
        path, _ = QFileDialog.getSaveFileName(self, "Save design", start, session.FILE_FILTER)
        return bool(path) and self.save_session_to(path)

    def save_session_to(self, path: str) -> bool:
        from engine.files.output_paths import check_output_file

        try:
            check_output_file(path, "the design")
        except OutputError as exc:  # the message names the path and what to do
            show_error(self, "Cannot save the design", str(exc))
            return False
        try:
            session.save_session(self.document.design, path)
        except (OSError, ValueError, ReconfigError) as exc:
            show_error(self, "Cannot save the design", f"{path}: {messages.plain(str(exc))}", traceback.format_exc())
            return False
        # The undo history beside it, for the next time it is opened (in the background).
        self.history_writer.submit(path, history.steps_of(self.document.undo_stack))
        self.document.set_path(path)
        self.document.mark_clean()
        self.autosaver.discard()
        self.log.log(f"saved {path}")
        self.notes.confirm(f"Saved {path}")
        add_recent(self.qsettings, path, DESIGNS)
        remember_folder(self.qsettings, "designs", path)
        return True

    def offer_recovery(self) -> None:
        """At start-up: a recovery file means the last session did not end cleanly."""
        if not self.autosaver.has_recovery():
            return
        answer = QMessageBox.question(
            self, "Recover unsaved work?",
            f"The last session ended with unsaved work, autosaved to\n{self.autosaver.path}.\nOpen it?",
            QMessageBox.StandardButton.Open | QMessageBox.StandardButton.Discard)
        if answer == QMessageBox.StandardButton.Open:
            try:
                design = self.autosaver.load_recovery()
            except ReconfigError as exc:
                show_error(self, "Cannot recover", str(exc))
                return
            self.garments = {"A": design.garment_a, "B": design.garment_b}
            self.document.reset(design)
            self.document.undo_stack.resetClean()
        else:
            self.autosaver.discard()

    def confirm_discard(self) -> bool:
        """True when there is no unsaved work or the designer saved or discarded it."""
        if not self.document.is_dirty() or self.document.design is None or not self.ask_before_close:
            return True
        answer = QMessageBox.question(
            self, "Unsaved design", "The design has unsaved changes. Save them?",
            QMessageBox.StandardButton.Save | QMessageBox.StandardButton.Discard | QMessageBox.StandardButton.Cancel)
        if answer == QMessageBox.StandardButton.Save:
            return self.save_session()
        return answer == QMessageBox.StandardButton.Discard

    # ------------------------------------------------------------------ export
    def ask_export(self) -> None:
        design = self.document.design
        if design is None or not design.panels:
            return
        # The last export folder; before any export, the designs' folder (not the program's).
        folder = str(self.qsettings.value("export/folder", "") or "") or last_folder(self.qsettings, "designs")
        dialog = ExportDialog(FORMATS, folder, self, design=design, units=self.display_units)
        self.export_dialog = dialog
        paper = str(self.qsettings.value("export/paper", "a4") or "a4")
        if dialog.paper.findData(paper) >= 0:
            dialog.set_paper(paper)
        accepted = dialog.exec() == ExportDialog.DialogCode.Accepted
        self.export_dialog = None
        if accepted:
            folder, formats, options = dialog.choice()
            self.qsettings.setValue("export/folder", folder)
            self.qsettings.setValue("export/paper", dialog.paper.currentData())
            self.export(folder, formats, options=options)

    def export(self, folder: str, formats: List[str], paper: str = "a4", options=None) -> None:
        """Write the chosen formats into ``folder`` in a worker, then log the files.
        ``options``: an engine ExportOptions (the dialog's); default: ``paper`` only."""
        design = self.document.design
        if design is None or self.runner.busy():
            return
        name = Path(self.document.path()).stem.replace(".json", "") if self.document.path() else "reconfig"
        paths = output_paths(folder, name, formats)
        options = options if options is not None else ExportOptions(paper=paper)
        if not paths:
            self.statusBar().showMessage("Nothing to export: no format chosen.", 5000)
            return
        from engine.files.output_paths import check_output_file, check_output_folder

        try:  # before the worker starts: a bad folder is told at once, not as a failed job
            check_output_folder(folder, "the export folder")
            for path in paths.values():
                check_output_file(path, "the export")
        except OutputError as exc:
            show_error(self, "Cannot export", str(exc))
            return

        def job(progress, cancel):
            options.validate()  # a plain message before any file is written
            Path(folder).mkdir(parents=True, exist_ok=True)
            results = []
            for i, (fmt, path) in enumerate(paths.items()):
                check(cancel)
                progress(i / len(paths), f"writing {Path(path).name}")
                # the marker nests for options.marker_seconds: its progress and cancel pass through
                part = SubProgress(progress, i / len(paths), (i + 1) / len(paths), f"{Path(path).name}: ")
                results.append(export_design(design, fmt, path, options, progress=part, cancel=cancel))
            progress(1.0, "done")
            return results

        def done(results) -> None:
            for r in results:
                files = ", ".join(getattr(r, "paths", []) or [])
                notes = "; ".join(getattr(r, "notes", []) or [])
                pages = f", {r.pages} page(s)" if getattr(r, "pages", 0) else ""
                self.log.log(f"exported {getattr(r, 'fmt', '?')}: {files}{pages}" + (f" ({notes})" if notes else ""))
            self.notes.confirm(f"Exported {len(results)} file(s) to {folder}")

        self.runner.run("Export", job, done)

    # ------------------------------------------------------------------ drawing
    def _refresh(self) -> None:
        design = self.document.design
        if design is not None:
            self.garments = {"A": design.garment_a, "B": design.garment_b}
        self.rows = scene.with_stable_colors(scene.rows(design), self._pair_colors)
        stale = steps.stale(design)
        self.settings_panel.show_settings(design.settings if design else self.settings)
        self.settings_panel.show_stale(stale)
        self.match_table.set_design(design, self.rows, stale=bool(stale & {steps.DECOMPOSE, steps.MATCH}))
        chosen = self.match_table.selected_rows()  # the table keeps the selected pairs
        self._selected_row = chosen[0] if chosen else -1
        self.panel_canvas.show_design(design, scene.by_color(self.rows))
        self.panel_canvas.highlight_row(design, scene.by_color(self.rows), self._canvas_row())
        self.metrics_panel.show_design(design, self.display_units)
        if stale:
            names = ", ".join(steps.TITLES[s] for s in steps.ORDER if s in stale)
            self.stale_label.setText(f"Out of date (settings changed): {names}")
            self.stale_label.show()
        else:
            self.stale_label.hide()
        if self.mode not in scene.available_modes(design):
            self.mode = scene.INPUT
            self.act_mode[scene.INPUT].setChecked(True)
        self._draw_views()
        self._show_connector_seams()
        self._update_actions()
        self._update_title()

    def _show_connector_seams(self, *_) -> None:
        """View > Seams: each garment's seams on its view, sewn once or with a connector
        (engine/reconfiguration); nothing when off or before the panels are fitted."""
        from .connector_seams import connector_seam_paths

        design = self.document.design
        on = self.act_seams.isChecked()
        paths = connector_seam_paths(design) if on and design is not None else {}
        for side, view in self.views.items():
            if view.has_mesh() and (paths.get(side) or view.seam_paths()):
                view.set_seam_paths(paths.get(side, []))

    def _draw_views(self) -> None:
        design = self.document.design
        # Designs are immutable, so a reconstruction stays valid for its design; keep the
        # last few (undo and redo move between recent designs) and drop the rest.
        keys = list(self._recon_cache)
        for k in keys[:-12]:
            if k[0] != id(design):
                del self._recon_cache[k]
        refit = False  # a new garment in a view: both cameras are fitted again, at one scale
        for side, view in self.views.items():
            g = self.garments[side]
            if g is None:
                if view.has_mesh():
                    view.clear()
                view.set_title(f"Garment {side}: none (File > Open garment {side})")
                continue
            mode = self.mode
            full = self.act_full_excess.isChecked()
            failed = ""
            try:
                if design is None:
                    verts, faces, rgb, keys = scene.input_mesh(g)
                else:
                    verts, faces, rgb, keys = scene.mesh_for(design, side, mode, self.rows, self._recon_cache,
                                                             full_excess=full)
            except Exception as exc:  # a failed reconstruction must not blank the window...
                failed = messages.plain(str(exc)) or type(exc).__name__
                self.log.log(f"garment {side}: cannot show {scene.MODE_TITLES[mode].lower()} ({failed})")
                mode = scene.INPUT
                verts, faces, rgb, keys = scene.input_mesh(g)
            # ...nor pass for one: the title and the status bar say it failed
            self.view_errors[side] = failed
            # Same mesh as last time: recolour only; another mesh (another garment, a
            # reconstruction of another design, or the layout's smoothed cut of the input
            # after Decompose, whose vertices differ): rebuild, reframe for a new garment.
            identity = (id(g), id(design) if mode == scene.RECONSTRUCTION else None, len(faces), id(verts))
            previous = self._shown.get(side)
            if previous is None or previous[0] != identity or not view.has_mesh():
                new_garment = previous is None or previous[0][0] != id(g)
                view.show_mesh(verts, faces, rgb, keys, reset_camera=new_garment)
                refit = refit or new_garment
            else:
                view.set_colors(rgb, keys)
            self._shown[side] = (identity, mode)
            if self._selected_row >= 0 and self._selected_row < len(self.rows):
                view.highlight([self._selected_row])
            self._show_reconstruction_extras(side, view, design, mode, full)
            remeshed = f", remeshed from {g.source_faces}" if getattr(g, "source_faces", 0) else ""
            if failed:
                view.set_title(f"{side}: {g.name} — {scene.MODE_TITLES[self.mode]} failed, showing the input")
                self.statusBar().showMessage(f"Reconstruction of garment {side} failed: {failed}")
            else:
                what = scene.MODE_TITLES[mode]
                if mode == scene.RECONSTRUCTION:
                    what += ", whole panels" if full else ", as worn"
                view.set_title(f"{side}: {g.name} — {what} ({g.n_faces} faces{remeshed})")
        if refit:
            self.reset_cameras()
        # A selection belongs to the patches it was made on: a new decomposition drops it.
        for side in SIDES:
            if self.patch_selection[side] and (design is None or scene.layout(design, side)
                                               is not self._selection_layouts[side]):
                self.patch_selection[side] = set()
        self._show_patch_selection()
        self._show_hand_made()
        # the mouse still rests on a face: say what it is in the new mode / design
        hovered = getattr(self, "_hovered", None)
        if hovered is not None and self.views[hovered[0]].has_mesh():
            side, face = hovered
            self.hover_text = self.describe_face(side, face, self.views[side].key_of(face))
            if self.hover_text:
                self.statusBar().showMessage(self.hover_text, 10000)

    def _update_actions(self) -> None:
        busy = self.runner.busy()
        design = self.document.design
        for act in self.act_open.values():
            act.setEnabled(not busy)
        self.act_open_session.setEnabled(not busy)
        for step, act in self.act_step.items():
            act.setEnabled(self.step_enabled(step))
            stale = step in steps.stale(design)
            act.setText(steps.TITLES[step] + (" (out of date)" if stale else ""))
            act.setToolTip(act.statusTip())
        self.act_export.setEnabled(not busy and design is not None and bool(design.panels))
        self.act_cancel.setEnabled(busy)
        self.act_make_segment.setEnabled(not busy and design is not None and any(self.patch_selection.values()))
        self.act_clear_selection.setEnabled(any(self.patch_selection.values()))
        self.act_save.setEnabled(design is not None and not busy)
        self.act_save_as.setEnabled(design is not None and not busy)
        self.act_undo.setEnabled(not busy and self.document.undo_stack.canUndo())
        self.act_redo.setEnabled(not busy and self.document.undo_stack.canRedo())
        available = scene.available_modes(design)
        for mode, act in self.act_mode.items():
            act.setEnabled(mode in available)
        # While a step runs, its input must not change under it.
        self.settings_panel.setEnabled(not busy)
        self.match_table.setEnabled(not busy)
        self.panel_canvas.setInteractive(not busy)
        self.undo_view.setEnabled(not busy)
        for step, act in self.act_step.items():
            button = self.steps_toolbar.widgetForAction(act)
            if button is not None:
                button.setStyleSheet("background: #ffd98a;" if step in steps.stale(design) else "")

    def _update_title(self, *_) -> None:
        name = Path(self.document.path()).name if self.document.path() else "untitled"
        dirty = "*" if self.document.is_dirty() and self.document.design is not None else ""
        self.setWindowTitle(f"{name}{dirty} — reconfig")

    def resizeEvent(self, event) -> None:
        super().resizeEvent(event)
        old, new = event.oldSize(), event.size()
        # After Qt has laid the window out at its new size (it gives or takes the views' room only).
        if old.isValid() and (new.width() > old.width() or new.height() > old.height()):
            QTimer.singleShot(0, lambda: layout.grow(self))
        elif old.isValid() and new.width() < old.width():
            QTimer.singleShot(0, lambda: layout.shrink(self))

    def showEvent(self, event) -> None:
        super().showEvent(event)
        if self._layout_pending:
            # The first layout at the size the window is shown at, not the one it was built at.
            self._layout_pending = False
            QTimer.singleShot(0, lambda: layout.reset(self))

    # ------------------------------------------------------------------ closing
    def closeEvent(self, event) -> None:
        if not self._closing and not self.confirm_discard():
            event.ignore()
            return
        self._closing = True
        self.runner.shutdown()
        self.history_writer.wait()  # a history being written is finished, not cut off
        self.autosaver.stop()
        self.autosaver.discard()  # a clean exit: nothing to recover next time
        self.qsettings.setValue("window/geometry", self.saveGeometry())
        self.qsettings.setValue("window/state", self.saveState())
        self.qsettings.sync()
        # Two QtInteractors destroyed without close() can crash at exit.
        for view in self.views.values():
            view.close_view()
        super().closeEvent(event)

