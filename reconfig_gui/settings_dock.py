"""The method's settings, grouped by the step that reads them.

The widget shows a Settings object and reports edits as (field, value); it never keeps
its own copy: the window turns each edit into an undoable new design and writes the
values back here with signals blocked, so nothing loops.
"""

from __future__ import annotations

from typing import Dict, Optional

from PySide6.QtCore import Signal
from PySide6.QtWidgets import (QCheckBox, QDoubleSpinBox, QFormLayout, QGroupBox, QScrollArea,
                               QSpinBox, QVBoxLayout, QWidget)

from engine.model import Settings
from engine.segments import BUDGET_PER_SLOT

from . import steps

# field: (label, kind, minimum, maximum, step, decimals, tooltip)
SPECS = {
    "patches_a": ("Patches in A", int, 2, 500, 1, 0, "Number of patches garment A is cut into."),
    "patches_b": ("Patches in B", int, 2, 500, 1, 0, "Number of patches garment B is cut into."),
    "max_stretch": ("Max stretch", float, 0.0, 0.5, 0.01, 3, "Per-face stretch limit of a patch (both signs)."),
    "stretch_share": ("Share within limit", float, 0.5, 1.0, 0.01, 2, "Share of faces that must lie within the stretch limit."),
    "symmetric": ("Symmetric layout", bool, 0, 0, 0, 0, "Cut both halves of the garment alike."),
    "smooth_seams": ("Smooth cut lines", bool, 0, 0, 0, 0,
                     "Slide seams along the surface onto smooth curves instead of mesh-edge zig-zags."),
    "segment_min": ("Segment min patches", int, 1, 50, 1, 0, "Smallest candidate segment, in patches."),
    "segment_max": ("Segment max patches", int, 1, 50, 1, 0, "Largest candidate segment, in patches."),
    "candidate_cap": ("Candidate cap", int, 10, 100000, 10, 0, "Most candidate segments kept per garment."),
    "segment_budget": ("Search budget (groups)", int, 0, 1000000, 100, 0,
                       f"Most patch groups flattened while looking for candidates; 0 = {BUDGET_PER_SLOT} x the candidate cap."),
    "segment_time_limit": ("Search time limit (s)", float, 0.0, 3600.0, 10.0, 0,
                           "Most seconds the candidate search of one garment may take after its single patches; 0 = none."),
    "max_distortion": ("Max distortion", float, 0.0, 1.0, 0.01, 3, "Area-weighted mean |log(A2D/A3D)| of a kept segment."),
    "max_compression": ("Max compression", float, -1.0, 0.0, 0.01, 3, "Worst per-face stretch of a kept segment (negative)."),
    "lam": ("λ (coarse shape weight)", float, 0.0, 10.0, 0.05, 3, "Weight of the corner turning distance."),
    "beta": ("β (scale weight)", float, 0.0, 100.0, 0.1, 3, "Weight of the scale penalty."),
    "allow_mirror": ("Mirrored panels allowed", bool, 0, 0, 0, 0, "The fabric has no face side: panels may be cut face down."),
    "w_misfit": ("Shape weight", float, 0.0, 100.0, 0.25, 2,
                 "Weight of how far each region is from a simple 4/5-sided panel; 0 = the paper's cost."),
    "time_limit": ("Time limit (s)", float, 1.0, 3600.0, 5.0, 0, "Integer program time limit."),
    "w_gap": ("w_g (gap weight)", float, 0.0, 1000.0, 1.0, 2, "Weight of the gap term in panel fitting."),
    "max_oversize": ("Most oversize (mean)", float, 0.0, 5.0, 0.01, 2,
                     "Most that panels may exceed their regions on average (D_p - 1); above it they are refitted leaner."),
    "min_edge": ("Shortest edge (m)", float, 0.0, 1.0, 0.005, 3, "Shortest panel edge."),
    "seam_allowance": ("Seam allowance (m)", float, 0.0, 0.1, 0.001, 3, "Added around each panel in exports."),
}
GROUPS = ((steps.DECOMPOSE, "Decompose"), (steps.MATCH, "Find matches"), (steps.FIT, "Fit panels"), (None, "Export"))


class SettingsPanel(QWidget):
    setting_changed = Signal(str, object)

    def __init__(self, parent: Optional[QWidget] = None):
        super().__init__(parent)
        self.editors: Dict[str, QWidget] = {}
        self.groups: Dict[Optional[str], QGroupBox] = {}
        inner = QWidget()
        column = QVBoxLayout(inner)
        for step, title in GROUPS:
            box = QGroupBox(title)
            box.setObjectName(f"settings_{step or 'export'}")
            form = QFormLayout(box)
            for name, spec in SPECS.items():
                if steps.step_of_field(name) == step:
                    editor = self._editor(name, spec)
                    form.addRow(spec[0], editor)
            self.groups[step] = box
            column.addWidget(box)
        column.addStretch(1)
        scroll = QScrollArea()
        scroll.setWidgetResizable(True)
        scroll.setWidget(inner)
        outer = QVBoxLayout(self)
        outer.setContentsMargins(0, 0, 0, 0)
        outer.addWidget(scroll)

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
            w.valueChanged.connect(lambda v, n=name: self.setting_changed.emit(n, float(v)))
        w.setObjectName(f"setting_{name}")
        w.setToolTip(tip)
        self.editors[name] = w
        return w

    def show_settings(self, settings: Settings) -> None:
        for name, w in self.editors.items():
            value = getattr(settings, name)
            w.blockSignals(True)
            if isinstance(w, QCheckBox):
                w.setChecked(bool(value))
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
