"""Reading exported PDFs back for the export tests: the path geometry of a page's content
stream (pypdf gives the stream; the path operators are parsed here), and rasterising
pages with pdftoppm, which applies every transform the PDF holds (so a square measured
on the raster checks what a printer prints, not only the path coordinates)."""

from __future__ import annotations

import re
import shutil
import subprocess
from pathlib import Path
from typing import List, Tuple

import numpy as np
import pytest
from pypdf import PdfReader

PT_PER_MM = 72.0 / 25.4
_TOKEN = re.compile(rb"\((?:\\.|[^\\)])*\)|[-+]?\d*\.\d+|[-+]?\d+|/[^\s/\[\]()<>]+|[A-Za-z*'\"]+|\[|\]")


def page_paths(page) -> List[Tuple[np.ndarray, bool, str]]:
    """[(points (n, 2) pt, closed, painting operator)] for every path on ``page``.

    Paths are taken in page space: the exports transform path points themselves and use
    ``cm`` only around text, so no current-matrix tracking is needed (an assumption that
    test_export_pdf_tiled checks on rasterised pages: :func:`raster_squares`)."""
    data = page.get_contents().get_data()
    stack: List[float] = []
    out = []
    cur: List[Tuple[float, float]] = []
    closed = False
    for tok in _TOKEN.findall(data):
        if re.fullmatch(rb"[-+]?(\d*\.\d+|\d+)", tok):
            stack.append(float(tok))
            continue
        op = tok.decode("latin-1")
        if op == "m":
            cur, closed = [(stack[-2], stack[-1])], False
        elif op == "l":
            cur.append((stack[-2], stack[-1]))
        elif op == "re":
            x, y, w, h = stack[-4:]
            cur, closed = [(x, y), (x + w, y), (x + w, y + h), (x, y + h)], True
        elif op == "h":
            closed = True
        elif op in ("S", "s", "f", "F", "f*", "B", "B*", "b", "n"):
            if cur:
                out.append((np.array(cur), closed or op in ("s", "b", "f", "f*", "F"), op))
            cur = []
        if op not in ("[", "]"):
            stack = []
    return out


def squares(page, side_mm: float, tol_mm: float = 1.0) -> List[Tuple[float, float]]:
    """(width mm, height mm) of the closed stroked 4-point paths about ``side_mm`` square."""
    out = []
    for pts, closed, op in page_paths(page):
        if len(pts) == 4 and closed and op in ("S", "s"):
            w = (pts[:, 0].max() - pts[:, 0].min()) / PT_PER_MM
            h = (pts[:, 1].max() - pts[:, 1].min()) / PT_PER_MM
            if abs(w - side_mm) < side_mm * 0.1 and abs(h - side_mm) < side_mm * 0.1:
                out.append((w, h))
    return out


def triangles(page) -> List[np.ndarray]:
    """Filled 3-point paths (alignment marks and arrow heads), points in mm."""
    return [pts / PT_PER_MM for pts, closed, op in page_paths(page) if len(pts) == 3 and op in ("f", "F", "f*")]


def page_size_mm(page) -> Tuple[float, float]:
    box = page.mediabox
    return float(box.width) / PT_PER_MM, float(box.height) / PT_PER_MM


def need_pdftoppm() -> str:
    exe = shutil.which("pdftoppm")
    if exe is None:
        pytest.skip("pdftoppm (poppler-utils) is not installed: cannot rasterise PDFs")
    return exe


def rasterise(pdf: Path, dpi: int, out_dir: Path) -> List[np.ndarray]:
    """Every page as a (h, w) uint8 grey image, in page order. Vector antialiasing is off
    so a line thinner than a pixel still sets whole pixels, whatever its sub-pixel phase
    (two renderings of one line then agree)."""
    exe = need_pdftoppm()
    prefix = out_dir / (pdf.stem + f"-{dpi}")
    subprocess.run([exe, "-r", str(dpi), "-gray", "-aaVector", "no", "-png", str(pdf), str(prefix)],
                   check=True, capture_output=True)
    from PIL import Image

    files = sorted(out_dir.glob(prefix.name + "-*.png"), key=lambda p: int(p.stem.rsplit("-", 1)[1]))
    return [np.asarray(Image.open(f).convert("L")) for f in files]


def rasterise_page(pdf: Path, page_no: int, dpi: int, out_dir: Path) -> np.ndarray:
    """PDF page ``page_no`` (1-based) as a (h, w) uint8 grey image at ``dpi``."""
    exe = need_pdftoppm()
    prefix = out_dir / (pdf.stem + f"-p{page_no}-{dpi}")
    subprocess.run([exe, "-r", str(dpi), "-gray", "-aaVector", "no", "-png", "-singlefile",
                    "-f", str(page_no), "-l", str(page_no), str(pdf), str(prefix)], check=True, capture_output=True)
    from PIL import Image

    return np.asarray(Image.open(prefix.with_suffix(".png")).convert("L"))


def _raster_lines(dark: np.ndarray, lo: float, hi: float) -> List[Tuple[float, int, int]]:
    """Horizontal lines of ``dark``: runs between ``lo`` and ``hi`` pixels long, merged
    across adjacent rows with the same ends; [(centre row, first column, end column)]."""
    groups: List[dict] = []
    for r in range(dark.shape[0]):
        d = np.diff(np.r_[0, dark[r].astype(np.int8), 0])
        starts, ends = np.flatnonzero(d == 1), np.flatnonzero(d == -1)
        ok = (ends - starts >= lo) & (ends - starts <= hi)
        for s, e in zip(starts[ok], ends[ok]):
            for g in groups:
                if r - g["last"] <= 1 and abs(s - g["s"]) <= 3 and abs(e - g["e"]) <= 3:
                    g["rows"].append(r)
                    g["last"] = r
                    break
            else:
                groups.append({"rows": [r], "last": r, "s": int(s), "e": int(e)})
    return [(float(np.mean(g["rows"])), g["s"], g["e"]) for g in groups]


def raster_squares(img: np.ndarray, dpi: int, lo_mm: float = 80.0, hi_mm: float = 120.0) -> List[Tuple[float, float]]:
    """(width mm, height mm) of the square outlines printed on a rasterised page, measured
    between the centres of their opposite sides: two horizontal and two vertical dark
    lines between ``lo_mm`` and ``hi_mm`` long whose ends meet at the four corners."""
    px = dpi / 25.4
    dark = np.asarray(img) < 128
    lo, hi = lo_mm * px, hi_mm * px
    rows = _raster_lines(dark, lo, hi)  # (y, x0, x1)
    cols = _raster_lines(dark.T, lo, hi)  # (x, y0, y1)
    near = 0.5 * px  # a line's end lies half its width (0.15 mm) past the other line's centre
    out = []
    for i, (ya, xa0, xa1) in enumerate(rows):
        for yb, xb0, xb1 in rows[i + 1:]:
            if abs(xa0 - xb0) > 3 or abs(xa1 - xb1) > 3:
                continue
            y0, y1 = min(ya, yb), max(ya, yb)
            sides = [x for x, c0, c1 in cols if abs(c0 - y0) < near and abs(c1 - y1) < near]
            left = [x for x in sides if abs(x - xa0) < near]
            right = [x for x in sides if abs(x - xa1) < near]
            if left and right:
                out.append(((min(right, key=lambda x: abs(x - xa1)) - min(left, key=lambda x: abs(x - xa0))) / px,
                            (y1 - y0) / px))
    return out


def read(pdf: Path) -> PdfReader:
    return PdfReader(str(pdf))


def page_texts(page) -> List[Tuple[str, float, float]]:
    """[(text, x mm, y mm)] of each text run on the page, at its start point."""
    out = []

    def visit(text, cm, tm, font, size):
        if text.strip():
            x = tm[4] * cm[0] + tm[5] * cm[2] + cm[4]
            y = tm[4] * cm[1] + tm[5] * cm[3] + cm[5]
            out.append((text.strip(), x / PT_PER_MM, y / PT_PER_MM))

    page.extract_text(visitor_text=visit)
    return out
