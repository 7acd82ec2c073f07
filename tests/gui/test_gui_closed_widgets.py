"""Dialogs and menus the designer closes mid-session are deleted, not kept as hidden
children of the window until it closes (the export dialog held the design it was opened
on and its page preview; a print dialog, a help window, a menu per right-click)."""

import pytest

import pyvistaqt  # noqa: E402,F401  (the gui extra: missing, these tests fail rather than skip)

from PySide6.QtCore import QPoint, QTimer  # noqa: E402
from PySide6.QtGui import QContextMenuEvent  # noqa: E402
from PySide6.QtWidgets import QApplication, QDialog, QMenu  # noqa: E402

from gui_helpers import delete_now  # noqa: E402

pytestmark = pytest.mark.gui


@pytest.fixture
def window(tube_window):
    tube_window.ask_before_close = False
    return tube_window


def _run_deferred_deletions() -> None:
    delete_now([])


def _close_when_shown(kind, closed: list) -> None:
    """Close the first ``kind`` widget that comes up (a modal dialog or a popup menu)."""

    def attempt():
        shown = QApplication.activeModalWidget() or QApplication.activePopupWidget()
        if isinstance(shown, kind):
            closed.append(shown.objectName())
            shown.reject() if isinstance(shown, QDialog) else shown.close()
        else:
            QTimer.singleShot(20, attempt)

    QTimer.singleShot(0, attempt)


def test_a_cancelled_export_dialog_is_deleted(window, qtbot):
    from reconfig_gui.export_dialog import ExportDialog

    _run_deferred_deletions()
    assert not window.findChildren(ExportDialog)
    closed = []
    _close_when_shown(ExportDialog, closed)
    window.act_export.trigger()  # modal: returns once the dialog is cancelled
    assert closed == ["exportDialog"] and window.export_dialog is None
    _run_deferred_deletions()
    assert not window.findChildren(ExportDialog)


def test_a_cancelled_print_dialog_is_deleted(window, qtbot, tmp_path):
    from PySide6.QtPrintSupport import QPrintDialog

    from engine.export import FORMATS
    from reconfig_gui.export_dialog import ExportDialog

    d = ExportDialog(FORMATS, str(tmp_path), window, design=window.document.design)
    try:
        d.show()
        closed = []
        _close_when_shown(QPrintDialog, closed)
        d.ask_print()  # modal: returns once the print dialog is cancelled
        assert len(closed) == 1
        _run_deferred_deletions()
        assert d.findChildren(QPrintDialog) == []
    finally:
        d.reject()
        delete_now([d])


def test_a_help_window_replaced_by_the_next_is_deleted(window, qtbot):
    import shiboken6

    window.help_menu.act_guide.trigger()
    guide = window.help_menu.dialog
    window.help_menu.act_shortcuts.trigger()
    _run_deferred_deletions()
    assert not shiboken6.isValid(guide)
    assert window.findChildren(QDialog, "quickGuide") == [] and window.help_menu.dialog.isVisible()
    window.help_menu.dialog.close()


def test_right_click_menus_are_deleted_when_closed(window, qtbot):
    from reconfig_gui.panel_canvas import PanelItem

    table = window.match_table
    table.select_row(0)
    table._context_menu(QPoint(4, 4))
    (menu,) = table.findChildren(QMenu)
    menu.close()
    _run_deferred_deletions()
    assert table.findChildren(QMenu) == []
    table.select_row(-1)

    canvas = window.panel_canvas
    item = next(i for i in canvas.scene().items() if isinstance(i, PanelItem))
    pos = canvas.mapFromScene(item.mapToScene(item.boundingRect().center()))
    assert canvas.panel_at(pos) is item
    closed = []
    _close_when_shown(QMenu, closed)
    canvas.contextMenuEvent(QContextMenuEvent(QContextMenuEvent.Reason.Mouse, pos, canvas.mapToGlobal(pos)))
    assert len(closed) == 1
    _run_deferred_deletions()
    assert canvas.findChildren(QMenu) == []
