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
from PySide6.QtCore import Qt, Signal
from PySide6.QtWidgets import QLabel, QVBoxLayout, QWidget

from . import colors

# A press and release closer than this (pixels) is a click, not a camera drag.
CLICK_TOLERANCE = 4


class GarmentView(QWidget):
    """One garment viewport. Call :meth:`close_view` before the window goes away."""

    face_picked = Signal(int, int)  # face id, its key (-1: none)

    def __init__(self, title: str, parent: Optional[QWidget] = None):
        super().__init__(parent)
        self._title = QLabel(title)
        self._title.setAlignment(Qt.AlignmentFlag.AlignCenter)
        self._title.setStyleSheet("font-weight: bold; padding: 2px;")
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
        self._press = None
        self._closed = False
        self._picker = vtk.vtkCellPicker()
        self._picker.SetTolerance(0.0005)
        self.plotter.iren.add_observer("LeftButtonPressEvent", self._on_press)
        self.plotter.iren.add_observer("LeftButtonReleaseEvent", self._on_release)

    # -- content -------------------------------------------------------------------
    def set_title(self, text: str) -> None:
        self._title.setText(text)

    def title(self) -> str:
        return self._title.text()

    def has_mesh(self) -> bool:
        return self._mesh is not None

    def show_mesh(self, vertices: np.ndarray, faces: np.ndarray, face_rgb: np.ndarray,
                  face_keys: Optional[np.ndarray] = None, reset_camera: bool = False) -> None:
        """Show a mesh: vertices (n, 3), faces (m, 3), face_rgb (m, 3) uint8, face_keys (m,)."""
        first = self._mesh is None
        faces = np.asarray(faces, dtype=np.int64)
        self._mesh = pv.PolyData.from_regular_faces(np.asarray(vertices, dtype=float), faces)
        self._base_rgb = np.asarray(face_rgb, dtype=np.uint8)
        self._keys = (np.full(len(faces), -1, dtype=np.int64) if face_keys is None
                      else np.asarray(face_keys, dtype=np.int64))
        self._highlight = None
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

    def clear(self) -> None:
        self.plotter.clear()
        self._mesh = self._base_rgb = self._keys = None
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
        self._mesh.cell_data["rgb"] = rgb
        # name= replaces the previous actor; keeping the camera where the designer put it.
        self.plotter.add_mesh(self._mesh, scalars="rgb", rgb=True, name="garment",
                              show_edges=False, smooth_shading=False, reset_camera=False,
                              pickable=True, render=False)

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
            self.pick_at(x, y)

    def pick_at(self, x: int, y: int) -> int:
        """Pick the face under display position (x, y) (VTK coordinates, origin bottom
        left); emits face_picked and returns the face id, or -1."""
        if self._mesh is None:
            return -1
        self._picker.Pick(x, y, 0, self.plotter.renderer)
        face = int(self._picker.GetCellId())
        key = int(self._keys[face]) if 0 <= face < len(self._keys) else -1
        self.face_picked.emit(face, key)
        return face

    def project(self, point) -> tuple:
        """Display coordinates (VTK, origin bottom left) of a 3D point."""
        ren = self.plotter.renderer
        ren.SetWorldPoint(float(point[0]), float(point[1]), float(point[2]), 1.0)
        ren.WorldToDisplay()
        x, y, _ = ren.GetDisplayPoint()
        return int(round(x)), int(round(y))

    def face_center(self, face: int) -> np.ndarray:
        pts = np.asarray(self._mesh.points)
        return pts[np.asarray(self._mesh.regular_faces)[face]].mean(axis=0)

    # -- pixels and life cycle -------------------------------------------------------
    def screenshot(self) -> np.ndarray:
        """(h, w, 3) uint8 of what the viewport shows now."""
        self.plotter.render()
        return np.asarray(self.plotter.screenshot(return_img=True))

    def close_view(self) -> None:
        """Close the interactor (its render window and OpenGL context). Idempotent."""
        if not self._closed:
            self._closed = True
            self.plotter.close()
