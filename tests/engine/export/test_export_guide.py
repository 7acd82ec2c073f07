"""``reconfig export --format guide``: the step-by-step reconfiguration guide, read back
(pypdf: its text, and the pictures it holds) on the seven-panel design (pieces laid
flat: it has no regions) and on the sheet cut in two (its garment drawn, the zipper
marked on it)."""

from __future__ import annotations

import re

import numpy as np

from engine.cli import main
from engine.files.design_io import save_design
from engine.export import ExportOptions, export_design
from engine.export.guide_pdf import CLOSE_RGB, OPEN_RGB
from engine.assembly.reconfiguration.plan import reconfiguration_plan
from engine.assembly.reconfiguration.steps import OPEN
from export_fixtures import make_design, make_small_design
from export_pdfcheck import read
from assembly_fixtures import _sheet_switching


def _pixels(page, rgb, tol=30) -> int:
    """How many pixels of the page's pictures are within ``tol`` of colour ``rgb``."""
    total = 0
    for im in page.images:
        a = np.asarray(im.image.convert("RGB")).astype(int)
        total += int((np.abs(a - np.array(rgb)).max(axis=-1) <= tol).sum())
    return total


def test_the_guide_lists_every_step_both_ways_with_a_marked_picture_each(tmp_path):
    d = make_design()
    plan = reconfiguration_plan(d)
    path = tmp_path / "g.pdf"
    result = export_design(d, "guide", path, ExportOptions())
    pages = read(path).pages
    n = len(plan.a_to_b)
    assert result.details["steps_a_to_b"] == n == 20 and result.details["steps_b_to_a"] == 20
    assert len(pages) == result.pages == 1 + 2 * (n // 2)  # cover, two steps a page
    cover = pages[0].extract_text()
    assert "Bill of materials" in cover and "A3 (= B2)" in cover
    steps = []
    for page in pages[1:]:
        found = re.findall(r"Step (\d+) of (\d+): (open|close) .*? of seam ([AB]\d+)", page.extract_text())
        assert len(found) == 2 and len(page.images) == 2
        steps += found
        # a page of openings shows red marks and no green, a page of closings the other way
        actions = {a for _, _, a, _ in found}
        if actions == {"open"}:
            assert _pixels(page, OPEN_RGB) > 100 and _pixels(page, CLOSE_RGB) == 0
        elif actions == {"close"}:
            assert _pixels(page, CLOSE_RGB) > 100 and _pixels(page, OPEN_RGB) == 0
    expect = [(s.action, s.seam) for s in plan.a_to_b + plan.b_to_a]
    assert [(a, seam) for _, _, a, seam in steps] == expect
    assert [int(k) for k, _, _, _ in steps] == list(range(1, n + 1)) * 2


def test_on_the_garment_the_zipper_is_marked_where_the_seam_is(tmp_path):
    d = _sheet_switching()
    path = tmp_path / "g.pdf"
    export_design(d, "guide", path, ExportOptions())
    pages = read(path).pages
    assert len(pages) == 3  # cover, A to B (open A1, close B1), B to A (open B1, close A1)
    text = pages[1].extract_text()
    assert ("open the 60 cm separating zipper of seam A1" in text
            and "close the 60 cm separating zipper of seam B1" in text)
    imgs = [np.asarray(im.image.convert("RGB")).astype(int) for im in pages[1].images]
    near = lambda img, rgb: np.abs(img - np.array(rgb)).max(axis=-1) <= 30
    # one picture marks the zipper to open, the other the one to close (pypdf lists them
    # in its own order)
    assert sorted((bool(near(i, OPEN_RGB).any()), bool(near(i, CLOSE_RGB).any())) for i in imgs) == [
        (False, True), (True, False)]
    for img in imgs:
        ys, xs = np.nonzero(near(img, OPEN_RGB) | near(img, CLOSE_RGB))
        # the sheet's cut runs down the middle of the sheet, seen in the front view: the
        # mark runs most of the sheet's height in a narrow band there
        front = img[40:, : img.shape[1] // 2]  # below the "front" caption
        ys = ys - 40
        sheet = np.nonzero((front < 245).any(axis=-1))
        row = int(np.median(sheet[0]))
        cols = np.flatnonzero((front[row] < 245).any(axis=-1))
        assert np.ptp(ys) > 0.8 * np.ptp(sheet[0][sheet[1] > cols.min() + 5])
        assert np.ptp(xs) < 40 and abs(np.median(xs) - (cols.min() + cols.max()) / 2) < 4


def test_the_command_line_writes_the_guide(tmp_path, capsys):
    design = tmp_path / "design.json"
    save_design(make_small_design((2, 4, 5)), design)
    out = tmp_path / "guide.pdf"
    assert main(["export", str(design), "--format", "guide", "-o", str(out)]) == 0
    assert out.stat().st_size > 500 and "wrote" in capsys.readouterr().out
    assert OPEN in read(out).pages[1].extract_text()


def test_each_connector_type_is_named_in_the_tailors_words():
    from engine.export.guide_pdf import step_text
    from engine.assembly.reconfiguration.connectors import ConnectorTable, SNAP_TAPE

    d = _sheet_switching()
    plan = reconfiguration_plan(d, ConnectorTable(zipper_min=0.7))
    conn = plan.connectors[0]
    assert conn.type == SNAP_TAPE
    text = step_text(d, plan.a_to_b[0], conn, 1, 2)
    assert text == f"Step 1 of 2: open the snap tape ({conn.count} snaps) of seam A1 between pieces 1 and 2 (60 cm)."
