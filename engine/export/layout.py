"""Pieces arranged on a plane for printing: rows of pieces, grain vertical, never turned.

Shelf packing (tallest first, left to right, rows downward) keeps the layout readable for
a tailor matching pages; the marker (marker.py) is where fabric is packed tightly.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import List

import numpy as np
from shapely.geometry import Polygon

from .pieces import PieceDrawing
from .scene import Item, transform

GAP_MM = 15.0  # between cut lines on paper: room to cut around each piece


@dataclass
class PlacedPiece:
    """A piece at (x, y) mm (its lower-left), turned 180 degrees and/or mirrored in x."""

    drawing: PieceDrawing
    x: float
    y: float
    rotate180: bool = False
    mirror: bool = False

    def matrix(self) -> np.ndarray:
        """(3, 3): piece coordinates -> layout coordinates, keeping the piece's box at (x, y)."""
        w, h = self.drawing.size
        a = np.eye(2)
        shift = np.zeros(2)
        if self.mirror:
            a = np.array([[-1.0, 0], [0, 1.0]]) @ a
            shift += (w, 0)
        if self.rotate180:
            a = -a
            shift = -shift + (w, h)
        m = np.eye(3)
        m[:2, :2], m[:2, 2] = a, shift + (self.x, self.y)
        return m

    def cut_polygon(self) -> np.ndarray:
        """(n, 2) mm in layout coordinates."""
        m = self.matrix()
        return self.drawing.cut @ m[:2, :2].T + m[:2, 2]

    def items(self) -> List[Item]:
        return transform(self.drawing.items, self.matrix())


@dataclass
class Layout:
    pieces: List[PlacedPiece]
    width: float
    height: float

    def items(self) -> List[Item]:
        return [it for p in self.pieces for it in p.items()]

    def ink(self, pad: float = 4.0):
        """The area the pieces cover (cut lines grown by ``pad`` for notches), shapely."""
        from shapely.ops import unary_union

        return unary_union([Polygon(p.cut_polygon()).buffer(pad) for p in self.pieces])


def shelf_layout(drawings: List[PieceDrawing], row_width: float, gap: float = GAP_MM) -> Layout:
    """Rows no wider than ``row_width`` (a piece wider than that gets a row of its own),
    tallest pieces first; the layout's origin is its lower-left corner."""
    order = sorted(drawings, key=lambda d: (-d.size[1], -d.size[0], d.panel_id))
    rows: List[List[PieceDrawing]] = []
    for d in order:
        if rows and sum(p.size[0] for p in rows[-1]) + gap * len(rows[-1]) + d.size[0] <= row_width:
            rows[-1].append(d)
        else:
            rows.append([d])
    heights = [max(p.size[1] for p in r) for r in rows]
    total_h = sum(heights) + gap * (len(rows) - 1)
    placed: List[PlacedPiece] = []
    top = total_h
    width = 0.0
    for r, h in zip(rows, heights):
        x = 0.0
        for d in r:
            # top-aligned in its row, so a row reads like a line of text
            placed.append(PlacedPiece(d, x, top - d.size[1]))
            x += d.size[0] + gap
        width = max(width, x - gap)
        top -= h + gap
    return Layout(placed, width, total_h)
