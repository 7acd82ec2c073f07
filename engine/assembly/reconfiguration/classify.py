"""Which seams stay sewn when the garment changes form, and what every part of every
panel's boundary is.

A seam of garment A and one of garment B are one **permanent** seam when they join the
same two panels along (nearly) the same stretches of both: on each panel, at least
SAME_SHARE of each side's points lie within SAME_TOLERANCE of the other garment's
stretch, in panel coordinates (A's and B's lines on a panel differ, so arc lengths are
not compared). It is sewn once and never opened. Every other seam is **switching**: it
is closed in its own garment only and needs an openable connector.

Every point of a panel's outline is, in each garment, either on a seam (the seam of the
nearest point of that garment's line) or free; the outline is cut into stretches of:
- ``permanent``: the same permanent seam in both garments;
- ``switching``: sewn in both, to different seams (a connector on each);
- ``finished``: sewn in one garment, free in the other: a finished edge (faced or
  bound) that carries a connector;
- ``hem``: free in both garments (hem, waist, neckline): finished once.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Dict, List, Optional, Tuple

import numpy as np

from ...model import Design, SewnSeam
from ...geometry.polyline import arc_lengths, distance_to_polyline, points_at, project
from .geometry import line_points, stretch_length, stretch_points

PERMANENT, SWITCHING, FINISHED, HEM = "permanent", "switching", "finished", "hem"
KINDS = (PERMANENT, SWITCHING, FINISHED, HEM)
SAME_TOLERANCE = 0.015  # metres: what a tailor calls the same stretch of a panel
SAME_SHARE = 0.8  # share of a side's points that must lie on the other garment's stretch
OUTLINE_STEP = 0.005  # metres between the outline points classified


@dataclass
class SeamClass:
    """One seam of one garment: permanent (``partner``: the other garment's label for
    the same sewing) or switching. ``share``: the smallest share of the four sides'
    points on the partner's stretches (0 without a partner)."""

    garment: str
    label: str
    kind: str
    partner: Optional[str]
    length: float  # metres, the shorter of the two sides (what a connector spans)
    share: float = 0.0


@dataclass
class BoundaryStretch:
    """A stretch of one panel's outline, arc length from corner 0 counter-clockwise
    (``end < start`` wraps), with the seam it lies on in each garment (None: free)."""

    panel: int
    start: float
    end: float
    length: float
    kind: str
    seam_a: Optional[str]
    seam_b: Optional[str]


@dataclass
class Classification:
    seams: Dict[Tuple[str, str], SeamClass] = field(default_factory=dict)  # (garment, label)
    boundary: List[BoundaryStretch] = field(default_factory=list)

    def partner(self, garment: str, label: str) -> Optional[str]:
        c = self.seams.get((garment, label))
        return c.partner if c is not None else None

    def of_kind(self, garment: str, kind: str) -> List[SeamClass]:
        return [c for (g, _), c in self.seams.items() if g == garment and c.kind == kind]


def _sides(design: Design, garment: str, seam: SewnSeam) -> Dict[int, np.ndarray]:
    """panel id -> (k, 2) points of the seam's stretch on it (panel coordinates)."""
    plan = design.assembly[garment]
    panels = {p.id: p for p in design.panels}
    return {st.panel: stretch_points(line_points(design, plan, panels[st.panel]), st)
            for st in (seam.first, seam.second)}


def same_share(a: Dict[int, np.ndarray], b: Dict[int, np.ndarray], tol: float = SAME_TOLERANCE) -> float:
    """Smallest share, over both panels and both directions, of a side's points lying
    within ``tol`` of the other seam's side on that panel; 0 for different panel pairs."""
    if set(a) != set(b) or len(a) != 2:
        return 0.0
    shares = []
    for pid in a:
        shares.append(float(np.mean(distance_to_polyline(a[pid], b[pid]) <= tol)))
        shares.append(float(np.mean(distance_to_polyline(b[pid], a[pid]) <= tol)))
    return min(shares)


def classify_seams(design: Design) -> Dict[Tuple[str, str], SeamClass]:
    """Every seam of both plans, permanent or switching; permanent ones paired one to
    one, best overlap first."""
    sides = {g: {s.label: _sides(design, g, s) for s in design.assembly[g].seams} for g in ("A", "B")}
    seams = {g: {s.label: s for s in design.assembly[g].seams} for g in ("A", "B")}
    cand = []
    for la, sa in sides["A"].items():
        for lb, sb in sides["B"].items():
            if set(sa) == set(sb):
                share = same_share(sa, sb)
                if share >= SAME_SHARE:
                    cand.append((share, la, lb))
    partner: Dict[Tuple[str, str], Tuple[str, float]] = {}
    for share, la, lb in sorted(cand, reverse=True):
        if ("A", la) not in partner and ("B", lb) not in partner:
            partner[("A", la)] = (lb, share)
            partner[("B", lb)] = (la, share)
    out = {}
    for g in ("A", "B"):
        for label, s in seams[g].items():
            p = partner.get((g, label))
            out[(g, label)] = SeamClass(g, label, PERMANENT if p else SWITCHING, p[0] if p else None,
                                        min(s.length_first, s.length_second), p[1] if p else 0.0)
    return out


def _labels_on_outline(design: Design, garment: str, panel, samples: np.ndarray) -> List[Optional[str]]:
    """The seam of ``garment`` at each outline sample (k, 2): the seam whose stretch holds
    the nearest point of the garment's line, or None (free there)."""
    plan = design.assembly[garment]
    pts = line_points(design, plan, panel)
    per = float(arc_lengths(pts)[-1])
    s, _ = project(samples, pts)
    out: List[Optional[str]] = [None] * len(samples)
    for seam in plan.seams:
        for st in (seam.first, seam.second):
            if st.panel != panel.id:
                continue
            inside = (s - st.start) % per <= stretch_length(st, per) + 1e-9
            for k in np.flatnonzero(inside):
                out[k] = seam.label
    return out


def _kind(a: Optional[str], b: Optional[str], seams: Dict[Tuple[str, str], SeamClass]) -> str:
    if a is None and b is None:
        return HEM
    if a is None or b is None:
        return FINISHED
    return PERMANENT if seams[("A", a)].partner == b else SWITCHING


def classify_boundary(design: Design, seams: Dict[Tuple[str, str], SeamClass]) -> List[BoundaryStretch]:
    """Every panel's outline cut into stretches of one kind and one seam per garment."""
    out: List[BoundaryStretch] = []
    for panel in design.panels:
        corners = np.asarray(panel.corners, float)
        cum = arc_lengths(corners)
        per = float(cum[-1])
        n = max(8, int(np.ceil(per / OUTLINE_STEP)))
        s = (np.arange(n) + 0.5) * per / n  # sample midpoints: each stands for per / n
        samples = points_at(corners, s)
        la = _labels_on_outline(design, "A", panel, samples)
        lb = _labels_on_outline(design, "B", panel, samples)
        state = [(a, b) for a, b in zip(la, lb)]
        # start at a change of state so no stretch is cut in two at corner 0
        changes = [k for k in range(n) if state[k] != state[k - 1]]
        if not changes:
            a, b = state[0]
            out.append(BoundaryStretch(panel.id, 0.0, 0.0, per, _kind(a, b, seams), a, b))
            continue
        for i, k0 in enumerate(changes):
            k1 = changes[(i + 1) % len(changes)]
            count = (k1 - k0) % n
            a, b = state[k0]
            start = k0 * per / n
            out.append(BoundaryStretch(panel.id, start, (start + count * per / n) % per, count * per / n,
                                       _kind(a, b, seams), a, b))
    return out


def classify(design: Design) -> Classification:
    """The seams of both assembly plans and every panel's boundary, classified."""
    if "A" not in design.assembly or "B" not in design.assembly:
        from ...errors import ReconfigError
        raise ReconfigError("the design has no assembly plans for both garments: fit the panels first.")
    seams = classify_seams(design)
    return Classification(seams, classify_boundary(design, seams))
