"""Error messages as a designer reads them.

The engine writes its messages for people, but a message it passes on from a library
can still carry Python's exception names ("ValueError: string or file could not be
read..."). The window removes those names (the full report stays behind "Show Details")
and says which garment and which file a reading problem is about.
"""

from __future__ import annotations

import re
from pathlib import Path

# "ValueError: ", "numpy.linalg.LinAlgError: ", "struct.error: " ... as a prefix of a clause.
_EXCEPTION_NAME = re.compile(r"\b(?:[A-Za-z_][\w]*\.)*(?:[A-Z]\w*(?:Error|Exception|Warning)|error|Error):\s+")
_NOT_READ = re.compile(r"cannot be read as an? ([\w.]+) mesh", re.IGNORECASE)


def plain(text: str) -> str:
    """``text`` without Python exception names."""
    return _EXCEPTION_NAME.sub("", str(text)).strip()


def garment_not_read(side: str, path: str, engine_message: str) -> str:
    """'Could not read garment A from <file>: the file is not a valid OBJ mesh (<detail>). ...'"""
    name = Path(path).name
    text = plain(engine_message)
    for prefix in (f"{path}: ", f"{name}: "):
        if text.startswith(prefix):
            text = text[len(prefix):]
    text = _NOT_READ.sub(lambda m: f"the file is not a valid {m.group(1).upper()} mesh", text)
    return f"Could not read garment {side} from {name}: {text}"


def unexpected(title: str, exc: BaseException) -> str:
    """A failure the engine did not foresee (a bug): say so plainly, details on request."""
    detail = plain(str(exc)) or "no message"
    return (f"{title} failed unexpectedly ({detail}). The design is as it was; "
            "Show Details has the technical report for a bug report.")
