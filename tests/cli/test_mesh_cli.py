"""``reconfig inspect``: exit 0 for a usable garment, 2 with the message otherwise."""

import json

import numpy as np
import trimesh

from engine.cli import main
from meshes import plain_tube


def _tube_file(tmp_path, scale=1.0, name="tube.obj"):
    v, f = plain_tube()
    p = tmp_path / name
    trimesh.Trimesh(v * scale, f, process=False).export(p)
    return p


def test_inspect_usable_garment(tmp_path, capsys):
    p = _tube_file(tmp_path)
    assert main(["inspect", str(p)]) == 0
    out = capsys.readouterr().out
    assert "usable            yes" in out and "boundary loops    2" in out


def test_inspect_json(tmp_path, capsys):
    p = _tube_file(tmp_path, scale=100.0)
    assert main(["inspect", str(p), "--json"]) == 0
    d = json.loads(capsys.readouterr().out)
    assert d["usable"] is True and d["units"] == "cm" and d["boundary_loops"] == 2
    assert abs(max(d["extent"]) - 0.6) < 1e-6


def test_inspect_unusable_garment_exits_2_with_message(tmp_path, capsys):
    s = trimesh.creation.icosphere(subdivisions=1, radius=0.3)
    p = tmp_path / "ball.obj"
    s.export(p)
    assert main(["inspect", str(p)]) == 2
    captured = capsys.readouterr()
    assert "ball.obj" in captured.err and "closed surface" in captured.err
    assert "Traceback" not in captured.err


def test_inspect_missing_and_garbage_files_exit_2(tmp_path, capsys):
    assert main(["inspect", str(tmp_path / "none.obj")]) == 2
    assert "no such file" in capsys.readouterr().err
    p = tmp_path / "junk.ply"
    p.write_bytes(np.random.default_rng(3).integers(0, 256, 500, dtype=np.uint8).tobytes())
    assert main(["inspect", str(p)]) == 2
    err = capsys.readouterr().err
    assert "junk.ply" in err and "Traceback" not in err


def test_inspect_units_option(tmp_path, capsys):
    p = _tube_file(tmp_path, scale=1000.0, name="tube_mm.obj")
    assert main(["inspect", str(p), "--units", "mm", "--json"]) == 0
    d = json.loads(capsys.readouterr().out)
    assert d["units"] == "mm" and d["units_guessed"] is False
    assert main(["inspect", str(p), "--units", "m"]) == 0  # obeyed, with a warning
    assert "check the units" in capsys.readouterr().out


def test_inspect_repair_option(tmp_path, capsys):
    v, f = plain_tube()
    a, b = f[10][0], f[10][1]
    p = tmp_path / "fin.obj"
    trimesh.Trimesh(np.vstack([v, [[0.5, 0.3, 0.0]]]), np.vstack([f, [[a, b, len(v)]]]), process=False).export(p)
    assert main(["inspect", str(p)]) == 2
    assert "not manifold" in capsys.readouterr().err
    assert main(["inspect", str(p), "--repair"]) == 0
    assert "repaired          yes" in capsys.readouterr().out


def test_inspect_names_the_working_resolution_and_the_carrying_back(tmp_path, capsys, monkeypatch):
    from engine.mesh import validate

    monkeypatch.setattr(validate, "WORKING_FACES", 300)
    p = _tube_file(tmp_path)  # 528 faces
    assert main(["inspect", str(p)]) == 0
    out = capsys.readouterr().out
    assert "working copy      about 300 faces, remeshed (the method's working resolution); " \
           "results carried back to the file's 528 faces" in out
    assert "carries its results back to these 528 faces" in out
    assert main(["inspect", str(p), "--json"]) == 0
    assert json.loads(capsys.readouterr().out)["working_faces"] == 300
    monkeypatch.setattr(validate, "WORKING_FACES", 20000)
    assert main(["inspect", str(p)]) == 0
    assert "working copy" not in capsys.readouterr().out
