"""The undo history, kept beside a saved design so it can be offered after reopening.

A design file holds one design. Its history is the designs before each undoable step,
written to a folder next to it (``skirt.json`` -> ``skirt.history/``): an index with
each step's name and the file of the design before it, plus a fingerprint of the saved
design file so a history is offered only with the very file it was saved with (a design
written again by the command line or another program has lost its history).

Each step is a whole design, garments included (about 17 MB and 1.4 s to write for the
bundled pair), so only the last MAX_STEPS are kept, and a design already written by an
earlier save is linked into the new history instead of written again: a save writes
only the steps made since the last one.
"""

from __future__ import annotations

import hashlib
import json
import os
import shutil
import threading
from pathlib import Path
from typing import Dict, List, Optional, Tuple

from PySide6.QtCore import QObject, Signal

from engine.files.design_io import load_design, save_design
from engine.errors import ReconfigError
from engine.model import Design

MAX_STEPS = 5
# id(design) -> (the design, the file it was last written to). The design is held so
# that its id is not reused by another object while the entry exists.
_written: Dict[int, Tuple[Design, Path]] = {}
INDEX = "index.json"
VERSION = 1


def folder_for(design_path: str) -> Path:
    p = Path(design_path)
    name = p.name[: -len(".json")] if p.name.endswith(".json") else p.name
    return p.with_name(name + ".history")


def _fingerprint(path: str) -> str:
    return hashlib.sha256(Path(path).read_bytes()).hexdigest()


def steps_of(stack) -> List[Tuple[str, Design]]:
    """(step name, design before it) for the done steps of a QUndoStack of DesignCommands,
    oldest first, the last MAX_STEPS only."""
    out = []
    for i in range(stack.index()):
        cmd = stack.command(i)
        before = getattr(cmd, "_old", None)
        if isinstance(before, Design):
            out.append((cmd.text(), before))
    return out[-MAX_STEPS:]


def save(design_path: str, steps: List[Tuple[str, Design]]) -> Path:
    """Write ``steps`` beside the (already written) design file; no steps: remove the folder."""
    folder = folder_for(design_path)
    if not steps:
        shutil.rmtree(folder, ignore_errors=True)
        return folder
    tmp = folder.with_name(folder.name + ".tmp")
    shutil.rmtree(tmp, ignore_errors=True)
    tmp.mkdir(parents=True)
    entries = []
    for i, (text, before) in enumerate(steps):
        name = f"{i:03d}.json"
        _write_or_link(before, tmp / name)
        entries.append({"text": text, "before": name})
    index = {"version": VERSION, "design": Path(design_path).name, "fingerprint": _fingerprint(design_path),
             "steps": entries}
    (tmp / INDEX).write_text(json.dumps(index, indent=1))
    # Swap in whole: a crash while writing leaves the previous history, not half of one.
    old = folder.with_name(folder.name + ".old")
    shutil.rmtree(old, ignore_errors=True)
    if folder.exists():
        os.replace(folder, old)
    os.replace(tmp, folder)
    shutil.rmtree(old, ignore_errors=True)
    _written.clear()  # the files of earlier histories are gone or superseded
    for entry, (_, before) in zip(entries, steps):
        _written[id(before)] = (before, folder / entry["before"])
    return folder


def _write_or_link(design: Design, target: Path) -> None:
    known = _written.get(id(design))
    if known is not None and known[0] is design and known[1].is_file():
        try:
            os.link(known[1], target)  # the old folder is removed afterwards: the link keeps the data
            return
        except OSError:
            pass  # another file system: write it again
    save_design(design, target)


def count(design_path: str) -> int:
    """How many steps a history beside ``design_path`` offers (0: none, or not for this file)."""
    index = _index(design_path)
    return len(index["steps"]) if index else 0


def _index(design_path: str) -> Optional[dict]:
    try:
        index = json.loads((folder_for(design_path) / INDEX).read_text())
        if index.get("version") != VERSION or index.get("fingerprint") != _fingerprint(design_path):
            return None
        return index
    except (OSError, ValueError, AttributeError):
        return None


def load(design_path: str) -> List[Tuple[str, Design]]:
    """The steps saved with this design file, oldest first ([] when none or stale)."""
    index = _index(design_path)
    if not index:
        return []
    folder = folder_for(design_path)
    return [(e["text"], load_design(folder / e["before"])) for e in index["steps"]]


class BackgroundWriter(QObject):
    """Writes histories in a thread of its own: a step of a real design takes a second or
    more to write, and Save must not freeze the window for them. Designs are immutable,
    so the thread reads them safely; one history is written at a time (a lock), and
    :meth:`wait` lets an Open or the window's close finish a pending one first."""

    failed = Signal(str)  # a message for the log, delivered on the GUI thread

    def __init__(self, parent=None):
        super().__init__(parent)
        self._lock = threading.Lock()
        self._threads: List[threading.Thread] = []

    def submit(self, design_path: str, steps: List[Tuple[str, Design]]) -> None:
        def run():
            with self._lock:
                try:
                    save(design_path, steps)
                except (OSError, ValueError, ReconfigError) as exc:
                    self.failed.emit(f"the undo history was not saved with {design_path}: {exc}")

        self._threads = [t for t in self._threads if t.is_alive()]
        thread = threading.Thread(target=run, name="reconfig-history", daemon=True)
        self._threads.append(thread)
        thread.start()

    def wait(self, timeout_s: float = 120.0) -> None:
        for thread in list(self._threads):
            thread.join(timeout_s)
        self._threads = [t for t in self._threads if t.is_alive()]
