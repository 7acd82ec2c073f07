"""Assembly plans: how the shared panels are sewn into one garment.

For garment X: the sewing line of X on every panel (engine.assembly.sewing.lines), the seams
along those lines with both lengths and their named ends (engine.assembly.sewing.seams), the
passmarks at equal shares of both sides (engine.assembly.sewing.notches), and for each seam how
far apart its two sides land when put back on the garment (engine.assembly.sewing.meet). Free
garment edges (hem, waist, neckline) are not seams. Seam labels are "<X><n>", n = 1,
2, ... ordered by the panels' ids.
"""

from __future__ import annotations

from typing import Dict

import numpy as np

from ..errors import ReconfigError
from ..model import AssemblyPlan, Design, Panel
from ..geometry.polyline import arc_lengths
from .sewing.lines import sewing_lines
from .sewing.meet import seam_gaps_3d
from .sewing.notches import seam_notches
from .sewing.seams import garment_seams


def _check_regions(design: Design, side: str) -> Dict[int, int]:
    segs = design.segments_a if side == "A" else design.segments_b
    regions = {p.id: (p.seg_a if side == "A" else p.seg_b) for p in design.panels}
    owner: Dict[int, Panel] = {}
    for p in design.panels:
        sid = regions[p.id]
        if not 0 <= sid < len(segs):
            raise ReconfigError(f"panel {p.label} is placed on segment {sid} of garment {side}, which does not exist")
        if sid in owner:
            raise ReconfigError(f"panels {owner[sid].label} and {p.label} are both placed on segment {sid} of garment {side}")
        owner[sid] = p
    return regions


def assembly_plan(design: Design, side: str) -> AssemblyPlan:
    """Regions, sewing lines, seams and notches of garment ``side`` ("A" or "B")."""
    if side not in ("A", "B"):
        raise ReconfigError(f"garment side must be 'A' or 'B', not {side!r}")
    regions = _check_regions(design, side)
    vertices = design.cut_garment(side).vertices
    lines = sewing_lines(design, side)
    mirrored = {p.id: (p.placement_a if side == "A" else p.placement_b).mirror for p in design.panels}

    def length_3d(vids: np.ndarray) -> float:
        vids = vids[np.r_[True, vids[1:] != vids[:-1]]]  # points between two vertices repeat one
        return float(np.linalg.norm(np.diff(vertices[vids], axis=0), axis=1).sum()) if len(vids) > 1 else 0.0

    seams, junctions = garment_seams(side, design.panels, lines, mirrored, length_3d)
    by_panel = {ln.panel: ln for ln in lines}
    if seams:
        for seam, gap in zip(seams, seam_gaps_3d(design, side, seams, by_panel).values()):
            seam.meet_3d = gap
    plan = AssemblyPlan(garment=side, regions=regions, seams=seams, lines=lines, junctions=junctions)
    per = {pid: float(arc_lengths(ln.points)[-1]) for pid, ln in by_panel.items()}
    for seam in seams:
        plan.notches += seam_notches(seam, per[seam.first.panel], per[seam.second.panel])
    plan.worst_mismatch = max((s.mismatch for s in seams), default=0.0)
    return plan
