"""One pattern piece per panel, as the tailor cuts it: cut line, sewing line, grainline,
label and cut instruction, edge letters, and the notches of garment A and garment B.

Piece coordinates are millimetres with the grainline along +y and the origin at the
lower-left corner of the cut line's bounding box, so every writer can place a piece by
translation (and a 180 degree turn or a mirror in the marker).
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import List, Optional, Tuple

import numpy as np
from shapely.geometry import Polygon
from shapely.ops import polylabel

from ..model import Design, Panel
from .edges import edge_letter, edge_lengths, outward_normals, point_and_normal
from .options import ExportOptions
from .scene import Fill, Item, Line, Text, text_width_mm

LABEL_MM = 20.0
TEXT_MM = 6.0
SMALL_MM = 3.5
NOTCH_IN_MM = 6.0  # how far a notch cuts into the seam allowance from the cut edge
NOTCH_OUT_MM = 3.0  # and how far it sticks out past the cut edge, to be seen


@dataclass
class NotchMark:
    garment: str
    label: str  # "A3": the seam it belongs to, with its garment prefix
    at: np.ndarray  # (2,) mm, on the sewing line
    line: np.ndarray  # (2, 2) mm, across the cut edge
    position: float = 0.0  # mm of arc length from corner 0, counter-clockwise
    direction: int = 0  # +1 the seam runs on counter-clockwise from here, -1 it ends here, 0 inside
    shared: bool = False  # garment A and garment B both have a passmark here


@dataclass
class PieceDrawing:
    """sewing: (k, 2) mm, the panel itself; cut: (n, 2) mm, sewing line + seam allowance,
    mitred; both counter-clockwise. ``items`` is the drawing in piece coordinates."""

    panel_id: int
    label: str
    sewing: np.ndarray
    cut: np.ndarray
    instruction: List[str]
    mirrored_for: List[str]
    notches: List[NotchMark]
    items: List[Item] = field(default_factory=list)

    @property
    def size(self) -> Tuple[float, float]:
        return float(self.cut[:, 0].max()), float(self.cut[:, 1].max())

    @property
    def cut_area_mm2(self) -> float:
        return float(Polygon(self.cut).area)


def seam_allowance_mm(design: Design, options: ExportOptions) -> float:
    sa = options.seam_allowance_m if options.seam_allowance_m is not None else design.settings.seam_allowance
    return float(sa) * 1000.0


def cut_polygon(sewing: np.ndarray, sa_mm: float) -> np.ndarray:
    """(k, 2) -> (k', 2): the sewing polygon grown by the seam allowance with mitred
    corners (the tailor cuts straight lines; round corners cannot be cut with shears).
    A very sharp corner would make a long spike; shapely bevels beyond mitre limit 5."""
    if sa_mm <= 0:
        return sewing.copy()
    poly = Polygon(sewing).buffer(sa_mm, join_style="mitre", mitre_limit=5.0)
    ring = poly.exterior
    if not ring.is_ccw:
        ring = ring.reverse() if hasattr(ring, "reverse") else type(ring)(list(ring.coords)[::-1])
    return np.asarray(ring.coords)[:-1]


def cut_instruction(panel: Panel, design: Design, options: ExportOptions) -> Tuple[List[str], List[str]]:
    """(lines of text, garments the piece is sewn face down in)."""
    mirrored = [g for g, p in (("A", panel.placement_a), ("B", panel.placement_b)) if p.mirror]
    if len(mirrored) == 1:
        lines = [f"Cut 1, mirrored for {mirrored[0]}", f"{options.fabric}",
                 f"face down in garment {mirrored[0]}"]
    elif len(mirrored) == 2:
        # Face down in both garments: the piece is drawn face up, so cut it face down.
        lines = ["Cut 1, mirrored", f"{options.fabric}", "face down in A and B"]
    else:
        lines = ["Cut 1", f"{options.fabric}"]
    return lines, mirrored


def _stretch_direction(plan, label: str, panel_id: int, pos: float, per: float) -> int:
    """+1 when the seam ``label`` runs counter-clockwise from ``pos`` on this panel, -1
    when it ends there, 0 for a notch inside the seam (or a seam the plan does not list)."""
    for seam in plan.seams:
        if seam.label != label:
            continue
        for st in (seam.first, seam.second):
            if st.panel != panel_id:
                continue
            if abs((pos - st.start + per / 2) % per - per / 2) < 1e-4:
                return 1
            if abs((pos - st.end + per / 2) % per - per / 2) < 1e-4:
                return -1
    return 0


def _notches(panel: Panel, design: Design, sewing: np.ndarray, sa: float) -> List[NotchMark]:
    out: List[NotchMark] = []
    per_m = float(edge_lengths(np.asarray(panel.corners, float)).sum())
    edge_normal = outward_normals(sewing)
    for garment in ("A", "B"):
        plan = design.assembly.get(garment)
        if plan is None:
            continue
        seen = set()
        for n in plan.notches:
            if n.panel != panel.id:
                continue
            key = (n.label, round(n.position * 1000.0, 1))
            if key in seen:  # the same passmark listed twice
                continue
            seen.add(key)
            s_mm = n.position * 1000.0
            p, nrm, _, _ = point_and_normal(sewing, s_mm, corner_tol=0.5)
            # distance along nrm from the sewing line to the cut line: sa / cos(angle to
            # the edge normal), which is the mitre's distance at a corner
            cosang = max(float(np.max(edge_normal @ nrm)), 0.2)
            d_cut = sa / cosang
            a = p + nrm * max(d_cut - NOTCH_IN_MM, 0.0)
            b = p + nrm * (d_cut + NOTCH_OUT_MM)
            label = n.label if n.label.upper().startswith(garment) else f"{garment}{n.label}"
            direction = _stretch_direction(plan, n.label, panel.id, n.position, per_m)
            out.append(NotchMark(garment, label, p, np.array([a, b]), s_mm, direction))
    # A and B passmarks at one place are one cut: drawn once, in black (role notch_AB)
    for m in out:
        m.shared = any(o.garment != m.garment and np.linalg.norm(o.at - m.at) < 1.0 for o in out)
    return out


def _label_point(sewing: np.ndarray) -> np.ndarray:
    poly = Polygon(sewing)
    pt = polylabel(poly, tolerance=1.0)
    return np.array([pt.x, pt.y])


def _vertical_chord(poly: Polygon, x: float) -> Optional[Tuple[float, float]]:
    from shapely.geometry import LineString

    y0, y1 = poly.bounds[1] - 1, poly.bounds[3] + 1
    seg = poly.intersection(LineString([(x, y0), (x, y1)]))
    if seg.is_empty:
        return None
    parts = getattr(seg, "geoms", [seg])
    best = max(parts, key=lambda g: g.length)
    ys = [c[1] for c in best.coords]
    return min(ys), max(ys)


def _grain_arrow(x: float, y0: float, y1: float) -> List[Item]:
    head = min(6.0, (y1 - y0) / 4)
    return [
        Line(np.array([[x, y0], [x, y1]]), "grain"),
        Fill(np.array([[x, y1], [x - head / 2.5, y1 - head], [x + head / 2.5, y1 - head]]), "grain"),
        Fill(np.array([[x, y0], [x - head / 2.5, y0 + head], [x + head / 2.5, y0 + head]]), "grain"),
    ]


def _decorations(drawing: PieceDrawing, sa: float) -> List[Item]:
    """Label block, grainline, edge letters and notch labels, placed inside the sewing line."""
    sew = drawing.sewing
    inner = Polygon(sew).buffer(-8.0)
    if inner.is_empty:
        inner = Polygon(sew)
    c = _label_point(sew)
    sizes = [LABEL_MM] + [TEXT_MM] * len(drawing.instruction) + [SMALL_MM]
    texts = [drawing.label] + drawing.instruction + [f"{sa / 10:g} cm seam allowance included"]
    block_w = max(text_width_mm(t, s) for t, s in zip(texts, sizes))
    block_h = sum(s * 1.35 for s in sizes)
    items: List[Item] = []
    # text block centred on the label point; the panel label in bold, largest
    y = c[1] + block_h / 2 - sizes[0]
    for i, (t, s) in enumerate(zip(texts, sizes)):
        items.append(Text((float(c[0]), float(y)), t, s, "text", "middle", bold=(i == 0)))
        y -= s * 1.35 if i + 1 >= len(sizes) else sizes[i + 1] * 1.35
    # grainline beside the text block, on the side with the longer vertical room
    best = None
    for x in (c[0] - block_w / 2 - 8.0, c[0] + block_w / 2 + 8.0):
        ch = _vertical_chord(inner, x)
        if ch and (best is None or ch[1] - ch[0] > best[2] - best[1]):
            best = (x, ch[0], ch[1])
    if best is None or best[2] - best[1] < 40.0:
        ch = _vertical_chord(inner, c[0])
        best = (c[0], ch[0], ch[1]) if ch else (c[0], c[1] - 30, c[1] + 30)
    x, y0, y1 = best
    pad = 0.1 * (y1 - y0)
    items += _grain_arrow(x, y0 + pad, y1 - pad)
    items.append(Text((x + 1.5, (y0 + y1) / 2), "grain", SMALL_MM, "text", "start"))
    # edge letters inside each edge's midpoint, nudged away from a notch there
    k = len(sew)
    normals = outward_normals(sew)
    lens = edge_lengths(sew)
    for i in range(k):
        mid = (sew[i] + sew[(i + 1) % k]) / 2
        tang = (sew[(i + 1) % k] - sew[i]) / max(lens[i], 1e-9)
        if any(np.linalg.norm(n.at - mid) < 14.0 for n in drawing.notches):
            mid = mid + tang * min(16.0, lens[i] / 4)
        p = mid - normals[i] * 9.0
        items.append(Text((float(p[0]), float(p[1] - 2.0)), f"({edge_letter(i)})", 6.0, "edge", "middle"))
    # notch labels sit inside the seam they belong to, a little along it from the notch,
    # so at a corner each label is beside its own edge; A first, B further along
    per = float(lens.sum())
    room = Polygon(sew).buffer(-1.5)
    boxes: List[Tuple[float, float, float, float]] = []
    for n in sorted(drawing.notches, key=lambda m: m.garment):
        w, h = text_width_mm(n.label, SMALL_MM) * 1.1, SMALL_MM  # bold runs wider
        sign = n.direction if n.direction else 1
        along = 12.0 if n.direction else 5.0
        depth = 3.0 + w / 2
        p = None
        for _ in range(12):
            q, nrm, _, _ = point_and_normal(sew, (n.position + sign * along) % per, corner_tol=0.0)
            p = q - nrm * depth
            b = (p[0] - w / 2, p[1] - h / 2, p[0] + w / 2, p[1] + h / 2)
            inside = room.contains(Polygon([(b[0], b[1]), (b[2], b[1]), (b[2], b[3]), (b[0], b[3])]))
            clash = any(b[0] < o[2] + 2 and o[0] < b[2] + 2 and b[1] < o[3] + 0.8 and o[1] < b[3] + 0.8 for o in boxes)
            if inside and not clash:
                break
            if inside:
                along += 4.0
            else:
                depth += 1.5
        boxes.append((p[0] - w / 2, p[1] - h / 2, p[0] + w / 2, p[1] + h / 2))
        items.append(Text((float(p[0]), float(p[1] - h * 0.35)), n.label, SMALL_MM, f"text_{n.garment}", "middle", bold=True))
    return items


def piece_drawing(panel: Panel, design: Design, options: ExportOptions) -> PieceDrawing:
    sa = seam_allowance_mm(design, options)
    sewing = np.asarray(panel.corners, float) * 1000.0
    cut = cut_polygon(sewing, sa)
    origin = cut.min(axis=0)
    sewing, cut = sewing - origin, cut - origin
    instruction, mirrored = cut_instruction(panel, design, options)
    notches = _notches(panel, design, sewing, sa)
    d = PieceDrawing(panel.id, panel.label, sewing, cut, instruction, mirrored, notches)
    d.items = [Line(cut, "cut", closed=True), Line(sewing, "sew", closed=True)]
    drawn: List[np.ndarray] = []
    for n in notches:
        if any(np.linalg.norm(n.at - q) < 1.0 for q in drawn):  # one cut per place
            continue
        drawn.append(n.at)
        d.items.append(Line(n.line, "notch_AB" if n.shared else f"notch_{n.garment}"))
    d.items += _decorations(d, sa)
    return d


def piece_drawings(design: Design, options: ExportOptions) -> List[PieceDrawing]:
    """One drawing per panel, in panel order."""
    from ..errors import ReconfigError

    if not design.panels:
        raise ReconfigError("the design has no panels yet: fit the panels before exporting.")
    return [piece_drawing(p, design, options) for p in design.panels]
