"""The assembly sheets: for each garment, a picture of it front and back with the panel
labels (when a reconstruction is given) and the seam list in the tailor's terms: "sew 3
edge b to 5 edge d", with the seam lengths and the easing a tailor must do (seams whose
two sides differ by more than 3% and 1 cm are flagged, with the reason). Seam ends are
the named junctions ("A-J3") where the seam meets another or a hem.
"""

from __future__ import annotations

import re
from typing import List, Optional, Tuple

import numpy as np
from reportlab.lib.units import mm as MM_PT
from reportlab.lib.utils import ImageReader, simpleSplit
from reportlab.pdfgen.canvas import Canvas

from ..errors import ReconfigError
from ..model import Design, SeamStretch
from ..geometry.polyline import points_at, project
from ..assembly.sewing.lines import line_of
from ..assembly.sewing.meet import MEET_TOLERANCE
from ..assembly.sewing.seams import within_ease
from .edges import edge_letter, edge_lengths, edges_of_stretch
from .options import ExportOptions, ExportResult, Reconstruction
from .render import render_garment
from .scene import COLOUR_A, COLOUR_B

PAGE = (210.0, 297.0)
M = 15.0


def _natural(label: str):
    return [int(t) if t.isdigit() else t for t in re.split(r"(\d+)", label)]


def stretch_text(design: Design, st: SeamStretch, garment: str = "A") -> str:
    """'3 edge b', '3 edges b-c', or '7 edge a (from 0.0 to 34.0 cm along it)' for part
    of an edge: the panel edges the garment's sewing line runs beside along the stretch
    (measured on the panel's edge from its first corner)."""
    panel = next(p for p in design.panels if p.id == st.panel)
    poly = np.asarray(panel.corners, float)
    pts = np.asarray(line_of(design.assembly.get(garment), panel).points, float)
    start, end = (float(x) for x in project(points_at(pts, [st.start, st.end]), poly)[0])
    edges = edges_of_stretch(poly, start, end, tol=0.002)
    lens = edge_lengths(poly)
    if len(edges) == 1:
        i = edges[0]
        e0 = float(lens[:i].sum())
        a, b = (start - e0) % lens.sum(), (end - e0) % lens.sum()
        b = lens[i] if b < 1e-6 or b > lens[i] + 0.002 else min(b, lens[i])
        a = 0.0 if a > lens[i] + 0.002 else a
        if a < 0.01 and b > lens[i] - 0.01:
            return f"{panel.label} edge {edge_letter(i)}"
        return f"{panel.label} edge {edge_letter(i)} (from {a * 100:.1f} to {b * 100:.1f} cm along it)"
    letters = [edge_letter(i) for i in edges]
    return f"{panel.label} edges {letters[0]}-{letters[-1]}" if len(letters) > 1 else f"{panel.label}"


def _flag_reason(design: Design, s, garment: str) -> str:
    lab = {p.id: p.label for p in design.panels}
    longer, shorter = (s.first, s.second) if s.length_first >= s.length_second else (s.second, s.first)
    extra = abs(s.length_first - s.length_second) * 100
    why = (f"the fabric stops up to {s.gap * 100:.1f} cm short of garment {garment}'s seam line"
           if s.gap > 0.005 else "the two regions' edges differ in length")
    return f"{lab[longer.panel]} is {extra:.1f} cm longer, ease it into {lab[shorter.panel]} ({why})"


def seam_rows(design: Design, garment: str, flag: float) -> List[Tuple[str, str, str, bool]]:
    """(label, instruction, lengths text, flagged) per seam, in label order. A seam is
    flagged when its sides differ by more than ``flag`` and by more than 1 cm: less is
    eased in as a tailor always does."""
    plan = design.assembly.get(garment)
    if plan is None:
        return []
    rows = []
    for s in sorted(plan.seams, key=lambda s: _natural(s.label)):
        ends = f" from {s.ends[0]} to {s.ends[1]}" if all(s.ends) else ""
        text = (f"sew {stretch_text(design, s.first, garment)} to {stretch_text(design, s.second, garment)}{ends}, "
                f"matching notches {s.label}")
        mm = f"{s.length_first * 100:.1f} / {s.length_second * 100:.1f} cm"
        flagged = not within_ease(s.length_first, s.length_second, flag)
        if flagged:
            mm += f"  EASE {s.mismatch * 100:.1f}%: {_flag_reason(design, s, garment)}"
        else:
            mm += f"  ({s.mismatch * 100:.1f}%)"
        if s.meet_3d is not None and s.meet_3d > MEET_TOLERANCE:
            flagged = True
            mm += f"; sides {s.meet_3d * 1000:.0f} mm apart on the garment"
            if s.gap > 0.005:
                mm += f" (the fabric stops {s.gap * 1000:.0f} mm short of the seam line: stretch it to meet)"
        rows.append((s.label, text, mm, flagged))
    return rows


def _reconstruction(design: Design, options: ExportOptions, garment: str) -> Tuple[Optional[Reconstruction], str]:
    """(reconstruction, caption): the one given, else the target garment coloured by
    panel region when the design holds its segments, else none."""
    src = options.reconstruction
    if src is not None:
        r = src(garment) if callable(src) else src.get(garment)
        if r is not None:
            return (r if isinstance(r, Reconstruction) else Reconstruction(*r)), "reconstructed garment"
    from .target_picture import target_reconstruction

    r = target_reconstruction(design, garment)
    return r, "target shape, coloured by the panel sewn there"


def _garment_page(c: Canvas, design: Design, garment: str, options: ExportOptions) -> str:
    """Draw garment ``garment``'s sheet; returns the picture's note for the export's notes
    ("" when none: see target_picture)."""
    W, H = PAGE
    colour = COLOUR_A if garment == "A" else COLOUR_B
    name = (design.garment_a if garment == "A" else design.garment_b).name or f"garment {garment}"
    c.setPageSize((W * MM_PT, H * MM_PT))
    c.setFillColorRGB(*colour)
    c.setFont("Helvetica-Bold", 16)
    c.drawString(M * MM_PT, (H - M - 6) * MM_PT, f"Garment {garment}: {name} - assembly")
    c.setFillColorRGB(0, 0, 0)
    c.setFont("Helvetica", 9)
    c.drawString(M * MM_PT, (H - M - 12) * MM_PT,
                 f"Sew right sides together on garment {garment}'s sewing line "
                 f"({'dashed' if garment == 'A' else 'dotted'}), "
                 f"matching the {garment} notches of each seam.")
    mirrored = [p.label for p in design.panels if (p.placement_a if garment == "A" else p.placement_b).mirror]
    y = H - M - 17
    if mirrored:
        c.drawString(M * MM_PT, y * MM_PT, f"Face down in this garment (mirrored): {', '.join(mirrored)}.")
        y -= 5
    rec, caption = _reconstruction(design, options, garment)
    if rec is not None:
        labels = {p.id: p.label for p in design.panels}
        img = render_garment(rec.vertices, rec.faces, rec.face_panel, labels, size=(520, 560))
        iw = W - 2 * M
        ih = iw * img.height / img.width
        c.drawImage(ImageReader(img), M * MM_PT, (y - ih - 2) * MM_PT, iw * MM_PT, ih * MM_PT)
        c.setFont("Helvetica-Oblique", 8)
        c.drawCentredString(W / 2 * MM_PT, (y - ih - 4) * MM_PT, f"({caption}; labels are the piece names)")
        y -= ih + 10
    else:
        c.setFont("Helvetica-Oblique", 9)
        c.drawString(M * MM_PT, (y - 2) * MM_PT, "(no reconstruction given: seam list only)")
        y -= 9
    rows = seam_rows(design, garment, options.ease_flag)
    c.setFont("Helvetica-Bold", 10)
    c.drawString(M * MM_PT, y * MM_PT,
                 f"Seams ({len(rows)}); edges are lettered a, b, c... from each piece's corner 0, counter-clockwise")
    y -= 6
    for label, text, lengths, flagged in rows:
        if y < M + 8:
            c.showPage()
            c.setPageSize((W * MM_PT, H * MM_PT))
            y = H - M - 6
            c.setFont("Helvetica-Bold", 10)
            c.drawString(M * MM_PT, y * MM_PT, f"Garment {garment}: {name} - seams, continued")
            y -= 7
        c.setFillColorRGB(*colour)
        c.setFont("Helvetica-Bold", 9)
        c.drawString(M * MM_PT, y * MM_PT, label)
        c.setFillColorRGB(0, 0, 0)
        c.setFont("Helvetica", 9)
        c.drawString((M + 12) * MM_PT, y * MM_PT, text)
        c.setFillColorRGB(*((0.8, 0, 0) if flagged else (0.3, 0.3, 0.3)))
        font = "Helvetica-Bold" if flagged else "Helvetica"
        c.setFont(font, 8.5)
        wrapped = simpleSplit(lengths, font, 8.5, (W - 2 * M - 12) * MM_PT)
        for k, part in enumerate(wrapped):
            c.drawString((M + 12) * MM_PT, (y - 4 - 3.6 * k) * MM_PT, part)
        c.setFillColorRGB(0, 0, 0)
        y -= 10 + 3.6 * (len(wrapped) - 1)
    c.showPage()
    return rec.note if rec is not None else ""


def _bill_page(c: Canvas, design: Design) -> int:
    """The connectors' bill of materials and where each one goes; returns the count of
    connectors listed (0: none, no page drawn)."""
    from ..assembly.reconfiguration.plan import reconfiguration_plan
    from .bill import connector_rows, draw_buy_list, draw_heading, summary

    if not all(g in design.assembly for g in ("A", "B")):
        return 0
    plan = reconfiguration_plan(design)
    W, H = PAGE
    c.setPageSize((W * MM_PT, H * MM_PT))
    c.setFont("Helvetica-Bold", 16)
    c.drawString(M * MM_PT, (H - M - 6) * MM_PT, "Connectors - bill of materials")
    c.setFont("Helvetica", 9)
    c.drawString(M * MM_PT, (H - M - 12) * MM_PT, summary(plan) + ".")
    y = draw_heading(c, "Buy", M, H - M - 22)
    y = draw_buy_list(c, plan, M + 4, W - M, y)
    y = draw_heading(c, "Where they go (halves at equal length from the seam's first notch on both pieces)", M, y)
    for row in connector_rows(design, plan):
        if y < M + 6:
            c.showPage()
            c.setPageSize((W * MM_PT, H * MM_PT))
            y = H - M - 6
        c.setFillColorRGB(*(COLOUR_A if row.startswith("A") else COLOUR_B))
        c.setFont("Helvetica", 8.5)
        for k, part in enumerate(simpleSplit(row, "Helvetica", 8.5, (W - 2 * M - 4) * MM_PT)):
            c.drawString((M + 4) * MM_PT, (y - 3.6 * k) * MM_PT, part)
            y -= 3.6 if k else 0
        y -= 5
    c.setFillColorRGB(0, 0, 0)
    c.showPage()
    return len(plan.connectors)


def export_assembly(design: Design, path: str, options: ExportOptions) -> ExportResult:
    if not design.assembly:
        raise ReconfigError("the design has no assembly plans yet: compute them before exporting assembly sheets.")
    c = Canvas(str(path), pageCompression=0)
    garments = [g for g in ("A", "B") if g in design.assembly]
    notes = [note for note in (_garment_page(c, design, g, options) for g in garments) if note]
    connectors = _bill_page(c, design)
    pages = c.getPageNumber() - 1
    c.save()
    flagged = {g: [r[0] for r in seam_rows(design, g, options.ease_flag) if r[3]] for g in garments}
    return ExportResult("assembly", [str(path)], pages=pages, page_size_mm=PAGE, notes=notes,
                        details={"flagged": flagged, "connectors": connectors})
