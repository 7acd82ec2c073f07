"""The connectors a tailor buys for the switching seams, and where they are sewn.

One table (:class:`ConnectorTable`) holds every rule and stock size; pass another to
change them. For each switching seam, over the shorter of its two sides (a connector
cannot ease: both halves must be equally long; the rest of the longer side is eased into
the last few cm as usual):
- a **separating zipper** where the seam is long enough and straight enough for one to
  lie flat (``bend`` below ``zipper_max_bend``) and no longer than the longest stock
  zipper: the stock length rounded up, shortened to the seam (new top stops at its
  length), bottom stop (box and pin) at the seam's start;
- **snap tape** for shorter straight seams: tape by the cm with snaps at ``pitch``;
- **sew-on snaps** at ``pitch`` for curved (or over-long) seams, each sewn by hand;
- a **hook and eye** only where nothing else fits (shorter than ``snap_min``).
Matching halves sit at equal arc length from the seam's matching end on both sides, so
the two stretches meant to join carry halves that meet.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Dict, List, Tuple

import numpy as np

from ...model import Design, SewnSeam
from ...geometry.polyline import arc_lengths
from .classify import SWITCHING, Classification
from .geometry import bend, line_points, stretch_points

ZIPPER, SNAP_TAPE, SNAPS, HOOK = "separating zipper", "snap tape", "sew-on snaps", "hook and eye"
TYPES = (ZIPPER, SNAP_TAPE, SNAPS, HOOK)


@dataclass(frozen=True)
class ConnectorTable:
    """Every rule and stock size of the connectors, in metres."""

    zipper_stock: Tuple[float, ...] = (0.20, 0.25, 0.30, 0.35, 0.40, 0.45, 0.50, 0.55, 0.60, 0.70, 0.80)
    zipper_min: float = 0.15  # shorter than this a zipper's box and pull take too much of it
    # stray from the chord / length a (coil) zipper still follows: 0.08 is a 2 cm bow on a
    # 25 cm seam; on the bundled pair's seams (0.01-0.30) this lets the gentle ones take one
    zipper_max_bend: float = 0.08
    pitch: float = 0.04  # snaps apart, on tape and sewn on
    snap_margin: float = 0.01  # first and last snap this far in from the seam's ends
    snap_min: float = 0.03  # shorter than this no two snaps fit: a hook and eye
    tape_step: float = 0.10  # snap tape is sold by this length


DEFAULT_TABLE = ConnectorTable()


@dataclass
class ConnectorHalf:
    """One half of a connector on one panel, along the seam garment's sewing line:
    ``positions`` (k,) arc lengths along that line (as SeamStretch) of the stops (zipper:
    bottom, top) or of each snap / hook; ``direction`` +1 when the half runs
    counter-clockwise from positions[0], -1 clockwise. ``part``: pin/box (zipper),
    stud/socket (snaps), hook/eye."""

    panel: int
    garment: str
    part: str
    positions: np.ndarray
    start: float
    direction: int


@dataclass
class Connector:
    """The connector of one switching seam piece (``seam``: the piece's label, the seam's
    own when it is the whole seam, "<label>.<k>" for a piece of a partly permanent one;
    ``of_seam``: the seam's label): type, length sewn on (metres, equal on both sides),
    the stock bought (a zipper's length, tape by ``tape_step``, or 0), the count (snaps or
    hooks per side; 1 for a zipper) and its two halves."""

    garment: str
    seam: str
    type: str
    length: float
    stock: float
    count: int
    halves: Tuple[ConnectorHalf, ConnectorHalf]
    panels: Tuple[int, int] = (0, 0)
    note: str = ""
    of_seam: str = ""


def choose(length: float, bent: float, table: ConnectorTable = DEFAULT_TABLE) -> Tuple[str, float, int]:
    """(type, stock metres, count per side) for a seam of ``length`` and ``bend``."""
    if length < table.snap_min:
        return HOOK, 0.0, 1
    longest = max(table.zipper_stock)
    if length >= table.zipper_min and bent <= table.zipper_max_bend and length <= longest + 1e-9:
        stock = min(s for s in table.zipper_stock if s >= length - 1e-9)
        return ZIPPER, stock, 1
    count = snap_count(length, table)
    if bent <= table.zipper_max_bend and length < table.zipper_min:
        return SNAP_TAPE, float(np.ceil(length / table.tape_step - 1e-9) * table.tape_step), count
    return SNAPS, 0.0, count


def snap_count(length: float, table: ConnectorTable = DEFAULT_TABLE) -> int:
    """Snaps along a seam: one every pitch (or closer) from margin to margin, at least two."""
    inner = max(length - 2 * table.snap_margin, 0.0)
    return max(2, int(np.ceil(inner / table.pitch - 1e-9)) + 1)


def offsets(kind: str, length: float, count: int, table: ConnectorTable = DEFAULT_TABLE) -> np.ndarray:
    """(k,) arc lengths from the seam's matching end: a zipper's stops, or each snap/hook."""
    if kind == ZIPPER:
        return np.array([0.0, length])
    if kind == HOOK:
        return np.array([length / 2])
    return np.linspace(table.snap_margin, length - table.snap_margin, count)


PARTS = {ZIPPER: ("pin", "box"), SNAP_TAPE: ("stud", "socket"), SNAPS: ("stud", "socket"), HOOK: ("hook", "eye")}


def seam_connector(design: Design, seam: SewnSeam, table: ConnectorTable = DEFAULT_TABLE,
                   of_seam: str = "") -> Connector:
    """The connector of one switching seam (or piece of one, as a seam of its own:
    classify.part_of), with both halves placed."""
    plan = design.assembly[seam.garment]
    panels = {p.id: p for p in design.panels}
    length = min(seam.length_first, seam.length_second)
    pts = stretch_points(line_points(design, plan, panels[seam.first.panel]), seam.first)
    kind, stock, count = choose(length, bend(pts), table)
    off = offsets(kind, length, count, table)
    parts = PARTS[kind]
    halves = []
    for k, st in enumerate((seam.first, seam.second)):
        per = float(arc_lengths(line_points(design, plan, panels[st.panel]))[-1])
        # the second side meets the first's start at its own start when aligned, else at its end
        start, direction = (st.start, 1) if k == 0 or seam.aligned else (st.end, -1)
        halves.append(ConnectorHalf(st.panel, seam.garment, parts[k], (start + direction * off) % per,
                                    start, direction))
    longer = max(seam.length_first, seam.length_second)
    note = (f"ease the longer side's extra {(longer - length) * 100:.1f} cm in past the end"
            if longer - length > 0.005 else "")
    return Connector(seam.garment, seam.label, kind, length, stock, count if kind != ZIPPER else 1,
                     (halves[0], halves[1]), (seam.first.panel, seam.second.panel), note, of_seam or seam.label)


def place_connectors(design: Design, classes: Classification, table: ConnectorTable = DEFAULT_TABLE) -> List[Connector]:
    """A connector on every switching piece of every seam of both garments, in garment,
    seam and piece order."""
    out = []
    for g in ("A", "B"):
        for seam in design.assembly[g].seams:
            for pc in classes.seams[(g, seam.label)].pieces:
                if pc.kind == SWITCHING:
                    out.append(seam_connector(design, pc.seam, table, of_seam=seam.label))
    return out


def bill_of_materials(connectors: List[Connector]) -> Dict[str, Dict[str, object]]:
    """Per type: count (zippers, or snap pairs / hooks sets), total length sewn on (m),
    and what to buy: zippers by stock length {cm: count}, snap tape total (m), snap and
    hook pairs by count."""
    out: Dict[str, Dict[str, object]] = {}
    for c in connectors:
        row = out.setdefault(c.type, {"connectors": 0, "length": 0.0, "pieces": 0, "buy": {}})
        row["connectors"] += 1
        row["length"] = float(row["length"] + c.length)
        row["pieces"] += c.count
        if c.type == ZIPPER:
            key = f"{round(c.stock * 100):d} cm"
            row["buy"][key] = row["buy"].get(key, 0) + 1
        elif c.type == SNAP_TAPE:
            row["buy"]["tape m"] = round(row["buy"].get("tape m", 0.0) + c.stock, 3)
        else:
            row["buy"]["pairs"] = row["buy"].get("pairs", 0) + c.count
    return out
