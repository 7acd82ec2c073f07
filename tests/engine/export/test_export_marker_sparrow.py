"""The marker nested by sparrow: valid (inside the fabric, gaps kept, 0/180 degree turns
only, never mirrored), shorter than bottom-left fill on irregular pieces, within its time
budget, cancellable, and falling back to bottom-left fill when sparrow fails or its result
fails the check. Each sparrow run here is 1-2 s on one worker."""

from __future__ import annotations

import threading
import time

import numpy as np
import pytest
from shapely.geometry import MultiPoint, Polygon

from engine.cli import main
from engine.files.design_io import save_design
from engine.errors import Cancelled, SettingsError
from engine.export import ExportOptions
from engine.export import marker_sparrow
from engine.export.layout import PlacedPiece
from engine.export.marker import best_marker, bottom_left_marker
from engine.export.marker_sparrow import SparrowFailed, marker_problems, nest_sparrow
from engine.export.pieces import PieceDrawing
from engine.progress import CancelToken
from export_fixtures import make_small_design
from export_pdfcheck import read

WIDTH, GAP = 1500.0, 10.0


def _piece(i: int, pts) -> PieceDrawing:
    """A piece whose cut line is ``pts`` (k, 2) mm moved to touch the axes."""
    p = np.asarray(pts, float)
    p = p - p.min(axis=0)
    return PieceDrawing(i, f"P{i}", p, p, [], [], [])


def convex_pieces(n: int = 12, seed: int = 1):
    """``n`` random convex pieces, 15-45 cm across and 15-60 cm long (hulls of 12 points):
    irregular enough that bottom-left fill leaves room sparrow finds."""
    rng = np.random.default_rng(seed)
    out = []
    for i in range(n):
        size = (rng.uniform(150, 450), rng.uniform(150, 600))
        pts = rng.uniform(0, 1, (12, 2)) * size
        out.append(_piece(i, np.asarray(MultiPoint([tuple(q) for q in pts]).convex_hull.exterior.coords)[:-1]))
    return out


def _same_up_to_translation(a: np.ndarray, b: np.ndarray) -> bool:
    return a.shape == b.shape and np.abs((a - a.min(axis=0)) - (b - b.min(axis=0))).max() < 1e-3


def assert_cuttable(marker, drawings, width=WIDTH, gap=GAP, mirror_ok=False):
    """Checked here with shapely, independently of marker_problems."""
    assert sorted(p.drawing.panel_id for p in marker.pieces) == sorted(d.panel_id for d in drawings)
    polys = [Polygon(p.cut_polygon()) for p in marker.pieces]
    for p, poly in zip(marker.pieces, polys):
        x0, y0, x1, y1 = poly.bounds
        assert x0 >= -0.1 and x1 <= width + 0.1 and y0 >= -0.1 and y1 <= marker.length + 0.1
        laid, cut = p.cut_polygon(), p.drawing.cut
        # the template as drawn or turned 180 degrees: grain (+y) parallel to the selvage
        assert _same_up_to_translation(laid, cut) or _same_up_to_translation(laid, -cut) or \
            (mirror_ok and p.mirror)
        assert mirror_ok or not p.mirror
    for i in range(len(polys)):
        for j in range(i):
            assert polys[i].distance(polys[j]) >= gap - 0.1


def test_sparrow_marker_is_cuttable_and_shorter_than_bottom_left_fill():
    drawings = convex_pieces()
    blf = bottom_left_marker(drawings, WIDTH, GAP, allow_mirror=False)
    sp = nest_sparrow(drawings, WIDTH, GAP, seconds=2, seed=0, workers=1)
    assert_cuttable(sp, drawings)
    assert_cuttable(blf, drawings)
    assert marker_problems(sp.pieces, WIDTH, GAP, sp.length) == []
    assert sp.length <= blf.length  # measured: 759 vs 879 mm (utilisation 0.75 vs 0.65)
    assert sp.utilisation == pytest.approx(sum(Polygon(d.cut).area for d in drawings) / (WIDTH * sp.length))
    # a narrower fabric is honoured too
    narrow = nest_sparrow(drawings, 900.0, GAP, seconds=1, seed=0, workers=1)
    assert_cuttable(narrow, drawings, width=900.0)
    assert narrow.length > sp.length


def test_short_time_limit_is_kept_and_progress_reported():
    seen = []
    t0 = time.monotonic()
    m = nest_sparrow(convex_pieces(), WIDTH, GAP, seconds=1, seed=0, workers=1,
                     progress=lambda f, msg: seen.append((f, msg)))
    elapsed = time.monotonic() - t0
    assert elapsed < 1 * 3 + 5  # a budget, not a race: sparrow stops about on time
    assert_cuttable(m, convex_pieces())
    fractions = [f for f, _ in seen]
    assert fractions[-1] == 1.0 and all(0.0 <= f <= 1.0 for f in fractions)
    assert fractions == sorted(fractions)  # elapsed time only grows
    assert any("so far" in msg for _, msg in seen[:-1])  # the best length while it works


def test_cancel_stops_waiting_at_once():
    token = CancelToken()
    threading.Timer(0.5, token.set).start()
    t0 = time.monotonic()
    with pytest.raises(Cancelled):
        nest_sparrow(convex_pieces(), WIDTH, GAP, seconds=3, seed=0, workers=1, cancel=token)
    assert time.monotonic() - t0 < 2.5  # the (unstoppable) solver finishes its 3 s in the background


def test_sparrow_failure_is_reported_as_sparrow_failed():
    # a piece longer across than the fabric: sparrow panics ("does not fit into the strip")
    with pytest.raises(SparrowFailed, match="sparrow failed"):
        nest_sparrow([_piece(0, [(0, 0), (800, 0), (800, 300), (0, 300)])], 500.0, GAP, seconds=1, workers=1)


def test_marker_problems_finds_overlaps_and_pieces_off_the_fabric():
    a, b = _piece(0, [(0, 0), (300, 0), (300, 300), (0, 300)]), _piece(1, [(0, 0), (200, 0), (100, 250)])
    pieces = [PlacedPiece(a, 0.0, 0.0), PlacedPiece(b, 305.0, 0.0), PlacedPiece(b, 1400.0, 0.0, rotate180=True)]
    problems = marker_problems(pieces, WIDTH, GAP, 300.0)
    assert len(problems) == 2
    assert "5.00 mm apart" in problems[1] and "outside the fabric" in problems[0]
    assert marker_problems(pieces[:1], WIDTH, GAP, 300.0) == []


def test_bottom_left_fill_is_kept_when_sparrow_fails_the_check(monkeypatch):
    drawings = convex_pieces(6)
    real = marker_sparrow.from_sparrow_frame

    def off_the_selvage(points, width, gap):  # every piece 40 cm further across: off the fabric
        return real(points, width, gap) + (400.0, 0.0)

    monkeypatch.setattr(marker_sparrow, "from_sparrow_frame", off_the_selvage)
    marker, notes, info = best_marker(drawings, WIDTH, GAP, False, seconds=1, workers=1)
    assert info["nester"] == "bottom-left fill" and "outside the fabric" in info["sparrow_error"]
    assert notes and "used bottom-left fill instead" in notes[0]
    assert marker.length == pytest.approx(info["bottom_left_length_mm"])
    assert_cuttable(marker, drawings)


def test_best_marker_uses_sparrow_when_shorter_and_zero_seconds_is_instant():
    drawings = convex_pieces()
    marker, notes, info = best_marker(drawings, WIDTH, GAP, True, seconds=2, workers=1)
    assert info["nester"] == "sparrow" and notes == [] and marker.method.startswith("sparrow")
    assert marker.length == info["sparrow_length_mm"] <= info["bottom_left_length_mm"]
    assert_cuttable(marker, drawings, mirror_ok=True)
    t0 = time.monotonic()
    quick, _, info0 = best_marker(drawings, WIDTH, GAP, True, seconds=0)
    assert info0["nester"] == "bottom-left fill" and info0["sparrow_length_mm"] is None
    assert quick.method == "bottom-left fill" and quick.length == info0["bottom_left_length_mm"]
    assert time.monotonic() - t0 < 10


def test_cli_marker_seconds_reaches_the_marker(tmp_path):
    design = tmp_path / "design.json"
    save_design(make_small_design(), design)
    out = tmp_path / "m.pdf"
    assert main(["export", str(design), "-f", "marker", "-o", str(out), "--marker-seconds", "0"]) == 0
    assert "Nested by bottom-left fill" in read(out).pages[0].extract_text()
    assert main(["export", str(design), "-f", "marker", "-o", str(out), "--marker-seconds", "-1"]) == 2
    with pytest.raises(SettingsError, match="marker time"):
        ExportOptions(marker_seconds=7200).validate()


def test_the_note_says_whether_more_time_could_help():
    from engine.export.marker import Marker, _longer_note

    tall, short = _piece(0, [(0, 0), (300, 0), (300, 500), (0, 500)]), _piece(1, [(0, 0), (300, 0), (150, 200)])
    at_longest = Marker([PlacedPiece(tall, 0, 0), PlacedPiece(short, 310, 0)], WIDTH, 500.0, GAP)
    stacked = Marker([PlacedPiece(tall, 0, 0), PlacedPiece(short, 0, 510)], WIDTH, 710.0, GAP)
    assert "already reaches the longest piece" in _longer_note(stacked, at_longest, 1)
    assert "more time" in _longer_note(Marker(stacked.pieces, WIDTH, 720.0, GAP), stacked, 1)


def test_export_reports_nesting_progress_and_a_cancel_while_nesting_writes_nothing(tmp_path):
    from engine.export import export_design
    from export_fixtures import make_design

    token, seen = CancelToken(), []

    def progress(fraction, message):
        seen.append((fraction, message))
        if "nesting the marker" in message:  # cancel once sparrow is at work
            token.set()

    t0 = time.monotonic()
    with pytest.raises(Cancelled):
        export_design(make_design(), "marker", tmp_path / "m.pdf", ExportOptions(marker_seconds=5),
                      progress=progress, cancel=token)
    assert time.monotonic() - t0 < 15  # bottom-left fill's three orders, then at most a poll of sparrow
    assert list(tmp_path.iterdir()) == []
    messages = [m for _, m in seen]
    assert any("bottom-left fill" in m for m in messages) and "nesting the marker" in messages[-1]
    assert [f for f, _ in seen] == sorted(f for f, _ in seen)
