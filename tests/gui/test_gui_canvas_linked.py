"""The panel canvas linked to the table and both views: panels filled with their match's
colour, a click on a panel selects its match everywhere (and a table selection lights
the panel), panels keep their place across corner edits and re-solves, a legend and a
scale bar, and hovering a panel tells its areas and seams in the window's unit."""

import dataclasses

import numpy as np
import pytest

import pyvistaqt  # noqa: E402,F401  (the gui extra: missing, these tests fail rather than skip)

from PySide6.QtCore import QPoint, Qt  # noqa: E402

from reconfig_gui import colors, scene, undo  # noqa: E402

pytestmark = pytest.mark.gui


@pytest.fixture
def window(tube_window, qtbot):
    w = tube_window
    w.set_display_units("cm")
    w.show_tab(w.panel_canvas)
    qtbot.waitUntil(lambda: w.panel_canvas.isVisible())
    w.panel_canvas.fit_all()
    return w


def panel_point(canvas, panel_id: int) -> QPoint:
    """A viewport point inside the panel's body (its centre) with nothing else on top."""
    item = canvas.items_by_panel[panel_id]
    return canvas.mapFromScene(item.body.mapToScene(item.body.boundingRect().center()))


def places(canvas) -> dict:
    """(seg_a, seg_b) -> scene position of that pair's panel."""
    return {(it.panel.seg_a, it.panel.seg_b): (round(it.pos().x(), 3), round(it.pos().y(), 3))
            for it in canvas.items_by_panel.values()}


def test_panels_are_filled_with_their_match_colour(window):
    w = window
    canvas = w.panel_canvas
    d = w.document.design
    rows = scene.panel_rows(d, w.rows)
    for panel, row in zip(d.panels, rows):
        want = colors.categorical(scene.color_id(w.rows[row], int(row)))
        fill = canvas.items_by_panel[panel.id].body.brush().color()
        assert (fill.red(), fill.green(), fill.blue()) == tuple(int(round(c * 255)) for c in want)
    # and the canvas shows them: beside a panel's centre (the grainline runs through it)
    # the most common pixel has the panel's colour over the canvas
    img = canvas.viewport().grab().toImage()
    for panel, row in zip(d.panels, rows):
        item = canvas.items_by_panel[panel.id]
        r = item.body.boundingRect()
        p = canvas.mapFromScene(item.body.mapToScene(r.center() - (r.topRight() - r.topLeft()) * 0.18))
        block = [(img.pixelColor(p.x() + dx, p.y() + dy).red(), img.pixelColor(p.x() + dx, p.y() + dy).green(),
                  img.pixelColor(p.x() + dx, p.y() + dy).blue()) for dx in range(-3, 4) for dy in range(-3, 4)]
        got = np.array(max(set(block), key=block.count))
        want = np.array(colors.categorical(scene.color_id(w.rows[row], int(row)))) * 255
        # the fill is the colour at 110/255 over the near-white canvas
        mixed = want * 110 / 255 + np.array([251, 251, 248]) * (1 - 110 / 255)
        assert np.abs(got - mixed).max() < 40, (panel.label, got, mixed)


def test_a_click_on_a_panel_selects_its_match_in_the_table_and_both_views(window, qtbot):
    w = window
    canvas = w.panel_canvas
    d = w.document.design
    target = d.panels[3]
    row = int(scene.panel_rows(d, w.rows)[3])
    qtbot.mouseClick(canvas.viewport(), Qt.MouseButton.LeftButton, pos=panel_point(canvas, target.id))
    assert w.match_table.selected_rows() == [row]
    assert w.views["A"].highlighted() == {row} and w.views["B"].highlighted() == {row}
    assert canvas.items_by_panel[target.id].body.pen().widthF() > 4
    assert all(it.body.pen().widthF() < 4 for pid, it in canvas.items_by_panel.items() if pid != target.id)
    # the reverse: the table's selection lights the panel
    other = int(scene.panel_rows(d, w.rows)[1])
    w.match_table.select_row(other)
    assert canvas.items_by_panel[d.panels[1].id].body.pen().widthF() > 4
    assert canvas.items_by_panel[target.id].body.pen().widthF() < 4
    # a drag of the background pans and selects nothing
    w.match_table.select_row(-1)
    start = panel_point(canvas, target.id)
    qtbot.mousePress(canvas.viewport(), Qt.MouseButton.LeftButton, pos=start)
    qtbot.mouseMove(canvas.viewport(), start + QPoint(20, 0))
    qtbot.mouseMove(canvas.viewport(), start + QPoint(40, 0))
    qtbot.mouseRelease(canvas.viewport(), Qt.MouseButton.LeftButton, pos=start + QPoint(40, 0))
    assert w.match_table.selected_rows() == []


def test_panels_keep_their_place_across_a_corner_edit_and_a_re_solve(window, qtbot):
    w = window
    canvas = w.panel_canvas
    before = places(canvas)
    # a corner dragged on the canvas: the engine refits, the canvas is rebuilt
    item = canvas.items_by_panel[0]
    start = canvas.mapFromScene(item.handles[2].scenePos())
    with qtbot.waitSignal(w.runner.finished, timeout=30000):
        qtbot.mousePress(canvas.viewport(), Qt.MouseButton.LeftButton, pos=start)
        qtbot.mouseMove(canvas.viewport(), start + QPoint(10, -6))
        qtbot.mouseMove(canvas.viewport(), start + QPoint(20, -12))
        qtbot.mouseRelease(canvas.viewport(), Qt.MouseButton.LeftButton, pos=start + QPoint(20, -12))
    assert w.document.design.panels[0].edited, w.log.toPlainText()
    assert places(canvas) == before  # the edited panel did not jump to first place
    # a re-solve that returns the panels in another order, one pair gone
    d = w.document.design
    kept = [p for p in reversed(d.panels) if p.id != 5]
    undo.push(w.document, dataclasses.replace(d, panels=kept), "Fit panels")
    after = places(canvas)
    assert set(after) == set(before) - {(d.panels[5].seg_a, d.panels[5].seg_b)}
    assert all(after[pair] == before[pair] for pair in after)


def test_legend_and_scale_bar(window, qtbot):
    w = window
    canvas = w.panel_canvas
    metres, px, text = canvas.scale_bar()
    assert metres > 0 and text.endswith(" cm")
    assert px == pytest.approx(metres * 1000 * canvas.transform().m11())
    # a 1-2-5 length: between 1/2.5 of a sixth of the view and a sixth
    assert canvas.viewport().width() / 15 <= px <= canvas.viewport().width() / 6
    img = canvas.viewport().grab().toImage()
    h, wd = img.height(), img.width()
    # the bar: a dark horizontal line in the lower right corner, px long
    y = h - canvas.LEGEND_PX - 6
    dark = [x for x in range(wd) if img.pixelColor(x, y).lightness() < 80]
    assert dark and abs((max(dark) - min(dark)) - px) <= 3 and min(dark) > wd / 2
    # the legend names both garments in their colours, in the lower left corner
    texts = " ".join(t for _, _, t in canvas.legend_rows())
    assert "tube_skirt" in texts and "tube_top" in texts
    strip = [(img.pixelColor(x, yy).red(), img.pixelColor(x, yy).green(), img.pixelColor(x, yy).blue())
             for x in range(0, wd // 2) for yy in range(h - canvas.LEGEND_PX - canvas.legend_height(), h)]
    for hexc in (colors.SIDE_A, colors.SIDE_B):
        want = np.array([int(hexc[i:i + 2], 16) for i in (1, 3, 5)])
        assert min(np.abs(np.array(c) - want).sum() for c in strip) < 40, hexc
    # zoomed in, the bar shows a shorter round length, still a sixth of the view at most
    canvas.scale(3, 3)
    m2, px2, _ = canvas.scale_bar()
    assert m2 < metres and px2 <= canvas.viewport().width() / 6


def test_hover_tells_a_panels_areas_and_seams_in_the_windows_unit(window, qtbot):
    w = window
    canvas = w.panel_canvas
    d = w.document.design
    pos = panel_point(canvas, d.panels[2].id)
    qtbot.mouseMove(canvas.viewport(), pos)
    item = canvas.panel_at(pos)
    assert item is not None and item.panel.id == d.panels[2].id
    tip = item.body.toolTip()
    assert "area" in tip and "cm²" in tip and "uncovered" in tip and "m²" not in tip.replace("cm²", "")
    assert "seams in A" in tip or d.assembly == {}
    w.set_display_units("in")
    tip = canvas.items_by_panel[d.panels[2].id].body.toolTip()
    assert "in²" in tip and "cm²" not in tip
    w.set_display_units("cm")
