"""Versioned JSON for the engine's dataclasses, written atomically.

Numpy arrays become ``{"__nd__": dtype, "shape": [...], "data": [...]}``; nested
dataclasses are rebuilt from their type hints, so a file reads back equal to what was
written. Files are written to a temporary file in the same folder, then renamed, so a
crash never leaves a half-written file where a good one was.
"""

from __future__ import annotations

import base64
import dataclasses
import json
import os
import tempfile
import typing
from pathlib import Path
from typing import Any

import zlib

import numpy as np

from ..errors import FileFormatError


def to_jsonable(obj: Any) -> Any:
    """Convert dataclasses, numpy arrays and scalars, tuples and dicts to plain JSON data."""
    if dataclasses.is_dataclass(obj) and not isinstance(obj, type):
        return {f.name: to_jsonable(getattr(obj, f.name)) for f in dataclasses.fields(obj)}
    if isinstance(obj, np.ndarray):
        small = obj.size <= 16 and (obj.dtype.kind != "f" or bool(np.isfinite(obj).all()))
        if small or obj.dtype == object:
            return {"__nd__": str(obj.dtype), "shape": list(obj.shape), "data": obj.ravel().tolist()}
        # Big arrays (meshes, flattenings) as compressed little-endian bytes: a design with
        # 600 flattened candidates is then a few MB instead of tens.
        raw = np.ascontiguousarray(obj, dtype=obj.dtype.newbyteorder("<")).tobytes()
        return {"__nd__": str(obj.dtype), "shape": list(obj.shape),
                "zb64": base64.b64encode(zlib.compress(raw, 6)).decode("ascii")}
    if isinstance(obj, (np.integer,)):
        return int(obj)
    if isinstance(obj, (float, np.floating)):
        f = float(obj)
        # JSON has no NaN or infinity; keep them (an unknown distance is NaN) as a tagged string.
        return f if np.isfinite(f) else {"__float__": repr(f)}
    if isinstance(obj, (np.bool_,)):
        return bool(obj)
    if isinstance(obj, dict):
        return {str(k): to_jsonable(v) for k, v in obj.items()}
    if isinstance(obj, (list, tuple)):
        return [to_jsonable(v) for v in obj]
    if isinstance(obj, Path):
        return str(obj)
    return obj


def _decode(value: Any, hint: Any) -> Any:
    if value is None:
        return None
    if isinstance(value, dict) and "__float__" in value:
        return float(value["__float__"])
    if isinstance(value, dict) and "__nd__" in value:
        dtype = np.dtype(value["__nd__"])
        if "zb64" in value:
            raw = zlib.decompress(base64.b64decode(value["zb64"]))
            return np.frombuffer(raw, dtype=dtype.newbyteorder("<")).astype(dtype).reshape(value["shape"])
        return np.asarray(value["data"], dtype=dtype).reshape(value["shape"])
    origin = typing.get_origin(hint)
    args = typing.get_args(hint)
    if origin is typing.Union:
        non_none = [a for a in args if a is not type(None)]
        return _decode(value, non_none[0]) if len(non_none) == 1 else value
    if dataclasses.is_dataclass(hint) and isinstance(value, dict):
        return from_jsonable(hint, value)
    if origin in (list, typing.List) and args:
        return [_decode(v, args[0]) for v in value]
    if origin in (tuple, typing.Tuple) and args:
        if len(args) == 2 and args[1] is Ellipsis:
            return tuple(_decode(v, args[0]) for v in value)
        return tuple(_decode(v, a) for v, a in zip(value, args))
    if origin in (dict, typing.Dict) and args:
        key = int if args[0] is int else (lambda k: k)  # JSON keys are strings
        return {key(k): _decode(v, args[1]) for k, v in value.items()}
    if isinstance(value, dict):
        return {k: _decode(v, Any) for k, v in value.items()}
    if isinstance(value, list) and hint is Any:
        return [_decode(v, Any) for v in value]
    return value


def from_jsonable(cls: type, data: dict) -> Any:
    """Rebuild dataclass ``cls`` from :func:`to_jsonable` output. Unknown keys are ignored."""
    hints = typing.get_type_hints(cls)
    kwargs = {}
    for f in dataclasses.fields(cls):
        if f.name in data:
            kwargs[f.name] = _decode(data[f.name], hints.get(f.name, Any))
    return cls(**kwargs)


def write_json_atomic(path: str | os.PathLike, data: Any, indent: int | None = None) -> None:
    """Write ``data`` as JSON to ``path`` through a temporary file and a rename."""
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    fd, tmp = tempfile.mkstemp(prefix=f".{path.name}.", suffix=".tmp", dir=path.parent)
    try:
        with os.fdopen(fd, "w", encoding="utf-8") as fh:
            json.dump(data, fh, indent=indent, allow_nan=False)
            fh.flush()
            os.fsync(fh.fileno())
        # mkstemp makes the file private (0600); a design is an ordinary document.
        umask = os.umask(0)
        os.umask(umask)
        os.chmod(tmp, 0o666 & ~umask)
        os.replace(tmp, path)
    except BaseException:
        try:
            os.unlink(tmp)
        except OSError:
            pass
        raise


def read_json(path: str | os.PathLike, kind: str) -> Any:
    """Read a JSON file, with a clear message for a missing or damaged one."""
    path = Path(path)
    try:
        with open(path, encoding="utf-8") as fh:
            return json.load(fh)
    except FileNotFoundError:
        raise FileFormatError(f"{path}: no such {kind} file.") from None
    except (json.JSONDecodeError, UnicodeDecodeError) as exc:
        raise FileFormatError(
            f"{path}: this {kind} file is damaged ({exc.__class__.__name__}: {exc}). "
            "Open an earlier copy or the autosaved recovery file."
        ) from None
    except OSError as exc:
        raise FileFormatError(f"{path}: cannot read this {kind} file ({exc.strerror}).") from None
