"""Gap weights per region: what one unit of uncovered area ratio costs a given panel.

The paper's measures weigh a panel's two errors differently. R_A is area weighted: a gap
of 5% of a region that is a fifth of its garment costs R_A 0.5 * 0.2 * 0.05 = 0.005 (the
0.5 averages the two garments), the same gap on a region a fiftieth of its garment costs
a tenth of that. D_p is a plain mean over the n panels and their two regions of
area(panel) / area(region) = 1 - g + x (g, x the gap and excess ratios), so every
region's excess counts the same, whatever its size. One gap weight for every panel, as
the paper has it, therefore over-covers small regions (their excess raises D_p for
little R_A) and under-covers large ones.

Maximising R_A - lambda (D_p - 1) panel by panel gives the weights: for a region with
area share f of its garment, minimise (f / 2) g + (lambda / 2n) (x - g). Scaled so the
excess keeps its weight w_x (energy.EXCESS_WEIGHT), the gap weight is

    w(f) = (w_gap + w_x) n f - w_x,

which is w_gap for a region of average size (n f = 1) and grows with the region's
share. It is kept at least w_x, so fabric that lies on one region but not on the other
still pays for itself (energy.py): a panel never shrinks off a small region for free.
Measured on the matched regions of the four pairs of bench/table1.py (30 patches,
w_gap 5), against one weight of 5 for every region: R_A / D_p went from 0.949 / 1.119
to 0.955 / 1.092 on the shirts, from 0.940 / 1.093 to 0.967 / 1.107 on pants +
leggings, from 0.962 / 1.094 to 0.965 / 1.085 on skirt + leggings, and from
0.955 / 1.084 to 0.954 / 1.072 on the bundled pair. (Pants, above D_p 1.10, is then
brought under Settings.max_oversize by oversize.py.)
"""

from __future__ import annotations

from typing import List, Tuple

import numpy as np

from ..model import Design, Segment
from .energy import EXCESS_WEIGHT


def region_gap_weights(shares: np.ndarray, w_gap: float, w_excess: float = EXCESS_WEIGHT) -> np.ndarray:
    """(n, 2) area shares (f_A, f_B) of each panel's two regions in their garments ->
    (n, 2) gap weights w(f) of the module doc, one per panel and region."""
    f = np.asarray(shares, dtype=float).reshape(-1, 2)
    n = len(f)
    return np.maximum(w_excess, (w_gap + w_excess) * n * f - w_excess)


def garment_areas(design: Design) -> Tuple[float, float]:
    """3D areas of both garments as their layouts cut them (what R_A divides by)."""
    return design.cut_garment("A").area(), design.cut_garment("B").area()


def design_gap_weights(design: Design, pairs: List[Tuple[Segment, Segment]],
                 areas: Tuple[float, float]) -> List[Tuple[float, float]]:
    """Each pair's two gap weights (panels/gap_weights.py), from its regions' shares of
    their garments' 3D areas ``areas``."""
    area_a, area_b = areas
    shares = np.array([(a.flattening.area_3d / area_a, b.flattening.area_3d / area_b) for a, b in pairs])
    return [(float(wa), float(wb)) for wa, wb in region_gap_weights(shares, design.settings.w_gap)]
