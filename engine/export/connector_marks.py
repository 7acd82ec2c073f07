"""Where the connectors go on a piece (engine.assembly.reconfiguration.connectors), drawn on the
seam's garment's sewing line, inside the piece:
- a separating zipper: its tape edge, TAPE_MM inside the sewing line (the teeth lie on
  the line), and a stop mark across the line at the bottom stop (box / pin) and at the
  top stop (where the zipper is shortened);
- snaps (tape or sewn on) and hooks: a small circle per snap or hook, its centre on the
  line, with a cross so the awl can mark it;
- a label naming the connector, its seam and length ("ZIP A3 35 cm pin").
Roles zip_/stop_/snap_/conn_ + garment (engine.export.scene.STYLES; DXF layer 8).
"""

from __future__ import annotations

from typing import Dict, List, Optional

import numpy as np

from ..model import Design, Panel
from ..geometry.polyline import arc_lengths, points_at
from ..assembly.reconfiguration.connectors import HOOK, ZIPPER, Connector
from ..assembly.reconfiguration.plan import ReconfigurationPlan, reconfiguration_plan
from .scene import Item, Line, Text, text_width_mm

TAPE_MM = 12.0  # half a 25 mm zipper tape: from the teeth on the line to the tape's edge
STOP_MM = 8.0  # a stop mark runs this far in from the line, and 2 mm out
SNAP_MM = 2.5  # radius of a snap's circle (a 10 mm snap's stud, at half size)
TEXT_MM = 3.0
SHORT = {ZIPPER: "ZIP", HOOK: "HOOK"}


def _inward(line: np.ndarray, s: np.ndarray) -> np.ndarray:
    """(k, 2) unit normals into the piece at arc lengths ``s`` of a counter-clockwise line."""
    ahead = points_at(line, s + 0.5) - points_at(line, s - 0.5)
    t = ahead / np.maximum(np.linalg.norm(ahead, axis=1, keepdims=True), 1e-12)
    return np.column_stack([-t[:, 1], t[:, 0]])


def _circle(c: np.ndarray, r: float, n: int = 12) -> np.ndarray:
    a = np.linspace(0, 2 * np.pi, n, endpoint=False)
    return c + r * np.column_stack([np.cos(a), np.sin(a)])


def half_items(conn: Connector, k: int, line_mm: np.ndarray) -> List[Item]:
    """The drawing of half ``k`` of ``conn`` on its garment's line (n, 2) mm."""
    half = conn.halves[k]
    g = conn.garment
    per = float(arc_lengths(line_mm)[-1])
    pos = np.asarray(half.positions, float) * 1000.0
    items: List[Item] = []
    if conn.type == ZIPPER:
        s = half.start * 1000.0 + half.direction * np.linspace(0.0, conn.length * 1000.0,
                                                              max(2, int(conn.length * 1000 / 5.0) + 1))
        on = points_at(line_mm, s % per)
        # normals from the stretch itself, so at a corner of the line ending the seam
        # the tape and stop stay square to the seam, not to the corner's bisector
        ahead = np.gradient(on, axis=0) * half.direction
        ahead /= np.maximum(np.linalg.norm(ahead, axis=1, keepdims=True), 1e-12)
        inward = np.column_stack([-ahead[:, 1], ahead[:, 0]])
        # B's tape edge a little further in, so both show where one edge takes two zippers
        items.append(Line(on + (TAPE_MM + (3.0 if g == "B" else 0.0)) * inward, f"zip_{g}"))
        for p, n in ((on[0], inward[0]), (on[-1], inward[-1])):  # bottom stop, top stop
            items.append(Line(np.array([p - 2.0 * n, p + STOP_MM * n]), f"stop_{g}"))
    else:
        for p, n in zip(points_at(line_mm, pos % per), _inward(line_mm, pos % per)):
            t = np.array([n[1], -n[0]])
            items.append(Line(_circle(p, SNAP_MM), f"snap_{g}", closed=True))
            items.append(Line(np.array([p - t * SNAP_MM, p + t * SNAP_MM]), f"snap_{g}"))
            items.append(Line(np.array([p - n * SNAP_MM, p + n * SNAP_MM]), f"snap_{g}"))
    # the label beside the middle of the half (A a little before it, B after, so the two
    # garments' labels on one edge stay apart), clear of the tape whichever way it runs
    share = 0.4 if g == "A" else 0.6
    mid = (half.start * 1000.0 + half.direction * conn.length * 1000.0 * share) % per
    p, n = points_at(line_mm, np.array([mid]))[0], _inward(line_mm, np.array([mid]))[0]
    name = SHORT.get(conn.type, f"{conn.count} SNAPS")
    text = f"{name} {conn.seam} {conn.length * 100:.0f} cm {half.part}"
    depth = TAPE_MM + 4.0 + abs(n[0]) * text_width_mm(text, TEXT_MM) / 2 + abs(n[1]) * TEXT_MM
    p = p + n * depth
    items.append(Text((float(p[0]), float(p[1] - TEXT_MM * 0.35)), text, TEXT_MM, f"conn_{g}", "middle"))
    return items


def connector_items(panel: Panel, design: Design, lines_mm: Dict[str, np.ndarray],
                    plan: Optional[ReconfigurationPlan] = None) -> List[Item]:
    """Every connector half on ``panel``, drawn on the lines (garment -> (n, 2) mm, the
    piece's coordinates); nothing when the design has no plans for both garments."""
    if not all(g in design.assembly for g in ("A", "B")):
        return []
    plan = plan or reconfiguration_plan(design)
    out: List[Item] = []
    for conn in plan.on_panel(panel.id):
        for k, half in enumerate(conn.halves):
            if half.panel == panel.id:
                out += half_items(conn, k, lines_mm[conn.garment])
    return out
