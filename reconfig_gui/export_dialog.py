"""File > Export templates: which formats, the paper, and the folder to write to."""

from __future__ import annotations

from pathlib import Path
from typing import Dict, List, Optional, Tuple

from PySide6.QtWidgets import (QCheckBox, QComboBox, QDialog, QDialogButtonBox, QFileDialog, QFormLayout,
                               QHBoxLayout, QLineEdit, QPushButton, QVBoxLayout, QWidget)

# File name ending of each engine export format.
SUFFIX = {"pdf-tiled": "-tiled.pdf", "pdf-sheet": "-sheet.pdf", "svg": ".svg", "dxf": ".dxf",
          "assembly": "-assembly.pdf", "marker": "-marker.pdf"}
LABELS = {"pdf-tiled": "PDF, tiled on home-printer pages", "pdf-sheet": "PDF, one large sheet",
          "svg": "SVG", "dxf": "DXF (AAMA layers)", "assembly": "Assembly instructions (PDF)",
          "marker": "Fabric marker (PDF)"}
PAPERS = ("a4", "letter", "a3", "a0")


def output_paths(folder: str, name: str, formats: List[str]) -> Dict[str, str]:
    return {f: str(Path(folder) / f"{name}{SUFFIX.get(f, '.' + f)}") for f in formats}


class ExportDialog(QDialog):
    def __init__(self, formats, folder: str = "", parent: Optional[QWidget] = None):
        super().__init__(parent)
        self.setWindowTitle("Export templates")
        self.checks: Dict[str, QCheckBox] = {}
        form = QFormLayout()
        box = QVBoxLayout()
        for f in formats:
            c = QCheckBox(LABELS.get(f, f))
            c.setChecked(f in ("pdf-tiled", "svg", "assembly"))
            self.checks[f] = c
            box.addWidget(c)
        holder = QWidget()
        holder.setLayout(box)
        form.addRow("Formats", holder)
        self.paper = QComboBox()
        self.paper.addItems(PAPERS)
        form.addRow("Paper", self.paper)
        self.folder = QLineEdit(folder or str(Path.home()))
        browse = QPushButton("Browse…")
        browse.clicked.connect(self._browse)
        row = QHBoxLayout()
        row.addWidget(self.folder, 1)
        row.addWidget(browse)
        form.addRow("Folder", row)
        buttons = QDialogButtonBox(QDialogButtonBox.StandardButton.Ok | QDialogButtonBox.StandardButton.Cancel)
        buttons.accepted.connect(self.accept)
        buttons.rejected.connect(self.reject)
        layout = QVBoxLayout(self)
        layout.addLayout(form)
        layout.addWidget(buttons)

    def _browse(self) -> None:
        folder = QFileDialog.getExistingDirectory(self, "Export to", self.folder.text())
        if folder:
            self.folder.setText(folder)

    def choice(self) -> Tuple[str, List[str], str]:
        """(folder, formats, paper)."""
        return self.folder.text(), [f for f, c in self.checks.items() if c.isChecked()], self.paper.currentText()
