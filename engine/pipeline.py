"""The method's steps over a :class:`~engine.model.Design`, as the application and the
command line run them.

Every step returns a NEW design and never mutates its input (lists are copied, arrays
shared read-only), so a cancelled or failed step leaves the caller's design as it was,
and the application's undo is a matter of keeping the previous object.

Steps: :func:`decompose` (patch layouts and candidate segments of both garments),
:func:`find_matches` (distance matrix and integer program, honouring the designer's
decisions), :func:`fit_panels` (shared panels, assembly plans, measures).
"""

from __future__ import annotations

import dataclasses
import time
from typing import Dict, Optional

from .errors import InfeasibleError, SettingsError
from .model import LOCKED, Design, Garment, Panel, Settings
from .progress import CancelFlag, ProgressFn, SharedProgress, SubProgress, check, no_progress
from .settings import DECOMPOSE, FIT, MATCH, validate
# The steps and the settings each reads are the schema's; named here too for the callers.
from .settings import STEP_SETTINGS, STEPS  # noqa: F401


_RECONSTRUCTIONS = "_reconstructions"  # evaluate's reconstructions, on the design object


def new_design(garment_a: Garment, garment_b: Garment, settings: Optional[Settings] = None) -> Design:
    """A design holding only the two input garments."""
    return Design(garment_a=garment_a, garment_b=garment_b, settings=settings or Settings())


# ---------------------------------------------------------------- step 1: decompose
def decompose(design: Design, progress: Optional[ProgressFn] = None, cancel: Optional[CancelFlag] = None) -> Design:
    """Patch layouts and candidate segments of both garments.

    Clears matches, decisions that no longer name valid segments, and panels.
    """
    progress = progress or no_progress
    # Said before the imports: the first step of a session loads its kernels (seconds).
    progress(0.0, "A layout: starting")
    from .layout.pair import compute_layouts
    from .segments.candidates import enumerate_pair

    s = validate(design.settings, DECOMPOSE)
    timings = {}
    t0 = time.perf_counter()
    # B's layout beside A's (a child process) and both garments' candidate searches on
    # one pool: the results are those of one garment after the other.
    layout_a, layout_b = compute_layouts(design.garment_a, s.patches_a, design.garment_b, s.patches_b, s,
                                         SubProgress(progress, 0.0, 0.3, "A layout: "),
                                         SubProgress(progress, 0.3, 0.6, "B layout: "), cancel)
    timings["layout"] = time.perf_counter() - t0
    check(cancel)
    t0 = time.perf_counter()
    cut = design.with_changes(layout_a=layout_a, layout_b=layout_b)
    garments = {side: cut.cut_garment(side) for side in ("A", "B")}
    both = SharedProgress(SubProgress(progress, 0.6, 1.0), {side: g.n_faces for side, g in garments.items()})
    seg_a, seg_b = enumerate_pair([(garments[side], lay, side, both.part(side, f"{side} segments: "))
                                   for side, lay in (("A", layout_a), ("B", layout_b))], s, cancel)
    timings["segments"] = time.perf_counter() - t0
    layout_a.stats["segments"] = dict(seg_a.stats)
    layout_b.stats["segments"] = dict(seg_b.stats)
    progress(1.0, f"{layout_a.n_patches} + {layout_b.n_patches} patches, "
                  f"{len(seg_a.segments)} + {len(seg_b.segments)} candidate segments")
    out = design.with_changes(layout_a=layout_a, layout_b=layout_b, segments_a=list(seg_a.segments),
                              segments_b=list(seg_b.segments), matches=[], decisions=[], panels=[], distance=None,
                              mirrored=None, mismatch=None, ip=None, metrics={}, assembly={}, stale=[])
    out.timings_s = {k: v for k, v in design.timings_s.items() if k not in ("layout", "segments")}
    out.timings_s.update(timings)
    return out


# ---------------------------------------------------------------- step 2: match
def find_matches(design: Design, progress: Optional[ProgressFn] = None, cancel: Optional[CancelFlag] = None) -> Design:
    """Distance matrix and the matching integer program, honouring ``design.decisions``.

    The previous solution is the solver's hint. Panels of pairs that survive the
    re-solve are kept (their fit is still valid); the others are dropped.
    """
    if design.layout_a is None or not design.segments_a or not design.segments_b:
        raise SettingsError("decompose both garments before finding matches")
    progress = progress or no_progress
    # Said before the imports: the first comparison of a session loads its kernels and
    # the solver (measured 3-7 s on a loaded machine).
    progress(0.0, "comparing the regions: loading the distance kernels and the solver")
    from .distance import distance_matrix_with_mirror
    from .matching import check_decisions, solve_matching
    from .matching.cost import matching_cost, pair_mismatch
    from .matching.decisions import decision_map

    s = validate(design.settings, MATCH)
    decisions = decision_map(design.decisions)
    check_decisions(design.segments_a, design.segments_b, decisions)
    timings = dict(design.timings_s)
    D, mirrored = design.distance, design.mirrored
    if D is None or "match" in design.stale or D.shape != (len(design.segments_a), len(design.segments_b)):
        t0 = time.perf_counter()
        D, mirrored = distance_matrix_with_mirror(
            design.segments_a, design.segments_b, lam=s.lam, beta=s.beta, allow_mirror=s.allow_mirror,
            progress=SubProgress(progress, 0.0, 0.2, "distance: "), cancel=cancel)
        timings["distance"] = time.perf_counter() - t0
    mismatch = design.mismatch
    if mismatch is None or mismatch.shape != D.shape or D is not design.distance:
        # only w_misfit > 0 reads it; kept with D so a re-solve does not rebuild it
        mismatch = pair_mismatch(design) if s.w_misfit else None
    check(cancel)
    t0 = time.perf_counter()
    result = solve_matching(
        design.segments_a, design.segments_b, design.layout_a.n_patches, design.layout_b.n_patches,
        matching_cost(design, D, mismatch), decisions=decisions, time_limit=s.time_limit, hint=design.matches or None,
        progress=SubProgress(progress, 0.2, 1.0, "matching: "), cancel=cancel)
    timings["ip"] = time.perf_counter() - t0
    # the matches report the segment distance D; the program's objective includes the misfits
    result.matches = [dataclasses.replace(m, distance=float(D[m.a, m.b])) for m in result.matches]
    if not result.matches:
        status = result.ip.status if result.ip else "no status"
        raise InfeasibleError(
            f"the matching program found no solution ({status}) within its time limit of {s.time_limit:g} s. "
            "Raise the time limit, or lower the candidate cap or the largest segment size, and find matches again.")
    kept = {(m.a, m.b) for m in result.matches}
    panels = [p for p in design.panels if (p.seg_a, p.seg_b) in kept]
    stale = [st for st in design.stale if st not in ("decompose", "match")]
    if len(panels) != len(result.matches) and "fit" not in stale and design.panels:
        stale.append("fit")
    return design.with_changes(distance=D, mirrored=mirrored, mismatch=mismatch, matches=list(result.matches),
                               ip=result.ip, panels=panels, timings_s=timings, stale=stale, metrics={}, assembly={})


# ---------------------------------------------------------------- step 3: fit
def fit_panels(design: Design, progress: Optional[ProgressFn] = None, cancel: Optional[CancelFlag] = None,
               processes: int = 2) -> Design:
    """Fit one shared panel per matched pair, then the assembly plans and the measures.

    Locked panels keep their shape; panels edited by hand are only re-placed.
    """
    if not design.matches:
        raise SettingsError("find matches before fitting panels")
    validate(design.settings, FIT)
    progress = progress or no_progress
    progress(0.0, "panels: starting")
    from .panels import fit_pairs
    from .panels.gap_weights import design_gap_weights, garment_areas
    from .panels.oversize import within_oversize

    by_pair = {(p.seg_a, p.seg_b): p for p in design.panels}
    keep: Dict[int, Panel] = {}
    for i, m in enumerate(design.matches):
        p = by_pair.get((m.a, m.b))
        if p is not None and (p.locked or p.edited or m.status == LOCKED):
            keep[i] = p
    t0 = time.perf_counter()
    pairs = [(design.segments_a[m.a], design.segments_b[m.b]) for m in design.matches]
    areas = garment_areas(design)
    weights = design_gap_weights(design, pairs, areas)
    panels = fit_pairs(pairs, design.settings, locked=keep, processes=processes, gap_weights=weights,
                     progress=SubProgress(progress, 0.0, 0.6, "panels: "), cancel=cancel)
    panels = within_oversize(design, pairs, panels, weights, areas, keep, processes,
                              SubProgress(progress, 0.6, 0.8, "leaner panels: "), cancel)
    timings = dict(design.timings_s)
    timings["fit"] = time.perf_counter() - t0
    out = design.with_changes(panels=list(panels), timings_s=timings, stale=[st for st in design.stale if st != "fit"])
    return evaluate(out, progress=SubProgress(progress, 0.8, 1.0, "measures: "), cancel=cancel)


def evaluate(design: Design, progress: Optional[ProgressFn] = None, cancel: Optional[CancelFlag] = None) -> Design:
    """Assembly plans and the paper's measures for the design's current panels."""
    from .assembly.plan import assembly_plan
    from .measures.metrics import compute_metrics
    from .panels.energy import fit_reach
    from .assembly.reconfiguration.measures import reconfiguration_measures
    from .assembly.sewing.measures import seam_measures

    progress = progress or no_progress
    t0 = time.perf_counter()
    recon = {}
    for side, at in (("A", 0.0), ("B", 0.2)):
        progress(at, f"rebuilding garment {side} from the panels")
        recon[side] = reconstruct(design, side)
        check(cancel)
    out = design.with_changes()
    progress(0.4, "assembly plans")
    out.assembly = {side: assembly_plan(out, side) for side in ("A", "B")}
    check(cancel)
    progress(0.6, "measures")
    out.metrics = compute_metrics(out, recon)
    progress(0.7, "seam lengths and notches")
    base = fit_reach(out.settings)  # half the allowance: what the pieces reach without extension
    out.metrics["seams"] = {side: seam_measures(out.assembly[side], out.panels, base) for side in ("A", "B")}
    progress(0.85, "connectors and the reconfiguration steps")
    out.metrics["reconfiguration"] = reconfiguration_measures(out)
    out.timings_s["reconstruct"] = time.perf_counter() - t0
    # Kept on this design object only (not a field: never saved, never copied to a
    # changed design), so reconstruct(out, side) does not rebuild what was just built.
    out.__dict__[_RECONSTRUCTIONS] = recon
    progress(1.0, f"{len(out.panels)} panels, R_A {out.metrics.get('R_A', float('nan')):.3f}")
    return out


def reconstruct(design: Design, side: str, fold_excess: bool = False):
    """The garment ``side`` rebuilt from the panels: a ReconstructedGarment (vertices,
    faces, face_panel). fold_excess=True: as worn, each panel clipped to its region (the
    excess folded in as seam allowance), for pictures; False: whole panels, as E_rec
    measures them."""
    from .panels.reconstruct import reconstruct_garment

    if not fold_excess and side in design.__dict__.get(_RECONSTRUCTIONS, {}):
        return design.__dict__[_RECONSTRUCTIONS][side]
    segments = design.segments_a if side == "A" else design.segments_b
    return reconstruct_garment(design.cut_garment(side), segments, design.panels, side, fold_excess=fold_excess)


def run_all(garment_a: Garment, garment_b: Garment, settings: Optional[Settings] = None,
            progress: Optional[ProgressFn] = None, cancel: Optional[CancelFlag] = None) -> Design:
    """The whole method, start to end."""
    progress = progress or no_progress
    t0 = time.perf_counter()
    d = new_design(garment_a, garment_b, settings)
    validate(d.settings)  # every step's, before minutes of work on the first
    d = decompose(d, SubProgress(progress, 0.0, 0.45, "decompose: "), cancel)
    d = find_matches(d, SubProgress(progress, 0.45, 0.7, "match: "), cancel)
    d = fit_panels(d, SubProgress(progress, 0.7, 1.0, "fit: "), cancel)
    d.timings_s["total"] = time.perf_counter() - t0
    return d


