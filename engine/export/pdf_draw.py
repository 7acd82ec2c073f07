"""Drawing scene items onto a reportlab canvas through a page mapping.

The mapping takes layout millimetres to PDF points and carries the printer correction
factors: points are transformed here, in Python, so the PDF's path coordinates are the
printed positions (a test can read the test square's size straight from the content
stream), and text is scaled by the same factors about its anchor.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Iterable, Optional, Tuple

import numpy as np
from reportlab.lib.units import mm as MM_PT

from .scene import STYLES, Fill, Item, Line, Text


@dataclass
class PageMap:
    """page_pt = ((layout - origin) * (sx, sy) + offset) * MM_PT, all in mm but the result."""

    origin: Tuple[float, float] = (0.0, 0.0)  # layout point drawn at ``offset``
    offset: Tuple[float, float] = (0.0, 0.0)  # page mm
    sx: float = 1.0
    sy: float = 1.0
    line_scale: Optional[float] = None  # widths times this; None: the mean of sx and sy

    def __call__(self, pts: np.ndarray) -> np.ndarray:
        p = np.asarray(pts, float).reshape(-1, 2)
        out = np.empty_like(p)
        out[:, 0] = ((p[:, 0] - self.origin[0]) * self.sx + self.offset[0]) * MM_PT
        out[:, 1] = ((p[:, 1] - self.origin[1]) * self.sy + self.offset[1]) * MM_PT
        return out


def _path(canvas, pts: np.ndarray, closed: bool):
    p = canvas.beginPath()
    p.moveTo(float(pts[0, 0]), float(pts[0, 1]))
    for x, y in pts[1:]:
        p.lineTo(float(x), float(y))
    if closed:
        p.close()
    return p


def draw_items(canvas, items: Iterable[Item], pm: PageMap) -> None:
    for it in items:
        st = STYLES[it.role]
        if isinstance(it, Line):
            canvas.setStrokeColorRGB(*st.colour)
            canvas.setLineWidth(st.width_mm * MM_PT
                                * (pm.line_scale if pm.line_scale is not None else (pm.sx + pm.sy) / 2))
            canvas.setLineJoin(0)  # mitre: the cut corners print sharp
            if st.dash_mm:
                canvas.setDash([st.dash_mm[0] * MM_PT, st.dash_mm[1] * MM_PT])
            else:
                canvas.setDash([])
            canvas.drawPath(_path(canvas, pm(it.points), it.closed), stroke=1, fill=0)
        elif isinstance(it, Fill):
            canvas.setFillColorRGB(*st.colour)
            canvas.drawPath(_path(canvas, pm(it.points), True), stroke=0, fill=1)
        elif isinstance(it, Text):
            x, y = pm(np.array(it.pos))[0]
            canvas.saveState()
            canvas.setFillColorRGB(*st.colour)
            canvas.translate(float(x), float(y))
            canvas.scale(pm.sx, pm.sy)
            canvas.setFont("Helvetica-Bold" if it.bold else "Helvetica", it.size_mm * MM_PT)
            if it.anchor == "middle":
                canvas.drawCentredString(0, 0, it.text)
            elif it.anchor == "end":
                canvas.drawRightString(0, 0, it.text)
            else:
                canvas.drawString(0, 0, it.text)
            canvas.restoreState()


def clip_rect(canvas, pm: PageMap, x0: float, y0: float, x1: float, y1: float) -> None:
    """Clip what follows to a layout rectangle (call inside saveState/restoreState)."""
    (a, b), (c, d) = pm(np.array([[x0, y0], [x1, y1]]))
    p = canvas.beginPath()
    p.rect(float(a), float(b), float(c - a), float(d - b))
    canvas.clipPath(p, stroke=0, fill=0)


def visible(items: Iterable[Item], x0: float, y0: float, x1: float, y1: float):
    """The items whose extent meets the rectangle (so a page holds only its own)."""
    out = []
    for it in items:
        if isinstance(it, Text):
            x, y = it.pos
            w = 0.6 * it.size_mm * len(it.text)
            if x + w >= x0 and x - w <= x1 and y + it.size_mm >= y0 and y - it.size_mm <= y1:
                out.append(it)
        else:
            p = np.asarray(it.points)
            if p[:, 0].max() >= x0 and p[:, 0].min() <= x1 and p[:, 1].max() >= y0 and p[:, 1].min() <= y1:
                out.append(it)
    return out
