"""Test helpers shared by tests/test_gui_*.py and scripts/screenshots.py: small garment
meshes and a window factory that owns its clean-up (close, process events)."""

from __future__ import annotations

from pathlib import Path
from typing import Dict

import numpy as np


def tube(radius_top: float, radius_bottom: float, height: float, rings: int = 12, around: int = 32,
         y0: float = 0.0) -> tuple:
    """An open tube (a skirt or a sleeveless top without caps), y-up, metres.
    Returns vertices (n, 3), faces (m, 3), consistently oriented."""
    ys = np.linspace(y0 + height, y0, rings + 1)
    rs = np.linspace(radius_top, radius_bottom, rings + 1)
    t = np.linspace(0, 2 * np.pi, around, endpoint=False)
    v = np.array([[r * np.cos(a), y, r * np.sin(a)] for y, r in zip(ys, rs) for a in t])
    f = []
    for i in range(rings):
        for j in range(around):
            a, b = i * around + j, i * around + (j + 1) % around
            c, d = a + around, b + around
            f += [[a, c, b], [b, c, d]]
    return v, np.array(f, dtype=np.int64)


def write_obj(path: Path, vertices: np.ndarray, faces: np.ndarray) -> Path:
    path = Path(path)
    with open(path, "w") as fh:
        for x, y, z in vertices:
            fh.write(f"v {x:.6f} {y:.6f} {z:.6f}\n")
        for a, b, c in faces + 1:
            fh.write(f"f {a} {b} {c}\n")
    return path


def write_test_garments(folder: Path) -> Dict[str, Path]:
    """A small skirt-like and top-like pair (a few hundred faces each) in ``folder``."""
    folder = Path(folder)
    folder.mkdir(parents=True, exist_ok=True)
    skirt = write_obj(folder / "test_skirt.obj", *tube(0.16, 0.30, 0.55, 10, 28, y0=0.45))
    top = write_obj(folder / "test_top.obj", *tube(0.17, 0.16, 0.40, 8, 28, y0=1.05))
    return {"A": skirt, "B": top}


def non_background_share(img: np.ndarray, background=None, tolerance: int = 24) -> float:
    """Share of pixels that differ from the background colour (default: corner pixel)."""
    img = np.asarray(img)[..., :3].astype(int)
    bg = np.asarray(img[0, 0] if background is None else background, dtype=int)
    return float((np.abs(img - bg).sum(axis=2) > tolerance).mean())


def make_window_factory(qtbot, tmp_path):
    """Returns (factory, cleanup). factory(paths=None, **kwargs) -> MainWindow shown,
    with its QSettings and recovery folder under tmp_path; cleanup() closes every window
    (both interactors) and processes the pending deletions."""
    from PySide6.QtCore import QSettings
    from PySide6.QtWidgets import QApplication

    from .main_window import MainWindow

    windows = []

    def factory(paths=None, wait=True, **kwargs):
        qs = QSettings(str(tmp_path / "settings.ini"), QSettings.Format.IniFormat)
        kwargs.setdefault("recovery_dir", tmp_path / "recovery")
        w = MainWindow(qsettings=qs, **kwargs)
        windows.append(w)
        w.show()
        qtbot.waitExposed(w)
        if paths:
            w.open_garments(paths)
            if wait:
                qtbot.waitUntil(lambda: all(w.views[s].has_mesh() for s in paths) and not w.runner.busy(),
                                timeout=60000)
        return w

    def cleanup():
        for w in windows:
            w.ask_before_close = False
            w.close()
            assert all(v._closed for v in w.views.values()), "a QtInteractor was left open"
            w.deleteLater()
        QApplication.processEvents()
        windows.clear()

    return factory, cleanup
