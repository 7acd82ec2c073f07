"""Shared fixtures. Real garments live in ../shared/garments beside the checkout; tests that
need them skip with a reason when the folder is absent."""

from __future__ import annotations

import os
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parent.parent
SHARED = Path(os.environ.get("RECONFIG_SHARED", ROOT.parent / "shared"))
GARMENTS = SHARED / "garments"
SAMPLES = ROOT / "resources" / "samples"


@pytest.fixture
def shared_garments() -> Path:
    if not GARMENTS.is_dir():
        pytest.skip(f"real garment meshes not found at {GARMENTS} (../shared is absent)")
    return GARMENTS


@pytest.fixture
def samples_dir() -> Path:
    return SAMPLES


@pytest.fixture(scope="module")
def shared_window(qapp, tmp_path_factory, request):
    """One main window per GUI test module: each window costs seconds under software
    OpenGL. Each module's ``window`` fixture puts it into the state its tests start from."""
    from gui_helpers import make_window_factory

    factory, cleanup = make_window_factory(None, tmp_path_factory.mktemp(request.module.__name__))
    yield factory()
    cleanup()


@pytest.fixture
def make_window(qtbot, tmp_path):
    """A factory of fresh main windows (for tests that need a window of their own), closed
    after the test."""
    from gui_helpers import make_window_factory

    factory, cleanup = make_window_factory(qtbot, tmp_path)
    yield factory
    cleanup()


@pytest.fixture
def tube_window(shared_window, qtbot):
    """The module's shared window, idle, showing the inputs of the small hand-made tube
    design with no match selected: where the GUI tests' own ``window`` fixtures start."""
    from reconfig_gui import scene
    from gui_helpers import tube_design

    w = shared_window
    qtbot.waitUntil(lambda: not w.runner.busy())
    w.set_mode(scene.INPUT)
    w.document.reset(tube_design())
    w.match_table.select_row(-1)
    return w
