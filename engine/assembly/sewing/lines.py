"""Each garment's own sewing line on every panel (the paper's Section 5).

A panel is placed on one region of garment A and one of garment B. In garment X the
tailor sews along X's seam lines, which are the region's boundary, not the panel's
outline: the panel is larger than its region in places (the excess is folded in as seam
allowance) and smaller in others. So each panel carries two sewing lines.

Garment X's line on a panel is the boundary of (region n panel grown by the reach), in
the region's flattening, taken back into panel coordinates:
- where the panel covers the region, the line is the region's boundary (the garment's
  own seam line, on the smooth cut lines the layout made);
- where the region pokes out past the panel, the line follows the region's boundary as
  long as it stays within ``reach`` of the panel's edge (half the seam allowance, so
  the tailor still has the other half there, plus Settings.seam_extension, by which
  the piece's cut line then bulges), and runs on that offset of the panel's edge beyond
  it. There the fabric does not reach the garment's line: the
  distance is kept per point (``off``) and the seams list it as a gap.

Every point also knows where it sits on the region's boundary, so its edges carry the
neighbour panel sewn across them (``tags``) and the garment vertex nearest it
(``vertex``): the seams pair the two sides and name their ends from those.
"""

from __future__ import annotations

from typing import Dict, List, Optional, Tuple

import numpy as np
import shapely
from shapely.geometry import Polygon
from shapely.geometry.polygon import orient

from ...model import FREE_EDGE, Design, Panel, Placement, Segment, SewingLine
from ...panels.energy import line_reach
from ...panels.rigid import inverse
from ...geometry.polyline import arc_lengths, points_at, project

# How far a line may run past the panel's edge is panels.energy.line_reach: half the seam
# allowance (the other half is the narrowest allowance anywhere on the piece), plus the
# designer's Settings.seam_extension; the panel fit's E_reach asks for the half allowance
# only (panels.energy.fit_reach), so the extension covers what the fit could not reach.

# clipped stretches (the line on the panel's offset edge) are sampled this finely, so
# the gap to the garment's line is known along them, not only at their corners
CLIP_STEP = 0.005
ON_LINE = 1e-7  # metres: a point this close to the region's boundary lies on it


def _region(seg: Segment, panel_of_patch: Dict[int, int], own: int):
    """The region's boundary: points (b, 2) uv, CCW; edge tags (b,) neighbour panel or
    FREE_EDGE; garment vertex ids (b,); cumulative arc length (b + 1,)."""
    fl = seg.flattening
    pts = np.asarray(fl.uv, float)[fl.boundary]
    tags = np.array([panel_of_patch.get(int(t), FREE_EDGE) if t != FREE_EDGE else FREE_EDGE
                     for t in fl.boundary_tags], dtype=np.int64)
    tags[tags == own] = FREE_EDGE  # a region sewn to itself (a closed tube) is not a seam here
    vids = np.asarray(fl.vertex_ids, np.int64)[fl.boundary]
    return pts, tags, vids, arc_lengths(pts)


def _largest(geom) -> Optional[Polygon]:
    parts = [g for g in getattr(geom, "geoms", [geom]) if isinstance(g, Polygon) and not g.is_empty]
    return orient(max(parts, key=lambda g: g.area), 1.0) if parts else None


def _placed_outline(corners: np.ndarray, placement: Placement) -> np.ndarray:
    out = placement.apply(np.asarray(corners, float))
    return out[::-1].copy() if placement.mirror else out


def _insert_junctions(ring: np.ndarray, param: np.ndarray, per: float, cuts: np.ndarray):
    """Add a point to the line wherever the region's boundary changes neighbour, so
    every seam starts and ends at a point of the line. Returns (ring, param)."""
    pts, prm = [ring[0]], [param[0]]
    n = len(ring)
    for i in range(n):
        j = (i + 1) % n
        d = (param[j] - param[i]) % per
        inside = (cuts - param[i]) % per
        for c in np.sort(inside[(inside > 1e-9) & (inside < d - 1e-9)]):
            f = c / d
            pts.append(ring[i] + f * (ring[j] - ring[i]))
            prm.append((param[i] + c) % per)
        if j != 0:
            pts.append(ring[j])
            prm.append(param[j])
    return np.array(pts), np.array(prm)


def _edges_on(ring: np.ndarray, rpts: np.ndarray, cum: np.ndarray) -> Tuple[np.ndarray, np.ndarray]:
    """(points on the region's boundary (n,), edges i -> i+1 along it (n,)): an edge is
    on the boundary when both its ends and its middle are (a chord across a bay of the
    region has both ends on it but not its middle)."""
    on = project(ring, rpts, cum)[1] < ON_LINE
    mids = 0.5 * (ring + np.roll(ring, -1, axis=0))
    return on, on & np.roll(on, -1) & (project(mids, rpts, cum)[1] < ON_LINE)


def _resample_clipped(ring: np.ndarray, param: np.ndarray, on: np.ndarray, edge_on: np.ndarray, per: float):
    """Split the line's clipped edges (not on the region's boundary) into CLIP_STEP pieces."""
    pts, prm, ons = [], [], []
    n = len(ring)
    for i in range(n):
        j = (i + 1) % n
        pts.append(ring[i]), prm.append(param[i]), ons.append(on[i])
        if edge_on[i]:
            continue
        seg_len = float(np.linalg.norm(ring[j] - ring[i]))
        k = int(seg_len // CLIP_STEP)
        d = (param[j] - param[i]) % per
        for m in range(1, k + 1):
            f = m / (k + 1)
            pts.append(ring[i] + f * (ring[j] - ring[i])), prm.append((param[i] + f * d) % per), ons.append(False)
    return np.array(pts), np.array(prm), np.array(ons)


def _spread_clipped(ring: np.ndarray, param: np.ndarray, edge_on: np.ndarray, per: float) -> None:
    """Along a clipped stretch (edges not on the region's boundary) the line stands in for
    the region's boundary between where it leaves it and where it comes back: give its
    points params spread by arc length between those two (in place)."""
    n = len(ring)
    order = (np.arange(n) + int(np.flatnonzero(edge_on)[0])) % n  # edge order[0] is on
    eo = edge_on[order]
    m = 0
    while m < n:
        if eo[m]:
            m += 1
            continue
        s = m
        while m < n and not eo[m]:
            m += 1
        idx = order[np.arange(s, m + 1) % n]  # vertices from leaving to coming back
        arc = np.concatenate(([0.0], np.cumsum(np.linalg.norm(np.diff(ring[idx], axis=0), axis=1))))
        span = (param[idx[-1]] - param[idx[0]]) % per
        if arc[-1] > 0:
            param[idx[1:-1]] = (param[idx[0]] + span * arc[1:-1] / arc[-1]) % per


def sewing_line(seg: Segment, panel: Panel, placement: Placement, panel_of_patch: Dict[int, int],
                reach: float, garment: str) -> Optional[SewingLine]:
    """Garment ``garment``'s sewing line on ``panel``, placed by ``placement`` on region
    ``seg``; None when the panel does not touch its region at all."""
    rpts, rtags, rvids, cum = _region(seg, panel_of_patch, panel.id)
    per = float(cum[-1])
    region = Polygon(rpts)
    if not region.is_valid:  # an overlapping flattening: its outline, made simple
        region = shapely.make_valid(region)
    outline = Polygon(_placed_outline(panel.corners, placement))
    clip = outline.buffer(reach, join_style="mitre", mitre_limit=5.0) if reach > 0 else outline
    inter = _largest(region.intersection(clip))
    if inter is None or inter.area <= 0:
        return None
    ring = np.asarray(inter.exterior.coords)[:-1]
    param = project(ring, rpts, cum)[0]
    on, edge_on = _edges_on(ring, rpts, cum)
    if edge_on.any() and not edge_on.all():
        _spread_clipped(ring, param, edge_on, per)
    cuts = cum[:-1][rtags != np.roll(rtags, 1)]
    ring, param = _insert_junctions(ring, param, per, cuts)
    ring, param, on = _resample_clipped(ring, param, *_edges_on(ring, rpts, cum), per)
    # how far the garment's line is from the point of the line standing in for it
    off = np.where(on, 0.0, np.linalg.norm(ring - points_at(rpts, param, cum), axis=1))
    # tag of each line edge: the region's edge at the param of its middle
    d = (np.roll(param, -1) - param) % per
    mid = (param + 0.5 * d) % per
    k = np.clip(np.searchsorted(cum, mid, side="right") - 1, 0, len(rtags) - 1)
    tags = rtags[k]
    # nearest region vertex by param (junction points sit exactly on one)
    kv = np.clip(np.searchsorted(cum, param, side="left"), 0, len(rvids))
    lo = np.clip(kv - 1, 0, len(rvids) - 1)
    hi = kv % len(rvids)
    vertex = np.where(np.abs(cum[kv] - param) < np.abs(param - cum[lo]), rvids[hi], rvids[lo])
    pts = inverse(placement).apply(ring)
    if placement.mirror:  # keep the line counter-clockwise in panel coordinates
        pts, off, vertex = pts[::-1], off[::-1], vertex[::-1]
        tags = np.roll(tags[::-1], -1)
    start = int(np.argmin(np.linalg.norm(pts - np.asarray(panel.corners, float)[0], axis=1)))
    roll = lambda a: np.roll(a, -start, axis=0)
    return SewingLine(garment, panel.id, roll(pts), roll(tags).astype(np.int64), roll(off),
                      roll(vertex).astype(np.int64))


def outline_line(panel: Panel, garment: str) -> SewingLine:
    """The panel's outline as a sewing line (from corner 0): what a design without its
    regions (or an old file) sews along."""
    pts = np.asarray(panel.corners, float)
    n = len(pts)
    return SewingLine(garment, panel.id, pts.copy(), np.full(n, FREE_EDGE, np.int64), np.zeros(n),
                      np.full(n, -1, np.int64))


def line_of(plan, panel: Panel) -> SewingLine:
    """The plan's sewing line on ``panel``, or its outline when the plan has none (a
    hand-built plan, an old design): what every reader of the lines goes through."""
    line = plan.line(panel.id) if plan is not None else None
    return line if line is not None else outline_line(panel, plan.garment if plan is not None else "A")


def sewing_lines(design: Design, side: str) -> List[SewingLine]:
    """Garment ``side``'s sewing line on every panel, in panel order."""
    segs = design.segments_a if side == "A" else design.segments_b
    regions = {p.id: (p.seg_a if side == "A" else p.seg_b) for p in design.panels}
    panel_of_patch = {int(q): pid for pid, sid in regions.items() for q in segs[sid].patches}
    reach = line_reach(design.settings)
    out = []
    for p in design.panels:
        placement = p.placement_a if side == "A" else p.placement_b
        line = sewing_line(segs[regions[p.id]], p, placement, panel_of_patch, reach, side)
        out.append(line if line is not None else outline_line(p, side))
    return out
