"""The design's own garments as the assembly picture when no reconstruction is given:
each target garment's faces coloured by the panel whose region (segment) covers them."""

from __future__ import annotations

from typing import Optional

import numpy as np

from ..model import Design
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
    return Reconstruction(np.asarray(mesh.vertices, float), np.asarray(mesh.faces, np.int64), face_panel)
