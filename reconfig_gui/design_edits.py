"""The designer's edits, each turned into a new design pushed on the undo stack.

Settings, accept/reject/lock decisions, moved panel corners, a panel refit and a
hand-made candidate segment. The views only emit what the designer asked for; edits
that need the engine for more than a moment run in the window's worker.
"""

from __future__ import annotations

import dataclasses
import traceback
from typing import List

from engine import edits
from engine.errors import ReconfigError
from engine.model import Design
from engine.settings import METRES, SCHEMA, SHARE

from . import scene, undo
from .error_dialog import show_error
from .step_runner import with_reconstructions


class DesignEdits:
    def __init__(self, window):
        self.w = window

    def on_setting_changed(self, name: str, value) -> None:
        w = self.w
        design = w.document.design
        if design is None:
            w.settings = dataclasses.replace(w.settings, **{name: value})
            return
        new_settings = dataclasses.replace(design.settings, **{name: value})
        new = edits.with_settings(design, new_settings)
        undo.push(w.document, new, f"Set {setting_text(name, value, w.display_units)}", merge_key=name)

    def on_decision(self, row_ids: List[int], status: str) -> None:
        w = self.w
        design = w.document.design
        if design is None or w.runner.busy():
            return
        new = design
        try:
            for i in row_ids:
                r = w.rows[i]
                new = scene.with_decision(new, r.a, r.b, status)
        except ReconfigError as exc:
            show_error(w, "Cannot record the decision", str(exc), traceback.format_exc())
            return
        verb = {"accepted": "Accept", "rejected": "Reject", "locked": "Lock", "proposed": "Clear"}[status]
        pairs = ", ".join(f"A{w.rows[i].a}–B{w.rows[i].b}" for i in row_ids)
        undo.push(w.document, new, f"{verb} {pairs}")
        w.log.log(f"{verb} {pairs}")

    def on_corners_edited(self, panel_id: int, corners) -> None:
        w = self.w
        design = w.document.design
        if design is None or w.runner.busy():
            w.drawing.refresh()  # put the drawn corners back where the design has them
            return
        label = next((p.label for p in design.panels if p.id == panel_id), str(panel_id))
        w.runner.run(f"Edit panel {label}",
                     with_reconstructions(
                         lambda progress, cancel: edits.set_panel_corners(design, panel_id, corners)),
                     w.step_runner.unwrap(lambda new: undo.push(w.document, new, f"Move corners of panel {label}")))

    def on_refit(self, panel_id: int) -> None:
        w = self.w
        design = w.document.design
        if design is None or w.runner.busy():
            return
        label = next((p.label for p in design.panels if p.id == panel_id), str(panel_id))
        w.runner.run(f"Refit panel {label}",
                     with_reconstructions(lambda progress, cancel: edits.refit_panel(design, panel_id)),
                     w.step_runner.unwrap(lambda new: undo.push(w.document, new, f"Refit panel {label}")))

    def make_candidate_segment(self) -> None:
        """Add the selected patches as one candidate segment (engine in a worker; undoable)."""
        w = self.w
        design = w.document.design
        side, patches = w.selected_patches()
        if design is None or w.runner.busy():
            return
        if not patches:
            show_error(w, "No patches selected",
                       "Shift-click the patches of one garment in Patches mode first, then make the segment.")
            return
        before = len(scene.segments(design, side))

        def job(progress, cancel):
            progress(None, f"flattening patches {', '.join(map(str, patches))} of garment {side}")
            return edits.add_hand_segment(design, side, patches)

        def done(new: Design) -> None:
            segs = scene.segments(new, side)
            seg = next((g for g in segs if tuple(sorted(g.patches)) == tuple(patches)), segs[-1])
            what = "added" if len(segs) > before else "already a candidate; marked hand-made"
            undo.push(w.document, new, f"Make segment {side}{seg.id} from patches {patches}")
            w.log.log(f"hand-made segment {side}{seg.id} {what} (garment {side}, patches {patches}, "
                      f"area {w.display_units.area_text(seg.area)}); run Find matches to use it")
            w.statusBar().showMessage(f"Segment {side}{seg.id} {what}: run Find matches to use it.", 8000)
            w.clear_patch_selection()

        w.runner.run(f"Make candidate segment ({side}: patches {patches})", job, done)


def setting_text(name: str, value, units) -> str:
    """"Weight of corners = 0.35", "Most stretch of a patch = 6%", "Seam allowance = 1.2 cm":
    the undo history in the dock's words and units, not the field's name."""
    setting = SCHEMA.get(name)
    if setting is None:
        return f"{name.replace('_', ' ')} = {value}"
    if isinstance(value, bool):
        shown = "on" if value else "off"
    elif setting.unit == SHARE:
        shown = f"{100 * float(value):g}%"
    elif setting.unit == METRES:
        shown = units.length_text(float(value))
    else:
        shown = f"{value:g}" if isinstance(value, float) else str(value)
    return f"{setting.label} = {shown}"
