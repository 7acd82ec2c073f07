"""Page grid maths for a tiled print: which part of the layout each page shows, which
pages have ink, how pages are numbered, and where neighbouring pages join.

All lengths are layout millimetres. Pages overlap by ``overlap`` (the glue strip): page
(r, c) shows x in [c*sx, c*sx + pw] and y in [top - r*sy - ph, top - r*sy], with
sx = pw - overlap, sy = ph - overlap; rows count down from the top of the layout.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import List, Optional, Tuple

from shapely.geometry import box


@dataclass
class Tile:
    row: int
    col: int
    x0: float
    y0: float
    x1: float
    y1: float
    number: Optional[int] = None  # 1..M among printed pages; None: empty, not printed

    @property
    def printed(self) -> bool:
        return self.number is not None


@dataclass
class Join:
    """Where two printed pages meet: ``kind`` "v" (side by side, a vertical join at x =
    ``at``) or "h" (one above the other, a horizontal join at y = ``at``); the strip of
    width overlap beyond ``at`` (right of / below) lies on both pages."""

    number: int
    kind: str
    first: Tile  # left or upper page: it carries the glue strip
    second: Tile  # right or lower page: trimmed along ``at`` and laid over the strip
    at: float
    mid: float  # the join's middle along its length


@dataclass
class TileGrid:
    rows: int
    cols: int
    tiles: List[Tile]
    page_w: float
    page_h: float
    overlap: float
    joins: List[Join] = field(default_factory=list)

    def tile(self, r: int, c: int) -> Tile:
        return self.tiles[r * self.cols + c]

    @property
    def printed(self) -> List[Tile]:
        return [t for t in self.tiles if t.printed]

    def core(self, t: Tile):
        """The part of the layout page ``t`` alone is responsible for (shapely box)."""
        sx, sy = self.page_w - self.overlap, self.page_h - self.overlap
        x1 = t.x1 if t.col == self.cols - 1 else t.x0 + sx
        y0 = t.y0 if t.row == self.rows - 1 else t.y1 - sy
        return box(t.x0, y0, x1, t.y1)


def tile_grid(width: float, height: float, page_w: float, page_h: float, overlap: float, ink=None) -> TileGrid:
    """Pages of ``page_w`` x ``page_h`` (layout mm) covering a ``width`` x ``height`` layout.

    ``ink`` (shapely geometry) decides which pages are printed: a page is printed when ink
    lies in its core (its own region, not the strip its right/lower neighbour prints).
    """
    sx, sy = page_w - overlap, page_h - overlap
    cols = max(1, math.ceil((width - overlap) / sx - 1e-9))
    rows = max(1, math.ceil((height - overlap) / sy - 1e-9))
    # centre the layout on the grid so the slack is shared by both edges
    ox = (cols * sx + overlap - width) / 2
    top = height + (rows * sy + overlap - height) / 2
    tiles = [Tile(r, c, c * sx - ox, top - r * sy - page_h, c * sx - ox + page_w, top - r * sy)
             for r in range(rows) for c in range(cols)]
    grid = TileGrid(rows, cols, tiles, page_w, page_h, overlap)
    n = 0
    for t in tiles:
        if ink is None or grid.core(t).intersection(ink).area > 0.5:
            n += 1
            t.number = n
    number = 0
    for t in tiles:
        if not t.printed:
            continue
        right = grid.tile(t.row, t.col + 1) if t.col + 1 < cols else None
        below = grid.tile(t.row + 1, t.col) if t.row + 1 < rows else None
        if right is not None and right.printed:
            number += 1
            grid.joins.append(Join(number, "v", t, right, right.x0, (t.y0 + t.y1) / 2))
        if below is not None and below.printed:
            number += 1
            grid.joins.append(Join(number, "h", t, below, below.y1, (t.x0 + t.x1) / 2))
    return grid


def joins_of(grid: TileGrid, t: Tile) -> List[Tuple[Join, str]]:
    """The joins on page ``t`` with the page's side they lie on: left/right/top/bottom."""
    out = []
    for j in grid.joins:
        if j.first is t:
            out.append((j, "right" if j.kind == "v" else "bottom"))
        elif j.second is t:
            out.append((j, "left" if j.kind == "v" else "top"))
    return out
