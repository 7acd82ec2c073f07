"""The one way errors reach the designer: a plain message, a traceback only on request."""

from __future__ import annotations

from typing import Optional

from PySide6.QtCore import Qt
from PySide6.QtWidgets import QMessageBox, QWidget


def error_box(parent: Optional[QWidget], title: str, message: str, details: str = "") -> QMessageBox:
    box = QMessageBox(QMessageBox.Icon.Warning, title, message, QMessageBox.StandardButton.Ok, parent)
    box.setObjectName("errorBox")
    if details:
        # QMessageBox adds a "Show Details..." button for the detailed text.
        box.setDetailedText(details)
    return box


def show_error(parent: Optional[QWidget], title: str, message: str, details: str = "") -> QMessageBox:
    """Show without blocking: the window stays usable while the message is up."""
    box = error_box(parent, title, message, details)
    box.setWindowModality(Qt.WindowModality.NonModal)
    box.setAttribute(Qt.WidgetAttribute.WA_DeleteOnClose)
    box.show()
    return box
