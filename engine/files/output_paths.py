"""Output paths checked before the work: every command (and the window's save and
export dialogs) calls these first, so that a path that cannot be written is refused in a
moment with one message, not after minutes of computing with a traceback.

Permission bits are not trusted: root passes every ``os.access`` test, and special file
systems (/proc, /sys) refuse files whatever the bits say. So the check makes (and removes)
a real file in the nearest folder that exists.
"""

from __future__ import annotations

import os
import tempfile
from pathlib import Path

from ..errors import OutputError


def _nearest_existing(folder: Path) -> Path:
    """``folder`` itself or its nearest ancestor that exists (as anything, file or folder)."""
    p = folder
    while not os.path.lexists(p) and p != p.parent:
        p = p.parent
    return p


def _probe(folder: Path, path: Path, what: str) -> None:
    """Raise OutputError unless a file can be created in the existing ``folder``."""
    if not folder.is_dir():
        raise OutputError(
            f"cannot write {what} {path}: {folder} is not a folder; choose a path inside a folder"
        )
    try:
        fd, probe = tempfile.mkstemp(prefix=".reconfig-probe-", dir=folder)
        os.close(fd)
        os.unlink(probe)
    except OSError as exc:
        raise OutputError(
            f"cannot write {what} {path}: files cannot be made in {folder} ({exc.strerror or exc}); "
            "choose a folder you can write to"
        ) from None


def check_output_file(path: str | os.PathLike, what: str = "the output file", make_folders: bool = True) -> Path:
    """Check that a file can be written at ``path`` (its folder exists, or can be made
    when ``make_folders``; the path is not a folder; the folder takes new files).
    Returns the path; raises OutputError with what to do."""
    text = os.fspath(path)
    if not text.strip():
        raise OutputError(f"no file name given for {what}; give a path such as out/result.json")
    p = Path(text)
    if p.is_dir():
        raise OutputError(f"cannot write {what} {p}: it is a folder; give a file name inside it")
    folder = p.parent if str(p.parent) else Path(".")
    if not make_folders and not folder.is_dir():
        if os.path.lexists(folder):
            raise OutputError(f"cannot write {what} {p}: {folder} is not a folder; choose a path inside a folder")
        raise OutputError(f"cannot write {what} {p}: the folder {folder} does not exist; create it or choose another")
    _probe(_nearest_existing(folder), p, what)
    if p.exists() and not os.access(p, os.W_OK):
        raise OutputError(f"cannot write {what} {p}: the file exists and is read-only; choose another name")
    return p


def check_output_folder(path: str | os.PathLike, what: str = "the output folder") -> Path:
    """Check that ``path`` is a folder that takes new files, or can be made as one.
    Returns the path; raises OutputError with what to do."""
    text = os.fspath(path)
    if not text.strip():
        raise OutputError(f"no folder given for {what}; give a folder such as out/")
    p = Path(text)
    if os.path.lexists(p) and not p.is_dir():
        raise OutputError(f"cannot write {what} {p}: it exists and is not a folder; give a folder for the results")
    _probe(_nearest_existing(p), p, what)
    return p


def os_error_message(exc: OSError) -> str:
    """One line for an OS error met while reading or writing: which file, what went wrong."""
    name = exc.filename if exc.filename is not None else "a file"
    other = f" -> {exc.filename2}" if getattr(exc, "filename2", None) else ""
    why = exc.strerror or str(exc) or type(exc).__name__
    return f"{name}{other}: {why}; check the path, that its folder exists and that you may write there"
