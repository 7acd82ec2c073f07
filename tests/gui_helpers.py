"""Test helpers shared by tests/gui/test_gui_*.py, tests/conftest.py and scripts/screenshots.py:
small garment files and a hand-made design (meshes from tests/meshes.py), and a window
factory that owns its clean-up (close, process events). Not part of the application."""

from __future__ import annotations

from pathlib import Path
from typing import Dict

import numpy as np

from meshes import tube, write_obj


def write_test_garments(folder: Path) -> Dict[str, Path]:
    """A small skirt-like and top-like pair (a few hundred faces each) in ``folder``."""
    folder = Path(folder)
    folder.mkdir(parents=True, exist_ok=True)
    skirt = write_obj(folder / "test_skirt.obj", *tube(0.16, 0.30, 0.55, 10, 28, y0=0.45), digits=6)
    top = write_obj(folder / "test_top.obj", *tube(0.17, 0.16, 0.40, 8, 28, y0=1.05), digits=6)
    return {"A": skirt, "B": top}


def non_background_share(img: np.ndarray, background=None, tolerance: int = 24) -> float:
    """Share of pixels that differ from the background colour (default: corner pixel)."""
    img = np.asarray(img)[..., :3].astype(int)
    bg = np.asarray(img[0, 0] if background is None else background, dtype=int)
    return float((np.abs(img - bg).sum(axis=2) > tolerance).mean())


def wait_until(predicate, timeout_s: float = 30.0) -> None:
    """Process events until ``predicate()`` (for fixtures without a qtbot)."""
    import time

    from PySide6.QtTest import QTest

    end = time.monotonic() + timeout_s
    while not predicate():
        if time.monotonic() > end:
            raise TimeoutError("condition not met in time")
        QTest.qWait(20)


def delete_now(widgets) -> None:
    """Deletes ``widgets`` (closed) here and now. deleteLater alone leaves them to whichever
    event loop runs next (processEvents does not run deferred deletions), that is the NEXT
    test's: its windows then came up while the last test's windows, their GL contexts and
    interactors were being torn down, and Python wrappers could outlive their objects (a
    wrapper of the wrong type once came back at a reused address; a window's exposure
    once aborted)."""
    from PySide6.QtCore import QCoreApplication, QEvent
    from PySide6.QtWidgets import QApplication

    for w in widgets:
        w.deleteLater()
    QApplication.processEvents()
    QCoreApplication.sendPostedEvents(None, QEvent.Type.DeferredDelete)


def make_window_factory(qtbot, tmp_path):  # qtbot may be None (module-scoped windows)
    """Returns (factory, cleanup). factory(paths=None, **kwargs) -> MainWindow shown,
    with its QSettings and recovery folder under tmp_path; cleanup() closes every window
    (both interactors) and processes the pending deletions."""
    from PySide6.QtCore import QSettings
    from PySide6.QtTest import QTest

    from reconfig_gui.main_window import MainWindow

    windows = []

    def factory(paths=None, wait=True, **kwargs):
        qs = QSettings(str(tmp_path / "settings.ini"), QSettings.Format.IniFormat)
        kwargs.setdefault("recovery_dir", tmp_path / "recovery")
        w = MainWindow(qsettings=qs, **kwargs)
        windows.append(w)
        # Small enough that each frame composes quickly under Xvfb's software OpenGL.
        w.resize(1280, 800)
        w.show()
        QTest.qWaitForWindowExposed(w)
        if paths:
            w.open_garments(paths)
            if wait:
                done = lambda: all(w.views[s].has_mesh() for s in paths) and not w.runner.busy()  # noqa: E731
                if qtbot is not None:
                    qtbot.waitUntil(done, timeout=60000)
                else:
                    wait_until(done, 60.0)
        return w

    def cleanup():
        for w in windows:
            w.ask_before_close = False
            w.close()
            assert all(v._closed for v in w.views.values()), "a QtInteractor was left open"
        delete_now(windows)
        windows.clear()

    return factory, cleanup


def tube_design(rings: int = 8, around: int = 24, bands: int = 2, sectors: int = 4, n_matches: int = 6):
    """A small but complete Design built by hand (no engine steps): two tube garments,
    each cut into bands x sectors patches, one segment per patch flattened by unrolling
    the tube, ``n_matches`` matches (patch k of A with patch k of B) and one panel per
    match placed on both segments. For tests and screenshots of the review views."""
    from engine.model import (Design, Flattening, Garment, IPResult, Match, Panel, PatchLayout, Placement,
                              Segment, Settings)

    def garment(name, r_top, r_bottom, height, y0):
        v, f = tube(r_top, r_bottom, height, rings, around, y0)
        return Garment(name=name, vertices=v, faces=f, source=f"{name}.obj")

    def cut(g):
        ring_of_face = np.arange(g.n_faces) // (2 * around)
        col_of_face = (np.arange(g.n_faces) // 2) % around
        band = ring_of_face * bands // rings
        sector = col_of_face * sectors // around
        face_patch = (band * sectors + sector).astype(np.int64)
        layout = PatchLayout(face_patch=face_patch, n_patches=bands * sectors)
        areas = g.face_areas()
        segs = []
        for p in range(bands * sectors):
            faces = np.flatnonzero(face_patch == p)
            vids = np.unique(g.faces[faces])
            local = {int(x): i for i, x in enumerate(vids)}
            local_faces = np.array([[local[int(x)] for x in tri] for tri in g.faces[faces]], dtype=np.int64)
            last_sector = p % sectors == sectors - 1
            uv = []
            for x in vids:
                col = int(x) % around
                if last_sector and col == 0:
                    col = around  # the seam closing the tube: continue past 2 pi
                r = np.hypot(*g.vertices[x][[0, 2]])
                uv.append([col / around * 2 * np.pi * r, g.vertices[x][1]])
            uv = np.array(uv)
            lo, hi = uv.min(axis=0), uv.max(axis=0)
            corner_pts = [(lo[0], lo[1]), (hi[0], lo[1]), (hi[0], hi[1]), (lo[0], hi[1])]
            boundary = np.array([int(np.argmin(np.linalg.norm(uv - c, axis=1))) for c in corner_pts])
            area = float(areas[faces].sum())
            flat = Flattening(faces=faces, vertex_ids=vids, local_faces=local_faces, uv=uv,
                              stretch=np.zeros((len(faces), 2)), boundary=boundary,
                              boundary_tags=np.full(4, -1, dtype=np.int64), corners=np.arange(4),
                              area_2d=area, area_3d=area, distortion=0.0, compression=0.0)
            segs.append(Segment(id=p, garment=g.name, patches=(p,), flattening=flat))
        return layout, segs

    ga = garment("tube_skirt", 0.16, 0.30, 0.55, 0.45)
    gb = garment("tube_top", 0.18, 0.20, 0.50, 1.00)
    la, sa = cut(ga)
    lb, sb = cut(gb)
    matches = [Match(k, k, 0.05 + 0.01 * k) for k in range(n_matches)]
    panels = []
    for k, m in enumerate(matches):
        pa, pb = sa[m.a].flattening.polygon, sb[m.b].flattening.polygon
        ca, cb = pa.mean(axis=0), pb.mean(axis=0)
        corners = (pa - ca + pb - cb) / 2  # halfway between the two regions
        panels.append(Panel(id=k, label=f"P{k + 1}", corners=corners, seg_a=m.a, seg_b=m.b,
                            placement_a=Placement(translation=tuple(ca)),
                            placement_b=Placement(translation=tuple(cb))))
    return Design(garment_a=ga, garment_b=gb, settings=Settings(patches_a=bands * sectors, patches_b=bands * sectors),
                  layout_a=la, layout_b=lb, segments_a=sa, segments_b=sb, matches=matches, panels=panels,
                  ip=IPResult(status="optimal", objective=0.42, bound=0.42, gap=0.0, time_s=0.3),
                  metrics={"R_A": 0.81, "E_rec": 0.012, "D_p": 1.034}, timings_s={"layout": 1.2, "ip": 0.3})
