"""Redrawing the window from the current design: both 3D views in the chosen mode, the
docks, the out-of-date label and the title.

``refresh`` runs on every ``document.changed``; views never change the design, so this
is the one place that turns a design into what is shown.
"""

from __future__ import annotations

from typing import Dict

import numpy as np

from . import messages, scene, steps
from . import units as units_module


class Drawing:
    def __init__(self, window):
        self.w = window
        self._shown: Dict[str, tuple] = {}  # side -> (mesh identity, mode) last drawn
        self._pair_colors: Dict[tuple, int] = {}  # (seg_a, seg_b) -> colour, see scene.with_stable_colors
        self._warned: Dict[str, int] = {}  # side -> id of the garment whose missing full mesh was logged

    def refresh(self) -> None:
        w = self.w
        design = w.document.design
        if design is not None:
            w.garments = {"A": design.garment_a, "B": design.garment_b}
        w.rows = scene.with_stable_colors(scene.rows(design), self._pair_colors)
        stale = steps.stale(design)
        w.settings_panel.show_settings(design.settings if design else w.settings)
        w.settings_panel.show_stale(stale)
        w.match_table.set_design(design, w.rows, stale=bool(stale & {steps.DECOMPOSE, steps.MATCH}))
        chosen = w.match_table.selected_rows()  # the table keeps the selected pairs
        w.links.selected_row = chosen[0] if chosen else -1
        w.panel_canvas.show_design(design, scene.by_color(w.rows))
        w.panel_canvas.highlight_row(design, scene.by_color(w.rows), w.links.canvas_row())
        w.metrics_panel.show_design(design, w.display_units)
        if stale:
            names = ", ".join(steps.TITLES[s] for s in steps.ORDER if s in stale)
            w.stale_label.setText(f"Out of date (settings changed): {names}")
            w.stale_label.show()
        else:
            w.stale_label.hide()
        if w.mode not in scene.available_modes(design):
            w.mode = scene.INPUT
            w.act_mode[scene.INPUT].setChecked(True)
        self.draw_views()
        self.show_connector_seams()
        w.update_actions()
        w.update_title()

    def show_connector_seams(self, *_) -> None:
        """View > Seams: each garment's seams on its view, sewn once or with a connector
        (engine/reconfiguration); nothing when off or before the panels are fitted."""
        from .connector_seams import connector_seam_paths

        w = self.w
        design = w.document.design
        on = w.act_seams.isChecked()
        paths = connector_seam_paths(design) if on and design is not None else {}
        for side, view in w.views.items():
            if view.has_mesh() and (paths.get(side) or view.seam_paths()):
                view.set_seam_paths(paths.get(side, []))

    def draw_views(self) -> None:
        w = self.w
        design = w.document.design
        # Designs are immutable, so a reconstruction stays valid for its design; keep the
        # last few (undo and redo move between recent designs) and drop the rest.
        keys = list(w._recon_cache)
        for k in keys[:-12]:
            if k[0] != id(design):
                del w._recon_cache[k]
        refit = False  # a new garment in a view: both cameras are fitted again, at one scale
        for side, view in w.views.items():
            g = w.garments[side]
            if g is None:
                if view.has_mesh():
                    view.clear()
                view.set_title(f"Garment {side}: none (File > Open garment {side})")
                continue
            mode = w.mode
            full = w.act_full_excess.isChecked()
            failed = ""
            try:
                if design is None:
                    verts, faces, rgb, keys = scene.input_mesh(g)
                else:
                    verts, faces, rgb, keys = scene.mesh_for(design, side, mode, w.rows, w._recon_cache,
                                                             full_excess=full)
            except Exception as exc:  # a failed reconstruction must not blank the window...
                failed = messages.plain(str(exc)) or type(exc).__name__
                w.log.log(f"garment {side}: cannot show {scene.MODE_TITLES[mode].lower()} ({failed})")
                mode = scene.INPUT
                verts, faces, rgb, keys = scene.input_mesh(g)
            # ...nor pass for one: the title and the status bar say it failed
            w.view_errors[side] = failed
            # A garment worked on as a remeshed copy is shown on its file's full mesh, each
            # full face coloured (and picked) as the working face under it.
            face_map = None
            if mode != scene.RECONSTRUCTION:
                verts, faces, rgb, keys, face_map = scene.on_full_mesh(g, verts, faces, rgb, keys)
            # Same mesh as last time: recolour only; another mesh (another garment, a
            # reconstruction of another design, or the layout's smoothed cut of the input
            # after Decompose, whose vertices differ): rebuild, reframe for a new garment.
            identity = (id(g), id(design) if mode == scene.RECONSTRUCTION else None, len(faces), id(verts))
            previous = self._shown.get(side)
            if previous is None or previous[0] != identity or not view.has_mesh():
                new_garment = previous is None or previous[0][0] != id(g)
                view.show_mesh(verts, faces, rgb, keys, reset_camera=new_garment, face_map=face_map)
                refit = refit or new_garment
            else:
                view.set_colors(rgb, keys)
            self._shown[side] = (identity, mode)
            selected = w.links.selected_row
            if selected >= 0 and selected < len(w.rows):
                view.highlight([selected])
            self._show_reconstruction_extras(side, view, design, mode, full)
            remeshed = self._remeshed_note(side, g, face_map)
            if failed:
                view.set_title(f"{side}: {g.name} — {scene.MODE_TITLES[w.mode]} failed, showing the input")
                w.statusBar().showMessage(f"Reconstruction of garment {side} failed: {failed}")
            else:
                what = scene.MODE_TITLES[mode]
                if mode == scene.RECONSTRUCTION:
                    what += ", whole panels" if full else ", as worn"
                view.set_title(f"{side}: {g.name} — {what} ({remeshed or f'{g.n_faces} faces'})")
        if refit:
            w.reset_cameras()
        w.links.drop_stale_selection(design)
        w.links.show_patch_selection()
        self._show_hand_made()
        w.links.redescribe_hovered()

    def _remeshed_note(self, side: str, g, face_map) -> str:
        """The face counts for the title of a garment worked on as a remeshed copy ("" for
        a garment that is its file's own mesh); when its full mesh cannot be read again,
        the log says why, once per garment."""
        if not getattr(g, "source_faces", 0):
            return ""
        if face_map is not None:
            return f"{len(face_map)} faces, the method's {g.n_faces}-face working copy carried back"
        surface = scene.full_surface(g)
        if surface is not None and not surface.available and self._warned.get(side) != id(g):
            self._warned[side] = id(g)
            self.w.log.log(f"garment {side}: {surface.message}")
        return f"{g.n_faces} faces, remeshed from {g.source_faces}" + (
            "" if surface is None or surface.available else "; full mesh not found")

    def _show_hand_made(self) -> None:
        w = self.w
        design = w.document.design
        for side, view in w.views.items():
            groups = []
            if design is not None and w.mode in (scene.PATCHES, scene.SEGMENTS):
                groups = [np.asarray(seg.flattening.faces) for seg in scene.segments(design, side)
                          if getattr(seg, "hand_made", False)]
            if view.has_mesh() and (groups or view.outlines()):
                view.set_outlines(groups)

    def _show_reconstruction_extras(self, side: str, view, design, mode: str, full: bool) -> None:
        """In the reconstruction view: the input garment as a ghost (gaps in red) and each
        panel's number on it; in the other views neither."""
        if mode != scene.RECONSTRUCTION or design is None:
            if view.has_ghost() or view.labels():
                view.set_ghost(None)
                view.set_labels(None)
                view.plotter.render()
            return
        gv, gf, grgb, labels = scene.reconstruction_extras(design, side, self.w._recon_cache, full)
        view.set_ghost(gv, gf, grgb)
        view.set_labels(labels)
        view.plotter.render()

    def set_mode(self, mode: str) -> None:
        w = self.w
        if mode not in scene.available_modes(w.document.design):
            mode = scene.INPUT
        w.mode = mode
        w.act_mode[mode].setChecked(True)
        self.draw_views()

    def full_excess_toggled(self, on: bool) -> None:
        self.w.qsettings.setValue("view/full_excess", "true" if on else "false")
        if self.w.mode == scene.RECONSTRUCTION:
            self.draw_views()

    def set_display_units(self, name: str) -> None:
        w = self.w
        w.display_units = units_module.get(name)
        units_module.save(w.qsettings, w.display_units)
        w.act_units[w.display_units.name].setChecked(True)
        w.settings_panel.set_units(w.display_units)
        w.match_table.set_units(w.display_units)
        w.panel_canvas.set_units(w.display_units)
        self.refresh()
