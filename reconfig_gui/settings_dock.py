"""The method's settings, grouped by the step that reads them.

The widget shows a Settings object and reports edits as (field, value); it never keeps
its own copy: the window turns each edit into an undoable new design and writes the
values back here with signals blocked, so nothing loops.
"""

from __future__ import annotations

from typing import Dict, Optional

from PySide6.QtCore import Qt, Signal
from PySide6.QtWidgets import (QCheckBox, QDoubleSpinBox, QFormLayout, QGroupBox, QLabel, QScrollArea, QStyle,
                               QSpinBox, QVBoxLayout, QWidget)

from engine.model import Settings
from engine.settings import METRES, SCHEMA, SHARE, STEP_TITLES, STEPS

from . import steps
from . import units as units_module

# Labels, tooltips, ranges and steps are the engine's schema (engine.settings), in the
# engine's units (metres, shares): the dock shows every setting it marks as shown.
SPECS = {name: spec for name, spec in SCHEMA.items() if spec.shown}
# How a setting is shown: lengths in the window's unit, shares in percent.
LENGTHS = {name for name, spec in SPECS.items() if spec.unit == METRES}
PERCENTS = {name for name, spec in SPECS.items() if spec.unit == SHARE}
GROUPS = tuple((step, STEP_TITLES[step]) for step in STEPS) + ((None, "Export"),)


class SettingsPanel(QWidget):
    setting_changed = Signal(str, object)

    def __init__(self, parent: Optional[QWidget] = None, units: Optional[units_module.Units] = None):
        super().__init__(parent)
        self.units = units or units_module.get(units_module.DEFAULT)
        self.editors: Dict[str, QWidget] = {}
        self.labels: Dict[str, QLabel] = {}
        self.groups: Dict[Optional[str], QGroupBox] = {}
        self._settings: Optional[Settings] = None
        inner = QWidget()
        column = QVBoxLayout(inner)
        for step, title in GROUPS:
            if not any(steps.step_of_field(name) == step for name in SPECS):
                continue  # e.g. Export, once the fit reads the seam allowance too
            box = QGroupBox(title)
            box.setObjectName(f"settings_{step or 'export'}")
            form = QFormLayout(box)
            # Label and value side by side always; the dock's minimum width (see
            # minimum_width) keeps both in sight.
            form.setRowWrapPolicy(QFormLayout.RowWrapPolicy.DontWrapRows)
            for name, spec in SPECS.items():
                if steps.step_of_field(name) == step:
                    editor = self._editor(name, spec)
                    label = QLabel()
                    label.setObjectName(f"label_{name}")
                    label.setToolTip(spec.help)  # the label explains too, not only the box
                    label.setBuddy(editor)
                    self.labels[name] = label
                    form.addRow(label, editor)
            self.groups[step] = box
            column.addWidget(box)
        column.addStretch(1)
        self.inner = inner
        scroll = QScrollArea()
        scroll.setWidgetResizable(True)
        # Scroll down, never sideways: a sideways scroll hides the values behind the labels.
        scroll.setHorizontalScrollBarPolicy(Qt.ScrollBarPolicy.ScrollBarAlwaysOff)
        scroll.setWidget(inner)
        self.scroll = scroll
        outer = QVBoxLayout(self)
        outer.setContentsMargins(0, 0, 0, 0)
        outer.addWidget(scroll)
        self.set_units(self.units)

    def minimum_width(self) -> int:
        """Wide enough for every label and its value side by side, plus the scroll bar:
        only right once the panel is shown (before, the hint is half the real width),
        hence :meth:`showEvent`."""
        # The scroll bar's width from the style, not from the QScrollBar itself: asking for
        # that widget's wrapper once returned a stale wrapper of another type (a
        # QOffscreenSurface of pyvistaqt's at the reused address) in CI.
        bar = self.scroll.style().pixelMetric(QStyle.PixelMetric.PM_ScrollBarExtent, None, self.scroll)
        return self.inner.minimumSizeHint().width() + bar + 2 * self.scroll.frameWidth() + 2

    def showEvent(self, event) -> None:
        super().showEvent(event)
        # The dock then keeps at least this width: a narrower one cut the values off.
        self.setMinimumWidth(self.minimum_width())

    def _factor(self, name: str) -> float:
        if name in LENGTHS:
            return self.units.per_metre
        return 100.0 if name in PERCENTS else 1.0

    def label_text(self, name: str) -> str:
        label = SPECS[name].label
        if name in LENGTHS:
            return f"{label} ({self.units.name})"
        return f"{label} (%)" if name in PERCENTS else label

    def set_units(self, units: units_module.Units) -> None:
        """Show lengths in ``units``: labels, ranges and values follow."""
        self.units = units
        for name, w in self.editors.items():
            self.labels[name].setText(self.label_text(name))
            if isinstance(w, QDoubleSpinBox):
                spec = SPECS[name]
                (lo, hi), step, decimals = spec.range, spec.increment, spec.decimals
                f = self._factor(name)
                if name in LENGTHS:
                    decimals = max(units.decimals, 1)
                elif name in PERCENTS:
                    decimals = max(decimals - 2, 0)
                w.blockSignals(True)
                w.setDecimals(decimals)
                w.setRange(lo * f, hi * f)
                w.setSingleStep(step * f)
                w.blockSignals(False)
        if self._settings is not None:
            self.show_settings(self._settings)
        if self.isVisible():  # new labels, maybe wider ones
            self.setMinimumWidth(self.minimum_width())

    def _editor(self, name: str, spec) -> QWidget:
        kind, step, decimals, tip = spec.kind, spec.increment, spec.decimals, spec.help
        lo, hi = spec.range or (0, 0)
        if kind is bool:
            w = QCheckBox()
            w.toggled.connect(lambda v, n=name: self.setting_changed.emit(n, bool(v)))
        elif kind is int:
            w = QSpinBox()
            w.setRange(int(lo), int(hi))
            w.setSingleStep(int(step))
            w.valueChanged.connect(lambda v, n=name: self.setting_changed.emit(n, int(v)))
        else:
            w = QDoubleSpinBox()
            w.setDecimals(decimals)
            w.setRange(lo, hi)
            w.setSingleStep(step)
            # The engine's value: the shown one in metres or as a share, kept in the schema's
            # range (the division may land a rounding error outside it).
            w.valueChanged.connect(
                lambda v, n=name: self.setting_changed.emit(n, SPECS[n].clamp(float(v) / self._factor(n))))
        w.setObjectName(f"setting_{name}")
        w.setToolTip(tip)
        self.editors[name] = w
        return w

    def value(self, name: str):
        """The engine's value of a setting as the editor holds it (metres, shares)."""
        w = self.editors[name]
        if isinstance(w, QCheckBox):
            return w.isChecked()
        return w.value() / self._factor(name) if isinstance(w, QDoubleSpinBox) else w.value()

    def set_value(self, name: str, value) -> None:
        """Edit a setting as the designer would, given the engine's value."""
        w = self.editors[name]
        if isinstance(w, QCheckBox):
            w.setChecked(bool(value))
        else:
            w.setValue(value * self._factor(name) if isinstance(w, QDoubleSpinBox) else value)

    def show_settings(self, settings: Settings) -> None:
        self._settings = settings
        for name, w in self.editors.items():
            value = getattr(settings, name)
            w.blockSignals(True)
            if isinstance(w, QCheckBox):
                w.setChecked(bool(value))
            elif isinstance(w, QDoubleSpinBox):
                w.setValue(value * self._factor(name))
            else:
                w.setValue(value)
            w.blockSignals(False)

    def show_stale(self, stale: set) -> None:
        """Tint the group of each step whose result is out of date."""
        for step, box in self.groups.items():
            title = dict(GROUPS)[step]
            if step in stale:
                box.setTitle(f"{title} — result out of date")
                box.setStyleSheet("QGroupBox { background: #fff1d6; } QGroupBox::title { color: #a05a00; }")
            else:
                box.setTitle(title)
                box.setStyleSheet("")
