"""The print-at-home tiled PDF, read back: page sizes, the printed scale check, page
count and skipping, page labels and alignment marks, and the pieces whole again when the
pages are stitched."""

from __future__ import annotations

import re

import numpy as np
import pytest
from reportlab.lib.units import mm as MM_PT
from reportlab.pdfgen.canvas import Canvas

from engine.errors import SettingsError
from engine.export import ExportOptions, export_design
from engine.export.pdf_draw import PageMap, draw_items
from export_fixtures import make_design, make_small_design
from export_pdfcheck import (page_size_mm, page_texts, raster_squares, rasterise, rasterise_page, read, squares,
                             triangles)


@pytest.fixture(scope="module")
def tiled(tmp_path_factory):
    path = tmp_path_factory.mktemp("tiled") / "pattern.pdf"
    result = export_design(make_design(), "pdf-tiled", path, ExportOptions(paper="a4"))
    return path, result


@pytest.mark.parametrize("paper,landscape,size", [
    ("a4", False, (210.0, 297.0)), ("letter", True, (279.4, 215.9)),
    ("a3", False, (297.0, 420.0)), ("500x700", True, (700.0, 500.0)), ("700x500", False, (700.0, 500.0)),
])
def test_page_size_and_orientation(tmp_path, paper, landscape, size):
    path = tmp_path / "p.pdf"
    export_design(make_small_design(), "pdf-tiled", path, ExportOptions(paper=paper, landscape=landscape))
    for page in read(path).pages:
        w, h = page_size_mm(page)
        assert abs(w - size[0]) < 0.05 and abs(h - size[1]) < 0.05


def _pattern_pages(path, result):
    """The PDF's pattern pages (after the cover and the scale check page, if any)."""
    first = 1 if result.details["scale_page"] is None else 2
    return read(path).pages[first:]


def test_every_pattern_page_has_both_test_squares_at_true_size(tiled):
    path, result = tiled
    pages = read(path).pages
    # pages whose pattern leaves no room have theirs on the scale check page (PDF page 2)
    crowded = result.details["crowded"]
    checked = [pages[1]] if crowded else []
    checked += [p for t, p in zip(result.details["grid"].printed, _pattern_pages(path, result))
                if t.number not in crowded]
    assert len(checked) > 1
    for page in checked:
        ten = squares(page, 100.0)
        four = squares(page, 101.6)
        assert any(abs(w - 100.0) < 0.1 and abs(h - 100.0) < 0.1 for w, h in ten), ten
        assert any(abs(w - 101.6) < 0.1 and abs(h - 101.6) < 0.1 for w, h in four), four


def test_correction_factors_change_the_printed_square(tmp_path):
    path = tmp_path / "c.pdf"
    export_design(make_small_design(), "pdf-tiled", path, ExportOptions(scale_x=1.02, scale_y=0.985))
    page = read(path).pages[1]
    sq = [s for s in squares(page, 100.0, tol_mm=3) if abs(s[0] - 102.0) < 0.1]
    assert sq and abs(sq[0][1] - 98.5) < 0.1


def _printed_squares(path, page_no, tmp_path, dpi=300):
    return raster_squares(rasterise_page(path, page_no, dpi, tmp_path), dpi)


def test_the_rasterised_pages_print_the_squares_at_true_size(tiled, tmp_path):
    """What a printer prints (poppler applies every transform, ``cm`` included), measured
    in pixels at a known DPI: the 10 cm square and the 4 in square within 0.5 mm, on the
    scale check page and on the first and last pattern pages that carry their own."""
    path, result = tiled
    crowded = result.details["crowded"]
    first = 1 if result.details["scale_page"] is None else 2
    own = [first + 1 + i for i, t in enumerate(result.details["grid"].printed) if t.number not in crowded]
    checked = ([2] if crowded else []) + [own[0], own[-1]]
    assert len(set(checked)) > 1
    for page_no in checked:
        found = _printed_squares(path, page_no, tmp_path)
        assert any(abs(w - 100.0) < 0.5 and abs(h - 100.0) < 0.5 for w, h in found), (page_no, found)
        assert any(abs(w - 101.6) < 0.5 and abs(h - 101.6) < 0.5 for w, h in found), (page_no, found)


def test_the_rasterised_square_carries_the_correction_factors(tmp_path):
    path = tmp_path / "c.pdf"
    export_design(make_small_design(), "pdf-tiled", path, ExportOptions(scale_x=1.02, scale_y=0.985))
    found = _printed_squares(path, 2, tmp_path)
    assert any(abs(w - 102.0) < 0.5 and abs(h - 98.5) < 0.5 for w, h in found), found
    assert not any(abs(w - 100.0) < 0.5 and abs(h - 100.0) < 0.5 for w, h in found), found


def test_correction_factor_out_of_range_is_refused(tmp_path):
    with pytest.raises(SettingsError):
        export_design(make_small_design(), "pdf-tiled", tmp_path / "x.pdf", ExportOptions(scale_x=1.5))


def test_page_count_matches_the_grid_and_labels_pair_up(tiled):
    path, result = tiled
    reader = read(path)
    printed = result.details["printed"]
    extra = 0 if result.details["scale_page"] is None else 1
    assert len(reader.pages) == 1 + extra + printed == result.pages
    cover = reader.pages[0].extract_text()
    assert f"PDF pages {2 + extra}-{1 + extra + printed}" in cover and f"pages 1-{printed}" in cover
    seen = set()
    for n, page in enumerate(_pattern_pages(path, result), start=1):
        text = page.extract_text()
        assert f"page {n} of {printed}" in text
        m = re.search(r"row (\d+), column (\d+)", text)
        assert m, text[:200]
        seen.add((int(m.group(1)), int(m.group(2))))
        if n not in result.details["crowded"]:
            assert "10 cm" in text and "4 in" in text and "print at 100% / actual size" in text
            assert "no fit to page" in text
    assert len(seen) == printed  # no two pages claim the same place


def test_alignment_triangles_are_1cm_by_half_cm_and_pair_up(tiled):
    path, result = tiled
    options = ExportOptions(paper="a4")
    grid = result.details["grid"]
    m = options.margin_mm
    marks = {}  # (layout x, y) of each triangle -> pages it is on
    numbers = {}  # number printed beside a triangle -> its layout positions
    for t, page in zip(grid.printed, _pattern_pages(path, result)):
        found = 0
        for tri in triangles(page):
            if sorted(np.round(np.ptp(tri, axis=0), 2)) == [5.0, 10.0]:
                key = tuple(np.round(tri.mean(axis=0) - m + (t.x0, t.y0), 1))
                marks.setdefault(key, []).append(t.number)
                found += 1
        assert found >= 1, f"page {t.number} has no alignment triangle"
        for text, x, y in page_texts(page):
            if text.isdigit():
                numbers.setdefault(text, []).append((round(x - m + t.x0, 1), round(y - m + t.y0, 1)))
    # every triangle is printed on exactly two pages, at the same place of the layout
    assert marks and all(len(pages) == 2 and pages[0] != pages[1] for pages in marks.values()), marks
    assert len(marks) == len(grid.joins)
    # and its number too: each join number appears twice, at one layout position
    for j in grid.joins:
        pos = numbers.get(str(j.number), [])
        assert len(pos) >= 2 and any(pos.count(p) >= 2 for p in pos), (j.number, pos)


def test_empty_pages_are_skipped_and_not_numbered(tmp_path):
    # the waistband (64 x 22 cm) beside a small pentagon leaves part of the grid empty
    design, options = make_small_design((7, 6)), ExportOptions(paper="a4")
    path = tmp_path / "s.pdf"
    result = export_design(design, "pdf-tiled", path, options)
    d = result.details
    assert d["skipped"] >= 1
    assert len(read(path).pages) == 1 + (d["scale_page"] is not None) + d["printed"]
    assert d["printed"] + d["skipped"] == d["rows"] * d["cols"]
    numbers = [n for _, _, n in d["tiles"] if n is not None]
    assert numbers == list(range(1, len(numbers) + 1))
    # judged on the whole drawing rasterised: skipped pages have no ink of their own,
    # printed ones have
    lay, grid = d["layout"], d["grid"]
    dpi = 30
    px = dpi / 25.4
    gx0, gy0, gw, gh = _single_sheet(tmp_path / "whole.pdf", lay, grid)
    ink = rasterise(tmp_path / "whole.pdf", dpi, tmp_path)[0] < 200
    top = grid.tiles[0].y1
    for t in grid.tiles:
        x0, y0, x1, y1 = grid.core(t).bounds
        cell = ink[int((top - y1) * px) + 1:int((top - y0) * px) - 1, int((x0 - gx0) * px) + 1:int((x1 - gx0) * px) - 1]
        assert (cell.sum() > 0) == t.printed, (t.row, t.col, t.printed, cell.sum())


def _single_sheet(path, lay, grid):
    """The same layout drawn whole on one page the size of the page grid."""
    gx0, gy0 = grid.tiles[0].x0, grid.tiles[-1].y0
    gw, gh = grid.tiles[-1].x1 - gx0, grid.tiles[0].y1 - gy0
    c = Canvas(str(path))
    c.setPageSize((gw * MM_PT, gh * MM_PT))
    draw_items(c, lay.items(), PageMap(origin=(gx0, gy0)))
    c.showPage()
    c.save()
    return gx0, gy0, gw, gh


def test_pieces_are_whole_when_the_pages_are_put_together(tmp_path, tiled):
    path, result = tiled
    options = ExportOptions(paper="a4")
    lay, grid = result.details["layout"], result.details["grid"]
    dpi = 40
    px = dpi / 25.4
    sheet_pdf = tmp_path / "sheet.pdf"
    gx0, gy0, gw, gh = _single_sheet(sheet_pdf, lay, grid)
    sheet = rasterise(sheet_pdf, dpi, tmp_path)[0] < 200
    pages = rasterise(path, dpi, tmp_path)[1 if result.details["scale_page"] is None else 2:]
    stitched = np.zeros_like(sheet)
    m = options.margin_mm
    for t, img in zip(grid.printed, pages):
        # the page's printable area, trimmed of the margins, goes where the grid says
        crop = img[int(round(m * px)):int(round((m + grid.page_h) * px)),
                   int(round(m * px)):int(round((m + grid.page_w) * px))] < 200
        r0, c0 = int(round((grid.tiles[0].y1 - t.y1) * px)), int(round((t.x0 - gx0) * px))
        h = min(crop.shape[0], stitched.shape[0] - r0)
        w = min(crop.shape[1], stitched.shape[1] - c0)
        stitched[r0:r0 + h, c0:c0 + w] |= crop[:h, :w]
    # rounding the page and crop origins to whole pixels moves lines by up to 1.5 px
    grown = stitched.copy()
    for dy in range(-2, 3):
        for dx in range(-2, 3):
            grown |= np.roll(stitched, (dy, dx), axis=(0, 1))
    recall = (sheet & grown).sum() / sheet.sum()
    assert recall > 0.97, recall
    # the biggest piece spans pages; check it alone, on its own bounding box
    big = max(lay.pieces, key=lambda p: p.drawing.cut_area_mm2)
    cut = big.cut_polygon()
    r0, r1 = int((grid.tiles[0].y1 - cut[:, 1].max()) * px), int((grid.tiles[0].y1 - cut[:, 1].min()) * px)
    c0, c1 = int((cut[:, 0].min() - gx0) * px), int((cut[:, 0].max() - gx0) * px)
    s, g = sheet[r0:r1, c0:c1], grown[r0:r1, c0:c1]
    assert (s & g).sum() / s.sum() > 0.97
    # and pages misplaced by 5 mm would be seen: the test can fail
    shifted = np.roll(grown, int(5 * px), axis=1)
    assert (sheet & shifted).sum() / sheet.sum() < 0.9
