"""What a printed page carries besides the pieces: the scale check (10 cm and 4 in
squares), the page's name, alignment triangles, glue strips and trim lines; in layout
millimetres, as scene items."""

from __future__ import annotations

from typing import List, Tuple

import numpy as np

from .scene import Fill, Item, Line, Text, text_width_mm

INCH = 25.4
SQUARE_BOX = (106.0, 124.0)  # (w, h) of the scale-check block with its text


def _square(x: float, y: float, side: float, role: str = "test") -> Line:
    return Line(np.array([[x, y], [x + side, y], [x + side, y + side], [x, y + side]]), role, closed=True)


def scale_check(x: float, y: float, lines: List[str]) -> List[Item]:
    """The block's lower-left at (x, y): a 4 in square with a 10 cm square inside (they
    differ by 1.6 mm, so a wrong scale shows as lines crossing), and the page's text."""
    s4, s10 = 4 * INCH, 100.0
    ox, oy = x + 2.0, y + 2.0
    inner = (s4 - s10) / 2
    items: List[Item] = [
        _square(ox, oy, s4),
        _square(ox + inner, oy + inner, s10),
        Text((ox + s4 / 2, oy + inner + s10 / 2 + 4), "10 cm", 7.0, "text", "middle", bold=True),
        Text((ox + s4 / 2, oy + inner + s10 / 2 - 6), "inner square", 3.5, "text", "middle"),
        Text((ox + s4 / 2, oy + s4 - 4.5), "4 in (outer square)", 3.5, "text", "middle"),
        Text((ox + s4 / 2, oy + inner + 4), "print at 100% / actual size,", 3.5, "text", "middle"),
        Text((ox + s4 / 2, oy + inner + 0.5 + 0.5), "no fit to page", 3.5, "text", "middle"),
    ]
    ty = oy + s4 + 4.5
    for t in reversed(lines):
        items.append(Text((ox, ty), t, 4.5, "text", "start", bold=(t is lines[0])))
        ty += 6.0
    return items


def page_name(x: float, y: float, lines: List[str]) -> List[Item]:
    """The page's name without a scale check (lower-left at (x, y)): for a page whose
    scale check is on a page of its own."""
    return [Text((x + 2.0, y + 3.0 + 6.0 * (len(lines) - 1 - i)), t, 4.5, "text", "start", bold=(i == 0))
            for i, t in enumerate(lines)]


def free_spot(region, items: List[Item], keep_out, size: Tuple[float, float], res: float = 2.0,
              solid=()) -> Tuple[float, float]:
    """Lower-left of a ``size`` box inside ``region`` (shapely box) that crosses the least
    ink of ``items`` (no ink at all when the page has room), never the ``keep_out`` boxes;
    lower-left spots win ties. See :func:`free_spot_ink`."""
    x, y, _ = free_spot_ink(region, items, keep_out, size, res, solid)
    return x, y


def free_spot_ink(region, items: List[Item], keep_out, size: Tuple[float, float], res: float = 2.0,
                  solid=()) -> Tuple[float, float, int]:
    """(x, y, ink pixels under the box) of the best ``size`` box inside ``region``: least
    ink of ``items`` first, then least of the ``solid`` polygons (the pieces' paper: a box
    off the pieces reads as page furniture, one inside a piece only when nothing else
    fits), then nearest the lower-left corner; never on the ``keep_out`` boxes. Ink is
    rasterised at ``res`` mm and summed with a summed-area table; ink 0 means the box
    touches no line, fill or text."""
    from PIL import Image, ImageDraw

    x0, y0, x1, y1 = region.bounds
    nx, ny = int((x1 - x0) / res) + 1, int((y1 - y0) / res) + 1

    def px(p):
        p = np.asarray(p, float).reshape(-1, 2)
        return [((x - x0) / res, (y1 - y) / res) for x, y in p]

    img = Image.new("L", (nx, ny), 0)
    dr = ImageDraw.Draw(img)
    for it in items:
        if isinstance(it, Text):
            w = text_width_mm(it.text, it.size_mm) * (1.1 if it.bold else 1.0)
            a = it.pos[0] - (w / 2 if it.anchor == "middle" else w if it.anchor == "end" else 0)
            dr.rectangle(px([[a - 1, it.pos[1] + it.size_mm + 1], [a + w + 1, it.pos[1] - 1.5]]), fill=1)
        elif isinstance(it, Fill):
            dr.polygon(px(it.points), fill=1)
        else:
            pts = px(it.points)
            if it.closed:
                pts = pts + pts[:1]
            # about 3 mm either side of the line: furniture keeps a visible gap from the pattern
            dr.line(pts, fill=1, width=int(2 * np.ceil(3.0 / res) + 1))
    ink = np.asarray(img, dtype=np.int64)
    paper = Image.new("L", (nx, ny), 0)
    dp = ImageDraw.Draw(paper)
    for poly in solid:
        dp.polygon(px(poly), fill=1)
    inside = np.asarray(paper, dtype=np.int64)
    blocked = np.zeros_like(ink)
    for g in keep_out:  # strips the page's neighbours glue on: never there
        bx0, by0, bx1, by1 = g.bounds
        blocked[max(int((y1 - by1) / res), 0):int((y1 - by0) / res) + 1,
                max(int((bx0 - x0) / res), 0):int((bx1 - x0) / res) + 1] = 1
    bw, bh = int(np.ceil(size[0] / res)), int(np.ceil(size[1] / res))
    if bw >= nx or bh >= ny:
        return float(x0), float(y0), int(ink.sum()) + 1

    def window_sums(a):
        # box with top-left pixel (i, j) covers rows i..i+bh-1, cols j..j+bw-1
        sat = np.zeros((ny + 1, nx + 1), dtype=np.int64)
        sat[1:, 1:] = a.cumsum(0).cumsum(1)
        return sat[bh:, bw:] - sat[:-bh, bw:] - sat[bh:, :-bw] + sat[:-bh, :-bw]

    tot, under_paper, bad = window_sums(ink), window_sums(inside), window_sums(blocked)
    i_idx, j_idx = np.indices(tot.shape)
    corner = (tot.shape[0] - 1 - i_idx) + j_idx  # < 10**4 on any paper at 2 mm
    score = ((bad > 0) * 10 ** 15 + tot * 10 ** 9 + under_paper * 10 ** 4 + corner)
    i, j = np.unravel_index(int(np.argmin(score)), tot.shape)
    left = int(tot[i, j]) + (10 ** 6 if bad[i, j] else 0)
    return float(x0 + j * res), float(y1 - (i + bh) * res), left


def alignment_triangle(kind: str, at: float, mid: float, number: int) -> List[Item]:
    """A 1 cm x 0.5 cm triangle at mid-join, base on the join line, pointing into the
    shared strip, so the triangles of the two pages lie exactly on top of each other."""
    if kind == "v":
        tri = np.array([[at, mid - 5.0], [at + 5.0, mid], [at, mid + 5.0]])
        label = Text((at + 5.0, mid + 7.0), str(number), 5.0, "text", "middle", bold=True)
    else:
        tri = np.array([[mid - 5.0, at], [mid, at - 5.0], [mid + 5.0, at]])
        label = Text((mid + 9.0, at - 5.0), str(number), 5.0, "text", "middle", bold=True)
    return [Fill(tri, "mark"), label]


def glue_strip(kind: str, at: float, lo: float, hi: float, overlap: float, other: int) -> List[Item]:
    """The shaded strip on the first page where the next page is glued on top."""
    if kind == "v":
        pts = np.array([[at, lo], [at + overlap, lo], [at + overlap, hi], [at, hi]])
        t = Text((at + overlap / 2, lo + 0.3 * (hi - lo)), f"glue p{other}", 2.5, "mark", "middle")
    else:
        pts = np.array([[lo, at - overlap], [hi, at - overlap], [hi, at], [lo, at]])
        t = Text((lo + 0.3 * (hi - lo), at - overlap / 2 - 1), f"glue page {other} on top", 2.5, "mark", "middle")
    return [Fill(pts, "glue"), t]


def trim_line(kind: str, at: float, lo: float, hi: float, other: int) -> List[Item]:
    """Dashed line along the edge of the second page: cut the margin off here."""
    if kind == "v":
        return [Line(np.array([[at, lo], [at, hi]]), "trim"),
                Text((at + 1.5, lo + 0.7 * (hi - lo)), f"cut, lay on p{other}", 2.5, "mark", "start")]
    return [Line(np.array([[lo, at], [hi, at]]), "trim"),
            Text((lo + 0.7 * (hi - lo), at - 3.5), f"cut here, lay on page {other}", 2.5, "mark", "middle")]


def legend(x: float, y: float, name_a: str = "", name_b: str = "") -> List[Item]:
    """What the lines and colours mean; lower-left at (x, y), LEGEND_ROWS rows of 6 mm."""
    rows = [
        ("cut", "cut line (seam allowance included)"),
        ("sew_A", f"sewing line of garment A ({name_a or 'A'})"),
        ("sew_B", f"sewing line of garment B ({name_b or 'B'})"),
        ("notch_A", "A notch (straight): garment A"),
        ("notch_B", "B notch (V): garment B"),
        ("notch_AB", "black notch: both garments"),
        ("grain", "grainline: parallel to the selvage"),
    ]
    items: List[Item] = []
    for i, (role, text) in enumerate(rows):
        yy = y + (len(rows) - 1 - i) * 6.0
        items.append(Line(np.array([[x, yy + 1.2], [x + 14, yy + 1.2]]), role))
        tr = f"text_{role[-1]}" if role in ("notch_A", "notch_B", "sew_A", "sew_B") else "text"
        items.append(Text((x + 17, yy), text, 3.5, tr, "start"))
    return items
