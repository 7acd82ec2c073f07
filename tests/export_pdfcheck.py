"""Reading exported PDFs back for the export tests: the path geometry of a page's content
stream (pypdf gives the stream; the path operators are parsed here), and rasterising
pages with pdftoppm."""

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
    ``cm`` only around text, so no current-matrix tracking is needed."""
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
