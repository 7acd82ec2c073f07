"""How design and match read their two garments: a mesh repair fixes is repaired (unless
--no-repair), and every loader warning reaches stderr naming the garment."""

import argparse

import numpy as np
import pytest
import trimesh

from engine.cli.commands.pair_args import add_pair_arguments, load_pair
from engine.errors import GarmentError
from meshes import plain_tube, write_obj


def _args(*argv):
    p = argparse.ArgumentParser()
    add_pair_arguments(p)
    return p.parse_args([str(a) for a in argv])


def _files(tmp_path):
    v, f = plain_tube(n=32, rows=12, radius=0.2, height=0.6)
    b = trimesh.creation.cylinder(radius=0.006, height=0.002, sections=48)
    b.apply_translation([0.0, 0.3, 0.205])
    button = write_obj(tmp_path / "top_button.obj", np.vstack([v, b.vertices]), np.vstack([f, b.faces + len(v)]))
    inches = write_obj(tmp_path / "skirt_in.obj", v / 0.0254, f)
    return button, inches, len(f)


def test_a_repairable_garment_is_repaired_and_every_warning_is_printed(tmp_path, capsys):
    button, inches, n_faces = _files(tmp_path)
    ga, gb = load_pair(_args(button, inches))
    assert ga.n_faces == n_faces and gb.units == "in"
    err = capsys.readouterr().err
    assert "garment A (top_button.obj): warning: repaired when opened" in err
    assert "removed 1 small separate piece" in err
    assert "garment B (skirt_in.obj): warning: units guessed as in" in err


def test_no_repair_refuses_it(tmp_path):
    button, inches, _ = _files(tmp_path)
    with pytest.raises(GarmentError, match="top_button.obj: has 2 separate pieces"):
        load_pair(_args(button, inches, "--no-repair"))


def test_up_axes_per_garment(tmp_path, capsys):
    v, f = plain_tube(n=32, rows=12, radius=0.2, height=0.6)
    zup = write_obj(tmp_path / "skirt_zup.obj", v[:, [0, 2, 1]] * [1, -1, 1], f)  # (x, -z, y): y up became z up
    ga, gb = load_pair(_args(zup, zup, "--up-b", "y"))
    assert (ga.up, gb.up) == ("z", "y")
    assert np.allclose(ga.vertices, v) and not np.allclose(gb.vertices, v)
    err = capsys.readouterr().err
    assert "garment A (skirt_zup.obj): warning: the garment stands along z" in err
    assert "garment B" not in err
