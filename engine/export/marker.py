"""The marker: every piece laid on a fabric of a given width, as the tailor lays the
templates before cutting, with the fabric length used and the utilisation.

The export nests with sparrow (marker_sparrow.py) for ``options.marker_seconds``, and
keeps :func:`nest`, bottom-left fill, as the instant preview and the fallback: pieces,
largest first, each go to the lowest position (then leftmost) where they keep ``gap`` from
every piece already laid, checked exactly with shapely. Pieces turn only by 0 or 180
degrees, so grainlines stay parallel to the selvage; they are mirrored (template face
down) only when the fabric has no face side. Fabric: x across the width [0, W], y along
the length from its cut end.
"""

from __future__ import annotations

import os
from dataclasses import dataclass
from typing import List, Optional, Tuple

import numpy as np
import shapely
from reportlab.lib.units import mm as MM_PT
from reportlab.pdfgen.canvas import Canvas
from shapely.geometry import Polygon
from shapely.ops import unary_union

from ..errors import ReconfigError
from ..model import Design
from ..progress import CancelFlag, ProgressFn, SubProgress, check, no_progress
from .layout import PlacedPiece
from .options import ExportOptions, ExportResult
from .pdf_draw import PageMap, draw_items
from .pieces import PieceDrawing, piece_drawings
from .scene import Item, Line, Text
from .svg import svg_document



@dataclass
class Marker:
    pieces: List[PlacedPiece]
    width: float  # mm, the fabric width
    length: float  # mm of fabric used
    gap: float
    method: str = ""  # how it was nested, for the summary ("" when not said)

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


RASTER_MM = 5.0  # the candidate search grid; positions are then refined exactly


def _raster(polys, shape: Tuple[int, int], res: float, grow_cells: int = 0) -> np.ndarray:
    """(rows, cols) uint8 mask of ``polys`` (lists of (n, 2) mm points), row = y / res."""
    from PIL import Image, ImageDraw

    img = Image.new("L", (shape[1], shape[0]), 0)
    dr = ImageDraw.Draw(img)
    for p in polys:
        pts = [(float(x) / res, float(y) / res) for x, y in p]
        dr.polygon(pts, fill=1, outline=1)
        if grow_cells:
            dr.line(pts + pts[:1], fill=1, width=2 * grow_cells + 1)
    return np.asarray(img, dtype=np.float32)


ORDERS = {
    "area": lambda d: (-d.cut_area_mm2, d.panel_id),
    "height": lambda d: (-d.size[1], -d.size[0], d.panel_id),
    "width": lambda d: (-d.size[0], -d.size[1], d.panel_id),
}


def nest(drawings: List[PieceDrawing], width: float, gap: float, allow_mirror: bool, allow_turn: bool = True,
         res: float = RASTER_MM, order_by: str = "area") -> Marker:
    """Bottom-left fill. Candidates come from a raster: the placed pieces grown by the gap
    and the piece (grown by a cell, so the raster never hides a collision) are correlated
    by FFT; the lowest, then leftmost, free cell is checked exactly with shapely and slid
    down and left to touch its neighbours at exactly ``gap``."""
    from scipy.signal import fftconvolve

    order = sorted(drawings, key=ORDERS[order_by])
    for d in order:
        if d.size[0] > width:
            raise ReconfigError(
                f"piece {d.label} is {d.size[0] / 10:.1f} cm wide with its seam allowance, wider than the "
                f"{width / 10:.0f} cm fabric: use a wider fabric (--fabric-width)."
            )
    placed: List[PlacedPiece] = []
    grown: List[np.ndarray] = []  # placed cut lines grown by the gap, (n, 2) mm
    occupied = None
    length = 0.0
    # the piece's mask is its width plus two cells (grown by one): the raster is wider than
    # the fabric by as much, or a piece nearly as wide as the fabric has no room in it
    # (the FFT's "valid" correlation needs the raster at least as wide as the mask)
    cols = int(np.ceil(width / res)) + 3
    for d in order:
        w, h = d.size
        rows = int(np.ceil((length + h + gap) / res)) + 3
        occ = _raster(grown, (rows, cols), res)
        best = None
        for rot, mir in _orientations(allow_mirror, allow_turn):
            base = PlacedPiece(d, 0.0, 0.0, rot, mir).cut_polygon()
            shape_poly = Polygon(base)
            mh, mw = int(np.ceil(h / res)) + 2, int(np.ceil(w / res)) + 2
            mask = _raster([base], (mh, mw), res, grow_cells=1)
            hits = (fftconvolve(occ, mask[::-1, ::-1], mode="valid") if occupied is not None
                    else np.zeros((rows - mh + 1, cols - mw + 1)))
            jmax = int(np.floor((width - w) / res))
            free = hits[:, : jmax + 1] < 0.5
            for i, j in zip(*np.nonzero(free)):  # row-major: lowest row first, then leftmost
                x, y = float(j * res), float(i * res)
                if best is not None and (max(y + h, length), y, x) >= best[0]:
                    break
                cand = shapely.transform(shape_poly, lambda c: c + (x, y))
                if _too_close(occupied, cand, gap):
                    continue
                x, y = _slide(shape_poly, x, y, occupied, width - w, gap)
                key = (max(y + h, length), y, x)
                if best is None or key < best[0]:
                    best = (key, x, y, rot, mir)
                break
        if best is None:  # nothing free below the top: lay it above everything
            best = ((length + gap + h, length + gap, 0.0), 0.0, length + gap if placed else 0.0, False, False)
        _, x, y, rot, mir = best
        pp = PlacedPiece(d, float(x), float(y), rot, mir)
        placed.append(pp)
        length = max(length, y + d.size[1])
        cut = Polygon(pp.cut_polygon())
        grown.append(np.asarray(cut.buffer(gap, quad_segs=4).exterior.coords))  # for the raster only
        # the exact test is on the cut lines themselves: a buffer's round corners are chords
        # inside the true circle (GEOS rounds their count, up to 4% of the gap short)
        occupied = cut if occupied is None else unary_union([occupied, cut])
        shapely.prepare(occupied)
    return Marker(placed, width, length, gap)


def _too_close(occupied, cand: Polygon, gap: float) -> bool:
    """True when ``cand`` comes nearer than ``gap`` to the pieces laid (``occupied``, their
    prepared union; None before the first), exactly."""
    return occupied is not None and bool(shapely.dwithin(occupied, cand, gap - 1e-6))


def _slide(shape: Polygon, x: float, y: float, occupied, x_max: float, gap: float) -> Tuple[float, float]:
    """Move a free position down, then left, in shrinking steps while it stays free."""
    for axis in (1, 0):
        step = RASTER_MM
        while step >= 0.25:
            nx, ny = (x - step, y) if axis == 0 else (x, y - step)
            if nx < 0 or ny < 0 or nx > x_max:
                step /= 2
                continue
            cand = shapely.transform(shape, lambda c: c + (nx, ny))
            if not _too_close(occupied, cand, gap):
                x, y = nx, ny
            else:
                step /= 2
    return x, y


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
        "(the long edges)." + (f" Nested by {marker.method}." if marker.method else ""),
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
    items += [Text((pad, marker.length + pad + 8 + 12 * i), t, 9.0, "text", "start")
              for i, t in enumerate(_summary(marker))]
    with open(path, "w", encoding="utf-8") as fh:
        fh.write(svg_document(items, marker.width + 2 * pad, marker.length + 2 * pad + 40))


def bottom_left_marker(drawings: List[PieceDrawing], width: float, gap: float, allow_mirror: bool,
                       progress: Optional[ProgressFn] = None, cancel: Optional[CancelFlag] = None) -> Marker:
    """The best of bottom-left fill's three piece orders on a finer grid than paper
    layouts get (fabric costs money, computing little): about a second for 10 pieces,
    15 s for 40."""
    report = progress or no_progress
    markers = []
    for i, order in enumerate(ORDERS):
        check(cancel)
        report(i / len(ORDERS), f"bottom-left fill, pieces by {order}")
        markers.append(nest(drawings, width, gap, allow_mirror, res=2.5, order_by=order))
    best = min(markers, key=lambda m: m.length)
    best.method = "bottom-left fill"
    return best


def _longer_note(sp: Marker, blf: Marker, seconds: float) -> str:
    """Why sparrow's marker was not kept, and whether more time could help."""
    longest = max(p.drawing.size[1] for p in blf.pieces)
    why = ("bottom-left fill already reaches the longest piece" if blf.length <= longest + 1.0
           else "give it more time (--marker-seconds)")
    return (f"marker: sparrow's {sp.length / 10:.1f} cm in {seconds:g} s was longer than bottom-left fill's "
            f"{blf.length / 10:.1f} cm; kept bottom-left fill ({why})")


def best_marker(drawings: List[PieceDrawing], width: float, gap: float, allow_mirror: bool, seconds: float,
                progress: Optional[ProgressFn] = None, cancel: Optional[CancelFlag] = None,
                seed: Optional[int] = 0, workers: Optional[int] = None) -> Tuple[Marker, List[str], dict]:
    """sparrow's marker for ``seconds`` (0: skip it), or bottom-left fill's when sparrow
    fails, fails the check, or comes out longer (it may mirror, sparrow cannot).

    Returns (marker, notes for the user, details: both lengths and which was kept).
    """
    from .marker_sparrow import SparrowFailed, nest_sparrow

    report = progress or no_progress
    blf = bottom_left_marker(drawings, width, gap, allow_mirror, SubProgress(report, 0.0, 0.1), cancel)
    details = {"bottom_left_length_mm": blf.length, "sparrow_length_mm": None, "marker_seconds": seconds}
    if seconds <= 0:
        return blf, [], dict(details, nester="bottom-left fill")
    check(cancel)
    try:
        sp = nest_sparrow(drawings, width, gap, seconds, seed=seed, workers=workers,
                          progress=SubProgress(report, 0.1, 1.0), cancel=cancel)
    except SparrowFailed as exc:
        note = f"marker: {exc}; used bottom-left fill instead"
        return blf, [note], dict(details, nester="bottom-left fill", sparrow_error=str(exc))
    sp.method = f"sparrow ({seconds:g} s)"
    details["sparrow_length_mm"] = sp.length
    if sp.length <= blf.length:
        return sp, [], dict(details, nester="sparrow")
    return blf, [_longer_note(sp, blf, seconds)], dict(details, nester="bottom-left fill")


def export_marker(design: Design, path: str, options: ExportOptions, progress: Optional[ProgressFn] = None,
                  cancel: Optional[CancelFlag] = None) -> ExportResult:
    """Nest the design's cut-line pieces (:func:`best_marker`) and write the marker's PDF
    map and real-size SVG. ``progress`` and ``cancel`` as in engine.progress."""
    report = progress or no_progress
    drawings = piece_drawings(design, options)
    allow_mirror = design.settings.allow_mirror if options.allow_mirror is None else options.allow_mirror
    marker, notes, info = best_marker(drawings, options.fabric_width_mm, options.marker_gap_mm, allow_mirror,
                                      options.marker_seconds, SubProgress(report, 0.0, 0.95), cancel)
    check(cancel)
    report(0.95, "writing the marker")
    stem, ext = os.path.splitext(str(path))
    ext = ext.lower()
    pdf_path, svg_path = (str(path), stem + ".svg") if ext != ".svg" else (stem + ".pdf", str(path))
    write_marker_pdf(marker, pdf_path, options.title or "Marker")
    write_marker_svg(marker, svg_path)
    return ExportResult(
        "marker", [pdf_path, svg_path], pages=1, fabric_length_mm=marker.length, utilisation=marker.utilisation,
        notes=notes,
        details={"placements": [(p.drawing.label, p.x, p.y, p.rotate180, p.mirror) for p in marker.pieces],
                 "width_mm": marker.width, "allow_mirror": allow_mirror, **info},
    )
