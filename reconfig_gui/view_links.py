"""What links the two 3D views, the match table and the panel canvas to each other.

A click or hover in one place shows in the others: a picked face selects its match in
the table, the table's selection lights up both views and the canvas, a seam hovered on
the canvas lights the panels it joins, linked cameras turn together. Also the patch
selection (shift-click in Patches mode) and the hover text in the status bar.
"""

from __future__ import annotations

from typing import Dict

import numpy as np
from PySide6.QtGui import QCursor
from PySide6.QtWidgets import QToolTip

from . import camera_scale, scene

SIDES = ("A", "B")


class ViewLinks:
    def __init__(self, window):
        self.w = window
        self.selected_row = -1
        # The designer's patch selection (shift-click in Patches mode): one garment at a time.
        self.patch_selection: Dict[str, set] = {"A": set(), "B": set()}
        self._selection_layouts: Dict[str, object] = {"A": None, "B": None}
        self.hover_text = ""
        self._hovered = None  # (side, face) the mouse rests on
        self._syncing_cameras = False

    # -- picking and the selected match
    def on_face_picked(self, side: str, face: int, key: int) -> None:
        if self.w.mode == scene.PATCHES:  # a plain click starts a new patch selection
            patch = self.patch_of(side, face)
            self._set_patch_selection(side, set() if patch < 0 else {patch})
        if key >= 0:
            self.w.match_table.select_row(key)
        else:
            self.w.match_table.select_row(-1)
            self.on_row_selected(-1)

    def on_row_selected(self, row: int) -> None:
        w = self.w
        self.selected_row = row
        for view in w.views.values():
            view.highlight(None if row < 0 else [row])
        w.panel_canvas.highlight_row(w.document.design, scene.by_color(w.rows), self.canvas_row())

    def canvas_row(self) -> int:
        """The selected row as the panel canvas numbers rows: by colour (scene.by_color),
        since the canvas colours a panel by its row number."""
        rows = self.w.rows
        if not 0 <= self.selected_row < len(rows):
            return -1
        return scene.color_id(rows[self.selected_row], self.selected_row)

    def on_seam_hovered(self, side: str, label: str, panel_id: int, other: int) -> None:
        """A seam hovered on the canvas lights up the two panels it joins in that
        garment's view; leaving it gives the view back the selected match."""
        view = self.w.views.get(side)
        design = self.w.document.design
        if view is None or design is None:
            return
        if not label:
            view.highlight(None if self.selected_row < 0 else [self.selected_row])
            return
        rows = scene.panel_rows(design, self.w.rows)
        ids = [p.id for p in design.panels]
        keys = [int(rows[ids.index(pid)]) for pid in (panel_id, other) if pid in ids and rows[ids.index(pid)] >= 0]
        view.highlight(keys or None)

    def on_panel_clicked(self, panel_id: int) -> None:
        """A panel clicked on the canvas selects its match: in the table, and through
        the table's selection in both views and on the canvas."""
        design = self.w.document.design
        if design is None:
            return
        ids = [p.id for p in design.panels]
        if panel_id not in ids:
            return
        row = int(scene.panel_rows(design, self.w.rows)[ids.index(panel_id)])
        self.w.match_table.select_row(row)
        if row < 0:
            self.w.statusBar().showMessage("This panel's match is no longer in the table.", 5000)

    # -- patch selection
    def patch_of(self, side: str, face: int) -> int:
        design = self.w.document.design
        lay = scene.layout(design, side) if design is not None else None
        if lay is None or not (0 <= face < len(lay.face_patch)):
            return -1
        return int(lay.face_patch[face])

    def on_face_shift_picked(self, side: str, face: int) -> None:
        """Shift-click: add the patch under the mouse to the selection, or take it out."""
        if self.w.mode != scene.PATCHES:
            self.w.statusBar().showMessage("Shift-click selects patches in Patches mode (View > Patches).", 5000)
            return
        patch = self.patch_of(side, face)
        if patch < 0:
            return
        chosen = set(self.patch_selection[side])
        chosen.symmetric_difference_update({patch})
        self._set_patch_selection(side, chosen)

    def select_patches(self, side: str, patches) -> None:
        self._set_patch_selection(side, {int(p) for p in patches})

    def _set_patch_selection(self, side: str, patches: set) -> None:
        other = "B" if side == "A" else "A"
        self.patch_selection = {side: set(patches), other: set()}
        design = self.w.document.design
        for s in SIDES:
            self._selection_layouts[s] = scene.layout(design, s) if design is not None else None
        self.show_patch_selection()
        self.w.update_actions()
        chosen = sorted(patches)
        if chosen:
            self.w.statusBar().showMessage(f"Garment {side}: patches {', '.join(map(str, chosen))} selected "
                                           "(shift-click adds or removes; Make candidate segment adds them)", 8000)

    def clear_patch_selection(self) -> None:
        self._set_patch_selection("A", set())

    def selected_patches(self):
        for s in SIDES:
            if self.patch_selection[s]:
                return s, sorted(self.patch_selection[s])
        return None, []

    def drop_stale_selection(self, design) -> None:
        """A selection belongs to the patches it was made on: a new decomposition drops it."""
        for side in SIDES:
            if self.patch_selection[side] and (design is None or scene.layout(design, side)
                                               is not self._selection_layouts[side]):
                self.patch_selection[side] = set()

    def show_patch_selection(self) -> None:
        w = self.w
        design = w.document.design
        for side, view in w.views.items():
            if not view.has_mesh():
                continue
            faces = np.zeros(0, dtype=np.int64)
            lay = scene.layout(design, side) if design is not None else None
            if w.mode == scene.PATCHES and lay is not None and self.patch_selection[side]:
                faces = np.flatnonzero(np.isin(lay.face_patch, sorted(self.patch_selection[side])))
            if len(faces) or len(view.marked_faces()):
                view.mark_faces(faces)

    # -- hover
    def describe_face(self, side: str, face: int, key: int) -> str:
        w = self.w
        design = w.document.design
        g = w.garments.get(side)
        if g is None or face < 0:
            return ""
        parts = [f"Garment {side}"]
        patch = self.patch_of(side, face)
        if patch >= 0 and w.mode == scene.PATCHES:
            lay = scene.layout(design, side)
            area = float(g.face_areas()[lay.face_patch == patch].sum())
            parts.append(f"patch {patch}: area {w.display_units.area_text(area)}")
        if design is not None and 0 <= key < len(w.rows):
            r = w.rows[key]
            seg_id = r.a if side == "A" else r.b
            segs = scene.segments(design, side)
            area = segs[seg_id].area if 0 <= seg_id < len(segs) else float("nan")
            parts.append(f"match {key + 1} (A{r.a}–B{r.b}, {r.status}): segment {side}{seg_id}, "
                         f"area {w.display_units.area_text(area)}, shape difference {r.distance:.3f}")
        elif design is not None and w.mode != scene.INPUT:
            parts.append("not in any match")
        if len(parts) == 1:
            parts.append(f"face {face}")
        return " · ".join(parts)

    def on_face_hovered(self, side: str, face: int, key: int) -> None:
        self._hovered = (side, face) if face >= 0 else None
        text = self.describe_face(side, face, key)
        self.hover_text = text
        view = self.w.views[side]
        if text:
            self.w.statusBar().showMessage(text, 10000)
            QToolTip.showText(QCursor.pos(), text, view.plotter.interactor)
        else:
            self.w.statusBar().clearMessage()
            QToolTip.hideText()

    def redescribe_hovered(self) -> None:
        """After a redraw the mouse still rests on a face: say what it is in the new mode / design."""
        hovered = self._hovered
        views = self.w.views
        if hovered is not None and views[hovered[0]].has_mesh():
            side, face = hovered
            self.hover_text = self.describe_face(side, face, views[side].key_of(face))
            if self.hover_text:
                self.w.statusBar().showMessage(self.hover_text, 10000)

    # -- cameras
    def link_cameras_toggled(self, on: bool) -> None:
        if on:
            self.on_camera_changed("A")

    def on_camera_changed(self, side: str) -> None:
        w = self.w
        if not w.act_link_cameras.isChecked() or self._syncing_cameras or w._closing:
            return
        other = "B" if side == "A" else "A"
        self._syncing_cameras = True
        try:
            w.views[other].follow_camera(w.views[side])
        finally:
            self._syncing_cameras = False

    def reset_cameras(self) -> None:
        w = self.w
        self._syncing_cameras = True
        try:
            for view in w.views.values():
                if view.has_mesh():
                    view.reset_camera()
            if not w.act_fit_each.isChecked():
                camera_scale.match_scale(list(w.views.values()))
            for view in w.views.values():
                view.plotter.render()
        finally:
            self._syncing_cameras = False

    def fit_each_toggled(self, on: bool) -> None:
        self.w.qsettings.setValue("view/fit_each", "true" if on else "false")
        self.reset_cameras()
