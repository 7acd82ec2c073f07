"""The marker: every piece laid on a fabric of a given width, as the tailor lays the
templates before cutting, with the fabric length used and the utilisation.

Nesting is bottom-left fill on the cut-line polygons: pieces, largest first, each go to
the lowest position (then leftmost) where they keep ``gap`` from every piece already laid,
checked exactly with shapely. Pieces turn only by 0 or 180 degrees, so grainlines stay
parallel to the selvage; they are mirrored (template face down) only when the fabric has
no face side. Fabric: x across the width [0, W], y along the length from its cut end.
"""

from __future__ import annotations

import os
from dataclasses import dataclass
from typing import List, Tuple

import numpy as np
import shapely
from reportlab.lib.units import mm as MM_PT
from reportlab.pdfgen.canvas import Canvas
from shapely.geometry import Polygon
from shapely.ops import unary_union

from ..errors import ReconfigError
from ..model import Design
from .layout import PlacedPiece
from .options import ExportOptions, ExportResult
from .pdf_draw import PageMap, draw_items
from .pieces import PieceDrawing, piece_drawings
from .scene import Fill, Item, Line, Text
from .svg import svg_document

X_STEP = 10.0  # mm between trial positions across the fabric
Y_STEP = 5.0  # and along it


@dataclass
class Marker:
    pieces: List[PlacedPiece]
    width: float  # mm, the fabric width
    length: float  # mm of fabric used
    gap: float

    @property
    def piece_area(self) -> float:
        return float(sum(p.drawing.cut_area_mm2 for p in self.pieces))

    @property
    def utilisation(self) -> float:
        """Piece area / used fabric area, in (0, 1]."""
        return self.piece_area / (self.width * self.length) if self.length > 0 else 0.0


def _orientations(allow_mirror: bool, allow_turn: bool) -> List[Tuple[bool, bool]]:
    """(turned 180, mirrored) pairs a piece may be laid in."""
    out = [(False, False)] + ([(True, False)] if allow_turn else [])
    if allow_mirror:
        out += [(False, True)] + ([(True, True)] if allow_turn else [])
    return out


def nest(drawings: List[PieceDrawing], width: float, gap: float, allow_mirror: bool, allow_turn: bool = True,
         x_step: float = X_STEP, y_step: float = Y_STEP) -> Marker:
    order = sorted(drawings, key=lambda d: (-d.cut_area_mm2, d.panel_id))
    for d in order:
        if d.size[0] > width:
            raise ReconfigError(
                f"piece {d.label} is {d.size[0] / 10:.1f} cm wide with its seam allowance, wider than the "
                f"{width / 10:.0f} cm fabric: use a wider fabric (--fabric-width)."
            )
    placed: List[PlacedPiece] = []
    occupied = None  # placed pieces grown by the gap
    length = 0.0
    for d in order:
        best = None
        w, h = d.size
        for rot, mir in _orientations(allow_mirror, allow_turn):
            base = PlacedPiece(d, 0.0, 0.0, rot, mir).cut_polygon()
            xs = set(np.arange(0.0, width - w + 1e-9, x_step).round(3))
            xs.add(round(width - w, 3))
            ys = set(np.arange(0.0, length + y_step, y_step).round(3))
            for p in placed:
                bx0, _, bx1, by1 = p_bounds(p)
                ys.add(round(by1 + gap, 3))
                for x in (bx1 + gap, bx0 - gap - w):
                    if 0 <= x <= width - w:
                        xs.add(round(x, 3))
            xs_arr = np.array(sorted(xs))
            for y in sorted(ys):
                key0 = (max(y + h, length), y)
                if best is not None and key0 >= best[0][:2]:
                    break  # higher rows only do worse
                if occupied is None:
                    ok = np.ones(len(xs_arr), bool)
                else:
                    # every x of this row at once: the piece's polygon shifted, tested in C
                    coords = base[None, :, :] + np.column_stack([xs_arr, np.full(len(xs_arr), y)])[:, None, :]
                    ok = ~shapely.intersects(occupied, shapely.polygons(coords))
                if ok.any():
                    x = float(xs_arr[np.argmax(ok)])
                    key = (max(y + h, length), y, x)
                    if best is None or key < best[0]:
                        best = (key, x, y, rot, mir)
                    break
        _, x, y, rot, mir = best
        pp = PlacedPiece(d, float(x), float(y), rot, mir)
        placed.append(pp)
        length = max(length, y + d.size[1])
        occupied = unary_union([Polygon(p.cut_polygon()).buffer(gap - 1e-6, quad_segs=4) for p in placed])
        shapely.prepare(occupied)
    return Marker(placed, width, length, gap)


def p_bounds(p: PlacedPiece) -> Tuple[float, float, float, float]:
    w, h = p.drawing.size
    return p.x, p.y, p.x + w, p.y + h


def marker_items(marker: Marker, text_scale: float = 1.0) -> List[Item]:
    """The fabric, each piece's cut line, grainline and label (flipped pieces say so)."""
    W, L = marker.width, marker.length
    items: List[Item] = [Line(np.array([[0, 0], [W, 0], [W, L], [0, L]]), "fabric", closed=True)]
    for p in marker.pieces:
        items.append(Line(p.cut_polygon(), "cut", closed=True))
        m = p.matrix()
        for it in p.drawing.items:
            if it.role == "grain" and not isinstance(it, Text):
                items.append(type(it)(np.asarray(it.points) @ m[:2, :2].T + m[:2, 2], "grain"))
        cx, cy = Polygon(p.cut_polygon()).representative_point().coords[0]
        s = 9.0 * text_scale
        items.append(Text((cx, cy), p.drawing.label, s, "text", "middle", bold=True))
        notes = (["turned 180"] if p.rotate180 else []) + (["face down"] if p.mirror else [])
        if notes:
            items.append(Text((cx, cy - 1.2 * s * 0.6), ", ".join(notes), s * 0.45, "flag", "middle"))
    return items


def _summary(marker: Marker) -> List[str]:
    return [
        f"Fabric {marker.width / 10:.0f} cm wide: {marker.length / 10:.1f} cm used "
        f"({marker.length / 1000:.2f} m), utilisation {marker.utilisation * 100:.1f}%",
        f"{len(marker.pieces)} pieces, gap {marker.gap / 10:g} cm; grainlines parallel to the selvage "
        "(the long edges).",
    ]


def write_marker_pdf(marker: Marker, path: str, title: str) -> None:
    """A scaled map of the marker on one A4 page (the pieces are cut with the templates)."""
    pw, ph = 210.0, 297.0
    m = 15.0
    head = 32.0
    k = min((pw - 2 * m - 12) / marker.width, (ph - 2 * m - head - 10) / marker.length)
    c = Canvas(str(path), pagesize=(pw * MM_PT, ph * MM_PT), pageCompression=0)
    lines = [title or "Marker"] + _summary(marker) + [
        f"Drawn at 1:{1 / k:.0f}. The bottom edge is the cut end of the fabric; lay each template as shown."]
    for i, t in enumerate(lines):
        c.setFont("Helvetica-Bold" if i == 0 else "Helvetica", 12 if i == 0 else 8.5)
        c.drawString(m * MM_PT, (ph - m - 5 - 5.5 * i) * MM_PT, t)
    top = ph - m - head
    pm = PageMap(origin=(0.0, 0.0), offset=(m + 6, top - marker.length * k), sx=k, sy=k, line_scale=0.7)
    items = marker_items(marker, text_scale=5.0 / (9.0 * k))
    W, L = marker.width, marker.length
    t = 3.2 / k
    items += [
        Text((W / 2, -2.0 * t), f"fabric width {W / 10:.0f} cm", t, "text", "middle"),
        Text((-0.4 * t, L / 2), "selvage", t * 0.9, "mark", "end"),
        Text((W + 0.4 * t, L / 2), "selvage", t * 0.9, "mark", "start"),
        Text((W / 2, L + 0.6 * t), f"used length {L / 10:.1f} cm", t, "text", "middle", bold=True),
    ]
    draw_items(c, items, pm)
    c.showPage()
    c.save()


def write_marker_svg(marker: Marker, path: str) -> None:
    """The marker at real size (mm), for a cutting table projector or plotter."""
    from .scene import transform, translation

    pad = 20.0
    items = transform(marker_items(marker, text_scale=4.0), translation(pad, pad))
    items += [Text((pad, marker.length + pad + 8 + 12 * i), t, 9.0, "text", "start") for i, t in enumerate(_summary(marker))]
    with open(path, "w", encoding="utf-8") as fh:
        fh.write(svg_document(items, marker.width + 2 * pad, marker.length + 2 * pad + 40))


def export_marker(design: Design, path: str, options: ExportOptions) -> ExportResult:
    drawings = piece_drawings(design, options)
    allow_mirror = design.settings.allow_mirror if options.allow_mirror is None else options.allow_mirror
    marker = nest(drawings, options.fabric_width_mm, options.marker_gap_mm, allow_mirror)
    stem, ext = os.path.splitext(str(path))
    ext = ext.lower()
    pdf_path, svg_path = (str(path), stem + ".svg") if ext != ".svg" else (stem + ".pdf", str(path))
    write_marker_pdf(marker, pdf_path, options.title or "Marker")
    write_marker_svg(marker, svg_path)
    return ExportResult(
        "marker", [pdf_path, svg_path], pages=1, fabric_length_mm=marker.length, utilisation=marker.utilisation,
        details={"placements": [(p.drawing.label, p.x, p.y, p.rotate180, p.mirror) for p in marker.pieces],
                 "width_mm": marker.width, "allow_mirror": allow_mirror},
    )
