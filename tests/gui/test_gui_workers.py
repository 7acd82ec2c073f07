"""Step 2: engine work runs in a worker; the window stays responsive, shows progress,
cancels back to where it was, and reports errors as a plain message."""

import time

import numpy as np
import pytest

import pyvistaqt  # noqa: E402,F401  (the gui extra: missing, these tests fail rather than skip)

from PySide6.QtCore import Qt, QTimer  # noqa: E402
from PySide6.QtWidgets import QApplication, QMessageBox  # noqa: E402

from engine.errors import SettingsError  # noqa: E402
from engine.progress import check  # noqa: E402
from gui_helpers import make_window_factory, write_test_garments  # noqa: E402

pytestmark = pytest.mark.gui


@pytest.fixture(scope="module")
def window(qapp, tmp_path_factory):
    # One window (with a garment pair) for the module: windows are slow under software GL.
    tmp = tmp_path_factory.mktemp("workers")
    factory, cleanup = make_window_factory(None, tmp)
    yield factory(write_test_garments(tmp / "g"))
    cleanup()


def busy_job(seconds):
    def job(progress, cancel):
        t0 = time.perf_counter()
        x = 0
        while (t := time.perf_counter() - t0) < seconds:
            check(cancel)
            x += sum(range(3000))  # CPU work, holding the GIL in short slices
            time.sleep(0.002)
            progress(t / seconds, f"step {x % 97}")
        return x
    return job


def test_gui_thread_keeps_ticking_while_a_worker_runs(window, qtbot):
    w = window
    ticks = []
    timer = QTimer()
    timer.setInterval(20)
    timer.timeout.connect(lambda: ticks.append(time.perf_counter()))
    # The baseline: how the GUI thread ticks on this (shared, maybe busy) machine with no
    # worker, so the check is relative to it rather than to fixed milliseconds.
    timer.start()
    qtbot.wait(1000)
    timer.stop()
    idle_rate, idle_gap = (len(ticks) - 1) / (ticks[-1] - ticks[0]), np.diff(ticks).max()
    ticks.clear()
    timer.start()
    seen = []
    w.runner.progress.connect(lambda f, m: seen.append(f))
    job_s = 2.0
    with qtbot.waitSignal(w.runner.succeeded, timeout=15000):
        w.run_task("Busy job", busy_job(job_s))
        assert w.cancel_button.isVisible() and w.progress_bar.isVisible()
        assert not w.act_open["A"].isEnabled()  # nothing may change under a running step
    timer.stop()
    gaps = np.diff(ticks)
    rate = (len(ticks) - 1) / (ticks[-1] - ticks[0])
    # A job run on the GUI thread (or one holding the GIL) stops the ticks for the whole
    # job: seconds. Allowed: a few times the idle stall, at most a tenth of the job.
    allowed = min(max(0.1, 3 * idle_gap), 0.1 * job_s)
    assert gaps.max() < allowed, f"GUI thread stalled for {gaps.max() * 1000:.0f} ms (idle: {idle_gap * 1000:.0f} ms)"
    assert rate > 0.5 * idle_rate, (rate, idle_rate)
    assert seen and max(seen) > 0.5
    qtbot.waitUntil(lambda: not w.cancel_button.isVisible())
    assert w.act_open["A"].isEnabled()


def test_cancel_returns_to_previous_state(window, qtbot):
    w = window
    before, index = w.document.design, w.document.undo_stack.index()
    with qtbot.waitSignal(w.runner.cancelled, timeout=20000):
        w.run_step("decompose")  # the real step, cancelled at its next check
        qtbot.waitUntil(lambda: w.cancel_button.isVisible())
        qtbot.mouseClick(w.cancel_button, Qt.MouseButton.LeftButton)
    qtbot.waitUntil(lambda: not w.runner.busy())
    assert w.document.design is before
    assert w.document.undo_stack.index() == index
    assert not w.progress_bar.isVisible() and not w.cancel_button.isVisible()
    assert w.act_step["decompose"].isEnabled()
    assert "cancelled" in w.log.toPlainText()


def test_worker_error_is_a_plain_message(window, qtbot):
    w = window

    def failing(progress, cancel):
        raise SettingsError("30 patches is more than this garment can take; use at most 12.")

    with qtbot.waitSignal(w.runner.failed, timeout=10000):
        w.run_task("Decompose", failing)
    boxes = [b for b in QApplication.topLevelWidgets() if isinstance(b, QMessageBox) and b.isVisible()]
    assert boxes, "no error message shown"
    box = boxes[-1]
    assert box.text() == "30 patches is more than this garment can take; use at most 12."
    assert "Traceback" in box.detailedText()
    assert not box.isModal()
    box.close()
    qtbot.waitUntil(lambda: not w.runner.busy())
    assert w.act_open["A"].isEnabled()  # the window stays usable
