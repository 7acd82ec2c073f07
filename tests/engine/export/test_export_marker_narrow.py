"""A piece nearly as wide as the fabric (or the tiled PDF's row) is still laid: the
marker's raster keeps room for the piece's grown mask."""

import dataclasses

import pytest

from engine.export import ExportOptions
from engine.export.marker import nest
from engine.export.pieces import piece_drawings
from export_fixtures import make_small_design


@pytest.mark.parametrize("slack_mm", [0.0, 0.5, 3.0, 7.0])
def test_a_piece_as_wide_as_the_fabric_is_laid(slack_mm):
    drawings = piece_drawings(make_small_design(), ExportOptions())
    widest = max(drawings, key=lambda d: d.size[0])
    # two of them: the second is placed against the first through the FFT correlation
    drawings = drawings + [dataclasses.replace(widest, panel_id=99, label="99")]
    width = widest.size[0] + slack_mm
    marker = nest(drawings, width, 10.0, allow_mirror=False, allow_turn=False)
    assert len(marker.pieces) == len(drawings)
    for p in marker.pieces:
        assert -1e-6 <= p.x and p.x + p.drawing.size[0] <= width + 1e-6
