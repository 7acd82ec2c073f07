"""The reconstruction view: by default the garment as worn, panels in their match colours
and numbered, over a faint ghost of the input; whole panels one toggle away. Checked on
pixels: rendered alone, no shard of the reconstruction lies outside the rendered ghost
by more than the seam allowance. A broken reconstruction says so (title, status bar)
instead of passing the input off as it."""

import numpy as np
import pytest

import pyvistaqt  # noqa: E402,F401  (the gui extra: missing, these tests fail rather than skip)

from engine.errors import ReconfigError  # noqa: E402
from reconfig_gui import colors, reconstruction_view, scene  # noqa: E402
from gui_helpers import tube_design  # noqa: E402

pytestmark = pytest.mark.gui


@pytest.fixture
def window(tube_window):
    w = tube_window
    if w.act_full_excess.isChecked():
        w.act_full_excess.trigger()
    w.set_mode(scene.RECONSTRUCTION)
    return w


def _mask(img: np.ndarray) -> np.ndarray:
    bg = np.array(colors.BACKGROUND) * 255
    return np.abs(img[..., :3].astype(float) - bg).sum(axis=2) > 24


def _px_per_metre(view) -> float:
    """Screen pixels per metre at the garment's centre, across the view."""
    cam = view.plotter.renderer.GetActiveCamera()
    c = view.mesh_center()
    right = np.cross(np.asarray(cam.GetDirectionOfProjection()), np.asarray(cam.GetViewUp()))
    right /= np.linalg.norm(right)
    a, b = np.array(view.project(c)), np.array(view.project(c + right * 0.1))
    return float(np.linalg.norm(b - a) / 0.1)


def _outside_ghost(view, allowance_m: float) -> tuple:
    """(reconstruction pixels farther than the allowance outside the ghost, all of its
    pixels), each layer rendered alone, the ghost opaque."""
    from scipy.ndimage import binary_dilation

    ghost_actor = view.plotter.renderer.actors["ghost"]
    ghost_actor.GetProperty().SetOpacity(1.0)
    try:
        view.set_layers(mesh=False, ghost=True, labels=False)
        ghost = _mask(view.screenshot())
        view.set_layers(mesh=True, ghost=False, labels=False)
        rec = _mask(view.screenshot())
    finally:
        ghost_actor.GetProperty().SetOpacity(reconstruction_view.GHOST_OPACITY)
        view.set_layers(mesh=True, ghost=True, labels=True)
    r = max(1, int(np.ceil(allowance_m * _px_per_metre(view))))
    yy, xx = np.mgrid[-r:r + 1, -r:r + 1]
    grown = binary_dilation(ghost, structure=(xx ** 2 + yy ** 2) <= r * r)
    return int((rec & ~grown).sum()), int(rec.sum()), int(ghost.sum())


def test_the_garment_as_worn_stays_on_its_ghost(window, qtbot):
    w = window
    d = w.document.design
    allowance = float(d.settings.seam_allowance)
    for side in "AB":
        view = w.views[side]
        assert w.view_errors[side] == "", w.view_errors[side]
        assert "Reconstruction, as worn" in view.title() and "failed" not in view.title()
        assert view.has_ghost()
        outside, total, ghost = _outside_ghost(view, allowance)
        assert total > 2000 and ghost > 2000, (total, ghost)
        assert outside <= 0.002 * total, f"garment {side}: {outside} px of the reconstruction off the garment"
        # the check sees a shard that is off: the same reconstruction moved sideways by
        # three allowances has pixels outside
        actor = view.plotter.renderer.actors["garment"]
        actor.SetPosition(3 * allowance + 0.02, 0.0, 0.0)
        try:
            moved, _, _ = _outside_ghost(view, allowance)
        finally:
            actor.SetPosition(0.0, 0.0, 0.0)
            view.plotter.render()
        assert moved > 0.02 * total, moved


def test_panels_are_coloured_as_their_matches_and_numbered(window):
    w = window
    d = w.document.design
    for side in "AB":
        view = w.views[side]
        assert {t for t, _ in view.labels()} == {p.label for p in d.panels}
        # every reconstructed face has its match's colour, the same as in the segment view
        _, _, rgb, keys = scene.mesh_for(d, side, scene.RECONSTRUCTION, w.rows, w._recon_cache)
        want = colors.categorical_array(scene.color_ids(w.rows, keys))
        assert (keys >= 0).all() and (rgb == want).all()
        # numbers are on screen, near their panels: the panel label's point projects inside the view
        for text, point in view.labels():
            x, y = view.project(point)
            assert 0 <= x < view.plotter.width() and 0 <= y < view.plotter.height(), (text, x, y)


def test_whole_panels_are_one_toggle_away_and_layered(window, qtbot):
    w = window
    worn_faces = w.views["A"]._mesh.n_cells
    w.act_full_excess.trigger()
    try:
        assert "whole panels" in w.views["A"].title()
        assert w.views["A"]._mesh.n_cells != worn_faces
        # each panel lifted by its own step: overlapping excess never shares a depth
        d = w.document.design
        v, f, fp = scene.reconstruction(d, "A", w._recon_cache, full_excess=True)
        lifted = reconstruction_view.layered(v, f, fp, True)
        lift = np.linalg.norm(lifted - v, axis=1)
        first = {int(p): lift[f[fp == p][0, 0]] for p in np.unique(fp)}
        ids = sorted(first)
        for a, b in zip(ids, ids[1:]):
            assert abs(first[a] - first[b]) > reconstruction_view.STEP_M / 2
    finally:
        w.act_full_excess.trigger()
    assert "as worn" in w.views["A"].title()


def test_a_broken_reconstruction_is_reported_not_hidden(window, qtbot, monkeypatch):
    w = window
    w.set_mode(scene.INPUT)

    def broken(design, side, fold_excess=False):
        raise ReconfigError(f"panel P1 is placed on segment 99 of garment {side}, which does not exist")

    monkeypatch.setattr(scene.pipeline, "reconstruct", broken)
    w.document.reset(tube_design())  # a new design: nothing cached
    w.set_mode(scene.RECONSTRUCTION)
    for side in "AB":
        assert "segment 99" in w.view_errors[side]
        assert "failed" in w.views[side].title()
    assert "Reconstruction of garment" in w.statusBar().currentMessage()
    assert "segment 99" in w.statusBar().currentMessage()
