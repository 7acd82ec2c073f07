"""Keeping the panels' mean oversize under the designer's limit (Settings.max_oversize).

A panel larger than its region carries fabric that is folded in as seam allowance; the
tailor can take a little of it, not a panel a third too large. The paper's D_p measures
it: the mean over panels and their two regions of area(panel) / area(region). The gap
weights (gap_weights.py) trade coverage against oversize at one fixed rate, and a pair of
garments whose regions differ in size (pants against leggings: 9% in area) ends up
above the limit at that rate.

Then every pair is fitted a second time, leaner: gap weights at LEAN_FACTOR of the
first, warm-started from the first panel. D_p and R_A are both sums of one term per
panel, so choosing, panel by panel, the full or the lean panel is a knapsack: greedily
the lean panels that give up the least coverage per unit of oversize they save, until
the mean is under the limit (or every panel is lean: the limit cannot be met, and the
design reports its D_p). Panels the designer locked or drew are kept in both passes.
"""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass
from typing import Dict, List, Sequence, Tuple

from ..model import Design, Panel, Segment
from ..progress import ProgressFn
from .batch import assign_labels, fit_pairs
from .place import area_ratio, covered_area

# Gap weights of the lean pass, as a share of the first pass's (w_gap 5 -> 2.5).
LEAN_FACTOR = 0.5


@dataclass
class PanelShares:
    """One panel's parts of the design's measures.

    coverage: its part of R_A (covered 3D area of its two regions, each as a share of its
    garment, halved: R_A is the mean of the two garments). oversize: its part of D_p
    (area(panel) / area(region) for both regions, over 2n).
    """

    coverage: float
    oversize: float


def panel_shares(panel: Panel, seg_a: Segment, seg_b: Segment, area_a: float, area_b: float,
                 n: int) -> PanelShares:
    """The parts of R_A and D_p (metrics.py) that ``panel`` contributes, of n panels, on
    garments of 3D areas area_a and area_b."""
    cover = 0.5 * (covered_area(panel, seg_a, "A") / area_a + covered_area(panel, seg_b, "B") / area_b)
    return PanelShares(cover, (area_ratio(panel, seg_a) + area_ratio(panel, seg_b)) / (2 * n))


def choose_lean(full: Sequence[PanelShares], lean: Sequence[PanelShares], limit: float) -> List[bool]:
    """Which panels to take lean so that the summed oversize (D_p) is at most ``limit``
    with the least coverage (R_A) given up: greedy by coverage lost per oversize saved.
    All the full panels when they are already within the limit."""
    use = [False] * len(full)
    total = sum(s.oversize for s in full)
    gains = [(max(f.coverage - l.coverage, 0.0) / (f.oversize - l.oversize), i)
             for i, (f, l) in enumerate(zip(full, lean)) if f.oversize - l.oversize > 0]
    for _, i in sorted(gains):
        if total <= limit:
            break
        use[i] = True
        total -= full[i].oversize - lean[i].oversize
    return use


def within_oversize(design: Design, pairs, panels: List[Panel], weights, areas: Tuple[float, float],
                     keep: Dict[int, Panel], processes: int, progress: ProgressFn, cancel) -> List[Panel]:
    """The panels, some refitted leaner where their mean oversize (D_p - 1) is above
    Settings.max_oversize (panels/oversize.py)."""
    area_a, area_b = areas

    def shares(ps):
        return [panel_shares(p, a, b, area_a, area_b, len(ps)) for p, (a, b) in zip(ps, pairs)]

    limit = 1.0 + design.settings.max_oversize
    full = shares(panels)
    if sum(s.oversize for s in full) <= limit or len(keep) == len(panels):
        return panels
    starts = [p.placement_a.apply(p.corners) for p in panels]
    lean_weights = [(LEAN_FACTOR * wa, LEAN_FACTOR * wb) for wa, wb in weights]
    # the lean fit drops the seam-reach term: it buys coverage with fabric, as the gap
    # weights do, and the sewing lines' extension (Settings.seam_extension) takes over
    lean_settings = dataclasses.replace(design.settings, w_reach=0.0)
    lean = fit_pairs(pairs, lean_settings, locked=keep, processes=processes, gap_weights=lean_weights,
                   starts=starts, progress=progress, cancel=cancel)
    use = choose_lean(full, shares(lean), limit)
    out = [lp if u else p for p, lp, u in zip(panels, lean, use)]
    assign_labels(out)
    return out
