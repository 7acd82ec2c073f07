"""`reconfig match` on the bundled pair, with small settings: the matches, the solver
status, and the designer's decisions given as flags."""

import json

import pytest

from engine.cli import main

SMALL = ["--patches-a", "8", "--patches-b", "8", "--segment-max", "3", "--cap", "40", "--time-limit", "10"]


def _match(tmp_path, name, *extra):
    from conftest import SAMPLES

    out = tmp_path / name
    rc = main(["match", str(SAMPLES / "skirt.obj"), str(SAMPLES / "crop_top.obj"), "-o", str(out), *SMALL, *extra])
    return rc, out


@pytest.fixture(scope="module")
def first(tmp_path_factory):
    rc, out = _match(tmp_path_factory.mktemp("match"), "matches.json")
    assert rc == 0
    return json.loads(out.read_text())


def test_matches_cover_both_garments_once_and_report_the_solver(first, capsys):
    assert first["ip"]["status"] == "optimal" and first["ip"]["gap"] <= 1e-6
    for side in ("a", "b"):
        covered = sorted(p for m in first["matches"] for p in m[f"patches_{side}"])
        assert covered == list(range(first[f"patches_{side}"]))
    for m in first["matches"]:
        assert m["D"] > 0 and m["area_a_m2"] > 0 and m["area_b_m2"] > 0 and m["status"] == "proposed"
        assert 0 <= m["a"] < first["segments_a"] and 0 <= m["b"] < first["segments_b"]


def test_rejected_and_accepted_pairs_are_honoured(first, tmp_path, capsys):
    pairs = [(m["a"], m["b"]) for m in first["matches"]]
    dear = max(first["matches"], key=lambda m: m["D"])
    keep = next(m for m in first["matches"] if (m["a"], m["b"]) != (dear["a"], dear["b"]))
    rc, out = _match(tmp_path, "again.json", "--reject", f"{dear['a']}:{dear['b']}",
                     "--accept", f"{keep['a']}:{keep['b']}")
    assert rc == 0
    again = json.loads(out.read_text())
    got = {(m["a"], m["b"]): m["status"] for m in again["matches"]}
    assert (dear["a"], dear["b"]) not in got
    assert got[(keep["a"], keep["b"])] == "accepted"
    assert again["ip"]["objective"] >= first["ip"]["objective"] - 1e-9  # a constraint cannot make it cheaper
    assert set(got) != set(pairs)
    printed = capsys.readouterr().out
    assert "accepted" in printed and "solver: optimal" in printed


def test_contradictory_accepts_are_refused_with_their_names(first, tmp_path, capsys):
    # Two accepted pairs on the same A segment share its patches: refused before solving.
    m = first["matches"][0]
    other_b = next(x["b"] for x in first["matches"] if x["b"] != m["b"])
    rc, out = _match(tmp_path, "bad.json", "--accept", f"{m['a']}:{m['b']}", "--accept", f"{m['a']}:{other_b}")
    assert rc == 2
    err = capsys.readouterr().err
    assert f"(A{m['a']}, B{m['b']})" in err and f"(A{m['a']}, B{other_b})" in err and "Traceback" not in err
    assert not out.exists()


@pytest.mark.parametrize("flags, words", [(["--accept", "3-4"], "I:J"), (["--reject", "1:2", "--accept", "1:2"],
                                                                           "both"), (["--patches-a", "1"], "patches")])
def test_malformed_flags_exit_2_before_any_work(tmp_path, capsys, flags, words):
    rc, out = _match(tmp_path, "m.json", *flags)
    assert rc == 2
    assert words in capsys.readouterr().err and not out.exists()
