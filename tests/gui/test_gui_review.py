"""Steps 3-7 on a small hand-made design: actions and staleness, viewport modes and
picking, the match table with undo, the panel canvas, metrics and sessions."""

import numpy as np
import pytest

import pyvistaqt  # noqa: E402,F401  (the gui extra: missing, these tests fail rather than skip)

from PySide6.QtCore import QPoint, Qt  # noqa: E402
from PySide6.QtWidgets import QMessageBox, QPushButton  # noqa: E402

from engine.model import ACCEPTED, REJECTED  # noqa: E402
from reconfig_gui import scene  # noqa: E402
from gui_helpers import non_background_share, tube_design  # noqa: E402

pytestmark = pytest.mark.gui


@pytest.fixture
def window(tube_window):
    return tube_window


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
    from engine.settings import SCHEMA

    w = window
    for step, fields in STEP_SETTINGS.items():
        box = w.settings_panel.groups[step]
        for name in (n for n in fields if SCHEMA[n].shown):
            editor = w.settings_panel.editors[name]
            assert box.isAncestorOf(editor), f"{name} is not in the {step} group"
    assert w.settings_panel.value("max_oversize") == pytest.approx(w.document.design.settings.max_oversize)
    w.settings_panel.set_value("max_oversize", 0.05)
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
    assert "accepted" in table.model.data(table.model.index(0, 0))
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
    assert values["Panels"] == "6"
    # Named for what they mean, the paper's symbol in the tooltip.
    assert values["Fabric reused"] == "81.0%" and values["Panel excess"] == "3%"
    assert values["Reconstruction error"].startswith("1.20%")
    tips = w.metrics_panel.tooltips()
    assert "R_A" in tips["Fabric reused"] and "D_p" in tips["Panel excess"] and "E_rec" in tips["Reconstruction error"]
    w.settings_panel.editors["beta"].setValue(2.0)
    assert w.document.is_dirty() and "*" in w.windowTitle()
    assert w.autosaver.save_now() and w.autosaver.has_recovery()
    path = tmp_path / "design.json"
    assert w.save_session_to(str(path))
    assert not w.document.is_dirty() and "*" not in w.windowTitle()
    assert not w.autosaver.has_recovery()
    w.document.reset(tube_design(n_matches=2))
    # The design was saved with one step of history (the beta edit): the window offers it.
    offered = []
    monkeypatch.setattr(QMessageBox, "question", lambda *a, **k: offered.append(a[1]) or QMessageBox.StandardButton.No)
    assert w.open_session(str(path))
    assert offered == ["Restore the undo history?"]
    assert w.document.design.settings.beta == 2.0 and len(w.rows) == 6
    assert not w.document.undo_stack.canUndo()  # declined: nothing to undo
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
    d = w.document.design
    assert scene.RECONSTRUCTION in scene.available_modes(d)
    before = {side: w.views[side].screenshot() for side in "AB"}  # the input mode's picture
    w.set_mode(scene.RECONSTRUCTION)
    assert w.mode == scene.RECONSTRUCTION, w.log.toPlainText()
    # The window catches a failed reconstruction and draws the input instead: prove it
    # drew the reconstruction (no error, the reconstruction's own mesh, another picture).
    assert w.view_errors == {"A": "", "B": ""}, w.view_errors
    assert "cannot show" not in w.log.toPlainText(), w.log.toPlainText()
    for side in "AB":
        rec_v, rec_f, _ = scene.reconstruction(d, side, full_excess=w.act_full_excess.isChecked())
        shown = w.views[side]._mesh
        g = scene.garment(d, side)
        assert shown.n_cells == len(rec_f) != g.n_faces
        assert shown.n_points == len(rec_v)
        # shown vertices are the reconstruction's, lifted a little off the garment
        assert np.abs(np.asarray(shown.points) - rec_v).max() < 0.01 * np.ptp(rec_v, axis=0).max()
        img = w.views[side].screenshot()
        assert non_background_share(img) > 0.03
        changed = (np.abs(img[..., :3].astype(int) - before[side][..., :3].astype(int)).sum(axis=2) > 24).mean()
        assert changed > 0.01, f"{side}: the reconstruction looks like the input ({changed:.3f} of pixels differ)"
    assert w.act_export.isEnabled()
    errors = []
    w.runner.failed.connect(lambda t, m, d: errors.append(m))
    with qtbot.waitSignal(w.runner.finished, timeout=60000):
        w.export(str(tmp_path), ["svg"])
    assert not errors, errors
    assert (tmp_path / "reconfig.svg").is_file()
    assert "exported svg" in w.log.toPlainText()


def test_recovery_file_is_offered_at_start(make_window, tmp_path, monkeypatch):
    from engine.files.design_io import save_design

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


def _click_region(qtbot, view, keys, row):
    """Click the middle of ``row``'s region (its faces facing the camera) in ``view``."""
    faces = np.flatnonzero(keys == row)
    centers = np.array([view.face_center(f) for f in faces])
    middle = np.median(centers[centers[:, 2] > 0], axis=0)
    face = faces[np.argmin(np.linalg.norm(centers - middle, axis=1))]
    x, y = view.project(view.face_center(face))
    widget = view.plotter
    qtbot.mouseClick(widget, Qt.MouseButton.LeftButton, pos=QPoint(x, widget.height() - y))


def test_review_keys_work_window_wide_right_after_a_click_in_a_3d_view(window, qtbot):
    from PySide6.QtWidgets import QApplication

    w = window
    w.activateWindow()  # window shortcuts need the active window, as a designer's is
    qtbot.waitUntil(lambda: QApplication.activeWindow() is w, timeout=5000)
    w.set_mode(scene.SEGMENTS)
    d = w.document.design
    view = w.views["A"]
    _click_region(qtbot, view, scene.face_rows(d, "A", w.rows), 0)
    qtbot.waitUntil(lambda: w.match_table.selected_rows() == [0], timeout=3000)
    focus = QApplication.focusWidget()
    assert not w.match_table.isAncestorOf(focus)  # the table does not have the focus
    qtbot.keyClick(focus, Qt.Key.Key_A)
    assert w.rows[0].status == ACCEPTED
    # R and L from the window itself, on a row picked in view B.
    _click_region(qtbot, w.views["B"], scene.face_rows(w.document.design, "B", w.rows), 1)
    qtbot.waitUntil(lambda: w.match_table.selected_rows() == [1], timeout=3000)
    qtbot.keyClick(QApplication.focusWidget(), Qt.Key.Key_L)
    assert w.rows[1].status == "locked"
    qtbot.keyClick(w, Qt.Key.Key_R)
    assert w.rows[1].status == REJECTED
    # Typing into a setting still types: the letter is the spin box's, not a decision.
    editor = w.settings_panel.editors["patches_a"]
    editor.setFocus()
    before = w.document.design
    qtbot.keyClick(editor, Qt.Key.Key_A)
    assert w.document.design is before


def _colours(w):
    """{(a, b): colour of the pair's swatch in the table} and {(a, b): its colour in view A}."""
    table = w.match_table.model
    swatch = {(r.a, r.b): table.data(table.index(i, 0), Qt.ItemDataRole.DecorationRole).name()
              for i, r in enumerate(w.rows)}
    d = w.document.design
    keys = scene.face_rows(d, "A", w.rows)
    _, _, rgb, _ = scene.mesh_for(d, "A", scene.SEGMENTS, w.rows)
    in_view = {(r.a, r.b): tuple(rgb[keys == i][0]) for i, r in enumerate(w.rows) if (keys == i).any()}
    return swatch, in_view


def test_match_colours_and_the_selection_follow_the_pairs_across_find_matches(window, qtbot):
    import dataclasses

    from engine.model import Match

    w = window
    w.set_mode(scene.SEGMENTS)
    w.match_table.select_row(2)
    before_swatch, before_view = _colours(w)
    assert len(set(before_swatch.values())) == len(before_swatch)
    # A re-solve as Find matches returns it: the same pairs in another order, one pair
    # gone (0, 0) and a new one (6, 6).
    d = w.document.design
    new_matches = [Match(m.a, m.b, m.distance) for m in reversed(d.matches) if m.a != 0] + [Match(6, 6, 0.2)]
    from reconfig_gui import undo

    undo.push(w.document, dataclasses.replace(d, matches=new_matches, panels=[]), "Find matches")
    after_swatch, after_view = _colours(w)
    for pair in set(before_swatch) & set(after_swatch):
        assert after_swatch[pair] == before_swatch[pair], pair
        if pair in before_view and pair in after_view:
            assert after_view[pair] == before_view[pair], pair
    survivors = {before_swatch[p] for p in after_swatch if p in before_swatch}
    assert after_swatch[(6, 6)] not in survivors  # a new pair gets a colour not in use
    assert len(set(after_swatch.values())) == len(after_swatch)
    # The selection stayed on pair (2, 2), now on another row, in the table and the views.
    row = next(i for i, r in enumerate(w.rows) if (r.a, r.b) == (2, 2))
    assert row != 2 and w.match_table.selected_rows() == [row]
    assert w.views["A"].highlighted() == {row}
    # A key now acts on the pair that is selected.
    w.match_table.request(ACCEPTED)
    assert any((m.a, m.b, m.status) == (2, 2, ACCEPTED) for m in w.document.design.decisions)
    # Undo back to the first solution: every pair has its first colour again.
    w.act_undo.trigger()
    w.act_undo.trigger()
    assert _colours(w)[0] == before_swatch
    # A real Find matches on the design keeps the colours of the pairs it keeps.
    with qtbot.waitSignal(w.runner.finished, timeout=60000):
        w.run_step("match")
    solved_swatch, _ = _colours(w)
    kept = set(solved_swatch) & set(before_swatch)
    assert all(solved_swatch[p] == before_swatch[p] for p in kept)


def test_lengths_in_the_designers_unit_areas_in_its_square_and_plain_words(window, qtbot):
    from PySide6.QtCore import Qt as _Qt

    from reconfig_gui import settings_dock

    w = window
    panel, table = w.settings_panel, w.match_table.model
    assert w.display_units.name == "cm"  # the default
    # Seam allowance: metres in the design, centimetres on screen, both ways.
    assert panel.labels["seam_allowance"].text() == "Seam allowance (cm)"
    assert panel.labels["min_edge"].text() == "Shortest panel edge (cm)"
    assert panel.editors["seam_allowance"].value() == pytest.approx(100 * w.document.design.settings.seam_allowance)
    panel.editors["seam_allowance"].setValue(1.5)
    assert w.document.design.settings.seam_allowance == pytest.approx(0.015)
    # Shares in percent.
    assert panel.labels["max_oversize"].text().endswith("(%)")
    assert panel.editors["max_oversize"].value() == pytest.approx(100 * w.document.design.settings.max_oversize)
    # Areas in cm², the header says so.
    seg = w.document.design.segments_a[w.rows[0].a]
    from reconfig_gui.match_table import AREA_A

    assert "cm²" in table.headerData(AREA_A, _Qt.Orientation.Horizontal)
    assert table.data(table.index(0, AREA_A)) == f"{seg.area * 1e4:,.0f}"
    # The designer's choice: millimetres, kept for the next window.
    w.act_units["mm"].trigger()
    assert panel.labels["seam_allowance"].text() == "Seam allowance (mm)"
    assert panel.editors["seam_allowance"].value() == pytest.approx(15.0)
    assert "mm²" in table.headerData(AREA_A, _Qt.Orientation.Horizontal)
    assert w.qsettings.value("units/length") == "mm"
    assert "mm²" in w.describe_face("A", int(w.document.design.segments_a[0].flattening.faces[0]), 0)
    # The export dialog speaks the same unit for the same seam allowance.
    from engine.export import FORMATS
    from reconfig_gui.export_dialog import ExportDialog

    dialog = ExportDialog(FORMATS, "", w, design=w.document.design, units=w.display_units)
    try:
        assert dialog.seam.suffix() == " mm" and dialog.seam.value() == pytest.approx(15.0)
        dialog.seam.setValue(12.0)
        assert dialog.options().seam_allowance_m == pytest.approx(0.012)
        assert dialog.fabric_width.suffix() == " mm" and dialog.options().fabric_width_mm == pytest.approx(1500.0)
    finally:
        dialog.done(0)
    w.act_units["cm"].trigger()
    assert w.document.design.settings.seam_allowance == pytest.approx(0.015)  # unchanged by the switch
    # Every setting explains itself on its label as on its box, in a designer's words.
    for name, label in panel.labels.items():
        assert label.toolTip() and label.toolTip() == panel.editors[name].toolTip(), name
        for jargon in ("turning distance", "paper's cost", "A2D", "log(", "Nelder"):
            assert jargon not in label.toolTip(), (name, jargon)
    assert all("(m)" not in settings_dock.SPECS[n].label for n in settings_dock.SPECS)


def test_the_undo_history_is_saved_with_the_design_and_offered_after_reopening(make_window, qtbot, tmp_path,
                                                                               monkeypatch):
    from reconfig_gui import history

    w = make_window()
    w.document.reset(tube_design())
    first = w.document.design
    w.settings_panel.editors["beta"].setValue(2.0)
    w.match_table.select_row(1)
    w.match_table.request(REJECTED)
    path = tmp_path / "skirt-top.json"
    assert w.save_session_to(str(path))
    w.history_writer.wait()  # written in the background
    assert history.folder_for(str(path)).is_dir() and history.count(str(path)) == 2
    w.document.reset(tube_design(n_matches=2))
    monkeypatch.setattr(QMessageBox, "question", lambda *a, **k: QMessageBox.StandardButton.Yes)
    assert w.open_session(str(path))
    # The History tab lists the steps of the last session; undo walks back through them.
    names = [w.undo_view.model().data(w.undo_view.model().index(i, 0)) for i in range(w.undo_view.model().rowCount())]
    assert names[1:] == ["Set Weight of size difference = 2", "Reject A1–B1"], names
    assert not w.document.is_dirty()  # as saved
    assert (1, 1, REJECTED) in {(m.a, m.b, m.status) for m in w.document.design.decisions}
    w.act_undo.trigger()
    assert not w.document.design.decisions and w.document.design.settings.beta == 2.0
    w.act_undo.trigger()
    assert w.document.design.settings.beta == first.settings.beta
    assert w.document.is_dirty()
    w.act_redo.trigger()
    w.act_redo.trigger()
    assert not w.document.is_dirty()
    # A design file written again elsewhere (here: by hand) has lost its history: not offered.
    from engine.files.design_io import save_design

    save_design(tube_design(n_matches=3), path)
    assert history.count(str(path)) == 0
    monkeypatch.setattr(QMessageBox, "question", lambda *a, **k: pytest.fail("offered a stale history"))
    assert w.open_session(str(path)) and len(w.rows) == 3 and not w.document.undo_stack.canUndo()


def test_a_second_save_writes_only_the_new_steps_of_the_history(tmp_path, monkeypatch):
    from reconfig_gui import history

    designs = [tube_design(n_matches=k) for k in (1, 2, 3)]
    path = tmp_path / "d.json"
    from engine.files.design_io import save_design

    save_design(designs[2], path)
    history.save(str(path), [("one", designs[0])])
    written = []
    real = history.save_design
    monkeypatch.setattr(history, "save_design", lambda d, p: written.append(d) or real(d, p))
    save_design(designs[2], path)
    history.save(str(path), [("one", designs[0]), ("two", designs[1])])
    assert written == [designs[1]]  # the first step was linked, not written again
    assert [len(d.matches) for _, d in history.load(str(path))] == [1, 2]
    # Only the last MAX_STEPS of a long session are kept (a real undo stack of the window's commands).
    from reconfig_gui import undo
    from reconfig_gui.document import Document

    doc = Document()
    doc.reset(designs[0])
    for i in range(history.MAX_STEPS + 3):
        undo.push(doc, tube_design(n_matches=1 + i % 5), f"step {i}")
    names = [t for t, _ in history.steps_of(doc.undo_stack)]
    assert names == [f"step {i}" for i in range(3, history.MAX_STEPS + 3)]


def test_save_and_export_refuse_unwritable_paths_at_once(window, monkeypatch):
    # The dialogs' paths are checked before anything is written or a worker starts.
    import reconfig_gui.export_runner as export_runner
    import reconfig_gui.file_commands as file_commands

    shown = []
    for module in (file_commands, export_runner):  # where saving and exporting tell their errors
        monkeypatch.setattr(module, "show_error",
                            lambda parent, title, message, details="": shown.append((title, message)))
    w = window
    assert not w.save_session_to("/proc/design.json")
    assert shown[-1][0] == "Cannot save the design" and "/proc" in shown[-1][1]
    w.export("/dev/null/patterns", ["svg"])
    assert not w.runner.busy()
    assert shown[-1][0] == "Cannot export" and "/dev/null is not a folder" in shown[-1][1]
