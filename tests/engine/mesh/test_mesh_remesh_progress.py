"""Large repairs run pymeshlab in a child process: the result is the same as in-process,
the caller hears progress while it runs, a cancel kills it at once, and a child that dies
or runs too long becomes a GarmentError saying what to do."""

import multiprocessing
import os
import signal
import threading
import time

import pytest

import engine.parallel
from engine.errors import Cancelled, GarmentError
from engine.mesh import load_garment_with_report, repair
from engine.mesh.repair import repair_mesh
from meshes import grid_tube as tube, write_obj


def is_tick(message: str) -> bool:
    return message.endswith(" s") and ": " in message


def test_the_child_gives_the_in_process_result_bit_for_bit():
    v, f = tube(100, 61)  # 12000 faces
    here = repair_mesh(v, f, target_faces=3000, in_child=False)
    there = repair_mesh(v, f, target_faces=3000, in_child=True)
    for a, b in zip(here, there):
        assert a.dtype == b.dtype and a.shape == b.shape and a.tobytes() == b.tobytes()
    assert multiprocessing.active_children() == []


def test_a_small_repair_starts_no_process(monkeypatch):
    def refuse(*args, **kwargs):
        raise AssertionError("a small repair started a child process")

    monkeypatch.setattr(engine.parallel, "run_in_process", refuse)
    v, f = tube(30, 11)  # 600 faces
    out_v, out_f = repair_mesh(v, f, target_faces=300)
    assert len(out_f) > 100


def test_a_small_repair_off_the_main_thread_runs_in_a_child(monkeypatch):
    # pymeshlab in a worker thread (the app's loader) corrupts the heap; a child is safe
    used = []
    real = engine.parallel.run_in_process

    def spy(*args, **kwargs):
        used.append(threading.current_thread().name)
        return real(*args, **kwargs)

    monkeypatch.setattr(engine.parallel, "run_in_process", spy)
    v, f = tube(30, 11)  # 600 faces: in-process on the main thread
    out = {}
    worker = threading.Thread(target=lambda: out.update(r=repair_mesh(v, f)), name="loader")
    worker.start()
    worker.join(60)
    assert used == ["loader"] and out["r"][1].shape == f.shape
    assert multiprocessing.active_children() == []


def test_loading_a_large_mesh_reports_progress_while_it_remeshes(tmp_path):
    v, f = tube(150, 121)  # 36000 faces: over the child threshold, remeshed in a second or two
    path = write_obj(tmp_path / "cad.obj", v, f)
    heard = []
    g, report = load_garment_with_report(path, units="m", working_faces=8000,
                                         progress=lambda fraction, message: heard.append((fraction, message)))
    assert g.source_faces == 36000 and 4000 < g.n_faces < 12000
    messages = [m for _, m in heard]
    done = messages.index("checking the repaired mesh")
    during = {m for m in messages[:done] if "remeshing to about 8000 faces" in m}
    assert len(during) >= 2 and any(is_tick(m) for m in during), messages
    fractions = [x for x, _ in heard if x is not None]
    assert fractions == sorted(fractions) and fractions[-1] == 1.0
    assert all(0.4 <= x < 0.9 for x, m in heard if is_tick(m))


def test_a_cancel_from_another_thread_kills_the_child_at_once():
    v, f = tube(150, 121)
    cancel, started = threading.Event(), threading.Event()
    asked = []

    def user():
        started.wait(30)
        asked.append(time.perf_counter())
        cancel.set()

    button = threading.Thread(target=user)
    button.start()
    try:
        with pytest.raises(Cancelled):
            repair_mesh(v, f, target_faces=20000, cancel=cancel, in_child=True,
                        progress=lambda fraction, message: is_tick(message) and started.set())
    finally:
        started.set()
        button.join()
    assert time.perf_counter() - asked[0] < 2.0
    assert multiprocessing.active_children() == []


def test_a_child_killed_midway_is_a_garment_error_naming_the_file(tmp_path):
    v, f = tube(150, 121)
    path = write_obj(tmp_path / "cad.obj", v, f)

    def kill_the_child(fraction, message):
        if is_tick(message):
            for child in multiprocessing.active_children():
                os.kill(child.pid, signal.SIGKILL)

    with pytest.raises(GarmentError) as err:
        load_garment_with_report(path, units="m", working_faces=8000, progress=kill_the_child)
    msg = str(err.value)
    assert "cad.obj" in msg and "stopped before it finished" in msg and "signal 9" in msg, msg
    assert "mesh editor" in msg and "Traceback" not in msg
    assert multiprocessing.active_children() == []


def test_a_child_past_the_time_bound_is_stopped(monkeypatch):
    monkeypatch.setattr(repair, "CHILD_TIMEOUT_S", 0.5)
    v, f = tube(150, 121)
    t0 = time.perf_counter()
    with pytest.raises(GarmentError, match="ran for more than 0 s and was stopped"):
        repair_mesh(v, f, target_faces=20000, in_child=True)
    assert time.perf_counter() - t0 < 3.0
    assert multiprocessing.active_children() == []
