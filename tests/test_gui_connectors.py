"""The window shows what changing form takes (the connector figures in the metrics
panel) and offers the reconfiguration guide in the export dialog, which writes it."""

import pytest

pytest.importorskip("pyvistaqt")

from engine.export import FORMATS  # noqa: E402
from engine.reconfiguration.measures import reconfiguration_measures  # noqa: E402
from export_pdfcheck import read  # noqa: E402
from test_reconfiguration import _sheet_same_in_both, _sheet_switching  # noqa: E402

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
