"""Help and files: the Help menu (quick guide, shortcuts, About), Ctrl+O for Open design,
recent designs, and dialogs that start in the folder used last."""

from pathlib import Path

import pytest

import pyvistaqt  # noqa: E402,F401  (the gui extra: missing, these tests fail rather than skip)

from PySide6.QtCore import Qt  # noqa: E402
from PySide6.QtGui import QKeySequence  # noqa: E402
from PySide6.QtWidgets import QApplication, QFileDialog  # noqa: E402

from reconfig_gui import help_menu  # noqa: E402
from gui_helpers import tube_design  # noqa: E402

pytestmark = pytest.mark.gui


@pytest.fixture
def window(tube_window):
    tube_window.ask_before_close = False
    return tube_window


def _text(dialog) -> str:
    from PySide6.QtWidgets import QMessageBox, QTextBrowser

    if isinstance(dialog, QMessageBox):
        return dialog.text()
    return dialog.findChild(QTextBrowser).toPlainText()


def test_help_menu_guide_shortcuts_and_about(window, qtbot):
    w = window
    titles = [a.text() for a in w.help_menu.menu.actions() if not a.isSeparator()]
    assert titles == ["Quick guide", "Keyboard shortcuts", "About reconfig"]
    assert w.help_menu.menu.menuAction() in w.menuBar().actions()

    w.help_menu.act_guide.trigger()
    guide = w.help_menu.dialog
    qtbot.waitUntil(guide.isVisible)
    text = _text(guide)
    for step in ("Decompose", "Find matches", "Fit panels", "Export"):
        assert step in text
    assert "A" in text and "Reject it" in text and "Lock it" in text
    assert "Fabric reused" in text and "Panel excess" in text and "Reconstruction error" in text

    w.help_menu.act_shortcuts.trigger()
    listing = _text(w.help_menu.dialog)
    assert not guide.isVisible()  # one help window at a time
    open_keys = QKeySequence(QKeySequence.StandardKey.Open).toString(QKeySequence.SequenceFormat.NativeText)
    assert (open_keys, "Open design") in help_menu.shortcut_rows(w)
    assert open_keys in listing and "Open design" in listing
    for keys, what in (("F6", "Find matches"), ("A", "Accept selected match")):
        assert keys in listing and what in listing

    w.help_menu.act_about.trigger()
    about = _text(w.help_menu.dialog)
    assert help_menu.version() in about and help_menu.version()[0].isdigit()
    assert 'He, Tang, Chen and Song, "Computational Reconfigurable Garments"' in about.replace("&quot;", '"')
    w.help_menu.dialog.close()


def test_every_shortcut_is_unique_and_ctrl_o_opens_a_design(window, qtbot, monkeypatch):
    from PySide6.QtGui import QAction

    w = window
    keys = [a.shortcut().toString() for a in w.findChildren(QAction) if not a.shortcut().isEmpty()]
    assert len(keys) == len(set(keys)), sorted(keys)  # an ambiguous key does nothing in Qt
    assert w.act_open_session.shortcut() == QKeySequence(QKeySequence.StandardKey.Open)
    asked = []
    monkeypatch.setattr(QFileDialog, "getOpenFileName", lambda *a, **k: asked.append(a) or ("", ""))
    w.activateWindow()
    qtbot.waitUntil(lambda: QApplication.activeWindow() is w, timeout=5000)
    w.document.mark_clean()
    qtbot.keyClick(w, Qt.Key.Key_O, Qt.KeyboardModifier.ControlModifier)
    assert asked and asked[0][1] == "Open design"


def test_recent_designs_and_dialogs_that_remember_their_folder(window, qtbot, tmp_path, monkeypatch):
    w = window
    folder = tmp_path / "my designs"
    folder.mkdir()
    path = folder / "skirt-top.json"
    assert w.save_session_to(str(path))
    # Save as and Open start in that folder now.
    seen = {}

    def asked(kind):
        def dialog(*args, **kwargs):  # (parent, caption, start folder or file, filter): cancelled
            seen[kind] = args
            return "", ""
        return dialog

    monkeypatch.setattr(QFileDialog, "getSaveFileName", asked("save"))
    monkeypatch.setattr(QFileDialog, "getOpenFileName", asked("open"))
    w.save_session_as()
    w.ask_open_session()
    assert Path(seen["save"][2]).parent == folder.resolve()
    assert Path(seen["open"][2]) == folder.resolve()
    # File > Open recent design lists it and opens it.
    w.document.reset(tube_design(n_matches=2))
    menu = w.recent_designs_menu
    menu.aboutToShow.emit()
    entries = [a for a in menu.actions() if a.text() == "skirt-top.json"]
    assert entries and entries[0].toolTip() == str(path.resolve())
    entries[0].trigger()
    assert w.document.path() == str(path.resolve()) and len(w.rows) == 6
