"""One pattern piece per panel, as the tailor cuts it: cut line, garment A's and garment
B's sewing lines (engine.assembly.sewing.lines: each garment's own seam line mapped onto the
panel), grainline, label and cut instruction, edge letters of the panel's outline, and
the notches of both garments on their own lines, told apart by colour and by shape (A:
one straight cut, B: a V) so they read on a black-and-white print.

Piece coordinates are millimetres with the grainline along +y and the origin at the
lower-left corner of the cut line's bounding box, so every writer can place a piece by
translation (and a 180 degree turn or a mirror in the marker).
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Dict, List, Optional, Tuple

import numpy as np
from shapely.geometry import LineString, Polygon
from shapely.ops import polylabel

from ..model import Design, Panel
from ..panels.energy import REACH_SHARE
from ..geometry.polygon import ensure_ccw
from ..geometry.polyline import arc_lengths, point_at
from ..assembly.sewing.lines import line_of
from .connector_marks import connector_items
from .edges import edge_letter, edge_lengths, outward_normals
from .options import ExportOptions
from .scene import Fill, Item, Line, Text, text_width_mm

LABEL_MM = 20.0
TEXT_MM = 6.0
SMALL_MM = 3.5
NOTCH_IN_MM = 6.0  # how far a notch cuts into the seam allowance from the cut edge
NOTCH_OUT_MM = 3.0
CLOSE_MM = 15.0  # nicks narrower than twice this are filled where a piece is extended  # and how far it sticks out past the cut edge, to be seen


@dataclass
class NotchMark:
    garment: str
    label: str  # "A3": the seam it belongs to, with its garment prefix
    at: np.ndarray  # (2,) mm, on the sewing line
    line: np.ndarray  # (2, 2) mm, across the cut edge
    position: float = 0.0  # mm of arc length from corner 0, counter-clockwise
    direction: int = 0  # +1 the seam runs on counter-clockwise from here, -1 it ends here, 0 inside
    shared: bool = False  # garment A and garment B both have a passmark here
    strokes: List[np.ndarray] = field(default_factory=list)  # (2, 2) mm each: the cut(s) across the edge


@dataclass
class PieceDrawing:
    """sewing: (k, 2) mm, the panel itself (its outline: edge letters and layout use it);
    cut: (n, 2) mm, the panel grown by the seam allowance, mitred, and grown further where
    a garment's sewing line needs it; lines: garment -> (n, 2) mm that garment's sewing
    line; all counter-clockwise. ``items`` is the drawing in piece coordinates."""

    panel_id: int
    label: str
    sewing: np.ndarray
    cut: np.ndarray
    instruction: List[str]
    mirrored_for: List[str]
    notches: List[NotchMark]
    items: List[Item] = field(default_factory=list)
    lines: Dict[str, np.ndarray] = field(default_factory=dict)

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


def cut_around(sewing: np.ndarray, lines: List[np.ndarray], sa_mm: float) -> np.ndarray:
    """The cut line: the panel grown by the allowance, and, where a garment's sewing line
    runs past the panel's edge by more than the engine's reach (a smaller allowance at
    export than at design time), grown so every line keeps at least the rest of it."""
    cut = cut_polygon(sewing, sa_mm)
    keep = (1.0 - REACH_SHARE) * sa_mm
    grown = Polygon(cut)
    extended = False
    for ln in lines:
        if len(ln) >= 3 and keep > 0 and not grown.buffer(1e-6).contains(Polygon(ln).buffer(keep)):
            grown = grown.union(Polygon(ln).buffer(keep, quad_segs=8))
            extended = True
    if not extended:
        return cut
    # a closing (grow, then shrink by as much) fills the nicks where a bulge meets the
    # straight cut, so the shears run along smooth curves; convex corners stay sharp
    grown = grown.buffer(CLOSE_MM, quad_segs=8).buffer(-CLOSE_MM, quad_segs=8)
    if grown.geom_type != "Polygon":
        grown = max(grown.geoms, key=lambda g: g.area)
    return ensure_ccw(np.asarray(grown.simplify(0.05).exterior.coords)[:-1])


def sewing_lines_mm(panel: Panel, design: Design) -> Dict[str, np.ndarray]:
    """Garment -> (n, 2) mm that garment's sewing line on the panel (its outline when the
    plan has no lines: an old design)."""
    return {g: np.asarray(line_of(design.assembly.get(g), panel).points, float) * 1000.0 for g in ("A", "B")}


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


def _normal_at(line: np.ndarray, s_mm: float) -> Tuple[np.ndarray, np.ndarray, np.ndarray]:
    """(point, outward normal, tangent) at arc length s_mm of a CCW line; at a corner of
    the line the normal is the bisector of its two edges' normals."""
    p, t = point_at(line, s_mm)
    cum = arc_lengths(line)
    k = int(np.argmin(np.abs(cum[:-1] - (s_mm % cum[-1]))))
    if abs(cum[k] - s_mm % cum[-1]) < 0.3:
        _, t_prev = point_at(line, (cum[k] - 0.5) % cum[-1])
        _, t_next = point_at(line, cum[k] + 0.5)
        t = t_prev + t_next
        t = t / max(np.linalg.norm(t), 1e-12)
    return p, np.array([t[1], -t[0]]), t


def _to_cut(cut: Polygon, p: np.ndarray, nrm: np.ndarray, sa: float) -> np.ndarray:
    """Where the ray from p along nrm leaves the cut line."""
    ray = LineString([p, p + nrm * (4 * sa + 50.0)])
    hit = ray.intersection(cut.exterior)
    pts = [np.array(g.coords[0]) for g in getattr(hit, "geoms", [hit]) if not g.is_empty]
    return min(pts, key=lambda q: np.linalg.norm(q - p)) if pts else p + nrm * sa


def notch_mark(garment: str, p: np.ndarray, nrm: np.ndarray, t: np.ndarray, cut: Polygon, sa: float):
    """The mark's strokes ((2, 2) mm each): across the cut edge (A: one straight cut, B: a
    V of two) and a short tick across the sewing line itself."""
    c = _to_cut(cut, p, nrm, sa)
    inner = c - nrm * min(NOTCH_IN_MM, max(np.linalg.norm(c - p), 1.0))
    outer = c + nrm * NOTCH_OUT_MM
    if garment == "A":
        strokes = [np.array([inner, outer])]
    else:
        strokes = [np.array([inner, outer + t * 2.5]), np.array([inner, outer - t * 2.5])]
    tick = np.array([p - nrm * 2.0, p + nrm * 2.0])
    return strokes, tick


def _notches(panel: Panel, design: Design, lines: Dict[str, np.ndarray], cut: np.ndarray,
             sa: float) -> Tuple[List[NotchMark], List[Item]]:
    out: List[NotchMark] = []
    ticks: List[Item] = []
    cut_poly = Polygon(cut)
    for garment in ("A", "B"):
        plan = design.assembly.get(garment)
        if plan is None:
            continue
        line = lines[garment]
        per_m = float(arc_lengths(line)[-1]) / 1000.0
        seen = set()
        for n in plan.notches:
            if n.panel != panel.id:
                continue
            key = (n.label, round(n.position * 1000.0, 1))
            if key in seen:  # the same passmark listed twice
                continue
            seen.add(key)
            s_mm = n.position * 1000.0
            p, nrm, t = _normal_at(line, s_mm)
            strokes, tick = notch_mark(garment, p, nrm, t, cut_poly, sa)
            label = n.label if n.label.upper().startswith(garment) else f"{garment}{n.label}"
            direction = _stretch_direction(plan, n.label, panel.id, n.position, per_m)
            mark = NotchMark(garment, label, p, strokes[0], s_mm, direction, strokes=strokes)
            out.append(mark)
            ticks.append(Line(tick, f"tick_{garment}"))
    # A and B passmarks at one place are one cut: drawn once, in black (role notch_AB)
    for m in out:
        m.shared = any(o.garment != m.garment and np.linalg.norm(o.at - m.at) < 1.0 for o in out)
    return out, ticks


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


def _label_fits(p: np.ndarray, w: float, h: float, room: Polygon, boxes) -> Tuple[bool, bool]:
    """(the label box centred at p lies inside ``room``, it comes closer than a gap to one of
    the ``boxes`` already placed)."""
    b = (p[0] - w / 2, p[1] - h / 2, p[0] + w / 2, p[1] + h / 2)
    inside = room.contains(Polygon([(b[0], b[1]), (b[2], b[1]), (b[2], b[3]), (b[0], b[3])]))
    clash = any(b[0] < o[2] + 2 and o[0] < b[2] + 2 and b[1] < o[3] + 0.8 and o[1] < b[3] + 0.8 for o in boxes)
    return inside, clash


def _free_label_spot(line: np.ndarray, s_mm: float, w: float, h: float, room: Polygon, boxes,
                     fallback: np.ndarray) -> np.ndarray:
    """The label place nearest the notch at arc length ``s_mm`` of ``line`` (along it either
    way, and deeper into the piece) that overlaps no placed label: inside ``room`` if any
    such place exists, else the nearest clash-free one."""
    best_in = best_out = None
    for along in np.arange(0.0, 60.0, 3.0):
        for sign in (1, -1):
            for depth in np.arange(3.0 + w / 2, 40.0, 2.0):
                q, nrm, _ = _normal_at(line, s_mm + sign * along)
                p = q - nrm * depth
                inside, clash = _label_fits(p, w, h, room, boxes)
                if clash:
                    continue
                cost = along + depth
                if inside and (best_in is None or cost < best_in[0]):
                    best_in = (cost, p)
                elif not inside and (best_out is None or cost < best_out[0]):
                    best_out = (cost, p)
        if best_in is not None:
            return best_in[1]
    return best_out[1] if best_out is not None else fallback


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
    room = Polygon(sew).buffer(-1.5)
    boxes: List[Tuple[float, float, float, float]] = []
    for n in sorted(drawing.notches, key=lambda m: m.garment):
        w, h = text_width_mm(n.label, SMALL_MM) * 1.1, SMALL_MM  # bold runs wider
        sign = n.direction if n.direction else 1
        along = 12.0 if n.direction else 5.0
        depth = 3.0 + w / 2
        p = None
        line = drawing.lines.get(n.garment, sew)
        for _ in range(12):
            q, nrm, _ = _normal_at(line, n.position + sign * along)
            p = q - nrm * depth
            inside, clash = _label_fits(p, w, h, room, boxes)
            if inside and not clash:
                break
            if inside:
                along += 4.0
            else:
                depth += 1.5
        if clash:  # crowded corner: the nearest free place, so labels never overlap
            p = _free_label_spot(line, n.position, w, h, room, boxes, p)
        boxes.append((p[0] - w / 2, p[1] - h / 2, p[0] + w / 2, p[1] + h / 2))
        items.append(Text((float(p[0]), float(p[1] - h * 0.35)), n.label, SMALL_MM, f"text_{n.garment}", "middle", bold=True))
    return items


def piece_drawing(panel: Panel, design: Design, options: ExportOptions, connectors=None) -> PieceDrawing:
    """``connectors``: the design's ReconfigurationPlan when the caller has it (built here
    otherwise), so a set of pieces builds it once."""
    sa = seam_allowance_mm(design, options)
    sewing = np.asarray(panel.corners, float) * 1000.0
    lines = sewing_lines_mm(panel, design)
    cut = cut_around(sewing, list(lines.values()), sa)
    origin = cut.min(axis=0)
    sewing, cut = sewing - origin, cut - origin
    lines = {g: ln - origin for g, ln in lines.items()}
    instruction, mirrored = cut_instruction(panel, design, options)
    notches, ticks = _notches(panel, design, lines, cut, sa)
    d = PieceDrawing(panel.id, panel.label, sewing, cut, instruction, mirrored, notches, lines=lines)
    d.items = [Line(cut, "cut", closed=True)] + [Line(ln, f"sew_{g}", closed=True) for g, ln in lines.items()]
    drawn: List[np.ndarray] = []
    for n in notches:
        if any(np.linalg.norm(n.at - q) < 1.0 for q in drawn):  # one cut per place
            continue
        drawn.append(n.at)
        role = "notch_AB" if n.shared else f"notch_{n.garment}"
        d.items += [Line(st, role) for st in n.strokes]
    d.items += ticks
    d.items += connector_items(panel, design, lines, connectors)
    d.items += _decorations(d, sa)
    return d


def piece_drawings(design: Design, options: ExportOptions) -> List[PieceDrawing]:
    """One drawing per panel, in panel order."""
    from ..errors import ReconfigError

    if not design.panels:
        raise ReconfigError("the design has no panels yet: fit the panels before exporting.")
    from ..assembly.reconfiguration.plan import reconfiguration_plan

    # the connectors of every piece come from one plan: building it is most of a piece's time
    connectors = reconfiguration_plan(design) if all(g in design.assembly for g in ("A", "B")) else None
    return [piece_drawing(p, design, options, connectors) for p in design.panels]
