"""The paper's measures of a design (Table 1), defined exactly here.

- R_D = |area_A - area_B| / max(area_A, area_B): relative difference of the two input
  garments' 3D surface areas.
- R_A (reusable area ratio): for each garment, sum over its regions r (the segments the
  panels are placed on) of area3d(r) * |placed panel n flattening(r)| / |flattening(r)|,
  divided by the garment's 3D area; then averaged over the two garments. The covered
  share is measured in the flattening (where the panel is placed) and weighted by the
  region's 3D area, so flattening distortion does not inflate it. Uncovered garment
  parts (no panel) count as 0.
- E_rec: symmetric Chamfer distance between the reconstructed and the input surface (the
  garment as loaded, not the layout's smoothed cut, Design.cut_garment):
  (mean over points sampled on the reconstruction of their distance to the input +
  mean over points sampled on the input of their distance to the reconstruction) / 2,
  point-to-triangle distances, CHAMFER_SAMPLES area-uniform samples per surface with a
  fixed seed; divided by the input's bounding-box diagonal; averaged over both garments.
- E_rec_worn: the same Chamfer measure against the garment as worn, each panel clipped
  to its region (the excess folded inward as seam allowance, paper Section 5;
  reconstruct_garment(fold_excess=True)). E_rec (the whole panel, its excess extrapolated
  through the flattening) is the issue's measure and stays the headline number;
  E_rec_worn shows what the excess costs in the worn garment (usually less).
- A garment the method worked on as a remeshed copy (Garment.source_faces, a file above
  engine.mesh.validate.WORKING_FACES) is the file's full mesh for these measures: E_rec
  and E_rec_worn are taken against the full surface, read again from the file, and R_A
  weighs each region by the full faces mapped onto it (engine.measures.full_mesh, which
  also reports the working copy's figures and the two areas under ``full_mesh``). When
  the file has moved or changed, the working copy stands in, and ``full_mesh`` says so.
- D_p (panel distortion): mean over panels and their two regions of
  area(panel) / area3d(region): 1 is a perfect fit, above 1 the panel carries excess.
- per panel: its corners count, area, gaps and excesses on both regions (m^2).
"""

from __future__ import annotations

from typing import Dict, List, Optional

import igl
import numpy as np

from ..model import Design, Garment, Panel, Segment
from ..panels.place import area_ratio, covered_area
from ..geometry.polygon import signed_area
from ..panels.reconstruct import ReconstructedGarment, reconstruct_garment
from .full_mesh import full_mesh_summary, reference_surfaces

CHAMFER_SAMPLES = 40000
CHAMFER_SEED = 12345


def relative_area_difference(area_a: float, area_b: float) -> float:
    return abs(area_a - area_b) / max(area_a, area_b)


def sample_surface(vertices: np.ndarray, faces: np.ndarray, n: int, seed: int = CHAMFER_SEED) -> np.ndarray:
    """(n, 3) points uniformly distributed by area over a triangle mesh (fixed seed)."""
    v = vertices[faces]
    area = 0.5 * np.linalg.norm(np.cross(v[:, 1] - v[:, 0], v[:, 2] - v[:, 0]), axis=1)
    rng = np.random.default_rng(seed)
    f = rng.choice(len(faces), size=n, p=area / area.sum())
    r1, r2 = rng.random(n), rng.random(n)
    flip = r1 + r2 > 1
    r1[flip], r2[flip] = 1 - r1[flip], 1 - r2[flip]
    t = v[f]
    return t[:, 0] + r1[:, None] * (t[:, 1] - t[:, 0]) + r2[:, None] * (t[:, 2] - t[:, 0])


def chamfer(v1, f1, v2, f2, n: int = CHAMFER_SAMPLES) -> float:
    """Symmetric Chamfer distance (mean of the two directed mean distances), metres."""
    v1, v2 = np.asarray(v1, float), np.asarray(v2, float)
    f1, f2 = np.asarray(f1, np.int64), np.asarray(f2, np.int64)
    s1 = sample_surface(v1, f1, n)
    s2 = sample_surface(v2, f2, n, CHAMFER_SEED + 1)
    d12 = np.sqrt(igl.point_mesh_squared_distance(s1, v2, f2)[0])
    d21 = np.sqrt(igl.point_mesh_squared_distance(s2, v1, f1)[0])
    return 0.5 * (float(d12.mean()) + float(d21.mean()))


def reconstruction_error(garment: Garment, rec: ReconstructedGarment, n: int = CHAMFER_SAMPLES) -> float:
    """Chamfer distance between rec and garment / the garment's bounding-box diagonal."""
    if len(rec.faces) == 0:
        return float("nan")
    diag = float(np.linalg.norm(garment.vertices.max(axis=0) - garment.vertices.min(axis=0)))
    return chamfer(rec.vertices, rec.faces, garment.vertices, garment.faces, n) / diag


def _segments(design: Design, side: str) -> Dict[int, Segment]:
    return {s.id: s for s in (design.segments_a if side == "A" else design.segments_b)}


def reusable_area_ratio(garment: Garment, segments: Dict[int, Segment], panels: List[Panel], side: str) -> float:
    """Share of one garment's 3D area covered by its panels (see the module docstring)."""
    covered = sum(covered_area(p, segments[p.seg_a if side == "A" else p.seg_b], side) for p in panels)
    return covered / garment.area()


def panel_distortion(design: Design) -> float:
    ratios = []
    sa, sb = _segments(design, "A"), _segments(design, "B")
    for p in design.panels:
        ratios += [area_ratio(p, sa[p.seg_a]), area_ratio(p, sb[p.seg_b])]
    return float(np.mean(ratios)) if ratios else float("nan")


def _patch_count(layout, segments: List[Segment]) -> int:
    if layout is not None:
        return int(layout.n_patches)
    return len({q for s in segments for q in s.patches})


def compute_metrics(design: Design, reconstructions: Optional[Dict[str, ReconstructedGarment]] = None,
                    samples: int = CHAMFER_SAMPLES, progress=None, cancel=None, worn: bool = True,
                    worn_reconstructions: Optional[Dict[str, ReconstructedGarment]] = None) -> dict:
    """Every measure of Table 1 for ``design`` (see the module docstring).

    reconstructions: {"A": ..., "B": ...}; rebuilt from the panels when absent.
    worn: also E_rec_worn (from ``worn_reconstructions``, or rebuilt with fold_excess).
    """
    from ..progress import check

    sa, sb = _segments(design, "A"), _segments(design, "B")
    area_a, area_b = design.garment_a.area(), design.garment_b.area()
    out = {
        "panels": len(design.panels),
        "patches_a": _patch_count(design.layout_a, design.segments_a),
        "patches_b": _patch_count(design.layout_b, design.segments_b),
        "segments_a": len(design.segments_a),
        "segments_b": len(design.segments_b),
        "R_D": relative_area_difference(area_a, area_b),
        "area_a": area_a,
        "area_b": area_b,
    }
    if not design.panels:
        out.update(R_A=0.0, R_A_a=0.0, R_A_b=0.0, E_rec=float("nan"), D_p=float("nan"), per_panel=[])
        surfaces = reference_surfaces(design.garment_a, design.garment_b)
        out["full_mesh"] = {side: full_mesh_summary(side, g, surfaces[side], {}, [], None, None, None)
                            for side, g in (("A", design.garment_a), ("B", design.garment_b))}
        return out
    ra = reusable_area_ratio(design.cut_garment("A"), sa, design.panels, "A")
    rb = reusable_area_ratio(design.cut_garment("B"), sb, design.panels, "B")
    r_a = {"A": ra, "B": rb}  # the working copy's, then the full mesh's where it is read
    # A garment worked on as a remeshed copy is measured against its file's full mesh when
    # it can be read again (engine.measures.full_mesh); elsewhere reference = the garment.
    surfaces = reference_surfaces(design.cut_garment("A"), design.cut_garment("B"))
    reference = {side: (s.garment if s is not None and s.available else g)
                 for side, s, g in (("A", surfaces["A"], design.garment_a), ("B", surfaces["B"], design.garment_b))}
    recs = dict(reconstructions or {})
    errors, working_errors = {}, {}
    for i, (side, garment, segs) in enumerate((("A", design.garment_a, sa), ("B", design.garment_b, sb))):
        check(cancel)
        if side not in recs:
            recs[side] = reconstruct_garment(design.cut_garment(side), segs, design.panels, side, cancel=cancel)
        errors[side] = reconstruction_error(reference[side], recs[side], samples)
        working_errors[side] = (errors[side] if reference[side] is garment
                                else reconstruction_error(garment, recs[side], samples))
        if progress is not None:
            progress((i + 1) / 2, f"reconstruction error of garment {side}")
    out.update(E_rec=0.5 * (errors["A"] + errors["B"]), E_rec_a=errors["A"], E_rec_b=errors["B"])
    summaries = {}
    for side, garment, segs in (("A", design.garment_a, sa), ("B", design.garment_b, sb)):
        surface = surfaces[side]
        summaries[side] = full_mesh_summary(
            side, garment, surface, segs, design.panels,
            errors[side] if reference[side] is not garment else None, working_errors[side], r_a[side])
        if summaries[side].get("R_A_full") is not None:
            r_a[side] = summaries[side]["R_A_full"]
    ra, rb = r_a["A"], r_a["B"]
    out.update(R_A=0.5 * (ra + rb), R_A_a=ra, R_A_b=rb, full_mesh=summaries)
    if worn:
        worn_recs = dict(worn_reconstructions or {})
        worn_err = {}
        for side, garment, segs in (("A", design.garment_a, sa), ("B", design.garment_b, sb)):
            check(cancel)
            if side not in worn_recs:
                worn_recs[side] = reconstruct_garment(design.cut_garment(side), segs, design.panels, side,
                                                      fold_excess=True, cancel=cancel)
            worn_err[side] = reconstruction_error(reference[side], worn_recs[side], samples)
        out.update(E_rec_worn=0.5 * (worn_err["A"] + worn_err["B"]), E_rec_worn_a=worn_err["A"],
                   E_rec_worn_b=worn_err["B"])
    out["D_p"] = panel_distortion(design)
    per = []
    for p in design.panels:
        area = abs(signed_area(np.asarray(p.corners, float)))
        per.append({
            "id": p.id, "label": p.label, "corners": int(len(p.corners)), "area": area,
            "seg_a": p.seg_a, "seg_b": p.seg_b,
            "ratio_a": area / sa[p.seg_a].flattening.area_3d, "ratio_b": area / sb[p.seg_b].flattening.area_3d,
            "gap_a": p.gap_a, "gap_b": p.gap_b, "excess_a": p.excess_a, "excess_b": p.excess_b,
            "energy": p.energy, "locked": p.locked, "edited": p.edited,
        })
    out["per_panel"] = per
    return out
