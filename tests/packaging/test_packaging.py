"""The desktop build: ``reconfig-gui --selftest`` from the source tree, then the frozen
one-folder application built with packaging/build.sh, run with ``--selftest`` under the
suite's X display.

The frozen test takes a few minutes (the build dominates; PyInstaller's cache in
packaging/build/ makes rebuilds faster). Deselect it with ``-m "not package"``.
"""

from __future__ import annotations

import configparser
import os
import shutil
import subprocess
import sys
import time
from pathlib import Path

import pytest

from repo import ROOT

PACKAGING = ROOT / "packaging"
SELFTEST_TIMEOUT_S = 420  # the self-test's own watchdog fires at 300 s
BUILD_TIMEOUT_S = 1500


def _needs_display():
    if not (os.environ.get("DISPLAY") or os.environ.get("WAYLAND_DISPLAY")):
        pytest.skip("needs an X display: run the suite under xvfb-run (make test does)")


def _env(tmp_path: Path) -> dict:
    """The user's settings, recent files and recovery folder stay untouched."""
    env = dict(os.environ)
    for var, sub in (("XDG_CONFIG_HOME", "config"), ("XDG_DATA_HOME", "data"), ("XDG_CACHE_HOME", "cache")):
        env[var] = str(tmp_path / sub)
    return env


def _run_selftest(cmd, tmp_path: Path) -> subprocess.CompletedProcess:
    proc = subprocess.run(cmd, cwd=tmp_path, env=_env(tmp_path), capture_output=True, text=True,
                          timeout=SELFTEST_TIMEOUT_S)
    print(proc.stdout)
    print(proc.stderr, file=sys.stderr)
    return proc


def _check_selftest_output(proc: subprocess.CompletedProcess) -> None:
    assert proc.returncode == 0, f"--selftest exited {proc.returncode}:\n{proc.stdout}\n{proc.stderr[-4000:]}"
    out = proc.stdout
    for step in ("opened ", "decompose: ", "match: ", "fit: ", "pymeshlab: ", "saved and read back", "selftest: OK"):
        assert step in out, f"{step!r} missing from the self-test's output:\n{out}"


# ------------------------------------------------------------------ desktop metadata (fast)
def test_desktop_entry_metainfo_and_icons():
    entry = configparser.ConfigParser(interpolation=None)
    entry.optionxform = str
    entry.read(PACKAGING / "io.github.reconfig.Reconfig.desktop")
    e = entry["Desktop Entry"]
    assert e["Type"] == "Application" and e["Icon"] == "io.github.reconfig.Reconfig"
    assert e["Exec"].split()[0] == "reconfig-gui"
    metainfo = (PACKAGING / "io.github.reconfig.Reconfig.metainfo.xml").read_text()
    assert "<id>io.github.reconfig.Reconfig</id>" in metainfo
    assert "io.github.reconfig.Reconfig.desktop" in metainfo
    if shutil.which("appstreamcli"):
        res = subprocess.run(["appstreamcli", "validate", "--no-net",
                              str(PACKAGING / "io.github.reconfig.Reconfig.metainfo.xml")],
                             capture_output=True, text=True)
        assert res.returncode == 0, res.stdout + res.stderr
    icons = ROOT / "resources" / "icons" / "app"
    assert (icons / "reconfig.svg").is_file()
    for size in (16, 24, 32, 48, 64, 128, 256, 512):
        png = (icons / f"reconfig-{size}.png").read_bytes()
        assert png[:8] == b"\x89PNG\r\n\x1a\n"
        w, h = int.from_bytes(png[16:20], "big"), int.from_bytes(png[20:24], "big")
        assert (w, h) == (size, size), f"reconfig-{size}.png is {w}x{h}"


# ------------------------------------------------------------------ source tree
@pytest.mark.gui
def test_selftest_from_source_tree(tmp_path):
    _needs_display()
    proc = _run_selftest([sys.executable, "-m", "reconfig_gui", "--selftest"], tmp_path)
    _check_selftest_output(proc)
    assert "(frozen)" not in proc.stdout


# ------------------------------------------------------------------ frozen build
def _need_pyinstaller() -> None:
    """PyInstaller comes with the ``package`` extra that ``make venv`` installs: the test
    uses it as installed (never installs it, so it needs no network) and fails without it."""
    try:
        import PyInstaller  # noqa: F401
    except ImportError:
        pytest.fail("PyInstaller is not installed: it is in pyproject.toml's [package] extra, which `make venv` "
                    "installs (pip install -e '.[gui,test,package]')")


@pytest.fixture(scope="module")
def frozen_app(tmp_path_factory):
    """packaging/build.sh into a temporary dist folder (the work cache stays in
    packaging/build/ so the next run is faster). Returns the application folder."""
    _need_pyinstaller()
    dist = tmp_path_factory.mktemp("dist")
    env = dict(os.environ, PY=sys.executable, DISTPATH=str(dist), TARBALL="0")
    t0 = time.monotonic()
    proc = subprocess.run(["bash", str(PACKAGING / "build.sh")], cwd=ROOT, env=env, capture_output=True,
                          text=True, timeout=BUILD_TIMEOUT_S)
    build_s = time.monotonic() - t0
    print(proc.stdout[-3000:])
    assert proc.returncode == 0, f"build.sh failed ({build_s:.0f} s):\n{proc.stdout[-3000:]}\n{proc.stderr[-6000:]}"
    app = dist / "reconfig-gui"
    size_mb = sum(f.stat().st_size for f in app.rglob("*") if f.is_file() and not f.is_symlink()) / 2**20
    print(f"frozen build: {build_s:.0f} s, {size_mb:.0f} MB")
    yield app
    shutil.rmtree(dist, ignore_errors=True)


@pytest.mark.package
def test_frozen_build_contents(frozen_app):
    assert os.access(frozen_app / "reconfig-gui", os.X_OK)
    internal = frozen_app / "_internal"
    for rel in ("resources/samples/skirt.obj", "resources/samples/crop_top.obj", "resources/icons/app/reconfig.svg"):
        assert (internal / rel).is_file(), f"{rel} is not in the build"
    assert (frozen_app / "share/applications/io.github.reconfig.Reconfig.desktop").is_file()
    assert (frozen_app / "share/metainfo/io.github.reconfig.Reconfig.metainfo.xml").is_file()
    assert (frozen_app / "share/icons/hicolor/256x256/apps/io.github.reconfig.Reconfig.png").is_file()
    assert (frozen_app / "install.sh").is_file()
    # What must stay out: the build would be far larger and slower.
    names = {p.name for p in internal.rglob("*")}
    unwanted = [n for n in names if n.startswith(("libQt6WebEngine", "libQt6Quick", "libQt63D", "libQt6Multimedia",
                                                  "libQt6Qml", "_tkinter", "libtk", "libtcl"))]
    assert not unwanted, f"left out on purpose, but present: {sorted(unwanted)[:10]}"
    assert not (internal / "PySide6" / "QtWebEngineCore.abi3.so").exists()
    assert not (internal / "tkinter").exists()


@pytest.mark.package
@pytest.mark.gui
def test_frozen_build_selftest(frozen_app, tmp_path):
    _needs_display()
    proc = _run_selftest([str(frozen_app / "reconfig-gui"), "--selftest"], tmp_path)
    _check_selftest_output(proc)
    assert "(frozen)" in proc.stdout
