"""The fold allowance of the candidate limits (issue 16, "Pleats"): a few faces on a
sharp crease may flip over or be crushed in a group's flattening, up to fold_allowance of
its area; faces off the folds, more area than that, and an outline that crosses itself
still fail it."""

import dataclasses

import numpy as np
import pytest

from engine.files.jsonio import from_jsonable, to_jsonable
from engine.geometry.flatten import flatten_faces, garment_edges
from engine.model import Flattening, Garment, Settings
from engine.panels.reconstruct import lift
from engine.segments.shortfall import failure, let_off_compression, limit_shares, sharp_fold_faces

N = 12  # quads along each side of the sheet
H = 1.0 / N


def folded_sheet(angle_deg: float = 100.0):
    """A unit square of N x N quads folded along x = 0.5 by ``angle_deg`` (a pressed
    crease: a sharp fold), and its unfolded (isometric) map: (garment, (q, 2) uv)."""
    xs = np.linspace(0.0, 1.0, N + 1)
    flat = np.array([[x, y] for y in xs for x in xs])
    th = np.radians(angle_deg)
    d = np.maximum(flat[:, 0] - 0.5, 0.0)
    v = np.column_stack([np.where(flat[:, 0] > 0.5, 0.5 + d * np.cos(th), flat[:, 0]), flat[:, 1], d * np.sin(th)])
    f = []
    for j in range(N):
        for i in range(N):
            a = j * (N + 1) + i
            f += [[a, a + 1, a + N + 2], [a, a + N + 2, a + N + 1]]
    return Garment("sheet", v, np.array(f, dtype=np.int64)), flat


def vertex(col: int, row: int) -> int:
    return row * (N + 1) + col


def laid(garment, uv):
    """The sheet's flattening with the map ``uv`` as it is (no ARAP): uv (q, 2)."""
    return flatten_faces(garment, np.arange(garment.n_faces), iterations=0, warm_start=uv, edges=garment_edges(garment))


def flipped_faces(fl: Flattening) -> np.ndarray:
    t = fl.uv[fl.local_faces]
    e1, e2 = t[:, 1] - t[:, 0], t[:, 2] - t[:, 0]
    return fl.faces[e1[:, 0] * e2[:, 1] - e1[:, 1] * e2[:, 0] <= 0]


@pytest.fixture(scope="module")
def sheet():
    return folded_sheet()


def test_the_unfolded_sheet_passes_and_its_crease_is_a_sharp_fold(sheet):
    g, flat = sheet
    fl = laid(g, flat)
    assert not fl.overlapping and fl.outline_simple and fl.flipped_share == 0.0
    assert fl.face_areas.sum() == pytest.approx(1.0) and failure(fl, Settings()) == ""
    sharp = sharp_fold_faces(g, garment_edges(g))
    assert sharp.sum() == 2 * N  # the faces on both sides of the crease
    assert fl.on_fold.sum() >= sharp.sum() and fl.on_fold[sharp].all()


def test_a_few_faces_flipped_on_the_crease_pass_within_the_allowance(sheet):
    g, flat = sheet
    uv = flat.copy()
    uv[vertex(N // 2, N // 2), 0] += 1.5 * H  # one crease vertex pushed over its neighbour
    fl = laid(g, uv)
    flipped = flipped_faces(fl)
    assert fl.overlapping and fl.outline_simple and len(flipped) >= 1
    assert fl.on_fold[np.searchsorted(fl.faces, flipped)].all()  # on the crease
    share, broken = limit_shares(fl, Settings())
    assert fl.flipped_share == pytest.approx(share) and 0 < share <= broken < Settings().fold_allowance
    assert failure(fl, Settings()) == ""
    # over the allowance, or with none (the paper's worst-face rule), it fails
    assert failure(fl, Settings(fold_allowance=share / 2)) == "overlap"
    assert failure(fl, Settings(fold_allowance=0.0)) == "overlap"


def test_faces_flipped_over_more_than_the_allowance_fail(sheet):
    g, flat = sheet
    uv = flat.copy()
    uv[[vertex(N // 2, r) for r in range(2, N - 1)], 0] += 1.5 * H  # the whole crease
    fl = laid(g, uv)
    assert fl.outline_simple and fl.flipped_share > Settings().fold_allowance
    assert failure(fl, Settings()) == "overlap"


def test_a_crushed_crease_passes_within_the_allowance_and_sets_the_advice(sheet):
    g, flat = sheet
    uv = flat.copy()
    uv[vertex(N // 2, N // 2), 0] += 0.9 * H  # crushes the faces beside it, flips none
    fl = laid(g, uv)
    assert not fl.overlapping and fl.compression < Settings().max_compression
    assert failure(fl, Settings()) == "" and failure(fl, Settings(fold_allowance=0.0)) == "compression"
    # let off, the worst face left meets the default limit
    assert let_off_compression(fl, Settings()) >= Settings().max_compression
    assert let_off_compression(fl, Settings(fold_allowance=0.0)) == fl.compression


def test_faces_flipped_off_the_folds_are_never_let_off(sheet):
    g, flat = sheet
    uv = flat.copy()
    uv[vertex(2, N // 2), 0] += 1.5 * H  # the same push, on the flat part of the sheet
    fl = laid(g, uv)
    assert fl.outline_simple and 0 < fl.flipped_share < Settings().fold_allowance
    assert not fl.on_fold[np.searchsorted(fl.faces, flipped_faces(fl))].any()
    assert failure(fl, Settings()) == "overlap"


def test_an_outline_that_crosses_itself_always_fails(sheet):
    g, flat = sheet
    uv = flat.copy()
    uv[vertex(N // 2, 0), 1] = 1.2  # a hem vertex on the crease pulled past the waist
    fl = laid(g, uv)
    assert not fl.outline_simple and fl.flipped_share < 0.25
    assert failure(fl, Settings(fold_allowance=0.25)) == "overlap"


def test_flattenings_written_before_the_allowance_load_and_meet_the_worst_face_rule(sheet):
    g, flat = sheet
    uv = flat.copy()
    uv[vertex(N // 2, N // 2), 0] += 1.5 * H
    fl = laid(g, uv)
    data = to_jsonable(fl)
    back = from_jsonable(Flattening, data)
    assert back.flipped_share == fl.flipped_share and np.array_equal(back.face_areas, fl.face_areas)
    assert np.array_equal(back.on_fold, fl.on_fold) and failure(back, Settings()) == ""
    old = from_jsonable(Flattening, {k: v for k, v in data.items()
                                     if k not in ("outline_simple", "flipped_share", "face_areas", "on_fold")})
    assert old.face_areas is None and failure(old, Settings()) == "overlap"


def test_points_are_not_lifted_through_crushed_faces(sheet):
    # A panel's excess beside a crushed crease face is extrapolated from a sound face, not
    # flung off the garment by the crushed face's barycentric coordinates (through it,
    # these points landed 8 to 40 m away).
    g, flat = sheet
    uv = flat.copy()
    uv[vertex(N // 2, 0), 1] += 0.999 * H  # a hem vertex on the crease pulled in: its faces crushed
    fl = laid(g, uv)
    assert fl.compression < -0.99
    hem = fl.uv[np.searchsorted(fl.vertex_ids, vertex(N // 2, 0))]
    pts = hem + H * np.array([[0.0, -0.5], [-0.2, -0.3], [0.2, -0.3]])  # in the dent of the hem
    out = lift(fl, g, pts)
    assert np.linalg.norm(out - g.vertices[vertex(N // 2, 0)], axis=1).max() < 0.1


def _cut_sample(path, settings):
    """(the garment as its 12-patch layout cuts it, which the engine flattens; the layout)."""
    from engine.layout import compute_layout
    from engine.mesh import load_garment
    from engine.pipeline import new_design

    g = load_garment(path)
    layout = compute_layout(g, 12, settings)
    return new_design(g, g).with_changes(layout_a=layout).cut_garment("A"), layout


def test_the_pleated_sample_gets_multi_patch_candidates(samples_dir):
    from engine.segments.candidates import enumerate_segments

    settings = Settings(segment_max=3, candidate_cap=40)
    g, layout = _cut_sample(samples_dir / "pleated_skirt.obj", settings)
    kept = {}
    for allowance in (0.0, settings.fold_allowance):
        res = enumerate_segments(g, layout, dataclasses.replace(settings, fold_allowance=allowance), parallel=False)
        kept[allowance] = sum(1 for s in res.segments if len(s.patches) > 1)
    room = 40 - layout.n_patches  # 27 (13 patches): 0 under the worst-face rule, 13 now
    assert kept[0.0] <= 1 and kept[settings.fold_allowance] >= 0.4 * room


def test_the_gathered_sample_gets_multi_patch_candidates(samples_dir):
    # Soft folds, not pressed creases: at 5k faces about a tenth of the faces still sit on
    # an edge over SHARP_FOLD_DEG, and the groups that fail, fail on compression under the
    # band, where the gathering itself squeezes the fabric (bench/RESULTS.md "Gathers").
    from engine.segments.candidates import enumerate_segments

    settings = Settings(segment_max=3, candidate_cap=40)
    g, layout = _cut_sample(samples_dir / "gathered_skirt.obj", settings)
    res = enumerate_segments(g, layout, settings, parallel=False)
    multi = [s for s in res.segments if len(s.patches) > 1]
    room = 40 - layout.n_patches  # 27 (13 patches): 2 under the worst-face rule, 27 with the allowance
    assert len(multi) >= 0.5 * room
    assert res.stats["dropped_overlap"] == 0 and res.stats["shortfall"] is None
    assert {len(s.patches) for s in multi} == {2, 3}
