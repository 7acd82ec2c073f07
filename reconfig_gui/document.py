"""The open design, as the application holds it.

Designs are treated as immutable: the engine returns a new Design at every step and
the designer's actions build new ones, so undo is "put the previous design back". The
:class:`Document` is the only Qt-side owner of the current design and tells the views
when it changes.
"""

from __future__ import annotations

from typing import Optional

from PySide6.QtCore import QObject, Signal
from PySide6.QtGui import QUndoStack

from engine.model import Design


class Document(QObject):
    changed = Signal()
    path_changed = Signal(str)

    def __init__(self, parent: Optional[QObject] = None):
        super().__init__(parent)
        self._design: Optional[Design] = None
        self.undo_stack = QUndoStack(self)
        self._path = ""

    @property
    def design(self) -> Optional[Design]:
        return self._design

    def set_design(self, design: Optional[Design]) -> None:
        """Replace the design (called by undo commands, never directly by views)."""
        self._design = design
        self.changed.emit()

    def reset(self, design: Optional[Design], path: str = "") -> None:
        """A new document (an opened file): no undo history, nothing unsaved."""
        self.undo_stack.clear()
        self._design = design
        self.set_path(path)
        self.undo_stack.setClean()
        self.changed.emit()

    def path(self) -> str:
        return self._path

    def set_path(self, path: str) -> None:
        self._path = path
        self.path_changed.emit(path)

    def is_dirty(self) -> bool:
        return not self.undo_stack.isClean()

    def mark_clean(self) -> None:
        self.undo_stack.setClean()
