"""The main window's actions, menus and toolbars, and which actions are enabled when.

Actions are parented to the window, so their shortcuts work wherever the focus is in it
and the Help menu's shortcut list finds them (``window.findChildren(QAction)``).
"""

from __future__ import annotations

from pathlib import Path

from PySide6.QtCore import QPoint, Qt
from PySide6.QtGui import QAction, QActionGroup, QKeySequence
from PySide6.QtWidgets import QMenu

from . import layout, scene, steps
from . import units as units_module
from .help_menu import HelpMenu
from .recent import DESIGNS, reading, recent_files

SIDES = ("A", "B")


def _action(w, text: str, slot, shortcut=None, tip: str = "", name: str = "") -> QAction:
    act = QAction(text, w)
    act.setObjectName(name or text)
    if shortcut:
        act.setShortcut(QKeySequence(shortcut))
    act.setStatusTip(tip)
    act.setToolTip(tip or text)
    act.triggered.connect(slot)
    return act


def build_actions(w) -> None:
    w.act_open = {s: _action(w, f"Open garment {s}…", lambda _=False, s=s: w.ask_open_garment(s),
                             f"Ctrl+Shift+{s}", f"Open the mesh of garment {s}", f"open{s}") for s in SIDES}
    # Ctrl+O, the usual key for opening one's work, opens a design; garments have their own.
    w.act_open_session = _action(w, "Open design…", w.ask_open_session, QKeySequence.StandardKey.Open,
                                 "Open a saved design (session)", "openSession")
    w.act_save = _action(w, "Save design", w.save_session, QKeySequence.StandardKey.Save,
                         "Save the design", "save")
    w.act_save_as = _action(w, "Save design as…", w.save_session_as, QKeySequence.StandardKey.SaveAs,
                            "Save the design to a new file", "saveAs")
    w.act_export = _action(w, "Export templates…", w.ask_export, "Ctrl+E",
                           "Export the panels as cutting templates", "export")
    w.act_quit = _action(w, "Quit", w.close, QKeySequence.StandardKey.Quit, "", "quit")
    w.act_step = {
        steps.DECOMPOSE: _action(w, "Decompose", lambda: w.run_step(steps.DECOMPOSE), "F5",
                                 "Cut both garments into patches and list candidate segments", "decompose"),
        steps.MATCH: _action(w, "Find matches", lambda: w.run_step(steps.MATCH), "F6",
                             "Find the regions both garments can share (integer program)", "match"),
        steps.FIT: _action(w, "Fit panels", lambda: w.run_step(steps.FIT), "F7",
                           "Fit one shared panel per matched pair", "fit"),
    }
    w.act_cancel = _action(w, "Cancel", w.cancel_task, "Esc", "Stop the running step", "cancel")
    w.act_undo = _action(w, "Undo", w.document.undo_stack.undo, QKeySequence.StandardKey.Undo, "", "undo")
    w.act_redo = _action(w, "Redo", w.document.undo_stack.redo, "Ctrl+Shift+Z", "", "redo")
    w.act_reset_camera = _action(w, "Reset cameras", w.reset_cameras, "Home", "", "resetCamera")
    w.act_link_cameras = _action(w, "Link cameras", w.links.link_cameras_toggled, "Ctrl+L",
                                 "Turn and zoom both garments together", "linkCameras")
    w.act_link_cameras.setCheckable(True)
    w.act_fit_each = _action(w, "Fit each view", w.links.fit_each_toggled, None,
                             "Zoom each garment to fill its own view (off: both at one scale, "
                             "so their sizes compare)", "fitEachView")
    w.act_fit_each.setCheckable(True)
    w.act_full_excess = _action(w, "Whole panels in the reconstruction", w.drawing.full_excess_toggled, None,
                                "Show each panel whole, its excess past the region included "
                                "(off: the garment as worn, the excess folded in)", "fullExcess")
    w.act_full_excess.setCheckable(True)
    w.act_full_excess.setChecked(str(w.qsettings.value("view/full_excess", "false")).lower() == "true")
    w.act_fit_each.setChecked(str(w.qsettings.value("view/fit_each", "false")).lower() == "true")
    w.act_seams = _action(w, "Seams: sewn once / connector", w.drawing.show_connector_seams, None,
                          "Draw the seams sewn for both garments thin and dark, the ones that "
                          "open and close (connectors) thick and red", "showConnectorSeams")
    w.act_seams.setCheckable(True)
    w.act_reset_layout = _action(w, "Reset layout", lambda: layout.reset(w), None,
                                 "Put every panel back in its place at its default size", "resetLayout")
    w.act_make_segment = _action(
        w, "Make candidate segment", w.make_candidate_segment, "Ctrl+G",
        "Add the selected patches (shift-click in Patches mode) as one candidate segment", "makeSegment")
    w.act_clear_selection = _action(w, "Clear patch selection", w.clear_patch_selection, None,
                                    "Forget the selected patches", "clearSelection")
    w.mode_group = QActionGroup(w)
    w.act_mode = {}
    for i, mode in enumerate(scene.MODES):
        act = _action(w, scene.MODE_TITLES[mode], lambda _=False, m=mode: w.set_mode(m),
                      f"Ctrl+{i + 1}", f"Show {scene.MODE_TITLES[mode].lower()} in both views", f"mode_{mode}")
        act.setCheckable(True)
        w.mode_group.addAction(act)
        w.act_mode[mode] = act
    w.act_mode[scene.INPUT].setChecked(True)
    w.units_group = QActionGroup(w)
    w.act_units = {}
    for name, u in units_module.UNITS.items():
        act = _action(w, u.title, lambda _=False, n=name: w.set_display_units(n), None,
                      f"Show lengths in {u.title.lower()} and areas in {u.area_name}", f"units_{name}")
        act.setCheckable(True)
        act.setChecked(name == w.display_units.name)
        w.units_group.addAction(act)
        w.act_units[name] = act


def build_menus_and_toolbars(w) -> None:
    m = w.menuBar().addMenu("&File")
    m.addAction(w.act_open["A"])
    m.addAction(w.act_open["B"])
    w.recent_menu = {s: m.addMenu(f"Recent as garment {s}") for s in SIDES}
    for s in SIDES:
        w.recent_menu[s].aboutToShow.connect(lambda s=s: fill_recent(w, s))
    m.addSeparator()
    m.addAction(w.act_open_session)
    w.recent_designs_menu = m.addMenu("Open recent design")
    w.recent_designs_menu.setObjectName("recentDesigns")
    w.recent_designs_menu.aboutToShow.connect(lambda: fill_recent_designs(w))
    for act in (w.act_save, w.act_save_as):
        m.addAction(act)
    m.addSeparator()
    m.addAction(w.act_export)
    m.addSeparator()
    m.addAction(w.act_quit)
    m = w.menuBar().addMenu("&Edit")
    m.addAction(w.act_undo)
    m.addAction(w.act_redo)
    m.addSeparator()
    m.addAction(w.act_make_segment)
    m.addAction(w.act_clear_selection)
    m.addSeparator()
    # The review keys (A, R, L, Delete) live on the table's actions; on the window too,
    # so they act wherever the focus is in it (a click in a 3D view takes the focus).
    for act in w.match_table.actions.values():
        w.addAction(act)
        m.addAction(act)
    m = w.menuBar().addMenu("&Run")
    for act in w.act_step.values():
        m.addAction(act)
    m.addSeparator()
    m.addAction(w.act_cancel)
    m = w.menuBar().addMenu("&View")
    for act in w.act_mode.values():
        m.addAction(act)
    m.addSeparator()
    m.addAction(w.act_reset_camera)
    m.addAction(w.act_link_cameras)
    m.addAction(w.act_seams)
    m.addAction(w.act_fit_each)
    m.addAction(w.act_full_excess)
    m.addSeparator()
    units_menu = m.addMenu("Lengths in")
    for act in w.act_units.values():
        units_menu.addAction(act)
    m.addSeparator()
    for dock in (w.settings_dock, w.matches_dock, w.metrics_dock, w.panels_dock):
        m.addAction(dock.toggleViewAction())
    m.addAction(w.act_reset_layout)

    # Short toolbar words (the menus keep the full ones) so that at 1280 px wide both
    # toolbars fit and nothing hides behind the overflow chevron.
    for act, short in ((w.act_open["A"], "Open A"), (w.act_open["B"], "Open B"),
                       (w.act_make_segment, "Make segment"), (w.act_export, "Export"),
                       (w.act_mode[scene.INPUT], "Input"), (w.act_mode[scene.SEGMENTS], "Segments"),
                       *((a, steps.TITLES[s]) for s, a in w.act_step.items())):
        act.setIconText(short)
    w.help_menu = HelpMenu(w)
    tb = w.steps_toolbar = w.addToolBar("Steps")
    tb.setObjectName("stepsToolbar")
    tb.setToolButtonStyle(Qt.ToolButtonStyle.ToolButtonTextOnly)
    tb.addAction(w.act_open["A"])
    tb.addAction(w.act_open["B"])
    tb.addSeparator()
    for act in w.act_step.values():
        tb.addAction(act)
    tb.addSeparator()
    tb.addAction(w.act_make_segment)
    tb.addSeparator()
    tb.addAction(w.act_export)
    tb.addSeparator()
    tb.addAction(w.act_undo)
    tb.addAction(w.act_redo)
    tb = w.view_toolbar = w.addToolBar("View")
    tb.setObjectName("viewToolbar")
    tb.setToolButtonStyle(Qt.ToolButtonStyle.ToolButtonTextOnly)
    for act in w.act_mode.values():
        tb.addAction(act)


def fill_recent_designs(w) -> None:
    menu = w.recent_designs_menu
    menu.clear()
    files = recent_files(w.qsettings, DESIGNS)
    if not files:
        menu.addAction("(none)").setEnabled(False)
    for path in files:
        menu.addAction(Path(path).name, lambda p=path: w.confirm_discard() and w.open_session(p)).setToolTip(path)


def fill_recent(w, side: str) -> None:
    menu = w.recent_menu[side]
    menu.clear()
    files = recent_files(w.qsettings)
    if not files:
        menu.addAction("(none)").setEnabled(False)
    for path in files:
        menu.addAction(Path(path).name, lambda p=path, s=side: open_recent(w, s, p)).setToolTip(path)


def open_recent(w, side: str, path: str) -> None:
    """Open a recent garment read as it was last time (its units and up axis, the
    designer's choices included); a file never read here is read as a new one."""
    units, up = reading(w.qsettings, path)
    w.open_garments({side: path}, units or w.units, up or "auto")


def show_view_menu(w, side: str, global_pos: QPoint) -> None:
    """The right-click menu of garment ``side``'s view."""
    menu = QMenu(w)
    menu.setObjectName(f"viewMenu{side}")
    menu.setAttribute(Qt.WidgetAttribute.WA_DeleteOnClose)
    menu.addAction(w.act_make_segment)
    menu.addAction(w.act_clear_selection)
    menu.addSeparator()
    menu.addAction(w.act_reset_camera)
    menu.addAction(w.act_link_cameras)
    menu.addAction(w.act_fit_each)
    w.context_menu = menu
    menu.popup(global_pos)


def update_actions(w) -> None:
    busy = w.runner.busy()
    design = w.document.design
    for act in w.act_open.values():
        act.setEnabled(not busy)
    w.act_open_session.setEnabled(not busy)
    for step, act in w.act_step.items():
        act.setEnabled(w.step_enabled(step))
        stale = step in steps.stale(design)
        act.setText(steps.TITLES[step] + (" (out of date)" if stale else ""))
        act.setToolTip(act.statusTip())
    selection = w.links.patch_selection
    w.act_export.setEnabled(not busy and design is not None and bool(design.panels))
    w.act_cancel.setEnabled(busy)
    w.act_make_segment.setEnabled(not busy and design is not None and any(selection.values()))
    w.act_clear_selection.setEnabled(any(selection.values()))
    w.act_save.setEnabled(design is not None and not busy)
    w.act_save_as.setEnabled(design is not None and not busy)
    w.act_undo.setEnabled(not busy and w.document.undo_stack.canUndo())
    w.act_redo.setEnabled(not busy and w.document.undo_stack.canRedo())
    available = scene.available_modes(design)
    for mode, act in w.act_mode.items():
        act.setEnabled(mode in available)
    # While a step runs, its input must not change under it.
    w.settings_panel.setEnabled(not busy)
    w.match_table.setEnabled(not busy)
    w.panel_canvas.setInteractive(not busy)
    w.undo_view.setEnabled(not busy)
    for step, act in w.act_step.items():
        button = w.steps_toolbar.widgetForAction(act)
        if button is not None:
            button.setStyleSheet("background: #ffd98a;" if step in steps.stale(design) else "")
