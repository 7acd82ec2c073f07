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

CACHE_SIZE = 6  # full meshes and mappings each: both garments, their cut and uncut copies
_meshes: "OrderedDict[tuple, tuple]" = OrderedDict()  # file key -> (file stamp, the full mesh as a Garment)
_transfers: "OrderedDict[tuple, FullSurface]" = OrderedDict()  # + the working copy's faces and vertices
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
    to carry back), its faces mapped to ``garment``'s as they lie now (the layout's cut of
    the copy, Design.cut_garment, slides its seam vertices: its mapping follows the smoothed
    seams). Never raises for a missing or changed file: the result's message says what
    happened and what to do."""
    if not garment.source_faces:
        return None
    file_key = (garment.source, garment.source_digest, garment.source_size, garment.source_faces, garment.units,
                garment.up)
    stamp = _stamp(garment.source)
    with _lock:
        kept = _meshes.get(file_key)
        full = kept[1] if kept is not None and kept[0] == stamp else None  # the file as it was read
    if full is None:
        read = _read(garment)
        if not isinstance(read, Garment):
            return read  # a failure is not kept: the user may put the file back
        full = read
        _keep(_meshes, file_key, (stamp, full))
    key = (file_key, stamp, _digest_array(garment.faces, np.int64), _digest_array(garment.vertices, np.float64))
    with _lock:
        found = _transfers.get(key)
        if found is not None:
            _transfers.move_to_end(key)
            return found
    found = FullSurface(full, map_faces(full.vertices, full.faces, garment.vertices, garment.faces))
    _keep(_transfers, key, found)
    return found


def remember(garment: Garment, vertices: np.ndarray, faces: np.ndarray) -> None:
    """Keep the full mesh the loader has just read and checked (vertices (n, 3) metres, faces
    (m, 3), as :func:`full_surface` would read them again) for ``garment``, its working copy:
    in the process that loaded it, the file is then not read a second time."""
    if not garment.source_faces:
        return
    file_key = (garment.source, garment.source_digest, garment.source_size, garment.source_faces, garment.units,
                garment.up)
    full = Garment(name=garment.name, vertices=np.asarray(vertices, dtype=np.float64),
                   faces=np.asarray(faces, dtype=np.int64), source=garment.source, units=garment.units,
                   scale=garment.scale, up=garment.up)
    _keep(_meshes, file_key, (_stamp(garment.source), full))


def _digest_array(a: np.ndarray, dtype) -> str:
    return hashlib.sha1(np.ascontiguousarray(a, dtype=dtype).tobytes()).hexdigest()


def _keep(cache: OrderedDict, key, value) -> None:
    with _lock:
        cache[key] = value
        cache.move_to_end(key)
        while len(cache) > CACHE_SIZE:
            cache.popitem(last=False)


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


def _read(garment: Garment):
    """The full mesh as a Garment, or a FullSurface saying why it cannot be used."""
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
        checked = check_raw(read_mesh(path), garment.units or "auto", garment.up or "y")
    except (GarmentError, OSError) as exc:
        return _fallback(garment, f"{path}: the full mesh cannot be read again ({exc})")
    if len(checked.faces) != garment.source_faces:  # an older design without a digest
        return _changed(garment, path)
    return Garment(name=garment.name, vertices=checked.vertices, faces=checked.faces, source=str(path),
                   units=garment.units, scale=garment.scale, up=garment.up)


def _changed(garment: Garment, path: Path) -> FullSurface:
    return _fallback(garment, f"{path}: the file changed since the garment was loaded from it, so its faces are "
                              "not the ones the working copy was made from; open the garment again to use it")
