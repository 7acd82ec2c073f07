"""Which seams stay sewn when the garment changes form, and what every part of every
panel's boundary is.

A seam of garment A and one of garment B share a **permanent** part where they join the
same two panels and do the same sewing there (engine.assembly.reconfiguration.common: on
both panels, each point and its partner point lie within SAME_TOLERANCE of the other
garment's, in panel coordinates; A's and B's lines on a panel differ, so arc lengths are
not compared). That part is sewn once and never opened. Each seam has at most one such
part, paired one to one, longest common part first; a part shorter than PARTIAL_MIN is
not worth sewing apart from a connector, and a leftover at either end shorter than
SAME_TOLERANCE is sewn with the permanent part (its points lie that close to it).

So a seam is **permanent** (all of it in common), **partial** (a permanent part and one
or two switching pieces "<label>.1", "<label>.2" along its first side) or **switching**
(nothing in common). Each switching piece is closed in its own garment only and needs an
openable connector.

Every point of a panel's outline is, in each garment, either on a seam piece (the piece
of the nearest point of that garment's line) or free; the outline is cut into stretches of:
- ``permanent``: the same permanent part in both garments;
- ``switching``: sewn in both, but not the same sewing (a connector on each);
- ``finished``: sewn in one garment, free in the other: a finished edge (faced or
  bound) that carries a connector;
- ``hem``: free in both garments (hem, waist, neckline): finished once.
"""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass, field
from typing import Dict, List, Optional, Tuple

import numpy as np

from ...model import Design, SeamStretch, SewnSeam
from ...geometry.polyline import arc_lengths, points_at, project
from .common import common_part
from .geometry import line_points, stretch_length

PERMANENT, SWITCHING, FINISHED, HEM = "permanent", "switching", "finished", "hem"
PARTIAL = "partial"  # a seam with a permanent part and switching pieces (a seam kind only)
KINDS = (PERMANENT, SWITCHING, FINISHED, HEM)
SAME_TOLERANCE = 0.015  # metres: what a tailor calls the same stretch of a panel
PARTIAL_MIN = 0.05  # metres: the shortest common part sewn once (shorter: one connector over all)
OUTLINE_STEP = 0.005  # metres between the outline points classified


@dataclass
class Piece:
    """A part of one seam sewn as one: ``label`` is the seam's own for the whole seam or
    its permanent part, "<label>.<k>" for the other pieces; ``seam`` the part as a seam of
    its own (its stretches and lengths); ``partner`` the other garment's label for the
    same sewing (permanent pieces only)."""

    label: str
    kind: str
    partner: Optional[str]
    seam: SewnSeam


@dataclass
class SeamClass:
    """One seam of one garment: permanent, partial or switching (``partner``: the other
    garment's seam doing the same sewing over all or part of it). ``pieces``: the parts,
    along the seam's first side; ``permanent_length``: the shorter side of the permanent
    part (metres); ``share``: that over ``length``."""

    garment: str
    label: str
    kind: str
    partner: Optional[str]
    length: float  # metres, the shorter of the two sides (what a connector spans)
    share: float = 0.0
    pieces: List[Piece] = field(default_factory=list)
    permanent_length: float = 0.0


@dataclass
class BoundaryStretch:
    """A stretch of one panel's outline, arc length from corner 0 counter-clockwise
    (``end < start`` wraps), with the seam piece it lies on in each garment (None: free)."""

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

    def pieces(self, garment: str) -> List[Piece]:
        """Every piece of every seam of ``garment``, in seam order."""
        return [pc for (g, _), c in self.seams.items() if g == garment for pc in c.pieces]


def part_of(seam: SewnSeam, lo: float, hi: float, label: str) -> SewnSeam:
    """The part of ``seam`` between shares ``lo`` and ``hi`` of its first side (its second
    side's matching part: the same shares when aligned, else counted from the other end),
    as a seam of its own labelled ``label``."""
    if lo <= 0.0 and hi >= 1.0:
        return dataclasses.replace(seam, label=label)
    s_lo, s_hi = (lo, hi) if seam.aligned else (1.0 - hi, 1.0 - lo)
    span = hi - lo
    first = SeamStretch(seam.first.panel, seam.first.start + lo * seam.length_first,
                        seam.first.start + hi * seam.length_first)
    second = SeamStretch(seam.second.panel, seam.second.start + s_lo * seam.length_second,
                         seam.second.start + s_hi * seam.length_second)
    return dataclasses.replace(seam, label=label, first=first, second=second,
                               length_first=span * seam.length_first, length_second=span * seam.length_second,
                               length_3d=span * seam.length_3d, ends=("", ""))


def _wrap(seam: SewnSeam, per: Dict[int, float]) -> SewnSeam:
    """Stretch positions back into [0, perimeter) of each side's line."""
    return dataclasses.replace(seam, first=SeamStretch(seam.first.panel, seam.first.start % per[seam.first.panel],
                                                       seam.first.end % per[seam.first.panel]),
                               second=SeamStretch(seam.second.panel, seam.second.start % per[seam.second.panel],
                                                  seam.second.end % per[seam.second.panel]))


def _pieces(seam: SewnSeam, part: Optional[Tuple[float, float]], partner: Optional[str],
            per: Dict[int, float], tol: float) -> List[Piece]:
    if part is None:
        return [Piece(seam.label, SWITCHING, None, seam)]
    lo, hi = part
    longer = max(seam.length_first, seam.length_second)
    lo = 0.0 if lo * longer < tol else lo  # a leftover this short is sewn with the permanent part
    hi = 1.0 if (1.0 - hi) * longer < tol else hi
    out = []
    k = 0
    for a, b, kind in ((0.0, lo, SWITCHING), (lo, hi, PERMANENT), (hi, 1.0, SWITCHING)):
        if b - a <= 1e-12:
            continue
        if kind == PERMANENT:
            out.append(Piece(seam.label, PERMANENT, partner, _wrap(part_of(seam, a, b, seam.label), per)))
        else:
            k += 1
            label = f"{seam.label}.{k}"
            out.append(Piece(label, SWITCHING, None, _wrap(part_of(seam, a, b, label), per)))
    return out


def classify_seams(design: Design, tol: float = SAME_TOLERANCE,
                   min_length: float = PARTIAL_MIN) -> Dict[Tuple[str, str], SeamClass]:
    """Every seam of both plans with its pieces; common parts paired one to one, longest first."""
    seams = {g: {s.label: s for s in design.assembly[g].seams} for g in ("A", "B")}
    per = {g: {p.id: float(arc_lengths(line_points(design, design.assembly[g], p))[-1]) for p in design.panels}
           for g in ("A", "B")}
    cand = []
    for la, sa in seams["A"].items():
        for lb, sb in seams["B"].items():
            c = common_part(design, sa, sb, tol, min_length)
            if c is not None:
                length = min((c.a[1] - c.a[0]) * min(sa.length_first, sa.length_second),
                             (c.b[1] - c.b[0]) * min(sb.length_first, sb.length_second))
                cand.append((length, la, lb, c))
    found: Dict[Tuple[str, str], Tuple[str, Tuple[float, float]]] = {}
    for _, la, lb, c in sorted(cand, key=lambda x: (-x[0], x[1], x[2])):
        if ("A", la) not in found and ("B", lb) not in found:
            found[("A", la)] = (lb, c.a)
            found[("B", lb)] = (la, c.b)
    out = {}
    for g in ("A", "B"):
        for label, s in seams[g].items():
            partner, part = found.get((g, label), (None, None))
            pieces = _pieces(s, part, partner, per[g], tol)
            length = min(s.length_first, s.length_second)
            perm = sum(min(pc.seam.length_first, pc.seam.length_second) for pc in pieces if pc.kind == PERMANENT)
            kinds = {pc.kind for pc in pieces}
            kind = PERMANENT if kinds == {PERMANENT} else PARTIAL if PERMANENT in kinds else SWITCHING
            out[(g, label)] = SeamClass(g, label, kind, partner, length, perm / length if length > 0 else 0.0,
                                        pieces, perm)
    return out


def _labels_on_outline(design: Design, garment: str, panel, samples: np.ndarray,
                       pieces: List[Piece]) -> List[Optional[str]]:
    """The seam piece of ``garment`` at each outline sample (k, 2): the piece whose stretch
    holds the nearest point of the garment's line, or None (free there)."""
    plan = design.assembly[garment]
    pts = line_points(design, plan, panel)
    per = float(arc_lengths(pts)[-1])
    s, _ = project(samples, pts)
    out: List[Optional[str]] = [None] * len(samples)
    for pc in pieces:
        for st in (pc.seam.first, pc.seam.second):
            if st.panel != panel.id:
                continue
            inside = (s - st.start) % per <= stretch_length(st, per) + 1e-9
            for k in np.flatnonzero(inside):
                out[k] = pc.label
    return out


def _kind(a: Optional[str], b: Optional[str], partners: Dict[str, Optional[str]]) -> str:
    if a is None and b is None:
        return HEM
    if a is None or b is None:
        return FINISHED
    return PERMANENT if partners.get(a) == b else SWITCHING


def classify_boundary(design: Design, seams: Dict[Tuple[str, str], SeamClass]) -> List[BoundaryStretch]:
    """Every panel's outline cut into stretches of one kind and one seam per garment."""
    out: List[BoundaryStretch] = []
    pieces = {g: [pc for (h, _), c in seams.items() if h == g for pc in c.pieces] for g in ("A", "B")}
    partners = {pc.label: pc.partner for pc in pieces["A"] if pc.kind == PERMANENT}
    for panel in design.panels:
        corners = np.asarray(panel.corners, float)
        cum = arc_lengths(corners)
        per = float(cum[-1])
        n = max(8, int(np.ceil(per / OUTLINE_STEP)))
        s = (np.arange(n) + 0.5) * per / n  # sample midpoints: each stands for per / n
        samples = points_at(corners, s)
        la = _labels_on_outline(design, "A", panel, samples, pieces["A"])
        lb = _labels_on_outline(design, "B", panel, samples, pieces["B"])
        state = [(a, b) for a, b in zip(la, lb)]
        # start at a change of state so no stretch is cut in two at corner 0
        changes = [k for k in range(n) if state[k] != state[k - 1]]
        if not changes:
            a, b = state[0]
            out.append(BoundaryStretch(panel.id, 0.0, 0.0, per, _kind(a, b, partners), a, b))
            continue
        for i, k0 in enumerate(changes):
            k1 = changes[(i + 1) % len(changes)]
            count = (k1 - k0) % n
            a, b = state[k0]
            start = k0 * per / n
            out.append(BoundaryStretch(panel.id, start, (start + count * per / n) % per, count * per / n,
                                       _kind(a, b, partners), a, b))
    return out


def classify(design: Design) -> Classification:
    """The seams of both assembly plans and every panel's boundary, classified."""
    if "A" not in design.assembly or "B" not in design.assembly:
        from ...errors import ReconfigError
        raise ReconfigError("the design has no assembly plans for both garments: fit the panels first.")
    seams = classify_seams(design)
    return Classification(seams, classify_boundary(design, seams))
