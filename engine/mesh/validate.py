"""Checking a garment mesh: what the file holds, what is wrong with it, and whether the
method can use it. :func:`inspect_mesh` never raises for a readable file; it lists
blocking ``problems`` and non-blocking ``warnings`` in a :class:`MeshReport`."""

from __future__ import annotations

import json
from dataclasses import asdict, dataclass, field
from pathlib import Path
from typing import Dict, List, Optional

import numpy as np

from ..errors import GarmentError
from . import topology
from .orient import orient_faces
from .quality import NEEDLE_ANGLE_DEG, triangle_quality
from .read import RawMesh, clean_faces, read_mesh, weld_vertices
from .units import UNIT_SCALES, choose_units
from .upright import choose_up, guess_up, turned_upright, up_warning

NEEDLE_WARN_SHARE = 0.05
# The method cuts a garment into patches of at least MIN_FACES_PER_PATCH faces
# (engine.layout.layout) and needs about ten of them before two garments can share
# panels; below that nothing downstream can work, so the mesh is refused here.
MIN_FACES_PER_PATCH = 20
MIN_PATCHES = 10
MIN_FACES = MIN_FACES_PER_PATCH * MIN_PATCHES
FEW_FACES = 500
MANY_FACES = 300_000
# A closed surface thinner than this share of its size is cloth exported with thickness,
# not a body: 2 cm on a 2 m dress; a sphere is a third of its size thick.
THIN_SHELL = 0.01
# A file whose own pieces have this many faces or fewer on average is a triangle soup
# (unwelded), not a garment cut into panels: a panel has hundreds of faces.
UNWELDED_FACES_PER_PIECE = 4
# How the user gets a repair, from any front end: design and the app repair a mesh whose
# only problems repair fixes when they open it (engine.mesh.load, repair="auto").
REPAIR_HINT = "repair (done when the garment is opened for a design; 'reconfig inspect --repair' shows its result)"
# The method's working resolution: a garment with more faces (a CAD export) is worked on as
# a copy remeshed to about this many (engine.mesh.load), which keeps the patches and the
# flattenings accurate and every step bounded: the layout alone took 43 s at 120k faces.
WORKING_FACES = 20_000


@dataclass
class MeshReport:
    """What :func:`inspect_mesh` found. Lengths in metres, areas in m^2 (after units).

    file_vertices / file_faces: as read (OBJ readers split vertices by normal and UV);
    vertices / faces: after welding and removing degenerate and duplicate faces.
    file_pieces: pieces in the file's own vertex numbering (None for STL, glTF), which
    can exceed ``components`` when pieces touch along their edges.
    bbox_min / bbox_max: (3,) metres.
    """

    path: str
    file_format: str = ""
    file_vertices: int = 0
    file_faces: int = 0
    vertices: int = 0
    faces: int = 0
    weld_tolerance: float = 0.0  # file units
    components: int = 0
    file_pieces: Optional[int] = None
    non_manifold_edges: int = 0
    non_manifold_vertices: int = 0
    boundary_loops: int = 0
    boundary_lengths: List[float] = field(default_factory=list)
    degenerate_faces: int = 0
    duplicate_faces: int = 0
    unreferenced_vertices: int = 0
    non_finite_vertices: int = 0
    orientable: bool = True
    flipped_faces: int = 0
    needle_triangles: int = 0
    needle_share: float = 0.0
    min_angle_deg: float = 0.0
    surface_area: float = 0.0
    bbox_min: List[float] = field(default_factory=lambda: [0.0, 0.0, 0.0])
    bbox_max: List[float] = field(default_factory=lambda: [0.0, 0.0, 0.0])
    units: str = "?"
    scale: float = 1.0
    units_guessed: bool = False
    # the file's up axis, turned to y (engine.mesh.upright): "y" as in the file
    up: str = "y"
    up_guessed: bool = True
    repaired: bool = False
    # faces of the working copy the method uses (engine.mesh.load: about WORKING_FACES,
    # remeshed, results carried back to the file's faces); 0: it works on the file's faces
    working_faces: int = 0
    problems: List[str] = field(default_factory=list)
    warnings: List[str] = field(default_factory=list)
    # the problems repair fixes (stray pieces, pieces touching along edges, non-manifold
    # spots), each also listed in problems, with its first clause: what was wrong, for
    # the "repaired when opened" warning
    fixable: Dict[str, str] = field(default_factory=dict)

    @property
    def usable(self) -> bool:
        return not self.problems

    @property
    def repairable(self) -> bool:
        """Unusable, but only for problems repair fixes (engine.mesh.repair)."""
        return bool(self.problems) and all(p in self.fixable for p in self.problems)

    @property
    def extent(self) -> List[float]:
        return [float(b - a) for a, b in zip(self.bbox_min, self.bbox_max)]

    def error_message(self) -> str:
        """All problems as one message naming the file, for GarmentError."""
        return f"{self.path}: " + " ".join(self.problems)

    def to_dict(self) -> dict:
        d = asdict(self)
        d["fixable"] = list(self.fixable)  # the problems; their clauses are for the warning
        d["usable"] = self.usable
        d["repairable"] = self.repairable
        d["extent"] = self.extent
        return d

    def to_json(self) -> str:
        return json.dumps(self.to_dict(), indent=2)

    def to_text(self) -> str:
        ext = " x ".join(f"{e:.3f}" for e in self.extent)
        how = "guessed" if self.units_guessed else "given"
        lines = [
            f"Garment mesh: {self.path}",
            f"  format            {self.file_format.upper()}",
            f"  units             {self.units} ({how}; metres = file x {self.scale:g})",
            f"  up axis           {self.up} ({'guessed' if self.up_guessed else 'given'}"
            + ("; turned to y up)" if self.up != "y" else ")"),
            f"  vertices          {self.vertices} after welding ({self.file_vertices} as read)",
            f"  faces             {self.faces} ({self.file_faces} as read)",
            f"  pieces            {self.components}"
            + (f" ({self.file_pieces} in the file's own numbering)"
               if self.file_pieces not in (None, self.components) else ""),
            f"  non-manifold      {self.non_manifold_edges} edges, {self.non_manifold_vertices} vertices",
            f"  boundary loops    {self.boundary_loops}"
            + (" (lengths " + ", ".join(f"{x:.3f}" for x in self.boundary_lengths) + " m)"
               if self.boundary_lengths else ""),
            f"  removed           {self.degenerate_faces} degenerate faces, {self.duplicate_faces} duplicate faces, "
            f"{self.unreferenced_vertices} unused vertices",
            f"  orientation       {'consistent' if self.orientable else 'NOT orientable'}"
            + (f" ({self.flipped_faces} faces flipped)" if self.flipped_faces else ""),
            f"  needle triangles  {self.needle_triangles} ({100 * self.needle_share:.1f}% below "
            f"{NEEDLE_ANGLE_DEG:g} deg); smallest angle {self.min_angle_deg:.2f} deg",
            f"  surface area      {self.surface_area:.4f} m^2",
            f"  bounding box      {ext} m",
        ]
        if self.repaired:
            lines.append("  repaired          yes")
        if self.working_faces:
            about, full = ("", self.file_faces) if self.repaired else ("about ", self.faces)
            lines.append(f"  working copy      {about}{self.working_faces} faces, remeshed (the method's working "
                         f"resolution); results carried back to the file's {full} faces")
        lines.append(f"  usable            {'yes' if self.usable else 'NO'}"
                     + (" as read; repair fixes it, and design and the app repair it on opening (--repair shows "
                        "the result)" if self.repairable else ""))
        lines += [f"  problem: {p}" for p in self.problems]
        lines += [f"  warning: {w}" for w in self.warnings]
        return "\n".join(lines)


@dataclass
class CheckedMesh:
    """A report and the mesh it describes: vertices (n, 3) float64 metres, faces (m, 3)
    int64 consistently oriented (when orientable)."""

    report: MeshReport
    vertices: np.ndarray
    faces: np.ndarray


def inspect_mesh(path: str | Path, units: str = "auto", up: str = "auto") -> MeshReport:
    """Read and check a garment file. Raises GarmentError only when the file cannot be read
    (missing, empty, damaged) or ``units`` is not a unit name."""
    return check_raw(read_mesh(path), units, up).report


def check_raw(raw: RawMesh, units: str = "auto", up: str = "auto") -> CheckedMesh:
    """Weld, clean, convert to metres, turn y up and check a mesh as read. ``up``: the
    file's up axis ("y", "z", "x"), or "auto" to guess it from the openings."""
    up = choose_up(up, raw.path)
    r = MeshReport(path=raw.path, file_format=raw.file_format,
                   file_vertices=len(raw.vertices), file_faces=len(raw.faces))
    v, f = raw.vertices, raw.faces
    bad = ~np.isfinite(v).all(axis=1)
    if bad.any():
        r.non_finite_vertices = int(bad.sum())
        r.problems.append(
            f"has {r.non_finite_vertices} vertex(es) with NaN or infinite coordinates; "
            "the export is broken. Export the garment again, or delete those vertices in a mesh editor."
        )
        return CheckedMesh(r, v, f)
    if len(f) == 0:
        r.vertices = len(v)
        r.problems.append(
            f"has {len(v)} vertices but no faces: it is a point cloud, and the method needs a triangle "
            "surface. Reconstruct a surface from the points (e.g. in MeshLab) and export it as a mesh."
        )
        return CheckedMesh(r, v, f)
    if raw.index_faces is not None and raw.n_index_vertices:
        r.file_pieces = topology.face_components(raw.index_faces, raw.n_index_vertices)[0]
        if r.file_pieces * UNWELDED_FACES_PER_PIECE >= len(raw.index_faces) and r.file_pieces > 1:
            # A triangle soup (each face or quad with vertices of its own, as CAD and STL-like
            # exports write): its numbering says nothing about panels, as in STL.
            r.warnings.append(
                f"the file gives its {len(raw.index_faces)} faces {r.file_pieces} separate sets of vertices (an "
                "unwelded export); they were welded where they coincide."
            )
            r.file_pieces = None
    w = weld_vertices(v, f)
    c = clean_faces(w.vertices, w.faces)
    r.weld_tolerance = w.tolerance
    r.degenerate_faces, r.duplicate_faces = c.n_degenerate, c.n_duplicate
    r.unreferenced_vertices = c.n_unreferenced
    if len(c.faces) == 0:
        r.problems.append(
            f"has {len(f)} faces but all of them are degenerate (zero area). Export the garment again."
        )
        return CheckedMesh(r, c.vertices, c.faces)
    _apply_units(r, float((c.vertices.max(axis=0) - c.vertices.min(axis=0)).max()), units)
    vm = c.vertices * r.scale
    if up == "auto":
        guess = guess_up(vm, c.faces)
        r.up, r.up_guessed = guess.axis, True
        if guess.axis != "y":
            r.warnings.append(up_warning(guess))
    else:
        r.up, r.up_guessed = up, False
    if r.up != "y":
        vm = turned_upright(vm, r.up)
    check_surface(r, vm, c.faces)
    if r.degenerate_faces or r.duplicate_faces:
        r.warnings.append(
            f"removed {r.degenerate_faces} degenerate and {r.duplicate_faces} duplicate faces."
        )
    out = orient_faces(vm, c.faces) if not r.non_manifold_edges else None
    faces = out.faces if out is not None else c.faces
    if out is not None:
        r.flipped_faces, r.orientable = out.flipped, out.orientable
        if not out.orientable:
            r.problems.append(
                "cannot be oriented consistently (it is a Moebius-like surface). "
                "The method needs a two-sided garment surface; fix it in a mesh editor."
            )
    return CheckedMesh(r, vm, faces)


def _apply_units(r: MeshReport, largest_extent: float, units: str) -> None:
    """Set the units of ``r`` from the file's largest extent; an implausible size is a
    problem when guessing and a warning when the user gave the units."""
    try:
        choice = choose_units(largest_extent, units, r.path)
    except GarmentError as exc:
        if (units or "auto").strip().lower() != "auto":
            raise  # an unknown unit name is the caller's mistake, not the file's
        r.problems.append(str(exc)[len(r.path) + 2:])
        return
    r.units, r.scale, r.units_guessed = choice.units, choice.scale, choice.guessed
    # Inches fit nearly every cm file; warning about them would always fire, so only
    # metric look-alikes (cm vs mm around 2 m, or cm for a file read in inches) are worth
    # the user's attention, and inches only when the guess is not an adult's size.
    others = [u for u in choice.alternatives if u != "in" or not choice.typical]
    if choice.guessed and others:
        alt = ", ".join(f"{u} ({largest_extent * UNIT_SCALES[u]:.2f} m)" for u in others)
        r.warnings.append(
            f"units guessed as {choice.units} ({choice.extent_m:.2f} m across); {alt} would also give a "
            "garment-sized result. Give the units explicitly if the guess is wrong "
            f"(--units {others[0]}, or the units menu of Open garment)."
        )
    if not choice.plausible:
        r.warnings.append(
            f"in {choice.units} the garment is {choice.extent_m:.3g} m across, not a garment's size; "
            "check the units."
        )


def _closed_pieces_hint(t: topology.Topology, faces: np.ndarray, stray: np.ndarray, fixable: bool) -> str:
    """For a mesh of several real pieces: name the closed ones (no opening), which are not
    garment but a body or avatar exported with it, or a closed trim. "" when none are."""
    open_vertices = np.zeros(int(faces.max()) + 1, dtype=bool)
    for loop in t.boundary_loops:
        open_vertices[loop] = True
    n = int(t.component_faces.max()) + 1
    has_opening = np.zeros(n, dtype=bool)
    has_opening[t.component_faces[open_vertices[faces].any(axis=1)]] = True
    real = np.zeros(n, dtype=bool)
    real[t.component_faces[~stray]] = True
    closed = np.nonzero(real & ~has_opening)[0]
    if len(closed) == 0:
        return ""
    sizes = np.bincount(t.component_faces, minlength=n)
    which = ", ".join(f"{int(sizes[k])} faces" for k in closed[:4])
    what = (f"{len(closed)} of the large pieces ({which}) {'is a closed surface' if len(closed) == 1 else 'are closed'}"
            ", with no opening: a body or avatar exported with the garment, or a closed trim; ")
    return what if fixable else what + "export the garment alone (without the avatar), or "


def shell_thickness(vertices: np.ndarray, faces: np.ndarray) -> float:
    """The mean thickness (metres) of a closed surface taken as a thin shell: twice its
    enclosed volume over its area. vertices: (n, 3) float metres; faces: (m, 3) int64."""
    f = orient_faces(vertices, faces).faces
    p = vertices[f]
    volume = abs(float(np.einsum("ij,ij->i", p[:, 0], np.cross(p[:, 1], p[:, 2])).sum()) / 6.0)
    area = float(0.5 * np.linalg.norm(np.cross(p[:, 1] - p[:, 0], p[:, 2] - p[:, 0]), axis=1).sum())
    return 2.0 * volume / area if area > 0 else 0.0


def check_surface(r: MeshReport, vertices: np.ndarray, faces: np.ndarray) -> None:
    """Fill the topology, size and quality fields of ``r`` and add their problems and
    warnings. vertices: (n, 3) float metres; faces: (m, 3) int64."""
    r.vertices, r.faces = len(vertices), len(faces)
    t = topology.analyse(faces, len(vertices))
    r.components = t.n_components
    r.non_manifold_edges, r.non_manifold_vertices = t.non_manifold_edges, t.non_manifold_vertices
    r.boundary_loops = len(t.boundary_loops)
    r.boundary_lengths = sorted((topology.loop_length(vertices, lp) for lp in t.boundary_loops), reverse=True)
    q = triangle_quality(vertices, faces)
    r.needle_triangles, r.needle_share, r.min_angle_deg = q.needles, q.needle_share, q.min_angle_deg
    p = vertices[faces]
    r.surface_area = float(0.5 * np.linalg.norm(np.cross(p[:, 1] - p[:, 0], p[:, 2] - p[:, 0]), axis=1).sum())
    r.bbox_min = [float(x) for x in vertices.min(axis=0)]
    r.bbox_max = [float(x) for x in vertices.max(axis=0)]

    if t.n_components > 1:
        sizes = np.bincount(t.component_faces)
        stray = topology.stray_piece_faces(vertices, faces)
        extra = topology.extra_piece_faces(vertices, faces)
        # one piece left once the stray and closed ones go: repair makes it usable
        fixable = extra.any() and len(np.unique(t.component_faces[~extra])) == 1
        what = (f"has {t.n_components} separate pieces "
                f"(faces per piece: {', '.join(map(str, sorted(sizes, reverse=True)[:8]))}"
                f"{', ...' if t.n_components > 8 else ''})")
        r.problems.append(
            f"{what}; the method needs one connected garment; "
            + (_closed_pieces_hint(t, faces, stray, fixable)
               + ("the small ones are debris or trims (buttons); " if stray.any() else "")
               + f"{REPAIR_HINT} removes all but the garment, or delete them in a mesh editor." if fixable else
               _closed_pieces_hint(t, faces, stray, fixable)
               + "join them into one surface in a mesh editor, or open one piece on its own"
               + (" (the tiny stray ones are removed by repair)." if stray.any() else "."))
        )
        if fixable:
            r.fixable[r.problems[-1]] = what
    elif r.file_pieces is not None and r.file_pieces > 1:
        if r.repaired:
            r.warnings.append(
                f"the file had {r.file_pieces} separate pieces that touch along their edges (as if already cut "
                "into panels); they were joined along the edges they share."
            )
        else:
            r.problems.append(
                f"has {r.file_pieces} separate pieces in the file that only touch along their edges (as if "
                f"already cut into panels); the method needs one connected garment; join them ({REPAIR_HINT} "
                "joins them along the edges they share, or in a mesh editor) or open one piece."
            )
            r.fixable[r.problems[-1]] = (f"has {r.file_pieces} separate pieces in the file that only touch "
                                         "along their edges")
    if t.non_manifold_edges or t.non_manifold_vertices:
        r.problems.append(
            f"is not manifold ({t.non_manifold_edges} edges shared by more than two faces, "
            f"{t.non_manifold_vertices} vertices where separate sheets touch). "
            + ("Repair could not fix it; fix it in a mesh editor." if r.repaired else
               f"{REPAIR_HINT[0].upper()}{REPAIR_HINT[1:]} fixes this, or fix it in a mesh editor "
               "(MeshLab: Select Non Manifold Edges/Vertices).")
        )
        if not r.repaired:
            r.fixable[r.problems[-1]] = (f"is not manifold ({t.non_manifold_edges} edges shared by more than two "
                                         f"faces, {t.non_manifold_vertices} vertices where separate sheets touch)")
    if not t.boundary_loops and not t.non_manifold_edges:
        thickness = shell_thickness(vertices, faces)
        extent = float(np.max(vertices.max(axis=0) - vertices.min(axis=0)))
        if thickness < THIN_SHELL * extent:
            # Cloth simulators (Marvelous Designer, CLO) export a garment "with thickness":
            # two layers joined along every opening, a closed surface that is the garment.
            r.problems.append(
                f"is a closed surface about {1000 * thickness:.1f} mm thick: a garment exported with thickness "
                "(two layers of the cloth joined along its openings), but the method needs the cloth as one "
                "layer with its openings. Export it again without thickness (single layer, thickness 0), "
                "or delete the inner layer and the rims in a mesh editor."
            )
        else:
            r.problems.append(
                "is a closed surface with no opening; a garment has openings (waist, hem, neckline, cuffs). "
                "Open the garment's openings in a mesh editor, or use the garment rather than the body it covers."
            )
    if q.needle_share > NEEDLE_WARN_SHARE:
        r.warnings.append(
            f"{100 * q.needle_share:.0f}% of the triangles are needles (an angle under {NEEDLE_ANGLE_DEG:g} deg); "
            "flattening will be less accurate. Load it with repair and a target edge length to remesh it."
        )
    if len(faces) < MIN_FACES:
        r.problems.append(
            f"has only {len(faces)} face{'' if len(faces) == 1 else 's'}; the method cuts a garment into patches "
            f"of at least {MIN_FACES_PER_PATCH} faces each (20 to 60 patches), so it needs at least {MIN_FACES} faces "
            f"({20 * MIN_FACES_PER_PATCH} for 20 patches). Remesh it finer (MeshLab: Remeshing > "
            "Isotropic Explicit Remeshing) or export it from the CAD tool at a finer resolution."
        )
    elif len(faces) < FEW_FACES:
        r.warnings.append(f"only {len(faces)} faces: too coarse for fine patches; remesh it with a target edge length.")
    elif len(faces) > MANY_FACES:
        r.warnings.append(f"{len(faces)} faces: the method will be slow; remesh it to fewer faces (target faces).")
    if len(faces) > WORKING_FACES and not r.repaired:
        r.working_faces = WORKING_FACES
        r.warnings.append(f"{len(faces)} faces: more than the method needs; it works on a copy remeshed to about "
                          f"{WORKING_FACES} faces (the surface kept within half an edge length of the original) "
                          f"and carries its results back to these {len(faces)} faces: the views show them, and "
                          "the reconstruction error and the areas are measured on them.")
