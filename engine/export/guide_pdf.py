"""``reconfig export --format guide``: how the wearer turns garment A into garment B and
back, step by step (engine.assembly.reconfiguration.steps).

Page 1: what the design needs (bill of materials) and which seams stay sewn. Then one
block per step, two to a page: what to do ("open the 35 cm separating zipper of seam A5,
between pieces 7 and 1") and a picture of the garment (A while taking A apart, B while
putting B together) with the panels coloured and the connector to open (red, crossed) or
close (green, dotted) marked on it, a ring at the end to start from. The picture is the
target garment coloured by panel (on its file's full mesh when the method worked on a
remeshed copy, see target_picture), the connector put back on it through its panel's
placement; a design without its garments' regions gets the pieces laid flat instead.
"""

from __future__ import annotations

from typing import Dict, List, Tuple

import numpy as np
from PIL import Image, ImageDraw
from reportlab.lib.units import mm as MM_PT
from reportlab.lib.utils import ImageReader, simpleSplit
from reportlab.pdfgen.canvas import Canvas

from ..errors import ReconfigError
from ..model import Design
from ..assembly.reconfiguration.connectors import HOOK, SNAP_TAPE, ZIPPER, Connector
from ..assembly.reconfiguration.on_garment import half_on_garment, half_on_panel
from ..assembly.reconfiguration.plan import ReconfigurationPlan, reconfiguration_plan
from ..assembly.reconfiguration.steps import OPEN, Step
from .bill import draw_buy_list, draw_heading, summary
from .options import ExportOptions, ExportResult
from .render import _font, garment_span, panel_colour, render_garment, to_pixels
from .scene import COLOUR_A, COLOUR_B

PAGE = (210.0, 297.0)
M = 15.0
VIEW = (400, 430)  # pixels of one view (front or back) of a step's picture
OPEN_RGB = (200, 0, 0)
CLOSE_RGB = (0, 130, 60)
MARK_PX = 7


def _mark(draw: ImageDraw.ImageDraw, px: np.ndarray, action: str) -> None:
    colour = OPEN_RGB if action == OPEN else CLOSE_RGB
    draw.line([tuple(p) for p in px], fill=colour, width=MARK_PX)
    if action == OPEN:  # crosses along it: cut open here
        for p in px[::8]:
            r = MARK_PX
            draw.line([(p[0] - r, p[1] - r), (p[0] + r, p[1] + r)], fill=(255, 255, 255), width=2)
            draw.line([(p[0] - r, p[1] + r), (p[0] + r, p[1] - r)], fill=(255, 255, 255), width=2)
    else:
        for p in px[::6]:
            draw.ellipse([p[0] - 3, p[1] - 3, p[0] + 3, p[1] + 3], fill=(255, 255, 255))
    s = px[0]
    draw.ellipse([s[0] - 12, s[1] - 12, s[0] + 12, s[1] + 12], outline=colour, width=4)


class Pictures:
    """One base picture per garment (rendered once), marked per step."""

    def __init__(self, design: Design):
        from .target_picture import target_reconstruction

        self.design = design
        self.labels = {p.id: p.label for p in design.panels}
        self.colours = {p.id: panel_colour(i) for i, p in enumerate(sorted(design.panels, key=lambda p: p.id))}
        self.base: Dict[str, Image.Image] = {}
        self.rec = {g: target_reconstruction(design, g) for g in ("A", "B")}

    def _base(self, garment: str) -> Image.Image:
        if garment not in self.base:
            rec = self.rec[garment]
            if rec is not None:
                self.base[garment] = render_garment(rec.vertices, rec.faces, rec.face_panel, self.labels, VIEW,
                                                    self.colours)
            else:
                self.base[garment] = self._flat(garment)
        return self.base[garment]

    def _flat_layout(self) -> Tuple[Dict[int, np.ndarray], float, Tuple[int, int]]:
        """Pieces in a row (wrapping), panel coordinates -> pixels: offsets per panel, scale, size."""
        w = 2 * VIEW[0]
        gap = 0.04
        x = y = row_h = 0.0
        offs = {}
        for p in self.design.panels:
            c = np.asarray(p.corners, float)
            lo, hi = c.min(axis=0), c.max(axis=0)
            if x > 0 and x + (hi - lo)[0] > 2.4:  # rows of at most 2.4 m
                x, y, row_h = 0.0, y + row_h + gap, 0.0
            offs[p.id] = np.array([x, y]) - lo
            x += (hi - lo)[0] + gap
            row_h = max(row_h, (hi - lo)[1])
        total = np.array([max(o[0] + np.asarray(p.corners)[:, 0].max() for p, o in
                              ((p, offs[p.id]) for p in self.design.panels)), y + row_h])
        k = min((w - 40) / total[0], (VIEW[1] - 40) / total[1])
        return offs, k, (w, VIEW[1] + 40)

    def _to_px(self, pid: int, pts: np.ndarray) -> np.ndarray:
        offs, k, size = self._flat_layout()
        q = (np.asarray(pts, float) + offs[pid]) * k
        return np.column_stack([q[:, 0] + 20, size[1] - 20 - q[:, 1]])

    def _flat(self, garment: str) -> Image.Image:
        _, _, size = self._flat_layout()
        img = Image.new("RGB", size, "white")
        d = ImageDraw.Draw(img)
        font = _font(18)
        for p in self.design.panels:
            px = self._to_px(p.id, p.corners)
            d.polygon([tuple(q) for q in px], fill=self.colours[p.id], outline=(60, 60, 60))
            c = px.mean(axis=0)
            d.text((c[0], c[1]), p.label, fill="black", font=font, anchor="mm")
        d.text((10, 10), f"pieces laid flat (garment {garment}'s shape is not in this design)", fill="black",
               font=_font(14))
        return img

    def marked(self, step: Step, conn: Connector) -> Image.Image:
        garment = conn.garment
        img = self._base(garment).copy()
        d = ImageDraw.Draw(img)
        rec = self.rec[garment]
        for k in (0, 1):
            pts3 = half_on_garment(self.design, conn, k) if rec is not None else None
            if pts3 is None:
                _mark(d, self._to_px(conn.halves[k].panel, half_on_panel(self.design, conn, k)), step.action)
                continue
            span = garment_span(rec.vertices)
            # drawn in the view that faces it: front when it lies in front of the middle
            back = float(pts3[:, 2].mean()) < float(np.asarray(rec.vertices)[:, 2].mean())
            px = to_pixels(pts3, back, VIEW, span) + np.array([VIEW[0] if back else 0, 40])
            _mark(d, px, step.action)
        return img


def step_text(design: Design, step: Step, conn: Connector, n: int, total: int) -> str:
    lab = {p.id: p.label for p in design.panels}
    a, b = (lab[h.panel] for h in conn.halves)
    what = {ZIPPER: f"the {conn.stock * 100:.0f} cm separating zipper", HOOK: "the hook and eye",
            SNAP_TAPE: f"the snap tape ({conn.count} snaps)"}.get(conn.type, f"the {conn.count} {conn.type}")
    if step.action == OPEN:
        how = f"open {what} of seam {conn.seam} between pieces {a} and {b} ({conn.length * 100:.0f} cm)"
    else:
        start = " from the ring (bottom stop: pin into box)" if conn.type == ZIPPER else " from the ring"
        how = f"close {what} of seam {conn.seam}: piece {a} ({conn.halves[0].part}) to piece {b} " \
              f"({conn.halves[1].part}), {conn.length * 100:.0f} cm{start}"
    return f"Step {n} of {total}: {how}."


def _cover(c: Canvas, design: Design, plan: ReconfigurationPlan, title: str) -> None:
    W, H = PAGE
    c.setPageSize((W * MM_PT, H * MM_PT))
    c.setFont("Helvetica-Bold", 16)
    c.drawString(M * MM_PT, (H - M - 6) * MM_PT, title)
    c.setFont("Helvetica", 9)
    y = H - M - 14
    for text in (summary(plan) + ".",
                 "Red, crossed: open this connector. Green, dotted: close it. The ring marks where to start."):
        c.drawString(M * MM_PT, y * MM_PT, text)
        y -= 5
    y = draw_heading(c, "Bill of materials", M, y - 4)
    y = draw_buy_list(c, plan, M + 4, W - M, y)
    y = draw_heading(c, "Sewn once, worn in both garments (never opened)", M, y)
    c.setFont("Helvetica", 9)
    perm = [f"{cl.label} (= {cl.partner})" if cl.kind == "permanent" else
            f"{cl.label} (= {cl.partner}, {cl.permanent_length * 100:.0f} of {cl.length * 100:.0f} cm)"
            for (g, _), cl in plan.classes.seams.items() if g == "A" and cl.kind in ("permanent", "partial")]
    for line in simpleSplit(", ".join(perm) or "none: every seam switches", "Helvetica", 9, (W - 2 * M) * MM_PT):
        c.drawString((M + 4) * MM_PT, y * MM_PT, line)
        y -= 5
    c.showPage()


def _steps(c: Canvas, design: Design, plan: ReconfigurationPlan, pics: Pictures, todo: List[Step],
           source: str, target: str) -> None:
    W, H = PAGE
    by_seam = {(x.garment, x.seam): x for x in plan.connectors}
    names = {"A": design.garment_a.name or "garment A", "B": design.garment_b.name or "garment B"}
    slot_h = (H - 2 * M - 10) / 2
    for i, step in enumerate(todo):
        if i % 2 == 0:
            if i:
                c.showPage()
            c.setPageSize((W * MM_PT, H * MM_PT))
            c.setFillColorRGB(*(COLOUR_A if source == "A" else COLOUR_B))
            c.setFont("Helvetica-Bold", 13)
            c.drawString(M * MM_PT, (H - M - 5) * MM_PT,
                         f"From {source} ({names[source]}) to {target} ({names[target]})")
            c.setFillColorRGB(0, 0, 0)
        top = H - M - 12 - (i % 2) * slot_h
        conn = by_seam[(step.garment, step.seam)]
        c.setFont("Helvetica-Bold", 9.5)
        lines = simpleSplit(step_text(design, step, conn, i + 1, len(todo)), "Helvetica-Bold", 9.5, (W - 2 * M) * MM_PT)
        for k, line in enumerate(lines):
            c.drawString(M * MM_PT, (top - 4 * k) * MM_PT, line)
        img = pics.marked(step, conn)
        iw = W - 2 * M
        ih = min(iw * img.height / img.width, slot_h - 8 - 4 * len(lines))
        iw = ih * img.width / img.height
        c.drawImage(ImageReader(img), (W - iw) / 2 * MM_PT, (top - 4 * len(lines) - ih) * MM_PT, iw * MM_PT, ih * MM_PT)
        c.setFont("Helvetica-Oblique", 7.5)
        c.drawCentredString(W / 2 * MM_PT, (top - 4 * len(lines) - ih - 3) * MM_PT,
                            f"garment {conn.garment} ({names[conn.garment]}), coloured by piece")
    if todo:
        c.showPage()


def export_guide(design: Design, path: str, options: ExportOptions) -> ExportResult:
    if not all(g in design.assembly for g in ("A", "B")):
        raise ReconfigError("the design has no assembly plans for both garments: fit the panels before "
                            "writing the reconfiguration guide.")
    plan = reconfiguration_plan(design)
    pics = Pictures(design)
    c = Canvas(str(path), pageCompression=1)
    title = options.title or f"Reconfiguration guide: {design.garment_a.name or 'A'} <-> {design.garment_b.name or 'B'}"
    c.setTitle(title)
    _cover(c, design, plan, title)
    _steps(c, design, plan, pics, plan.a_to_b, "A", "B")
    _steps(c, design, plan, pics, plan.b_to_a, "B", "A")
    pages = c.getPageNumber() - 1
    c.save()
    notes = [rec.note for rec in pics.rec.values() if rec is not None and rec.note]
    return ExportResult("guide", [str(path)], pages=pages, page_size_mm=PAGE, notes=notes,
                        details={"steps_a_to_b": len(plan.a_to_b), "steps_b_to_a": len(plan.b_to_a),
                                 "connectors": len(plan.connectors)})
