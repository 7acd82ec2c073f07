"""What the matching program minimises: the segment distance D, plus (when
Settings.w_misfit > 0) an estimate of how much of each garment one simple panel per pair
cannot serve."""

from __future__ import annotations

from typing import Optional

import numpy as np

from ..model import Design


def pair_mismatch(design: Design) -> np.ndarray:
    from ..segments.misfit import pair_mismatch as mismatch

    return mismatch(design.segments_a, design.segments_b, design.settings.allow_mirror)


def matching_cost(design: Design, D: np.ndarray, mismatch: Optional[np.ndarray] = None) -> np.ndarray:
    """(na, nb) what the matching program minimises:

        D_ab + w_misfit (f_a (m_a + x_ab) + f_b (m_b + x_ab))

    m: a segment's misfit to a simple panel, x: the pair's mismatch in a grain-true
    placement (engine.segments.misfit), f: the segment's share of its garment's area. The
    added term estimates the share of each garment one 4/5-sided panel cannot serve, so
    over a whole solution it adds up to the coverage lost (R_A) plus the excess fabric
    (D_p), however the garments are split; D keeps the paper's preference for few,
    alike pairs. w_misfit = 0 is the paper's objective, D alone.
    """
    from ..segments.misfit import segment_misfits

    w = design.settings.w_misfit
    if not w:
        return D
    sa, sb = design.segments_a, design.segments_b
    fa = np.array([s.flattening.area_3d for s in sa]) / design.cut_garment("A").area()
    fb = np.array([s.flattening.area_3d for s in sb]) / design.cut_garment("B").area()
    ma, mb = segment_misfits(sa), segment_misfits(sb)
    x = pair_mismatch(design) if mismatch is None else mismatch
    return D + w * ((fa * ma)[:, None] + (fb * mb)[None, :] + x * (fa[:, None] + fb[None, :]))
