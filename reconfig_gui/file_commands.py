"""The window's File commands: opening garments, opening and saving designs (with their
undo history), recovery of autosaved work at start-up, and the unsaved-work question.

The file formats, the autosaver and the history writer themselves are in session.py
and history.py; this is what the window does with them.
"""

from __future__ import annotations

import traceback
from pathlib import Path
from typing import Dict, Optional

from PySide6.QtCore import Qt
from PySide6.QtWidgets import QFileDialog, QMessageBox

from engine import pipeline
from engine.errors import Cancelled, OutputError, ReconfigError
from engine.model import Garment
from engine.progress import SubProgress

from . import history, messages, session, undo
from .error_dialog import show_error
from .garment_io import load_garment_with_warnings
from .open_dialog import ask_garment_file
from .recent import DESIGNS, add_recent, last_folder, recent_files, remember_folder, remember_reading


class FileCommands:
    def __init__(self, window):
        self.w = window

    # -- garments
    def ask_open_garment(self, side: str) -> None:
        w = self.w
        recent = recent_files(w.qsettings)
        folder = last_folder(w.qsettings, "garments", str(Path(recent[0]).parent) if recent else "")
        chosen = ask_garment_file(w, side, folder, w.units)
        if chosen:
            remember_folder(w.qsettings, "garments", chosen[0])
            self.open_garments({side: chosen[0]}, chosen[1], chosen[2])

    def open_garments(self, paths: Dict[str, str], units: Optional[str] = None, up: str = "auto") -> bool:
        w = self.w
        if w.runner.busy():
            w.statusBar().showMessage(f"Wait for '{w.runner.title()}' to finish or cancel it.", 5000)
            return False
        units = units or w.units
        paths = {s: str(p) for s, p in paths.items()}

        warnings: Dict[str, list] = {}

        def job(progress, cancel):
            out = {}
            for i, (side, path) in enumerate(paths.items()):
                part = SubProgress(progress, i / len(paths), (i + 1) / len(paths), prefix=f"{side}: ")
                try:
                    out[side], warnings[side] = load_garment_with_warnings(path, units, progress=part, cancel=cancel,
                                                                           up=up)
                except Cancelled:
                    raise
                except ReconfigError as exc:
                    # Which garment, which file, and the engine's reason in plain words.
                    raise type(exc)(messages.garment_not_read(side, path, str(exc))) from exc
            return out

        names = " and ".join(Path(p).name for p in paths.values())
        w.runner.run(f"Open {names}", job, lambda loaded: self._garments_loaded(loaded, warnings))
        return True

    def _garments_loaded(self, loaded: Dict[str, Garment], warnings: Optional[Dict[str, list]] = None) -> None:
        w = self.w
        warned = []
        for side, g in loaded.items():
            w.garments[side] = g
            add_recent(w.qsettings, g.source or g.name)
            remember_reading(w.qsettings, g.source or g.name, g.units, g.up)
            w.log.log(f"garment {side}: {g.name}, {len(g.vertices)} vertices, {g.n_faces} faces, "
                      f"read in {g.units}{f', turned from {g.up} up' if g.up != 'y' else ''} "
                      f"(area {w.display_units.area_text(g.area())})")
            for text in (warnings or {}).get(side, []):
                w.log.log(f"garment {side}: warning: {text}")
                warned.append(side)
        if warned:
            # The log dock may be closed: say there is something to read (a units guess, a repair).
            sides = " and ".join(sorted(set(warned)))
            w.notes.confirm(f"Garment {sides}: read with warnings (units, repair); see the log")
        if w.garments["A"] is not None and w.garments["B"] is not None:
            settings = w.document.design.settings if w.document.design else w.settings
            design = pipeline.new_design(w.garments["A"], w.garments["B"], settings)
            if w.document.design is None:
                w.document.reset(design)  # nothing to save yet: the meshes are on disk
            else:
                undo.push(w.document, design, "Open " + ", ".join(f"{s}: {g.name}" for s, g in loaded.items()))
        else:
            w.drawing.refresh()

    # -- designs
    def ask_open_session(self) -> None:
        w = self.w
        if not self.confirm_discard():
            return
        path, _ = QFileDialog.getOpenFileName(w, "Open design", last_folder(w.qsettings, "designs"),
                                              session.FILE_FILTER)
        if path:
            self.open_session(path)

    def open_session(self, path: str, offer_history: bool = True) -> bool:
        w = self.w
        if w.runner.busy():
            w.statusBar().showMessage(f"Wait for '{w.runner.title()}' to finish or cancel it.", 5000)
            return False
        w.history_writer.wait()  # a history still being written may be this design's
        try:
            design = session.open_session(path)
        except ReconfigError as exc:
            show_error(w, "Cannot open the design", messages.plain(str(exc)), traceback.format_exc())
            return False
        if any(g.source_faces for g in (design.garment_a, design.garment_b)):
            # The views draw a remeshed garment on its file's full mesh: read it (seconds at
            # 120k faces) and map it here in a worker, not on the first redraw.
            w.runner.run(f"Open {Path(path).name}", lambda progress, cancel: _read_full_meshes(design, progress),
                         lambda _: self._session_opened(design, path, offer_history))
            return True
        self._session_opened(design, path, offer_history)
        return True

    def _session_opened(self, design, path: str, offer_history: bool) -> None:
        w = self.w
        w.garments = {"A": design.garment_a, "B": design.garment_b}
        w.document.reset(design, path)
        w.undo_view.setEmptyLabel("(opened)")
        w.log.log(f"opened {path}")
        add_recent(w.qsettings, path, DESIGNS)
        remember_folder(w.qsettings, "designs", path)
        steps_kept = history.count(path)
        if offer_history and steps_kept:
            answer = QMessageBox.question(
                w, "Restore the undo history?",
                f"This design was saved with its last {steps_kept} step(s) of undo history.\n"
                "Restore them, so that Undo can go back through them?",
                QMessageBox.StandardButton.Yes | QMessageBox.StandardButton.No)
            if answer == QMessageBox.StandardButton.Yes:
                self.restore_history(path)

    def restore_history(self, path: str) -> int:
        from PySide6.QtWidgets import QApplication

        w = self.w
        QApplication.setOverrideCursor(Qt.CursorShape.WaitCursor)  # a second or so per step of a real design
        try:
            w.history_writer.wait()
            saved = history.load(path)
        except (OSError, ValueError, ReconfigError) as exc:
            w.log.log(f"undo history of {path} not restored: {messages.plain(str(exc))}")
            return 0
        finally:
            QApplication.restoreOverrideCursor()
        if not saved:
            return 0
        current = w.document.design
        stack = w.document.undo_stack
        stack.clear()
        # One redraw at the end, not one per step pushed.
        w.document.blockSignals(True)
        try:
            for i, (text, before) in enumerate(saved):
                after = saved[i + 1][1] if i + 1 < len(saved) else current
                stack.push(undo.DesignCommand(w.document, after, text, old=before))
        finally:
            w.document.blockSignals(False)
        stack.setClean()
        w.undo_view.setEmptyLabel("(oldest step kept)")
        w.document.changed.emit()
        w.log.log(f"restored {len(saved)} undo step(s) saved with {path}")
        return len(saved)

    def save_session(self) -> bool:
        if not self.w.document.path():
            return self.save_session_as()
        return self.save_session_to(self.w.document.path())

    def save_session_as(self) -> bool:
        w = self.w
        if w.document.design is None:
            return False
        start = str(Path(last_folder(w.qsettings, "designs")) / "design.json")
        path, _ = QFileDialog.getSaveFileName(w, "Save design", start, session.FILE_FILTER)
        return bool(path) and self.save_session_to(path)

    def save_session_to(self, path: str) -> bool:
        from engine.files.output_paths import check_output_file

        w = self.w
        try:
            check_output_file(path, "the design")
        except OutputError as exc:  # the message names the path and what to do
            show_error(w, "Cannot save the design", str(exc))
            return False
        try:
            session.save_session(w.document.design, path)
        except (OSError, ValueError, ReconfigError) as exc:
            show_error(w, "Cannot save the design", f"{path}: {messages.plain(str(exc))}", traceback.format_exc())
            return False
        # The undo history beside it, for the next time it is opened (in the background).
        w.history_writer.submit(path, history.steps_of(w.document.undo_stack))
        w.document.set_path(path)
        w.document.mark_clean()
        w.autosaver.discard()
        w.log.log(f"saved {path}")
        w.notes.confirm(f"Saved {path}")
        add_recent(w.qsettings, path, DESIGNS)
        remember_folder(w.qsettings, "designs", path)
        return True

    # -- unsaved work
    def offer_recovery(self) -> None:
        w = self.w
        if not w.autosaver.has_recovery():
            return
        answer = QMessageBox.question(
            w, "Recover unsaved work?",
            f"The last session ended with unsaved work, autosaved to\n{w.autosaver.path}.\nOpen it?",
            QMessageBox.StandardButton.Open | QMessageBox.StandardButton.Discard)
        if answer == QMessageBox.StandardButton.Open:
            try:
                design = w.autosaver.load_recovery()
            except ReconfigError as exc:
                show_error(w, "Cannot recover", str(exc))
                return
            w.garments = {"A": design.garment_a, "B": design.garment_b}
            w.document.reset(design)
            w.document.undo_stack.resetClean()
        else:
            w.autosaver.discard()

    def confirm_discard(self) -> bool:
        w = self.w
        if not w.document.is_dirty() or w.document.design is None or not w.ask_before_close:
            return True
        answer = QMessageBox.question(
            w, "Unsaved design", "The design has unsaved changes. Save them?",
            QMessageBox.StandardButton.Save | QMessageBox.StandardButton.Discard | QMessageBox.StandardButton.Cancel)
        if answer == QMessageBox.StandardButton.Save:
            return self.save_session()
        return answer == QMessageBox.StandardButton.Discard


def _read_full_meshes(design, progress) -> None:
    """On the worker: the full meshes behind the design's remeshed garments, mapped to the
    garments and to their layouts' cuts, into engine.mesh.full's cache for the views (a
    missing or changed file is not an error here: the views say so)."""
    from engine.mesh.full import full_surface

    for i, side in enumerate("AB"):
        garment = design.garment_a if side == "A" else design.garment_b
        if garment.source_faces:
            progress(i / 2, f"{side}: reading the {garment.source_faces} faces of {Path(garment.source).name}")
            full_surface(garment)
            full_surface(design.cut_garment(side))
