"""The design's measures (panels, R_A, E_rec, D_p...) and step timings."""

from __future__ import annotations

from typing import Optional

from PySide6.QtWidgets import QHeaderView, QTableWidget, QTableWidgetItem, QWidget

from engine.model import Design
from engine.report import diagnostics

# Known measures first, with readable names; anything else the engine reports follows.
KNOWN = (
    ("n_panels", "Panels"),
    ("R_A", "R_A (area reused)"),
    ("E_rec", "E_rec (reconstruction error)"),
    ("D_p", "D_p (panel distortion)"),
)


def _fmt(value) -> str:
    if isinstance(value, float):
        return f"{value:.4g}"
    if isinstance(value, dict):
        return ", ".join(f"{k}: {_fmt(v)}" for k, v in value.items())
    return str(value)


def metric_rows(design: Optional[Design]) -> list:
    """[(label, text)] for a design."""
    if design is None:
        return []
    out = [("Panels", str(len(design.panels)))]
    metrics = dict(design.metrics or {})
    metrics.pop("n_panels", None)
    for key, label in KNOWN[1:]:
        if key in metrics:
            out.append((label, _fmt(metrics.pop(key))))
    out += [(str(k), _fmt(v)) for k, v in sorted(metrics.items())]
    if design.ip is not None:
        ip = design.ip
        out.append(("Integer program", f"{ip.status}, objective {_fmt(ip.objective)}, gap {_fmt(ip.gap)}"))
    for step, seconds in (design.timings_s or {}).items():
        out.append((f"Time: {step}", f"{seconds:.2f} s"))
    # a garment that gave few candidates: say why and what to try, where the measures are
    for key, why in diagnostics(design).items():
        if why:
            out.append((f"Few candidates ({key[-1].upper()})", why["message"]))
    return out


class MetricsPanel(QTableWidget):
    def __init__(self, parent: Optional[QWidget] = None):
        super().__init__(0, 2, parent)
        self.setHorizontalHeaderLabels(["Measure", "Value"])
        self.horizontalHeader().setSectionResizeMode(0, QHeaderView.ResizeMode.ResizeToContents)
        self.horizontalHeader().setStretchLastSection(True)
        self.verticalHeader().hide()
        self.setEditTriggers(QTableWidget.EditTrigger.NoEditTriggers)

    def show_design(self, design: Optional[Design]) -> None:
        data = metric_rows(design)
        self.setRowCount(len(data))
        for i, (label, text) in enumerate(data):
            self.setItem(i, 0, QTableWidgetItem(label))
            item = QTableWidgetItem(text)
            item.setToolTip(text)  # the shortfall explanations are longer than the column
            self.setItem(i, 1, item)

    def values(self) -> dict:
        return {self.item(i, 0).text(): self.item(i, 1).text() for i in range(self.rowCount())}
