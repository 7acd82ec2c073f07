"""What an export is asked to do and what it reports back.

Every length here is in millimetres (the tailor's unit), except ``seam_allowance_m``
which follows the model's metres. Paper sizes are (width, height) portrait, in mm.
"""

from __future__ import annotations

import re
from dataclasses import dataclass, field
from typing import Any, Callable, Dict, List, Optional, Tuple, Union

import numpy as np

from ..errors import SettingsError
from ..settings import SCHEMA

PAPERS_MM: Dict[str, Tuple[float, float]] = {
    "a4": (210.0, 297.0),
    "letter": (215.9, 279.4),
    "a3": (297.0, 420.0),
    "a0": (841.0, 1189.0),
}


@dataclass
class Reconstruction:
    """A reconstructed garment for the assembly sheet's picture.

    vertices: (n, 3) float metres, y up; faces: (m, 3) int; face_panel: (m,) int, the
    Panel.id each face is cut from (-1 for faces no panel covers). note: for the export's
    notes, why the picture is not what it should be (a remeshed garment's full mesh that
    could not be read again), "" when it is.
    """

    vertices: np.ndarray
    faces: np.ndarray
    face_panel: np.ndarray
    note: str = ""


# A reconstruction source: per garment "A"/"B" either a Reconstruction, a
# (vertices, faces, face_panel) tuple, or a callable garment -> one of those (or None).
ReconstructionSource = Union[
    Dict[str, Union[Reconstruction, tuple]], Callable[[str], Optional[Union[Reconstruction, tuple]]]
]


@dataclass
class ExportOptions:
    paper: str = "a4"  # a4 | letter | a3 | a0 | "WxH" in mm
    landscape: bool = False
    margin_mm: float = 10.0
    overlap_mm: float = 10.0  # glue strip between tiled pages
    seam_allowance_m: Optional[float] = None  # None: design.settings.seam_allowance
    fabric: str = "main fabric"
    fabric_width_mm: float = 1500.0
    marker_gap_mm: float = 10.0
    marker_seconds: float = 20.0  # sparrow's nesting time for the marker; 0: bottom-left fill only (instant)
    allow_mirror: Optional[bool] = None  # None: design.settings.allow_mirror
    scale_x: float = 1.0  # printer correction: multiply everything drawn along x
    scale_y: float = 1.0
    sheet: str = "auto"  # pdf-sheet: a0 | roll914 | roll610 | auto (A0 if it fits, else roll)
    dxf_version: str = "R12"  # R12 (oldest readers) or R2000 (writes $INSUNITS = mm)
    ease_flag: float = 0.03  # seams whose lengths differ by more than this are flagged
    reconstruction: Optional[ReconstructionSource] = None
    title: str = ""

    def paper_size_mm(self) -> Tuple[float, float]:
        """(width, height) of the paper as it lies: named papers are portrait unless
        ``landscape``; a custom WxH lies as given, ``landscape`` turning it wide."""
        w, h = parse_paper(self.paper)
        if self.landscape:
            return max(w, h), min(w, h)
        return (min(w, h), max(w, h)) if self.paper.strip().lower() in PAPERS_MM else (w, h)

    def validate(self) -> None:
        for name in ("scale_x", "scale_y"):
            v = getattr(self, name)
            if not (0.8 <= v <= 1.2):
                raise SettingsError(
                    f"{name.replace('_', '-')} {v}: a printer correction factor must lie between 0.8 and 1.2 "
                    "(measure the printed 10 cm square and use 100 / measured mm)."
                )
        w, h = self.paper_size_mm()
        if self.margin_mm < 0 or 2 * self.margin_mm + 3 * self.overlap_mm >= min(w, h):
            raise SettingsError(f"margin {self.margin_mm} mm leaves no room on a {w:.0f} x {h:.0f} mm page.")
        lo, hi = SCHEMA["seam_allowance"].range  # the design's setting and this override: one range
        if self.seam_allowance_m is not None and not (lo <= self.seam_allowance_m <= hi):
            raise SettingsError(f"seam allowance {self.seam_allowance_m * 100:g} cm: "
                                f"use {lo * 100:g} to {hi * 100:g} cm.")
        if self.fabric_width_mm < 200:
            raise SettingsError(f"fabric width {self.fabric_width_mm / 10:g} cm is too narrow (rolls are 60-180 cm).")
        if not (0.0 <= self.marker_seconds <= 3600.0):
            raise SettingsError(f"marker time {self.marker_seconds:g} s: use 0 (instant bottom-left fill) to 3600 s.")
        if self.dxf_version not in ("R12", "R2000"):
            raise SettingsError(f"DXF version {self.dxf_version}: use R12 or R2000.")


def parse_paper(text: str) -> Tuple[float, float]:
    """'a4' | 'letter' | 'a3' | 'a0' | '600x900' (mm) -> (w, h) mm."""
    key = text.strip().lower()
    if key in PAPERS_MM:
        return PAPERS_MM[key]
    m = re.fullmatch(r"(\d+(?:\.\d+)?)\s*[x*]\s*(\d+(?:\.\d+)?)(?:\s*mm)?", key)
    if not m:
        raise SettingsError(f"paper '{text}': use a4, letter, a3, a0 or a size in mm such as 600x900.")
    w, h = float(m.group(1)), float(m.group(2))
    if min(w, h) < 100 or max(w, h) > 5000:
        raise SettingsError(f"paper {w:g} x {h:g} mm: sizes from 100 mm to 5000 mm are supported.")
    return w, h


@dataclass
class ExportResult:
    fmt: str
    paths: List[str]
    pages: int = 0
    page_size_mm: Tuple[float, float] = (0.0, 0.0)
    fabric_length_mm: Optional[float] = None
    utilisation: Optional[float] = None
    notes: List[str] = field(default_factory=list)
    details: Dict[str, Any] = field(default_factory=dict)
