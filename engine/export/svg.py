"""SVG at real size: width and height in mm with a viewBox in mm, so any viewer or
cutting plotter reads 1 user unit = 1 mm (an SVG without units prints at 75% or 133%)."""

from __future__ import annotations

from typing import List, Tuple
from xml.sax.saxutils import escape

import numpy as np

from ..model import Design
from .layout import Layout, shelf_layout
from .options import ExportOptions, ExportResult
from .pieces import piece_drawings
from .scene import STYLES, Fill, Item, Text

MARGIN = 10.0


def _hex(rgb) -> str:
    return "#%02x%02x%02x" % tuple(int(round(255 * v)) for v in rgb)


def svg_document(items: List[Item], width: float, height: float, groups: List[Tuple[str, List[Item]]] = ()) -> str:
    """Items in mm, y up, drawn on a ``width`` x ``height`` mm canvas (SVG is y down, so
    y is flipped here). ``groups`` are (id, items) written as named <g> (one per piece)."""

    def xy(p):
        return f"{p[0]:.3f},{height - p[1]:.3f}"

    def one(it: Item) -> str:
        st = STYLES[it.role]
        if isinstance(it, Text):
            anchor = {"middle": "middle", "end": "end"}.get(it.anchor, "start")
            weight = ' font-weight="bold"' if it.bold else ""
            return (f'<text x="{it.pos[0]:.3f}" y="{height - it.pos[1]:.3f}" '
                    'font-family="Helvetica, Arial, sans-serif" '
                    f'font-size="{it.size_mm:.2f}" text-anchor="{anchor}" fill="{_hex(st.colour)}"{weight}>'
                    f'{escape(it.text)}</text>')
        pts = " ".join(xy(p) for p in np.asarray(it.points))
        if isinstance(it, Fill):
            return f'<polygon points="{pts}" fill="{_hex(st.colour)}" stroke="none"/>'
        dash = f' stroke-dasharray="{st.dash_mm[0]},{st.dash_mm[1]}"' if st.dash_mm else ""
        tag = "polygon" if it.closed else "polyline"
        return (f'<{tag} class="{it.role}" points="{pts}" fill="none" stroke="{_hex(st.colour)}" '
                f'stroke-width="{st.width_mm}" stroke-linejoin="miter"{dash}/>')

    out = [
        '<?xml version="1.0" encoding="UTF-8"?>',
        f'<svg xmlns="http://www.w3.org/2000/svg" width="{width:.3f}mm" height="{height:.3f}mm" '
        f'viewBox="0 0 {width:.3f} {height:.3f}">',
        "<title>reconfig pattern, 1 unit = 1 mm, print at 100%</title>",
    ]
    for gid, gitems in groups:
        out.append(f'<g id="{escape(gid)}">')
        out += [one(i) for i in gitems]
        out.append("</g>")
    out += [one(i) for i in items]
    out.append("</svg>")
    return "\n".join(out) + "\n"


def layout_svg(lay: Layout, extra: List[Item] = (), pad: float = MARGIN) -> str:
    from .scene import transform, translation

    shift = translation(pad, pad)
    groups = [(f"piece-{p.drawing.label}", transform(p.items(), shift)) for p in lay.pieces]
    return svg_document(transform(list(extra), shift), lay.width + 2 * pad, lay.height + 2 * pad, groups)


def export_svg(design: Design, path: str, options: ExportOptions) -> ExportResult:
    from .furniture import SQUARE_BOX, legend, scale_check

    drawings = piece_drawings(design, options)
    lay = shelf_layout(drawings, row_width=1500.0)
    # the scale check and legend beside the pieces: the file is printed at real size too
    x = lay.width + 20.0
    extra = (scale_check(x, 0.0, ["scale check"])
             + legend(x, SQUARE_BOX[1] + 4.0, design.garment_a.name, design.garment_b.name))
    lay.width = max(lay.width, x + 110.0)
    lay.height = max(lay.height, SQUARE_BOX[1] + 45.0)
    text = layout_svg(lay, extra)
    with open(path, "w", encoding="utf-8") as fh:
        fh.write(text)
    return ExportResult("svg", [str(path)], pages=1,
                        page_size_mm=(lay.width + 2 * MARGIN, lay.height + 2 * MARGIN))
