"""Where the docks go and how big they are, from a laptop's 1280 x 800 up.

The settings (left) and the review column (right: matches over metrics) run the full
height of the window, so the match table gets room for many rows; the panel canvas sits
under the two 3D views. Each dock has a minimum size below which its content stops being
readable (labels without their values, a table without its Status column): Qt then
shrinks the 3D views instead. When the window grows again, docks that were squeezed
get their share back (Qt gives all new room to the views otherwise).
"""

from __future__ import annotations

from PySide6.QtCore import Qt

# The docks' share of the window at the default layout, and their readable minimum.
SETTINGS_SHARE, REVIEW_SHARE, PANELS_SHARE, MATCHES_SHARE = 0.21, 0.29, 0.34, 0.62
MIN_REVIEW_WIDTH, MIN_MATCHES_HEIGHT, MIN_METRICS_HEIGHT, MIN_PANELS_HEIGHT = 330, 200, 130, 160
# Above these, a dock takes no more when the window grows (the views need room more).
MAX_SETTINGS_WIDTH, MAX_REVIEW_WIDTH, MAX_PANELS_HEIGHT = 380, 520, 420

L, R, B = (Qt.DockWidgetArea.LeftDockWidgetArea, Qt.DockWidgetArea.RightDockWidgetArea,
           Qt.DockWidgetArea.BottomDockWidgetArea)


def set_minimum_sizes(w) -> None:
    # The settings panel sets its own minimum width when shown (SettingsPanel.showEvent).
    w.matches_dock.setMinimumSize(MIN_REVIEW_WIDTH, MIN_MATCHES_HEIGHT)
    w.metrics_dock.setMinimumSize(MIN_REVIEW_WIDTH, MIN_METRICS_HEIGHT)
    w.panels_dock.setMinimumHeight(MIN_PANELS_HEIGHT)


def set_corners(w) -> None:
    for corner, area in ((Qt.Corner.TopLeftCorner, L), (Qt.Corner.BottomLeftCorner, L),
                         (Qt.Corner.TopRightCorner, R), (Qt.Corner.BottomRightCorner, R)):
        w.setCorner(corner, area)


def _sizes(w) -> dict:
    width, height = w.width(), w.height()
    return {
        "settings": max(min(int(SETTINGS_SHARE * width), MAX_SETTINGS_WIDTH), w.settings_panel.minimum_width()),
        "review": min(max(int(REVIEW_SHARE * width), MIN_REVIEW_WIDTH), MAX_REVIEW_WIDTH),
        "panels": min(max(int(PANELS_SHARE * height), MIN_PANELS_HEIGHT), MAX_PANELS_HEIGHT),
    }


def reset(w) -> None:
    """The default layout: every dock shown, docked in its place, at its default size."""
    set_corners(w)
    for dock, area in ((w.settings_dock, L), (w.matches_dock, R), (w.panels_dock, B)):
        dock.setFloating(False)
        w.addDockWidget(area, dock)
        dock.show()
    w.metrics_dock.setFloating(False)
    w.splitDockWidget(w.matches_dock, w.metrics_dock, Qt.Orientation.Vertical)
    w.metrics_dock.show()
    for toolbar in (w.steps_toolbar, w.view_toolbar):
        toolbar.show()
    size = _sizes(w)
    w.resizeDocks([w.settings_dock, w.matches_dock], [size["settings"], size["review"]], Qt.Orientation.Horizontal)
    w.resizeDocks([w.panels_dock], [size["panels"]], Qt.Orientation.Vertical)
    column = w.height() - 120  # less the menu, toolbar and status bars
    w.resizeDocks([w.matches_dock, w.metrics_dock], [int(MATCHES_SHARE * column), int((1 - MATCHES_SHARE) * column)],
                  Qt.Orientation.Vertical)


# When the window shrinks so far that the 3D views keep less than this share of its width,
# the docks give back what they hold beyond their default share.
VIEWS_MIN_SHARE = 0.4


def shrink(w) -> None:
    """After the window shrank: if the views are squeezed, docks wider or taller than
    their default share come back to it (a layout made on a big screen, shown on a laptop)."""
    central = w.centralWidget()
    if central is None or central.width() >= VIEWS_MIN_SHARE * w.width():
        return
    size = _sizes(w)
    wide = [(d, size[k]) for d, k in ((w.settings_dock, "settings"), (w.matches_dock, "review"))
            if d.isVisible() and not d.isFloating() and d.width() > size[k]]
    if wide:
        w.resizeDocks([d for d, _ in wide], [s for _, s in wide], Qt.Orientation.Horizontal)


def grow(w) -> None:
    """After the window grew: docks smaller than their default share grow to it; docks
    the designer made bigger stay as they are."""
    size = _sizes(w)
    wide = [(d, size[k]) for d, k in ((w.settings_dock, "settings"), (w.matches_dock, "review"))
            if d.isVisible() and not d.isFloating() and d.width() < size[k]]
    if wide:
        w.resizeDocks([d for d, _ in wide], [s for _, s in wide], Qt.Orientation.Horizontal)
    d = w.panels_dock
    if d.isVisible() and not d.isFloating() and d.height() < size["panels"]:
        w.resizeDocks([d], [size["panels"]], Qt.Orientation.Vertical)
