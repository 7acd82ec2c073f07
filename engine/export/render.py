"""A picture of a reconstructed garment, front and back, drawn with PIL: orthographic
views, painter's algorithm (faces sorted far to near), flat shading, one colour per panel
and each panel's label where the panel is seen. No 3D library is needed."""

from __future__ import annotations

from typing import Dict, Optional, Tuple

import numpy as np
from PIL import Image, ImageDraw, ImageFont

PALETTE = [
    (141, 184, 229), (246, 178, 107), (147, 212, 140), (232, 140, 140), (190, 160, 222),
    (200, 170, 140), (240, 170, 210), (180, 180, 180), (215, 215, 120), (120, 210, 210),
    (170, 200, 110), (250, 210, 130), (160, 180, 250), (230, 150, 110), (140, 200, 180),
]
LIGHT = np.array([-0.35, 0.45, 0.82])  # from the upper left, in front of the viewer


def panel_colour(index: int) -> Tuple[int, int, int]:
    return PALETTE[index % len(PALETTE)]


def _font(size: int):
    try:
        return ImageFont.load_default(size=size)
    except TypeError:  # Pillow < 10.1 has one bitmap size
        return ImageFont.load_default()


def view_bounds(vertices: np.ndarray, back: bool) -> Tuple[float, float, float, float]:
    """(x0, y0, x1, y1) of the vertices (n, 3) as one view sees them."""
    v = np.asarray(vertices, float)
    x = v[:, 0] * (-1.0 if back else 1.0)
    return float(x.min()), float(v[:, 1].min()), float(x.max()), float(v[:, 1].max())


def to_pixels(points: np.ndarray, back: bool, size: Tuple[int, int],
              bounds: Tuple[float, float, float, float]) -> np.ndarray:
    """(n, 3) garment points -> (n, 2) pixel positions in a view of ``size`` (w, h) framing
    ``bounds`` (what render_view draws, so marks can be drawn over its picture)."""
    p = np.asarray(points, float)
    w, h = size
    x0, y0, x1, y1 = bounds
    k = 0.9 * min(w / max(x1 - x0, 1e-9), h / max(y1 - y0, 1e-9))
    cx, cy = (x0 + x1) / 2, (y0 + y1) / 2
    x = p[:, 0] * (-1.0 if back else 1.0)
    return np.column_stack([(x - cx) * k + w / 2, h / 2 - (p[:, 1] - cy) * k])


def garment_span(vertices: np.ndarray) -> Tuple[float, float, float, float]:
    """The bounds render_garment frames both views with (so front and back match)."""
    v = np.asarray(vertices, float)
    return (min(v[:, 0].min(), -v[:, 0].max()), v[:, 1].min(), max(v[:, 0].max(), -v[:, 0].min()), v[:, 1].max())


def render_view(vertices: np.ndarray, faces: np.ndarray, face_panel: np.ndarray, back: bool,
                colours: Dict[int, Tuple[int, int, int]], labels: Dict[int, str],
                size: Tuple[int, int], bounds: Optional[Tuple[float, float, float, float]] = None) -> Image.Image:
    """One orthographic view, (w, h) pixels. vertices (n, 3), y up, front faces +z;
    faces (m, 3); face_panel (m,) panel id or -1. The back view looks along +z with x
    mirrored, as if walking round the garment."""
    v = np.asarray(vertices, float)
    f = np.asarray(faces, int)
    fp = np.asarray(face_panel, int)
    sx = -1.0 if back else 1.0
    depth = v[:, 2] * (-1.0 if back else 1.0)  # larger = nearer the viewer
    w, h = size
    px = to_pixels(v, back, size, bounds or view_bounds(v, back))
    tri = v[f]
    n = np.cross(tri[:, 1] - tri[:, 0], tri[:, 2] - tri[:, 0])
    n /= np.maximum(np.linalg.norm(n, axis=1, keepdims=True), 1e-12)
    light = LIGHT * np.array([sx, 1.0, -1.0 if back else 1.0])
    shade = 0.45 + 0.55 * np.abs(n @ light)  # two-sided: a garment is seen inside and out
    order = np.argsort(depth[f].mean(axis=1))  # far first
    img = Image.new("RGB", (w, h), "white")
    ids = Image.new("I", (w, h), -1)
    draw, did = ImageDraw.Draw(img), ImageDraw.Draw(ids)
    for i in order:
        base = colours.get(int(fp[i]), (215, 215, 215))
        c = tuple(int(min(255, ch * shade[i])) for ch in base)
        poly = [tuple(p) for p in px[f[i]]]
        draw.polygon(poly, fill=c, outline=c)
        did.polygon(poly, fill=int(fp[i]))
    # labels where each panel is actually seen: the visible pixel nearest its centre
    seen = np.asarray(ids)
    font = _font(max(12, h // 22))
    t2 = px[f]
    area = 0.5 * np.abs((t2[:, 1, 0] - t2[:, 0, 0]) * (t2[:, 2, 1] - t2[:, 0, 1])
                        - (t2[:, 2, 0] - t2[:, 0, 0]) * (t2[:, 1, 1] - t2[:, 0, 1]))
    for pid, text in labels.items():
        ys, xs = np.nonzero(seen == pid)
        # a panel seen only edge-on (a sliver at the side) gets no label in this view
        if len(xs) < max(60, 0.2 * area[fp == pid].sum()):
            continue
        mx, my = xs.mean(), ys.mean()
        j = int(np.argmin((xs - mx) ** 2 + (ys - my) ** 2))
        draw.text((int(xs[j]), int(ys[j])), text, fill="black", font=font, anchor="mm",
                  stroke_width=3, stroke_fill="white")
    return img


def render_garment(vertices, faces, face_panel, labels: Dict[int, str], size: Tuple[int, int] = (600, 700),
                   colours: Optional[Dict[int, Tuple[int, int, int]]] = None) -> Image.Image:
    """Front and back side by side with captions: an image (2w, h + caption)."""
    ids = sorted(labels)
    colours = colours or {pid: panel_colour(i) for i, pid in enumerate(ids)}
    v = np.asarray(vertices, float)
    span = garment_span(v)
    w, h = size
    out = Image.new("RGB", (2 * w, h + 40), "white")
    font = _font(24)
    d = ImageDraw.Draw(out)
    for j, back in enumerate((False, True)):
        out.paste(render_view(v, faces, face_panel, back, colours, labels, (w, h), span), (j * w, 40))
        d.text((j * w + w // 2, 20), "back" if back else "front", fill="black", font=font, anchor="mm")
    return out
