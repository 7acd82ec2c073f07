"""An exactly developable knife-pleated skirt, to tell the method's limits on pleats from
the procedural samples' (issue 16, "Pleats, folds and gathers").

    .venv/bin/python bench/developable_pleats.py OUT.obj [--pleats 12] [--underlay 0.05]
    .venv/bin/python bench/pleat_failures.py OUT.obj

The bundled pleated_skirt (engine/samples) is an implicit surface whose pleats change
depth with height, so a pleat's underlay fabric appears from nowhere: it is not
developable, and its groups fail with faces crushed anywhere. A real pleat keeps its
layers pressed flat. This skirt is a generalised cone (every ruling through one apex)
over a pleated hem curve: each pleat's face at the hem radius, its underlay folded back
6 mm inside, then forward again 12 mm inside; every quad of the mesh lies in a plane
through the apex, so the surface is exactly developable and any failure is the
flattening's or the limits', not the garment's.

Measured (session 8, 30 patches, default limits): median distortion 0.017 (singles) to
0.027 (triples), no overlap; 24 of 30 single patches fail on compression, every failing
face within 2 rings of a sharp fold (74 on it, 14 one ring away, 2 two), and all pass
with 3% of the area let off anywhere; with the fold allowance (faces on the fold only)
24 of 30 singles, 32 of 68 pairs and 17 of 80 triples pass.
A whole design with the short-sleeve shirt (B scaled to the skirt's area,
`design --scale-to-match`): 16 panels of 30 + 30, R_A 0.955, D_p 1.095.
"""

from __future__ import annotations

import argparse
from pathlib import Path

import numpy as np

R_HEM, Y_HEM, R_WAIST, Y_WAIST = 0.42, 0.35, 0.16, 0.95
LAYER_GAP = 0.006  # radial spacing of a pleat's three layers at the hem, metres


def hem_curve(pleats: int, underlay: float, per_face: int = 10, per_fold: int = 5) -> np.ndarray:
    """(n, 3) points of the pleated hem, going round once: per pleat its face at R_HEM,
    the underlay folded back at R_HEM - gap, then forward at R_HEM - 2 gap."""
    period = 2 * np.pi / pleats
    back = underlay / R_HEM  # the underlay's angle
    pts = []
    for k in range(pleats):
        a0 = k * period
        pts += [(R_HEM, a0 + s * period) for s in np.linspace(0, 1, per_face, endpoint=False)]
        pts += [(R_HEM - LAYER_GAP, a0 + period - s * back) for s in np.linspace(0, 1, per_fold, endpoint=False)]
        pts += [(R_HEM - 2 * LAYER_GAP, a0 + period - back + s * back)
                for s in np.linspace(0, 1, per_fold, endpoint=False)]
    return np.array([[r * np.cos(a), Y_HEM, r * np.sin(a)] for r, a in pts])


def pleated_cone(pleats: int = 12, underlay: float = 0.05, rows: int = 40):
    """(vertices (v, 3), faces (f, 3)): the skirt from waist to hem, y up, metres."""
    base = hem_curve(pleats, underlay)
    slope = (R_HEM - R_WAIST) / (Y_WAIST - Y_HEM)
    apex = np.array([0.0, Y_WAIST + R_WAIST / slope, 0.0])
    ts = np.linspace((apex[1] - Y_WAIST) / (apex[1] - Y_HEM), 1.0, rows)
    vertices = (apex + ts[:, None, None] * (base[None] - apex)).reshape(-1, 3)
    n = len(base)
    j, i = np.meshgrid(np.arange(rows - 1), np.arange(n), indexing="ij")
    a, b = (j * n + i).ravel(), (j * n + (i + 1) % n).ravel()
    faces = np.stack([np.stack([a, a + n, b], 1), np.stack([b, a + n, b + n], 1)], 1).reshape(-1, 3)
    return vertices, faces


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("out", type=Path)
    ap.add_argument("--pleats", type=int, default=12)
    ap.add_argument("--underlay", type=float, default=0.05, help="width of each pleat's underlay, metres")
    args = ap.parse_args()
    v, f = pleated_cone(args.pleats, args.underlay)
    with open(args.out, "w") as out:
        out.write("".join(f"v {x:.6f} {y:.6f} {z:.6f}\n" for x, y, z in v))
        out.write("".join(f"f {a + 1} {b + 1} {c + 1}\n" for a, b, c in f))
    print(f"wrote {args.out}: {len(v)} vertices, {len(f)} faces")


if __name__ == "__main__":
    main()
