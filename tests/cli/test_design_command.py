"""`reconfig design` end to end on the bundled pair, with small settings."""

import json

import numpy as np
import pytest

from engine.cli import main
from engine.files.design_io import design_to_dict, load_design
from engine.files.jsonio import to_jsonable
from engine.measures.report import DIAGNOSTIC_KEYS, IP_KEYS, METRIC_KEYS, TIMING_KEYS

SMALL = ["--patches-a", "8", "--patches-b", "8", "--segment-max", "3", "--cap", "40", "--time-limit", "10"]


@pytest.fixture(scope="module")
def design_out(tmp_path_factory):
    from conftest import SAMPLES

    out = tmp_path_factory.mktemp("design")
    rc = main(["design", str(SAMPLES / "skirt.obj"), str(SAMPLES / "crop_top.obj"), "-o", str(out), *SMALL])
    assert rc == 0
    return out


def test_design_writes_all_four_files(design_out):
    names = sorted(p.name for p in design_out.iterdir())
    assert names == ["design.json", "panels.svg", "preview.png", "report.json"]
    svg = (design_out / "panels.svg").read_text()
    assert 'width="' in svg and "mm" in svg.split("width=", 1)[1][:20]
    from PIL import Image

    img = np.asarray(Image.open(design_out / "preview.png").convert("L"))
    assert (img < 250).mean() > 0.05  # the garments are drawn, not a blank page


def test_report_has_exactly_the_documented_keys(design_out):
    rep = json.loads((design_out / "report.json").read_text())
    assert set(rep) == {"metrics", "timings_s", "ip", "diagnostics"}
    assert set(rep["diagnostics"]) == set(DIAGNOSTIC_KEYS)
    assert set(rep["metrics"]) == set(METRIC_KEYS)
    assert set(rep["timings_s"]) == set(TIMING_KEYS)
    assert set(rep["ip"]) == set(IP_KEYS)
    m = rep["metrics"]
    assert m["panels"] >= 1 and m["patches_a"] >= 6 and m["patches_b"] >= 6
    assert 0.0 < m["R_A"] <= 1.0 and m["E_rec"] >= 0.0 and m["D_p"] > 0.5
    assert rep["ip"]["status"] in ("optimal", "feasible")


def test_design_json_reads_back_equal(design_out):
    raw = json.loads((design_out / "design.json").read_text())
    design = load_design(design_out / "design.json")
    assert json.loads(json.dumps(design_to_dict(design))) == raw
    # every patch of each garment is covered exactly once by the matched segments
    for side, layout, segs in (("a", design.layout_a, design.segments_a), ("b", design.layout_b, design.segments_b)):
        covered = sorted(p for m in design.matches for p in segs[getattr(m, side)].patches)
        assert covered == list(range(layout.n_patches))
    assert len(design.panels) == len(design.matches)
    assert set(design.assembly) == {"A", "B"}
    assert to_jsonable(design.settings)["patches_a"] == 8


def test_bad_input_fails_cleanly_and_leaves_nothing(tmp_path, capsys):
    bad = tmp_path / "bad.obj"
    bad.write_text("this is not a mesh\n")
    out = tmp_path / "out"
    from conftest import SAMPLES

    rc = main(["design", str(bad), str(SAMPLES / "crop_top.obj"), "-o", str(out), *SMALL])
    assert rc == 2
    err = capsys.readouterr().err
    assert "bad.obj" in err and "Traceback" not in err
    assert not out.exists() or not any(out.iterdir())


def test_impossible_settings_exit_2(tmp_path, capsys):
    from conftest import SAMPLES

    rc = main(["design", str(SAMPLES / "skirt.obj"), str(SAMPLES / "crop_top.obj"), "-o", str(tmp_path / "o"),
               "--patches-a", "1"])
    assert rc == 2
    assert "patches" in capsys.readouterr().err
    rc = main(["design", str(SAMPLES / "skirt.obj"), str(SAMPLES / "crop_top.obj"), "-o", str(tmp_path / "o"),
               "--max-oversize", "-0.1"])
    assert rc == 2
    assert "--max-oversize" in capsys.readouterr().err
    assert not (tmp_path / "o").exists()


def test_report_seam_figures_agree_with_the_assembly_plans(design_out):
    from engine.assembly.sewing.seams import within_ease

    rep = json.loads((design_out / "report.json").read_text())
    design = load_design(design_out / "design.json")
    for g in ("A", "B"):
        s, plan = rep["metrics"]["seams"][g], design.assembly[g]
        assert s["count"] == len(plan.seams) > 0
        ok = [within_ease(x.length_first, x.length_second) for x in plan.seams]
        assert s["within"] == pytest.approx(sum(ok) / len(ok))
        assert set(s["not_meeting"]) == {x.label for x in plan.seams if x.meet_3d > 0.005}
        assert len(plan.lines) == len(design.panels)
