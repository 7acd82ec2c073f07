"""Both 3D views at one scale by default: a knee-length skirt looks shorter than leggings
beside it; View > Fit each view zooms each garment to fill its own view."""

import numpy as np
import pytest

import pyvistaqt  # noqa: E402,F401  (the gui extra: missing, these tests fail rather than skip)

from gui_helpers import make_window_factory  # noqa: E402
from meshes import tube, write_obj  # noqa: E402

pytestmark = pytest.mark.gui

SKIRT_H, LEGGINGS_H = 0.42, 1.00


@pytest.fixture
def window(qtbot, tmp_path):
    factory, cleanup = make_window_factory(qtbot, tmp_path)
    # a short skirt (waist to above the knee) and leggings (waist to ankle), metres, y up
    skirt = write_obj(tmp_path / "skirt.obj", *tube(0.15, 0.22, SKIRT_H, 10, 28, y0=0.58), digits=6)
    legs = write_obj(tmp_path / "leggings.obj", *tube(0.17, 0.10, LEGGINGS_H, 14, 28, y0=0.0), digits=6)
    yield factory({"A": skirt, "B": legs})
    cleanup()


def projected_height(view) -> float:
    """Pixels between the garment's top and bottom, projected by the view's own camera."""
    pts = np.asarray(view._mesh.points)
    c = pts.mean(axis=0)
    top = (c[0], pts[:, 1].max(), c[2])
    bottom = (c[0], pts[:, 1].min(), c[2])
    return float(view.project(top)[1] - view.project(bottom)[1])


def test_both_views_share_one_scale_by_default(window, qtbot):
    w = window
    assert not w.act_fit_each.isChecked()
    # the two views are the same height (VTK's view angle is vertical), so pixels compare
    assert w.views["A"].plotter.interactor.height() == w.views["B"].plotter.interactor.height()
    ha, hb = projected_height(w.views["A"]), projected_height(w.views["B"])
    assert ha > 20 and hb > 20
    assert hb > ha  # the leggings look taller than the skirt
    assert ha / hb == pytest.approx(SKIRT_H / LEGGINGS_H, rel=0.08)
    # Reset cameras keeps the common scale
    w.act_reset_camera.trigger()
    assert (projected_height(w.views["A"]) / projected_height(w.views["B"])
            == pytest.approx(SKIRT_H / LEGGINGS_H, rel=0.08))


def test_fit_each_view_is_one_toggle_away(window, qtbot):
    w = window
    same = projected_height(w.views["A"])
    w.act_fit_each.trigger()
    assert w.act_fit_each.isChecked()
    # the skirt now fills its view: much taller on screen than at the common scale
    fitted = projected_height(w.views["A"])
    assert fitted > 1.3 * same
    assert fitted / projected_height(w.views["B"]) > 1.3 * SKIRT_H / LEGGINGS_H
    assert w.qsettings.value("view/fit_each") == "true"
    w.act_fit_each.trigger()
    assert projected_height(w.views["A"]) == pytest.approx(same, abs=2)
