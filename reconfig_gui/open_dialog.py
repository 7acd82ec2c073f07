"""File > Open garment: a file dialog with the units choice beside the file name, so
the designer says how a file without units should be read in the same step."""

from __future__ import annotations

from typing import Optional, Tuple

from PySide6.QtWidgets import QComboBox, QFileDialog, QGridLayout, QLabel, QWidget

from .garment_io import FILE_FILTER, UNITS

UNIT_LABELS = {"auto": "Guess from size", "m": "metres", "cm": "centimetres", "mm": "millimetres", "in": "inches"}


def ask_garment_file(parent: Optional[QWidget], side: str, folder: str = "",
                     units: str = "auto") -> Optional[Tuple[str, str]]:
    """(path, units) or None when the designer cancels."""
    dialog = QFileDialog(parent, f"Open garment {side}", folder, FILE_FILTER)
    dialog.setFileMode(QFileDialog.FileMode.ExistingFile)
    # The Qt dialog (not the platform one) is needed to add the units row.
    dialog.setOption(QFileDialog.Option.DontUseNativeDialog, True)
    combo = QComboBox(dialog)
    combo.setObjectName("unitsCombo")
    for u in UNITS:
        combo.addItem(UNIT_LABELS.get(u, u), u)  # a unit the engine adds shows by its name
    combo.setCurrentIndex(max(UNITS.index(units) if units in UNITS else 0, 0))
    grid = dialog.layout()
    if isinstance(grid, QGridLayout):
        row = grid.rowCount()
        grid.addWidget(QLabel("Units:"), row, 0)
        grid.addWidget(combo, row, 1)
    if dialog.exec() != QFileDialog.DialogCode.Accepted or not dialog.selectedFiles():
        return None
    return dialog.selectedFiles()[0], combo.currentData()
