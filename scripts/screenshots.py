"""README screenshots of the real application, one per step, into docs/screenshots/.

Run under a (virtual) X server:  xvfb-run -a -s "-screen 0 1920x1200x24" .venv/bin/python scripts/screenshots.py
Uses the bundled sample pair when present and the engine's real steps; where a step
is not available (or fails) the review views are shown on a small hand-made design
instead, and the script says so.
"""

from __future__ import annotations

import argparse
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))
sys.path.insert(1, str(ROOT / "tests"))  # the test helpers: the hand-made design and garments

from PySide6.QtCore import QSettings  # noqa: E402
from PySide6.QtWidgets import QApplication  # noqa: E402


def wait(app, predicate, timeout=600.0):
    t0 = time.time()
    while not predicate():
        app.processEvents()
        time.sleep(0.02)
        if time.time() - t0 > timeout:
            raise TimeoutError("step did not finish in time")
    for _ in range(10):
        app.processEvents()


def main() -> int:
    p = argparse.ArgumentParser(description=__doc__)
    p.add_argument("garment_a", nargs="?")
    p.add_argument("garment_b", nargs="?")
    p.add_argument("--out", default=str(ROOT / "docs" / "screenshots"))
    p.add_argument("--hand-made", action="store_true", help="skip the engine steps; use the hand-made design")
    args = p.parse_args()
    out = Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    app = QApplication.instance() or QApplication(sys.argv[:1])
    from reconfig_gui import app as app_module, scene, steps
    from reconfig_gui.main_window import MainWindow
    from gui_helpers import tube_design, write_test_garments

    tmp = Path(tempfile.mkdtemp(prefix="reconfig-shots-"))
    w = MainWindow(qsettings=QSettings(str(tmp / "settings.ini"), QSettings.Format.IniFormat),
                   recovery_dir=tmp / "recovery")
    w.resize(1600, 1000)
    w.show()
    paths = {"A": args.garment_a, "B": args.garment_b} if args.garment_a and args.garment_b else {
        s: str(pth) for s, pth in zip("AB", app_module.DEFAULT_PAIR) if pth.is_file()}
    if len(paths) < 2:
        paths = {k: str(v) for k, v in write_test_garments(tmp).items()}
        print("sample pair not found: using generated test garments")
    w.open_garments(paths)
    wait(app, lambda: not w.runner.busy())

    def shot(name):
        for _ in range(5):
            app.processEvents()
        w.grab().save(str(out / name))
        print("wrote", out / name)

    shot("01-garments.png")
    real = not args.hand_made and w.document.design is not None
    for step, name, mode in ((steps.DECOMPOSE, "02-patches.png", scene.PATCHES),
                             (steps.MATCH, "03-matches.png", scene.SEGMENTS),
                             (steps.FIT, "04-panels.png", scene.SEGMENTS)):
        if not real:
            break
        if not w.step_enabled(step):
            print(f"{steps.TITLES[step]}: not available in this engine")
            real = False
            break
        failed = []
        w.runner.failed.connect(lambda t, m, d: failed.append(m))
        w.run_step(step)
        wait(app, lambda: not w.runner.busy())
        if failed:
            print(f"{steps.TITLES[step]} failed: {failed[0]}")
            real = False
            break
        w.set_mode(mode)
        if step == steps.FIT:
            w.show_tab(w.panel_canvas)
        shot(name)
    if not real:
        print("showing the review views on the hand-made design")
        w.document.reset(tube_design())
        w.set_mode(scene.PATCHES)
        shot("02-patches.png")
        w.set_mode(scene.SEGMENTS)
        shot("03-matches.png")
        w.show_tab(w.panel_canvas)
        shot("04-panels.png")
    w.match_table.select_row(1)
    shot("05-selected-match.png")
    if scene.RECONSTRUCTION in scene.available_modes(w.document.design):
        w.set_mode(scene.RECONSTRUCTION)
        shot("06-reconstruction.png")
    shot_hand_made_and_export(app, w, shot, wait, out)
    w.show_tab(w.undo_view)
    w._on_setting_changed("lam", 0.35)
    shot("07-stale-after-settings-change.png")
    w.ask_before_close = False
    w.close()
    return 0


def shot_hand_made_and_export(app, w, shot, wait, out: Path) -> None:
    """08: two neighbouring patches of A made into a hand-made segment (outlined), two
    more selected (tinted), the hover text in the status bar; 09: the export dialog."""
    import numpy as np
    from PySide6.QtCore import QTimer

    from engine.segments.patch_graph import patch_adjacency
    from reconfig_gui import scene

    d = w.document.design
    if d is None or d.layout_a is None:
        return
    w.match_table.select_row(-1)
    w._on_row_selected(-1)
    w.set_mode(scene.PATCHES)
    view = w.views["A"]
    g, lay = d.garment_a, d.layout_a
    centres = g.vertices[g.faces].mean(axis=1)
    xy = np.array([view.project(c) for c in centres])
    mid = np.array(view.plotter.renderer.GetSize()) / 2
    front = centres[:, 2] >= np.percentile(centres[:, 2], 60)
    face = int(np.argmin(np.linalg.norm(xy - mid, axis=1) + 1e6 * ~front))
    adj = patch_adjacency(g, lay.face_patch)
    first = int(lay.face_patch[face])
    pairs = [(first, n) for n in sorted(adj[first])]
    failed = []
    w.runner.failed.connect(lambda t, m, det: failed.append(m))
    for pair in pairs[:3]:
        failed.clear()
        w.select_patches("A", pair)
        w.make_candidate_segment()
        wait(app, lambda: not w.runner.busy())
        for box in app.topLevelWidgets():
            if box.objectName() == "errorBox":
                box.close()
        if not failed:
            print("hand-made segment from patches", pair)
            break
        print("patches", pair, "->", failed[0])
    # a second group, lower down the front, selected but not yet made into a segment
    lower = int(np.argmin(np.linalg.norm(xy - (mid[0], mid[1] * 0.5), axis=1) + 1e6 * ~front))
    second = int(lay.face_patch[lower])
    if second not in pairs[0]:
        facing = {int(lay.face_patch[f]) for f in np.flatnonzero(front)}
        near = [n for n in sorted(adj[second]) if n in facing and n not in pairs[0]]
        w.select_patches("A", [second] + near[:1])
    view.hover_at(*view.project(centres[face]))
    shot("08-hand-made-segment.png")
    w.clear_patch_selection()
    if not d.panels or not w.act_export.isEnabled():
        return

    def interact():
        dialog = w.export_dialog
        wait(app, lambda: dialog.plan is not None or bool(dialog.last_error), 300)
        dialog.grab().save(str(out / "09-export-dialog.png"))
        print("wrote", out / "09-export-dialog.png")
        dialog.reject()

    QTimer.singleShot(0, interact)
    w.ask_export()


if __name__ == "__main__":
    sys.exit(main())
