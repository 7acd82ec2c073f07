"""The window at a laptop's 1280 x 800 and larger: every setting shows its value, both
toolbars fit without the overflow chevron, the match table shows many rows with Status
in sight, the docks survive shrinking and growing, and View > Reset layout restores them."""

import os
from pathlib import Path

import pytest

import pyvistaqt  # noqa: E402,F401  (the gui extra: missing, these tests fail rather than skip)

from PySide6.QtCore import QRect, Qt  # noqa: E402
from PySide6.QtTest import QTest  # noqa: E402
from PySide6.QtWidgets import QToolButton  # noqa: E402

from gui_helpers import tube_design  # noqa: E402

pytestmark = pytest.mark.gui
SHOTS = Path(os.environ.get("RECONFIG_SHOTS", "/tmp"))


def _in_window(w, widget) -> bool:
    top_left = widget.mapTo(w, widget.rect().topLeft())
    return widget.isVisible() and w.rect().contains(QRect(top_left, widget.size()))


def _resize(w, width, height):
    w.resize(width, height)
    QTest.qWait(200)  # the resize, then layout.grow on the next turn of the event loop
    assert (w.width(), w.height()) == (width, height)


def _check_readable(w):
    for dock in (w.settings_dock, w.matches_dock, w.metrics_dock, w.panels_dock):
        assert _in_window(w, dock), dock.objectName()
        assert dock.width() >= dock.minimumWidth() and dock.height() >= dock.minimumHeight()
    # Every setting shows its value beside its label: nothing cut off at the dock's right edge.
    viewport = w.settings_panel.scroll.viewport()
    for name, editor in w.settings_panel.editors.items():
        left = editor.mapTo(viewport, editor.rect().topLeft()).x()
        assert editor.isVisible() and 0 <= left and left + editor.width() <= viewport.width(), name
        label = w.settings_panel.labels[name]
        assert label.mapTo(viewport, label.rect().topRight()).x() <= left, name
    # Both toolbars whole: every action has its button on screen, no overflow chevron.
    for tb in (w.steps_toolbar, w.view_toolbar):
        assert _in_window(w, tb)
        for act in tb.actions():
            if act.isSeparator():
                continue
            button = tb.widgetForAction(act)
            assert button is not None and _in_window(w, button), act.text()
        chevron = tb.findChild(QToolButton, "qt_toolbar_ext_button")
        assert chevron is None or not chevron.isVisible(), tb.objectName()
    # The match table: Status in sight without scrolling sideways, and room for rows.
    view = w.match_table.view
    assert view.horizontalScrollBar().value() == 0
    assert view.columnViewportPosition(0) == 0 and view.columnWidth(0) < view.viewport().width()
    assert view.viewport().height() // view.rowHeight(0) >= 8


def test_the_window_is_usable_at_1280_by_800_and_keeps_its_docks_when_resized(make_window, qtbot):
    w = make_window()
    w.document.reset(tube_design())
    w.set_mode("segments")  # the longest view titles: "A: tube_skirt — Matched segments (384 faces)"
    QTest.qWait(100)
    # Nothing (docks' minimums, long garment names in the view titles) makes the window
    # wider or taller than the screen it is made for.
    assert w.minimumSizeHint().width() <= 1280 and w.minimumSizeHint().height() <= 800
    assert w.minimumSize().width() <= 1280
    _resize(w, 1280, 800)
    w.grab().save(str(SHOTS / "reconfig_1280x800.png"))
    _check_readable(w)
    # Laid out at the size it was shown at: the 3D views keep a good share.
    assert w.centralWidget().width() >= 0.4 * w.width()
    # Larger, then small again: the docks are still there and readable.
    _resize(w, 1800, 1100)
    # The docks take their share of the new room (layout.grow), not the views alone.
    qtbot.waitUntil(lambda: w.settings_dock.width() >= 360 and w.matches_dock.width() >= 0.28 * 1800, timeout=5000)
    _check_readable(w)
    _resize(w, 1280, 800)
    # Small again: the docks that grew give the views their share back (layout.shrink).
    qtbot.waitUntil(lambda: w.centralWidget().width() >= 0.4 * w.width(), timeout=5000)
    _check_readable(w)
    # Squeeze the review column, then grow the window: it gets its share back.
    w.resizeDocks([w.matches_dock], [w.matches_dock.minimumWidth()], Qt.Orientation.Horizontal)
    _resize(w, 1700, 1000)
    qtbot.waitUntil(lambda: w.matches_dock.width() > w.matches_dock.minimumWidth() + 100, timeout=5000)
    _resize(w, 1280, 800)
    # A lost layout (a dock closed, one floating) comes back with View > Reset layout.
    w.metrics_dock.close()
    w.matches_dock.setFloating(True)
    w.settings_dock.close()
    w.act_reset_layout.trigger()
    QTest.qWait(200)
    assert not w.matches_dock.isFloating()
    _check_readable(w)
    w.grab().save(str(SHOTS / "reconfig_1280x800_reset.png"))

