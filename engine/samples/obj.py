"""Wavefront OBJ with fixed float formatting, so the same mesh gives the same bytes."""

from __future__ import annotations

from pathlib import Path

import numpy as np

from ..errors import GarmentError
from ..model import Garment


def write_obj(garment: Garment, path) -> Path:
    """Write vertices as 'v %.6f %.6f %.6f' and 1-based faces; returns the path."""
    path = Path(path)
    lines = [f"# {garment.name}: {len(garment.vertices)} vertices, {garment.n_faces} faces, metres, y-up"]
    lines += ["v %.6f %.6f %.6f" % tuple(p) for p in np.asarray(garment.vertices, float)]
    lines += ["f %d %d %d" % tuple(f) for f in np.asarray(garment.faces, np.int64) + 1]
    path.write_text("\n".join(lines) + "\n")
    return path


def read_obj(path) -> Garment:
    """Read back an OBJ of triangles (as written by ``write_obj``; texture and normal
    indices are ignored)."""
    path = Path(path)
    verts, faces = [], []
    for line in path.read_text().splitlines():
        if line.startswith("v "):
            verts.append([float(x) for x in line.split()[1:4]])
        elif line.startswith("f "):
            idx = [int(tok.split("/")[0]) - 1 for tok in line.split()[1:]]
            if len(idx) != 3:
                raise GarmentError(f"{path}: only triangle faces are supported, found a face with {len(idx)} corners")
            faces.append(idx)
    if not verts or not faces:
        raise GarmentError(f"{path}: no vertices or faces found; is it an OBJ mesh?")
    return Garment(name=path.stem, vertices=np.array(verts, float), faces=np.array(faces, np.int64), source=str(path))
