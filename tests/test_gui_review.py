"""Steps 3-7 on a small hand-made design: actions and staleness, viewport modes and
picking, the match table with undo, the panel canvas, metrics and sessions."""

import numpy as np
import pytest

pytest.importorskip("pyvistaqt")

from PySide6.QtCore import QPoint, Qt  # noqa: E402
from PySide6.QtWidgets import QMessageBox, QPushButton  # noqa: E402

from engine.model import ACCEPTED, REJECTED  # noqa: E402
from reconfig_gui import scene  # noqa: E402
from reconfig_gui.testing import make_window_factory, non_background_share, tube_design  # noqa: E402

pytestmark = pytest.mark.gui


@pytest.fixture
def make_window(qtbot, tmp_path):
    factory, cleanup = make_window_factory(qtbot, tmp_path)
    yield factory
    cleanup()


@pytest.fixture
def window(shared_window, qtbot):
    w = shared_window
    qtbot.waitUntil(lambda: not w.runner.busy())
    w.set_mode(scene.INPUT)
    w.document.reset(tube_design())
    w.match_table.select_row(-1)
    return w


def test_actions_follow_the_design(make_window):
    w = make_window()
    for step in ("decompose", "match", "fit"):
        assert not w.act_step[step].isEnabled()
    assert not w.act_export.isEnabled() and not w.act_save.isEnabled()
    w.document.reset(tube_design())
    assert w.act_step["match"].isEnabled()
    assert w.act_step["fit"].isEnabled()
    assert w.act_export.isEnabled()
    assert w.act_save.isEnabled()


def test_settings_change_marks_later_steps_stale_and_undoes(window, qtbot):
    w = window
    editor = w.settings_panel.editors["lam"]
    editor.setValue(0.5)
    assert w.document.design.settings.lam == 0.5
    assert "match" in w.document.design.stale and "fit" in w.document.design.stale
    assert w.stale_label.isVisible() and "Find matches" in w.stale_label.text()
    assert "out of date" in w.act_step["match"].text()
    assert "out of date" in w.match_table.header.text().lower()
    editor.setValue(0.6)  # consecutive edits of one setting are one undo step
    assert w.document.undo_stack.count() == 1
    w.act_undo.trigger()
    assert w.document.design.settings.lam == pytest.approx(0.2)
    assert not w.document.design.stale and not w.stale_label.isVisible()
    assert editor.value() == pytest.approx(0.2)


def test_every_step_setting_has_an_editor_in_its_group_and_the_oversize_limit_marks_fit_stale(window, qtbot):
    from engine.pipeline import STEP_SETTINGS

    w = window
    for step, fields in STEP_SETTINGS.items():
        box = w.settings_panel.groups[step]
        for name in fields:
            editor = w.settings_panel.editors[name]
            assert box.isAncestorOf(editor), f"{name} is not in the {step} group"
    editor = w.settings_panel.editors["max_oversize"]
    assert editor.value() == pytest.approx(w.document.design.settings.max_oversize)
    editor.setValue(0.05)
    assert w.document.design.settings.max_oversize == pytest.approx(0.05)
    assert w.document.design.stale == ["fit"]
    w.act_undo.trigger()
    assert w.document.design.settings.max_oversize == pytest.approx(0.10)


def test_modes_colour_both_views_and_click_selects_the_match(window, qtbot):
    w = window
    w.set_mode(scene.PATCHES)
    for side in "AB":
        img = w.views[side].screenshot()
        assert non_background_share(img) > 0.05
        assert len(np.unique(img.reshape(-1, 3) // 16, axis=0)) > 8  # several patch colours
    w.set_mode(scene.SEGMENTS)
    # Matched regions share a colour in both views.
    d = w.document.design
    ka, kb = scene.face_rows(d, "A", w.rows), scene.face_rows(d, "B", w.rows)
    va, fa, rgb_a, _ = scene.mesh_for(d, "A", scene.SEGMENTS, w.rows)
    _, _, rgb_b, _ = scene.mesh_for(d, "B", scene.SEGMENTS, w.rows)
    for row in range(len(w.rows)):
        assert (rgb_a[ka == row] == rgb_b[kb == row][0]).all()
    # Click the middle of row 1's region (front of the tube, facing the camera) in view A.
    view = w.views["A"]
    faces = np.flatnonzero(ka == 1)
    centers = np.array([view.face_center(f) for f in faces])
    middle = np.median(centers[centers[:, 2] > 0], axis=0)
    face = faces[np.argmin(np.linalg.norm(centers - middle, axis=1))]
    x, y = view.project(view.face_center(face))
    picked = []
    view.face_picked.connect(lambda f, k: picked.append((f, k)))
    widget = view.plotter
    qtbot.mouseClick(widget, Qt.MouseButton.LeftButton, pos=QPoint(x, widget.height() - y))
    qtbot.waitUntil(lambda: bool(picked), timeout=3000)
    assert picked[0][1] == 1, picked
    assert w.match_table.selected_rows() == [1]
    assert w.views["B"].highlighted() == {1} and w.views["A"].highlighted() == {1}
    img = w.views["B"].screenshot()
    assert non_background_share(img) > 0.05


def test_decisions_from_keys_and_buttons_are_undoable(window, qtbot):
    w = window
    table = w.match_table
    table.select_row(0)
    table.view.setFocus()
    qtbot.keyClick(table.view, Qt.Key.Key_A)
    assert (0, 0, ACCEPTED) in {(m.a, m.b, m.status) for m in w.document.design.decisions}
    assert "accepted" in table.model.data(table.model.index(0, 7))
    table.select_row(1)
    qtbot.mouseClick(table.findChild(QPushButton, f"button_{REJECTED}"), Qt.MouseButton.LeftButton)
    assert (1, 1, REJECTED) in {(m.a, m.b, m.status) for m in w.document.design.decisions}
    assert w.undo_view.model().rowCount() == 3  # "(opened)" + two actions
    w.act_undo.trigger()
    assert (1, 1) not in {(m.a, m.b) for m in w.document.design.decisions}
    w.act_redo.trigger()
    assert (1, 1, REJECTED) in {(m.a, m.b, m.status) for m in w.document.design.decisions}
    # A rejected pair claims no faces in the segment view.
    assert not (scene.face_rows(w.document.design, "A", w.rows) == 1).any()


def test_panel_canvas_draws_panels_and_drags_a_corner(window, qtbot):
    w = window
    w.show_tab(w.panel_canvas)
    canvas = w.panel_canvas
    qtbot.waitUntil(lambda: canvas.isVisible())
    assert len(canvas.items_by_panel) == len(w.document.design.panels)
    img = canvas.grab().toImage()
    arr = np.array([[img.pixelColor(x, y).lightness() for x in range(0, img.width(), 4)]
                    for y in range(0, img.height(), 4)])
    assert (np.abs(arr - arr[0, 0]) > 20).mean() > 0.03, "panel canvas looks blank"
    item = canvas.items_by_panel[0]
    assert item.handles  # corners are editable: the engine has set_panel_corners
    handle = item.handles[2]
    start = canvas.mapFromScene(handle.scenePos())
    before = w.document.design
    with qtbot.waitSignal(w.runner.finished, timeout=30000):
        qtbot.mousePress(canvas.viewport(), Qt.MouseButton.LeftButton, pos=start)
        qtbot.mouseMove(canvas.viewport(), start + QPoint(15, -10))
        qtbot.mouseMove(canvas.viewport(), start + QPoint(30, -20))
        qtbot.mouseRelease(canvas.viewport(), Qt.MouseButton.LeftButton, pos=start + QPoint(30, -20))
    assert w.document.design is not before, w.log.toPlainText()
    assert w.document.design.panels[0].edited
    assert not np.allclose(w.document.design.panels[0].corners, before.panels[0].corners)
    edited = w.document.design
    # the canvas's context menu: back to the optimiser
    with qtbot.waitSignal(w.runner.finished, timeout=30000):
        canvas.refit_requested.emit(0)
    assert not w.document.design.panels[0].edited, w.log.toPlainText()
    w.act_undo.trigger()
    assert w.document.design is edited
    w.act_undo.trigger()
    assert w.document.design is before


def test_metrics_and_sessions(make_window, qtbot, tmp_path, monkeypatch):
    w = make_window()  # its own window: this test closes it
    w.document.reset(tube_design())
    values = w.metrics_panel.values()
    assert values["Panels"] == "6" and "R_A (area reused)" in values
    w.settings_panel.editors["beta"].setValue(2.0)
    assert w.document.is_dirty() and "*" in w.windowTitle()
    assert w.autosaver.save_now() and w.autosaver.has_recovery()
    path = tmp_path / "design.json"
    assert w.save_session_to(str(path))
    assert not w.document.is_dirty() and "*" not in w.windowTitle()
    assert not w.autosaver.has_recovery()
    w.document.reset(tube_design(n_matches=2))
    assert w.open_session(str(path))
    assert w.document.design.settings.beta == 2.0 and len(w.rows) == 6
    # Closing over unsaved work asks; Cancel keeps the window open.
    w.settings_panel.editors["beta"].setValue(3.0)
    asked = []
    monkeypatch.setattr(QMessageBox, "question",
                        lambda *a, **k: asked.append(a) or QMessageBox.StandardButton.Cancel)
    assert not w.close()
    assert asked and w.isVisible()
    monkeypatch.setattr(QMessageBox, "question", lambda *a, **k: QMessageBox.StandardButton.Discard)
    assert w.close()
    assert w.views["A"]._closed and w.views["B"]._closed
    assert w.qsettings.value("window/state") is not None  # the layout comes back next time


def test_reconstruction_mode_and_export(window, qtbot, tmp_path):
    w = window
    assert scene.RECONSTRUCTION in scene.available_modes(w.document.design)
    w.set_mode(scene.RECONSTRUCTION)
    assert w.mode == scene.RECONSTRUCTION, w.log.toPlainText()
    for side in "AB":
        assert non_background_share(w.views[side].screenshot()) > 0.03
    assert w.act_export.isEnabled()
    errors = []
    w.runner.failed.connect(lambda t, m, d: errors.append(m))
    with qtbot.waitSignal(w.runner.finished, timeout=60000):
        w.export(str(tmp_path), ["svg"])
    assert not errors, errors
    assert (tmp_path / "reconfig.svg").is_file()
    assert "exported svg" in w.log.toPlainText()


def test_recovery_file_is_offered_at_start(make_window, tmp_path, monkeypatch):
    from engine.design_io import save_design

    save_design(tube_design(n_matches=3), tmp_path / "recovery" / "recovery-design.json")
    monkeypatch.setattr(QMessageBox, "question", lambda *a, **k: QMessageBox.StandardButton.Open)
    w = make_window()
    w.offer_recovery()
    assert w.document.design is not None and len(w.rows) == 3
    assert w.document.is_dirty()  # recovered work is unsaved work


def test_patch_views_show_the_layouts_smoothed_cut_not_the_input_vertices(window, qtbot):
    import dataclasses

    w = window
    w.set_mode(scene.PATCHES)  # the input vertices are on screen now
    d = w.document.design
    cut = d.garment_a.vertices + np.array([0.0, 0.001, 0.0])  # as if the cut had moved every vertex
    w.document.reset(dataclasses.replace(d, layout_a=dataclasses.replace(d.layout_a, vertices=cut)))
    w.set_mode(scene.INPUT)
    w.set_mode(scene.PATCHES)
    np.testing.assert_allclose(np.asarray(w.views["A"]._mesh.points), cut)
    np.testing.assert_allclose(np.asarray(w.views["B"]._mesh.points), d.garment_b.vertices)


def test_save_and_export_refuse_unwritable_paths_at_once(window, monkeypatch):
    # The dialogs' paths are checked before anything is written or a worker starts.
    import reconfig_gui.main_window as mw

    shown = []
    monkeypatch.setattr(mw, "show_error", lambda parent, title, message, details="": shown.append((title, message)))
    w = window
    assert not w.save_session_to("/proc/design.json")
    assert shown[-1][0] == "Cannot save the design" and "/proc" in shown[-1][1]
    w.export("/dev/null/patterns", ["svg"])
    assert not w.runner.busy()
    assert shown[-1][0] == "Cannot export" and "/dev/null is not a folder" in shown[-1][1]
