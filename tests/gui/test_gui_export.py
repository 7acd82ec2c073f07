"""The export dialog on the real window: options, the page preview, exports in a worker
with clear errors, and printing at 100 % through QPrinter (to a PDF file, read back)."""

import re

import numpy as np
import pytest

import pyvistaqt  # noqa: E402,F401  (the gui extra: missing, these tests fail rather than skip)

from PySide6.QtCore import Qt, QTimer  # noqa: E402
from PySide6.QtPrintSupport import QPrinter  # noqa: E402
from PySide6.QtWidgets import QApplication, QLineEdit, QMessageBox  # noqa: E402

from engine.export import FORMATS, ExportOptions  # noqa: E402
from reconfig_gui.export_dialog import ExportDialog  # noqa: E402

pytestmark = pytest.mark.gui
PT_PER_MM = 72.0 / 25.4


@pytest.fixture
def window(tube_window):
    return tube_window


_TOKEN = re.compile(rb"\((?:\\.|[^\\)])*\)|[-+]?\d*\.\d+|[-+]?\d+|/[^\s/\[\]()<>]+|[A-Za-z*'\"]+|\[|\]")


def stroked_quads_mm(page):
    """(width, height) mm of every stroked closed 4-corner path on a page, in page space:
    unlike the engine's PDFs, Qt's put a scale in the current matrix (``cm``), so it is
    tracked here through q/Q."""
    ctm = np.eye(3)
    stack, nums, cur, out = [], [], [], []
    for tok in _TOKEN.findall(page.get_contents().get_data()):
        if re.fullmatch(rb"[-+]?(\d*\.\d+|\d+)", tok):
            nums.append(float(tok))
            continue
        op = tok.decode("latin-1")
        if op == "cm":
            a, b, c, d, e, f = nums[-6:]
            ctm = np.array([[a, b, 0], [c, d, 0], [e, f, 1]]) @ ctm
        elif op == "q":
            stack.append(ctm.copy())
        elif op == "Q":
            ctm = stack.pop()
        elif op in ("m", "l"):
            if op == "m":
                cur = []
            cur.append((np.array([nums[-2], nums[-1], 1.0]) @ ctm)[:2])
        elif op in ("S", "s"):
            pts = np.array(cur)
            if len(pts) >= 4:
                uniq = np.unique(np.round(pts, 2), axis=0)
                if len(uniq) == 4:
                    w = (pts[:, 0].max() - pts[:, 0].min()) / PT_PER_MM
                    h = (pts[:, 1].max() - pts[:, 1].min()) / PT_PER_MM
                    out.append((w, h))
            cur = []
        elif op in ("f", "f*", "F", "B", "B*", "b", "n"):
            cur = []
        if op not in ("[", "]"):
            nums = []
    return out


def test_dialog_previews_pages_and_exports_with_its_options(window, qtbot, tmp_path):
    from pypdf import PdfReader

    w = window
    seen = {}

    def interact():
        d = w.export_dialog
        assert isinstance(d, ExportDialog)
        qtbot.waitUntil(lambda: d.plan is not None, timeout=60000)
        a4 = d.plan
        seen["a4_pages"] = len(d.preview.page_rects)
        seen["a4_printed"] = sum(1 for t in a4.tiles if t[3] is not None)
        seen["pieces"] = d.preview.piece_count
        # A3 needs fewer pages; the preview follows
        with qtbot.waitSignal(d.preview_ready, timeout=60000):
            d.set_paper("a3")
        seen["a3_pages"] = len(d.preview.page_rects)
        # an impossible margin: a plain message, no export
        d.set_paper("custom")
        d.custom_w.setValue(100)
        d.custom_h.setValue(120)
        d.overlap.setValue(30)
        seen["bad"] = d.error_label.text()
        seen["bad_enabled"] = d.export_button.isEnabled()
        d.overlap.setValue(10)
        # Letter, landscape, a printer correction across, the tiled PDF and the marker
        d.set_paper("letter")
        d.orientation.setCurrentIndex(1)
        d.margin.setValue(12)
        d.scale_x.setValue(1.02)
        d.seam.setValue(1.5)
        d.fabric_width.setValue(120)
        d.marker_seconds.setValue(1)  # the marker's nester: a second is enough here
        for f, c in d.checks.items():
            c.setChecked(f in ("pdf-tiled", "marker"))
        d.folder.setText(str(tmp_path))
        seen["screenshot"] = d.grab()
        qtbot.mouseClick(d.export_button, Qt.MouseButton.LeftButton)

    QTimer.singleShot(0, interact)
    w.act_export.trigger()  # modal: returns when interact() pressed Export
    assert seen["a4_pages"] == seen["a4_printed"] > 0 and seen["pieces"] == len(w.document.design.panels)
    assert 0 < seen["a3_pages"] < seen["a4_pages"]
    assert "no room" in seen["bad"] and not seen["bad_enabled"]
    qtbot.waitUntil(lambda: not w.runner.busy(), timeout=120000)
    assert "exported pdf-tiled" in w.log.toPlainText() and "exported marker" in w.log.toPlainText()
    tiled = PdfReader(str(tmp_path / "reconfig-tiled.pdf"))
    page = tiled.pages[1]  # page 1 is the cover
    assert float(page.mediabox.width) / PT_PER_MM == pytest.approx(279.4, abs=0.5)
    assert float(page.mediabox.height) / PT_PER_MM == pytest.approx(215.9, abs=0.5)
    from export_pdfcheck import squares

    tens = [s for s in squares(page, 100.0, 5.0) if s[1] == pytest.approx(100.0, abs=0.3)]
    assert tens and tens[0][0] == pytest.approx(102.0, abs=0.3)  # the correction across
    assert (tmp_path / "reconfig-marker.pdf").is_file()
    assert w.qsettings.value("export/paper") == "letter"


def test_export_errors_are_plain_messages(window, qtbot, tmp_path, monkeypatch):
    import reconfig_gui.export_runner as export_runner

    w = window
    blocker = tmp_path / "not-a-folder"
    blocker.write_text("a file where the folder should be")
    shown = []
    monkeypatch.setattr(export_runner, "show_error",
                        lambda parent, title, message, details="": shown.append((title, message)))
    # a file where the folder should be: told at once, before any worker starts
    w.export(str(blocker / "out"), ["svg"])
    assert not w.runner.busy()
    assert shown and shown[-1][0] == "Cannot export" and "not-a-folder" in shown[-1][1], shown
    assert "Error" not in shown[-1][1]  # no Python exception names
    # bad options are caught by the job before any file is written
    failures = []
    w.runner.failed.connect(lambda t, m, d: failures.append(m))
    with qtbot.waitSignal(w.runner.finished, timeout=60000):
        w.export(str(tmp_path), ["svg"], options=ExportOptions(scale_x=1.5))
    assert failures and "correction factor" in failures[0]
    assert not (tmp_path / "reconfig.svg").exists()
    for b in QApplication.topLevelWidgets():
        if isinstance(b, QMessageBox):
            b.close()


@pytest.mark.parametrize("paper, size_mm, scale_x", [("a4", (210.0, 297.0), 1.0), ("letter", (215.9, 279.4), 1.03)])
def test_print_at_true_scale_to_a_pdf_file(window, qtbot, tmp_path, paper, size_mm, scale_x):
    from pypdf import PdfReader

    from reconfig_gui.print_pages import setup_printer

    w = window
    d = ExportDialog(FORMATS, str(tmp_path), w, design=w.document.design)
    try:
        d.show()
        d.set_paper(paper)
        d.scale_x.setValue(scale_x)
        qtbot.waitUntil(lambda: d.plan is not None and d.plan.paper_mm == pytest.approx(size_mm), timeout=60000)
        from reconfig_gui.print_pages import plan_print

        # the printed tiles, and the scale check page first when some tile has no room
        full = plan_print(w.document.design, d.options())
        expected_pages = sum(1 for t in d.plan.tiles if t[3] is not None) + (full.pages[0].number == 0)
        printer = QPrinter(QPrinter.PrinterMode.HighResolution)
        printer.setOutputFormat(QPrinter.OutputFormat.PdfFormat)
        out = tmp_path / f"printed-{paper}.pdf"
        printer.setOutputFileName(str(out))
        setup_printer(printer, d.options())
        with qtbot.waitSignal(d.printed, timeout=120000) as sig:
            d.print_to(printer)
        assert sig.args[0] == expected_pages
    finally:
        d.reject()
    reader = PdfReader(str(out))
    assert len(reader.pages) == expected_pages
    with_square = [p for p, planned in zip(reader.pages, full.pages)
                   if planned.number == 0 or any(getattr(it, "role", "") == "test" for it in planned.items)]
    assert with_square
    for page in with_square[:3]:
        assert float(page.mediabox.width) / PT_PER_MM == pytest.approx(size_mm[0], abs=0.5)
        assert float(page.mediabox.height) / PT_PER_MM == pytest.approx(size_mm[1], abs=0.5)
        quads = stroked_quads_mm(page)
        ten = [q for q in quads if abs(q[1] - 100.0) < 0.8]  # the 10 cm square (down: no correction)
        inch4 = [q for q in quads if abs(q[1] - 101.6) < 0.4]
        assert ten, quads
        assert ten[0][0] == pytest.approx(100.0 * scale_x, abs=0.5)
        assert ten[0][1] == pytest.approx(100.0, abs=0.5)
        assert inch4 and inch4[0][0] == pytest.approx(101.6 * scale_x, abs=0.5)


def test_print_button_goes_through_the_print_dialog(window, qtbot, tmp_path):
    from pypdf import PdfReader
    from PySide6.QtPrintSupport import QPrintDialog

    w = window
    d = ExportDialog(FORMATS, str(tmp_path), w, design=w.document.design)
    out = tmp_path / "from-dialog.pdf"
    seen = {}

    def answer():
        dialog = QApplication.activeModalWidget()
        seen["dialog"] = type(dialog).__name__
        if isinstance(dialog, QPrintDialog):
            printer = dialog.printer()
            seen["paper"] = printer.pageLayout().fullRect().size().toTuple()
            # Qt's own (Unix) dialog writes its file field into the printer on accept
            names = [e for e in dialog.findChildren(QLineEdit) if e.objectName() == "filename"]
            seen["file field"] = bool(names)
            for e in names:
                e.setText(str(out))
            printer.setOutputFileName(str(out))
            dialog.accept()
        elif dialog is not None:
            dialog.reject()

    try:
        d.show()
        d.set_paper("a3")
        qtbot.waitUntil(lambda: d.plan is not None and d.plan.paper_mm == pytest.approx((297.0, 420.0)),
                        timeout=60000)
        assert d.print_button.isEnabled()
        QTimer.singleShot(200, answer)
        with qtbot.waitSignal(d.printed, timeout=120000):
            qtbot.mouseClick(d.print_button, Qt.MouseButton.LeftButton)
    finally:
        d.reject()
    assert seen["dialog"] == "QPrintDialog"
    assert seen["paper"] == pytest.approx((297.0, 420.0), abs=1.0)  # the dialog starts on the chosen paper
    reader = PdfReader(str(out))
    page = reader.pages[0]
    assert float(page.mediabox.width) / PT_PER_MM == pytest.approx(297.0, abs=0.5)
    assert any(abs(q[0] - 100) < 0.5 and abs(q[1] - 100) < 0.5 for q in stroked_quads_mm(page))
