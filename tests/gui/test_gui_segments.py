"""Designer-drawn segments (shift-click patches, Make candidate segment), the hover text
and linked cameras, on the real window with a small hand-made design."""

import numpy as np
import pytest

import pyvistaqt  # noqa: E402,F401  (the gui extra: missing, these tests fail rather than skip)

from PySide6.QtCore import QPoint, Qt  # noqa: E402
from PySide6.QtWidgets import QApplication, QMenu, QMessageBox, QToolTip  # noqa: E402

from reconfig_gui import scene  # noqa: E402
from gui_helpers import non_background_share  # noqa: E402

pytestmark = pytest.mark.gui


@pytest.fixture
def window(tube_window):
    tube_window.act_link_cameras.setChecked(False)
    tube_window.clear_patch_selection()
    return tube_window


def front_face_of_patch(w, side, patch):
    """A face of ``patch`` in the middle of its visible (front, z > 0) part."""
    view = w.views[side]
    lay = scene.layout(w.document.design, side)
    faces = np.flatnonzero(lay.face_patch == patch)
    centers = np.array([view.face_center(f) for f in faces])
    front = centers[:, 2] > 0
    middle = np.median(centers[front], axis=0)
    return int(faces[np.argmin(np.linalg.norm(centers - middle, axis=1) + 1e3 * ~front)])


def click_face(qtbot, w, side, face, shift=False):
    view = w.views[side]
    x, y = view.project(view.face_center(face))
    widget = view.plotter
    mods = Qt.KeyboardModifier.ShiftModifier if shift else Qt.KeyboardModifier.NoModifier
    qtbot.mouseClick(widget, Qt.MouseButton.LeftButton, mods, QPoint(x, widget.height() - y))
    QApplication.processEvents()


# First in the module: QTest's synthetic mouse moves stop reaching a widget once a popup
# menu has been shown and closed (until the next click); real X pointer events are unaffected.
def test_hover_names_match_area_and_distance(window, qtbot):
    w = window
    w.set_mode(scene.SEGMENTS)
    view = w.views["A"]
    face = front_face_of_patch(w, "A", 1)
    x, y = view.project(view.face_center(face))
    # a real mouse move over the viewport; the text comes once the mouse rests
    QToolTip.hideText()
    qtbot.mouseMove(view.plotter, QPoint(x + 3, view.plotter.height() - y + 3))
    qtbot.wait(50)
    qtbot.mouseMove(view.plotter, QPoint(x, view.plotter.height() - y))
    qtbot.waitUntil(lambda: "match" in w.hover_text, timeout=3000)
    text = w.statusBar().currentMessage()
    row = w.rows[1]
    seg = w.document.design.segments_a[row.a]
    assert "match 2" in text and f"segment A{row.a}" in text
    assert f"shape difference {row.distance:.3f}" in text
    assert f"{seg.area * 1e4:.0f} cm²" in text
    # in Patches mode the patch and its own area come first
    w.set_mode(scene.PATCHES)
    view.hover_at(x, y)
    lay = w.document.design.layout_a
    area = float(w.garments["A"].face_areas()[lay.face_patch == 1].sum())
    assert f"patch 1: area {area * 1e4:.0f} cm²" in w.statusBar().currentMessage()


def test_shift_click_patches_and_make_a_candidate_segment(window, qtbot):
    w = window
    w.set_mode(scene.PATCHES)
    assert not w.act_make_segment.isEnabled()  # nothing selected yet
    click_face(qtbot, w, "A", front_face_of_patch(w, "A", 0))
    click_face(qtbot, w, "A", front_face_of_patch(w, "A", 1), shift=True)
    assert w.selected_patches() == ("A", [0, 1])
    assert w.act_make_segment.isEnabled()
    # the selection is tinted in the view
    lay = w.document.design.layout_a
    assert set(w.views["A"].marked_faces()) == set(np.flatnonzero(np.isin(lay.face_patch, [0, 1])))
    # shift-click again takes a patch out, and back in
    click_face(qtbot, w, "A", front_face_of_patch(w, "A", 1), shift=True)
    assert w.selected_patches() == ("A", [0])
    click_face(qtbot, w, "A", front_face_of_patch(w, "A", 1), shift=True)

    # the viewport's context menu (a right click without drag) offers the action
    view = w.views["A"]
    x, y = view.project(view.face_center(front_face_of_patch(w, "A", 0)))
    qtbot.mouseClick(view.plotter, Qt.MouseButton.RightButton, pos=QPoint(x, view.plotter.height() - y))
    qtbot.waitUntil(lambda: w.context_menu is not None and w.context_menu.isVisible(), timeout=3000)
    menu = w.context_menu
    assert isinstance(menu, QMenu) and w.act_make_segment in menu.actions()
    before = w.document.design
    n_before = len(before.segments_a)
    with qtbot.waitSignal(w.runner.finished, timeout=60000):  # click the menu item
        qtbot.mouseClick(menu, Qt.MouseButton.LeftButton, pos=menu.actionGeometry(w.act_make_segment).center())
    new = w.document.design
    assert new is not before, w.log.toPlainText()
    assert len(new.segments_a) == n_before + 1
    seg = new.segments_a[-1]
    assert seg.hand_made and tuple(seg.patches) == (0, 1)
    assert seg.area == pytest.approx(float(w.garments["A"].face_areas()[np.isin(lay.face_patch, [0, 1])].sum()),
                                     rel=1e-6)
    assert f"hand-made segment A{seg.id} added" in w.log.toPlainText()
    assert w.selected_patches() == (None, [])  # used up
    # the new segment is outlined in the view
    assert any(set(g) == set(seg.flattening.faces) for g in w.views["A"].outlines())
    assert non_background_share(w.views["A"].screenshot()) > 0.05
    # undoable
    assert "Make segment A" in w.document.undo_stack.text(w.document.undo_stack.index() - 1)
    w.act_undo.trigger()
    assert w.document.design is before and len(w.document.design.segments_a) == n_before
    assert not w.views["A"].outlines()
    w.act_redo.trigger()
    assert w.document.design is new


def test_patches_that_do_not_touch_give_a_clear_message(window, qtbot):
    w = window
    w.set_mode(scene.PATCHES)
    # patch 0 (upper band, first quarter) and 5 (lower band, second quarter) meet at a corner only
    click_face(qtbot, w, "B", front_face_of_patch(w, "B", 0))
    click_face(qtbot, w, "B", front_face_of_patch(w, "B", 5), shift=True)
    assert w.selected_patches() == ("B", [0, 5])
    before = w.document.design
    failures = []
    w.runner.failed.connect(lambda t, m, d: failures.append(m))
    with qtbot.waitSignal(w.runner.finished, timeout=60000):
        w.act_make_segment.trigger()
    assert w.document.design is before
    assert failures and "not connected" in failures[0]
    boxes = [b for b in QApplication.topLevelWidgets() if isinstance(b, QMessageBox) and b.isVisible()]
    assert any("not connected" in b.text() for b in boxes), [b.text() for b in boxes]
    for b in boxes:
        b.close()
    assert w.selected_patches() == ("B", [0, 5])  # kept, to fix it


def test_linked_cameras_follow_each_other(window, qtbot):
    w = window
    a, b = w.views["A"], w.views["B"]
    w.reset_cameras()
    start_b = b.camera_state()
    # unlinked: turning A leaves B alone
    a.plotter.camera.Azimuth(30)
    a.plotter.render()
    assert b.camera_state() == start_b
    w.act_link_cameras.trigger()
    assert w.act_link_cameras.isChecked()

    def direction(view):
        pos, focal = (np.array(v) for v in view.camera_state()[:2])
        return pos - focal

    assert np.allclose(direction(a), direction(b), atol=1e-6)
    # a real drag in A turns B the same way
    widget = a.plotter
    c = QPoint(widget.width() // 2, widget.height() // 2)
    before = direction(b)
    qtbot.mouseClick(widget, Qt.MouseButton.LeftButton, pos=QPoint(5, 5))  # see the note above the hover test
    qtbot.mousePress(widget, Qt.MouseButton.LeftButton, pos=c)
    for dx in range(10, 90, 10):
        qtbot.mouseMove(widget, c + QPoint(dx, 0))
    qtbot.mouseRelease(widget, Qt.MouseButton.LeftButton, pos=c + QPoint(80, 0))
    qtbot.waitUntil(lambda: not np.allclose(direction(b), before, atol=1e-6), timeout=3000)
    assert np.allclose(direction(a), direction(b), atol=1e-6)
    # each garment stays centred in its own view
    focal_b = np.array(b.camera_state()[1])
    assert np.linalg.norm(focal_b - b.mesh_center()) < 0.5
    w.act_link_cameras.trigger()
    assert not w.act_link_cameras.isChecked()
