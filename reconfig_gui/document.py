"""The open design, as the application holds it.

A :class:`DocState` is immutable: the engine returns a new Design at every step and the
designer's actions build new ones, so undo is "put the previous state back". The
:class:`Document` is the only Qt-side owner of the current state and tells the views
when it changes.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Dict, Optional

from PySide6.QtCore import QObject, Signal
from PySide6.QtGui import QUndoStack

from engine.model import Design, Settings

from . import steps


@dataclass(frozen=True)
class DocState:
    design: Optional[Design] = None
    # The settings each step's current result was computed with (for staleness).
    computed: Dict[str, Settings] = field(default_factory=dict)

    def stale(self) -> set:
        return steps.stale_steps(self.design, self.computed)


class Document(QObject):
    changed = Signal()
    path_changed = Signal(str)

    def __init__(self, parent: Optional[QObject] = None):
        super().__init__(parent)
        self._state = DocState()
        self.undo_stack = QUndoStack(self)
        self._path = ""

    @property
    def state(self) -> DocState:
        return self._state

    @property
    def design(self) -> Optional[Design]:
        return self._state.design

    def set_state(self, state: DocState) -> None:
        """Replace the state (called by undo commands, never directly by views)."""
        self._state = state
        self.changed.emit()

    def reset(self, state: DocState, path: str = "") -> None:
        """A new document (new garments or an opened file): no undo history, clean."""
        self.undo_stack.clear()
        self._state = state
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
