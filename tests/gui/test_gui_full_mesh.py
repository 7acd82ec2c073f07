"""A garment the method worked on as a remeshed copy is drawn on its file's full mesh,
coloured and picked as the working copy's faces under it; the title says so, and says
when the file is missing."""

import dataclasses
import threading

import numpy as np
import pytest
import trimesh

import pyvistaqt  # noqa: E402,F401  (the gui extra: missing, these tests fail rather than skip)

from PySide6.QtCore import QPoint, Qt  # noqa: E402

from engine.mesh.full import file_digest  # noqa: E402
from gui_helpers import tube_design  # noqa: E402
from meshes import write_obj  # noqa: E402
from reconfig_gui import colors, scene  # noqa: E402

pytestmark = pytest.mark.gui


def _remeshed_design(tmp_path):
    """The hand-made tube design whose garment A is the working copy (384 faces) of a file
    holding it subdivided twice (6144 faces)."""
    d = tube_design()
    g = d.garment_a
    v, f = g.vertices, g.faces
    for _ in range(2):
        v, f = trimesh.remesh.subdivide(v, f)
    path = write_obj(tmp_path / "tube_skirt_fine.obj", v, f)
    g.source, g.source_faces, g.source_digest, g.source_size = str(path), len(f), file_digest(path), \
        path.stat().st_size
    return d, path


def test_the_view_draws_the_full_mesh_in_the_working_copys_colours(make_window, tmp_path, qtbot):
    w = make_window()
    d, path = _remeshed_design(tmp_path)
    w.document.reset(d)
    w.set_mode(scene.PATCHES)
    va, vb = w.views["A"], w.views["B"]
    assert va.shown_faces() == 6144 and vb.shown_faces() == d.garment_b.n_faces == 384
    assert "6144 faces, the method's 384-face working copy carried back" in va.title()
    assert "carried back" not in vb.title()
    # each full face has the colour of its working face's patch
    surface = scene.full_surface(d.garment_a)
    expected = colors.categorical_array(d.layout_a.face_patch)[surface.transfer.working_face]
    assert np.array_equal(np.asarray(va._mesh.cell_data["rgb"]), expected)
    # a click on the full mesh picks the working face under it, with its patch's match
    keys = scene.face_rows(d, "A", w.rows)
    faces = np.flatnonzero(d.layout_a.face_patch == 1)
    centers = np.array([va.face_center(f) for f in faces])
    face = faces[np.argmax(centers[:, 2])]  # the front of the tube, facing the camera
    x, y = va.project(va.face_center(face))
    picked = []
    va.face_picked.connect(lambda f, k: picked.append((f, k)))
    qtbot.mouseClick(va.plotter, Qt.MouseButton.LeftButton, pos=QPoint(x, va.plotter.height() - y))
    qtbot.waitUntil(lambda: bool(picked), timeout=3000)
    got_face, got_key = picked[0]
    assert 0 <= got_face < d.garment_a.n_faces and d.layout_a.face_patch[got_face] == 1
    assert got_key == keys[got_face] == va.key_of(got_face)
    # the file gone: the working copy is drawn, and the title and the log say why
    path.unlink()
    w.document.reset(d.with_changes(garment_a=dataclasses.replace(d.garment_a)))
    assert va.shown_faces() == 384
    assert "384 faces, remeshed from 6144; full mesh not found" in va.title()
    assert "no longer there" in w.log.toPlainText()


def test_the_measures_panel_says_which_surface_was_measured():
    from reconfig_gui.metrics_panel import metric_rows

    d = tube_design()
    d.metrics = dict(d.metrics, full_mesh={
        "A": {"remeshed": True, "surface": "full", "file_faces": 120000, "working_faces": 19800,
              "area_ratio": 0.9991, "E_rec_full": 0.0123, "E_rec_working": 0.0120, "message": "carried back"},
        "B": {"remeshed": True, "surface": "working", "file_faces": 90000, "working_faces": 19900,
              "message": "the file is no longer there"},
    })
    rows = {label: (text, tip) for label, text, tip in metric_rows(d)}
    text, tip = rows["Full mesh, garment A"]
    assert text == ("19800 working faces carried back to 120000; area -0.09% off the file's; "
                    "E_rec 1.23% on the full mesh, 1.20% on the copy")
    assert "remeshed copy" in tip
    assert rows["Full mesh, garment B"][0] == "measured on the working copy (19900 of 90000 faces): " \
                                              "the file moved or changed"
    assert "full_mesh" not in rows


def test_opening_a_large_garment_file_shows_its_full_mesh(make_window, tmp_path, qtbot, monkeypatch):
    import functools

    from engine.mesh import load_garment_with_report
    from meshes import tube
    from reconfig_gui import garment_io

    from engine.mesh import repair

    # a working resolution of 1500 faces for this test (the application's is 20,000), the
    # remesh in a child process as every load above the working resolution runs it (pymeshlab
    # run in the window's worker thread corrupts the heap: the process aborts at exit)
    monkeypatch.setattr(garment_io, "_engine_load_garment_with_report",
                        functools.partial(load_garment_with_report, working_faces=1500))
    monkeypatch.setattr(repair, "CHILD_WORK_FACES", 0)
    v, f = tube(0.16, 0.30, 0.55, 12, 32, y0=0.45)
    v, f = trimesh.remesh.subdivide(v, f)
    path = write_obj(tmp_path / "cad_skirt.obj", v, f)  # 3072 faces
    w = make_window({"A": str(path)})
    g = w.garments["A"]
    assert g.source_faces == 3072 and g.n_faces < 1500
    view = w.views["A"]
    assert view.shown_faces() == 3072
    assert f"3072 faces, the method's {g.n_faces}-face working copy carried back" in view.title()


def test_reopening_a_saved_design_reads_the_full_mesh_in_a_worker(make_window, tmp_path, qtbot, monkeypatch):
    from engine.files.design_io import save_design
    from engine.mesh import full

    d, path = _remeshed_design(tmp_path)
    saved = tmp_path / "remeshed-design.json"
    save_design(d, saved)
    full._meshes.clear()  # as in a new session: the file was never read in this process
    threads = []
    read = full._read

    def reading(garment):
        threads.append(threading.current_thread())
        return read(garment)

    monkeypatch.setattr(full, "_read", reading)
    w = make_window()
    titles = []
    w.runner.started.connect(titles.append)
    assert w.open_session(str(saved), offer_history=False)
    qtbot.waitUntil(lambda: not w.runner.busy() and w.document.design is not None
                    and w.document.design.garment_a.source == str(path), timeout=30000)
    assert titles == ["Open remeshed-design.json"]
    assert threads and all(t is not threading.main_thread() for t in threads)
    w.set_mode(scene.PATCHES)
    assert w.views["A"].shown_faces() == 6144
