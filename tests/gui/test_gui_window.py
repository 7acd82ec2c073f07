"""Step 1: the window opens two garments side by side, really draws them, and closes
cleanly; loading errors reach the designer as a message naming the file."""

from pathlib import Path

import pytest

import pyvistaqt  # noqa: E402,F401  (the gui extra: missing, these tests fail rather than skip)

from PySide6.QtWidgets import QApplication, QMessageBox  # noqa: E402

from reconfig_gui import app as app_module  # noqa: E402
from reconfig_gui.recent import recent_files  # noqa: E402
from gui_helpers import delete_now, non_background_share, write_test_garments  # noqa: E402
from repo import ROOT

pytestmark = pytest.mark.gui


@pytest.fixture
def garments(tmp_path):
    return write_test_garments(tmp_path / "garments")


def test_window_shows_both_garments_reports_bad_files_and_closes_cleanly(make_window, garments, tmp_path, qtbot):
    w = make_window(garments)
    for side in "AB":
        view = w.views[side]
        img = view.screenshot()
        assert img.shape[0] > 100 and img.shape[1] > 100
        share = non_background_share(img)
        assert share > 0.05, f"viewport {side} looks blank ({share:.1%} non-background pixels)"
        assert w.garments[side].name in view.title()
    assert w.document.design is not None
    assert not w.document.is_dirty()  # nothing to save yet: the meshes are on disk
    assert {str(p.resolve()) for p in garments.values()} <= set(recent_files(w.qsettings))
    assert w.act_step["decompose"].isEnabled()
    assert not w.act_step["fit"].isEnabled()
    assert not w.act_export.isEnabled()

    # A damaged file: a message naming it, no traceback in sight, garment A unchanged.
    before = w.garments["A"]
    bad = tmp_path / "broken.obj"
    bad.write_text("this is not a mesh\n")
    with qtbot.waitSignal(w.runner.failed, timeout=30000):
        w.open_garments({"A": str(bad)})
    box = next(b for b in QApplication.topLevelWidgets() if isinstance(b, QMessageBox) and b.isVisible())
    assert "broken.obj" in box.text()
    assert "Traceback" not in box.text()  # only behind "Show Details..."
    box.close()
    assert w.act_open["A"].isEnabled()  # the window stays usable
    assert w.garments["A"] is before and non_background_share(w.views["A"].screenshot()) > 0.05

    w.ask_before_close = False
    assert w.close()
    assert w.views["A"]._closed and w.views["B"]._closed


def test_command_line_defaults(tmp_path):
    args = app_module.build_parser().parse_args(["a.obj", "b.obj", "--units", "cm"])
    assert app_module.initial_paths(args) == {"A": "a.obj", "B": "b.obj"}
    assert args.units == "cm"
    none = app_module.build_parser().parse_args([])
    # the bundled pair (resources/samples, in the checkout): the skirt and the crop top
    samples = ROOT / "resources" / "samples"
    assert (samples / "skirt.obj").is_file() and (samples / "crop_top.obj").is_file()
    paths = app_module.initial_paths(none)
    assert ({s: Path(p).resolve() for s, p in paths.items()}
            == {"A": samples / "skirt.obj", "B": samples / "crop_top.obj"})
    assert app_module.initial_paths(app_module.build_parser().parse_args(["a.obj"])) == {"A": "a.obj"}


def test_main_entry_point_opens_the_given_pair(garments, qapp, qtbot, tmp_path, monkeypatch):
    # The user's own settings and recovery folder stay untouched.
    monkeypatch.setenv("XDG_CONFIG_HOME", str(tmp_path / "config"))
    monkeypatch.setenv("XDG_DATA_HOME", str(tmp_path / "data"))
    # start() is main() without the event loop (qtbot runs it; app.quit() would end it
    # for every later test).
    _app, w = app_module.start([str(garments["A"]), str(garments["B"]), "--units", "m"])
    try:
        qtbot.waitUntil(lambda: not w.runner.busy() and all(v.has_mesh() for v in w.views.values()),
                        timeout=60000)
        assert "test_skirt" in w.views["A"].title() and "test_top" in w.views["B"].title()
        assert min(non_background_share(w.views[s].screenshot()) for s in "AB") > 0.05
    finally:
        w.ask_before_close = False
        w.close()
        delete_now([w])


def test_a_tests_windows_are_deleted_when_it_ends_not_in_the_next_tests_event_loop(qtbot, tmp_path):
    from gui_helpers import make_window_factory

    factory, cleanup = make_window_factory(qtbot, tmp_path)
    w = factory()
    gone = []
    w.destroyed.connect(lambda *_: gone.append(True))
    cleanup()
    assert gone
