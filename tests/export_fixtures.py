"""A realistic synthetic reconfigurable design for the export tests: seven panels
(quadrilaterals and pentagons, 20-62 cm) sewn into a skirt (A) and a crop top (B) with
different seams. Seams, notches and mismatches are computed from the panels' edges, and
each garment gets a reconstruction (the panels laid out side by side and wrapped onto a
cylinder) for the assembly sheet's picture."""

from __future__ import annotations

from typing import Dict, List, Tuple

import numpy as np

from engine.model import (
    AssemblyPlan, Design, Garment, Notch, Panel, Placement, SeamStretch, Settings, SewnSeam,
)

CM = 0.01

PANELS_CM = {
    1: [(0, 0), (40, 0), (37, 58), (3, 58)],
    2: [(0, 0), (38, 0), (36, 57), (2, 57)],
    3: [(0, 0), (30, 0), (29, 58), (1, 58)],
    4: [(0, 0), (30, 0), (29, 56), (1, 56)],
    5: [(0, 0), (36, 0), (37, 22), (18, 30), (-1, 22)],
    6: [(0, 0), (28, 0), (28, 20), (14, 27), (0, 20)],
    7: [(0, 0), (62, 0), (62, 20), (0, 20)],
}
E = {c: i for i, c in enumerate("abcde")}

# (label, panel, edge, (from, to) fraction along the edge, other panel, its edge, fractions)
SEAMS = {
    "A": [
        ("A1", 1, "b", (0, 1), 3, "d", (0, 1)), ("A2", 3, "b", (0, 1), 2, "d", (0, 1)),
        ("A3", 2, "b", (0, 1), 4, "d", (0, 1)), ("A4", 4, "b", (0, 1), 1, "d", (0, 1)),
        ("A5", 7, "a", (0, 34 / 62), 1, "c", (0, 1)), ("A6", 7, "a", (34 / 62, 1), 3, "c", (0, 1)),
        ("A7", 5, "a", (0, 1), 2, "c", (0, 1)), ("A8", 6, "a", (0, 1), 4, "c", (0, 1)),
        ("A9", 5, "b", (0, 1), 6, "e", (0, 1)), ("A10", 6, "b", (0, 1), 7, "d", (0, 1)),
        ("A11", 7, "b", (0, 1), 5, "e", (0, 1)),
    ],
    "B": [
        ("B1", 1, "b", (0, 1), 2, "d", (0, 1)), ("B2", 2, "b", (0, 1), 4, "d", (0, 1)),
        ("B3", 4, "b", (0, 1), 3, "d", (0, 1)), ("B4", 3, "b", (0, 1), 1, "d", (0, 1)),
        ("B5", 5, "a", (0, 1), 1, "c", (0, 1)), ("B6", 7, "a", (0, 34 / 62), 2, "c", (0, 1)),
        ("B7", 7, "a", (34 / 62, 1), 4, "c", (0, 1)), ("B8", 6, "a", (0, 1), 3, "c", (0, 1)),
        ("B9", 5, "b", (0, 1), 7, "d", (0, 1)), ("B10", 7, "b", (0, 1), 6, "e", (0, 1)),
        ("B11", 6, "b", (0, 1), 5, "e", (0, 1)),
    ],
}
# where each panel lies in the garment's unrolled plane (cm), for the reconstruction
LAYOUT_CM = {
    "A": {1: (0, 0), 3: (40, 0), 2: (70, 0), 4: (108, 0), 7: (1, 58), 5: (70, 57), 6: (108, 56)},
    "B": {1: (0, 0), 2: (40, 0), 4: (78, 0), 3: (108, 0), 5: (1, 58), 7: (41, 57), 6: (108, 58)},
}
CIRCUMFERENCE_CM = 138.0
MIRRORED_IN_B = {3}


def _edge_span(poly: np.ndarray, edge: str, frac: Tuple[float, float]) -> Tuple[float, float]:
    lens = np.linalg.norm(np.roll(poly, -1, axis=0) - poly, axis=1)
    i = E[edge]
    s0 = float(lens[:i].sum())
    return s0 + frac[0] * lens[i], s0 + frac[1] * lens[i]


def make_plan(garment: str, panels: Dict[int, Panel]) -> AssemblyPlan:
    plan = AssemblyPlan(garment, regions={pid: pid for pid in panels})
    for label, p, e, f, q, g, h in SEAMS[garment]:
        a0, a1 = _edge_span(panels[p].corners, e, f)
        b0, b1 = _edge_span(panels[q].corners, g, h)
        la, lb = a1 - a0, b1 - b0
        plan.seams.append(SewnSeam(garment, label, SeamStretch(p, a0, a1), SeamStretch(q, b0, b1),
                                   la, lb, (la + lb) / 2, abs(la - lb) / max(la, lb)))
        for pid, s0, s1 in ((p, a0, a1), (q, b0, b1)):
            plan.notches += [Notch(garment, pid, s0, label), Notch(garment, pid, s1, label)]
            if s1 - s0 > 0.30:  # long seams get a matching passmark halfway
                plan.notches.append(Notch(garment, pid, (s0 + s1) / 2, label))
    plan.worst_mismatch = max(s.mismatch for s in plan.seams)
    return plan


def _tiny_garment(name: str) -> Garment:
    v = np.array([[0, 0, 0], [1, 0, 0], [0, 1, 0.0]])
    return Garment(name, v, np.array([[0, 1, 2]]))


def make_design(seam_allowance: float = 0.01) -> Design:
    panels: Dict[int, Panel] = {}
    for pid, pts in PANELS_CM.items():
        panels[pid] = Panel(pid, str(pid), np.array(pts, float) * CM, pid, pid,
                            Placement(), Placement(mirror=pid in MIRRORED_IN_B))
    d = Design(_tiny_garment("skirt"), _tiny_garment("crop top"), Settings(seam_allowance=seam_allowance),
               panels=list(panels.values()))
    d.assembly = {g: make_plan(g, panels) for g in ("A", "B")}
    return d


def make_small_design(keep=(4, 6)) -> Design:
    """A subset of the panels (default two) with the seams and notches among them."""
    d = make_design()
    keep = set(keep)
    d.panels = [p for p in d.panels if p.id in keep]
    for plan in d.assembly.values():
        plan.seams = [s for s in plan.seams if s.first.panel in keep and s.second.panel in keep]
        plan.notches = [n for n in plan.notches if n.panel in keep and any(s.label == n.label for s in plan.seams)]
    return d


def reconstruction(garment: str, n_sub: int = 4):
    """(vertices (n, 3) m, faces (m, 3), face_panel (m,)): the panels of ``garment`` laid in
    its plane and wrapped onto a cylinder (front = +z). Fan triangles per panel."""
    verts: List[np.ndarray] = []
    faces: List[Tuple[int, int, int]] = []
    fpanel: List[int] = []
    r = CIRCUMFERENCE_CM / (2 * np.pi)
    for pid, (dx, dy) in LAYOUT_CM[garment].items():
        poly = np.array(PANELS_CM[pid], float) + (dx, dy)
        ring = []
        for i in range(len(poly)):
            a, b = poly[i], poly[(i + 1) % len(poly)]
            ring += [a + (b - a) * t for t in np.linspace(0, 1, n_sub, endpoint=False)]
        centre = poly.mean(axis=0)
        base = len(verts)
        for pt in [centre] + ring:
            th = 2 * np.pi * (pt[0] - CIRCUMFERENCE_CM / 4) / CIRCUMFERENCE_CM
            verts.append(np.array([r * np.sin(th), pt[1], r * np.cos(th)]) * CM)
        m = len(ring)
        flat = [centre] + ring
        verts = verts[:base]
        # each fan triangle split into n_sub^2 small ones, so the wrap looks smooth
        for i in range(m):
            a, b, c = flat[0], flat[1 + i], flat[1 + (i + 1) % m]
            idx = {}
            for u in range(n_sub + 1):
                for w in range(n_sub + 1 - u):
                    pt = a + (b - a) * u / n_sub + (c - a) * w / n_sub
                    th = 2 * np.pi * (pt[0] - CIRCUMFERENCE_CM / 4) / CIRCUMFERENCE_CM
                    idx[u, w] = len(verts)
                    verts.append(np.array([r * np.sin(th), pt[1], r * np.cos(th)]) * CM)
            for u in range(n_sub):
                for w in range(n_sub - u):
                    faces.append((idx[u, w], idx[u + 1, w], idx[u, w + 1]))
                    fpanel.append(pid)
                    if w + 1 <= n_sub - u - 1:
                        faces.append((idx[u + 1, w], idx[u + 1, w + 1], idx[u, w + 1]))
                        fpanel.append(pid)
    return np.array(verts), np.array(faces), np.array(fpanel)
