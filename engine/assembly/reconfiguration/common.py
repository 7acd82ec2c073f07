"""The common part of a seam of garment A and a seam of garment B: where the two garments
do the same sewing, so it is sewn once.

Two seams join the same two panels P and Q. A point of A's stretch on P is sewn, in A,
to its partner point on Q (the point at the same share of Q's stretch, counted from the
matching end, as the passmarks are). It is the same sewing in B where B's stretch on P
passes within ``tol`` of the point *and* B sews that place of P to a point of Q within
``tol`` of A's partner. Checking only the panels, or only each panel's stretches as
point sets, is not enough: two panels sewn along the same edges but slid along each other
by 20 cm share every point of both stretches and no sewing.

A seam is parametrised by ``f`` in [0, 1], the share of its stretch on P from that
stretch's start (counter-clockwise on P's line, as every stretch runs); the partner is at
``f`` on Q's stretch when the seam is ``aligned``, else at ``1 - f``.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Optional, Tuple

import numpy as np

from ...model import Design, SewnSeam
from ...geometry.polyline import arc_lengths, points_at, project_open
from .geometry import line_points, stretch_length

STEP = 0.005  # metres between the points compared


@dataclass
class Common:
    """The common part in both seams' ``first``-side shares: A's [a0, a1], B's [b0, b1]."""

    a: Tuple[float, float]
    b: Tuple[float, float]


def _p_share(seam: SewnSeam, panel: int, f: np.ndarray) -> np.ndarray:
    """Shares along the seam's first side of the points at shares ``f`` of its side on ``panel``."""
    return f if seam.first.panel == panel or seam.aligned else 1.0 - f


def sides_at(design: Design, seam: SewnSeam, panel: int, f: np.ndarray) -> Tuple[np.ndarray, np.ndarray]:
    """(k, 2) points at shares ``f`` (k,) of the seam's stretch on ``panel`` and (k, 2)
    their partners on the other panel, both in their panel's coordinates."""
    plan = design.assembly[seam.garment]
    panels = {p.id: p for p in design.panels}
    mine, other = (seam.first, seam.second) if seam.first.panel == panel else (seam.second, seam.first)
    partner = f if seam.aligned else 1.0 - f
    out = []
    for st, share in ((mine, f), (other, partner)):
        pts = line_points(design, plan, panels[st.panel])
        cum = arc_lengths(pts)
        out.append(points_at(pts, st.start + share * stretch_length(st, float(cum[-1])), cum))
    return out[0], out[1]


def _side_length(seam: SewnSeam, panel: int) -> float:
    return seam.length_first if seam.first.panel == panel else seam.length_second


def _longest_run(ok: np.ndarray) -> Optional[Tuple[int, int]]:
    """First and last index of the longest run of True, or None."""
    best, start = None, None
    for i, v in enumerate(np.r_[ok, False]):
        if v and start is None:
            start = i
        elif not v and start is not None:
            if best is None or i - start > best[1] - best[0] + 1:
                best = (start, i - 1)
            start = None
    return best


def _one_way(design: Design, s: SewnSeam, t: SewnSeam, panel: int, tol: float):
    """From ``s``'s points: the longest run of them that ``t`` sews the same way; the run's
    shares on ``s`` and the shares of ``t`` they fall on (on ``panel``'s side), or None."""
    k = max(2, int(np.ceil(_side_length(s, panel) / STEP)) + 1)
    fs = np.linspace(0.0, 1.0, k)
    ps, qs = sides_at(design, s, panel, fs)
    kt = max(2, int(np.ceil(_side_length(t, panel) / (STEP / 2))) + 1)
    ft = np.linspace(0.0, 1.0, kt)
    pt, _ = sides_at(design, t, panel, ft)
    along, dp = project_open(ps, pt)
    cum = np.concatenate(([0.0], np.cumsum(np.linalg.norm(np.diff(pt, axis=0), axis=1))))
    on_t = along / max(float(cum[-1]), 1e-12)
    _, qt = sides_at(design, t, panel, on_t)
    ok = (dp <= tol) & (np.linalg.norm(qs - qt, axis=1) <= tol)
    run = _longest_run(ok)
    if run is None:
        return None
    i0, i1 = run
    return (fs[i0], fs[i1]), (float(on_t[i0:i1 + 1].min()), float(on_t[i0:i1 + 1].max()))


def common_part(design: Design, a: SewnSeam, b: SewnSeam, tol: float, min_length: float) -> Optional[Common]:
    """Where seams ``a`` (garment A) and ``b`` (garment B) are the same sewing, or None
    (other panels, or less than ``min_length`` in common on either side). Looked for from
    both seams' points and the two answers intersected, so neither garment's extra length
    is taken in."""
    pair = {a.first.panel, a.second.panel}
    if pair != {b.first.panel, b.second.panel} or len(pair) != 2:
        return None
    p = a.first.panel
    ab = _one_way(design, a, b, p, tol)
    ba = _one_way(design, b, a, p, tol)
    if ab is None or ba is None:
        return None
    fa = (max(ab[0][0], ba[1][0]), min(ab[0][1], ba[1][1]))  # shares of a's side on p
    fb = (max(ab[1][0], ba[0][0]), min(ab[1][1], ba[0][1]))
    if (fa[1] - fa[0]) * a.length_first < min_length or (fb[1] - fb[0]) * _side_length(b, p) < min_length:
        return None
    # in each seam's first-side shares, increasing
    sa = sorted(float(x) for x in _p_share(a, p, np.array(fa)))
    sb = sorted(float(x) for x in _p_share(b, p, np.array(fb)))
    return Common((sa[0], sa[1]), (sb[0], sb[1]))
