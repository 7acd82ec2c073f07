"""The window shows what changing form takes (the connector figures in the metrics
panel) and offers the reconfiguration guide in the export dialog, which writes it."""

import pytest

import pyvistaqt  # noqa: E402,F401  (the gui extra: missing, these tests fail rather than skip)

from engine.export import FORMATS  # noqa: E402
from engine.assembly.reconfiguration.measures import reconfiguration_measures  # noqa: E402
from export_pdfcheck import read  # noqa: E402
from assembly_fixtures import _sheet_same_in_both, _sheet_switching  # noqa: E402

pytestmark = pytest.mark.gui


def test_metrics_panel_shows_the_connector_figures_in_plain_words(shared_window, qtbot):
    w = shared_window
    qtbot.waitUntil(lambda: not w.runner.busy())
    d = _sheet_switching()
    d.metrics = {"R_A": 1.0, "D_p": 1.0, "reconfiguration": reconfiguration_measures(d)}
    w.document.reset(d)
    values = w.metrics_panel.values()
    assert values["Seams sewn once"] == "0% of the seam length"
    assert values["Connectors: separating zipper"].startswith("2, ")
    assert values["Steps from A to B"] == "2 (open, then close)"
    assert "reconfiguration" not in values  # no raw dictionary dump
    same = _sheet_same_in_both()
    same.metrics = {"reconfiguration": reconfiguration_measures(same)}
    w.document.reset(same)
    values = w.metrics_panel.values()
    assert values["Seams sewn once"] == "100% of the seam length" and values["Connectors"] == "none"


def test_the_export_dialog_offers_and_writes_the_guide(shared_window, qtbot, tmp_path):
    from reconfig_gui.export_dialog import ExportDialog

    w = shared_window
    qtbot.waitUntil(lambda: not w.runner.busy())
    d = _sheet_switching()
    w.document.reset(d)
    dialog = ExportDialog(FORMATS, str(tmp_path), w, design=d)
    qtbot.addWidget(dialog)
    box = dialog.checks["guide"]
    assert "Reconfiguration guide" in box.text()
    for f, c in dialog.checks.items():
        c.setChecked(f == "guide")
    folder, formats, options = dialog.choice()
    assert formats == ["guide"]
    dialog.done(0)
    w.export(folder, formats, options=options)
    qtbot.waitUntil(lambda: not w.runner.busy(), timeout=60000)
    written = list(tmp_path.glob("*-guide.pdf"))
    assert len(written) == 1
    assert "Step 1 of 2: open the 60 cm separating zipper of seam A1" in read(written[0]).pages[1].extract_text()


def test_view_seams_draws_sewn_once_and_connector_seams_apart(shared_window, qtbot):
    import numpy as np

    from engine.model import Match
    from assembly_fixtures import _sheet_switching as switching

    w = shared_window
    qtbot.waitUntil(lambda: not w.runner.busy())
    d = switching()
    d.matches = [Match(0, 0, 0.1), Match(1, 1, 0.1)]
    w.document.reset(d)
    w.act_seams.setChecked(True)
    w._show_connector_seams()
    for side in "AB":
        paths = w.views[side].seam_paths()
        assert [(label, kind) for label, kind, _ in paths] == [(f"{side}1", "connector")]
        pts = paths[0][2]
        # the seam is the sheet's cut, x = 20 cm, from the hem to the top
        assert np.allclose(pts[:, 0], 0.2, atol=1e-6) and np.ptp(pts[:, 1]) == pytest.approx(0.6, abs=1e-6)
        assert w.views[side].plotter.actors.get("seams_connector") is not None
        assert w.views[side].plotter.actors.get("seams_permanent") is None
    same = _sheet_same_in_both()
    same.matches = [Match(0, 0, 0.1), Match(1, 1, 0.1)]
    w.document.reset(same)
    assert [k for _, k, _ in w.views["A"].seam_paths()] == ["permanent"]
    assert w.views["A"].plotter.actors.get("seams_connector") is None
    w.act_seams.setChecked(False)
    w._show_connector_seams()
    assert w.views["A"].seam_paths() == [] and w.views["A"].plotter.actors.get("seams_permanent") is None
