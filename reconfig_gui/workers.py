"""Running engine calls off the GUI thread, with progress and cancel.

One task at a time (the steps depend on each other). The engine reports progress from
the worker thread through a plain callback; we turn it into a Qt signal, which Qt
delivers on the GUI thread (queued), so no widget is ever touched from the worker.
Cancel sets the engine's CancelToken; the step raises ``Cancelled`` at its next check.
"""

from __future__ import annotations

import time
import traceback
from typing import Any, Callable, Optional

from PySide6.QtCore import QObject, QThreadPool, Signal
from superqt.utils import create_worker

from engine.errors import Cancelled, ReconfigError
from engine.progress import CancelToken

from . import messages

# At most one progress report per this many seconds reaches the GUI thread.
PROGRESS_INTERVAL_S = 0.25

TaskFn = Callable[[Callable, CancelToken], Any]  # fn(progress, cancel) -> result


class TaskRunner(QObject):
    """Starts tasks on the global thread pool and reports back on the GUI thread.

    Signals: started(title); progress(fraction or -1 when unknown, message);
    succeeded(title, result); failed(title, message, details); cancelled(title);
    finished(title) after any of the three.
    """

    started = Signal(str)
    progress = Signal(float, str)
    succeeded = Signal(str, object)
    failed = Signal(str, str, str)
    cancelled = Signal(str)
    finished = Signal(str)

    def __init__(self, parent: Optional[QObject] = None):
        super().__init__(parent)
        self._worker = None
        self._token: Optional[CancelToken] = None
        self._title = ""
        self._on_result: Optional[Callable[[Any], None]] = None
        self._t0 = 0.0

    def busy(self) -> bool:
        return self._worker is not None

    def title(self) -> str:
        return self._title

    def run(self, title: str, fn: TaskFn, on_result: Optional[Callable[[Any], None]] = None) -> None:
        """Run ``fn(progress, cancel)`` in a worker; ``on_result(result)`` on the GUI thread."""
        if self.busy():
            raise RuntimeError(f"'{self._title}' is still running")
        self._title, self._on_result = title, on_result
        self._token = token = CancelToken()
        self._t0 = time.perf_counter()

        last = [0.0]

        def report(fraction, message=""):
            # Called on the worker thread: only emit, never touch widgets. Throttled, so
            # a step reporting in a tight loop cannot flood the GUI thread's event queue.
            now = time.perf_counter()
            if now - last[0] < PROGRESS_INTERVAL_S and not (fraction is not None and fraction >= 1.0):
                return
            last[0] = now
            self.progress.emit(-1.0 if fraction is None else float(fraction), str(message))

        # _ignore_errors: we handle errored ourselves (else superqt re-raises in the GUI thread).
        self._worker = create_worker(fn, report, token, _start_thread=False, _ignore_errors=True)
        self._worker.returned.connect(self._returned)
        self._worker.errored.connect(self._errored)
        self._worker.finished.connect(self._finished)
        self.started.emit(title)
        self._worker.start()

    def cancel(self) -> None:
        if self._token is not None:
            self._token.set()

    def elapsed(self) -> float:
        return time.perf_counter() - self._t0

    def _returned(self, result) -> None:
        callback = self._on_result
        try:
            if callback is not None:
                callback(result)
            self.succeeded.emit(self._title, result)
        except Exception as exc:  # a bug in applying the result must not kill the window
            self.failed.emit(self._title, f"{self._title}: could not show the result ({exc}).",
                             "".join(traceback.format_exception(exc)))

    def _errored(self, exc: BaseException) -> None:
        if isinstance(exc, Cancelled) or (self._token is not None and self._token.is_set()
                                          and isinstance(exc, ReconfigError)):
            self.cancelled.emit(self._title)
            return
        details = "".join(traceback.format_exception(exc))
        if isinstance(exc, ReconfigError):
            message = messages.plain(str(exc))  # the engine's words, less any Python names
        else:
            message = messages.unexpected(self._title, exc)
        self.failed.emit(self._title, message, details)

    def _finished(self) -> None:
        title = self._title
        self._worker = None
        self._token = None
        self._on_result = None
        self.finished.emit(title)

    def shutdown(self, timeout_ms: int = 5000) -> None:
        """Cancel the running task and wait for the pool, so no thread outlives the window."""
        self.cancel()
        QThreadPool.globalInstance().waitForDone(timeout_ms)
