"""The method's settings, grouped by the step that reads them.

The widget shows a Settings object and reports edits as (field, value); it never keeps
its own copy: the window turns each edit into an undoable new design and writes the
values back here with signals blocked, so nothing loops.
"""

from __future__ import annotations

from typing import Dict, Optional

from PySide6.QtCore import Qt, Signal
from PySide6.QtWidgets import (QCheckBox, QDoubleSpinBox, QFormLayout, QGroupBox, QLabel, QScrollArea,
                               QSpinBox, QVBoxLayout, QWidget)

from engine.model import Settings
from engine.segments.candidates import BUDGET_PER_SLOT

from . import steps
from . import units as units_module

# field: (label, kind, minimum, maximum, step, decimals, tooltip), in the engine's units
# (metres, shares). Labels and tooltips are for the designer: what the setting does to
# the garments, not how the method computes it.
SPECS = {
    "patches_a": ("Patches in garment A", int, 2, 500, 1, 0,
                  "Garment A is first cut into this many small patches; the regions the garments "
                  "share are built from them. More patches: finer regions, slower steps."),
    "patches_b": ("Patches in garment B", int, 2, 500, 1, 0,
                  "Garment B is first cut into this many small patches; the regions the garments "
                  "share are built from them. More patches: finer regions, slower steps."),
    "max_stretch": ("Most stretch of a patch", float, 0.0, 0.5, 0.01, 3,
                    "How much a patch may stretch or shrink when it is laid flat. Smaller: "
                    "flatter patches that lie better on the fabric."),
    "stretch_share": ("Share within that stretch", float, 0.5, 1.0, 0.01, 2,
                      "How much of each patch must stay within the stretch above."),
    "symmetric": ("Cut both halves alike", bool, 0, 0, 0, 0,
                  "Cut the left and right halves of each garment the same way."),
    "smooth_seams": ("Smooth cut lines", bool, 0, 0, 0, 0,
                     "Cut along smooth curves instead of following the zig-zag edges of the 3D model."),
    "segment_min": ("Smallest region (patches)", int, 1, 50, 1, 0,
                    "A region the garments may share is made of at least this many patches."),
    "segment_max": ("Largest region (patches)", int, 1, 50, 1, 0,
                    "A region is made of at most this many patches. Larger: fewer, bigger "
                    "panels, and a longer search."),
    "candidate_cap": ("Regions tried per garment", int, 10, 100000, 10, 0,
                      "How many candidate regions of each garment are compared. More: a better "
                      "chance of good matches, and a longer search."),
    "segment_budget": ("Regions flattened at most", int, 0, 1000000, 100, 0,
                       "How many groups of patches the search for regions may flatten before it stops "
                       f"(0: {BUDGET_PER_SLOT} x the regions tried). Larger: a longer search on garments "
                       "whose regions rarely lie flat."),
    "segment_time_limit": ("Region search time limit (s)", float, 0.0, 3600.0, 10.0, 0,
                           "How many seconds the search for regions of one garment may take after its "
                           "single patches (0: no limit)."),
    "max_distortion": ("Most flattening change", float, 0.0, 1.0, 0.01, 3,
                       "How much a region's area may change, on average, when it is laid flat. "
                       "Regions that change more are not used."),
    "max_compression": ("Most squeeze of a region", float, -1.0, 0.0, 0.01, 3,
                        "How much any part of a region may be squeezed when it is laid flat "
                        "(a negative number: -12 means squeezed by 12%)."),
    "lam": ("Weight of corners", float, 0.0, 10.0, 0.05, 3,
            "When comparing two regions: how much the places of their corners count, "
            "next to the shape of their outlines."),
    "beta": ("Weight of size difference", float, 0.0, 100.0, 0.1, 3,
             "When comparing two regions: how much a difference in their sizes counts "
             "against sharing them."),
    "allow_mirror": ("Panels may be turned over", bool, 0, 0, 0, 0,
                     "The fabric looks the same on both sides, so a panel may be cut face down."),
    "w_misfit": ("Preference for simple panels", float, 0.0, 100.0, 0.25, 2,
                 "How strongly regions that make a simple four- or five-sided panel are "
                 "preferred. 0: only how alike the two regions are counts."),
    "time_limit": ("Search time limit (s)", float, 1.0, 3600.0, 5.0, 0,
                   "Find matches stops after this many seconds and keeps the best matches found so far."),
    "w_gap": ("Weight of uncovered fabric", float, 0.0, 1000.0, 1.0, 2,
              "How much fabric left uncovered by a panel counts against its excess. Higher: "
              "panels cover more of their regions and carry more excess."),
    "max_oversize": ("Most panel excess", float, 0.0, 5.0, 0.01, 2,
                     "How much larger than their regions the panels may be, on average; above it "
                     "the panels are made leaner. The excess is folded in as seam allowance."),
    "w_reach": ("Weight of seam lines", float, 0.0, 100.0, 0.1, 2,
                "How strongly panels are fitted so that each garment's seams can be sewn along its "
                "own seam lines. 0: seam lines are not considered."),
    "seam_extension": ("Seam line extension", float, 0.0, 0.1, 0.001, 3,
                       "How far a piece may reach past its panel's edge so that each garment's sewing "
                       "line stays on that garment's own seam line; the cut line bulges there. "
                       "0: simple panels, with the gaps listed instead."),
    "min_edge": ("Shortest panel edge", float, 0.0, 1.0, 0.005, 3,
                 "Panel edges shorter than this are merged away, so every edge can be sewn."),
    "seam_allowance": ("Seam allowance", float, 0.0, 0.1, 0.001, 3,
                       "Added around each piece, beyond its sewing line: in the cutting templates, "
                       "and Fit panels takes it into account."),
}
# How a setting is shown: lengths in the window's unit, shares in percent (the engine
# keeps metres and plain shares).
LENGTHS = {"min_edge", "seam_allowance", "seam_extension"}
PERCENTS = {"max_stretch", "stretch_share", "max_distortion", "max_compression", "max_oversize"}
GROUPS = ((steps.DECOMPOSE, "Decompose"), (steps.MATCH, "Find matches"), (steps.FIT, "Fit panels"), (None, "Export"))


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
                    label.setToolTip(spec[6])  # the label explains too, not only the box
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
        return (self.inner.minimumSizeHint().width() + self.scroll.verticalScrollBar().sizeHint().width()
                + 2 * self.scroll.frameWidth() + 2)

    def showEvent(self, event) -> None:
        super().showEvent(event)
        # The dock then keeps at least this width: a narrower one cut the values off.
        self.setMinimumWidth(self.minimum_width())

    def _factor(self, name: str) -> float:
        if name in LENGTHS:
            return self.units.per_metre
        return 100.0 if name in PERCENTS else 1.0

    def label_text(self, name: str) -> str:
        label = SPECS[name][0]
        if name in LENGTHS:
            return f"{label} ({self.units.name})"
        return f"{label} (%)" if name in PERCENTS else label

    def set_units(self, units: units_module.Units) -> None:
        """Show lengths in ``units``: labels, ranges and values follow."""
        self.units = units
        for name, w in self.editors.items():
            self.labels[name].setText(self.label_text(name))
            if isinstance(w, QDoubleSpinBox):
                _, _, lo, hi, step, decimals, _ = SPECS[name]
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
        label, kind, lo, hi, step, decimals, tip = spec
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
            # The engine's value: the shown one in metres or as a share.
            w.valueChanged.connect(lambda v, n=name: self.setting_changed.emit(n, float(v) / self._factor(n)))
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
