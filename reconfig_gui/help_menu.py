"""The Help menu: a quick guide (the steps, the keys, what each measure means), the list
of keyboard shortcuts, and About (version and the paper the method comes from).

The guide's measures and the shortcut list are built from the same tables the window
uses (metrics_panel.MEASURES, the window's actions), so the help cannot drift from them.
"""

from __future__ import annotations

import html
from typing import List, Optional, Tuple

from PySide6.QtGui import QAction, QKeySequence
from PySide6.QtWidgets import QDialog, QDialogButtonBox, QMessageBox, QTextBrowser, QVBoxLayout, QWidget

from .metrics_panel import MEASURES

# As the README cites it (no more than it says: no venue or year guessed here).
CITATION = 'He, Tang, Chen and Song, "Computational Reconfigurable Garments"'
GUIDE_MEASURES = ("R_A", "D_p", "E_rec")

STEPS = (
    ("Open the two garments", "File > Open garment A and B (or Open design for saved work). "
     "Each garment is a 3D mesh (OBJ, PLY, STL…); both are shown side by side."),
    ("Decompose (F5)", "Cuts each garment into small patches and lists candidate regions made of them. "
     "View > Patches shows them."),
    ("Find matches (F6)", "Pairs regions of A with regions of B that one flat panel can serve in both "
     "garments. Each pair has a colour, the same in both views and the table."),
    ("Review", "Click a region in a view or a row in the Matches table, then press A to accept, "
     "R to reject, L to lock it (kept in every later solution), Delete to clear your decision. "
     "Run Find matches again: your decisions are respected and colours stay."),
    ("Fit panels (F7)", "Fits one shared panel per accepted or proposed match. The Panels tab shows them; "
     "drag a corner to edit a panel; View > Reconstruction shows both garments sewn from the panels."),
    ("Export (Ctrl+E)", "Writes the panels as cutting templates (SVG, DXF, printable PDF pages…)."),
)


def shortcut_rows(window) -> List[Tuple[str, str]]:
    """(keys, what they do) for every action of the window that has a shortcut."""
    seen, rows = set(), []
    for act in window.findChildren(QAction):
        keys = act.shortcut().toString(QKeySequence.SequenceFormat.NativeText)
        text = act.text().replace("&", "").rstrip("…")
        if keys and (keys, text) not in seen:
            seen.add((keys, text))
            rows.append((keys, text))
    return sorted(rows, key=lambda r: r[1].lower())


def _table(rows) -> str:
    cells = "".join(f"<tr><td style='padding-right:16px'><b>{html.escape(a)}</b></td><td>{html.escape(b)}</td></tr>"
                    for a, b in rows)
    return f"<table>{cells}</table>"


def guide_html(window) -> str:
    steps = "".join(f"<li><b>{html.escape(t)}</b>: {html.escape(d)}</li>" for t, d in STEPS)
    measures = [(label, tip) for key, label, _, tip in MEASURES if key in GUIDE_MEASURES]
    review = [("A", "Accept the selected match"), ("R", "Reject it"), ("L", "Lock it"),
              ("Delete", "Clear your decision"), ("Ctrl+Z / Ctrl+Shift+Z", "Undo / redo anything")]
    return (f"<h3>Designing a reconfigurable garment</h3><ol>{steps}</ol>"
            f"<h3>Review keys</h3>{_table(review)}"
            "<p>They work wherever you are in the window, right after clicking a region in a 3D view.</p>"
            f"<h3>What the measures mean</h3>{_table(measures)}"
            "<p>Lengths are shown in the unit chosen under View > Lengths in; hover any setting "
            "for what it does.</p>")


def _text_dialog(parent: QWidget, title: str, body: str, name: str) -> QDialog:
    dialog = QDialog(parent)
    dialog.setObjectName(name)
    dialog.setWindowTitle(title)
    text = QTextBrowser(dialog)
    text.setObjectName(f"{name}Text")
    text.setHtml(body)
    buttons = QDialogButtonBox(QDialogButtonBox.StandardButton.Close, dialog)
    buttons.rejected.connect(dialog.close)
    layout = QVBoxLayout(dialog)
    layout.addWidget(text)
    layout.addWidget(buttons)
    dialog.resize(620, 560)
    return dialog


def version() -> str:
    from importlib import metadata

    try:
        return metadata.version("reconfig")
    except metadata.PackageNotFoundError:  # run from a checkout that was never installed
        return "unknown (not installed)"


def about_text() -> str:
    return (f"<h3>reconfig {html.escape(version())}</h3>"
            "<p>Designs reconfigurable garments: two garments that share panels, so one can be "
            "taken apart and sewn into the other.</p>"
            f"<p>The method is from: {html.escape(CITATION)}</p>")


class HelpMenu:
    """Builds the Help menu on ``window`` and keeps the dialogs it opens (non-modal: the
    designer reads the guide while working)."""

    def __init__(self, window):
        self.window = window
        self.dialog: Optional[QWidget] = None
        menu = window.menuBar().addMenu("&Help")
        self.menu = menu
        self.act_guide = self._add("Quick guide", self.show_guide, QKeySequence.StandardKey.HelpContents, "helpGuide")
        self.act_shortcuts = self._add("Keyboard shortcuts", self.show_shortcuts, "Ctrl+/", "helpShortcuts")
        menu.addSeparator()
        self.act_about = self._add("About reconfig", self.show_about, None, "helpAbout")

    def _add(self, text, slot, shortcut, name) -> QAction:
        act = QAction(text, self.window)
        act.setObjectName(name)
        if shortcut:
            act.setShortcut(QKeySequence(shortcut))
        act.triggered.connect(slot)
        self.menu.addAction(act)
        return act

    def _show(self, dialog: QWidget) -> QWidget:
        if self.dialog is not None:  # one help window at a time; the last one is deleted,
            self.dialog.close()      # not kept as a hidden child of the window
            self.dialog.deleteLater()
        self.dialog = dialog
        dialog.show()
        return dialog

    def show_guide(self) -> QWidget:
        return self._show(_text_dialog(self.window, "Quick guide", guide_html(self.window), "quickGuide"))

    def show_shortcuts(self) -> QWidget:
        body = "<h3>Keyboard shortcuts</h3>" + _table(shortcut_rows(self.window))
        return self._show(_text_dialog(self.window, "Keyboard shortcuts", body, "shortcutList"))

    def show_about(self) -> QWidget:
        box = QMessageBox(QMessageBox.Icon.Information, "About reconfig", about_text(),
                          QMessageBox.StandardButton.Ok, self.window)
        box.setObjectName("aboutBox")
        return self._show(box)
