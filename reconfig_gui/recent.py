"""Recent files, kept in QSettings (the same store as the window layout)."""

from __future__ import annotations

import hashlib
from pathlib import Path
from typing import List, Optional, Tuple

from PySide6.QtCore import QSettings

MAX_RECENT = 8


def recent_files(settings: QSettings, key: str = "recent/garments") -> List[str]:
    value = settings.value(key, [])
    if isinstance(value, str):  # QSettings returns a lone string for a one-item list
        value = [value]
    return [p for p in (value or []) if Path(p).is_file()]


def add_recent(settings: QSettings, path: str, key: str = "recent/garments") -> List[str]:
    path = str(Path(path).resolve())
    items = [p for p in recent_files(settings, key) if p != path]
    items.insert(0, path)
    items = items[:MAX_RECENT]
    settings.setValue(key, items)
    return items


def _reading_key(path: str) -> str:
    # a digest, not the path: QSettings reads the slashes of a path key as groups
    return "readings/" + hashlib.sha1(str(Path(path).resolve()).encode("utf-8")).hexdigest()


def remember_reading(settings: QSettings, path: str, units: str, up: str) -> None:
    """How garment ``path`` was read (its units, the axis that was up in the file), so
    that opening it again from the recent files reads it the same way, the designer's
    overrides included, instead of guessing again."""
    settings.setValue(_reading_key(path), f"{units} {up}")


def reading(settings: QSettings, path: str) -> Tuple[Optional[str], Optional[str]]:
    """(units, up) ``path`` was last read with, or (None, None)."""
    value = str(settings.value(_reading_key(path), "") or "").split()
    return (value[0], value[1]) if len(value) == 2 else (None, None)


DESIGNS = "recent/designs"  # saved designs, for File > Open recent design


def last_folder(settings: QSettings, kind: str, fallback: str = "") -> str:
    """The folder the designer last used for ``kind`` ("designs", "garments") files, so
    a dialog starts there and not in the program's folder."""
    folder = str(settings.value(f"folders/{kind}", "") or "")
    return folder if folder and Path(folder).is_dir() else fallback


def remember_folder(settings: QSettings, kind: str, path: str) -> None:
    p = Path(path)
    settings.setValue(f"folders/{kind}", str((p if p.is_dir() else p.parent).resolve()))
