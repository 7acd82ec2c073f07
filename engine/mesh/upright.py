"""Which way is up in a garment file, and turning a Z-up (or X-up) file to the method's y up.

The method takes y as the garment's vertical: flattenings put it on v, and a panel's
straight grain follows it (engine.panels.place). Blender, 3ds Max and most CAD tools
export Z-up, so such a file, read as it is, gets every grain line across the fabric and
is compared with a y-up garment lying on its back, with no error anywhere.

The garment tells its own vertical by its openings. A hem, a waistband, a cuff or a
trouser leg is the end of a tube: a flat loop the surface leaves at right angles, lying
across the vertical (a sleeve's cuff lies across the arm, which a T-pose holds sideways,
so the hem and waist outvote it). A hole in a wall (an armhole, a neckline cut in a
front) or the outline of a flat piece lies in the surface instead and is not counted.
Only garments with at least two tube-end openings on the same axis decide anything; a
scarf or a single front panel (one outline) stays as it is.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Optional

import numpy as np

from ..errors import GarmentError
from . import topology

UP_CHOICES = ("auto", "y", "z", "x")
# file axis -> rotation (3, 3) taking it to +y, right-handed, keeping the other axes'
# roles: Z-up files face -y (Blender's front view), which becomes the method's +z front.
TURN_TO_Y_UP = {
    "y": np.eye(3),
    "z": np.array([[1.0, 0.0, 0.0], [0.0, 0.0, 1.0], [0.0, -1.0, 0.0]]),  # (x, y, z) -> (x, z, -y)
    "x": np.array([[0.0, -1.0, 0.0], [1.0, 0.0, 0.0], [0.0, 0.0, 1.0]]),  # (x, y, z) -> (-y, x, z)
}
# A loop is a tube end when it is flat (thickness across its plane under this share of
# its width) and the faces along it stand at more than 60 degrees to its plane (the mean
# |cos| between their normals and its normal below this).
FLAT_LOOP = 0.35
ACROSS_SURFACE = 0.5
# An axis other than y wins when it has this share of the openings' length (weighted by
# cos^2 of their tilt) and this many times y's share, from two openings or more.
WIN_SHARE = 0.5
WIN_OVER_Y = 2.5
MIN_OPENINGS = 2


@dataclass
class UpGuess:
    """axis: the file's up axis ("y", "z" or "x"); shares: (3,) share of the openings'
    weight across x, y, z; openings: tube-end loops counted."""

    axis: str
    shares: np.ndarray
    openings: int


def guess_up(vertices: np.ndarray, faces: np.ndarray) -> UpGuess:
    """The up axis of a garment from its openings (module docstring); "y" unless another
    axis clearly wins. vertices: (n, 3) float; faces: (m, 3) int64."""
    v = np.asarray(vertices, dtype=np.float64)
    f = np.asarray(faces, dtype=np.int64).reshape(-1, 3)
    weight = np.zeros(3)
    per_axis = np.zeros(3, dtype=np.int64)
    loops = topology.boundary_loops(f) if len(f) else []
    if not loops:
        return UpGuess("y", weight, 0)
    p = v[f]
    normals = np.cross(p[:, 1] - p[:, 0], p[:, 2] - p[:, 0])
    areas = np.linalg.norm(normals, axis=1)
    normals = normals / np.maximum(areas, 1e-300)[:, None]
    on_boundary = np.zeros(len(v), dtype=bool)
    for lp in loops:
        on_boundary[lp] = True
    touching = np.nonzero(on_boundary[f].any(axis=1))[0]  # the faces along any opening
    for lp in loops:
        pts = v[lp]
        if len(pts) < 3:
            continue
        _, s, vh = np.linalg.svd(pts - pts.mean(axis=0), full_matrices=False)
        if s[0] <= 0 or s[2] > FLAT_LOOP * s[0]:
            continue
        n = vh[2]
        here = np.zeros(len(v), dtype=bool)
        here[lp] = True
        along = touching[here[f[touching]].any(axis=1)]
        w = areas[along]
        if w.sum() <= 0 or float((np.abs(normals[along] @ n) * w).sum() / w.sum()) > ACROSS_SURFACE:
            continue
        weight += topology.loop_length(v, lp) * n * n
        per_axis[int(np.argmax(np.abs(n)))] += 1
    total = weight.sum()
    shares = weight / total if total > 0 else weight
    best = int(np.argmax(shares))
    if (best != 1 and per_axis.sum() >= MIN_OPENINGS and per_axis[best] >= 1 and shares[best] >= WIN_SHARE
            and shares[best] >= WIN_OVER_Y * shares[1]):
        return UpGuess("xyz"[best], shares, int(per_axis.sum()))
    return UpGuess("y", shares, int(per_axis.sum()))


def choose_up(up: str, source: str = "the garment") -> str:
    """The normalised ``up`` argument; GarmentError for an unknown one."""
    name = (up or "auto").strip().lower()
    if name not in UP_CHOICES:
        raise GarmentError(f"{source}: unknown up axis '{up}'. Use one of {', '.join(UP_CHOICES)}.")
    return name


def turned_upright(vertices: np.ndarray, axis: str) -> np.ndarray:
    """(n, 3) vertices turned so that file axis ``axis`` is +y."""
    return np.asarray(vertices, dtype=np.float64) @ TURN_TO_Y_UP[axis].T


def up_warning(guess: Optional[UpGuess]) -> str:
    """The report's warning for a file turned upright by the guess ("" when not turned)."""
    if guess is None or guess.axis == "y":
        return ""
    return (f"the garment stands along {guess.axis} (its {guess.openings} openings such as the hem and waist lie "
            f"across {guess.axis}), as Z-up programs (Blender, 3ds Max, CAD) export; it was turned so that "
            f"+{guess.axis} is up, the method's y. If it was upright already, give the up axis (--up y).")
