"""What the views show, computed from a Design with plain numpy (no Qt, no VTK),
so it can be tested on its own.

"Rows" are the matches the designer reviews: the current solution plus any decided
pair that is not in it (a rejected pair, for instance). A row's index is its key in the
views (what a click picks); its ``color`` is the pair's colour everywhere (both viewports,
the table, the panel canvas), kept by :func:`with_stable_colors` across re-solves.
"""

from __future__ import annotations

from dataclasses import dataclass, replace
from typing import Dict, List, Optional, Tuple

import numpy as np

from engine import pipeline
from engine import edits
from engine.model import PROPOSED, REJECTED, Design

from . import colors

INPUT, PATCHES, SEGMENTS, RECONSTRUCTION = "input", "patches", "segments", "reconstruction"
MODES = (INPUT, PATCHES, SEGMENTS, RECONSTRUCTION)
MODE_TITLES = {INPUT: "Input garment", PATCHES: "Patches", SEGMENTS: "Matched segments",
               RECONSTRUCTION: "Reconstruction"}


@dataclass(frozen=True)
class Row:
    a: int
    b: int
    distance: float
    status: str
    in_solution: bool
    color: int = -1  # colour id (colors.categorical); -1: the row's index


def color_id(row: Row, index: int) -> int:
    return row.color if row.color >= 0 else index


def with_stable_colors(table: List[Row], known: Dict[tuple, int]) -> List[Row]:
    """The rows with a colour each: a pair (a, b) seen before keeps its colour, a new pair
    gets the smallest colour no other row has. ``known`` (pair -> colour) is updated; it
    keeps pairs that left the table, so undoing a re-solve brings their colours back.
    Why: after every Find matches the designer must still recognise the regions they
    already looked at; colours by row order changed whenever the order did."""
    chosen: Dict[int, int] = {}
    used = set()
    for i, r in enumerate(table):
        c = known.get((r.a, r.b))
        if c is not None and c not in used:  # two rows never share a colour
            chosen[i] = c
            used.add(c)
    free = (c for c in range(len(table) + len(used) + 1) if c not in used)
    for i in range(len(table)):
        if i not in chosen:
            chosen[i] = next(free)
    out = [replace(r, color=chosen[i]) for i, r in enumerate(table)]
    known.update({(r.a, r.b): r.color for r in out})
    return out


def color_ids(table: List[Row], keys: np.ndarray) -> np.ndarray:
    """Per-face colour ids for per-face row keys (-1 stays -1)."""
    keys = np.asarray(keys, dtype=np.int64)
    lookup = np.array([color_id(r, i) for i, r in enumerate(table)] + [-1], dtype=np.int64)
    return lookup[np.where((keys >= 0) & (keys < len(table)), keys, len(table))]


def by_color(table: List[Row]) -> List[Row]:
    """The rows placed at their colour ids (unused ids hold rows of no pair), for views
    that colour a row by its index (the panel canvas)."""
    if not table:
        return []
    slots = [Row(-1, -1, float("nan"), PROPOSED, False)] * (max(color_id(r, i) for i, r in enumerate(table)) + 1)
    for i, r in enumerate(table):
        slots[color_id(r, i)] = r
    return slots


def rows(design: Optional[Design]) -> List[Row]:
    if design is None:
        return []
    decided = {(d.a, d.b): d.status for d in design.decisions}
    out, seen = [], set()
    for m in design.matches:
        key = (m.a, m.b)
        if key in seen:
            continue
        seen.add(key)
        out.append(Row(m.a, m.b, float(m.distance), decided.get(key, m.status), True))
    for d in design.decisions:
        key = (d.a, d.b)
        if key not in seen and d.status != PROPOSED:
            seen.add(key)
            out.append(Row(d.a, d.b, float(d.distance), d.status, False))
    return out


def garment(design: Design, side: str):
    """The garment as its layout cuts it (smooth seams), else as loaded."""
    return design.cut_garment(side)


def segments(design: Design, side: str):
    return design.segments_a if side == "A" else design.segments_b


def layout(design: Design, side: str):
    return design.layout_a if side == "A" else design.layout_b


def segment_faces(design: Design, side: str, seg_id: int) -> np.ndarray:
    segs = segments(design, side)
    if not (0 <= seg_id < len(segs)):
        return np.zeros(0, dtype=np.int64)
    return np.asarray(segs[seg_id].flattening.faces, dtype=np.int64)


def face_rows(design: Design, side: str, table: List[Row]) -> np.ndarray:
    """(m,) int64: the row (match) each garment face belongs to, -1 for none.
    Rejected pairs claim no faces: they are not part of any garment."""
    keys = np.full(garment(design, side).n_faces, -1, dtype=np.int64)
    for i, row in enumerate(table):
        if row.status == REJECTED or not row.in_solution and row.status == PROPOSED:
            continue
        faces = segment_faces(design, side, row.a if side == "A" else row.b)
        faces = faces[(faces >= 0) & (faces < len(keys))]
        keys[faces] = i
    return keys


def panel_rows(design: Design, table: List[Row]) -> np.ndarray:
    """(n_panels,) the row of each panel (its two segments), -1 when none."""
    index = {(r.a, r.b): i for i, r in enumerate(table)}
    return np.array([index.get((p.seg_a, p.seg_b), -1) for p in design.panels], dtype=np.int64)


def reconstruction(design: Design, side: str, cache: Optional[dict] = None, full_excess: bool = False):
    """The garment ``side`` rebuilt from the panels: as worn (each panel clipped to its
    region, the excess folded in) or, ``full_excess``, whole panels (as E_rec measures
    them). Errors are the engine's: the caller shows them."""
    if not design.panels:
        raise LookupError("no reconstruction: fit the panels first")
    key = (id(design), side, bool(full_excess))
    rec = cache.get(key) if cache is not None else None
    if rec is None:
        rec = pipeline.reconstruct(design, side, fold_excess=not full_excess)
        if cache is not None:
            cache[key] = rec
    if hasattr(rec, "face_panel"):
        return np.asarray(rec.vertices), np.asarray(rec.faces), np.asarray(rec.face_panel, dtype=np.int64)
    vertices, faces, face_panel = rec
    return np.asarray(vertices), np.asarray(faces), np.asarray(face_panel, dtype=np.int64)


def reconstruction_extras(design: Design, side: str, cache: Optional[dict] = None, full_excess: bool = False):
    """(ghost vertices, ghost faces, ghost rgb (gaps in red), [(panel label, point)]) for
    the reconstruction view of garment ``side``."""
    from . import reconstruction_view as rv

    vertices, faces, face_panel = reconstruction(design, side, cache, full_excess)
    g = garment(design, side)
    reach = 1.5 * max(float(design.settings.seam_allowance), 0.01)
    worn = reconstruction(design, side, cache, False)[0] if full_excess else vertices
    surface = full_surface(g)
    if surface is not None and surface.available:  # the ghost is the file's garment, as E_rec measures it
        g = surface.garment
    gaps = rv.gap_faces(g.vertices, g.faces, worn, reach)
    labels = rv.panel_labels(vertices, faces, face_panel, {p.id: p.label for p in design.panels})
    return g.vertices, g.faces, rv.ghost_rgb(gaps), labels


def mesh_for(design: Design, side: str, mode: str, table: List[Row], cache: Optional[dict] = None,
             full_excess: bool = False) -> Tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """(vertices, faces, face_rgb uint8, face_keys) for one viewport in one mode.

    face_keys is the row index of each face whatever the mode, so a click selects a
    match even while patches are shown. ``cache`` keeps reconstructions, keyed by
    (id(design), side, full_excess), since rebuilding one takes a while. The
    reconstruction is the garment as worn unless ``full_excess``; its vertices are
    lifted off the garment (reconstruction_view.layered) so nothing flickers.
    """
    from . import reconstruction_view as rv

    g = garment(design, side)
    if mode == RECONSTRUCTION:
        vertices, faces, face_panel = reconstruction(design, side, cache, full_excess)
        by_panel = panel_rows(design, table)
        ids = {p.id: i for i, p in enumerate(design.panels)}
        index = np.array([ids.get(int(p), -1) for p in face_panel], dtype=np.int64)
        keys = np.full(len(face_panel), -1, dtype=np.int64)
        keys[index >= 0] = by_panel[index[index >= 0]]
        lkey = (id(design), side, bool(full_excess), "lifted")
        lifted = cache.get(lkey) if cache is not None else None
        if lifted is None:  # one array per design: the window recolours it instead of rebuilding
            lifted = rv.layered(vertices, faces, face_panel, full_excess)
            if cache is not None:
                cache[lkey] = lifted
        return lifted, faces, colors.categorical_array(color_ids(table, keys)), keys
    keys = face_rows(design, side, table)
    if mode == PATCHES and layout(design, side) is not None:
        rgb = colors.categorical_array(layout(design, side).face_patch)
    elif mode == SEGMENTS:
        rgb = colors.categorical_array(color_ids(table, keys))
    else:
        rgb = input_mesh(g)[2]
    return g.vertices, g.faces, rgb, keys


def full_surface(g):
    """The full mesh behind a garment worked on as a remeshed copy (engine.mesh.full), or
    None when the garment is its file's own mesh."""
    from engine.mesh.full import full_surface as engine_full_surface

    return engine_full_surface(g) if getattr(g, "source_faces", 0) else None


def on_full_mesh(g, vertices: np.ndarray, faces: np.ndarray, rgb: np.ndarray, keys: np.ndarray):
    """The view of garment ``g``'s working copy (faces (m, 3), rgb (m, 3), keys (m,)) carried
    back to the file's full mesh when ``g`` was remeshed and its file can be read again:
    (vertices (N, 3), faces (N', 3), rgb (N', 3), keys (N',), face_map (N',) the working
    face of each full face). Otherwise the same arrays and face_map None."""
    if not getattr(g, "source_faces", 0) or len(faces) != g.n_faces or len(vertices) != len(g.vertices):
        return vertices, faces, rgb, keys, None
    # mapped onto the working copy as drawn (the layout's cut slides its seams), so the full
    # mesh's patch borders follow the smoothed seams the working copy shows
    surface = full_surface(replace(g, vertices=np.asarray(vertices, dtype=float)))
    if surface is None or not surface.available:
        return vertices, faces, rgb, keys, None
    t = surface.transfer
    return surface.garment.vertices, surface.garment.faces, t.labels(rgb), t.labels(keys), t.working_face


def input_mesh(g) -> Tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """A garment on its own (no design yet): plain fabric colour, no keys."""
    rgb = np.empty((g.n_faces, 3), dtype=np.uint8)
    rgb[:] = (np.array(colors.FABRIC) * 255).astype(np.uint8)
    return g.vertices, g.faces, rgb, np.full(g.n_faces, -1, dtype=np.int64)


def available_modes(design: Optional[Design]) -> List[str]:
    if design is None:
        return [INPUT]
    out = [INPUT]
    if design.layout_a is not None and design.layout_b is not None:
        out.append(PATCHES)
    if design.matches or design.decisions:
        out.append(SEGMENTS)
    if design.panels:
        out.append(RECONSTRUCTION)
    return out


def with_decision(design: Design, a: int, b: int, status: str) -> Design:
    """The design with the decision on (a, b) recorded (the engine validates it)."""
    return edits.set_decision(design, a, b, status)
