"""The designer's edits of a design: decisions on pairs, settings, panels moved by hand,
segments drawn by hand. Each returns a new design (Design.with_changes) and leaves its
input as it was, so the window's undo keeps the previous object."""

from __future__ import annotations

import dataclasses
from typing import Sequence

import numpy as np

from .errors import DecisionError, SettingsError
from .model import LOCKED, PROPOSED, STATUSES, Design, Match, Segment, Settings
from .pipeline import evaluate
from .settings import DECOMPOSE, FIT, MATCH, STEP_SETTINGS, STEPS


def with_settings(design: Design, settings: Settings) -> Design:
    """Change the settings and mark the steps they affect as stale (results are kept)."""
    old = design.settings
    changed = {f.name for f in dataclasses.fields(Settings) if getattr(old, f.name) != getattr(settings, f.name)}
    # a step with no result yet has nothing to be stale; the first that has one and reads
    # a changed setting makes itself and every later step stale
    has_result = {DECOMPOSE: design.layout_a is not None, MATCH: bool(design.matches), FIT: bool(design.panels)}
    first = next((step for step in STEPS if changed & set(STEP_SETTINGS[step]) and has_result[step]), None)
    stale = list(design.stale)
    if first is not None:
        for step in STEPS[STEPS.index(first):]:
            if step not in stale:
                stale.append(step)
    return design.with_changes(settings=settings, stale=stale)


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
    return design.with_changes(decisions=decisions, matches=matches, panels=panels)


def set_panel_corners(design: Design, panel_id: int, corners: np.ndarray) -> Design:
    """The designer moved a panel's corners: keep them, re-place the panel on both regions,
    and update the measures."""
    return _refit(design, panel_id, np.asarray(corners, dtype=float))


def refit_panel(design: Design, panel_id: int) -> Design:
    """Return a hand-edited panel to the optimiser."""
    return _refit(design, panel_id, None)


def _refit(design: Design, panel_id: int, corners) -> Design:
    """Panel ``panel_id`` fitted again (corners None) or only re-placed with the designer's
    ``corners``; its gap weights as the whole fit gives them, the others unchanged."""
    from .panels import fit_panel
    from .panels.gap_weights import design_gap_weights, garment_areas

    pairs = [(design.segments_a[p.seg_a], design.segments_b[p.seg_b]) for p in design.panels]
    weights = design_gap_weights(design, pairs, garment_areas(design))
    panels = []
    for p, w, (seg_a, seg_b) in zip(design.panels, weights, pairs):
        if p.id == panel_id:
            fitted = fit_panel(seg_a, seg_b, design.settings, panel_id=p.id, label=p.label,
                               fixed_corners=corners, gap_weights=w)
            # hand-placed corners stay the designer's (and keep the lock); a refit hands
            # the panel back to the optimiser
            p = (dataclasses.replace(fitted, edited=True, locked=p.locked) if corners is not None
                 else dataclasses.replace(fitted, edited=False, locked=False))
        panels.append(p)
    return evaluate(design.with_changes(panels=panels))


def add_hand_segment(design: Design, side: str, patches: Sequence[int]) -> Design:
    """Add a segment the designer drew by hand (connected patches of garment ``side``) to
    the candidates, flattened like the others, with its row or column of distances.

    An existing candidate with the same patches is marked hand-made instead of added
    twice. The current matches stay; the next Find matches can choose the new segment.
    """
    from .distance import distance_matrix_with_mirror
    from .geometry.flatten import NotADiskError, flatten_faces
    from .segments.patch_graph import is_connected, patch_adjacency
    from .segments.misfit import with_misfits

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
            return design.with_changes(**{f"segments_{side.lower()}": segments})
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
    return design.with_changes(**changes)
