"""The main window: two garment viewports side by side, the steps, and the review docks.

The window owns the Document (the current design and its undo stack) and a TaskRunner
(one engine step at a time in a worker thread). Views never change the design
themselves: they emit what the designer asked for; the window turns it into a new
design, pushes it on the undo stack, and every view redraws from ``document.changed``.

This module is the shell: it holds the window's state, composes its parts and keeps
the window's public methods. The parts are plain objects holding the window:
``window_parts`` and ``window_actions`` (widgets, actions, menus), ``drawing`` (redraw
from the design), ``view_links`` (selection, hover, cameras), ``step_runner`` (steps in
a worker, the task bar), ``design_edits``, ``file_commands`` and ``export_runner``.
All of them touch widgets on the GUI thread only: worker results reach them through
the TaskRunner's queued signals.
"""

from __future__ import annotations

from pathlib import Path
from typing import Dict, List, Optional

from PySide6.QtCore import QSettings, QTimer
from PySide6.QtWidgets import QMainWindow, QMenu, QWidget

from engine.model import Garment, Settings

from . import history, layout, messages, scene, session, window_actions, window_parts
from . import units as units_module
from .design_edits import DesignEdits
from .document import Document
from .drawing import Drawing
from .export_dialog import ExportDialog
from .export_runner import ExportRunner
from .file_commands import FileCommands
from .step_runner import StepRunner
from .view_links import ViewLinks
from .workers import TaskRunner

SIDES = ("A", "B")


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
        self._closing = False
        self._recon_cache: dict = {}
        self.ask_before_close = True
        self.view_errors = {"A": "", "B": ""}  # why a view could not show its mode ("" if it could)
        self.context_menu: Optional[QMenu] = None
        self.export_dialog: Optional[ExportDialog] = None

        # The parts first: the widgets built next connect their signals to them.
        self.drawing = Drawing(self)
        self.links = ViewLinks(self)
        self.edits = DesignEdits(self)
        self.files = FileCommands(self)
        self.exporter = ExportRunner(self)
        self.step_runner = StepRunner(self)
        # Size first: docks tabified in a window that is resized afterwards leave stray
        # tab bars behind (seen with Qt 6.12).
        self.resize(1600, 1000)
        window_parts.build_views(self)
        window_parts.build_docks(self)
        window_parts.build_status_bar(self)
        window_actions.build_actions(self)
        window_actions.build_menus_and_toolbars(self)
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
        self.document.undo_stack.cleanChanged.connect(self.update_title)
        self.document.undo_stack.indexChanged.connect(self.update_actions)

        geometry = self.qsettings.value("window/geometry")
        if geometry is not None:
            self.restoreGeometry(geometry)
        state = self.qsettings.value("window/state")
        # A saved layout is the designer's; without one, lay out once shown (showEvent).
        self._layout_pending = state is None or not self.restoreState(state)
        self._refresh()

    def show_tab(self, widget: QWidget) -> None:
        """Bring the review tab holding ``widget`` (panel canvas, log, metrics, history) forward."""
        for tabs in (self.review_tabs, self.bottom_tabs):
            if tabs.indexOf(widget) >= 0:
                tabs.setCurrentWidget(widget)

    # ------------------------------------------------------------------ drawing
    def _refresh(self) -> None:
        self.drawing.refresh()

    def _show_connector_seams(self, *_) -> None:
        self.drawing.show_connector_seams()

    def set_mode(self, mode: str) -> None:
        self.drawing.set_mode(mode)

    def set_display_units(self, name: str) -> None:
        """Show lengths in ``name`` (cm, mm, in) everywhere, and remember it."""
        self.drawing.set_display_units(name)

    def update_actions(self, *_) -> None:
        window_actions.update_actions(self)

    def update_title(self, *_) -> None:
        name = Path(self.document.path()).name if self.document.path() else "untitled"
        dirty = "*" if self.document.is_dirty() and self.document.design is not None else ""
        self.setWindowTitle(f"{name}{dirty} — reconfig")

    # ------------------------------------------------------------------ steps
    @property
    def task_text(self) -> str:
        """The running task's whole message (the label beside the bar may elide it)."""
        return self.step_runner.task_text

    def step_enabled(self, step: str) -> bool:
        return self.step_runner.step_enabled(step)

    def run_step(self, step: str) -> None:
        self.step_runner.run_step(step)

    def run_task(self, title: str, fn, on_result=None) -> None:
        """Run any ``fn(progress, cancel)`` with the step UI (progress, cancel, errors)."""
        self.runner.run(title, fn, on_result)

    def cancel_task(self) -> None:
        self.step_runner.cancel_task()

    # ------------------------------------------------------------------ designer's edits
    def _on_setting_changed(self, name: str, value) -> None:
        self.edits.on_setting_changed(name, value)

    def make_candidate_segment(self) -> None:
        """Add the selected patches as one candidate segment (engine in a worker; undoable)."""
        self.edits.make_candidate_segment()

    # ------------------------------------------------------------------ selection, hover, cameras
    @property
    def patch_selection(self) -> Dict[str, set]:
        return self.links.patch_selection

    @property
    def hover_text(self) -> str:
        return self.links.hover_text

    def select_patches(self, side: str, patches) -> None:
        """Select these patches of garment ``side`` (what shift-clicks build up)."""
        self.links.select_patches(side, patches)

    def clear_patch_selection(self) -> None:
        self.links.clear_patch_selection()

    def selected_patches(self):
        """(side, sorted patches) of the current selection, or (None, [])."""
        return self.links.selected_patches()

    def describe_face(self, side: str, face: int, key: int) -> str:
        """What the mouse rests on: patch, segment and match, area and distance D."""
        return self.links.describe_face(side, face, key)

    def _on_face_hovered(self, side: str, face: int, key: int) -> None:
        self.links.on_face_hovered(side, face, key)

    def _on_row_selected(self, row: int) -> None:
        self.links.on_row_selected(row)

    def reset_cameras(self) -> None:
        """Front views; both garments at one scale unless View > Fit each view is on."""
        self.links.reset_cameras()

    # ------------------------------------------------------------------ files and export
    def ask_open_garment(self, side: str) -> None:
        self.files.ask_open_garment(side)

    def open_garments(self, paths: Dict[str, str], units: Optional[str] = None, up: str = "auto") -> bool:
        """Read the garment files ({"A": path, ...}) in a worker; show them when read.
        ``up``: the files' up axis, or "auto" to guess it. Returns False when another step
        is running."""
        return self.files.open_garments(paths, units, up)

    def ask_open_session(self) -> None:
        self.files.ask_open_session()

    def open_session(self, path: str, offer_history: bool = True) -> bool:
        return self.files.open_session(path, offer_history)

    def restore_history(self, path: str) -> int:
        """Rebuild the undo stack from the history saved beside ``path`` (history.py);
        the open design stays the current one. Returns the number of steps restored."""
        return self.files.restore_history(path)

    def save_session(self) -> bool:
        return self.files.save_session()

    def save_session_as(self) -> bool:
        return self.files.save_session_as()

    def save_session_to(self, path: str) -> bool:
        return self.files.save_session_to(path)

    def offer_recovery(self) -> None:
        """At start-up: a recovery file means the last session did not end cleanly."""
        self.files.offer_recovery()

    def confirm_discard(self) -> bool:
        """True when there is no unsaved work or the designer saved or discarded it."""
        return self.files.confirm_discard()

    def ask_export(self) -> None:
        self.exporter.ask_export()

    def export(self, folder: str, formats: List[str], paper: str = "a4", options=None) -> None:
        """Write the chosen formats into ``folder`` in a worker, then log the files.
        ``options``: an engine ExportOptions (the dialog's); default: ``paper`` only."""
        self.exporter.export(folder, formats, paper, options)

    # ------------------------------------------------------------------ window events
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

