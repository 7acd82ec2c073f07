"""The seams of one garment, along its sewing lines.

A seam is a maximal run of one panel's line whose edges face one neighbour panel,
paired with the neighbour's run facing back (the pair sharing the most garment
vertices: two panels may meet along more than one run). Lengths are measured along the
lines, so they are what the tailor sews; their difference is what the tailor eases.

The ends of every seam are junctions: the garment vertex where the line changes
neighbour, where three panels meet or a seam meets a hem. They are numbered per garment
("A-J1", ...), so the sheet can say where a seam starts and stops.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Dict, List, Tuple

import numpy as np

from ...model import FREE_EDGE, Panel, SeamStretch, SewingLine, SewnSeam
from ...geometry.polyline import arc_lengths

# a tailor eases a seam whose sides differ by up to 3%, or 1 cm on a short one
EASE_SHARE = 0.03
EASE_LENGTH = 0.01


def within_ease(length_a: float, length_b: float, share: float = EASE_SHARE) -> bool:
    """The two sides differ by at most ``share`` of the longer, or EASE_LENGTH."""
    return abs(length_a - length_b) <= max(share * max(length_a, length_b), EASE_LENGTH)


@dataclass
class Run:
    """A stretch of one line facing one neighbour: its arc positions and length, the
    garment vertices along it."""

    panel: int
    neighbour: int
    start: float
    end: float
    length: float
    vertices: np.ndarray
    gap: float  # most the garment's line lies beyond the sewing line along the run


def runs_of(line: SewingLine) -> List[Run]:
    """Every maximal run of equal neighbour (not free edges) of a line."""
    tags = np.asarray(line.tags)
    n = len(tags)
    cum = arc_lengths(line.points)
    per = float(cum[-1])
    if n == 0:
        return []
    if np.all(tags == tags[0]):
        if tags[0] == FREE_EDGE:
            return []
        return [Run(line.panel, int(tags[0]), 0.0, 0.0, per, np.asarray(line.vertex), float(line.off.max()))]
    out = []
    for c in np.flatnonzero(tags != np.roll(tags, 1)):
        if tags[c] == FREE_EDGE:
            continue
        count = 1
        while tags[(c + count) % n] == tags[c] and count < n:
            count += 1
        idx = (c + np.arange(count + 1)) % n
        length = float(sum(cum[i + 1] - cum[i] for i in idx[:-1]))
        out.append(Run(line.panel, int(tags[c]), float(cum[c]), float(cum[idx[-1]]),
                       length, np.asarray(line.vertex)[idx], float(np.asarray(line.off)[idx].max())))
    return out


def _pair_runs(runs: Dict[int, List[Run]], order: List[int]) -> List[Tuple[Run, Run]]:
    pairs = []
    taken = set()
    rank = {pid: i for i, pid in enumerate(order)}
    for r in order:
        for run in runs.get(r, []):
            q = run.neighbour
            if q not in rank or rank[q] < rank[r]:
                continue  # each seam once, from the panel that comes first
            theirs = [t for t in runs.get(q, []) if t.neighbour == r and id(t) not in taken]
            if not theirs:
                continue
            shared = [len(np.intersect1d(run.vertices, t.vertices)) for t in theirs]
            j = int(np.argmax(shared))
            if shared[j] < 2:
                continue
            taken.add(id(theirs[j]))
            pairs.append((run, theirs[j]))
    return pairs


def garment_seams(side: str, panels: List[Panel], lines: List[SewingLine], mirrored: Dict[int, bool],
                  length_3d) -> Tuple[List[SewnSeam], Dict[str, List[int]]]:
    """Seams of garment ``side`` (labelled "<side>1", ... in panel order) and its named
    junctions. ``mirrored``: panel id -> placed face down in this garment; ``length_3d``:
    garment vertex ids (k,) -> length on the garment of that vertex path."""
    order = [p.id for p in panels]
    by_panel = {ln.panel: ln for ln in lines}
    runs = {pid: runs_of(by_panel[pid]) for pid in order if pid in by_panel}
    pairs = _pair_runs(runs, order)
    names: Dict[int, str] = {}
    meeting: Dict[int, set] = {}
    for rs in runs.values():  # the panels whose seams end at each garment vertex
        for run in rs:
            for v in (run.vertices[0], run.vertices[-1]):
                meeting.setdefault(int(v), set()).add(run.panel)
    seams = []
    for n, (a, b) in enumerate(pairs, start=1):
        ends = []
        for v in (int(a.vertices[0]), int(a.vertices[-1])):
            if v not in names:
                names[v] = f"{side}-J{len(names) + 1}"
            ends.append(names[v])
        # both regions run counter-clockwise on the garment, so their shared boundary runs
        # opposite ways; a panel placed face down has its line reversed again
        aligned = bool(mirrored.get(a.panel, False) != mirrored.get(b.panel, False))
        mismatch = abs(a.length - b.length) / max(a.length, b.length, 1e-12)
        seams.append(SewnSeam(side, f"{side}{n}", SeamStretch(a.panel, a.start, a.end),
                              SeamStretch(b.panel, b.start, b.end), a.length, b.length,
                              float(length_3d(a.vertices)), mismatch, aligned=aligned,
                              ends=(ends[0], ends[1]), gap=max(a.gap, b.gap)))
    junctions = {name: sorted(meeting.get(v, ())) for v, name in names.items()}
    return seams, junctions
