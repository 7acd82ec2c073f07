"""The settings schema (engine.settings): one entry per Settings field, and the window's
dock, the command line and the pipeline all holding to its ranges and messages."""

import dataclasses

import numpy as np
import pytest

from engine.cli import build_parser, main
from engine.errors import SettingsError
from engine.mesh import UNIT_CHOICES
from engine.model import Garment, Settings
from engine.settings import SCHEMA, STEP_SETTINGS, STEP_TITLES, STEPS, check_setting, validate

RANGED = [name for name, spec in SCHEMA.items() if spec.range is not None]


def test_every_settings_field_has_a_schema_entry_and_every_entry_a_field():
    fields = [f.name for f in dataclasses.fields(Settings)]
    assert fields == list(SCHEMA)
    defaults = Settings()
    for name, spec in SCHEMA.items():
        assert spec.label and spec.help.endswith("."), name
        assert spec.default == getattr(defaults, name) and isinstance(spec.default, spec.kind), name
        assert spec.step in STEPS or spec.step is None, name
        assert (spec.range is None) == (spec.kind is bool), name
        if spec.range is not None:
            lo, hi = spec.range
            assert lo <= spec.default <= hi, name
    validate(defaults)


def test_the_steps_their_titles_and_settings_are_the_schemas():
    from engine import pipeline

    assert pipeline.STEPS == STEPS and set(STEP_TITLES) == set(STEPS)
    assert pipeline.STEP_SETTINGS == STEP_SETTINGS
    read = [name for names in STEP_SETTINGS.values() for name in names]
    assert sorted(read) == sorted(n for n, s in SCHEMA.items() if s.step is not None)


@pytest.mark.parametrize("name", RANGED)
def test_a_value_out_of_range_is_refused_naming_the_field_the_value_and_the_range(name):
    spec = SCHEMA[name]
    lo, hi = spec.range
    too_big = spec.kind(hi + 1)
    with pytest.raises(SettingsError) as err:
        validate(dataclasses.replace(Settings(), **{name: too_big}))
    message = str(err.value)
    assert name in message and spec.label in message and spec.range_text() in message
    assert f" {too_big if spec.kind is int else format(too_big, 'g')}: " in message
    with pytest.raises(SettingsError, match=name):
        check_setting(name, spec.kind(lo - 1))
    if spec.kind is int:
        with pytest.raises(SettingsError, match="whole number"):
            check_setting(name, lo + 0.5)
    assert check_setting(name, spec.kind(lo)) == lo


def test_the_pipeline_refuses_out_of_range_settings_before_any_work():
    from engine import pipeline

    g = Garment("g", vertices=np.eye(3), faces=np.array([[0, 1, 2]]))
    design = pipeline.new_design(g, g, Settings(patches_a=1))
    with pytest.raises(SettingsError, match=r"patches_a .*1: use 2 to 500 patches"):
        pipeline.decompose(design)
    with pytest.raises(SettingsError, match="time_limit"):
        pipeline.run_all(g, g, Settings(time_limit=0.0))  # a match setting, refused before decompose



def test_a_smallest_region_larger_than_the_largest_is_refused_naming_both():
    from engine.settings import validate

    with pytest.raises(SettingsError, match=r"Smallest region \(patches\) \(4\) is more than Largest region"):
        validate(Settings(segment_min=4, segment_max=3))
    with pytest.raises(SettingsError, match="Smallest region"):
        validate(Settings(segment_min=4, segment_max=3), "decompose")
    validate(Settings(segment_min=4, segment_max=3), "fit")  # the fit does not read them
    validate(Settings(segment_min=3, segment_max=3))

def test_with_settings_marks_the_step_the_schema_names_stale():
    from engine import edits
    from gui_helpers import tube_design

    design = tube_design()
    assert design.layout_a is not None and design.matches and design.panels
    for name, spec in SCHEMA.items():
        if spec.step is None:
            continue
        if spec.kind is bool:
            value = not spec.default
        else:
            value = spec.range[0] if spec.default != spec.range[0] else spec.range[1]
        changed = edits.with_settings(design, dataclasses.replace(design.settings, **{name: value}))
        assert changed.stale == list(STEPS[STEPS.index(spec.step):]), name


# (command line before the flag, flag, setting); files that do not exist: the settings are
# checked before any file is read
FLAGS = [
    (["design", "a.obj", "b.obj", "-o", "out"], "--patches-a", "patches_a"),
    (["design", "a.obj", "b.obj", "-o", "out"], "--patches-b", "patches_b"),
    (["design", "a.obj", "b.obj", "-o", "out"], "--time-limit", "time_limit"),
    (["design", "a.obj", "b.obj", "-o", "out"], "--segment-max", "segment_max"),
    (["design", "a.obj", "b.obj", "-o", "out"], "--cap", "candidate_cap"),
    (["design", "a.obj", "b.obj", "-o", "out"], "--segment-budget", "segment_budget"),
    (["design", "a.obj", "b.obj", "-o", "out"], "--segment-time", "segment_time_limit"),
    (["design", "a.obj", "b.obj", "-o", "out"], "--max-oversize", "max_oversize"),
    (["design", "a.obj", "b.obj", "-o", "out"], "--fold-allowance", "fold_allowance"),
    (["match", "a.obj", "b.obj", "-o", "m.json"], "--patches-a", "patches_a"),
    (["layout", "a.obj"], "--patches", "patches_a"),
    (["layout", "a.obj"], "--max-stretch", "max_stretch"),
    (["segments", "a.obj"], "--patches", "patches_a"),
    (["segments", "a.obj"], "--max-size", "segment_max"),
    (["segments", "a.obj"], "--cap", "candidate_cap"),
    (["segments", "a.obj"], "--budget", "segment_budget"),
    (["segments", "a.obj"], "--search-time", "segment_time_limit"),
    (["segments", "a.obj"], "--max-distortion", "max_distortion"),
    (["segments", "a.obj"], "--fold-allowance", "fold_allowance"),
]


@pytest.mark.parametrize("command, flag, name", FLAGS, ids=[f"{c[0]} {f}" for c, f, _ in FLAGS])
def test_a_flag_out_of_range_exits_2_with_the_schemas_message(tmp_path, monkeypatch, capsys, command, flag, name):
    monkeypatch.chdir(tmp_path)
    spec = SCHEMA[name]
    value = spec.kind(spec.range[1] + 1)
    with pytest.raises(SettingsError) as expected:
        check_setting(name, value, who=flag)
    assert main([*command, flag, str(value)]) == 2
    assert capsys.readouterr().err.strip() == f"reconfig: {expected.value}"
    assert not any(tmp_path.iterdir())


def test_flags_take_their_help_and_default_from_the_schema():
    parser = build_parser()
    sub = next(a for a in parser._actions if a.dest == "command").choices
    seen = 0
    for command, flag, name in FLAGS:
        action = next(a for a in sub[command[0]]._actions if flag in a.option_strings)
        spec = SCHEMA[name]
        assert action.default == spec.default and action.type is spec.kind, (command[0], flag)
        assert spec.range_text().replace("%", "%%") in action.help, (command[0], flag)
        seen += 1
    assert seen == len(FLAGS)
    for command in ("design", "match", "layout", "segments", "inspect"):
        units = next(a for a in sub[command]._actions if "--units" in a.option_strings)
        assert tuple(units.choices) == UNIT_CHOICES, command


def test_the_windows_units_menu_is_the_engines():
    pytest.importorskip("PySide6")
    from reconfig_gui import garment_io

    assert garment_io.UNITS == UNIT_CHOICES


@pytest.mark.gui
def test_the_dock_shows_every_shown_setting_in_its_step_with_the_schemas_range(qtbot):
    pytest.importorskip("PySide6")
    from PySide6.QtWidgets import QCheckBox

    from reconfig_gui import units
    from reconfig_gui.settings_dock import SettingsPanel

    panel = SettingsPanel(units=units.get("mm"))
    qtbot.addWidget(panel)
    shown = [name for name, spec in SCHEMA.items() if spec.shown]
    assert sorted(panel.editors) == sorted(shown)
    for name in shown:
        spec, editor = SCHEMA[name], panel.editors[name]
        assert panel.groups[spec.step].isAncestorOf(editor), name
        assert editor.toolTip() == spec.help and panel.labels[name].toolTip() == spec.help, name
        assert panel.label_text(name).startswith(spec.label), name
        if isinstance(editor, QCheckBox):
            assert spec.kind is bool, name
            continue
        factor = 1000.0 if spec.unit == "m" else 100.0 if spec.unit == "share" else 1.0
        lo, hi = spec.range
        assert editor.minimum() == pytest.approx(lo * factor) and editor.maximum() == pytest.approx(hi * factor), name
    panel.show_settings(Settings())
    for name in shown:
        assert panel.value(name) == pytest.approx(SCHEMA[name].default), name
    # a value entered at the bottom of a percent range reaches the engine inside the range
    got = []
    panel.setting_changed.connect(lambda n, v: got.append((n, v)))
    panel.set_value("max_stretch", SCHEMA["max_stretch"].range[0])
    assert got and got[-1][0] == "max_stretch"
    check_setting("max_stretch", got[-1][1])
