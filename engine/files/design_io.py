"""Reading and writing design files (``design.json``), versioned and atomic."""

from __future__ import annotations

import os

from ..errors import FileFormatError
from .jsonio import from_jsonable, read_json, to_jsonable, write_json_atomic
from ..model import FORMAT_VERSION, Design

KIND = "reconfig-design"


def design_to_dict(design: Design) -> dict:
    return {"kind": KIND, "version": FORMAT_VERSION, "design": to_jsonable(design)}


def save_design(design: Design, path: str | os.PathLike) -> None:
    """Write ``design`` to ``path`` atomically (temporary file, then rename)."""
    write_json_atomic(path, design_to_dict(design))


def design_from_dict(data: dict, source: str = "design") -> Design:
    if not isinstance(data, dict) or data.get("kind") != KIND:
        raise FileFormatError(f"{source}: not a reconfig design file.")
    version = data.get("version")
    if version != FORMAT_VERSION:
        raise FileFormatError(
            f"{source}: design file version {version}, this program reads version "
            f"{FORMAT_VERSION}. Open it with the matching release of reconfig."
        )
    try:
        return from_jsonable(Design, data["design"])
    except (KeyError, TypeError, ValueError) as exc:
        raise FileFormatError(f"{source}: the design file is damaged ({exc}).") from None


def load_design(path: str | os.PathLike) -> Design:
    return design_from_dict(read_json(path, "design"), str(path))
