"""A 3D view of one garment: a pyvistaqt QtInteractor plus a title.

The view knows nothing of designs: it shows a triangle mesh with one colour per face and
a per-face integer "key" (what a face belongs to in the current mode: a patch, a match,
a panel). A click without drag picks a face and emits its key, so the window can map
it back to a match whatever the mode.
"""

from __future__ import annotations

from typing import Iterable, Optional

import numpy as np
import pyvista as pv
import vtk
from pyvistaqt import QtInteractor
from PySide6.QtCore import QPoint, Qt, QTimer, Signal
from PySide6.QtWidgets import QLabel, QSizePolicy, QVBoxLayout, QWidget

from . import colors

# A press and release closer than this (pixels) is a click, not a camera drag.
CLICK_TOLERANCE = 4
# The mouse must rest this long (ms) before the face under it is picked for the hover text.
HOVER_DELAY_MS = 120
# Faces of the designer's patch selection are tinted towards this colour.
SELECTION_RGB = np.array([255, 236, 64], dtype=float)
SELECTION_TINT = 0.75


class GarmentView(QWidget):
    """One garment viewport. Call :meth:`close_view` before the window goes away."""

    face_picked = Signal(int, int)  # face id, its key (-1: none)
    face_shift_picked = Signal(int)  # shift-click: face id (-1: none), to extend a selection
    face_hovered = Signal(int, int)  # the face the mouse rests on and its key; (-1, -1) when none
    context_requested = Signal(QPoint)  # right click without drag, at this global position
    camera_changed = Signal()  # after a render whose camera differs from the last one

    def __init__(self, title: str, parent: Optional[QWidget] = None):
        super().__init__(parent)
        self._title = QLabel(title)
        self._title.setAlignment(Qt.AlignmentFlag.AlignCenter)
        self._title.setStyleSheet("font-weight: bold; padding: 2px;")
        # The title must not set the view's minimum width: two long garment names made
        # the window wider than a 1280 px screen. It is elided to the view's width instead.
        self._title.setSizePolicy(QSizePolicy.Policy.Ignored, QSizePolicy.Policy.Preferred)
        self._full_title = title
        # auto_update=False: no 5 fps render timer; we render when something changes.
        self.plotter = QtInteractor(self, auto_update=False)
        self.plotter.set_background(colors.BACKGROUND)
        layout = QVBoxLayout(self)
        layout.setContentsMargins(0, 0, 0, 0)
        layout.setSpacing(0)
        layout.addWidget(self._title)
        layout.addWidget(self.plotter.interactor, 1)

        self._mesh: Optional[pv.PolyData] = None
        self._base_rgb: Optional[np.ndarray] = None
        self._keys: Optional[np.ndarray] = None
        self._highlight: Optional[set] = None
        self._marked: Optional[np.ndarray] = None  # faces of the patch selection (the method's ids)
        self._face_map: Optional[np.ndarray] = None  # shown face -> method face (see show_mesh)
        self._method_keys: Optional[np.ndarray] = None  # key of each method face, from _keys
        self._outlines: list = []  # face arrays whose boundary is drawn as a line
        self._press = None
        self._right_press = None
        self._closed = False
        self._picker = vtk.vtkCellPicker()
        self._picker.SetTolerance(0.0005)
        self._hover_xy = None
        self._hover_face = -1
        self._hover_timer = QTimer(self)
        self._hover_timer.setSingleShot(True)
        self._hover_timer.setInterval(HOVER_DELAY_MS)
        self._hover_timer.timeout.connect(self._hover_pick)
        self._last_camera = None
        self.plotter.iren.add_observer("LeftButtonPressEvent", self._on_press)
        self.plotter.iren.add_observer("LeftButtonReleaseEvent", self._on_release)
        self.plotter.iren.add_observer("RightButtonPressEvent", self._on_right_press)
        self.plotter.iren.add_observer("RightButtonReleaseEvent", self._on_right_release)
        self.plotter.iren.add_observer("MouseMoveEvent", self._on_move)
        self.plotter.iren.add_observer("LeaveEvent", self._on_leave)
        self.plotter.render_window.AddObserver("EndEvent", self._on_rendered)

    # -- content -------------------------------------------------------------------
    def set_title(self, text: str) -> None:
        self._full_title = text
        self._title.setToolTip(text)
        self._elide_title()

    def _elide_title(self) -> None:
        room = max(self.width() - 8, 20)
        self._title.setText(self._title.fontMetrics().elidedText(self._full_title, Qt.TextElideMode.ElideRight, room))

    def resizeEvent(self, event) -> None:
        super().resizeEvent(event)
        self._elide_title()

    def title(self) -> str:
        return self._full_title

    def has_mesh(self) -> bool:
        return self._mesh is not None

    def show_mesh(self, vertices: np.ndarray, faces: np.ndarray, face_rgb: np.ndarray,
                  face_keys: Optional[np.ndarray] = None, reset_camera: bool = False,
                  face_map: Optional[np.ndarray] = None) -> None:
        """Show a mesh: vertices (n, 3), faces (m, 3), face_rgb (m, 3) uint8, face_keys (m,).

        face_map: (m,) int64, the face of the method's mesh each shown face stands for, when
        the view shows a garment's full mesh in place of the working copy the method used
        (engine.mesh.transfer); None: the shown faces are the method's. Face ids in and
        out of the view (picks, hovers, marks, outlines, key_of, face_center) are always
        the method's, so the window works the same on either mesh."""
        first = self._mesh is None
        faces = np.asarray(faces, dtype=np.int64)
        self._face_map = None if face_map is None else np.asarray(face_map, dtype=np.int64)
        self._method_keys = None
        self._mesh = pv.PolyData.from_regular_faces(np.asarray(vertices, dtype=float), faces)
        self._base_rgb = np.asarray(face_rgb, dtype=np.uint8)
        self._keys = (np.full(len(faces), -1, dtype=np.int64) if face_keys is None
                      else np.asarray(face_keys, dtype=np.int64))
        self._highlight = None
        self._marked = None
        self._outlines = []
        self._hover_face = -1
        self._draw()
        if first or reset_camera:
            self.reset_camera()
        self.plotter.render()

    def set_colors(self, face_rgb: np.ndarray, face_keys: Optional[np.ndarray] = None) -> None:
        """Recolour the current mesh (same faces)."""
        if self._mesh is None:
            return
        self._base_rgb = np.asarray(face_rgb, dtype=np.uint8)
        if face_keys is not None:
            self._keys = np.asarray(face_keys, dtype=np.int64)
            self._method_keys = None
        self._highlight = None
        self._draw()
        self.plotter.render()

    def highlight(self, keys: Optional[Iterable[int]]) -> None:
        """Fade every face whose key is not in ``keys``; None shows all colours again."""
        self._highlight = None if keys is None else set(int(k) for k in keys)
        if self._mesh is not None:
            self._draw()
            self.plotter.render()

    def highlighted(self) -> Optional[set]:
        return self._highlight

    def mark_faces(self, faces: Optional[Iterable[int]]) -> None:
        """Tint ``faces`` (the designer's patch selection); None or empty: no tint."""
        arr = None if faces is None else np.asarray(list(faces), dtype=np.int64)
        self._marked = arr if arr is not None and len(arr) else None
        if self._mesh is not None:
            self._draw()
            self.plotter.render()

    def marked_faces(self) -> np.ndarray:
        return np.zeros(0, dtype=np.int64) if self._marked is None else self._marked.copy()

    def set_outlines(self, groups: Iterable[np.ndarray]) -> None:
        """Draw the boundary of each face group (hand-made segments) as a dark line."""
        self._outlines = [np.asarray(g, dtype=np.int64) for g in groups if len(g)]
        if self._mesh is not None:
            self._draw_outlines()
            self.plotter.render()

    def outlines(self) -> list:
        return list(self._outlines)

    # -- reconstruction extras: the input as a ghost, panel numbers -----------------
    def set_ghost(self, vertices=None, faces=None, face_rgb=None, opacity: float = 0.22) -> None:
        """A faint, unpickable copy of a mesh behind the main one (None: no ghost). Its
        depth is pushed back (polygon offset) so where it coincides with the main mesh
        the main mesh always wins: no flicker."""
        self.plotter.remove_actor("ghost", render=False)
        self._ghost = None
        if vertices is None:
            return
        mesh = pv.PolyData.from_regular_faces(np.asarray(vertices, float), np.asarray(faces, np.int64))
        mesh.cell_data["rgb"] = np.asarray(face_rgb, np.uint8)
        actor = self.plotter.add_mesh(mesh, scalars="rgb", rgb=True, name="ghost", opacity=opacity,
                                      pickable=False, reset_camera=False, render=False, smooth_shading=False)
        mapper = actor.GetMapper()
        mapper.SetResolveCoincidentTopologyToPolygonOffset()
        mapper.SetRelativeCoincidentTopologyPolygonOffsetParameters(4.0, 8.0)
        self._ghost = mesh

    def set_labels(self, labels=None) -> None:
        """[(text, (x, y, z))] drawn at their points, hidden where the garment covers
        them (None or []: no labels)."""
        self.plotter.remove_actor("labels-labels", render=False)  # pyvista adds "-labels"
        self._labels = list(labels or [])
        if not self._labels:
            return
        pts = np.array([p for _, p in self._labels], float)
        self.plotter.add_point_labels(pts, [t for t, _ in self._labels], name="labels", font_size=14, bold=True,
                                      text_color="#111111", shape_color="#ffffff", shape_opacity=0.75,
                                      show_points=False, always_visible=False, pickable=False,
                                      reset_camera=False, render=False, margin=2)

    def labels(self) -> list:
        return list(getattr(self, "_labels", []))

    def has_ghost(self) -> bool:
        return getattr(self, "_ghost", None) is not None

    def set_layers(self, mesh: bool = True, ghost: bool = True, labels: bool = True) -> None:
        """Show or hide the main mesh, the ghost and the labels (the tests compare what
        each covers on screen). Renders."""
        actors = self.plotter.renderer.actors
        for name, on in (("garment", mesh), ("ghost", ghost), ("labels-labels", labels)):
            if name in actors:
                actors[name].SetVisibility(bool(on))
        self.plotter.render()

    def clear(self) -> None:
        self._ghost = None
        self._labels = []
        self.plotter.clear()
        self._mesh = self._base_rgb = self._keys = None
        self._face_map = self._method_keys = None
        self._marked = None
        self._outlines = []
        self.plotter.render()

    def reset_camera(self) -> None:
        """Front view, y up, the whole garment in frame (rendered by the caller)."""
        # Garments are y-up: look at the front, head up.
        # render=False: each render costs a frame; the caller renders once at the end.
        self.plotter.renderer.view_xy(render=False)
        self.plotter.renderer.reset_camera(render=False)

    def _draw(self) -> None:
        rgb = self._base_rgb.copy()
        if self._highlight is not None:
            chosen = np.isin(self._keys, list(self._highlight))
            fade = (rgb[~chosen].astype(float) * (1 - colors.HIGHLIGHT_DIM)
                    + 255 * colors.HIGHLIGHT_DIM)
            rgb[~chosen] = fade.round().astype(np.uint8)
        if self._marked is not None:
            m = self._shown_faces(self._marked)
            m = m[(m >= 0) & (m < len(rgb))]
            rgb[m] = (rgb[m].astype(float) * (1 - SELECTION_TINT)
                      + SELECTION_RGB * SELECTION_TINT).round().astype(np.uint8)
        self._mesh.cell_data["rgb"] = rgb
        # name= replaces the previous actor; keeping the camera where the designer put it.
        self.plotter.add_mesh(self._mesh, scalars="rgb", rgb=True, name="garment",
                              show_edges=False, smooth_shading=False, reset_camera=False,
                              pickable=True, render=False)
        self._draw_outlines()

    def _boundary(self, groups) -> Optional[pv.PolyData]:
        """The boundary edges of each face group, merged into one line mesh (None if none)."""
        lines = []
        for group in groups:
            group = self._shown_faces(group)
            group = group[(group >= 0) & (group < self._mesh.n_cells)]
            if not len(group):
                continue
            edges = self._mesh.extract_cells(group).extract_feature_edges(
                boundary_edges=True, feature_edges=False, manifold_edges=False, non_manifold_edges=False)
            if edges.n_points:
                lines.append(edges)
        if not lines:
            return None
        return lines[0].merge(lines[1:]) if len(lines) > 1 else lines[0]

    def _draw_outlines(self) -> None:
        """Hand-made segments: a dark line; the patch selection: a white line over its
        tint (the tint alone can vanish on a patch of a similar colour)."""
        for name, groups, colour, width in (("outlines", self._outlines, colors.OUTLINE, 4),
                                            ("selection", [] if self._marked is None else [self._marked],
                                             colors.SELECTION_OUTLINE, 5)):
            self.plotter.remove_actor(name, render=False)
            lines = self._boundary(groups) if self._mesh is not None and groups else None
            if lines is not None:
                self.plotter.add_mesh(lines, color=colour, line_width=width, name=name, pickable=False,
                                      reset_camera=False, render=False)

    def set_seam_paths(self, paths) -> None:
        """Draw seams on the garment: [(label, kind, (k, 3) points)], kind "permanent"
        (thin, dark) or "connector" (thick, red); [] removes them."""
        self._seam_paths = list(paths)
        for kind, colour, width in (("permanent", colors.SEAM_PERMANENT, 3), ("connector", colors.SEAM_CONNECTOR, 6)):
            name = f"seams_{kind}"
            self.plotter.remove_actor(name, render=False)
            lines = [pv.lines_from_points(np.asarray(p, float))
                     for _, k, p in self._seam_paths if k == kind and len(p) > 1]
            if lines:
                mesh = lines[0].merge(lines[1:]) if len(lines) > 1 else lines[0]
                self.plotter.add_mesh(mesh, color=colour, line_width=width, name=name, pickable=False,
                                      reset_camera=False, render=False)
        self.plotter.render()

    def seam_paths(self) -> list:
        return list(getattr(self, "_seam_paths", []))

    # -- picking -------------------------------------------------------------------
    def _event_xy(self):
        return tuple(self.plotter.iren.interactor.GetEventPosition())

    def _on_press(self, *_):
        self._press = self._event_xy()

    def _on_release(self, *_):
        if self._press is None or self._mesh is None:
            return
        x, y = self._event_xy()
        px, py = self._press
        self._press = None
        if abs(x - px) <= CLICK_TOLERANCE and abs(y - py) <= CLICK_TOLERANCE:
            self.pick_at(x, y, extend=bool(self.plotter.iren.interactor.GetShiftKey()))

    def _on_right_press(self, *_):
        self._right_press = self._event_xy()

    def _on_right_release(self, *_):
        if self._right_press is None:
            return
        x, y = self._event_xy()
        px, py = self._right_press
        self._right_press = None
        if abs(x - px) <= CLICK_TOLERANCE and abs(y - py) <= CLICK_TOLERANCE:
            widget = self.plotter.interactor
            # VTK's y counts from the bottom; Qt's from the top (device-independent pixels).
            ratio = widget.devicePixelRatioF() or 1.0
            local = QPoint(int(x / ratio), int(widget.height() - y / ratio))
            self.context_requested.emit(widget.mapToGlobal(local))

    def _face_at(self, x: int, y: int) -> int:
        self._picker.Pick(x, y, 0, self.plotter.renderer)
        return int(self._picker.GetCellId())

    def key_of(self, face: int) -> int:
        """The key of the method's face ``face`` (-1: none)."""
        keys = self._keys
        if keys is not None and self._face_map is not None:
            if self._method_keys is None:  # full faces take their working face's key: any one will do
                self._method_keys = np.full(int(self._face_map.max()) + 1, -1, dtype=np.int64)
                self._method_keys[self._face_map] = keys
            keys = self._method_keys
        return int(keys[face]) if keys is not None and 0 <= face < len(keys) else -1

    def _method_face(self, shown: int) -> int:
        """The method's face a shown face stands for (-1 stays -1)."""
        if self._face_map is None or not (0 <= shown < len(self._face_map)):
            return shown
        return int(self._face_map[shown])

    def _shown_faces(self, faces: np.ndarray) -> np.ndarray:
        """(k,) int64 the shown faces standing for the method's faces ``faces``."""
        faces = np.asarray(faces, dtype=np.int64)
        return faces if self._face_map is None else np.flatnonzero(np.isin(self._face_map, faces))

    def shown_faces(self) -> int:
        """How many faces the view draws (the full mesh's when it shows one)."""
        return 0 if self._mesh is None else int(self._mesh.n_cells)

    def pick_at(self, x: int, y: int, extend: bool = False) -> int:
        """Pick the face under display position (x, y) (VTK coordinates, origin bottom
        left); emits face_picked (face_shift_picked when ``extend``) and returns the face id, or -1."""
        if self._mesh is None:
            return -1
        face = self._method_face(self._face_at(x, y))
        if extend:
            self.face_shift_picked.emit(face)
        else:
            self.face_picked.emit(face, self.key_of(face))
        return face

    # -- hover -----------------------------------------------------------------------
    def _on_move(self, *_):
        if self._mesh is None or self._press is not None or self._right_press is not None:
            return  # no picking while the camera is dragged
        self._hover_xy = self._event_xy()
        self._hover_timer.start()

    def _on_leave(self, *_):
        self._hover_timer.stop()
        if self._hover_face != -1:
            self._hover_face = -1
            self.face_hovered.emit(-1, -1)

    def _hover_pick(self) -> None:
        if self._mesh is None or self._hover_xy is None or self._closed:
            return
        face = self._method_face(self._face_at(*self._hover_xy))
        if face != self._hover_face:
            self._hover_face = face
            self.face_hovered.emit(face, self.key_of(face))

    def hover_at(self, x: int, y: int) -> int:
        """Pick for the hover text at once (VTK display coordinates); returns the face."""
        self._hover_xy = (x, y)
        self._hover_face = -2  # always report
        self._hover_pick()
        return self._hover_face

    # -- camera ------------------------------------------------------------------------
    def camera_state(self) -> tuple:
        cam = self.plotter.renderer.GetActiveCamera()
        return (tuple(cam.GetPosition()), tuple(cam.GetFocalPoint()), tuple(cam.GetViewUp()),
                cam.GetViewAngle(), cam.GetParallelScale(), bool(cam.GetParallelProjection()))

    def mesh_center(self) -> np.ndarray:
        return np.zeros(3) if self._mesh is None else np.asarray(self._mesh.center, dtype=float)

    def follow_camera(self, other: "GarmentView") -> None:
        """Turn and zoom like ``other``: the same view direction, up and distance, about
        this garment's own centre (the two garments stand at different heights)."""
        if self._mesh is None or other._mesh is None:
            return
        (pos, focal, up, angle, scale, parallel) = other.camera_state()
        offset = np.asarray(focal) - other.mesh_center()
        new_focal = self.mesh_center() + offset
        cam = self.plotter.renderer.GetActiveCamera()
        cam.SetFocalPoint(*new_focal)
        cam.SetPosition(*(new_focal + np.asarray(pos) - np.asarray(focal)))
        cam.SetViewUp(*up)
        cam.SetViewAngle(angle)
        cam.SetParallelScale(scale)
        cam.SetParallelProjection(parallel)
        self.plotter.renderer.ResetCameraClippingRange()
        self._last_camera = None  # the next render reports (the linker ignores its own)
        self.plotter.render()

    def _on_rendered(self, *_):
        if self._closed:
            return
        state = self.camera_state()
        if state != self._last_camera:
            self._last_camera = state
            self.camera_changed.emit()

    def project(self, point) -> tuple:
        """Display coordinates (VTK, origin bottom left) of a 3D point."""
        ren = self.plotter.renderer
        ren.SetWorldPoint(float(point[0]), float(point[1]), float(point[2]), 1.0)
        ren.WorldToDisplay()
        x, y, _ = ren.GetDisplayPoint()
        return int(round(x)), int(round(y))

    def face_center(self, face: int) -> np.ndarray:
        """(3,) the centre of the method's face ``face`` as shown (on a full mesh: the
        centre of the full faces standing for it)."""
        pts = np.asarray(self._mesh.points)
        shown = self._shown_faces(np.array([face]))
        return pts[np.asarray(self._mesh.regular_faces)[shown]].mean(axis=(0, 1))

    # -- pixels and life cycle -------------------------------------------------------
    def screenshot(self) -> np.ndarray:
        """(h, w, 3) uint8 of what the viewport shows now."""
        self.plotter.render()
        return np.asarray(self.plotter.screenshot(return_img=True))

    def close_view(self) -> None:
        """Close the interactor (its render window and OpenGL context). Idempotent."""
        if not self._closed:
            self._closed = True
            self._hover_timer.stop()
            self.plotter.close()
