"""The matching program's optimum on a real instance, checked by an independent exact MIP.

The other matching tests check "optimal" against brute force on synthetic instances of a
dozen patches; here the bundled pair at 30 + 30 patches (100 candidates each) is solved by
the production solver and by HiGHS on the paper's formulation as written (one binary per
pair, each patch of both garments covered once), with and without a rejected pair.
"""

import numpy as np
import pytest
from matching_oracles import exact_paper_milp

from engine import pipeline as P
from engine.distance import distance_matrix_with_mirror
from engine.matching import solve_matching
from engine.matching.cost import matching_cost
from engine.mesh import load_garment
from engine.model import REJECTED, Settings

SETTINGS = Settings(patches_a=30, patches_b=30, candidate_cap=100)


@pytest.fixture
def instance(samples_dir):
    d = P.new_design(load_garment(samples_dir / "skirt.obj"), load_garment(samples_dir / "crop_top.obj"), SETTINGS)
    d = P.decompose(d)
    D, _ = distance_matrix_with_mirror(d.segments_a, d.segments_b, lam=SETTINGS.lam, beta=SETTINGS.beta,
                                       allow_mirror=SETTINGS.allow_mirror)
    return d, matching_cost(d, D)


def _exact(d, cost: np.ndarray, banned=()):
    status, objective, pairs, _ = exact_paper_milp(d, cost, banned)
    assert status == "optimal"  # proven, not stopped by the limit
    return objective, pairs


def test_the_optimum_of_a_real_30_patch_program_is_the_exact_mips(instance):
    d, cost = instance
    na, nb = d.layout_a.n_patches, d.layout_b.n_patches
    assert (na, nb) == (30, 30) and cost.shape == (100, 100)
    got = solve_matching(d.segments_a, d.segments_b, na, nb, cost, time_limit=60)
    assert got.ip.status == "optimal"
    want, pairs = _exact(d, cost)
    assert got.ip.objective == pytest.approx(want, rel=1e-9, abs=1e-9)
    mine = sorted((m.a, m.b) for m in got.matches)
    assert sum(cost[a, b] for a, b in mine) == pytest.approx(want, rel=1e-9)  # an optimum (ties allowed)
    # the designer rejects the first pair: both re-solve to the same new optimum
    banned = mine[0]
    again = solve_matching(d.segments_a, d.segments_b, na, nb, cost, decisions={banned: REJECTED}, time_limit=60)
    want2, pairs2 = _exact(d, cost, banned=[banned])
    assert again.ip.status == "optimal" and banned not in {(m.a, m.b) for m in again.matches}
    assert again.ip.objective == pytest.approx(want2, rel=1e-9, abs=1e-9) and want2 >= want - 1e-12
