"""Drawing primitives shared by every output format, in millimetres, y up.

A scene is a flat list of :class:`Line`, :class:`Fill` and :class:`Text`; each carries a
``role`` that :data:`STYLES` turns into colour, width, dash and DXF layer, so the PDF,
SVG and DXF writers draw the same thing the same way.
"""

from __future__ import annotations

from dataclasses import dataclass, replace
from typing import List, Optional, Tuple, Union

import numpy as np

RGB = Tuple[float, float, float]

COLOUR_A: RGB = (0.0, 0.35, 0.80)  # garment A: blue
COLOUR_B: RGB = (0.85, 0.33, 0.0)  # garment B: orange; blue/orange stays apart for colour-blind readers


@dataclass(frozen=True)
class Style:
    colour: RGB
    width_mm: float
    dash_mm: Optional[Tuple[float, float]] = None  # (on, off)
    layer: str = "8"  # AAMA / ASTM D6673 layer


STYLES = {
    "cut": Style((0, 0, 0), 0.5, None, "1"),
    "sew": Style((0.35, 0.35, 0.35), 0.25, (3.0, 1.5), "14"),
    # each garment's own sewing line: dashed blue for A, dotted orange for B, so the two
    # read apart on a black-and-white print too
    "sew_A": Style(COLOUR_A, 0.35, (4.0, 1.5), "14"),
    "sew_B": Style(COLOUR_B, 0.35, (0.8, 1.2), "14"),
    "notch_A": Style(COLOUR_A, 0.45, None, "4"),
    "notch_B": Style(COLOUR_B, 0.45, None, "4"),
    "notch_AB": Style((0, 0, 0), 0.45, None, "4"),  # one passmark both garments use
    # a notch's tick across its garment's sewing line (an internal line, not a cut)
    "tick_A": Style(COLOUR_A, 0.35, None, "8"),
    "tick_B": Style(COLOUR_B, 0.35, None, "8"),
    # connectors (engine/export/connector_marks.py): internal lines, AAMA layer 8, named
    # by a text beside them; the zipper's tape edge long-dashed, stops and snaps solid
    "zip_A": Style(COLOUR_A, 0.45, (6.0, 2.0), "8"),
    "zip_B": Style(COLOUR_B, 0.45, (6.0, 2.0), "8"),
    "stop_A": Style(COLOUR_A, 0.6, None, "8"),
    "stop_B": Style(COLOUR_B, 0.6, None, "8"),
    "snap_A": Style(COLOUR_A, 0.35, None, "8"),
    "snap_B": Style(COLOUR_B, 0.35, None, "8"),
    "conn_A": Style(COLOUR_A, 0.0, None, "8"),
    "conn_B": Style(COLOUR_B, 0.0, None, "8"),
    "grain": Style((0, 0, 0), 0.35, None, "7"),
    "text": Style((0, 0, 0), 0.0, None, "15"),
    "text_A": Style(COLOUR_A, 0.0, None, "15"),
    "text_B": Style(COLOUR_B, 0.0, None, "15"),
    "edge": Style((0.45, 0.45, 0.45), 0.0, None, "15"),
    # page furniture, never part of a piece
    "test": Style((0, 0, 0), 0.3, None, "8"),
    "trim": Style((0.45, 0.45, 0.45), 0.3, (2.0, 2.0), "8"),
    "glue": Style((0.90, 0.90, 0.90), 0.0, None, "8"),
    "mark": Style((0, 0, 0), 0.2, None, "8"),
    "grid": Style((0.55, 0.55, 0.55), 0.3, (2.0, 1.5), "8"),
    "fabric": Style((0.2, 0.2, 0.2), 0.4, None, "8"),
    "flag": Style((0.8, 0.0, 0.0), 0.0, None, "15"),
}


@dataclass
class Line:
    """A polyline; points (n, 2) mm."""

    points: np.ndarray
    role: str
    closed: bool = False


@dataclass
class Fill:
    """A filled polygon (arrow heads, alignment triangles); points (n, 2) mm."""

    points: np.ndarray
    role: str


@dataclass
class Text:
    """One line of text; ``pos`` is the baseline anchor, ``anchor`` start|middle|end."""

    pos: Tuple[float, float]
    text: str
    size_mm: float
    role: str = "text"
    anchor: str = "middle"
    bold: bool = False


Item = Union[Line, Fill, Text]


def transform(items: List[Item], matrix: np.ndarray) -> List[Item]:
    """Apply a (3, 3) affine map (rotation by 180 deg, mirror, translation) to every item.

    Text keeps its upright orientation; only its anchor point moves, so labels stay
    readable on a piece turned over or upside down.
    """
    a, t = matrix[:2, :2], matrix[:2, 2]
    out: List[Item] = []
    for it in items:
        if isinstance(it, Text):
            p = a @ np.asarray(it.pos, float) + t
            out.append(replace(it, pos=(float(p[0]), float(p[1]))))
        else:
            out.append(replace(it, points=np.asarray(it.points, float) @ a.T + t))
    return out


def translation(dx: float, dy: float) -> np.ndarray:
    return np.array([[1.0, 0, dx], [0, 1.0, dy], [0, 0, 1.0]])


def bounds(items: List[Item]) -> Tuple[float, float, float, float]:
    """(xmin, ymin, xmax, ymax) of the lines and fills (text is placed inside them)."""
    pts = [np.asarray(i.points) for i in items if not isinstance(i, Text)]
    if not pts:
        return (0.0, 0.0, 0.0, 0.0)
    p = np.vstack(pts)
    return (float(p[:, 0].min()), float(p[:, 1].min()), float(p[:, 0].max()), float(p[:, 1].max()))


def text_width_mm(text: str, size_mm: float) -> float:
    """Helvetica width estimate (0.55 em per character) for laying text out."""
    return 0.55 * size_mm * len(text)

