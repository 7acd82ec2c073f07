"""``reconfig layout``: prints the statistics, writes JSON and PNG, refuses bad requests."""

import json

import numpy as np

from engine.cli import main
from meshes import write_cylinder_obj


def test_layout_command_writes_json_and_png(tmp_path, capsys):
    mesh = tmp_path / "tube.obj"
    write_cylinder_obj(mesh)
    out, png = tmp_path / "layout.json", tmp_path / "layout.png"
    rc = main(["layout", str(mesh), "--patches", "8", "--units", "m", "-o", str(out), "--png", str(png)])
    assert rc == 0
    text = capsys.readouterr().out
    assert "patches (asked 8)" in text and "within +-5%" in text and "time:" in text
    data = json.loads(out.read_text())
    from engine.files.jsonio import from_jsonable
    from engine.model import PatchLayout

    lay = from_jsonable(PatchLayout, data["layout"])
    # the file holds the layout the text reports: every face in one of the 8 patches asked
    n = lay.n_patches
    assert f"768 faces, {n} patches (asked 8)" in text and 6 <= n <= 10
    assert lay.face_patch.shape == (2 * 32 * 12,)
    assert set(np.unique(lay.face_patch)) == set(range(n))
    stats = lay.stats
    assert stats["n_patches"] == n and stats["n_faces"] == 768 and stats["requested"] == 8
    assert stats["failed_faces"] == 0 and stats["all_disks"]
    assert f"{100 * stats['within_5pct']:.1f}% within +-5%" in text
    from PIL import Image

    img = np.asarray(Image.open(png).convert("RGB"))
    assert img.shape[0] > 100 and len(np.unique(img.reshape(-1, 3), axis=0)) > 8  # not blank


def test_layout_command_too_many_patches_exits_2(tmp_path, capsys):
    mesh = tmp_path / "tube.obj"
    write_cylinder_obj(mesh, 20, 8)  # 320 faces: a usable mesh, too coarse for 40 patches of 20 faces
    rc = main(["layout", str(mesh), "--patches", "40", "--units", "m"])
    assert rc == 2
    assert "too few for 40 patches" in capsys.readouterr().err
