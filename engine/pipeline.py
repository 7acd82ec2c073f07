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
from typing import Dict, List, Optional, Sequence, Tuple

import numpy as np

from .errors import DecisionError, InfeasibleError, SettingsError
from .model import (
    ACCEPTED,
    LOCKED,
    PROPOSED,
    REJECTED,
    STATUSES,
    Design,
    Garment,
    Match,
    Panel,
    Segment,
    Settings,
)
from .progress import CancelFlag, ProgressFn, SubProgress, check, no_progress

# Later steps made stale by an earlier one, in order.
STEPS = ("decompose", "match", "fit")
# The settings each step reads (the seam allowance sets how far the sewing lines reach).
STEP_SETTINGS = {
    "decompose": ("patches_a", "patches_b", "max_stretch", "stretch_share", "symmetric", "smooth_seams",
                  "segment_min", "segment_max", "candidate_cap", "segment_budget", "segment_time_limit", "max_distortion",
                  "max_compression"),
    "match": ("lam", "beta", "allow_mirror", "time_limit", "w_misfit"),
    "fit": ("w_gap", "max_oversize", "min_edge", "w_reach", "seam_allowance", "seam_extension"),
}


_RECONSTRUCTIONS = "_reconstructions"  # evaluate's reconstructions, on the design object


def new_design(garment_a: Garment, garment_b: Garment, settings: Optional[Settings] = None) -> Design:
    """A design holding only the two input garments."""
    return Design(garment_a=garment_a, garment_b=garment_b, settings=settings or Settings())


def _copy(design: Design, **changes) -> Design:
    """A shallow copy with ``changes``; list fields are copied so edits never alias."""
    out = dataclasses.replace(design, **changes)
    for name in ("segments_a", "segments_b", "matches", "decisions", "panels", "stale"):
        if name not in changes:
            setattr(out, name, list(getattr(out, name)))
    out.metrics = dict(out.metrics)
    out.timings_s = dict(out.timings_s)
    out.assembly = dict(out.assembly)
    return out


def with_settings(design: Design, settings: Settings) -> Design:
    """Change the settings and mark the steps they affect as stale (results are kept)."""
    old = design.settings
    changed = {f.name for f in dataclasses.fields(Settings) if getattr(old, f.name) != getattr(settings, f.name)}
    first = None
    if changed & set(STEP_SETTINGS["decompose"]) and design.layout_a is not None:
        first = "decompose"
    elif changed & set(STEP_SETTINGS["match"]) and design.matches:
        first = "match"
    elif changed & set(STEP_SETTINGS["fit"]) and design.panels:
        first = "fit"
    stale = list(design.stale)
    if first is not None:
        for step in STEPS[STEPS.index(first):]:
            if step not in stale:
                stale.append(step)
    return _copy(design, settings=settings, stale=stale)


# ---------------------------------------------------------------- step 1: decompose
def decompose(design: Design, progress: Optional[ProgressFn] = None, cancel: Optional[CancelFlag] = None) -> Design:
    """Patch layouts and candidate segments of both garments.

    Clears matches, decisions that no longer name valid segments, and panels.
    """
    from .layout import compute_layout
    from .segments import enumerate_segments

    progress = progress or no_progress
    s = design.settings
    timings = {}
    t0 = time.perf_counter()
    layout_a = compute_layout(design.garment_a, s.patches_a, s, SubProgress(progress, 0.0, 0.3, "A layout: "), cancel)
    check(cancel)
    layout_b = compute_layout(design.garment_b, s.patches_b, s, SubProgress(progress, 0.3, 0.6, "B layout: "), cancel)
    timings["layout"] = time.perf_counter() - t0
    check(cancel)
    t0 = time.perf_counter()
    cut = _copy(design, layout_a=layout_a, layout_b=layout_b)
    seg_a = enumerate_segments(cut.cut_garment("A"), layout_a, s, garment_label="A",
                               progress=SubProgress(progress, 0.6, 0.8, "A segments: "), cancel=cancel)
    seg_b = enumerate_segments(cut.cut_garment("B"), layout_b, s, garment_label="B",
                               progress=SubProgress(progress, 0.8, 1.0, "B segments: "), cancel=cancel)
    timings["segments"] = time.perf_counter() - t0
    layout_a.stats["segments"] = dict(seg_a.stats)
    layout_b.stats["segments"] = dict(seg_b.stats)
    progress(1.0, f"{layout_a.n_patches} + {layout_b.n_patches} patches, "
                  f"{len(seg_a.segments)} + {len(seg_b.segments)} candidate segments")
    out = _copy(design, layout_a=layout_a, layout_b=layout_b, segments_a=list(seg_a.segments),
                segments_b=list(seg_b.segments), matches=[], decisions=[], panels=[], distance=None,
                mirrored=None, mismatch=None, ip=None, metrics={}, assembly={}, stale=[])
    out.timings_s = {k: v for k, v in design.timings_s.items() if k not in ("layout", "segments")}
    out.timings_s.update(timings)
    return out


# ---------------------------------------------------------------- designer decisions
def decision_map(design: Design) -> Dict[Tuple[int, int], str]:
    """The designer's decisions as ``{(a, b): status}``."""
    return {(m.a, m.b): m.status for m in design.decisions if m.status != PROPOSED}


def set_decision(design: Design, a: int, b: int, status: str) -> Design:
    """Record the designer's decision on pair (a, b); PROPOSED clears it.

    The current solution's matches show the status too. Contradictions are refused by
    :func:`find_matches` before solving, with a message naming the pairs.
    """
    if status not in STATUSES:
        raise DecisionError(f"unknown status {status!r}; use one of {', '.join(STATUSES)}")
    if not (0 <= a < len(design.segments_a) and 0 <= b < len(design.segments_b)):
        raise DecisionError(f"pair (A{a}, B{b}) names no candidate segments of this design")
    decisions = [m for m in design.decisions if (m.a, m.b) != (a, b)]
    dist = float(design.distance[a, b]) if design.distance is not None else float("nan")
    if status != PROPOSED:
        decisions.append(Match(a, b, dist, status))
    matches = []
    for m in design.matches:
        if (m.a, m.b) == (a, b):
            m = dataclasses.replace(m, status=status)
        matches.append(m)
    panels = list(design.panels)
    if status != LOCKED:
        panels = [dataclasses.replace(p, locked=False) if (p.seg_a, p.seg_b) == (a, b) and p.locked else p
                  for p in panels]
    else:
        panels = [dataclasses.replace(p, locked=True) if (p.seg_a, p.seg_b) == (a, b) else p for p in panels]
    return _copy(design, decisions=decisions, matches=matches, panels=panels)


# ---------------------------------------------------------------- step 2: match
def find_matches(design: Design, progress: Optional[ProgressFn] = None, cancel: Optional[CancelFlag] = None) -> Design:
    """Distance matrix and the matching integer program, honouring ``design.decisions``.

    The previous solution is the solver's hint. Panels of pairs that survive the
    re-solve are kept (their fit is still valid); the others are dropped.
    """
    from .distance import distance_matrix_with_mirror
    from .matching import check_decisions, solve_matching

    if design.layout_a is None or not design.segments_a or not design.segments_b:
        raise SettingsError("decompose both garments before finding matches")
    progress = progress or no_progress
    s = design.settings
    decisions = decision_map(design)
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
        mismatch = _pair_mismatch(design) if s.w_misfit else None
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
    return _copy(design, distance=D, mirrored=mirrored, mismatch=mismatch, matches=list(result.matches), ip=result.ip,
                 panels=panels, timings_s=timings, stale=stale,
                 metrics={}, assembly={})


def _pair_mismatch(design: Design) -> np.ndarray:
    from .segment_misfit import pair_mismatch

    return pair_mismatch(design.segments_a, design.segments_b, design.settings.allow_mirror)


def matching_cost(design: Design, D: np.ndarray, mismatch: Optional[np.ndarray] = None) -> np.ndarray:
    """(na, nb) what the matching program minimises:

        D_ab + w_misfit (f_a (m_a + x_ab) + f_b (m_b + x_ab))

    m: a segment's misfit to a simple panel, x: the pair's mismatch in a grain-true
    placement (engine.segment_misfit), f: the segment's share of its garment's area. The
    added term estimates the share of each garment one 4/5-sided panel cannot serve, so
    over a whole solution it adds up to the coverage lost (R_A) plus the excess fabric
    (D_p), however the garments are split; D keeps the paper's preference for few,
    alike pairs. w_misfit = 0 is the paper's objective, D alone.
    """
    from .segment_misfit import segment_misfits

    w = design.settings.w_misfit
    if not w:
        return D
    sa, sb = design.segments_a, design.segments_b
    fa = np.array([s.flattening.area_3d for s in sa]) / design.cut_garment("A").area()
    fb = np.array([s.flattening.area_3d for s in sb]) / design.cut_garment("B").area()
    ma, mb = segment_misfits(sa), segment_misfits(sb)
    x = _pair_mismatch(design) if mismatch is None else mismatch
    return D + w * ((fa * ma)[:, None] + (fb * mb)[None, :] + x * (fa[:, None] + fb[None, :]))


# ---------------------------------------------------------------- step 3: fit
def _pairs(design: Design) -> List[Tuple[Segment, Segment]]:
    return [(design.segments_a[m.a], design.segments_b[m.b]) for m in design.matches]


def _panel_pairs(design: Design) -> List[Tuple[Segment, Segment]]:
    """(segment of A, segment of B) of each of the design's panels."""
    return [(design.segments_a[p.seg_a], design.segments_b[p.seg_b]) for p in design.panels]


def _garment_areas(design: Design) -> Tuple[float, float]:
    """3D areas of both garments as their layouts cut them (what R_A divides by)."""
    return design.cut_garment("A").area(), design.cut_garment("B").area()


def _gap_weights(design: Design, pairs: List[Tuple[Segment, Segment]],
                 areas: Tuple[float, float]) -> List[Tuple[float, float]]:
    """Each pair's two gap weights (panels/gap_weights.py), from its regions' shares of
    their garments' 3D areas ``areas``."""
    from .panels.gap_weights import region_gap_weights

    area_a, area_b = areas
    shares = np.array([(a.flattening.area_3d / area_a, b.flattening.area_3d / area_b) for a, b in pairs])
    return [(float(wa), float(wb)) for wa, wb in region_gap_weights(shares, design.settings.w_gap)]


def _within_oversize(design: Design, pairs, panels: List[Panel], weights, areas: Tuple[float, float],
                     keep: Dict[int, Panel], processes: int, progress: ProgressFn, cancel) -> List[Panel]:
    """The panels, some refitted leaner where their mean oversize (D_p - 1) is above
    Settings.max_oversize (panels/oversize.py)."""
    from .panels import fit_panels as fit_all
    from .panels.batch import assign_labels
    from .panels.oversize import LEAN_FACTOR, choose_lean, panel_shares

    area_a, area_b = areas

    def shares(ps):
        return [panel_shares(p, a, b, area_a, area_b, len(ps)) for p, (a, b) in zip(ps, pairs)]

    limit = 1.0 + design.settings.max_oversize
    full = shares(panels)
    if sum(s.oversize for s in full) <= limit or len(keep) == len(panels):
        return panels
    starts = [p.placement_a.apply(p.corners) for p in panels]
    lean_weights = [(LEAN_FACTOR * wa, LEAN_FACTOR * wb) for wa, wb in weights]
    # the lean fit drops the seam-reach term: it buys coverage with fabric, as the gap
    # weights do, and the sewing lines' extension (Settings.seam_extension) takes over
    lean_settings = dataclasses.replace(design.settings, w_reach=0.0)
    lean = fit_all(pairs, lean_settings, locked=keep, processes=processes, gap_weights=lean_weights,
                   starts=starts, progress=progress, cancel=cancel)
    use = choose_lean(full, shares(lean), limit)
    out = [lp if u else p for p, lp, u in zip(panels, lean, use)]
    assign_labels(out)
    return out


def fit_panels(design: Design, progress: Optional[ProgressFn] = None, cancel: Optional[CancelFlag] = None,
               processes: int = 2) -> Design:
    """Fit one shared panel per matched pair, then the assembly plans and the measures.

    Locked panels keep their shape; panels edited by hand are only re-placed.
    """
    from .panels import fit_panels as fit_all

    if not design.matches:
        raise SettingsError("find matches before fitting panels")
    progress = progress or no_progress
    by_pair = {(p.seg_a, p.seg_b): p for p in design.panels}
    keep: Dict[int, Panel] = {}
    for i, m in enumerate(design.matches):
        p = by_pair.get((m.a, m.b))
        if p is not None and (p.locked or p.edited or m.status == LOCKED):
            keep[i] = p
    t0 = time.perf_counter()
    pairs, areas = _pairs(design), _garment_areas(design)
    weights = _gap_weights(design, pairs, areas)
    panels = fit_all(pairs, design.settings, locked=keep, processes=processes, gap_weights=weights,
                     progress=SubProgress(progress, 0.0, 0.6, "panels: "), cancel=cancel)
    panels = _within_oversize(design, pairs, panels, weights, areas, keep, processes,
                              SubProgress(progress, 0.6, 0.8, "leaner panels: "), cancel)
    timings = dict(design.timings_s)
    timings["fit"] = time.perf_counter() - t0
    out = _copy(design, panels=list(panels), timings_s=timings, stale=[st for st in design.stale if st != "fit"])
    return evaluate(out, progress=SubProgress(progress, 0.8, 1.0, "measures: "), cancel=cancel)


def evaluate(design: Design, progress: Optional[ProgressFn] = None, cancel: Optional[CancelFlag] = None) -> Design:
    """Assembly plans and the paper's measures for the design's current panels."""
    from .assembly import assembly_plan
    from .metrics import compute_metrics
    from .panels.energy import fit_reach
    from .reconfiguration.measures import reconfiguration_measures
    from .sewing.measures import seam_measures

    progress = progress or no_progress
    t0 = time.perf_counter()
    recon = {side: reconstruct(design, side) for side in ("A", "B")}
    check(cancel)
    out = _copy(design)
    out.assembly = {side: assembly_plan(out, side) for side in ("A", "B")}
    out.metrics = compute_metrics(out, recon)
    base = fit_reach(out.settings)  # half the allowance: what the pieces reach without extension
    out.metrics["seams"] = {side: seam_measures(out.assembly[side], out.panels, base) for side in ("A", "B")}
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
    from .reconstruct import reconstruct_garment

    if not fold_excess and side in design.__dict__.get(_RECONSTRUCTIONS, {}):
        return design.__dict__[_RECONSTRUCTIONS][side]
    segments = design.segments_a if side == "A" else design.segments_b
    return reconstruct_garment(design.cut_garment(side), segments, design.panels, side, fold_excess=fold_excess)


def set_panel_corners(design: Design, panel_id: int, corners: np.ndarray) -> Design:
    """The designer moved a panel's corners: keep them, re-place the panel on both regions,
    and update the measures."""
    from .panels import fit_panel

    corners = np.asarray(corners, dtype=float)
    weights = _gap_weights(design, _panel_pairs(design), _garment_areas(design))
    panels = []
    for p, w in zip(design.panels, weights):
        if p.id == panel_id:
            placed = fit_panel(design.segments_a[p.seg_a], design.segments_b[p.seg_b], design.settings,
                               panel_id=p.id, label=p.label, fixed_corners=corners, gap_weights=w)
            p = dataclasses.replace(placed, edited=True, locked=p.locked)
        panels.append(p)
    return evaluate(_copy(design, panels=panels))


def refit_panel(design: Design, panel_id: int) -> Design:
    """Return a hand-edited panel to the optimiser."""
    from .panels import fit_panel

    weights = _gap_weights(design, _panel_pairs(design), _garment_areas(design))
    panels = []
    for p, w in zip(design.panels, weights):
        if p.id == panel_id:
            fitted = fit_panel(design.segments_a[p.seg_a], design.segments_b[p.seg_b], design.settings,
                               panel_id=p.id, label=p.label, gap_weights=w)
            p = dataclasses.replace(fitted, edited=False, locked=False)
        panels.append(p)
    return evaluate(_copy(design, panels=panels))


def run_all(garment_a: Garment, garment_b: Garment, settings: Optional[Settings] = None,
            progress: Optional[ProgressFn] = None, cancel: Optional[CancelFlag] = None) -> Design:
    """The whole method, start to end."""
    progress = progress or no_progress
    t0 = time.perf_counter()
    d = new_design(garment_a, garment_b, settings)
    d = decompose(d, SubProgress(progress, 0.0, 0.45, "decompose: "), cancel)
    d = find_matches(d, SubProgress(progress, 0.45, 0.7, "match: "), cancel)
    d = fit_panels(d, SubProgress(progress, 0.7, 1.0, "fit: "), cancel)
    d.timings_s["total"] = time.perf_counter() - t0
    return d


def add_hand_segment(design: Design, side: str, patches: Sequence[int]) -> Design:
    """Add a segment the designer drew by hand (connected patches of garment ``side``) to
    the candidates, flattened like the others, with its row or column of distances.

    An existing candidate with the same patches is marked hand-made instead of added
    twice. The current matches stay; the next Find matches can choose the new segment.
    """
    from .distance import distance_matrix_with_mirror
    from .flatten import NotADiskError, flatten_faces
    from .patch_graph import is_connected, patch_adjacency
    from .segment_misfit import with_misfits

    if side not in ("A", "B"):
        raise SettingsError(f"garment {side!r}: use 'A' or 'B'")
    layout = design.layout_a if side == "A" else design.layout_b
    garment = design.cut_garment(side)
    segments = list(design.segments_a if side == "A" else design.segments_b)
    if layout is None:
        raise SettingsError("decompose the garments before drawing a segment")
    group = tuple(sorted({int(p) for p in patches}))
    if not group:
        raise SettingsError("pick at least one patch for the new segment")
    if group[0] < 0 or group[-1] >= layout.n_patches:
        raise SettingsError(f"patches {list(group)}: garment {side} has patches 0 to {layout.n_patches - 1}")
    if not is_connected(patch_adjacency(garment, layout.face_patch), group):
        raise SettingsError(f"patches {list(group)} of garment {side} are not connected: pick neighbouring patches")
    for i, seg in enumerate(segments):
        if tuple(sorted(seg.patches)) == group:
            segments[i] = dataclasses.replace(seg, hand_made=True)
            return _copy(design, **{f"segments_{side.lower()}": segments})
    faces = np.flatnonzero(np.isin(layout.face_patch, group))
    try:
        flat = flatten_faces(garment, faces, layout.face_patch)
    except NotADiskError:
        raise SettingsError(f"patches {list(group)} of garment {side} do not form a disk (they enclose a hole or "
                            "wrap around the body): add the enclosed patches or split the group") from None
    seg = with_misfits([Segment(id=len(segments), garment=side, patches=group, flattening=flat, hand_made=True)])[0]
    segments.append(seg)
    changes = {f"segments_{side.lower()}": segments, "mismatch": None}
    if design.distance is not None:
        s = design.settings
        if side == "A":
            row, mir = distance_matrix_with_mirror([seg], design.segments_b, lam=s.lam, beta=s.beta,
                                                   allow_mirror=s.allow_mirror)
            changes["distance"] = np.vstack([design.distance, row])
            changes["mirrored"] = np.vstack([design.mirrored, mir]) if design.mirrored is not None else None
        else:
            col, mir = distance_matrix_with_mirror(design.segments_a, [seg], lam=s.lam, beta=s.beta,
                                                   allow_mirror=s.allow_mirror)
            changes["distance"] = np.hstack([design.distance, col])
            changes["mirrored"] = np.hstack([design.mirrored, mir]) if design.mirrored is not None else None
    return _copy(design, **changes)
