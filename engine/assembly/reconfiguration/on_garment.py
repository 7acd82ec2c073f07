"""The seams and connectors put back on their garment in 3D (through each panel's
placement on its region: engine.assembly.sewing.meet.to_garment), for the guide's pictures and
the window's 3D views."""

from __future__ import annotations

from typing import List, Optional, Tuple

import numpy as np

from ...model import Design, SeamStretch
from ...geometry.polyline import arc_lengths, points_at
from .classify import PERMANENT, Classification
from .connectors import Connector
from .geometry import line_points, stretch_length

CONNECTOR = "connector"


def _panel(design: Design, pid: int):
    return next(p for p in design.panels if p.id == pid)


def to_garment_of(design: Design, garment: str, pid: int, pts: np.ndarray) -> Optional[np.ndarray]:
    """(k, 2) panel coordinates -> (k, 3) on garment ``garment`` (its cut mesh), or None
    when the design does not hold that garment's regions."""
    from ..sewing.meet import to_garment

    segs = design.segments_a if garment == "A" else design.segments_b
    panel = _panel(design, pid)
    sid = panel.seg_a if garment == "A" else panel.seg_b
    if not 0 <= sid < len(segs):
        return None
    placement = panel.placement_a if garment == "A" else panel.placement_b
    return to_garment(pts, placement, segs[sid], design.cut_garment(garment).vertices)


def half_on_panel(design: Design, conn: Connector, k: int, n: int = 40) -> np.ndarray:
    """(n, 2) panel coordinates of half ``k`` of ``conn``, from its matching end."""
    half = conn.halves[k]
    pts = line_points(design, design.assembly[conn.garment], _panel(design, half.panel))
    return points_at(pts, half.start + half.direction * np.linspace(0.0, conn.length, n))


def half_on_garment(design: Design, conn: Connector, k: int) -> Optional[np.ndarray]:
    """(n, 3) half ``k`` of ``conn`` on its garment, or None without the garment's regions."""
    return to_garment_of(design, conn.garment, conn.halves[k].panel, half_on_panel(design, conn, k))


def seam_paths(design: Design, garment: str, classes: Classification, n: int = 30) -> List[Tuple[str, str, np.ndarray]]:
    """[(label, "permanent" or "connector", (n, 3) points)] for every seam piece of the
    garment (its first side, put back on the garment; a partly permanent seam gives its
    permanent part and its connector pieces); [] without the garment's regions."""
    out = []
    for seam in design.assembly[garment].seams:
        for pc in classes.seams[(garment, seam.label)].pieces:
            st: SeamStretch = pc.seam.first
            pts = line_points(design, design.assembly[garment], _panel(design, st.panel))
            per = float(arc_lengths(pts)[-1])
            xy = points_at(pts, st.start + np.linspace(0.0, stretch_length(st, per), n))
            p3 = to_garment_of(design, garment, st.panel, xy)
            if p3 is None:
                return []
            out.append((pc.label, PERMANENT if pc.kind == PERMANENT else CONNECTOR, p3))
    return out
