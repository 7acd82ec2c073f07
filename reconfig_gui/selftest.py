"""``reconfig-gui --selftest``: proves an installed (or frozen) application really works.

It starts the application the way ``reconfig-gui`` does (``startup.start``: QApplication,
main window, opening the bundled garment pair), runs Decompose, Find matches and Fit
panels through the window's own step actions (the same engine calls, worker thread and
progress path a designer uses) with small settings, checks that both viewports really
drew and that pymeshlab's repair filters load, saves the design with
``engine.files.design_io.save_design`` into a temporary folder, reads it back and compares.
Prints a short summary; returns 0 on success, 1 on any failure (message on stderr). A
watchdog ends the process (exit 3) after RECONFIG_SELFTEST_TIMEOUT seconds (300).

The user's own settings, recent files and recovery folder are never touched: Qt is
pointed (XDG_* variables) at folders inside the temporary folder.
"""

from __future__ import annotations

import dataclasses
import os
import sys
import tempfile
import threading
import time
import traceback
from pathlib import Path
from typing import Callable, Optional

from . import startup

# Small settings: the whole run takes well under a minute on the bundled pair.
SELFTEST_SETTINGS = dict(patches_a=8, patches_b=8, segment_max=3, candidate_cap=60, time_limit=20.0,
                         fit_iterations=150, fit_restarts=1)
TIMEOUT_S = float(os.environ.get("RECONFIG_SELFTEST_TIMEOUT", "300"))
STEP_TIMEOUT_S = max(TIMEOUT_S - 15, 10)  # before the watchdog: names the step that hung


class SelftestError(RuntimeError):
    pass


def _say(text: str) -> None:
    print(f"selftest: {text}", flush=True)


def _start_watchdog(timeout_s: float) -> threading.Timer:
    """Hard stop: even a GUI thread stuck in native code cannot hang the self-test."""

    def fire():
        sys.stderr.write(f"selftest: FAILED: timed out after {timeout_s:.0f} s (watchdog)\n")
        sys.stderr.flush()
        sys.stdout.flush()
        os._exit(3)

    timer = threading.Timer(timeout_s, fire)
    timer.daemon = True
    timer.start()
    return timer


def _wait(app, predicate: Callable[[], bool], timeout_s: float, what: str) -> None:
    from PySide6.QtCore import QEventLoop

    end = time.monotonic() + timeout_s
    while not predicate():
        if time.monotonic() > end:
            raise SelftestError(f"{what}: not done after {timeout_s:.0f} s")
        app.processEvents(QEventLoop.ProcessEventsFlag.AllEvents, 50)
        time.sleep(0.01)


def _bundled_pair(args) -> dict:
    given = {s: p for s, p in (("A", getattr(args, "garment_a", None)), ("B", getattr(args, "garment_b", None))) if p}
    if len(given) == 2:
        return given
    paths = {s: str(p) for s, p in zip("AB", startup.DEFAULT_PAIR)}
    missing = [p for p in paths.values() if not Path(p).is_file()]
    if missing:
        raise SelftestError(f"bundled sample garments not found: {', '.join(missing)}")
    return paths


def _drawn_share(img) -> float:
    """Share of pixels that differ from the background (the corner pixel)."""
    import numpy as np

    img = np.asarray(img)[..., :3].astype(int)
    return float((np.abs(img - img[0, 0]).sum(axis=2) > 24).mean())


def _check_pymeshlab(garment) -> None:
    """Mesh repair (what opening a damaged garment runs): pymeshlab and its filter
    plug-ins, which a frozen build can lose."""
    import pymeshlab

    from engine.mesh.repair import repair_mesh

    n = pymeshlab.plugin_number()
    ms = pymeshlab.MeshSet()
    missing = [f for f in ("meshing_isotropic_explicit_remeshing", "meshing_repair_non_manifold_edges",
                           "meshing_remove_duplicate_vertices") if not hasattr(ms, f)]
    if n < 10 or missing:
        raise SelftestError(f"pymeshlab: {n} filter plug-ins loaded, missing filters: {missing}")
    v, f = repair_mesh(garment.vertices, garment.faces)
    if len(f) < 0.9 * garment.n_faces:
        raise SelftestError(f"pymeshlab: repairing {garment.name} left {len(f)} of {garment.n_faces} faces")
    _say(f"pymeshlab: {n} plug-ins, repair of {garment.name} kept {len(f)} faces")


def _run(args, tmp: Path) -> str:
    from engine.files.design_io import load_design, save_design

    from . import steps

    t_start = time.perf_counter()
    paths = _bundled_pair(args)
    units = getattr(args, "units", "auto")
    # The user's settings, recent files and recovery folder stay untouched: Qt finds them
    # through these variables (QSettings, QStandardPaths).
    for var, sub in (("XDG_CONFIG_HOME", "config"), ("XDG_DATA_HOME", "data"), ("XDG_STATE_HOME", "state")):
        os.environ[var] = str(tmp / sub)
    # The application's own start-up: QApplication, icon, main window, opening the
    # garments (the reading runs in a worker; its result is applied when events run).
    app, window = startup.start([paths["A"], paths["B"], "--units", units])
    window.ask_before_close = False
    # The settings a new design takes (applied when both garments are read).
    window.settings = dataclasses.replace(window.settings, **SELFTEST_SETTINGS)
    errors = []
    window.runner.failed.connect(lambda title, message, details: errors.append((title, message, details)))
    try:
        window.show()
        _wait(app, window.isVisible, 30, "showing the main window")
        _wait(app, lambda: not window.runner.busy() and (errors or window.document.design is not None),
              STEP_TIMEOUT_S, "opening the garments")
        if errors:
            raise SelftestError(f"opening the garments failed: {errors[0][1]}\n{errors[0][2]}")
        design = window.document.design
        for side in "AB":
            if not window.views[side].has_mesh():
                raise SelftestError(f"viewport {side} shows no mesh")
        got = {k: getattr(design.settings, k) for k in SELFTEST_SETTINGS}
        if got != SELFTEST_SETTINGS:
            raise SelftestError(f"the design did not take the self-test settings: {got}")
        _say(f"opened {design.garment_a.name} ({design.garment_a.n_faces} faces) and "
             f"{design.garment_b.name} ({design.garment_b.n_faces} faces)")

        for step in steps.ORDER:
            if not window.step_enabled(step):
                raise SelftestError(f"step '{steps.TITLES[step]}' is not available in the window")
            before = window.document.design
            t0 = time.perf_counter()
            window.act_step[step].trigger()  # what the toolbar button does
            _wait(app, lambda: not window.runner.busy(), STEP_TIMEOUT_S, steps.TITLES[step])
            if errors:
                raise SelftestError(f"{steps.TITLES[step]} failed: {errors[0][1]}\n{errors[0][2]}")
            after = window.document.design
            if after is before or not steps.done(after, step):
                raise SelftestError(f"{steps.TITLES[step]} left no result")
            dt = time.perf_counter() - t0
            if step == steps.DECOMPOSE:
                _say(f"decompose: {after.layout_a.n_patches} + {after.layout_b.n_patches} patches, "
                     f"{len(after.segments_a)} + {len(after.segments_b)} candidates ({dt:.1f} s)")
            elif step == steps.MATCH:
                status = after.ip.status if after.ip is not None else "?"
                _say(f"match: {len(after.matches)} pairs, program {status} ({dt:.1f} s)")
            else:
                r_a = after.metrics.get("R_A", float("nan"))
                _say(f"fit: {len(after.panels)} panels, R_A {r_a:.3f} ({dt:.1f} s)")

        design = window.document.design
        for side in "AB":  # VTK really drew the result (OpenGL works)
            share = _drawn_share(window.views[side].screenshot())
            if share < 0.02:
                raise SelftestError(f"viewport {side} looks blank ({share:.1%} of pixels drawn)")
        _check_pymeshlab(design.garment_a)
        if not design.panels or len(design.panels) != len(design.matches):
            raise SelftestError(f"{len(design.panels)} panels for {len(design.matches)} matches")
        out = tmp / "selftest-design.json"
        save_design(design, out)
        back = load_design(out)
        checks = {
            "segments A": (len(back.segments_a), len(design.segments_a)),
            "segments B": (len(back.segments_b), len(design.segments_b)),
            "matches": (len(back.matches), len(design.matches)),
            "panels": (len(back.panels), len(design.panels)),
            "faces A": (back.garment_a.n_faces, design.garment_a.n_faces),
        }
        bad = [f"{k}: {a} read back, {b} saved" for k, (a, b) in checks.items() if a != b]
        if bad:
            raise SelftestError("the saved design does not read back: " + "; ".join(bad))
        _say(f"saved and read back {out.name} ({out.stat().st_size // 1024} KiB)")
    finally:
        deleted = _close_and_delete(app, window)
    if not deleted:
        raise SelftestError("the main window was closed but not deleted: its views and GL contexts would outlive "
                            "the session")
    _say("closed and deleted the main window")
    return f"OK in {time.perf_counter() - t_start:.1f} s"


def _close_and_delete(app, window) -> bool:
    """Close the window and delete it here and now (True when it is gone). deleteLater
    alone leaves the deletion to an event loop that the self-test never runs
    (processEvents does not run deferred deletions): the window, its interactors and GL
    contexts would live on past the temporary folder, to be torn down at interpreter
    exit in whatever order."""
    from PySide6.QtCore import QCoreApplication, QEvent

    gone = []
    window.destroyed.connect(lambda *_: gone.append(True))
    window.close()
    window.deleteLater()
    app.processEvents()
    QCoreApplication.sendPostedEvents(None, QEvent.Type.DeferredDelete)
    return bool(gone)


def run_selftest(args=None) -> int:
    """Entry point of ``--selftest``; ``args`` is the application's parsed command line."""
    watchdog = _start_watchdog(TIMEOUT_S)
    frozen = " (frozen)" if getattr(sys, "frozen", False) else ""
    _say(f"reconfig{frozen}, Python {sys.version.split()[0]}, platform {sys.platform}")
    try:
        with tempfile.TemporaryDirectory(prefix="reconfig-selftest-") as tmp:
            summary = _run(args, Path(tmp))
    except SelftestError as exc:
        sys.stderr.write(f"selftest: FAILED: {exc}\n")
        return 1
    except BaseException as exc:  # noqa: BLE001 - any failure is a failed self-test
        sys.stderr.write(f"selftest: FAILED: {exc.__class__.__name__}: {exc}\n{traceback.format_exc()}")
        return 1
    finally:
        watchdog.cancel()
    _say(summary)
    return 0


def main(argv: Optional[list] = None) -> int:
    """``python -m reconfig_gui.selftest`` (same as ``reconfig-gui --selftest``)."""
    args, _ = startup.build_parser().parse_known_args(argv)
    return run_selftest(args)


if __name__ == "__main__":
    sys.exit(main())
