"""Messages a designer reads: reading errors in plain words naming the garment and the
file, confirmations that the autosave and hovering do not overwrite, and progress text
that fits beside its bar."""

import threading

import pytest

import pyvistaqt  # noqa: E402,F401  (the gui extra: missing, these tests fail rather than skip)

from PySide6.QtWidgets import QApplication, QMessageBox  # noqa: E402

from reconfig_gui import messages, scene  # noqa: E402

pytestmark = pytest.mark.gui


@pytest.fixture
def window(tube_window):
    tube_window.notes.clear_notice()
    return tube_window


def test_plain_messages_drop_python_names():
    assert messages.plain("x.obj: cannot be read (ValueError: string or file could not be read)") == \
        "x.obj: cannot be read (string or file could not be read)"
    assert messages.plain("numpy.linalg.LinAlgError: singular matrix") == "singular matrix"
    assert messages.plain("Seam allowance: 2 cm is too wide") == "Seam allowance: 2 cm is too wide"


def test_a_bad_garment_file_is_explained_without_python_names(window, qtbot, tmp_path):
    w = window
    bad = tmp_path / "broken_skirt.obj"
    bad.write_text("v 1 2\nv x y z\nf 1 2 3\n")  # what a truncated export looks like
    with qtbot.waitSignal(w.runner.failed, timeout=30000):
        w.open_garments({"A": str(bad)})
    box = next(b for b in QApplication.topLevelWidgets() if isinstance(b, QMessageBox) and b.isVisible())
    text = box.text()
    box.close()
    assert text.startswith("Could not read garment A from broken_skirt.obj: the file is not a valid OBJ mesh ("), text
    assert "Error" not in text and "Traceback" not in text, text
    assert "ValueError" in box.detailedText()  # the technical report is still there on request


def test_confirmations_stay_visible_through_autosave_and_hover(window, qtbot, tmp_path):
    w = window
    with qtbot.waitSignal(w.runner.finished, timeout=60000):
        w.export(str(tmp_path / "out"), ["svg"])
    notice = w.notes.notice
    assert notice.isVisible() and w.notes.full_notice.startswith("Exported 1 file(s) to")
    # An autosave and a hover over a garment come next: the confirmation stays.
    w.settings_panel.set_value("beta", 2.5)
    assert w.autosaver.save_now()
    assert w.notes.autosave.isVisible() and w.notes.autosave.text().startswith("Autosaved")
    faces = scene.face_rows(w.document.design, "A", w.rows)
    w._on_face_hovered("A", int((faces == 0).nonzero()[0][0]), 0)
    assert w.statusBar().currentMessage().startswith("Garment A")
    assert notice.isVisible() and w.notes.full_notice.startswith("Exported")
    # Saving confirms the same way.
    path = tmp_path / "saved.json"
    assert w.save_session_to(str(path))
    assert w.notes.full_notice == f"Saved {path}" == notice.toolTip()


def test_progress_text_fits_beside_its_bar(window, qtbot):
    w = window
    release = threading.Event()
    long = "rebuilding both garments from the panels, " * 6

    def job(progress, cancel):
        progress(0.4, long)
        release.wait(20)
        return None

    w.run_task("A step with a long message", job)
    label, bar = w.progress_label, w.progress_bar
    try:
        qtbot.waitUntil(lambda: label.toolTip().endswith(long), timeout=10000)
        qtbot.waitUntil(lambda: bar.value() == 400, timeout=5000)
        assert label.isVisible() and bar.isVisible()
        # The text fits its label (elided, whole in the tooltip) and does not cover the bar.
        assert label.fontMetrics().horizontalAdvance(label.text()) <= label.contentsRect().width()
        assert label.text().endswith("…") and label.text().startswith("A step with a long message: rebuilding")
        assert not label.geometry().intersects(bar.geometry())
        assert bar.text() == "40%"  # the bar shows its percentage only
        assert w.statusBar().rect().contains(label.geometry()) and w.statusBar().rect().contains(bar.geometry())
    finally:
        release.set()
    qtbot.waitUntil(lambda: not w.runner.busy(), timeout=10000)
    assert not label.isVisible() and not bar.isVisible()


def test_opening_a_cad_size_garment_shows_the_remesh_time_and_cancel_stops_it(window, qtbot, tmp_path):
    import multiprocessing
    import time

    from meshes import grid_tube as tube, write_obj

    w = window
    before = w.garments["A"]
    path = write_obj(tmp_path / "cad_export.obj", *tube(150, 121))  # 36000 faces: remeshed in a child
    heard = []
    w.runner.progress.connect(lambda fraction, message: heard.append(message))
    w.open_garments({"A": str(path)})
    qtbot.waitUntil(lambda: any("remeshing to about" in m and m.endswith(" s") for m in heard), timeout=30000)
    asked = time.perf_counter()
    with qtbot.waitSignal(w.runner.cancelled, timeout=5000):
        w.runner.cancel()
    assert time.perf_counter() - asked < 2.0
    qtbot.waitUntil(lambda: not w.runner.busy(), timeout=5000)
    assert multiprocessing.active_children() == []
    assert w.garments["A"] is before
    assert any(m.startswith("A: ") for m in heard)


def test_a_garment_with_a_button_opens_repaired_and_the_log_says_so(window, qtbot, tmp_path):
    import numpy as np
    import trimesh

    from meshes import tube, write_obj

    w = window
    v, f = tube(0.16, 0.30, 0.55, 12, 32, y0=0.45)
    b = trimesh.creation.cylinder(radius=0.006, height=0.002, sections=48)
    b.apply_translation([0.0, 0.7, 0.25])
    path = write_obj(tmp_path / "skirt_with_button.obj", np.vstack([v, b.vertices]), np.vstack([f, b.faces + len(v)]))
    with qtbot.waitSignal(w.runner.finished, timeout=60000):
        w.open_garments({"A": str(path)})
    assert w.garments["A"].n_faces == len(f)
    log = w.log.toPlainText()
    assert "garment A: warning: repaired when opened" in log and "removed 1 small separate piece" in log, log
    assert w.notes.full_notice.startswith("Garment A: read with warnings")


def test_a_z_up_garment_opens_turned_unless_the_designer_says_y(window, qtbot, tmp_path):
    import numpy as np

    from meshes import tube, write_obj

    w = window
    v, f = tube(0.16, 0.30, 0.55, 12, 32, y0=0.45)
    path = write_obj(tmp_path / "skirt_zup.obj", v[:, [0, 2, 1]] * [1, -1, 1], f)  # (x, -z, y): Z-up
    with qtbot.waitSignal(w.runner.finished, timeout=60000):
        w.open_garments({"A": str(path)})
    assert w.garments["A"].up == "z" and np.allclose(w.garments["A"].vertices, v)
    assert "turned from z up" in w.log.toPlainText() and "stands along z" in w.log.toPlainText()
    with qtbot.waitSignal(w.runner.finished, timeout=60000):
        w.open_garments({"A": str(path)}, up="y")
    assert w.garments["A"].up == "y" and not np.allclose(w.garments["A"].vertices, v)


def test_a_recent_garment_opens_as_it_was_read_last_time(window, qtbot, tmp_path):
    """The designer's override (this Z-up looking file is y up, in cm) is what the recent
    files menu opens it with again, not a new guess."""
    import numpy as np

    from meshes import tube, write_obj
    from reconfig_gui.window_actions import open_recent

    w = window
    v, f = tube(0.16, 0.30, 0.55, 12, 32, y0=0.45)
    path = write_obj(tmp_path / "skirt_zup.obj", v[:, [0, 2, 1]] * [100, -100, 100], f)  # Z-up, in cm
    with qtbot.waitSignal(w.runner.finished, timeout=60000):
        w.open_garments({"A": str(path)}, "cm", up="y")
    first = w.garments["A"].vertices.copy()
    assert w.garments["A"].up == "y"
    w.garments["A"] = None
    with qtbot.waitSignal(w.runner.finished, timeout=60000):
        open_recent(w, "A", str(path))
    g = w.garments["A"]
    assert (g.up, g.units) == ("y", "cm") and np.array_equal(g.vertices, first)


def test_the_open_dialog_asks_units_and_up_axis(qapp, tmp_path):
    from PySide6.QtCore import QTimer
    from PySide6.QtWidgets import QComboBox, QFileDialog, QLineEdit

    from reconfig_gui.open_dialog import ask_garment_file

    path = tmp_path / "skirt.obj"
    path.write_text("v 0 0 0\n")

    def choose():
        dialog = QApplication.activeModalWidget()
        if not isinstance(dialog, QFileDialog):
            QTimer.singleShot(100, choose)  # not shown yet
            return
        dialog.findChild(QComboBox, "unitsCombo").setCurrentIndex(2)  # cm
        up = dialog.findChild(QComboBox, "upCombo")
        up.setCurrentIndex(up.findData("z"))
        dialog.findChild(QLineEdit, "fileNameEdit").setText(path.name)  # as typed: selectFile waits for the listing
        dialog.accept()

    QTimer.singleShot(300, choose)
    QTimer.singleShot(20000, lambda: isinstance(QApplication.activeModalWidget(), QFileDialog)
                      and QApplication.activeModalWidget().reject())  # never hang the suite
    assert ask_garment_file(None, "A", str(tmp_path)) == (str(path), "cm", "z")
