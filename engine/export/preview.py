"""``preview.png``: both garments rebuilt from the panels, front and back, with each panel
in the same colour and label in both garments."""

from __future__ import annotations

import os
from typing import Dict

from PIL import Image, ImageDraw

from .render import _font, panel_colour, render_garment
from ..model import Design


def render_preview(design: Design, reconstructions: Dict[str, object], path: str | os.PathLike,
                   size=(420, 520)) -> None:
    """Write the preview. ``reconstructions``: {"A": r, "B": r}, each with vertices (n, 3),
    faces (m, 3) and face_panel (m,) (see engine.panels.reconstruct.ReconstructedGarment)."""
    labels = {p.id: p.label for p in design.panels}
    colours = {pid: panel_colour(i) for i, pid in enumerate(sorted(labels))}
    rows = []
    for side in ("A", "B"):
        r = reconstructions[side]
        img = render_garment(r.vertices, r.faces, r.face_panel, labels, size=size, colours=colours)
        garment = design.garment_a if side == "A" else design.garment_b
        head = Image.new("RGB", (img.width, 36), "white")
        ImageDraw.Draw(head).text((12, 18), f"Garment {side}: {garment.name}", fill="black", font=_font(22), anchor="lm")
        rows.append((head, img))
    w = max(img.width for _, img in rows)
    h = sum(head.height + img.height for head, img in rows)
    out = Image.new("RGB", (w, h), "white")
    y = 0
    for head, img in rows:
        out.paste(head, (0, y))
        out.paste(img, (0, y + head.height))
        y += head.height + img.height
    out.save(path)
