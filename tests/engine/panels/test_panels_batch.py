import threading

import numpy as np
import pytest

from engine.errors import Cancelled
from engine.model import Settings
from engine.panels import fit_pairs
from engine.geometry.polygon import signed_area
from engine.progress import CancelToken
from panel_fixtures import polygon_segment

FAST = Settings(fit_iterations=40, fit_restarts=1)


def _pairs():
    small = np.array([[0, 0], [0.2, 0], [0.2, 0.3], [0, 0.3]])
    big = np.array([[0, 0], [0.5, 0], [0.45, 0.6], [0.05, 0.6]])
    mid = np.array([[0, 0], [0.3, 0], [0.32, 0.4], [0.1, 0.45], [0, 0.4]])
    out = []
    for i, poly in enumerate((small, big, mid)):
        out.append((polygon_segment(poly, i, "A"), polygon_segment(poly * [1.05, 0.97] + [1, 1], i, "B")))
    return out


def _same(p, q):
    return (p.id == q.id and p.label == q.label and np.allclose(p.corners, q.corners, atol=1e-12, rtol=0)
            and np.isclose(p.energy, q.energy, atol=1e-12, rtol=0))


def test_parallel_equals_serial_and_labels_follow_area():
    pairs = _pairs()
    serial = fit_pairs(pairs, FAST, processes=1)
    seen = []
    parallel = fit_pairs(pairs, FAST, processes=2, progress=lambda f, m: seen.append(f))
    assert [p.id for p in serial] == [0, 1, 2]
    assert all(_same(p, q) for p, q in zip(serial, parallel))
    areas = [abs(signed_area(p.corners)) for p in serial]
    by_label = [areas[[p.label for p in serial].index(str(n))] for n in (1, 2, 3)]
    assert by_label == sorted(by_label, reverse=True)
    assert seen and seen[-1] == 1.0


def test_works_from_a_worker_thread_and_keeps_locked_panels():
    pairs = _pairs()[:2]
    first = fit_pairs(pairs, FAST, processes=1)
    drawn = first[1]
    drawn.corners = drawn.corners * 0.9
    drawn.edited, drawn.locked = True, True
    out = {}
    t = threading.Thread(target=lambda: out.setdefault("r", fit_pairs(pairs, FAST, locked={1: drawn}, processes=2)))
    t.start()
    t.join(120)
    res = out["r"]
    assert _same(res[0], first[0])
    assert np.array_equal(res[1].corners, drawn.corners) and res[1].locked and res[1].edited


def test_cancel_between_pairs():
    token = CancelToken()
    messages = []

    def progress(fraction, message):
        messages.append(message)
        if fraction and fraction > 0:
            token.set()  # the user presses Cancel once the first panel is done

    with pytest.raises(Cancelled):
        fit_pairs(_pairs(), FAST, processes=1, progress=progress, cancel=token)
    assert sum("fitted" in m for m in messages) == 1
    with pytest.raises(Cancelled):
        fit_pairs(_pairs(), FAST, processes=2, cancel=token)
