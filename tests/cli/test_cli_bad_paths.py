"""A corpus of bad inputs and bad output paths, each run as a real ``reconfig`` process
(``python -m engine``): exit status 2, one line on stderr naming the problem, never a
traceback. Bad outputs are refused before any work: the runs ask for ``--progress`` and
stderr holds nothing but the message, so no step ever started.

Paths that fail for root too (the tests run as root, who passes every permission bit):
under /dev/null (not a folder), /proc (takes no new files) and /sys (read-only)."""

import os
import subprocess
import sys

import numpy as np
import pytest

from conftest import ROOT, SAMPLES
from meshes import square_sheet, write_obj

SKIRT, TOP = str(SAMPLES / "skirt.obj"), str(SAMPLES / "crop_top.obj")
SMALL = ["--patches-a", "8", "--patches-b", "8", "--segment-max", "3", "--cap", "40", "--time-limit", "10"]


def reconfig(*args, cwd=None):
    """Run ``python -m engine *args`` with this checkout's engine; (status, stdout, stderr)."""
    env = dict(os.environ, PYTHONPATH=str(ROOT) + os.pathsep + os.environ.get("PYTHONPATH", ""))
    p = subprocess.run([sys.executable, "-m", "engine", *map(str, args)], capture_output=True, text=True,
                       env=env, cwd=cwd, timeout=120)
    return p.returncode, p.stdout, p.stderr


def refused(*args, names=()):
    """Assert a clean refusal: status 2, stderr exactly one 'reconfig: ...' line that
    names every one of ``names``, no traceback. Returns the message."""
    rc, out, err = reconfig(*args)
    assert "Traceback" not in err, err
    assert rc == 2, (rc, out, err)
    lines = err.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith("reconfig: "), err
    for name in names:
        assert str(name) in lines[0], (name, lines[0])
    return lines[0]


# --- bad inputs ------------------------------------------------------------------------


def _unreadable(tmp_path):
    """A mesh file this process cannot read: a real mesh without read permission, or, for
    root (who reads every file), a name for a write-only kernel file (reading it is
    refused to root too). None where neither exists."""
    if os.geteuid() != 0:
        locked = tmp_path / "locked.obj"
        locked.write_bytes(SAMPLES.joinpath("skirt.obj").read_bytes())
        locked.chmod(0)
        return locked
    for target in ("/sys/bus/pci/rescan",):
        try:
            with open(target, "rb") as fh:
                fh.read(1)
        except PermissionError:
            link = tmp_path / "locked.obj"
            link.symlink_to(target)
            return link
        except OSError:
            continue
    return None


@pytest.fixture
def bad_meshes(tmp_path):
    """name -> path of a garment file that cannot be used."""
    garbage = tmp_path / "garbage.obj"
    garbage.write_bytes(np.random.default_rng(1).integers(0, 256, 3000, dtype=np.uint8).tobytes())
    text = tmp_path / "notes.obj"  # a text file, but not a mesh
    text.write_text("Dear tailor,\nthis is a shopping list, not a mesh.\n- thread\n- 12 buttons\n")
    v, f = square_sheet(n=12)
    return {
        "missing": tmp_path / "missing.obj",
        "garbage": garbage,
        "text": text,
        "unreadable": _unreadable(tmp_path),
        "folder": tmp_path,
        "one_triangle": write_obj(tmp_path / "one.obj", [[0, 0, 0], [0.5, 0, 0], [0, 0.5, 0]], [[0, 1, 2]]),
        # a fin: three triangles on one edge, on a sheet big enough to pass the face count
        "non_manifold": write_obj(tmp_path / "fin.obj", np.vstack([v, [[0.2, 0.2, 0.3]]]),
                                  np.vstack([f, [[f[40][0], f[40][1], len(v)]]])),
    }


# what the message must say about each (any one of the alternatives)
PROBLEM = {"missing": ("no such file",), "garbage": ("damaged", "no vertices"), "folder": ("not a file",),
           "text": ("contains no vertices",), "unreadable": ("Permission denied",),
           "one_triangle": ("only 1 face",), "non_manifold": ("not manifold",)}


def _bad(bad_meshes, kind):
    if bad_meshes[kind] is None:
        pytest.skip("no file here is unreadable to this user (root, and no write-only kernel file)")
    return bad_meshes[kind]


@pytest.mark.parametrize("kind", sorted(PROBLEM))
def test_inspect_refuses_a_bad_mesh(bad_meshes, kind):
    path = _bad(bad_meshes, kind)
    msg = refused("inspect", path, names=[path.name])
    assert any(why in msg for why in PROBLEM[kind]), msg
    if kind == "unreadable":  # a permissions problem, not a damaged file: say what to do about it
        assert "damaged" not in msg and "permissions" in msg, msg


@pytest.mark.parametrize("kind", ["missing", "text", "unreadable", "one_triangle", "non_manifold"])
def test_design_refuses_a_bad_mesh_before_the_first_step(bad_meshes, tmp_path, kind):
    out = tmp_path / "out"
    _bad(bad_meshes, kind)
    # design repairs a mesh whose only problem repair fixes (the fin) unless told not to
    no_repair = ["--no-repair"] if kind == "non_manifold" else []
    msg = refused("design", bad_meshes[kind], TOP, "-o", out, "--progress", *SMALL, *no_repair,
                  names=[bad_meshes[kind].name])
    assert any(why in msg for why in PROBLEM[kind]), msg
    assert not out.exists()  # nothing made for a design that never started


def test_layout_and_segments_refuse_a_garbage_mesh(bad_meshes):
    refused("layout", bad_meshes["garbage"], "--patches", "8", names=["garbage.obj"])
    refused("segments", bad_meshes["one_triangle"], "--patches", "8", names=["one.obj", "only 1 face"])


def test_export_refuses_a_damaged_design_file(tmp_path):
    bad = tmp_path / "design.json"
    bad.write_text("{ not json")
    refused("export", bad, "-f", "svg", "-o", tmp_path / "p.svg", names=["design.json", "damaged"])
    assert not (tmp_path / "p.svg").exists()


# --- bad output paths ------------------------------------------------------------------


@pytest.mark.parametrize("out, why", [
    ("/dev/null/x", "/dev/null is not a folder"),
    ("/proc/reconfig-out", "files cannot be made in /proc"),
    ("/sys/reconfig-out", "files cannot be made in /sys"),
])
def test_design_refuses_an_unwritable_folder_before_computing(out, why):
    msg = refused("design", SKIRT, TOP, "-o", out, "--progress", *SMALL, names=[out])
    assert why in msg


def test_design_refuses_a_folder_where_a_result_file_goes(tmp_path):
    (tmp_path / "report.json").mkdir()
    refused("design", SKIRT, TOP, "-o", tmp_path, "--progress", *SMALL, names=[tmp_path / "report.json", "is a folder"])


def test_design_refuses_a_file_as_its_folder(tmp_path):
    f = tmp_path / "taken"
    f.write_text("mine")
    refused("design", SKIRT, TOP, "-o", f, "--progress", *SMALL, names=[f, "not a folder"])
    assert f.read_text() == "mine"


@pytest.fixture
def design_file(tmp_path):
    from engine.files.design_io import save_design
    from export_fixtures import make_small_design

    path = tmp_path / "design.json"
    save_design(make_small_design(), path)
    return path


@pytest.mark.parametrize("out, why", [
    ("/proc/x.pdf", "files cannot be made in /proc"),
    ("/dev/null/x.pdf", "/dev/null is not a folder"),
    ("/nonexistent-folder/x.pdf", "does not exist"),
])
def test_export_refuses_an_unwritable_file(design_file, out, why):
    assert why in refused("export", design_file, "-f", "pdf-tiled", "-o", out, names=[out])


def test_export_refuses_a_folder_as_its_file(design_file, tmp_path):
    refused("export", design_file, "-f", "svg", "-o", tmp_path, names=[tmp_path, "is a folder"])


def test_match_layout_segments_and_samples_refuse_bad_outputs_before_computing(tmp_path):
    refused("match", SKIRT, TOP, "-o", "/proc/m.json", "--progress", *SMALL, names=["/proc/m.json"])
    refused("layout", SKIRT, "--patches", "8", "-o", "/dev/null/l.json", "--progress", names=["/dev/null/l.json"])
    refused("layout", SKIRT, "--patches", "8", "--png", "/proc/l.png", "--progress", names=["/proc/l.png"])
    refused("segments", SKIRT, "--patches", "8", "-o", tmp_path, "--progress", names=[tmp_path, "is a folder"])
    refused("samples", "make", "crop_top", "-o", "/sys/top.obj", names=["/sys/top.obj"])
    refused("samples", "make", "crop_top", "-o", tmp_path, names=[tmp_path, "is a folder"])


def test_a_good_output_path_is_left_as_it_was(tmp_path):
    # the check makes and removes a probe file: the folder is empty afterwards
    from engine.files.output_paths import check_output_file, check_output_folder

    check_output_file(tmp_path / "a.json")
    check_output_folder(tmp_path / "new" / "deeper")
    assert list(tmp_path.iterdir()) == []
