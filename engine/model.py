"""The things the method makes, as dataclasses with a versioned JSON form.

Conventions used everywhere in the engine:
- lengths in metres, areas in square metres; garments are y-up, and the 3D vertical
  (+y) maps to the 2D vertical (+v), the fabric's grainline;
- garment "A" and garment "B" are the two inputs; segment ids are indices into
  ``Design.segments_a`` / ``Design.segments_b``;
- 2D polygons are (n, 2) float arrays, counter-clockwise, not closed (last != first).
"""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass, field
from typing import Any, Dict, List, Optional, Tuple

import numpy as np

from .settings import Settings  # noqa: F401  (its schema lives beside it)

FORMAT_VERSION = 1

# Match statuses, as the designer sets them.
PROPOSED, ACCEPTED, REJECTED, LOCKED = "proposed", "accepted", "rejected", "locked"
STATUSES = (PROPOSED, ACCEPTED, REJECTED, LOCKED)

# Boundary tag of a garment's own edge (hem, waist, neckline...), as opposed to a seam
# shared with a neighbour patch (tag = that patch's id).
FREE_EDGE = -1


@dataclass
class Garment:
    """A garment surface in metres.

    vertices: (n, 3) float64; faces: (m, 3) int64, consistently oriented.
    ``units`` and ``scale`` say how the source file was read (metres = file * scale).
    """

    name: str
    vertices: np.ndarray
    faces: np.ndarray
    source: str = ""
    units: str = "m"
    scale: float = 1.0
    # faces of the file when the method works on a remeshed copy of it (a mesh above
    # engine.mesh.validate.WORKING_FACES); 0: these are the file's own faces
    source_faces: int = 0
    # the source file's size in bytes and SHA-256 when remeshed (source_faces > 0), so the
    # full mesh can be read again for display and measures (engine.mesh.full) and a file
    # changed since is noticed instead of mistaken for the one worked on; "" / 0: unknown
    source_digest: str = ""
    source_size: int = 0
    # the file's up axis the vertices were turned from to y up (engine.mesh.upright); "y":
    # as in the file. Kept so the full mesh is read again the same way (engine.mesh.full).
    up: str = "y"

    @property
    def n_faces(self) -> int:
        return int(len(self.faces))

    def face_areas(self) -> np.ndarray:
        """(m,) float: area of each face."""
        v = self.vertices[self.faces]
        return 0.5 * np.linalg.norm(np.cross(v[:, 1] - v[:, 0], v[:, 2] - v[:, 0]), axis=1)

    def area(self) -> float:
        return float(self.face_areas().sum())


@dataclass
class Seam:
    """The boundary shared by two neighbour patches (or a patch's run of garment edge).

    vertices: (k,) int64 garment vertex ids along the seam, in order; length in metres.
    ``patch_b == FREE_EDGE`` for a run of the garment's own boundary.
    """

    patch_a: int
    patch_b: int
    vertices: np.ndarray
    length: float


@dataclass
class PatchLayout:
    """A garment cut into patches.

    face_patch: (m,) int64, the patch of each face, in [0, n_patches).
    seams: every pair of neighbour patches with their shared boundary (one Seam per
    connected run; two patches can share more than one run).
    stats: stretch statistics and timings, for reports.
    vertices: (n, 3) float64 the garment's vertices with every seam slid along the
    surface onto a smooth cut line (engine.layout.seam_smoothing), or None: the garment's
    own. Same faces; segments, flattenings and reconstructions use these (see
    :meth:`Design.cut_garment`).
    """

    face_patch: np.ndarray
    n_patches: int
    seams: List[Seam] = field(default_factory=list)
    stats: Dict[str, Any] = field(default_factory=dict)
    vertices: Optional[np.ndarray] = None

    def neighbours(self) -> Dict[int, set]:
        out: Dict[int, set] = {p: set() for p in range(self.n_patches)}
        for s in self.seams:
            if s.patch_b >= 0:
                out[s.patch_a].add(s.patch_b)
                out[s.patch_b].add(s.patch_a)
        return out


@dataclass
class Flattening:
    """A set of garment faces flattened to the plane.

    faces: (k,) int64 garment face ids; vertex_ids: (q,) int64 garment vertex id of each
    local vertex; local_faces: (k, 3) int64 into the local vertices; uv: (q, 2) float64
    metres, v = garment vertical (grainline).
    stretch: (k, 2) float64 per-face stretch along u and v (2D length / 3D length - 1).
    boundary: (b,) int64 local vertex ids of the outer boundary loop, counter-clockwise.
    boundary_tags: (b,) int64, for the boundary edge from boundary[i] to boundary[i+1]:
    the neighbour patch across it, or FREE_EDGE for the garment's own edge.
    corners: (c,) int64 positions in ``boundary`` where the tag changes (seam end
    points); the coarse polygon is ``uv[boundary[corners]]``.
    overlapping: some face is flipped over in 2D or the outline crosses itself;
    outline_simple tells the two apart, flipped_share says how much area flipped.
    face_areas: (k,) float64 3D area of each face, m^2, and on_fold: (k,) bool faces
    touching a sharp fold of the garment, so the candidate limits can let off the few
    crease faces that break them (engine.segments.shortfall.failure); None in flattenings
    written before they were recorded, which those limits then judge by their worst face.
    """

    faces: np.ndarray
    vertex_ids: np.ndarray
    local_faces: np.ndarray
    uv: np.ndarray
    stretch: np.ndarray
    boundary: np.ndarray
    boundary_tags: np.ndarray
    corners: np.ndarray
    area_2d: float
    area_3d: float
    distortion: float  # area-weighted mean |log(A_2D / A_3D)| over faces
    compression: float  # worst (most negative) per-face stretch
    overlapping: bool = False
    outline_simple: bool = True  # the boundary in 2D is a simple polygon (a piece one can cut)
    flipped_share: float = 0.0  # share of area_3d on faces flipped over in 2D
    face_areas: Optional[np.ndarray] = None
    on_fold: Optional[np.ndarray] = None

    @property
    def polygon(self) -> np.ndarray:
        """(b, 2) the flattened boundary, counter-clockwise."""
        return self.uv[self.boundary]

    @property
    def coarse_polygon(self) -> np.ndarray:
        """(c, 2) the boundary reduced to seam end points."""
        return self.uv[self.boundary[self.corners]] if len(self.corners) >= 3 else self.polygon


@dataclass
class Segment:
    """A connected group of patches of one garment, flattened."""

    id: int
    garment: str  # "A" or "B"
    patches: Tuple[int, ...]
    flattening: Flattening
    hand_made: bool = False
    # share of the outline a simple 4/5-sided panel cannot follow (engine.segments.misfit);
    # None until measured
    misfit: Optional[float] = None

    @property
    def area(self) -> float:
        return self.flattening.area_3d


@dataclass
class Match:
    """A proposed or decided pairing of segment ``a`` of garment A with ``b`` of B."""

    a: int
    b: int
    distance: float
    status: str = PROPOSED


@dataclass
class Placement:
    """Rigid placement of a panel on a segment's flattening: x' = R(angle) (M x) + t.

    M mirrors x (x -> -x) when ``mirror`` is true (the panel is cut face down).
    """

    mirror: bool = False
    angle: float = 0.0
    translation: Tuple[float, float] = (0.0, 0.0)

    def matrix(self) -> np.ndarray:
        """(3, 3) homogeneous transform."""
        c, s = np.cos(self.angle), np.sin(self.angle)
        m = -1.0 if self.mirror else 1.0
        return np.array([[c * m, -s, self.translation[0]], [s * m, c, self.translation[1]], [0, 0, 1.0]])

    def apply(self, pts: np.ndarray) -> np.ndarray:
        """(n, 2) -> (n, 2) panel coordinates to segment-flattening coordinates."""
        pts = np.asarray(pts, dtype=float)
        h = self.matrix()
        return pts @ h[:2, :2].T + h[:2, 2]


@dataclass
class Panel:
    """One shared fabric panel, sewn into region ``seg_a`` of A and ``seg_b`` of B.

    corners: (k, 2) float64, k in {4, 5}, counter-clockwise, metres, v = grainline.
    """

    id: int
    label: str
    corners: np.ndarray
    seg_a: int
    seg_b: int
    placement_a: Placement
    placement_b: Placement
    energy: float = 0.0
    terms: Dict[str, float] = field(default_factory=dict)
    gap_a: float = 0.0  # area of segment A left uncovered by the placed panel, m^2
    gap_b: float = 0.0
    excess_a: float = 0.0  # area of the placed panel outside segment A, m^2
    excess_b: float = 0.0
    locked: bool = False
    edited: bool = False  # corners moved by hand: placed, never refitted


@dataclass
class SewingLine:
    """Garment ``garment``'s sewing line on panel ``panel`` (engine.assembly.sewing.lines).

    The boundary of the panel as placed on its region, intersected with the region (the
    panel grown by a reach inside the seam allowance, so the line follows the garment's
    own boundary a little way past the panel's edge), taken back into panel coordinates.
    points: (n, 2) float64 metres, panel coordinates, counter-clockwise, not closed.
    tags: (n,) int64 for the line's edge i -> i+1: the panel sewn on across it in this
    garment, or FREE_EDGE (hem, waist, neckline, or garment no panel covers).
    off: (n,) float64 metres: how far the garment's own seam line lies beyond this point
    (0 where the line is the garment's line; > 0 where the fabric does not reach it).
    vertex: (n,) int64 the garment vertex of the region boundary nearest each point (for
    pairing the two sides of a seam and naming its ends).
    """

    garment: str
    panel: int
    points: np.ndarray
    tags: np.ndarray
    off: np.ndarray
    vertex: np.ndarray


@dataclass
class SeamStretch:
    """A stretch of one panel's sewing line of the seam's garment: arc length in metres
    from the line's point 0, counter-clockwise in panel coordinates; ``end < start`` wraps
    past point 0. A panel without a sewing line (an old design) uses its outline, from
    corner 0."""

    panel: int
    start: float
    end: float


@dataclass
class SewnSeam:
    """In one garment, a stretch of one panel's sewing line sewn to a stretch of another's."""

    garment: str  # "A" or "B"
    label: str  # printed on both pieces, e.g. "A3"
    first: SeamStretch
    second: SeamStretch
    length_first: float  # metres, along the sewing lines
    length_second: float
    length_3d: float  # the seam's length on the garment
    mismatch: float  # |length_first - length_second| / max(...): what the tailor must ease
    # True when first.start meets second.start; False (the usual, two pieces face to face)
    # when first.start meets second.end
    aligned: bool = False
    ends: Tuple[str, str] = ("", "")  # junction names at first.start and first.end ("A-J3")
    # most the garment's own seam line lies beyond the sewing line on either side, metres
    # (the fabric does not reach that far; 0 when both lines are the garment's)
    gap: float = 0.0
    # largest distance between the two sides when both are put back on the garment in 3D
    # (engine.assembly.sewing.meet), metres; None until checked
    meet_3d: Optional[float] = None


@dataclass
class Notch:
    """A passmark on a panel's sewing line, for one garment: at both ends of every seam
    and about every 10 cm along it, at equal shares of the two sides' lengths."""

    garment: str
    panel: int
    position: float  # arc length along the panel's sewing line, as in SeamStretch
    label: str
    end: bool = True  # a seam end (False: along the seam)


@dataclass
class AssemblyPlan:
    """How the shared panels make one garment: their regions, sewing lines, seams and notches."""

    garment: str
    regions: Dict[int, int] = field(default_factory=dict)  # panel id -> segment id
    seams: List[SewnSeam] = field(default_factory=list)
    notches: List[Notch] = field(default_factory=list)
    worst_mismatch: float = 0.0
    lines: List[SewingLine] = field(default_factory=list)  # one per panel
    # junction name -> the panels meeting there ("A-J3": [1, 4, 6]); a seam ends at one
    junctions: Dict[str, List[int]] = field(default_factory=dict)

    def line(self, panel: int) -> Optional[SewingLine]:
        return next((ln for ln in self.lines if ln.panel == panel), None)


@dataclass
class IPResult:
    status: str  # "optimal", "feasible", "infeasible", "cancelled", "timeout"
    objective: Optional[float] = None
    bound: Optional[float] = None
    gap: Optional[float] = None
    time_s: float = 0.0


@dataclass
class Design:
    """Everything a design session holds: inputs, layouts, candidates, matches, panels."""

    garment_a: Garment
    garment_b: Garment
    settings: Settings = field(default_factory=Settings)
    layout_a: Optional[PatchLayout] = None
    layout_b: Optional[PatchLayout] = None
    segments_a: List[Segment] = field(default_factory=list)
    segments_b: List[Segment] = field(default_factory=list)
    matches: List[Match] = field(default_factory=list)  # the current solution
    decisions: List[Match] = field(default_factory=list)  # the designer's accepted/rejected/locked pairs
    panels: List[Panel] = field(default_factory=list)
    distance: Optional[np.ndarray] = None  # (len(segments_a), len(segments_b)) segment distances D
    mirrored: Optional[np.ndarray] = None  # same shape, bool: the pair's distance was taken mirrored
    mismatch: Optional[np.ndarray] = None  # same shape, float: grain-true pair mismatch (segment_misfit)
    stale: List[str] = field(default_factory=list)  # steps whose results predate a settings change
    ip: Optional[IPResult] = None
    metrics: Dict[str, Any] = field(default_factory=dict)
    timings_s: Dict[str, float] = field(default_factory=dict)
    assembly: Dict[str, AssemblyPlan] = field(default_factory=dict)  # "A" / "B"
    version: int = FORMAT_VERSION

    def cut_garment(self, side: str) -> Garment:
        """Garment ``side`` ("A" or "B") as its layout cuts it: the input with its seam
        vertices slid onto smooth cut lines (PatchLayout.vertices), else the input itself.
        Everything built on the layout (segments, flattenings, reconstructions, assembly
        lengths) uses this; the measures compare against the input."""
        garment = self.garment_a if side == "A" else self.garment_b
        layout = self.layout_a if side == "A" else self.layout_b
        if layout is None or layout.vertices is None or len(layout.vertices) != len(garment.vertices):
            return garment
        return dataclasses.replace(garment, vertices=np.asarray(layout.vertices, dtype=float))

    def with_changes(self, **changes) -> "Design":
        """A shallow copy with ``changes``; list fields are copied so edits never alias:
        every step and edit returns a new design and leaves its input as it was."""
        out = dataclasses.replace(self, **changes)
        for name in ("segments_a", "segments_b", "matches", "decisions", "panels", "stale"):
            if name not in changes:
                setattr(out, name, list(getattr(out, name)))
        out.metrics = dict(out.metrics)
        out.timings_s = dict(out.timings_s)
        out.assembly = dict(out.assembly)
        return out
