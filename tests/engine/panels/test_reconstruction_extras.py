"""The reconstruction view's extras, without a window: gaps on the ghost are where a
panel is missing, panel numbers sit on their own panel."""

import dataclasses

import numpy as np

from reconfig_gui import reconstruction_view, scene
from gui_helpers import tube_design


def test_gaps_are_marked_where_no_panel_covers_the_garment():
    d = tube_design()
    rows = scene.rows(d)
    _, _, rgb, _ = scene.reconstruction_extras(d, "A")
    red = (rgb == np.round(np.array(reconstruction_view.GAP_RGB) * 255).astype(np.uint8)).all(axis=1)
    # the hand-made panels are smaller than their A regions: some faces are gaps, not all
    face_row = scene.face_rows(d, "A", rows)
    assert 0 < red[face_row >= 0].mean() < 0.6
    # drop one panel: the faces of its region, and only those, turn red
    dropped = d.panels[2]
    fewer = dataclasses.replace(d, panels=[p for p in d.panels if p.id != dropped.id])
    _, _, rgb2, labels = scene.reconstruction_extras(fewer, "A")
    red2 = (rgb2 == np.round(np.array(reconstruction_view.GAP_RGB) * 255).astype(np.uint8)).all(axis=1)
    region = scene.face_rows(d, "A", rows) == 2
    assert red2[region].all() and not red[region].all()
    assert (red2[~region] == red[~region]).all()
    assert dropped.label not in {t for t, _ in labels}


def test_panel_numbers_sit_on_their_own_panel():
    d = tube_design()
    v, f, fp = scene.reconstruction(d, "B")
    for text, point in scene.reconstruction_extras(d, "B")[3]:
        pid = next(p.id for p in d.panels if p.label == text)
        centres = v[f].mean(axis=1)
        nearest = fp[np.argmin(np.linalg.norm(centres - point, axis=1))]
        assert nearest == pid, text
        # off the fabric by the label's lift, so the garment does not hide it
        assert np.min(np.linalg.norm(centres - point, axis=1)) < 2 * reconstruction_view.LABEL_OUT_M
