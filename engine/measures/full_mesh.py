"""The measures of a garment the method worked on as a remeshed copy, taken on the file's
full mesh (engine.mesh.full): the paper's measures compare against the input garment, and
the input is the file, not the copy.

For each such garment (``Garment.source_faces`` > 0):
- E_rec against the full surface (the headline E_rec of that garment, see
  engine.measures.metrics) and against the working copy, both reported;
- the areas of the copy and the full mesh and their ratio (the remesh keeps the surface
  within half an edge length, so the ratio is 1 to a few parts per thousand);
- R_A with each region's area taken on the full mesh: the panel's covered share of its
  region (measured in the flattening, as R_A always is) times the full faces mapped onto
  the region (engine.mesh.transfer), over the full area;
- how far the copy lies from the file's surface (mean and largest centroid offset).
When the file has moved or changed, the garment is measured on its working copy and
``surface`` says "working" with the reason in ``message``.
"""

from __future__ import annotations

from typing import Dict, List, Optional

import numpy as np

from ..mesh.full import FullSurface, full_surface
from ..model import Garment, Panel, Segment
from ..panels.place import covered_area


def reference_surfaces(garment_a: Garment, garment_b: Garment) -> Dict[str, Optional[FullSurface]]:
    """{"A": ..., "B": ...}: each garment's full surface, None when it is the file's own mesh;
    pass the garments as their layouts cut them (Design.cut_garment), whose faces the
    segments' regions are, so the full faces follow the regions' smoothed borders."""
    return {"A": full_surface(garment_a), "B": full_surface(garment_b)}


def full_mesh_summary(side: str, garment: Garment, surface: Optional[FullSurface], segments: Dict[int, Segment],
                      panels: List[Panel], e_rec_full: Optional[float], e_rec_working: Optional[float],
                      r_a_working: Optional[float]) -> dict:
    """The report's ``full_mesh`` entry of one garment (keys documented in the module)."""
    out = {"remeshed": bool(garment.source_faces), "surface": "file", "file_faces": garment.source_faces or
           garment.n_faces, "working_faces": garment.n_faces, "area_working": garment.area()}
    if surface is None:
        out["message"] = "the method worked on the file's own faces"
        return out
    if not surface.available:
        out.update(surface="working", message=surface.message, E_rec_working=e_rec_working,
                   R_A_working=r_a_working)
        return out
    full, t = surface.garment, surface.transfer
    area_full = float(t.full_areas.sum())
    r_a_full = None
    if panels:
        covered = 0.0
        for p in panels:
            seg = segments[p.seg_a if side == "A" else p.seg_b]
            share = covered_area(p, seg, side) / seg.flattening.area_3d if seg.flattening.area_3d > 0 else 0.0
            covered += share * t.area_of(seg.flattening.faces)
        r_a_full = covered / area_full
    out.update(surface="full", area_full=area_full, area_ratio=garment.area() / area_full,
               offset_mean=float(np.mean(t.offset)), offset_max=float(np.max(t.offset)),
               E_rec_full=e_rec_full, E_rec_working=e_rec_working, R_A_full=r_a_full, R_A_working=r_a_working,
               message=f"results of the working copy ({garment.n_faces} faces) carried back to the file's "
                       f"{full.n_faces} faces; E_rec and R_A measured on them")
    return out
