"""The panel canvas draws each garment's sewing line on every panel and shows a seam's
two lengths when the pointer is on it, lighting up the panel it is sewn to."""

import numpy as np
import pytest

import pyvistaqt  # noqa: E402,F401  (the gui extra: missing, these tests fail rather than skip)

from PySide6.QtCore import QPoint  # noqa: E402
from PySide6.QtGui import QColor  # noqa: E402

from engine.assembly.plan import assembly_plan  # noqa: E402
from reconfig_gui import colors, scene  # noqa: E402
from reconfig_gui.panel_canvas import SeamItem  # noqa: E402
from assembly_fixtures import _design  # noqa: E402

pytestmark = pytest.mark.gui


def _sheet_design():
    from engine.model import Match

    d = _design()
    d.matches = [Match(0, 0, 0.1), Match(1, 1, 0.1)]
    d.assembly = {g: assembly_plan(d, g) for g in ("A", "B")}
    return d


def test_canvas_draws_both_sewing_lines_and_a_hovered_seam_lights_its_partner(shared_window, qtbot):
    w = shared_window
    qtbot.waitUntil(lambda: not w.runner.busy())
    w.set_mode(scene.INPUT)
    w.document.reset(_sheet_design())
    w.show_tab(w.panel_canvas)
    canvas = w.panel_canvas
    qtbot.waitUntil(lambda: canvas.isVisible() and len(canvas.items_by_panel) == 2)
    for item in canvas.items_by_panel.values():
        kinds = {c.data(0) for c in item.childItems()}
        assert {"sewing_A", "sewing_B"} <= kinds
    # the lines are drawn: pixels in garment A's and garment B's colours
    img = canvas.grab().toImage()
    arr = np.frombuffer(img.constBits(), np.uint8).reshape(img.height(), img.bytesPerLine())[:, : img.width() * 4]
    rgb = arr.reshape(img.height(), img.width(), 4)[..., [2, 1, 0]].astype(int)
    for hexc in (colors.SIDE_A, colors.SIDE_B):
        c = QColor(hexc)
        near = (np.abs(rgb - np.array([c.red(), c.green(), c.blue()])).sum(axis=-1) < 60).mean()
        assert near > 1e-4, f"no {hexc} line on the canvas"
    # hover the seam on panel 0: the signal names it, both panels are drawn bold
    seams = [c for c in canvas.items_by_panel[0].childItems() if isinstance(c, SeamItem) and c.side == "A"]
    assert len(seams) == 1 and seams[0].label == "A1" and seams[0].other == 1
    assert "60.0 cm" in seams[0].toolTip() and "0.0% to ease" in seams[0].toolTip()
    path = seams[0].path()
    mid = seams[0].mapToScene(path.pointAtPercent(0.5))
    got = []
    canvas.seam_hovered.connect(lambda *a: got.append(a))
    pos = canvas.mapFromScene(mid)
    qtbot.mouseMove(canvas.viewport(), pos + QPoint(0, 40))
    qtbot.mouseMove(canvas.viewport(), pos)
    qtbot.waitUntil(lambda: any(a[1] == "A1" for a in got), timeout=3000)
    assert canvas.items_by_panel[1].body.pen().widthF() > 4


def test_hovering_a_seam_lights_its_two_panels_in_that_garments_view(shared_window, qtbot):
    w = shared_window
    qtbot.waitUntil(lambda: not w.runner.busy())
    w.document.reset(_sheet_design())
    w.match_table.select_row(-1)
    rows = scene.panel_rows(w.document.design, w.rows)
    w.panel_canvas.seam_hovered.emit("B", "B1", 0, 1)
    assert w.views["B"].highlighted() == {int(r) for r in rows}
    w.panel_canvas.seam_hovered.emit("B", "", 0, 1)
    assert not w.views["B"].highlighted()


def test_metrics_panel_shows_the_seam_figures_in_plain_words(shared_window, qtbot):
    from engine.assembly.sewing.measures import seam_measures

    w = shared_window
    qtbot.waitUntil(lambda: not w.runner.busy())
    d = _sheet_design()
    d.metrics = {"R_A": 1.0, "D_p": 1.0, "seams": {g: seam_measures(d.assembly[g], d.panels, 0.005) for g in "AB"}}
    w.document.reset(d)
    values = w.metrics_panel.values()
    assert values["Seams that match, garment A"] == "1 of 1; worst 0%"
    assert values["Seams the fabric does not reach, B"] == "none"
    assert values["Seams that do not meet, A"] == "none"
    assert "seams" not in values  # no raw dictionary dump
