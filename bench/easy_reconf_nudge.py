"""An experiment, not part of the engine (bench/bench_easy_reconf.py measures it; it did
not earn its place, see bench/RESULTS.md "Easy reconfiguration"). Prefer easy
reconfiguration (issue 15): nudge where panels sit on their regions so that
neighbours sewn together in both garments are sewn along the same stretches in both.

Where two panels P and Q are sewn to each other in both garments, the two seams are one
permanent seam only where, on both panels, each point and its partner coincide
(engine.assembly.reconfiguration.common). On the Table-1 designs they are near misses
(a few cm apart). A panel's shape is fitted to both its regions; where it sits on one of
them is a rigid placement chosen for coverage. Moving that placement a little (within the
grain window, giving up at most ``budget`` of the region's covered area) moves that
garment's sewing line on the panel. For each such pair of seams, longest first, the move
of one of the four placements (P or Q, in A or B) that best brings the seams together is
found (Nelder-Mead on a smooth count of the points that would coincide, started from the
rigid fit of the mover's points onto their partners) and kept only if the rebuilt
assembly plan and classification shorten the connectors. The panels' shapes are not
changed, so D_p and the panel count are not either; R_A gives up at most the budgets.
"""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass, field
from typing import Callable, List, Optional, Tuple

import numpy as np
import shapely
from scipy.optimize import minimize
from shapely.geometry import Polygon

from engine.model import Design, Placement, SewnSeam
from engine.panels.place import GRAIN_TOLERANCE, GRAIN_WINDOWS
from engine.panels.rigid import compose, from_matrix, inverse
from engine.progress import CancelFlag, ProgressFn, check, no_progress
from engine.assembly.reconfiguration.classify import SAME_TOLERANCE
from engine.assembly.reconfiguration.common import sides_at
from engine.geometry.polyline import project_open

BUDGET = 0.01  # share of a region's covered area a nudge may give up (R_A's part of it)
STEP = 0.005  # metres between the compared points


@dataclass
class Nudge:
    panel: int
    garment: str
    placement: Placement
    gain: float  # connector length saved, metres


@dataclass
class Preference:
    """The design with the kept nudges, and what was tried."""

    design: Design
    nudges: List[Nudge] = field(default_factory=list)
    tried: int = 0


def _connector_length(design: Design) -> float:
    from engine.assembly.reconfiguration.plan import reconfiguration_plan

    return float(sum(c.length for c in reconfiguration_plan(design).connectors))


def _samples(design: Design, seam: SewnSeam, panel: int, step: float):
    n = max(2, int(np.ceil(max(seam.length_first, seam.length_second) / step)) + 1)
    f = np.linspace(0.0, 1.0, n)
    p, q = sides_at(design, seam, panel, f)
    return f, p, q


def _score(pa, qa, pb, qb, fb, tol) -> float:
    """Smooth count (metres) of a's points whose place on P and partner on Q b sews too."""
    along, dp = project_open(pa, pb)
    cum = np.concatenate(([0.0], np.cumsum(np.linalg.norm(np.diff(pb, axis=0), axis=1))))
    u = along / max(float(cum[-1]), 1e-12)
    qt = np.column_stack([np.interp(u, fb, qb[:, 0]), np.interp(u, fb, qb[:, 1])])
    d = np.maximum(dp, np.linalg.norm(qa - qt, axis=1))
    seg = np.linalg.norm(np.diff(pa, axis=0), axis=1)
    w = 1.0 / (1.0 + (d / tol) ** 4)
    return float((0.5 * (w[1:] + w[:-1]) * seg).sum())


def _procrustes(src: np.ndarray, dst: np.ndarray) -> np.ndarray:
    """(3, 3) rotation + translation taking src (k, 2) closest onto dst (k, 2)."""
    cs, cd = src.mean(axis=0), dst.mean(axis=0)
    u, _, vt = np.linalg.svd((src - cs).T @ (dst - cd))
    r = (u @ vt).T
    if np.linalg.det(r) < 0:
        vt[-1] *= -1
        r = (u @ vt).T
    h = np.eye(3)
    h[:2, :2] = r
    h[:2, 2] = cd - r @ cs
    return h


def _nudge(design: Design, a: SewnSeam, b: SewnSeam, mover: int, garment: str, budget: float,
           tol: float) -> Optional[Tuple[Placement, float, float]]:
    """The placement of panel ``mover`` in ``garment`` that best brings seams a (A) and b
    (B) together: (placement, score before, score after), or None."""
    p_id = a.first.panel
    fa, pa, qa = _samples(design, a, p_id, STEP / 2)
    fb, pb, qb = _samples(design, b, p_id, STEP / 2)
    panel = next(x for x in design.panels if x.id == mover)
    segs = design.segments_a if garment == "A" else design.segments_b
    seg = segs[panel.seg_a if garment == "A" else panel.seg_b]
    old = panel.placement_a if garment == "A" else panel.placement_b
    target = Polygon(seg.flattening.polygon)
    if not target.is_valid:
        target = shapely.make_valid(target)
    area = max(target.area, 1e-12)
    corners = np.asarray(panel.corners, float)

    def inter(pl: Placement) -> float:
        poly = pl.apply(corners)
        try:
            return float(Polygon(poly[::-1] if pl.mirror else poly).intersection(target).area)
        except shapely.errors.GEOSException:
            return 0.0

    inter0 = inter(old)
    base = min(GRAIN_WINDOWS, key=lambda x: abs((old.angle - x + np.pi) % (2 * np.pi) - np.pi))
    moving = {("A", True): "pa", ("A", False): "qa", ("B", True): "pb", ("B", False): "qb"}[(garment, mover == p_id)]
    arrays = {"pa": pa, "qa": qa, "pb": pb, "qb": qb}

    def placed(x) -> Placement:
        return Placement(old.mirror, old.angle + x[0], (old.translation[0] + x[1], old.translation[1] + x[2]))

    def moved(pl: Placement) -> dict:
        # the line's points (panel coordinates under ``old``) to panel coordinates under ``pl``
        t = compose(inverse(pl), old)
        out = dict(arrays)
        out[moving] = t.apply(arrays[moving])
        return out

    def score(pl: Placement) -> float:
        m = moved(pl)
        return _score(m["pa"], m["qa"], m["pb"], m["qb"], fb, tol)

    def cost(x) -> float:
        pl = placed(x)
        off = abs((pl.angle - base + np.pi) % (2 * np.pi) - np.pi) - GRAIN_TOLERANCE
        lost = max(inter0 - inter(pl), 0.0) / area
        return -score(pl) + 10.0 * max(off, 0.0) + 1e2 * max(lost - budget, 0.0)

    s0 = score(old)
    # start also from the rigid fit of the mover's points onto where they should be: a's
    # points on P and their partners on Q against the points of b they project on
    along, _ = project_open(pa, pb)
    cum = np.concatenate(([0.0], np.cumsum(np.linalg.norm(np.diff(pb, axis=0), axis=1))))
    u = along / max(float(cum[-1]), 1e-12)
    at = {name: np.column_stack([np.interp(u, fb, arr[:, 0]), np.interp(u, fb, arr[:, 1])])
          for name, arr in (("pb", pb), ("qb", qb))}
    src, dst = {"pa": (pa, at["pb"]), "pb": (at["pb"], pa), "qa": (qa, at["qb"]), "qb": (at["qb"], qa)}[moving]
    keep = np.argsort(np.linalg.norm(src - dst, axis=1))[: max(2, len(src) // 2)]
    fix = _procrustes(src[keep], dst[keep])  # panel coordinates under old -> where they should be
    # the placement pl with inverse(pl) o old = fix is pl = old o inverse(fix)
    pl = compose(old, from_matrix(np.linalg.inv(fix)))
    dang = (pl.angle - old.angle + np.pi) % (2 * np.pi) - np.pi
    starts = [np.zeros(3), np.array([dang, pl.translation[0] - old.translation[0],
                                     pl.translation[1] - old.translation[1]])]
    best = None
    for x0 in starts:
        simplex = x0 + np.array([[0, 0, 0], [np.radians(2), 0, 0], [0, 0.01, 0], [0, 0, 0.01]])
        res = minimize(cost, x0, method="Nelder-Mead",
                       options=dict(initial_simplex=simplex, maxiter=300, xatol=1e-4, fatol=1e-5))
        if best is None or res.fun < best.fun:
            best = res
    pl = placed(best.x)
    if cost(best.x) > -s0 - 1e-4:  # no better than where it is (or outside the budget)
        return None
    if max(inter0 - inter(pl), 0.0) / area > budget + 1e-6:
        return None
    return pl, s0, score(pl)


def prefer_kept_neighbours(design: Design, budget: float = BUDGET, tol: float = SAME_TOLERANCE,
                           progress: Optional[ProgressFn] = None, cancel: Optional[CancelFlag] = None,
                           log: Optional[Callable[[str], None]] = None) -> Preference:
    """The design with placements nudged where that turns near-miss seams into permanent
    ones (module doc); a nudge is kept only if it shortens the connectors."""
    from engine.assembly.plan import assembly_plan

    progress = progress or no_progress
    pairs = []
    for a in design.assembly["A"].seams:
        for b in design.assembly["B"].seams:
            if {a.first.panel, a.second.panel} == {b.first.panel, b.second.panel} and a.first.panel != a.second.panel:
                pairs.append((min(a.length_first, a.length_second, b.length_first, b.length_second), a.label, b.label))
    pairs.sort(reverse=True)
    out = Preference(design)
    current = design
    length = _connector_length(current)
    for k, (_, la, lb) in enumerate(pairs):
        check(cancel)
        progress(k / max(len(pairs), 1), f"seams {la} and {lb}")
        a = next((s for s in current.assembly["A"].seams if s.label == la), None)
        b = next((s for s in current.assembly["B"].seams if s.label == lb), None)
        if a is None or b is None:
            continue  # the plan was rebuilt and the seam is gone
        tries = []
        for mover in (a.first.panel, a.second.panel):
            for garment in ("A", "B"):
                got = _nudge(current, a, b, mover, garment, budget, tol)
                if got is not None:
                    tries.append((got[2] - got[1], mover, garment, got[0]))
        out.tried += len(tries)
        for gain, mover, garment, pl in sorted(tries, key=lambda t: -t[0])[:2]:
            field_name = "placement_a" if garment == "A" else "placement_b"
            panels = [dataclasses.replace(p, **{field_name: pl}) if p.id == mover else p for p in current.panels]
            trial = current.with_changes(panels=panels)
            trial.assembly = dict(current.assembly)
            trial.assembly[garment] = assembly_plan(trial, garment)
            new = _connector_length(trial)
            if log:
                log(f"{la}/{lb}: panel {mover} in {garment}: score +{gain * 100:.1f} cm, "
                    f"connectors {length:.3f} -> {new:.3f} m")
            if new < length - 0.01:
                out.nudges.append(Nudge(mover, garment, pl, length - new))
                current, length = trial, new
                break
    out.design = current
    progress(1.0, f"{len(out.nudges)} placements nudged")
    return out
