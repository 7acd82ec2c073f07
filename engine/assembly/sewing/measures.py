"""The seam figures of a design, per garment (report.json's metrics.seams).

- count: sewn seams;
- within: share of seams whose two sides differ by at most 3% or 1 cm, whichever is
  larger (what a tailor eases without thinking about it);
- median / worst: the mismatch |l1 - l2| / max(l1, l2) (worst over seams of at least
  SHORT_SEAM: on a 1 cm seam 3 mm is 30% and nothing to a tailor), and worst_cm the
  largest difference in cm over all seams;
- gap p95 / worst (mm): how far the garment's own seam line lies beyond the sewing line
  on the fabric, over all points of all seams (0 where the fabric reaches it); gaps: the
  seams where it is more than GAP_LISTED, with their size;
- extension: the area of the garment's sewing lines beyond the panels grown by half the
  allowance, as a share of the panels' area: the fabric Settings.seam_extension adds to
  the pieces for this garment (0 without it);
- not_meeting: seams whose two sides, put back on the garment, come apart by more than
  engine.assembly.sewing.meet.MEET_TOLERANCE, with the distance.
"""

from __future__ import annotations

from typing import Any, Dict

import numpy as np

from ...model import AssemblyPlan
from .meet import MEET_TOLERANCE
from .seams import within_ease

GAP_LISTED = 0.005  # metres
SHORT_SEAM = 0.10  # metres


def extension_share(plan: AssemblyPlan, panels, base_reach: float) -> float:
    """Area of the plan's sewing lines outside their panels grown by ``base_reach``, over
    the panels' area."""
    from shapely.geometry import Polygon

    corners = {p.id: np.asarray(p.corners, float) for p in panels}
    extra = total = 0.0
    for ln in plan.lines:
        if ln.panel not in corners or len(ln.points) < 3:
            continue
        panel = Polygon(corners[ln.panel])
        total += panel.area
        line = Polygon(ln.points)
        if not line.is_valid:
            line = line.buffer(0)
        extra += line.difference(panel.buffer(base_reach + 1e-6, join_style="mitre", mitre_limit=5.0)).area
    return float(extra / total) if total > 0 else 0.0


def seam_measures(plan: AssemblyPlan, panels=(), base_reach: float = 0.0) -> Dict[str, Any]:
    """The figures of the module doc for one garment; ``panels`` and ``base_reach`` (half
    the seam allowance) for the extension share."""
    seams = plan.seams
    if not seams:
        return {"count": 0, "extension": 0.0}
    mis = np.array([s.mismatch for s in seams])
    diff = np.array([abs(s.length_first - s.length_second) for s in seams])
    offs = [np.asarray(ln.off)[np.asarray(ln.tags) >= 0] for ln in plan.lines]
    offs = np.concatenate([o for o in offs if len(o)] or [np.zeros(1)])
    apart = {s.label: round(float(s.meet_3d) * 1000, 1) for s in seams
             if s.meet_3d is not None and s.meet_3d > MEET_TOLERANCE}
    return {
        "count": len(seams),
        "within": float(np.mean([within_ease(s.length_first, s.length_second) for s in seams])),
        "median_mismatch": float(np.median(mis)),
        "worst_mismatch": float(max((s.mismatch for s in seams
                                     if max(s.length_first, s.length_second) >= SHORT_SEAM), default=0.0)),
        "worst_cm": float(diff.max() * 100),
        "gap_p95_mm": float(np.percentile(offs, 95) * 1000),
        "gap_worst_mm": float(offs.max() * 1000),
        "gaps": {s.label: round(s.gap * 1000, 1) for s in seams if s.gap > GAP_LISTED},
        "not_meeting": apart,
        "meeting": float(1.0 - len(apart) / len(seams)),
        "extension": extension_share(plan, panels, base_reach) if panels else 0.0,
    }
