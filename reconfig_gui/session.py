"""Saving and opening sessions, autosave and crash recovery.

A session file is the engine's design file (design_io: versioned, written atomically),
so the command line and the application read the same files. While there is unsaved
work, the design is also written every ``AUTOSAVE_MS`` to a recovery file; a clean exit
removes it, so a recovery file found at start-up means the last run did not end well.
"""

from __future__ import annotations

import os
from pathlib import Path
from typing import Callable, Optional

from PySide6.QtCore import QObject, QStandardPaths, QTimer, Signal

from engine.files.design_io import load_design, save_design
from engine.model import Design

FILE_FILTER = "Reconfig design (*.json);;All files (*)"
AUTOSAVE_MS = 60_000


def default_recovery_dir() -> Path:
    base = QStandardPaths.writableLocation(QStandardPaths.StandardLocation.AppDataLocation)
    return Path(base or Path.home() / ".reconfig") / "recovery"


def save_session(design: Design, path: str) -> None:
    save_design(design, path)


def open_session(path: str) -> Design:
    """Raises engine FileFormatError (a message for the designer) on a bad file."""
    return load_design(path)


class Autosaver(QObject):
    """Writes the design to the recovery file on a timer while there is unsaved work."""

    saved = Signal(str)
    failed = Signal(str)

    def __init__(self, get_design: Callable[[], Optional[Design]], is_dirty: Callable[[], bool],
                 folder: Optional[Path] = None, interval_ms: int = AUTOSAVE_MS, parent=None):
        super().__init__(parent)
        self._get, self._dirty = get_design, is_dirty
        self.folder = Path(folder) if folder else default_recovery_dir()
        self.timer = QTimer(self)
        self.timer.setInterval(interval_ms)
        self.timer.timeout.connect(self.save_now)
        self.timer.start()

    @property
    def path(self) -> Path:
        return self.folder / "recovery-design.json"

    def save_now(self) -> bool:
        design = self._get()
        if design is None or not self._dirty():
            return False
        try:
            save_design(design, self.path)
        except (OSError, ValueError) as exc:
            self.failed.emit(f"autosave failed: {exc}")
            return False
        self.saved.emit(str(self.path))
        return True

    def has_recovery(self) -> bool:
        return self.path.is_file()

    def load_recovery(self) -> Design:
        return load_design(self.path)

    def discard(self) -> None:
        try:
            os.unlink(self.path)
        except FileNotFoundError:
            pass

    def stop(self) -> None:
        self.timer.stop()
