"""Hand-made designs for the assembly, reconfiguration, export and GUI tests: a flat sheet
cut in two (``_design``: regions that are exact rectangles, W by H), sewn the same way in
both garments (``_sheet_same_in_both``: permanent) or turned over in B
(``_sheet_switching``: switching), with their assembly plans."""

import copy

import numpy as np

from engine.assembly.plan import assembly_plan
from engine.model import Design, Panel, Placement
from panel_fixtures import split_sheet

W, H = 0.4, 0.6
HALF = np.array([[0, 0], [W / 2, 0], [W / 2, H], [0, H]])


def _design(height_right=H):
    g, uv, face_patch, segs = split_sheet(W, H)
    segs_b = [type(s)(s.id, "B", s.patches, s.flattening) for s in segs]
    right = HALF.copy()
    right[2:, 1] = height_right
    left_panel = Panel(0, "1", HALF.copy(), 0, 0, Placement(False, 0.0, (0.0, 0.0)),
                       Placement(True, 0.0, (W / 2, 0.0)))  # face down in garment B
    right_panel = Panel(1, "2", right, 1, 1, Placement(False, 0.0, (W / 2, 0.0)),
                        Placement(False, np.pi, (W, height_right)))  # upside down in B
    return Design(g, g, segments_a=segs, segments_b=segs_b, panels=[left_panel, right_panel])


def _planned(design):
    design.assembly = {g: assembly_plan(design, g) for g in ("A", "B")}
    return design


def _sheet_same_in_both():
    """The sheet sewn into B exactly as into A: one seam, the same stretches."""
    d = _design()
    for p in d.panels:
        p.placement_b = copy.deepcopy(p.placement_a)
    return _planned(d)


def _sheet_switching():
    """B has the left panel face down and the right one upside down: in B the cut is
    sewn along the panels' other long edges."""
    return _planned(_design())


def _sheet_slid(left: float, right: float):
    """The sheet sewn into B along the same cut as A, but with the left and right panels
    sitting ``left`` and ``right`` metres higher on their regions in B: B's seam runs on
    the same edges of the panels, slid along them."""
    d = _design()
    for p, dy in zip(d.panels, (left, right)):
        tx, ty = p.placement_a.translation
        p.placement_b = Placement(False, 0.0, (tx, ty + dy))
    return _planned(d)
