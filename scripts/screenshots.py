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
    from reconfig_gui.testing import tube_design, write_test_garments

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
    w.show_tab(w.undo_view)
    w._on_setting_changed("lam", 0.35)
    shot("07-stale-after-settings-change.png")
    w.ask_before_close = False
    w.close()
    return 0


if __name__ == "__main__":
    sys.exit(main())
