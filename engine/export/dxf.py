"""DXF in the AAMA / ASTM D6673 layer convention, what CAD and cutting systems read.

Layers: 1 cut line (boundary), 4 notches, 7 grainline, 8 internal lines, 14 sewing line,
15 text. A piece carries two sewing lines on layer 14, one per garment, told apart by
linetype (A DASHED, B DOT) and by a "SEW LINE A" / "SEW LINE B" annotation at each. Each
piece is a BLOCK named after its label, placed by an INSERT. R12 by default
(the oldest readers take it; ezdxf writes POLYLINE, LINE, TEXT, BLOCK and INSERT there):
R12 has no units header, so the file says "UNITS = METRIC" (mm) in a text on layer 15 as
AAMA files do; R2000 also sets $INSUNITS = 4 (mm).
"""

from __future__ import annotations

import logging
import re

import ezdxf
from shapely.geometry import LineString, Polygon

from ..model import Design
from .layout import shelf_layout
from .options import ExportOptions, ExportResult
from .pieces import piece_drawings
from .scene import STYLES, Fill, Line, Text

SEW_LINETYPES = {"sew_A": "DASHED", "sew_B": "DOT"}  # each garment's sewing line, on layer 14
LAYER_COLOURS = {"1": 7, "4": 5, "7": 3, "8": 8, "14": 1, "15": 2}  # ACI colours


def block_name(label: str) -> str:
    """A legal DXF block name from a piece label (no <>/\\\":;?*|=` characters)."""
    name = re.sub(r'[<>/\\":;?*|=`,\s]+', "_", label.strip()) or "piece"
    return name[:31] if len(name) > 31 else name


def export_dxf(design: Design, path: str, options: ExportOptions) -> ExportResult:
    drawings = piece_drawings(design, options)
    lay = shelf_layout(drawings, row_width=1500.0)
    doc = ezdxf.new(options.dxf_version, setup=["linetypes"])
    if options.dxf_version != "R12":
        doc.header["$INSUNITS"] = 4  # millimetres
    doc.header["$MEASUREMENT"] = 1  # metric
    for name, colour in LAYER_COLOURS.items():
        if name not in doc.layers:
            doc.layers.add(name, color=colour)
    msp = doc.modelspace()
    used = set()
    names = []
    for placed in lay.pieces:
        d = placed.drawing
        name = block_name(d.label)
        while name in used:  # two pieces with one label: keep both, told apart
            name = name + "_"
        used.add(name)
        names.append(name)
        blk = doc.blocks.new(name)
        cut = Polygon(d.cut)
        for it in d.items:
            layer = STYLES[it.role].layer
            if isinstance(it, Text):
                align = {"middle": "CENTER", "end": "RIGHT"}.get(it.anchor, "LEFT")
                t = blk.add_text(it.text, dxfattribs={"layer": layer, "height": it.size_mm * 0.72})
                t.set_placement(it.pos, align=ezdxf.enums.TextEntityAlignment[align])
            elif isinstance(it, Fill):
                continue  # arrow heads: a cutting system reads layer 7 as the grain line itself
            elif isinstance(it, Line):
                pts = [tuple(map(float, p)) for p in it.points]
                if layer == "4":
                    # AAMA notch: a line from the boundary into the piece, not across it
                    inside = LineString(pts).intersection(cut)
                    if not inside.is_empty and inside.geom_type == "LineString":
                        pts = [tuple(map(float, c)) for c in inside.coords]
                attribs = {"layer": layer}
                if it.role in SEW_LINETYPES:
                    attribs["linetype"] = SEW_LINETYPES[it.role]
                    lowest = min(pts, key=lambda q: (q[1], q[0]))
                    blk.add_text(f"SEW LINE {it.role[-1]}", dxfattribs={"layer": "15", "height": 2.5}).set_placement(
                        (lowest[0] + 2.0, lowest[1] + 2.0))
                if len(pts) == 2 and not it.closed:
                    blk.add_line(pts[0], pts[1], dxfattribs=attribs)
                else:
                    blk.add_polyline2d(pts, close=it.closed, dxfattribs=attribs)
        # the piece's name as an AAMA annotation, and its cut instruction
        blk.add_text(f"PIECE NAME: {d.label}",
                     dxfattribs={"layer": "15", "height": 3.0}).set_placement((2.0, -6.0))
        blk.add_text(f"CUT: {' / '.join(d.instruction)}",
                     dxfattribs={"layer": "15", "height": 3.0}).set_placement((2.0, -11.0))
        msp.add_blockref(name, (placed.x, placed.y))
    msp.add_text("UNITS = METRIC (mm)",
                 dxfattribs={"layer": "15", "height": 5.0}).set_placement((0.0, lay.height + 20.0))
    # ezdxf warns that R12 cannot hold $INSUNITS; the file says its units in text instead
    log = logging.getLogger("ezdxf")
    level = log.level
    log.setLevel(logging.ERROR)
    try:
        doc.saveas(path)
    finally:
        log.setLevel(level)
    return ExportResult("dxf", [str(path)], pages=1, page_size_mm=(lay.width, lay.height),
                        details={"blocks": names, "version": options.dxf_version},
                        notes=([] if options.dxf_version != "R12"
                               else ["R12: units given as 'UNITS = METRIC (mm)' text; R12 has no $INSUNITS."]))
