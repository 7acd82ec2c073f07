"""The sample generator: determinism against the bundled pair, bodies, bad settings, CLI."""

from __future__ import annotations

import importlib.util

import numpy as np
import pytest

from engine.cli import main
from engine.errors import SettingsError
from engine.samples import BodyMeasurements, GARMENT_TYPES, garment_types, make_garment, read_obj
from engine.samples.body import ellipse_axes
from repo import ROOT
from samples_checks import boundary_loops, directed_edges_unique, min_angles_deg, n_components

def _script():
    spec = importlib.util.spec_from_file_location("make_samples", ROOT / "scripts" / "make_samples.py")
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    return mod


def test_script_reproduces_the_bundled_pair(tmp_path, samples_dir):
    paths = _script().write_pair(tmp_path)
    assert sorted(p.name for p in paths) == ["crop_top.obj", "skirt.obj"]
    for p in paths:
        new, old = read_obj(p), read_obj(samples_dir / p.name)
        assert np.array_equal(new.faces, old.faces)
        assert np.allclose(new.vertices, old.vertices, atol=1e-6)
        assert p.read_bytes() == (samples_dir / p.name).read_bytes()


def test_ellipse_axes_give_the_girth():
    a, b = ellipse_axes(0.9, 1.3)
    t = np.linspace(0, 2 * np.pi, 20001)
    pts = np.stack([a * np.cos(t), b * np.sin(t)], axis=1)
    assert np.linalg.norm(np.diff(pts, axis=0), axis=1).sum() == pytest.approx(0.9, rel=1e-4)
    assert a / b == pytest.approx(1.3)


def test_garment_types_names():
    assert garment_types() == list(GARMENT_TYPES)
    assert len(garment_types()) >= 8


def test_other_body_and_style_through_the_command_line(tmp_path, capsys):
    # A short body whose waist is larger than its hips, a longer flared leg: still clean.
    out = tmp_path / "shorts.obj"
    rc = main(["samples", "make", "shorts", "-o", str(out), "--height", "1.55", "--waist", "1.0",
               "--hip", "0.95", "--length", "0.45", "--flare", "0.3", "--faces", "3000"])
    assert rc == 0
    assert "shorts" in capsys.readouterr().out
    g = read_obj(out)
    assert 2000 <= g.n_faces <= 4500
    assert n_components(g.faces) == 1 and boundary_loops(g.faces) == 3
    assert directed_edges_unique(g.faces)
    assert (min_angles_deg(g.vertices, g.faces) > 20).mean() >= 0.99
    assert g.vertices[:, 1].max() == pytest.approx(0.625 * 1.55, abs=0.005)  # cut at the waist
    assert 0.3 <= g.area() <= 0.8


def test_samples_list_prints_every_type(capsys):
    assert main(["samples", "list"]) == 0
    out = capsys.readouterr().out
    for name in garment_types():
        assert name in out


@pytest.mark.parametrize(
    "kind, style, words",
    [
        ("ballgown", {}, "unknown garment type"),
        ("straight_skirt", {"length": -0.2}, "length"),
        ("straight_skirt", {"length": 5.0}, "length"),
        ("long_pants", {"flare": -1.0}, "flare"),
        ("dress", {"sleeve_length": 0.2}, "sleeve_length"),
        ("short_sleeve_shirt", {"sleeve_length": 0.0}, "sleeve_length"),
        ("crop_top", {"length": float("nan")}, "length"),
        ("vest", {"length": "long"}, "length"),
    ],
)
def test_bad_style_is_a_settings_error(kind, style, words):
    with pytest.raises(SettingsError, match=words):
        make_garment(kind, **style)


@pytest.mark.parametrize(
    "body, words",
    [
        ({"height": -1.7}, "height"),
        ({"height": 170.0}, "height"),
        ({"waist": 0.0}, "waist"),
        ({"hip": 3.0}, "hip"),
    ],
)
def test_bad_body_is_a_settings_error(body, words):
    with pytest.raises(SettingsError, match=words):
        BodyMeasurements(**body)


def test_bad_faces_and_cli_error_exit(tmp_path, capsys):
    with pytest.raises(SettingsError, match="target_faces"):
        make_garment("vest", target_faces=100)
    assert main(["samples", "make", "ballgown", "-o", str(tmp_path / "x.obj")]) == 2
    assert "unknown garment type" in capsys.readouterr().err


def _angular_reversals(garment, height_above_hem: float) -> int:
    """How often the horizontal section's outline turns back around the axis (a knife
    pleat folding over itself turns back twice)."""
    import trimesh

    mesh = trimesh.Trimesh(garment.vertices, garment.faces, process=False)
    y = garment.vertices[:, 1].min() + height_above_hem
    outline = max(mesh.section(plane_origin=[0, y, 0], plane_normal=[0, 1, 0]).discrete, key=len)
    step = np.diff(np.unwrap(np.arctan2(outline[:, 2], outline[:, 0])))
    sign = np.sign(step[np.abs(step) > 1e-4])
    return int((np.diff(sign) != 0).sum())


def test_pleated_skirt_folds_back_on_itself_and_its_depth_is_a_setting(samples_dir):
    from engine.samples.skirts import PLEAT_COUNT

    pleated = read_obj(samples_dir / "pleated_skirt.obj")
    assert pleated.faces.max() < len(pleated.vertices) and boundary_loops(pleated.faces) == 2
    assert n_components(pleated.faces) == 1 and directed_edges_unique(pleated.faces)
    assert _angular_reversals(pleated, 0.15) == 2 * PLEAT_COUNT
    flat = make_garment("pleated_skirt", target_faces=3000, pleat_depth=0.0)
    assert _angular_reversals(flat, 0.15) == 0
    # the folds take fabric: far more of it than the same skirt without pleats
    assert pleated.area() > 1.5 * flat.area()
    with pytest.raises(SettingsError, match="pleat_depth"):
        make_garment("pleated_skirt", pleat_depth=0.5)


def _fold_spectrum(garment, below_waist: float) -> tuple[np.ndarray, float]:
    """The horizontal section ``below_waist`` metres under the garment's top: the
    amplitudes (metres) of its radius's harmonics around the axis (the angle taken on
    the section's ellipse, width/depth 1.3, so folds evenly spaced on it show as one
    harmonic), and the section's length (metres)."""
    import trimesh

    mesh = trimesh.Trimesh(garment.vertices, garment.faces, process=False)
    y = garment.vertices[:, 1].max() - below_waist
    outline = max(mesh.section(plane_origin=[0, y, 0], plane_normal=[0, 1, 0]).discrete, key=len)
    x, z = outline[:, 0] / 1.3, outline[:, 2]
    angle, order = np.arctan2(z, x), np.argsort(np.arctan2(z, x))
    t = np.linspace(-np.pi, np.pi, 1024, endpoint=False)
    radius = np.interp(t, angle[order], np.hypot(x, z)[order], period=2 * np.pi)
    return 2 * np.abs(np.fft.rfft(radius)) / len(t), float(np.linalg.norm(np.diff(outline, axis=0), axis=1).sum())


def test_gathered_skirt_takes_up_its_fabric_in_soft_folds_that_open_out(samples_dir):
    from engine.samples.skirts import GATHER_COUNT, gather_depth

    gathered = read_obj(samples_dir / "gathered_skirt.obj")
    plain = make_garment("gathered_skirt", target_faces=3000, fullness=1.0)
    for below in (0.15, 0.3, 0.5):  # from under the band to near the hem
        spectrum, length = _fold_spectrum(gathered, below)
        # GATHER_COUNT folds, evenly spaced: their harmonic stands above every other fold-sized one
        assert 6 + int(np.argmax(spectrum[6:40])) == GATHER_COUNT
        assert spectrum[GATHER_COUNT] > 0.005
        plain_spectrum, plain_length = _fold_spectrum(plain, below)
        assert plain_spectrum[GATHER_COUNT] < 0.001  # fullness 1: no fabric to gather, no folds
        assert length > 1.15 * plain_length  # the folds hold the extra fabric
    # deep and close under the band, opening out as the skirt widens: depth / width falls
    assert gather_depth(np.array([2.0]))[0] > gather_depth(np.array([1.3]))[0] > 0.0 == gather_depth(np.array([0.9]))[0]
    with pytest.raises(SettingsError, match="fullness"):
        make_garment("gathered_skirt", fullness=5.0)


def test_gathered_skirt_fullness_through_the_command_line(tmp_path, capsys):
    out = tmp_path / "gathers.obj"
    assert main(["samples", "make", "gathered_skirt", "-o", str(out), "--fullness", "1.6", "--faces", "3000"]) == 0
    assert "gathered_skirt" in capsys.readouterr().out
    g = read_obj(out)
    assert n_components(g.faces) == 1 and boundary_loops(g.faces) == 2 and directed_edges_unique(g.faces)
    # waist to hem: the default length on the 1.70 m body
    assert g.vertices[:, 1].max() - g.vertices[:, 1].min() == pytest.approx(0.6, abs=0.01)


def test_lengths_scale_with_the_stature_and_ratios_do_not(monkeypatch):
    import dataclasses

    from engine.samples import garments

    seen = {}

    class Built(Exception):
        pass

    def build(body, kind, **values):
        seen.update(values)
        raise Built

    gt = dataclasses.replace(garments.GARMENT_TYPES["gathered_skirt"], build=build)
    monkeypatch.setitem(garments.GARMENT_TYPES, "gathered_skirt", gt)
    with pytest.raises(Built):
        make_garment("gathered_skirt", BodyMeasurements(height=1.36, waist=0.6, hip=0.8))
    # a body 0.8 times as tall: the length scaled, the flare and the fullness (ratios) kept
    assert seen == {"length": pytest.approx(0.48), "flare": 0.15, "fullness": 2.0}
