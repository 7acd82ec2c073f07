"""The tiled PDF's page furniture keeps off the pattern: every page is rasterised and the
scale check (10 cm and 4 in squares with the page's name) and the "piece N, continued"
labels never cover a pixel of piece ink; a page with no room points to a scale check
page of its own."""

from __future__ import annotations

import numpy as np
import pytest
from reportlab.lib.units import mm as MM_PT
from reportlab.pdfbase.pdfmetrics import stringWidth
from reportlab.pdfgen.canvas import Canvas

from engine.export import ExportOptions, export_design
from engine.export.furniture import SQUARE_BOX
from engine.export.pdf_draw import PageMap, clip_rect, draw_items, visible
from export_fixtures import make_design
from engine.export.scene import text_width_mm
from export_pdfcheck import PT_PER_MM, page_paths, page_texts, rasterise, read

DPI = 40
PX = DPI / 25.4


def _outer_squares(page):
    """Lower-left (x, y) mm of each 4 in (101.6 mm) stroked square on ``page``."""
    out = []
    for pts, closed, op in page_paths(page):
        if len(pts) == 4 and closed and op in ("S", "s"):
            mm = pts / PT_PER_MM
            w, h = np.ptp(mm, axis=0)
            if abs(w - 101.6) < 0.2 and abs(h - 101.6) < 0.2:
                out.append(mm.min(axis=0))
    return out


def _pieces_only(path, grid, lay, options):
    """Each printed page with the pattern's own ink alone (no furniture), drawn exactly as
    the export draws it."""
    W, H = options.paper_size_mm()
    c = Canvas(str(path))
    items = lay.items()
    for t in grid.printed:
        c.setPageSize((W * MM_PT, H * MM_PT))
        pm = PageMap(origin=(t.x0, t.y0), offset=(options.margin_mm, options.margin_mm))
        c.saveState()
        clip_rect(c, pm, t.x0, t.y0, t.x1, t.y1)
        draw_items(c, visible(items, t.x0, t.y0, t.x1, t.y1), pm)
        c.restoreState()
        c.showPage()
    c.save()


@pytest.mark.parametrize("paper,landscape", [("a4", False), ("letter", True)])
def test_scale_check_never_covers_piece_ink(tmp_path, paper, landscape):
    options = ExportOptions(paper=paper, landscape=landscape)
    path = tmp_path / "pattern.pdf"
    result = export_design(make_design(), "pdf-tiled", path, options)
    lay, grid = result.details["layout"], result.details["grid"]
    scale_page, crowded = result.details["scale_page"], result.details["crowded"]
    pages = read(path).pages
    first = 1 if scale_page is None else 2  # index of pattern page 1
    assert len(pages) == result.pages == first + len(grid.printed)
    _pieces_only(tmp_path / "ink.pdf", grid, lay, options)
    ink_pages = rasterise(tmp_path / "ink.pdf", DPI, tmp_path)
    full_pages = rasterise(path, DPI, tmp_path)
    assert len(full_pages) == len(pages)
    H = options.paper_size_mm()[1]
    with_square = 0
    continued = 0
    for t, page, ink, full in zip(grid.printed, pages[first:], ink_pages, full_pages[first:]):
        dark = ink < 200
        assert dark.sum() > 0, f"page {t.number} has no pattern ink: the check would see nothing"
        # "piece N, continued" and the big N above it are furniture too: on blank paper
        for text, x, y in page_texts(page):
            if not text.endswith(", continued"):
                continue
            continued += 1
            label = text.split()[1].rstrip(",")
            half = max(text_width_mm(text, 3.5), text_width_mm(label, 10.0) * 1.1) / 2
            # the run starts at its real left edge: its centre from Helvetica's real width
            cx = x + stringWidth(text, "Helvetica", 3.5 * MM_PT) / MM_PT / 2
            r0, r1 = int((H - (y + 16.0)) * PX), int(np.ceil((H - (y - 1.0)) * PX))
            c0, c1 = int((cx - half) * PX), int(np.ceil((cx + half) * PX))
            under = dark[max(r0, 0):r1, max(c0, 0):c1]
            assert under.sum() == 0, f"page {t.number}: {text!r} covers {under.sum()} px of the pattern"
        found = _outer_squares(page)
        if t.number in crowded:
            assert not found, f"page {t.number} has no room, yet a square is printed on it"
            continue
        assert len(found) == 1, (t.number, found)
        with_square += 1
        # the whole block: the squares and the page's name above them, plus 1 mm
        x0, y0 = found[0] - 2.0 - 1.0
        x1, y1 = x0 + SQUARE_BOX[0] + 2.0, y0 + SQUARE_BOX[1] + 2.0
        r0, r1 = int((H - y1) * PX), int(np.ceil((H - y0) * PX))
        c0, c1 = int(x0 * PX), int(np.ceil(x1 * PX))
        block_ink = dark[max(r0, 0):r1, max(c0, 0):c1]
        assert block_ink.sum() == 0, f"page {t.number}: the scale check covers {block_ink.sum()} px of the pattern"
        # and the rasterised page does show the square there (the test looks where it is)
        assert (full[max(r0, 0):r1, max(c0, 0):c1] < 200).sum() > 200
    assert with_square > 0 and continued > 0
    if crowded:
        # the scale check page carries the squares, at true size
        assert len(_outer_squares(pages[1])) == 1
        assert "Scale check" in pages[1].extract_text()
        assert f"scale check on PDF page {scale_page}" in pages[0].extract_text()
