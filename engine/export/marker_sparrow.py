"""The marker nested by sparrow (the ``spyrrow`` package): an irregular strip-packing
heuristic that lays the cut-line pieces far tighter than bottom-left fill, given time.

sparrow packs into a strip of fixed *height* and minimises its *width*; our fabric is a
strip of fixed width W (x) used along its length (y). The pieces are handed over turned
by -90 degrees (a rotation, never a reflection, so nothing gets mirrored by the change of
frame): sparrow's X is our y, its Y is across the fabric. Allowed turns are 0 and 180
degrees only, so grainlines (+y on every piece) stay parallel to the selvage.

sparrow keeps ``min_items_separation`` between pieces *and* from the strip's edges, so the
strip is W + 2 gap high and the result is moved back by the gap: pieces may touch the
selvage and the cut end, as in bottom-left fill. sparrow cannot mirror a piece; mirroring
is a permission (a fabric without a face side), never a need, so every piece is laid face
up here and the caller keeps bottom-left fill's result (which may mirror) when shorter.

The solver runs in native code for its whole time budget. It releases the GIL, so it runs
in a worker thread while this thread reports progress (elapsed time, and the best length
sparrow has reported so far) and watches the cancel flag. sparrow has no way to be stopped:
on cancel we stop waiting and raise at once, and the abandoned solver finishes its budget
in its thread, using CPU until then, its result discarded (and a program exiting
meanwhile waits for it).
"""

from __future__ import annotations

import threading
import time
from typing import Dict, List, Optional, Tuple

import numpy as np
from shapely import STRtree
from shapely.geometry import Polygon

from ..progress import CancelFlag, ProgressFn, check, no_progress
from .layout import PlacedPiece
from .pieces import PieceDrawing

POLL_S = 0.2  # how often progress and cancel are looked at while sparrow works
TOLERANCE_MM = 0.1  # sparrow computes in f32: 0.1 mm is far below what shears can cut


class SparrowFailed(RuntimeError):
    """sparrow raised, panicked, never returned, or returned a marker that fails the check."""


def to_sparrow_frame(points: np.ndarray) -> np.ndarray:
    """(n, 2) mm fabric frame -> (n, 2) sparrow frame: turned by -90 degrees, (x, y) -> (y, -x)."""
    return np.column_stack([points[:, 1], -points[:, 0]])


def from_sparrow_frame(points: np.ndarray, width: float, gap: float) -> np.ndarray:
    """(n, 2) sparrow strip (X along, Y across [0, W + 2 gap]) -> (n, 2) mm fabric frame:
    turned back by +90 degrees, (X, Y) -> (W + gap - Y, X - gap)."""
    return np.column_stack([width + gap - points[:, 1], points[:, 0] - gap])


def _rotate(points: np.ndarray, degrees: float) -> np.ndarray:
    """(n, 2) turned about the origin by ``degrees`` counter-clockwise, (n, 2)."""
    a = np.radians(degrees)
    r = np.array([[np.cos(a), -np.sin(a)], [np.sin(a), np.cos(a)]])
    return points @ r.T


def _turned_180(degrees: float) -> bool:
    """True for +-180, False for 0 (within 1e-3 degrees); anything else is refused."""
    d = float(degrees) % 360.0
    if min(d, 360.0 - d) < 1e-3:
        return False
    if abs(d - 180.0) < 1e-3:
        return True
    raise SparrowFailed(f"sparrow turned a piece by {degrees:g} degrees (only 0 and 180 keep the grain)")


def _ring(points: np.ndarray) -> List[Tuple[float, float]]:
    """(n, 2) -> sparrow's outline: repeated points dropped (sparrow panics on a
    duplicate vertex), the ring left open (sparrow closes it)."""
    keep = np.linalg.norm(points - np.roll(points, 1, axis=0), axis=1) > 1e-6
    return [(float(x), float(y)) for x, y in points[keep]]


def _instance(drawings: List[PieceDrawing], width: float, gap: float):
    import spyrrow

    items = [spyrrow.Item(str(i), _ring(to_sparrow_frame(d.cut)), demand=1,
                          allowed_orientations=[0.0, 180.0])
             for i, d in enumerate(drawings)]
    return spyrrow.StripPackingInstance("marker", strip_height=float(width + 2 * gap), items=items)


def _placed(drawings: List[PieceDrawing], solution, width: float, gap: float) -> List[PlacedPiece]:
    """sparrow's placements as PlacedPiece (lower-left of the piece's box, turn), in the
    fabric frame. Each is checked against sparrow's own transform of the piece, so a
    mistake in the change of frame cannot slip through as a valid-looking marker."""
    out: Dict[int, PlacedPiece] = {}
    for item in solution.placed_items:
        i = int(item.id)
        if i in out:
            raise SparrowFailed(f"sparrow placed piece {drawings[i].label} twice")
        d = drawings[i]
        pts = _rotate(to_sparrow_frame(d.cut), item.rotation) + np.asarray(item.translation, float)
        fabric = from_sparrow_frame(pts, width, gap)
        x, y = fabric.min(axis=0)
        pp = PlacedPiece(d, float(x), float(y), _turned_180(item.rotation), False)
        if np.abs(pp.cut_polygon() - fabric).max() > TOLERANCE_MM:
            raise SparrowFailed(f"piece {d.label}: sparrow's placement does not map onto a 0/180 degree turn")
        out[i] = pp
    if len(out) != len(drawings):
        raise SparrowFailed(f"sparrow placed {len(out)} of {len(drawings)} pieces")
    return [out[i] for i in range(len(drawings))]


def _close_pairs(polys: List[Polygon], gap: float) -> List[Tuple[int, int, float]]:
    """(i, j, distance) for every pair of pieces closer than ``gap`` - TOLERANCE_MM."""
    tree = STRtree(polys)
    out = []
    for i, p in enumerate(polys):
        for j in tree.query(p, predicate="dwithin", distance=max(gap - TOLERANCE_MM, 0.0)):
            j = int(j)
            if j > i:
                dist = float(p.distance(polys[j]))
                if dist < gap - TOLERANCE_MM:
                    out.append((i, j, dist))
    return out


def marker_problems(pieces: List[PlacedPiece], width: float, gap: float, length: float) -> List[str]:
    """What is wrong with a marker, checked exactly with shapely: every piece inside the
    strip [0, width] x [0, length], no two pieces closer than ``gap`` (less the
    tolerance). Empty when it can be cut. (Turns are 0/180 by PlacedPiece's making.)"""
    problems = []
    polys = [Polygon(p.cut_polygon()) for p in pieces]
    for p, poly in zip(pieces, polys):
        x0, y0, x1, y1 = poly.bounds
        if x0 < -TOLERANCE_MM or x1 > width + TOLERANCE_MM or y0 < -TOLERANCE_MM or y1 > length + TOLERANCE_MM:
            problems.append(f"piece {p.drawing.label} lies outside the fabric "
                            f"(x {x0:.1f}..{x1:.1f} of {width:.0f} mm, y {y0:.1f}..{y1:.1f} of {length:.1f} mm)")
    for i, j, dist in _close_pairs(polys, gap):
        problems.append(f"pieces {pieces[i].drawing.label} and {pieces[j].drawing.label} are {dist:.2f} mm apart "
                        f"(gap {gap:g} mm)")
    return problems


def _solve_in_thread(instance, config, queue) -> Tuple[threading.Thread, dict]:
    """Start ``instance.solve`` in a thread; the dict gets 'solution' or 'error'.

    Not a daemon: a daemon thread still inside sparrow when the interpreter exits is
    unwound through Rust frames and the process aborts ("FATAL: exception not
    rethrown"). So a program that exits right after a cancel waits for the abandoned
    solver to finish its budget."""
    box: dict = {}

    def run() -> None:
        try:
            box["solution"] = instance.solve(config, progress=queue)
        except BaseException as exc:  # noqa: BLE001 - a Rust panic is a BaseException (pyo3 PanicException)
            box["error"] = exc

    t = threading.Thread(target=run, name="sparrow", daemon=False)
    t.start()
    return t, box


def _wait(thread: threading.Thread, queue, seconds: int, gap: float, progress: ProgressFn,
          cancel: Optional[CancelFlag]) -> None:
    """Poll until the solver thread ends: progress by elapsed time over the budget (the
    solver stops at its budget, or earlier when it stops improving), with the shortest
    feasible length reported so far; raise Cancelled on cancel (the solver runs on)."""
    import spyrrow

    feasible = (spyrrow.ReportType.ExplFeas, spyrrow.ReportType.CmprFeas, spyrrow.ReportType.Final)
    t0 = time.monotonic()
    best = None
    deadline = 2 * seconds + 10.0  # sparrow overruns its budget a little; never hang on it
    while thread.is_alive():
        thread.join(POLL_S)
        check(cancel)
        for report, sol in queue.drain():
            if report in feasible:  # infeasible reports are squeezed strips sparrow could not fill
                best = sol.width - 2 * gap if best is None else min(best, sol.width - 2 * gap)
        elapsed = time.monotonic() - t0
        if elapsed > deadline:
            raise SparrowFailed(f"sparrow did not return within {deadline:.0f} s")
        so_far = "" if best is None else f", {best / 10:.1f} cm so far"
        progress(min(elapsed / seconds, 0.99), f"nesting the marker ({elapsed:.0f} of {seconds} s{so_far})")


def nest_sparrow(drawings: List[PieceDrawing], width: float, gap: float, seconds: float, seed: Optional[int] = 0,
                 workers: Optional[int] = None, progress: Optional[ProgressFn] = None,
                 cancel: Optional[CancelFlag] = None):
    """The marker nested by sparrow in about ``seconds`` (whole seconds, at least 1).

    drawings: pieces with ``cut`` (n, 2) mm, grainline +y; width: fabric width mm; gap: mm
    kept between pieces. seed: sparrow's random seed (the same seed and budget give
    the same marker on an unloaded machine; the search is time-bound, so not always).
    workers: sparrow's collision threads (None: every core). Returns a checked
    :class:`marker.Marker`; raises :class:`SparrowFailed` when sparrow fails or its result
    does not pass :func:`marker_problems`, Cancelled when cancelled.
    """
    import spyrrow

    from .marker import Marker

    report = progress or no_progress
    budget = max(1, int(np.ceil(seconds)))
    instance = _instance(drawings, width, gap)
    separation = float(gap) if gap > 0 else None  # no gap: sparrow's default, pieces may touch
    config = spyrrow.StripPackingConfig(early_termination=True, min_items_separation=separation,
                                        total_computation_time=budget, num_workers=workers, seed=seed)
    queue = spyrrow.ProgressQueue()
    check(cancel)
    thread, box = _solve_in_thread(instance, config, queue)
    _wait(thread, queue, budget, gap, report, cancel)
    if "error" in box:  # a panic's text carries a backtrace: its first line says what
        first = (str(box["error"]).strip().splitlines() or [""])[0]
        raise SparrowFailed(f"sparrow failed ({type(box['error']).__name__}: {first})")
    pieces = _placed(drawings, box["solution"], width, gap)
    # sparrow may leave slack before the first piece: start the marker at the cut end
    y0 = min(p.y for p in pieces)
    for p in pieces:
        p.y -= y0
    length = max(p.y + p.drawing.size[1] for p in pieces)
    problems = marker_problems(pieces, width, gap, length)
    if problems:
        raise SparrowFailed("sparrow's marker fails the check: " + "; ".join(problems[:3]))
    report(1.0, f"nested the marker: {length / 10:.1f} cm")
    return Marker(pieces, width, length, gap)
