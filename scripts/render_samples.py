"""Render garments front and side to PNG files so a person can look at them.

Usage: xvfb-run -a .venv/bin/python scripts/render_samples.py [TYPE|skirt ...] [--out /tmp]
Writes <out>/samples_<type>.png (front and side view side by side). Needs pyvista,
which the engine itself never imports.
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

import numpy as np
import pyvista as pv

sys.path.insert(0, str(Path(__file__).resolve().parent.parent))
from engine.samples import PAIR_STYLE, garment_types, make_garment  # noqa: E402


def render(kind: str, out: Path) -> Path:
    # "skirt" is the bundled pair's skirt, a flared mini skirt.
    g = make_garment("straight_skirt", **PAIR_STYLE["straight_skirt"]) if kind == "skirt" else make_garment(kind)
    faces = np.column_stack([np.full(len(g.faces), 3), g.faces]).ravel()
    mesh = pv.PolyData(g.vertices, faces)
    p = pv.Plotter(off_screen=True, shape=(1, 3), window_size=(1500, 700))
    views = [((0, 0, 1), "front"), ((1, 0, 0), "side"), ((0.6, 0.5, 0.8), "3/4")]
    for i, (direction, label) in enumerate(views):
        p.subplot(0, i)
        p.add_mesh(mesh, color="#c9a0dc", show_edges=True, edge_color="#604070", line_width=0.3, smooth_shading=True)
        c = np.array(mesh.center)
        p.camera.position = tuple(c + 3.0 * np.array(direction))
        p.camera.focal_point = tuple(c)
        p.camera.up = (0, 1, 0)
        p.reset_camera()
        p.add_text(f"{kind} {label}  {g.n_faces} faces  {g.area():.3f} m2", font_size=9)
    path = out / f"samples_{kind}.png"
    p.screenshot(str(path))
    p.close()
    return path


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__)
    ap.add_argument("types", nargs="*")
    ap.add_argument("--out", default="/tmp")
    args = ap.parse_args()
    for kind in args.types or garment_types() + ["skirt"]:
        print(render(kind, Path(args.out)))


if __name__ == "__main__":
    main()
