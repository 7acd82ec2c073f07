"""The design's own garments as the assembly picture when no reconstruction is given:
each target garment's faces coloured by the panel whose region (segment) covers them.

A garment worked on as a remeshed copy is drawn as the window's 3D views draw it: on its
file's full mesh (engine.mesh.full), each full face in the colour of the working face
under it (engine.mesh.transfer), mapped onto the copy as the layout cut it (the seams the
regions follow). When the file moved or changed, the working copy is drawn and the
Reconstruction's note carries the message the views log.
"""

from __future__ import annotations

from typing import Optional

import numpy as np

from ..mesh.full import full_surface
from ..model import Design, Garment
from .options import Reconstruction


def target_reconstruction(design: Design, garment: str) -> Optional[Reconstruction]:
    """Reconstruction of garment "A" or "B" from its mesh and segments, or None when the
    design has no segments or none of its panels cover a face."""
    mesh = design.cut_garment(garment)
    segments = {s.id: s for s in (design.segments_a if garment == "A" else design.segments_b)}
    if mesh is None or not segments or len(mesh.faces) == 0:
        return None
    plan = design.assembly.get(garment)
    face_panel = np.full(len(mesh.faces), -1, dtype=np.int64)
    for p in design.panels:
        seg_id = (plan.regions.get(p.id) if plan is not None and p.id in plan.regions
                  else (p.seg_a if garment == "A" else p.seg_b))
        seg = segments.get(seg_id)
        if seg is None:
            continue
        faces = np.asarray(seg.flattening.faces, dtype=np.int64)
        faces = faces[(faces >= 0) & (faces < len(face_panel))]
        face_panel[faces] = p.id
    if not (face_panel >= 0).any():
        return None
    return on_full_mesh(mesh, face_panel, garment)


def on_full_mesh(mesh: Garment, face_panel: np.ndarray, side: str) -> Reconstruction:
    """The working copy ``mesh`` (its faces' panels ``face_panel`` (m,)) carried to its
    file's full mesh when it was remeshed and the file can be read again (full face j
    takes the panel of the working face it maps to); else the working copy itself, with a
    note saying why when there is a full mesh it could not use."""
    working = Reconstruction(np.asarray(mesh.vertices, float), np.asarray(mesh.faces, np.int64), face_panel)
    surface = full_surface(mesh)
    if surface is None:  # the garment is its file's own mesh
        return working
    if not surface.available:
        working.note = f"garment {side}: {surface.message}"
        return working
    full = surface.garment
    return Reconstruction(np.asarray(full.vertices, float), np.asarray(full.faces, np.int64),
                          surface.transfer.labels(face_panel))
