"""``reconfig export``: files written, exit codes."""

from __future__ import annotations

import pytest

from engine.cli import main
from engine.files.design_io import save_design
from export_fixtures import make_small_design
from export_pdfcheck import read, squares


@pytest.fixture
def design_file(tmp_path):
    path = tmp_path / "design.json"
    save_design(make_small_design(), path)
    return path


def test_every_format_exits_0_and_writes(tmp_path, design_file, capsys):
    for fmt in ("pdf-tiled", "pdf-sheet", "svg", "dxf", "assembly", "marker"):
        out = tmp_path / f"x-{fmt}.{'svg' if fmt == 'svg' else 'dxf' if fmt == 'dxf' else 'pdf'}"
        assert main(["export", str(design_file), "--format", fmt, "-o", str(out)]) == 0
        assert out.stat().st_size > 500
    assert "utilisation" in capsys.readouterr().out


def test_options_reach_the_file(tmp_path, design_file):
    out = tmp_path / "t.pdf"
    assert main(["export", str(design_file), "-f", "pdf-tiled", "-o", str(out), "--paper", "letter",
                 "--landscape", "--scale-x", "1.01", "--scale-y", "0.99", "--seam-allowance", "1.5"]) == 0
    page = read(out).pages[1]
    assert abs(float(page.mediabox.width) - 792) < 0.1
    assert any(abs(w - 101.0) < 0.1 and abs(h - 99.0) < 0.1 for w, h in squares(page, 100.0, 3))


def test_errors_exit_2_with_a_message(tmp_path, design_file, capsys):
    assert main(["export", str(tmp_path / "none.json"), "-f", "svg", "-o", str(tmp_path / "a.svg")]) == 2
    assert main(["export", str(design_file), "-f", "pdf-tiled", "-o", str(tmp_path / "a.pdf"), "--scale-x", "2"]) == 2
    assert main(["export", str(design_file), "-f", "svg", "-o", str(tmp_path / "no" / "a.svg")]) == 2
    err = capsys.readouterr().err
    assert "scale-x" in err and "does not exist" in err
    with pytest.raises(SystemExit) as exc:
        main(["export", str(design_file), "-f", "pdf-tiled", "-o", str(tmp_path / "a.pdf"), "--paper", "b5"])
    assert exc.value.code == 2


def test_cancelled_export_leaves_nothing_and_progress_is_reported(tmp_path):
    from engine.errors import Cancelled
    from engine.export import ExportOptions, export_design
    from engine.progress import CancelToken

    token = CancelToken()
    token.set()
    out = tmp_path / "x.svg"
    with pytest.raises(Cancelled):
        export_design(make_small_design(), "svg", out, ExportOptions(), cancel=token)
    assert list(tmp_path.iterdir()) == []
    seen = []
    result = export_design(make_small_design(), "svg", out, ExportOptions(), progress=lambda f, m: seen.append(f))
    assert result.paths == [str(out)] and out.exists() and seen[0] == 0.0 and seen[-1] == 1.0
    assert [p.name for p in tmp_path.iterdir()] == ["x.svg"]  # no temporary file left


def test_export_help_prints_the_print_scale_as_written():
    import contextlib
    import io

    from engine.cli import build_parser

    out = io.StringIO()
    with contextlib.redirect_stdout(out), pytest.raises(SystemExit):
        build_parser().parse_args(["export", "--help"])
    text = " ".join(out.getvalue().split())
    assert "Print PDFs at 100% / actual size" in text and "%%" not in text
