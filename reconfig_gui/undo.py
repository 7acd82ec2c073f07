"""Undo commands. Every designer action is one design swap on the Document."""

from __future__ import annotations

from typing import Optional

from PySide6.QtGui import QUndoCommand

from engine.model import Design

from .document import Document

# QUndoCommand.id for mergeable commands: consecutive edits of one setting are one step.
MERGE_SETTING = 1


class DesignCommand(QUndoCommand):
    """Replace the document's design with ``new``; undo puts the previous one back."""

    def __init__(self, document: Document, new: Optional[Design], text: str, merge_key: Optional[str] = None,
                 old: Optional[Design] = None):
        super().__init__(text)
        self._doc = document
        # ``old``: the design before the step when it is not the open one (a history
        # read back from disk, see history.py).
        self._old = document.design if old is None else old
        self._new = new
        self._merge_key = merge_key

    def id(self) -> int:
        return MERGE_SETTING if self._merge_key else -1

    def mergeWith(self, other: QUndoCommand) -> bool:
        if not isinstance(other, DesignCommand) or other._merge_key != self._merge_key:
            return False
        self._new = other._new
        self.setText(other.text())
        return True

    def redo(self) -> None:
        self._doc.set_design(self._new)

    def undo(self) -> None:
        self._doc.set_design(self._old)


def push(document: Document, new: Optional[Design], text: str, merge_key: Optional[str] = None) -> None:
    document.undo_stack.push(DesignCommand(document, new, text, merge_key))
