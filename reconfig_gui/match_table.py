"""The matches for review: a table model over scene.rows and a view with the
Accept / Reject / Lock / Clear actions (buttons, context menu, keys A R L, Delete)."""

from __future__ import annotations

from typing import List, Optional

from PySide6.QtCore import QAbstractTableModel, QEvent, QItemSelectionModel, QModelIndex, Qt, Signal
from PySide6.QtGui import QAction, QBrush, QColor, QKeySequence
from PySide6.QtWidgets import (QAbstractItemView, QHBoxLayout, QHeaderView, QLabel, QMenu, QPushButton,
                               QTableView, QVBoxLayout, QWidget)

from engine.model import ACCEPTED, LOCKED, PROPOSED, REJECTED, Design

from . import colors, scene
from . import units as units_module

# Status first: it is what the designer reviews, and it must show without scrolling
# sideways in a narrow dock. Areas are in the window's unit (the header says which).
STATUS, REGION_A, REGION_B, DIFFERENCE, AREA_A, AREA_B, PATCHES_A, PATCHES_B = range(8)
COLUMN_TIPS = (
    "Your decision on this match: proposed (by Find matches), accepted, rejected or locked. "
    "Keys: A accept, R reject, L lock, Delete clear.",
    "The region of garment A (its number in the views' hover text).",
    "The region of garment B.",
    "How different the two regions' shapes are: 0 is the same shape; the smaller, the "
    "better one panel fits both (the paper's D).",
    "Surface area of the region of garment A.",
    "Surface area of the region of garment B.",
    "How many patches the region of garment A is made of.",
    "How many patches the region of garment B is made of.",
)


def column_titles(units: units_module.Units) -> tuple:
    a = units.area_name
    return ("Status", "A region", "B region", "Shape diff.", f"Area A ({a})", f"Area B ({a})", "A patches", "B patches")


COLUMNS = column_titles(units_module.get(units_module.DEFAULT))
ACTIONS = ((ACCEPTED, "Accept", "A"), (REJECTED, "Reject", "R"), (LOCKED, "Lock", "L"), (PROPOSED, "Clear", "Delete"))


class MatchTableModel(QAbstractTableModel):
    def __init__(self, parent=None):
        super().__init__(parent)
        self._design: Optional[Design] = None
        self._rows: List[scene.Row] = []
        self.stale = False
        self.units = units_module.get(units_module.DEFAULT)

    def set_units(self, units: units_module.Units) -> None:
        self.units = units
        self.headerDataChanged.emit(Qt.Orientation.Horizontal, 0, len(COLUMNS) - 1)
        if self._rows:
            self.dataChanged.emit(self.index(0, 0), self.index(len(self._rows) - 1, len(COLUMNS) - 1))

    def set_design(self, design: Optional[Design], table: List[scene.Row], stale: bool = False) -> None:
        self.beginResetModel()
        self._design, self._rows, self.stale = design, list(table), stale
        self.endResetModel()

    def row(self, i: int) -> scene.Row:
        return self._rows[i]

    def rowCount(self, parent=QModelIndex()) -> int:
        return 0 if parent.isValid() else len(self._rows)

    def columnCount(self, parent=QModelIndex()) -> int:
        return 0 if parent.isValid() else len(COLUMNS)

    def headerData(self, section, orientation, role=Qt.ItemDataRole.DisplayRole):
        if role == Qt.ItemDataRole.DisplayRole and orientation == Qt.Orientation.Horizontal:
            return column_titles(self.units)[section]
        if role == Qt.ItemDataRole.ToolTipRole and orientation == Qt.Orientation.Horizontal:
            return COLUMN_TIPS[section]
        if role == Qt.ItemDataRole.DisplayRole and orientation == Qt.Orientation.Vertical:
            return str(section + 1)
        return None

    def _segment(self, side: str, seg_id: int):
        segs = scene.segments(self._design, side)
        return segs[seg_id] if 0 <= seg_id < len(segs) else None

    def data(self, index: QModelIndex, role=Qt.ItemDataRole.DisplayRole):
        if not index.isValid():
            return None
        r, c = self._rows[index.row()], index.column()
        if role == Qt.ItemDataRole.DisplayRole:
            sa, sb = self._segment("A", r.a), self._segment("B", r.b)
            u = self.units
            values = (r.status + ("" if r.in_solution else " (not in solution)"), r.a, r.b,
                      f"{r.distance:.3f}",
                      f"{u.area(sa.area):,.{u.area_decimals}f}" if sa else "?",
                      f"{u.area(sb.area):,.{u.area_decimals}f}" if sb else "?",
                      len(sa.patches) if sa else "?", len(sb.patches) if sb else "?")
            return str(values[c])
        if role == Qt.ItemDataRole.ToolTipRole:
            return COLUMN_TIPS[c]
        if role == Qt.ItemDataRole.DecorationRole and c == STATUS:
            return QColor(colors.hex_color(colors.categorical(scene.color_id(r, index.row()))))
        if role == Qt.ItemDataRole.BackgroundRole:
            return QBrush(QColor(colors.STATUS.get(r.status, "#ffffff")))
        if role == Qt.ItemDataRole.ForegroundRole and self.stale:
            return QBrush(QColor("#8a8a8a"))  # out of date: still readable, visibly older
        if role == Qt.ItemDataRole.TextAlignmentRole and c != STATUS:
            return int(Qt.AlignmentFlag.AlignRight | Qt.AlignmentFlag.AlignVCenter)
        return None


class MatchTable(QWidget):
    """Signals: row_selected(row or -1); decision_requested(rows, status)."""

    row_selected = Signal(int)
    decision_requested = Signal(list, str)

    def __init__(self, parent: Optional[QWidget] = None, units: Optional[units_module.Units] = None):
        super().__init__(parent)
        self.model = MatchTableModel(self)
        if units is not None:
            self.model.units = units
        self.view = QTableView()
        self.view.setObjectName("matchTable")
        self.view.setModel(self.model)
        self.view.setSelectionBehavior(QAbstractItemView.SelectionBehavior.SelectRows)
        self.view.setSelectionMode(QAbstractItemView.SelectionMode.ExtendedSelection)
        self.view.horizontalHeader().setSectionResizeMode(QHeaderView.ResizeMode.ResizeToContents)
        self.view.horizontalHeader().setStretchLastSection(True)
        # Rows as tall as their text: a dock of a small screen then shows several matches.
        self.view.verticalHeader().setSectionResizeMode(QHeaderView.ResizeMode.Fixed)
        self.view.verticalHeader().setDefaultSectionSize(self.view.fontMetrics().height() + 6)
        self.view.setContextMenuPolicy(Qt.ContextMenuPolicy.CustomContextMenu)
        self.view.customContextMenuRequested.connect(self._context_menu)
        self.view.selectionModel().selectionChanged.connect(self._selection_changed)
        # The keys are also read straight from the view: window shortcuts need an active
        # window, which a window manager-less display (or a test) does not always give.
        self.view.installEventFilter(self)
        self.header = QLabel("No matches yet: run Find matches.")
        self.header.setWordWrap(True)

        self.actions = {}
        buttons = QHBoxLayout()
        for status, text, key in ACTIONS:
            act = QAction(f"{text} selected match" if status != PROPOSED else "Clear decision", self)
            act.setShortcut(QKeySequence(key))
            # Window-wide: the designer clicks a region in a 3D view and presses A at once
            # (the README's workflow), so the keys must not need the table's focus. Text
            # fields still get their letters: line edits and spin boxes claim printable
            # keys before shortcuts (ShortcutOverride). The window adds these actions to
            # itself too, so they also work while the table's dock floats elsewhere.
            act.setShortcutContext(Qt.ShortcutContext.WindowShortcut)
            act.setObjectName(f"review_{status}")
            act.triggered.connect(lambda _=False, s=status: self.request(s))
            self.addAction(act)
            self.actions[status] = act
            button = QPushButton(f"{text} ({key})")
            button.setObjectName(f"button_{status}")
            button.clicked.connect(act.trigger)
            buttons.addWidget(button)
        layout = QVBoxLayout(self)
        layout.setContentsMargins(2, 2, 2, 2)
        layout.addWidget(self.header)
        layout.addWidget(self.view, 1)
        layout.addLayout(buttons)
        self._update_enabled()

    KEYS = {Qt.Key.Key_A: ACCEPTED, Qt.Key.Key_R: REJECTED, Qt.Key.Key_L: LOCKED,
            Qt.Key.Key_Delete: PROPOSED, Qt.Key.Key_Backspace: PROPOSED}

    def eventFilter(self, obj, event):
        if obj is self.view and event.type() == QEvent.Type.KeyPress and not event.modifiers():
            status = self.KEYS.get(Qt.Key(event.key()))
            if status is not None:
                self.request(status)
                return True
        return super().eventFilter(obj, event)

    def set_design(self, design: Optional[Design], table: List[scene.Row], stale: bool = False) -> None:
        # The selection follows the pairs, not the row numbers: after a re-solve the same
        # pair may sit on another row (and a vanished pair is no longer selected).
        keep = {(self.model.row(i).a, self.model.row(i).b) for i in self.selected_rows()}
        self.view.selectionModel().blockSignals(True)
        self.model.set_design(design, table, stale)
        chosen = [i for i, r in enumerate(table) if (r.a, r.b) in keep]
        for i in chosen:
            self._select(i, QItemSelectionModel.SelectionFlag.Select)
        if chosen:
            self.view.setCurrentIndex(self.model.index(chosen[0], 0))
        self.view.selectionModel().blockSignals(False)
        if not table:
            self.header.setText("No matches yet: run Find matches.")
        else:
            n_acc = sum(r.status in (ACCEPTED, LOCKED) for r in table)
            text = f"{len(table)} matches, {n_acc} accepted or locked."
            if stale:
                text += "  Out of date: settings changed since they were found; run Find matches again."
            self.header.setText(text)
            self.header.setStyleSheet("color: #a05a00;" if stale else "")
        self._update_enabled()

    def set_units(self, units: units_module.Units) -> None:
        self.model.set_units(units)

    def _select(self, row: int, flag) -> None:
        index = self.model.index(row, 0)
        self.view.selectionModel().select(index, flag | QItemSelectionModel.SelectionFlag.Rows)

    def select_row(self, row: int) -> None:
        """Select one row (or none with -1) and scroll to it; emits row_selected."""
        if row < 0 or row >= self.model.rowCount():
            self.view.clearSelection()
            return
        self._select(row, QItemSelectionModel.SelectionFlag.ClearAndSelect)
        self.view.setCurrentIndex(self.model.index(row, 0))
        self.view.scrollTo(self.model.index(row, 0))

    def selected_rows(self) -> List[int]:
        return sorted({i.row() for i in self.view.selectionModel().selectedRows()})

    def request(self, status: str) -> None:
        rows = self.selected_rows()
        if rows:
            self.decision_requested.emit(rows, status)

    def _selection_changed(self, *_):
        rows = self.selected_rows()
        self._update_enabled()
        self.row_selected.emit(rows[0] if len(rows) == 1 else (-1 if not rows else rows[0]))

    def _update_enabled(self) -> None:
        on = bool(self.selected_rows())
        for act in self.actions.values():
            act.setEnabled(on)
        for button in self.findChildren(QPushButton):
            button.setEnabled(on)

    def _context_menu(self, pos) -> None:
        if not self.selected_rows():
            return
        menu = QMenu(self)
        menu.setAttribute(Qt.WidgetAttribute.WA_DeleteOnClose)  # one per right-click otherwise
        for act in self.actions.values():
            menu.addAction(act)
        menu.popup(self.view.viewport().mapToGlobal(pos))
