"""File > Open garment: a file dialog with the units and up-axis choices beside the file
name, so the designer says how a file without units (or exported Z-up) should be read in
the same step."""

from __future__ import annotations

from typing import Optional, Tuple

from PySide6.QtWidgets import QComboBox, QFileDialog, QGridLayout, QLabel, QWidget

from .garment_io import FILE_FILTER, UNITS, UPS

UNIT_LABELS = {"auto": "Guess from size", "m": "metres", "cm": "centimetres", "mm": "millimetres", "in": "inches"}
UP_LABELS = {"auto": "Guess from openings", "y": "y (as the method)", "z": "z (Blender, CAD)", "x": "x"}


def ask_garment_file(parent: Optional[QWidget], side: str, folder: str = "",
                     units: str = "auto") -> Optional[Tuple[str, str, str]]:
    """(path, units, up axis) or None when the designer cancels."""
    dialog = QFileDialog(parent, f"Open garment {side}", folder, FILE_FILTER)
    dialog.setFileMode(QFileDialog.FileMode.ExistingFile)
    # The Qt dialog (not the platform one) is needed to add the units row.
    dialog.setOption(QFileDialog.Option.DontUseNativeDialog, True)
    combo = QComboBox(dialog)
    combo.setObjectName("unitsCombo")
    for u in UNITS:
        combo.addItem(UNIT_LABELS.get(u, u), u)  # a unit the engine adds shows by its name
    combo.setCurrentIndex(max(UNITS.index(units) if units in UNITS else 0, 0))
    up = QComboBox(dialog)
    up.setObjectName("upCombo")
    for u in UPS:
        up.addItem(UP_LABELS.get(u, u), u)
    up.setToolTip("Which axis of the file points up. Guessed from the hem, waist and cuffs; the method turns a "
                  "Z-up export (Blender, 3ds Max, CAD) to y up.")
    grid = dialog.layout()
    if isinstance(grid, QGridLayout):
        row = grid.rowCount()
        grid.addWidget(QLabel("Units:"), row, 0)
        grid.addWidget(combo, row, 1)
        grid.addWidget(QLabel("Up axis:"), row + 1, 0)
        grid.addWidget(up, row + 1, 1)
    if dialog.exec() != QFileDialog.DialogCode.Accepted or not dialog.selectedFiles():
        return None
    return dialog.selectedFiles()[0], combo.currentData(), up.currentData()
