"""compute_layouts: garment B's layout in a child process beside A's gives the layouts
computed here, says it is waiting, passes B's errors on, and survives a child that dies."""

import os
import threading

import numpy as np
import pytest

import engine.layout.pair as pair
from engine.errors import Cancelled, SettingsError
from engine.layout import compute_layout
from engine.layout.pair import compute_layouts
from engine.model import Settings
from meshes import symmetric_cylinder

S = Settings()


@pytest.fixture
def garments():
    return symmetric_cylinder(40, 16), symmetric_cylinder(32, 12, radius=0.2)


def _same(a, b):
    assert np.array_equal(a.face_patch, b.face_patch)
    assert len(a.seams) == len(b.seams)
    assert (a.vertices is None) == (b.vertices is None)
    if a.vertices is not None:
        assert np.array_equal(a.vertices, b.vertices)


def test_b_beside_a_gives_the_layouts_computed_here(monkeypatch, garments):
    ga, gb = garments
    here = compute_layout(ga, 8, S), compute_layout(gb, 6, S)
    monkeypatch.setattr(pair, "CHILD_MIN_FACES", 0)  # small garments: force the child
    said = []
    got = compute_layouts(ga, 8, gb, 6, S, progress_b=lambda f, m: said.append((f, m)))
    _same(got[0], here[0])
    _same(got[1], here[1])
    assert said[-1] == (1.0, f"{here[1].n_patches} patches")


def test_from_a_worker_thread_too(monkeypatch, garments):
    """The window's worker thread cannot fork: the child comes from the fork server."""
    ga, gb = garments
    here = compute_layout(gb, 6, S)
    monkeypatch.setattr(pair, "CHILD_MIN_FACES", 0)
    out = {}
    t = threading.Thread(target=lambda: out.update(res=compute_layouts(ga, 8, gb, 6, S)))
    t.start()
    t.join(120)
    _same(out["res"][1], here)


def test_b_s_error_reaches_the_caller(monkeypatch, garments):
    ga, gb = garments
    monkeypatch.setattr(pair, "CHILD_MIN_FACES", 0)
    with pytest.raises(SettingsError, match="patches"):
        compute_layouts(ga, 8, gb, 10_000, S)


def _dies(garment, n, settings):
    os._exit(9)


def test_a_child_that_dies_is_replaced_by_the_layout_here(monkeypatch, garments):
    ga, gb = garments
    monkeypatch.setattr(pair, "CHILD_MIN_FACES", 0)
    monkeypatch.setattr(pair, "_layout_in_child", _dies)  # a fork child sees the patched name
    _same(compute_layouts(ga, 8, gb, 6, S)[1], compute_layout(gb, 6, S))


def test_a_cancel_during_a_s_layout_stops_both(monkeypatch, garments):
    ga, gb = garments
    monkeypatch.setattr(pair, "CHILD_MIN_FACES", 0)
    ev = threading.Event()
    ev.set()
    with pytest.raises(Cancelled):
        compute_layouts(ga, 8, gb, 6, S, cancel=ev)
