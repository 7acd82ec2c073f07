"""Step 1 of the method: cut a garment into the requested number of patches.

Pipeline (after the SIGGRAPH 2022 pattern-making method, with a target count instead of
seam tracing): principal curvature -> smooth 4-RoSy cross field -> field-aware geodesic
Lloyd partition to the requested count -> saw teeth removed (boundary-face moves) ->
disks enforced -> patches failing the stretch test split and neighbours passing together
merged back towards the count -> every seam re-traced as the cheapest mesh path between
its end points -> corner limit enforced -> stretch re-tested -> seams and statistics ->
seam vertices slid onto smooth cut lines (seam_smoothing.py; statistics on the smoothed cut).
"""

from __future__ import annotations

import dataclasses
import time
from typing import Any, Dict, Optional

import numpy as np

from ..errors import SettingsError
from ..mesh.validate import MIN_FACES_PER_PATCH  # one definition: the loader refuses meshes too coarse for ten patches
from ..model import Garment, PatchLayout, Settings
from ..settings import check_setting
from ..progress import SubProgress, check, no_progress
from .boundaries import cut_costs, repair_pieces, smooth_boundaries, straighten_seams
from .crossfield import solve_cross_field
from .curvature import face_curvature
from .dual_graph import DualGraph, build_dual_graph
from .frames import face_frames
from .metric import face_density, metric_graph, step_costs, vertex_neighbour_pairs
from .partition import compact_labels, lloyd_partition
from .patch_stretch import StretchCache
from .patch_topology import corner_angles, corners_per_patch, patch_boundaries, patch_topology
from .refine import MAX_CORNERS, RefineContext, enforce_corners, enforce_disks, merge_down, refine_stretch
from .seam_smoothing import smooth_seams
from .seams import seams_from_labels
from .symmetry import mirror_agreement, mirror_map, symmetric_labels

COUNT_TOLERANCE = 0.15  # the patch count may end within 15% of the request
STATS_LIMITS = (0.025, 0.05)


def _check_request(garment: Garment, n_patches: int) -> None:
    check_setting("patches_a", n_patches, who="patch count")  # one range for both garments
    if garment.n_faces < MIN_FACES_PER_PATCH * n_patches:
        most = garment.n_faces // MIN_FACES_PER_PATCH
        raise SettingsError(
            f"garment '{garment.name}' has {garment.n_faces} faces, too few for {n_patches} patches "
            f"(each patch needs at least {MIN_FACES_PER_PATCH} faces). Ask for at most {most} patches, "
            "or use a finer mesh of the garment."
        )


def compute_layout(
    garment: Garment,
    n_patches: int,
    settings: Optional[Settings] = None,
    progress=None,
    cancel=None,
) -> PatchLayout:
    """Cut ``garment`` into about ``n_patches`` disk patches that flatten with little
    stretch. Raises SettingsError when the garment is too small for the count."""
    settings = settings or Settings()
    progress = progress or no_progress
    _check_request(garment, n_patches)
    t0 = time.perf_counter()
    graph = build_dual_graph(garment.vertices, garment.faces)
    stretch = StretchCache(garment)
    if settings.symmetric:
        mirror = mirror_map(graph)  # raises SettingsError when not symmetric
        frames, field, metric = _field_metric(graph, n_patches)
        half = symmetric_half(graph, frames, field, cancel)
        # the seam x = 0 is a seam of the layout: lay out one half for half the count
        labels = _layout_labels(
            garment, graph, stretch, max(1, n_patches // 2), settings, SubProgress(progress, 0.0, 0.8), cancel,
            restrict=half,
        )
        labels = symmetric_labels(labels, mirror, half, graph)
        # small asymmetries near x = 0 can leave a stray piece: repair on the whole garment
        ctx = _context(graph, garment, stretch, settings, metric)
        labels = enforce_disks(ctx, labels, cancel)
        labels = _symmetric_corner_fix(ctx, labels, mirror, half, n_patches, cancel)
    else:
        labels = _layout_labels(garment, graph, stretch, n_patches, settings, SubProgress(progress, 0.0, 0.8), cancel)
    check(cancel)
    n = int(labels.max()) + 1
    progress(0.85, "seams")
    seams = seams_from_labels(garment, labels, graph)
    vertices = None
    if settings.smooth_seams:
        progress(0.87, "smoothing the cut lines")
        vertices = smooth_seams(garment.vertices, garment.faces, seams, cancel)
        seams = [dataclasses.replace(s, length=_path_length(vertices, s.vertices)) for s in seams]
    layout = PatchLayout(face_patch=labels.astype(np.int64), n_patches=n, seams=seams, vertices=vertices)
    t_layout = time.perf_counter() - t0
    progress(0.9, "stretch statistics")
    cut = garment if vertices is None else dataclasses.replace(garment, vertices=vertices)
    layout.stats = layout_stats(cut, layout, graph=None if vertices is not None else graph, cancel=cancel)
    layout.stats["requested"] = int(n_patches)
    if settings.symmetric:
        layout.stats["mirror_agreement"] = mirror_agreement(labels, mirror)
    layout.stats["time_s"] = round(t_layout, 3)
    progress(1.0, f"{n} patches")
    return layout


def _path_length(vertices: np.ndarray, path: np.ndarray) -> float:
    return float(np.linalg.norm(np.diff(vertices[np.asarray(path, dtype=np.int64)], axis=0), axis=1).sum())


def _context(graph: DualGraph, garment: Garment, stretch: StretchCache, settings: Settings, metric) -> RefineContext:
    free = np.zeros(graph.n_faces, dtype=bool)
    free[graph.edge_faces[graph.edge_faces[:, 1] < 0, 0]] = True
    return RefineContext(
        graph=graph,
        metric=metric,
        free_faces=free,
        stretch=stretch,
        limit=float(settings.max_stretch),
        share=float(settings.stretch_share),
        angles=corner_angles(graph),
        min_faces=MIN_FACES_PER_PATCH // 2,
    )


def _symmetric_corner_fix(ctx: RefineContext, labels, mirror, half, n_patches: int, cancel) -> np.ndarray:
    """The centre seams (patch against its mirror) exist only once the halves are joined,
    so their corners are checked there: fix on the whole garment, copy the fixed side to
    the other side again, keep that when the corner excess fell; when the excess remains,
    keep the (slightly asymmetric) fix itself."""
    def excess(lab):
        n = int(lab.max()) + 1
        return int(
            np.maximum(corners_per_patch(patch_boundaries(ctx.graph, lab, ctx.angles), n) - MAX_CORNERS, 0).sum()
        )

    before = excess(labels)
    if before == 0:
        return labels
    fixed = enforce_corners(ctx, labels, int(np.floor(n_patches * (1 + COUNT_TOLERANCE))), cancel)
    best, best_excess = labels, before
    # the fix may have happened on either side: copy each side in turn
    for master in (half, ~half):
        one = np.where(master, fixed, -1)
        _u, inv = np.unique(one[master], return_inverse=True)
        one[master] = inv
        again = enforce_disks(ctx, symmetric_labels(one, mirror, master, ctx.graph), cancel)
        e = excess(again)
        if e < best_excess:
            best, best_excess = again, e
    if best_excess > 0 and excess(fixed) < best_excess:
        # the corner limit is a requirement, exact symmetry a wish: give up symmetry for
        # the few patches the fix touched (stats["mirror_agreement"] says how much)
        return fixed
    return best


def symmetric_half(graph: DualGraph, frames, field, cancel=None) -> np.ndarray:
    """(m,) bool, the faces of the half x >= 0, its edge along x = 0 straightened.

    Faces picked by the sign of their centroid's x leave a staircase along x = 0 unless
    the mesh has an edge loop there; that staircase would become the centre seams. The
    other half is split front / back (z) so that each centre seam is one run that
    :func:`straighten_seams` can re-trace."""
    c = graph.centroids
    three = np.where(c[:, 0] >= 0, 0, np.where(c[:, 2] >= 0, 1, 2)).astype(np.int64)
    return straighten_seams(graph, three, frames, field, cancel) == 0


def _field_metric(graph: DualGraph, n_patches: int):
    """The face frames, the cross field and the field-aware metric (m, m) of a garment."""
    frames = face_frames(graph)
    curv = face_curvature(graph, frames)
    field = solve_cross_field(graph, frames, curv)
    pairs = vertex_neighbour_pairs(graph)
    metric = metric_graph(graph, pairs, step_costs(graph, field, face_density(graph, curv, n_patches), pairs))
    return frames, field, metric


def _layout_labels(
    garment: Garment,
    graph: DualGraph,
    stretch: StretchCache,
    n_patches: int,
    settings: Settings,
    progress,
    cancel,
    restrict: Optional[np.ndarray] = None,
) -> np.ndarray:
    """(m,) labels; with ``restrict`` (m,) bool only those faces are laid out (others -1)."""
    if restrict is not None:
        sub_faces = np.flatnonzero(restrict)
        used, inv = np.unique(graph.faces[sub_faces].ravel(), return_inverse=True)
        sub = Garment(garment.name, graph.vertices[used], inv.reshape(-1, 3).astype(np.int64))
        sub_graph = build_dual_graph(sub.vertices, sub.faces)
        inner = _layout_labels(sub, sub_graph, StretchCache(sub), n_patches, settings, progress, cancel)
        out = np.full(graph.n_faces, -1, dtype=np.int64)
        out[sub_faces] = inner
        return out
    progress(0.0, "principal curvature and cross field")
    frames, field, metric = _field_metric(graph, n_patches)
    check(cancel)
    ctx = _context(graph, garment, stretch, settings, metric)
    progress(0.2, f"growing {n_patches} patches")
    labels = lloyd_partition(metric, n_patches, ctx.free_faces, cancel=cancel)
    cuts = cut_costs(graph, frames, field)
    labels = compact_labels(
        repair_pieces(graph, smooth_boundaries(graph, repair_pieces(graph, labels), cuts, cancel=cancel))
    )
    progress(0.35, "disk patches")
    labels = enforce_disks(ctx, labels, cancel)
    max_count = max(n_patches, int(np.floor(n_patches * (1 + COUNT_TOLERANCE))))
    progress(0.45, "stretch test")
    labels = refine_stretch(
        ctx, labels, n_patches, max_count, progress=lambda f, msg: progress(None, msg), cancel=cancel
    )
    progress(0.8, "straightening seams")
    labels = compact_labels(repair_pieces(graph, smooth_boundaries(graph, labels, cuts, cancel=cancel)))
    labels = enforce_disks(ctx, labels, cancel)
    labels = straighten_seams(graph, labels, frames, field, cancel)
    progress(0.9, "corners")
    labels = enforce_corners(ctx, labels, max_count, cancel)
    # corner fixes move faces by whole layers: re-trace the seams they left jagged
    labels = enforce_corners(ctx, straighten_seams(graph, labels, frames, field, cancel), max_count, cancel)
    # straightening and corner fixes moved seams: test the stretch once more, and straighten
    # the seams any split made
    before = compact_labels(labels)
    labels = refine_stretch(ctx, before, n_patches, max_count, cancel=cancel)
    if not np.array_equal(labels, before):
        labels = straighten_seams(graph, labels, frames, field, cancel)
        labels = enforce_corners(ctx, labels, max_count, cancel)
    labels = compact_labels(labels)
    if int(labels.max()) + 1 > max_count:
        # disk repairs split without regard to the count: merge back within tolerance
        labels = merge_down(ctx, labels, max_count, cancel=cancel, force=True)
    return labels


def layout_stats(garment: Garment, layout: PatchLayout, graph: DualGraph | None = None, cancel=None) -> Dict[str, Any]:
    """Statistics of a layout, each patch flattened by engine.geometry.flatten (30 ARAP iterations).

    Keys: n_patches, n_faces; within_2.5pct, within_5pct (share of faces whose |stretch|
    along u and v is within the limit); worst_stretch (max |stretch|, None when nothing
    flattens); failed_faces (faces of patches that are not disks: they count as failing);
    corners_max, corners_mean, corners (per patch); loops_max (boundary loops per patch);
    all_disks, non_disks."""
    if graph is None:
        graph = build_dual_graph(garment.vertices, garment.faces)
    labels = np.asarray(layout.face_patch, dtype=np.int64)
    n = int(labels.max()) + 1 if len(labels) else 0
    cache = StretchCache(garment, iterations=30)
    worst = np.full(len(labels), np.inf)
    for p in range(n):
        check(cancel)
        ids = np.flatnonzero(labels == p)
        res = cache.measure(ids)
        if res.worst is not None:
            worst[res.faces] = res.worst
    top = patch_topology(graph, labels, n)
    corners = corners_per_patch(patch_boundaries(graph, labels), n)
    finite = worst[np.isfinite(worst)]
    out: Dict[str, Any] = {"n_patches": n, "n_faces": int(len(labels))}
    for lim in STATS_LIMITS:
        out[f"within_{lim * 100:g}pct"] = float(np.mean(worst <= lim)) if len(labels) else 0.0
    out["worst_stretch"] = float(finite.max()) if len(finite) else None  # JSON has no NaN
    out["failed_faces"] = int(np.count_nonzero(~np.isfinite(worst)))
    out["corners_max"] = int(corners.max()) if n else 0
    out["corners_mean"] = float(corners.mean()) if n else 0.0
    out["loops_max"] = int(np.max(top.loops)) if n else 0
    out["all_disks"] = bool(top.is_disk.all())
    out["non_disks"] = int(np.count_nonzero(~top.is_disk))
    out["corners"] = corners.tolist()
    return out
