"""The undo history names a setting change in the dock's words and units."""

from reconfig_gui import units
from reconfig_gui.design_edits import setting_text


def test_setting_changes_read_as_the_dock_shows_them():
    cm = units.UNITS["cm"]
    assert setting_text("lam", 0.35, cm) == "Weight of corners = 0.35"
    assert setting_text("max_stretch", 0.06, cm) == "Most stretch of a patch = 6%"
    assert setting_text("seam_allowance", 0.012, cm) == "Seam allowance = 1.2 cm"
    assert setting_text("allow_mirror", False, cm) == "Panels may be turned over = off"
    assert setting_text("patches_a", 24, cm) == "Patches in garment A = 24"
