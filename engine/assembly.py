"""Assembly plans: how the shared panels are sewn into one garment.

For garment X the regions are the segments its panels are placed on. Two regions are
sewn where one's flattened boundary has the other's patches across it (boundary_tags;
patch -> segment via the segments in use). Each seam is a maximal run of boundary edges
of region r facing region q (patch seams inside that run are merged: the tailor sews r
to q in one go); the matching run of q is the one sharing the most garment vertices.
Each run is mapped into its panel's coordinates (inverse placement) and projected onto
the panel outline, giving a stretch of arc length from corner 0, counter-clockwise.
Free garment edges (hem, waist, neckline) are not seams. Seam labels are "<X><n>",
n = 1, 2, ... ordered by the panels' ids; both pieces carry the label at both seam ends.
"""

from __future__ import annotations

from typing import Dict, List, Tuple

import numpy as np

from .errors import ReconfigError
from .model import FREE_EDGE, AssemblyPlan, Design, Notch, Panel, SeamStretch, Segment, SewnSeam
from .panels.rigid import inverse


def perimeter(corners: np.ndarray) -> float:
    e = np.roll(corners, -1, axis=0) - corners
    return float(np.hypot(e[:, 0], e[:, 1]).sum())


def boundary_arclength(corners: np.ndarray, pts: np.ndarray) -> np.ndarray:
    """(k, 2) CCW panel, (n, 2) points -> (n,) arc length from corner 0 (CCW) of the
    nearest point of the panel outline to each point."""
    a = np.asarray(corners, float)
    b = np.roll(a, -1, axis=0)
    e = b - a
    lengths = np.hypot(e[:, 0], e[:, 1])
    start = np.concatenate(([0.0], np.cumsum(lengths)[:-1]))
    d = pts[:, None, :] - a[None]  # (n, k, 2)
    t = np.clip(np.einsum("nkd,kd->nk", d, e) / np.maximum(lengths**2, 1e-30), 0.0, 1.0)
    near = a[None] + t[..., None] * e[None]
    dist = np.linalg.norm(pts[:, None, :] - near, axis=-1)
    k = np.argmin(dist, axis=1)
    rows = np.arange(len(pts))
    return start[k] + t[rows, k] * lengths[k]


def panel_stretch(corners: np.ndarray, pts: np.ndarray, panel_id: int) -> Tuple[SeamStretch, float]:
    """The stretch of the panel outline that (n, 2) points in panel coordinates run along,
    and its length. Handles runs in either direction (mirrored placements reverse it)."""
    total = perimeter(corners)
    s = boundary_arclength(corners, pts)
    steps = (np.diff(s) + total / 2) % total - total / 2  # shortest way round per step
    travel = float(steps.sum())
    length = min(abs(travel), total)
    start = s[0] if travel >= 0 else s[-1]
    return SeamStretch(panel_id, float(start), float((start + length) % total)), length


def _runs(nb: np.ndarray) -> List[Tuple[int, int]]:
    """Maximal cyclic runs of equal neighbour (>= 0) as (first edge, edge count)."""
    b = len(nb)
    if b == 0:
        return []
    if np.all(nb == nb[0]):
        return [(0, b)] if nb[0] >= 0 else []
    change = np.flatnonzero(nb != np.roll(nb, 1))  # edges that start a run
    out = []
    for i, c in enumerate(change):
        nxt = change[(i + 1) % len(change)]
        count = (nxt - c) % b
        if nb[c] >= 0:
            out.append((int(c), int(count)))
    return out


def _region_runs(seg: Segment, patch_seg: Dict[int, int], garment_vertices: np.ndarray):
    """{neighbour segment: [(local vertex run (r,), garment vertex ids (r,), 3D length)]}."""
    fl = seg.flattening
    tags = np.asarray(fl.boundary_tags)
    nb = np.array([patch_seg.get(int(t), -1) if t != FREE_EDGE else -1 for t in tags], dtype=np.int64)
    nb[nb == seg.id] = -1
    b = len(fl.boundary)
    out: Dict[int, list] = {}
    for first, count in _runs(nb):
        local = fl.boundary[(first + np.arange(count + 1)) % b]
        gids = fl.vertex_ids[local]
        xyz = garment_vertices[gids]
        length3d = float(np.linalg.norm(np.diff(xyz, axis=0), axis=1).sum())
        out.setdefault(int(nb[first]), []).append((local, gids, length3d))
    return out


def assembly_plan(design: Design, side: str) -> AssemblyPlan:
    """Regions, seams and notches of garment ``side`` ("A" or "B") sewn from design.panels."""
    if side not in ("A", "B"):
        raise ReconfigError(f"garment side must be 'A' or 'B', not {side!r}")
    segs = {s.id: s for s in (design.segments_a if side == "A" else design.segments_b)}
    garment = design.cut_garment(side)
    regions = {p.id: (p.seg_a if side == "A" else p.seg_b) for p in design.panels}
    panel_of: Dict[int, Panel] = {}
    for p in design.panels:
        sid = regions[p.id]
        if sid not in segs:
            raise ReconfigError(f"panel {p.label} is placed on segment {sid} of garment {side}, which does not exist")
        if sid in panel_of:
            raise ReconfigError(f"panels {panel_of[sid].label} and {p.label} are both placed on segment {sid} of garment {side}")
        panel_of[sid] = p
    patch_seg = {q: sid for sid in panel_of for q in segs[sid].patches}
    runs = {sid: _region_runs(segs[sid], patch_seg, garment.vertices) for sid in panel_of}

    pairs = []  # (panel r, panel q, run of r, run of q)
    for r in sorted(panel_of, key=lambda s: panel_of[s].id):
        for q, mine in runs[r].items():
            if panel_of[q].id < panel_of[r].id:
                continue  # each seam once, from the lower panel id
            theirs = list(runs[q].get(r, []))
            for run in mine:
                if not theirs:
                    break
                shared = [len(np.intersect1d(run[1], t[1])) for t in theirs]
                j = int(np.argmax(shared))
                if shared[j] < 2:
                    continue
                pairs.append((panel_of[r], panel_of[q], run, theirs.pop(j)))

    plan = AssemblyPlan(garment=side, regions=regions)
    for n, (pr, pq, run_r, run_q) in enumerate(pairs, start=1):
        label = f"{side}{n}"
        stretches = []
        for p, run in ((pr, run_r), (pq, run_q)):
            sid = regions[p.id]
            placement = p.placement_a if side == "A" else p.placement_b
            pts = inverse(placement).apply(segs[sid].flattening.uv[run[0]])
            stretches.append(panel_stretch(np.asarray(p.corners, float), pts, p.id))
        (s1, l1), (s2, l2) = stretches
        mismatch = abs(l1 - l2) / max(l1, l2, 1e-12)
        plan.seams.append(SewnSeam(side, label, s1, s2, l1, l2, 0.5 * (run_r[2] + run_q[2]), mismatch))
        for st in (s1, s2):
            plan.notches.append(Notch(side, st.panel, st.start, label))
            plan.notches.append(Notch(side, st.panel, st.end, label))
    plan.worst_mismatch = max((s.mismatch for s in plan.seams), default=0.0)
    return plan
