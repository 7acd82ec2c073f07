"""Running the method's steps (and any other task) in a worker, and the task bar showing it.

The engine runs in the TaskRunner's worker thread; everything here runs on the GUI
thread: the runner's signals arrive queued, and results are pushed on the undo stack
only in the ``done`` callbacks, which the runner calls on the GUI thread.
"""

from __future__ import annotations

from PySide6.QtCore import Qt

from engine import pipeline
from engine.model import Design

from . import scene, steps, undo
from .error_dialog import show_error

# The mode each step's result is best looked at in.
MODE_AFTER = {steps.DECOMPOSE: scene.PATCHES, steps.MATCH: scene.SEGMENTS, steps.FIT: scene.SEGMENTS}


def with_reconstructions(job):
    """Wrap a worker job that returns a design so that the worker also rebuilds both
    garments from its panels: the reconstruction view then never computes on the GUI
    thread. The cache is filled on the GUI thread, when the result arrives (see
    :meth:`StepRunner.unwrap`)."""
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


class StepRunner:
    """The window's steps: Decompose, Find matches, Fit panels, and the task bar (progress,
    message, Cancel) every task run through ``w.runner`` shows."""

    def __init__(self, window):
        self.w = window
        self.task_text = ""
        runner = window.runner
        runner.started.connect(self._task_started)
        runner.progress.connect(self._task_progress)
        runner.finished.connect(self._task_finished)
        runner.failed.connect(self._task_failed)
        runner.cancelled.connect(self._task_cancelled)
        runner.succeeded.connect(lambda t, _: window.log.log(f"{t}: done in {runner.elapsed():.2f} s"))

    def step_enabled(self, step: str) -> bool:
        return not self.w.runner.busy() and steps.can_run(self.w.document.design, step)

    def run_step(self, step: str) -> None:
        w = self.w
        if not self.step_enabled(step):
            return
        fn = steps.ENGINE_FUNCTION[step]
        design = w.document.design
        title = steps.TITLES[step]

        def done(new: Design) -> None:
            undo.push(w.document, new, title)
            if MODE_AFTER.get(step) in scene.available_modes(new):
                w.set_mode(MODE_AFTER[step])
            if step == steps.FIT:
                w.show_tab(w.panel_canvas)

        w.runner.run(title, with_reconstructions(
            lambda progress, cancel: fn(design, progress=progress, cancel=cancel)), self.unwrap(done))

    def unwrap(self, on_result):
        """The ``done`` of a job wrapped by :func:`with_reconstructions`: keeps its
        reconstructions, then hands ``on_result`` the design."""
        def done(result):
            new, recon = result
            self.w._recon_cache.update(recon)
            on_result(new)

        return done

    def cancel_task(self) -> None:
        runner = self.w.runner
        if runner.busy():
            self._set_task_text(f"{runner.title()}: cancelling…")
            runner.cancel()

    def _task_started(self, title: str) -> None:
        w = self.w
        w.log.log(f"{title}…")
        w.notes.clear_notice()  # the designer moved on; and the bar needs the room
        self._set_task_text(title)
        # Determinate from the start: the busy animation repaints the window non-stop,
        # and with OpenGL viewports every repaint composes the whole window.
        w.progress_bar.setRange(0, 1000)
        w.progress_bar.setValue(0)
        for widget in (w.progress_label, w.progress_bar, w.cancel_button):
            widget.show()
        w.update_actions()

    def _task_progress(self, fraction: float, message: str) -> None:
        if fraction >= 0:  # unknown (-1): keep the bar where it is, the message says more
            self.w.progress_bar.setValue(int(round(1000 * min(max(fraction, 0.0), 1.0))))
        if message:
            self._set_task_text(f"{self.w.runner.title()}: {message}")

    def _set_task_text(self, text: str) -> None:
        self.task_text = text
        label = self.w.progress_label
        room = label.width() - label.contentsMargins().left() - label.contentsMargins().right() - 4
        label.setText(label.fontMetrics().elidedText(text, Qt.TextElideMode.ElideRight, room))
        label.setToolTip(text)

    def _task_finished(self, title: str) -> None:
        w = self.w
        for widget in (w.progress_label, w.progress_bar, w.cancel_button):
            widget.hide()
        w.update_actions()

    def _task_failed(self, title: str, message: str, details: str) -> None:
        self.w.log.log(f"{title} failed: {message}")
        show_error(self.w, f"{title} failed", message, details)

    def _task_cancelled(self, title: str) -> None:
        self.w.log.log(f"{title}: cancelled; the design is as it was")
        self.w.statusBar().showMessage(f"{title} cancelled.", 5000)
