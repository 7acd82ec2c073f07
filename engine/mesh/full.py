"""The full mesh of a garment worked on as a remeshed copy: read again from its file when
needed, never stored in a design or session file (a 120k-face mesh would add megabytes to
every save and every undo step).

The garment keeps its file's path, size and SHA-256 (Garment.source, source_size,
source_digest, set by engine.mesh.load). :func:`full_surface` reads the file again with
the same welding, units and orientation as the load, checks it is the file the copy was
made from, and maps its faces to the copy's (engine.mesh.transfer). When the file is gone
or has changed, it says so and the caller falls back to the working copy. Results are
kept for the last few garments while their files' size and modification time stay the
same, since the window redraws often and a read of 120k faces takes seconds.
"""

from __future__ import annotations

import hashlib
import threading
from collections import OrderedDict
from dataclasses import dataclass
from pathlib import Path
from typing import Optional

import numpy as np

from ..errors import GarmentError
from ..model import Garment
from .transfer import FaceTransfer, map_faces

CACHE_SIZE = 4
_cache: "OrderedDict[tuple, tuple]" = OrderedDict()  # key -> (file stamp, FullSurface)
_lock = threading.Lock()  # the window's workers and its redraws share the cache


@dataclass
class FullSurface:
    """What is known of a garment's full mesh.

    garment: the full mesh as a Garment (vertices (n, 3) metres, faces (m, 3)), or None
    when it cannot be used; transfer: its faces mapped to the working copy's, or None;
    message: why not (the file moved, changed, or cannot be read), "" when available.
    """

    garment: Optional[Garment]
    transfer: Optional[FaceTransfer]
    message: str = ""

    @property
    def available(self) -> bool:
        return self.garment is not None and self.transfer is not None


def file_digest(path: str | Path) -> str:
    """SHA-256 (hex) of a file's bytes."""
    h = hashlib.sha256()
    with open(path, "rb") as fh:
        for block in iter(lambda: fh.read(1 << 20), b""):
            h.update(block)
    return h.hexdigest()


def full_surface(garment: Garment) -> Optional[FullSurface]:
    """The full mesh behind ``garment`` (None: the garment is its file's own mesh, nothing
    to carry back). Never raises for a missing or changed file: the result's message
    says what happened and what to do."""
    if not garment.source_faces:
        return None
    key = (garment.source, garment.source_digest, garment.source_size, garment.n_faces,
           hashlib.sha1(np.ascontiguousarray(garment.faces, dtype=np.int64).tobytes()).hexdigest())
    stamp = _stamp(garment.source)
    with _lock:
        kept = _cache.get(key)
        if kept is not None and kept[0] == stamp:  # the file is as it was read: no need to read it again
            _cache.move_to_end(key)
            return kept[1]
    found = _read(garment)
    if found.available:  # a failure is not kept: the user may put the file back
        with _lock:
            _cache[key] = (stamp, found)
            while len(_cache) > CACHE_SIZE:
                _cache.popitem(last=False)
    return found


def _stamp(path: str) -> tuple:
    """(size, mtime in ns) of a file, () when it is not there: a cached full mesh is used
    only while its file's stamp is unchanged (a stat per redraw, not a read)."""
    try:
        st = Path(path).stat()
    except OSError:
        return ()
    return (st.st_size, st.st_mtime_ns)


def _fallback(garment: Garment, why: str) -> FullSurface:
    return FullSurface(None, None, f"{why}; showing and measuring the working copy of {garment.n_faces} faces "
                                   f"instead of the file's {garment.source_faces}.")


def _read(garment: Garment) -> FullSurface:
    from .read import read_mesh
    from .validate import check_raw

    path = Path(garment.source)
    if not garment.source or not path.is_file():
        return _fallback(garment, f"{path}: the garment's full mesh file is no longer there (moved or deleted); "
                                  "put it back there to see and measure the full mesh")
    try:
        if garment.source_size and path.stat().st_size != garment.source_size:
            return _changed(garment, path)
        if garment.source_digest and file_digest(path) != garment.source_digest:
            return _changed(garment, path)
        checked = check_raw(read_mesh(path), garment.units or "auto")
    except (GarmentError, OSError) as exc:
        return _fallback(garment, f"{path}: the full mesh cannot be read again ({exc})")
    if len(checked.faces) != garment.source_faces:  # an older design without a digest
        return _changed(garment, path)
    full = Garment(name=garment.name, vertices=checked.vertices, faces=checked.faces, source=str(path),
                   units=garment.units, scale=garment.scale)
    return FullSurface(full, map_faces(full.vertices, full.faces, garment.vertices, garment.faces))


def _changed(garment: Garment, path: Path) -> FullSurface:
    return _fallback(garment, f"{path}: the file changed since the garment was loaded from it, so its faces are "
                              "not the ones the working copy was made from; open the garment again to use it")
