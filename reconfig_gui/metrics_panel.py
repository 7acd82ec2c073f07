"""The design's measures and step timings, named for what they mean to a designer.

The engine reports the paper's measures by their symbols (R_A, D_p, E_rec); the panel
shows "Fabric reused 95.4%" and keeps the symbol and its definition for the tooltip.
"""

from __future__ import annotations

import math
from typing import Optional

from PySide6.QtCore import QAbstractTableModel, QModelIndex, Qt
from PySide6.QtWidgets import QAbstractItemView, QHeaderView, QTableView, QWidget

from engine.model import Design
from engine.measures.report import diagnostics

from . import units as units_module


def _percent(share: float, decimals: int = 1) -> str:
    return f"{100 * share:.{decimals}f}%" if math.isfinite(share) else "?"


# engine key: (label, how to show the value given units, tooltip with the paper's symbol)
MEASURES = (
    ("R_A", "Fabric reused", lambda v, u: _percent(v),
     "How much of both garments' surface the shared panels cover: the fabric a garment "
     "passes on to the other. Higher is better. (The paper's R_A, reusable area ratio.)"),
    ("R_A_a", "Fabric reused, garment A", lambda v, u: _percent(v), "R_A of garment A alone."),
    ("R_A_b", "Fabric reused, garment B", lambda v, u: _percent(v), "R_A of garment B alone."),
    ("D_p", "Panel excess", lambda v, u: _percent(v - 1, 0),
     "How much larger the panels are than the regions they cover, on average; the excess is "
     "folded in as seam allowance. Lower is better. (The paper's D_p, panel distortion, is "
     "1 + this excess.)"),
    ("E_rec", "Reconstruction error", lambda v, u: f"{_percent(v, 2)} of size",
     "How far the garments sewn from the panels are from the originals, on average, as a share "
     "of the garment's size (its bounding-box diagonal). Lower is better. (The paper's E_rec.)"),
    ("E_rec_worn", "Reconstruction error, as worn", lambda v, u: f"{_percent(v, 2)} of size",
     "The same, with each panel's excess folded in as it is when worn (E_rec_worn)."),
    ("R_D", "Area difference of the garments", lambda v, u: _percent(v),
     "How different the two garments' surface areas are, relative to the larger (the paper's R_D)."),
    ("area_a", "Area of garment A", lambda v, u: u.area_text(v), "Surface area of garment A."),
    ("area_b", "Area of garment B", lambda v, u: u.area_text(v), "Surface area of garment B."),
    ("patches_a", "Patches in A", lambda v, u: str(v), "How many patches garment A was cut into."),
    ("patches_b", "Patches in B", lambda v, u: str(v), "How many patches garment B was cut into."),
    ("segments_a", "Candidate regions in A", lambda v, u: str(v), "Regions of garment A that were compared."),
    ("segments_b", "Candidate regions in B", lambda v, u: str(v), "Regions of garment B that were compared."),
)
# Shown elsewhere or not for reading: the panel count (its own row), per-panel details,
# the per-garment reconstruction errors (the mean says it).
HIDDEN = {"n_panels", "panels", "per_panel", "E_rec_a", "E_rec_b", "E_rec_worn_a", "E_rec_worn_b"}
STEP_NAMES = {"layout": "Patch layouts", "decompose": "Decompose", "segments": "Candidate regions",
              "distance": "Comparing shapes", "ip": "Find matches", "match": "Find matches",
              "fit": "Fit panels", "panels": "Fit panels", "reconstruct": "Rebuilding the garments",
              "total": "All steps"}


def _fmt(value) -> str:
    if isinstance(value, float):
        return f"{value:.4g}"
    if isinstance(value, dict):
        return ", ".join(f"{k}: {_fmt(v)}" for k, v in value.items())
    return str(value)


def metric_rows(design: Optional[Design], units: Optional[units_module.Units] = None) -> list:
    """[(label, text, tooltip)] for a design."""
    if design is None:
        return []
    u = units or units_module.get(units_module.DEFAULT)
    out = [("Panels", str(len(design.panels)), "How many shared panels the design has.")]
    metrics = dict(design.metrics or {})
    for key, label, show, tip in MEASURES:
        if key in metrics:
            value = metrics.pop(key)
            try:
                text = show(float(value), u) if key not in ("patches_a", "patches_b", "segments_a",
                                                             "segments_b") else show(value, u)
            except (TypeError, ValueError):
                text = _fmt(value)
            out.append((label, text, tip))
    out += seam_rows(metrics.pop("seams", None), u)
    out += connector_rows(metrics.pop("reconfiguration", None), u)
    out += full_mesh_rows(metrics.pop("full_mesh", None), u)
    out += [(str(k), _fmt(v), "") for k, v in sorted(metrics.items()) if k not in HIDDEN]
    if design.ip is not None:
        ip = design.ip
        out.append(("Match search", f"{ip.status}, objective {_fmt(ip.objective)}, gap {_fmt(ip.gap)}",
                    "How Find matches ended: optimal means no better set of matches exists for "
                    "these settings; the gap is how far from proven best it stopped."))
    for step, seconds in (design.timings_s or {}).items():
        out.append((f"Time: {STEP_NAMES.get(step, step)}", f"{seconds:.2f} s", "How long the step took."))
    # a garment that gave few candidates: say why and what to try, where the measures are
    for key, why in diagnostics(design).items():
        if why:
            out.append((f"Few candidates ({key[-1].upper()})", why["message"], why["message"]))
    return out


def full_mesh_rows(full: Optional[dict], u) -> list:
    """For a garment worked on as a remeshed copy (engine.measures.full_mesh): which surface
    its measures were taken on, and the working copy's figures beside the full mesh's."""
    out = []
    for g, s in sorted((full or {}).items()):
        if not isinstance(s, dict) or not s.get("remeshed"):
            continue
        tip = ("Garment " + g + " has more faces than the method needs, so the method works on a remeshed "
               "copy and carries its results back to the file's faces. " + str(s.get("message", "")))
        if s.get("surface") == "full":
            text = (f"{s['working_faces']} working faces carried back to {s['file_faces']}; "
                    f"area {_percent(s['area_ratio'] - 1.0, 2)} off the file's")
            if s.get("E_rec_full") is not None:
                text += (f"; E_rec {_percent(s['E_rec_full'], 2)} on the full mesh, "
                         f"{_percent(s['E_rec_working'], 2)} on the copy")
        else:
            text = (f"measured on the working copy ({s['working_faces']} of {s['file_faces']} faces): "
                    "the file moved or changed")
        out.append((f"Full mesh, garment {g}", text, tip))
    return out


def seam_rows(seams: Optional[dict], u) -> list:
    """The tailor's figures per garment (engine/assembly/sewing/measures.py), in plain words."""
    out = []
    for g, s in sorted((seams or {}).items()):
        if not isinstance(s, dict) or not s.get("count"):
            continue
        n, ok = int(s["count"]), int(round(s["within"] * s["count"]))
        out.append((f"Seams that match, garment {g}", f"{ok} of {n}; worst {_percent(s['worst_mismatch'], 0)}",
                    "Seams whose two sides, measured along garment " + g + "'s sewing lines, differ by at most "
                    "3% or 1 cm (what a tailor eases in); the worst is the largest difference of a seam of "
                    "10 cm or more."))
        gaps = s.get("gaps") or {}
        out.append((f"Seams the fabric does not reach, {g}",
                     "none" if not gaps else f"{len(gaps)}, up to {u.length_text(max(gaps.values()) / 1000.0)}",
                     "Seams where garment " + g + "'s own seam line lies beyond the cut piece's sewing line: "
                     "the tailor stretches the fabric there, or the garment shows a small gap."))
        apart = s.get("not_meeting") or {}
        out.append((f"Seams that do not meet, {g}", "none" if not apart else ", ".join(sorted(apart)),
                    "Seams whose two sides, put back on garment " + g + ", come apart by more than 5 mm."))
        if s.get("extension"):
            out.append((f"Pieces extended for {g}", f"{_percent(s['extension'])} more fabric",
                        "Where a region reaches past its panel, the piece is extended (at most the seam line "
                        "extension setting) so garment " + g + " is sewn on its own seam line."))
    return out


def connector_rows(rec: Optional[dict], u) -> list:
    """What changing form takes (engine/assembly/reconfiguration/measures.py), in plain words."""
    if not isinstance(rec, dict):
        return []
    out = [("Seams sewn once", f"{_percent(rec.get('permanent_share', 0.0), 0)} of the seam length",
            "Seams that join the same two pieces along the same edges in both garments: sewn once, "
            "never opened. The rest open and close with connectors.")]
    kinds = rec.get("connectors") or {}
    if not kinds:
        out.append(("Connectors", "none", "Every seam is sewn for both garments."))
    for kind, row in sorted(kinds.items()):
        n = int(row.get("connectors", 0))
        pieces = int(row.get("pieces", 0))
        extra = f", {pieces} pairs" if kind != "separating zipper" else ""
        out.append((f"Connectors: {kind}", f"{n}, {u.length_text(float(row.get('length', 0.0)))} in all{extra}",
                    "Openable connectors on the seams that differ between the garments (the bill of "
                    "materials is on the assembly sheets and in the reconfiguration guide)."))
    out.append(("Steps from A to B", f"{rec.get('steps_a_to_b', 0)} (open, then close)",
                "Connectors to open on garment A, then to close for garment B; the same back. "
                "Export the reconfiguration guide for the steps with pictures."))
    return out


class _RowsModel(QAbstractTableModel):
    """(label, value, tooltip) rows held in Python. A model rather than a QTableWidget: the
    panel is refilled on every design change, and recreating one QTableWidgetItem per cell
    each time churned C++ objects with Python owners (a crash seen once under CI's Xvfb)."""

    HEADERS = ("Measure", "Value")

    def __init__(self, parent=None):
        super().__init__(parent)
        self._rows: list = []

    def set_rows(self, rows: list) -> None:
        self.beginResetModel()
        self._rows = [tuple(str(x) for x in row) for row in rows]
        self.endResetModel()

    def rows(self) -> list:
        return list(self._rows)

    def rowCount(self, parent=QModelIndex()) -> int:  # noqa: N802 (Qt's name)
        return 0 if parent.isValid() else len(self._rows)

    def columnCount(self, parent=QModelIndex()) -> int:  # noqa: N802
        return 0 if parent.isValid() else 2

    def data(self, index, role=Qt.ItemDataRole.DisplayRole):
        if not index.isValid() or index.row() >= len(self._rows):
            return None
        label, text, tip = self._rows[index.row()]
        if role == Qt.ItemDataRole.DisplayRole:
            return (label, text)[index.column()]
        if role == Qt.ItemDataRole.ToolTipRole:
            return tip  # on the name and the value alike
        return None

    def headerData(self, section, orientation, role=Qt.ItemDataRole.DisplayRole):  # noqa: N802
        if role == Qt.ItemDataRole.DisplayRole and orientation == Qt.Orientation.Horizontal:
            return self.HEADERS[section]
        return None


class MetricsPanel(QTableView):
    def __init__(self, parent: Optional[QWidget] = None):
        super().__init__(parent)
        self._model = _RowsModel(self)
        self.setModel(self._model)
        self.horizontalHeader().setSectionResizeMode(0, QHeaderView.ResizeMode.ResizeToContents)
        self.horizontalHeader().setStretchLastSection(True)
        self.verticalHeader().hide()
        self.verticalHeader().setDefaultSectionSize(self.fontMetrics().height() + 6)
        self.setEditTriggers(QAbstractItemView.EditTrigger.NoEditTriggers)

    def show_design(self, design: Optional[Design], units: Optional[units_module.Units] = None) -> None:
        self._model.set_rows(metric_rows(design, units))

    def values(self) -> dict:
        return {label: text for label, text, _ in self._model.rows()}

    def tooltips(self) -> dict:
        return {label: tip for label, _, tip in self._model.rows()}
