"""Notch labels never overlap one another: checked on the label boxes (geometry) and on
the drawing rasterised, label by label, for the realistic fixture and for a piece whose
corner is crowded with passmarks of both garments."""

from __future__ import annotations

import numpy as np
import pytest
from reportlab.lib.units import mm as MM_PT
from reportlab.pdfgen.canvas import Canvas
from shapely.geometry import box

from engine.export import ExportOptions
from engine.export.pdf_draw import PageMap, draw_items
from engine.export.pieces import piece_drawings
from engine.export.scene import Text, text_width_mm
from engine.model import Notch
from export_fixtures import make_design
from export_pdfcheck import rasterise


def crowded_design():
    """The fixture with eight more passmarks per garment on panel 6's first corner: labels
    that cannot all sit at their own notches."""
    d = make_design()
    for g in ("A", "B"):
        plan = d.assembly[g]
        for k in range(8):
            plan.notches.append(Notch(g, 6, 0.004 * k + (0.002 if g == "B" else 0.0), f"{g}{20 + k}"))
    return d


def notch_labels(drawing):
    return [it for it in drawing.items if isinstance(it, Text) and it.role in ("text_A", "text_B")]


def label_box(it: Text):
    """The label's ink box: bold Helvetica, cap height about 0.72 em, descenders none."""
    w = text_width_mm(it.text, it.size_mm) * 1.1
    return box(it.pos[0] - w / 2, it.pos[1] - 0.05 * it.size_mm, it.pos[0] + w / 2, it.pos[1] + 0.75 * it.size_mm)


@pytest.mark.parametrize("design,sa", [(make_design, 0.01), (make_design, 0.02), (crowded_design, 0.01)])
def test_notch_label_boxes_never_overlap(design, sa):
    drawings = piece_drawings(design(), ExportOptions(seam_allowance_m=sa))
    total = 0
    for d in drawings:
        labels = notch_labels(d)
        total += len(labels)
        boxes = [label_box(t) for t in labels]
        for i in range(len(boxes)):
            for j in range(i):
                assert not boxes[i].intersects(boxes[j]), (d.label, labels[i].text, labels[j].text)
    assert total > 50


def test_crowded_corner_labels_are_all_drawn():
    d = next(x for x in piece_drawings(crowded_design(), ExportOptions()) if x.panel_id == 6)
    texts = {t.text for t in notch_labels(d)}
    assert {f"A{20 + k}" for k in range(8)} <= texts and {f"B{20 + k}" for k in range(8)} <= texts


def test_rasterised_notch_labels_never_share_a_pixel(tmp_path):
    """Each label alone on a page the size of its piece; no pixel is inked by two labels."""
    drawings = [x for x in piece_drawings(crowded_design(), ExportOptions()) if x.panel_id in (5, 6, 7)]
    pdf = tmp_path / "labels.pdf"
    c = Canvas(str(pdf))
    sizes = []
    for d in drawings:
        w, h = d.size
        for t in notch_labels(d):
            c.setPageSize(((w + 10) * MM_PT, (h + 10) * MM_PT))
            draw_items(c, [t], PageMap(offset=(5.0, 5.0)))
            c.showPage()
        sizes.append(len(notch_labels(d)))
    c.save()
    pages = rasterise(pdf, 150, tmp_path)
    assert len(pages) == sum(sizes)
    start = 0
    for d, n in zip(drawings, sizes):
        masks = [p < 200 for p in pages[start:start + n]]
        start += n
        assert all(m.sum() > 0 for m in masks)  # every label prints
        count = np.sum(masks, axis=0)
        assert count.max() == 1, f"piece {d.label}: {int((count > 1).sum())} pixels inked by two labels"
