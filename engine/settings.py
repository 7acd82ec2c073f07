"""The method's settings and everything said about each: the one place.

Each field of :class:`Settings` carries its schema entry (:class:`Setting`): the label
and help text the designer reads, the unit, the allowed range, the default and the step
that reads it. The window's settings dock, the command line's flags, the pipeline's
staleness rules and :func:`validate` all read :data:`SCHEMA`; none of them restates a
default or a range. ``from engine.model import Settings`` keeps working (model.py
imports it from here), and a design file's settings are the same JSON as before: the
fields, their order and their defaults are those of the dataclass.

Lengths are metres and shares plain fractions here; the window shows lengths in the
designer's unit and shares in percent. Why a default is what it is, where benchmarks
decided it, is in bench/RESULTS.md ("Settings defaults").
"""

from __future__ import annotations

import dataclasses
import math
import numbers
from dataclasses import dataclass, field
from typing import Any, Dict, Optional, Tuple

import numpy as np

from .errors import SettingsError

# The method's steps, in the order they run; a settings change makes the step that reads
# it and every later one stale.
DECOMPOSE, MATCH, FIT = "decompose", "match", "fit"
STEPS = (DECOMPOSE, MATCH, FIT)
STEP_TITLES = {DECOMPOSE: "Decompose", MATCH: "Find matches", FIT: "Fit panels"}

# segment_budget = 0 (the default): this many multi-patch groups flattened per candidate
# slot of the cap (engine.segments.candidates spends it). Garments whose groups mostly
# flatten stop well before it, so their results do not depend on it; it bounds garments
# whose groups nearly all fail (sharp pleats), which would otherwise flatten their whole
# pool of groups.
BUDGET_PER_SLOT = 3
ARAP_TOLERANCE = 1e-6  # the default of arap_tolerance (see there)

# Units of a setting. "share": a fraction (0.05 = 5%), shown in percent by the window;
# "m": a length in metres, shown in the window's unit.
PATCHES, SHARE, METRES, SECONDS = "patches", "share", "m", "s"


@dataclass(frozen=True)
class Setting:
    """One setting's schema entry. ``range`` is inclusive; ``increment`` and ``decimals``
    are the window's spin box step and precision in the engine's unit."""

    name: str
    kind: type  # bool, int or float
    default: Any
    label: str  # the designer's words; the window adds the unit of lengths and shares
    help: str  # what it does to the garments, why one would change it
    step: Optional[str]  # the step that reads it; None: only the exports
    unit: str = ""
    range: Optional[Tuple[float, float]] = None  # None for a switch
    increment: float = 1
    decimals: int = 0
    shown: bool = True  # an editor in the window's settings dock

    def range_text(self) -> str:
        """"2 to 500 patches", "0 to 5 as a share (0.10 = 10%)"."""
        if self.range is None:
            return "on or off"
        lo, hi = self.range
        text = f"{_number(lo)} to {_number(hi)}"
        if self.unit == SHARE:
            return text + " as a share (0.10 = 10%)"
        return f"{text} {self.unit}" if self.unit else text

    def default_text(self) -> str:
        if self.kind is bool:
            return "on" if self.default else "off"
        text = _number(self.default)
        return f"{text} {self.unit}" if self.unit in (METRES, SECONDS) else text

    def check(self, value: Any, who: Optional[str] = None) -> Any:
        """``value`` if this setting can take it, else SettingsError naming ``who`` (the
        field, or a command line flag), the value and the range."""
        # a flag reads as typed (--patches-a 1), a field as an assignment
        if not who:
            who = f"{self.name} ({self.label}) = "
        else:
            who += " " if who.startswith("-") else " = "
        if self.kind is bool:
            if not isinstance(value, (bool, np.bool_)):
                raise SettingsError(f"{who}{value!r}: give on or off (True or False)")
            return value
        ok = isinstance(value, numbers.Real) and not isinstance(value, bool) and math.isfinite(float(value))
        if ok and self.kind is int and not float(value).is_integer():
            ok = False
        if not ok:
            what = "a whole number" if self.kind is int else "a number"
            raise SettingsError(f"{who}{value!r}: give {what}, {self.range_text()}")
        lo, hi = self.range
        if not lo <= value <= hi:
            raise SettingsError(f"{who}{_number(value)}: use {self.range_text()}; the default is {self.default_text()}")
        return value

    def clamp(self, value: float) -> float:
        """``value`` moved into the range: a value converted from the window's unit may
        land a rounding error outside it."""
        if self.range is None:
            return value
        lo, hi = self.range
        return self.kind(min(max(value, lo), hi))


def _number(x: float) -> str:
    """0.05, 30, 1000000: never 1e+06 in a message."""
    return str(int(x)) if float(x).is_integer() else f"{x:g}"


def _setting(default, label: str, help: str, step: Optional[str], **meta) -> Any:
    return field(default=default, metadata={"setting": dict(label=label, help=help, step=step, **meta)})


@dataclass
class Settings:
    """Every setting of the method, with the paper's defaults where it gives them."""

    # 2 at least: one patch is the whole garment, which no region of the other garment can
    # share; 500 at most: the candidate search and the matching program grow with the count
    # faster than any gain in fit (the layout also refuses a count the mesh is too coarse for)
    patches_a: int = _setting(
        30, "Patches in garment A",
        "Garment A is first cut into this many small patches; the regions the garments share are built "
        "from them. More patches: finer regions, slower steps (20 to 60 is usual).",
        DECOMPOSE, unit=PATCHES, range=(2, 500))
    patches_b: int = _setting(
        30, "Patches in garment B",
        "Garment B is first cut into this many small patches; the regions the garments share are built "
        "from them. More patches: finer regions, slower steps (20 to 60 is usual).",
        DECOMPOSE, unit=PATCHES, range=(2, 500))
    # per-face stretch limit of a patch, both signs
    max_stretch: float = _setting(
        0.05, "Most stretch of a patch",
        "How much a patch may stretch or shrink when it is laid flat. Smaller: flatter patches that lie "
        "better on the fabric.",
        DECOMPOSE, unit=SHARE, range=(0.001, 0.5), increment=0.01, decimals=3)
    stretch_share: float = _setting(
        0.95, "Share within that stretch", "How much of each patch must stay within the stretch above.",
        DECOMPOSE, unit=SHARE, range=(0.5, 1.0), increment=0.01, decimals=2)
    symmetric: bool = _setting(
        False, "Cut both halves alike", "Cut the left and right halves of each garment the same way.",
        DECOMPOSE)
    # seam vertices slide along the surface onto smooth cut lines (layout/seam_smoothing.py)
    smooth_seams: bool = _setting(
        True, "Smooth cut lines",
        "Cut along smooth curves instead of following the zig-zag edges of the 3D model.", DECOMPOSE)
    segment_min: int = _setting(
        1, "Smallest region (patches)",
        "A region the garments may share is made of at least this many patches.",
        DECOMPOSE, unit=PATCHES, range=(1, 10))
    segment_max: int = _setting(
        6, "Largest region (patches)",
        "A region is made of at most this many patches. Larger: fewer, bigger panels, and a longer search.",
        DECOMPOSE, unit=PATCHES, range=(1, 10))
    candidate_cap: int = _setting(
        300, "Regions tried per garment",
        "How many candidate regions of each garment are compared. More: a better chance of good matches, "
        "and a longer search.",
        DECOMPOSE, range=(1, 100000), increment=10)
    # the work budget of the candidate search (engine.segments.candidates): groups that
    # fail the limits are replaced by the next ones only until it is spent
    segment_budget: int = _setting(
        0, "Regions flattened at most",
        "How many groups of patches the search for regions may flatten before it stops "
        f"(0: {BUDGET_PER_SLOT} x the regions tried). Larger: a longer search on garments whose regions "
        "rarely lie flat.",
        DECOMPOSE, range=(0, 1000000), increment=100)
    # a bound for very large meshes, where the search takes minutes; high enough that the
    # bundled and shared garments' results never depend on the machine's speed
    segment_time_limit: float = _setting(
        120.0, "Region search time limit (s)",
        "How many seconds the search for regions of one garment may take after its single patches "
        "(0: no limit).",
        DECOMPOSE, unit=SECONDS, range=(0.0, 3600.0), increment=10.0)
    # area-weighted mean |log(A2D/A3D)| of a kept segment
    max_distortion: float = _setting(
        0.08, "Most flattening change",
        "How much a region's area may change, on average, when it is laid flat. Regions that change more "
        "are not used.",
        DECOMPOSE, unit=SHARE, range=(0.001, 1.0), increment=0.01, decimals=3)
    # worst per-face stretch of a kept segment
    max_compression: float = _setting(
        -0.12, "Most squeeze of a region",
        "How much any part of a region may be squeezed when it is laid flat (a negative number: -12 means "
        "squeezed by 12%).",
        DECOMPOSE, unit=SHARE, range=(-1.0, 0.0), increment=0.01, decimals=3)
    # share of a region's 3D area on sharp folds that may break the two worst-face limits
    # above (flipped over in 2D, or squeezed past max_compression) and still pass: the few
    # faces of a pressed crease (pleats, folds) that no flattening lays flat, where the
    # fabric is folded anyway (engine.segments.shortfall). Faces off the folds and an
    # outline that crosses itself always fail. 0: every face must meet them (the paper)
    fold_allowance: float = _setting(
        0.03, "Area let off at folds",
        "How much of a region may flip over or be squeezed past the limit above when it is laid flat, "
        "where it lies on a sharp crease (pleats, folds); the fabric is folded there anyway. 0: no part "
        "of a region may.",
        DECOMPOSE, unit=SHARE, range=(0.0, 0.25), increment=0.01, decimals=3)
    # ARAP of a candidate region stops when an iteration gains less than this (the energy's
    # drop over the area: engine.geometry.flatten._Arap.run). Only regions that then fail
    # the limits above by more than more iterations could change (segments/shortfall.hopeless)
    # keep that flattening; the others get all 30 iterations, so the candidates kept are
    # the same as at 0 (always 30 iterations), to the last bit
    arap_tolerance: float = _setting(
        ARAP_TOLERANCE, "Flattening convergence",
        "Flattening a region that clearly fails the flattening limits stops when a step improves it by less "
        "than this (0: always 30 steps). The regions kept are flattened in full either way.",
        DECOMPOSE, range=(0.0, 0.001), increment=0.0000001, decimals=8, shown=False)
    # with arap_tolerance: the regions kept stop at convergence too, unless near the limits
    # (geometry.flatten.near_limits): a faster search, with flattenings within about 0.0005
    # of distortion of the full ones; the panel fit downstream then moves R_A and D_p by
    # about as much as it does on rounding-level changes (bench/RESULTS.md "Segments speed")
    arap_converged_candidates: bool = _setting(
        False, "Faster region flattening",
        "Also stop flattening the regions kept once a step improves them by less than the flattening "
        "convergence: a faster search whose regions are a little further from the best flattening.",
        DECOMPOSE, shown=False)
    # weight of the coarse (corner) turning distance
    lam: float = _setting(
        0.2, "Weight of corners",
        "When comparing two regions: how much the places of their corners count, next to the shape of "
        "their outlines.",
        MATCH, range=(0.0, 10.0), increment=0.05, decimals=3)
    # weight of the scale penalty
    beta: float = _setting(
        1.0, "Weight of size difference",
        "When comparing two regions: how much a difference in their sizes counts against sharing them.",
        MATCH, range=(0.0, 100.0), increment=0.1, decimals=3)
    allow_mirror: bool = _setting(
        True, "Panels may be turned over",
        "The fabric looks the same on both sides, so a panel may be cut face down.", MATCH)
    # weight of the segments' misfit to a simple panel in the matching cost (matching/cost.py;
    # 0 = the paper's objective, D alone). Higher covers more with more, smaller panels and
    # is harder to prove; much lower lets the real pairs' coverage (R_A) drop under 0.95
    w_misfit: float = _setting(
        7.0, "Preference for simple panels",
        "How strongly regions that make a simple four- or five-sided panel are preferred. 0: only how "
        "alike the two regions are counts.",
        MATCH, range=(0.0, 100.0), increment=0.25, decimals=2)
    # the integer program's time limit
    time_limit: float = _setting(
        60.0, "Search time limit (s)",
        "Find matches stops after this many seconds and keeps the best matches found so far.",
        MATCH, unit=SECONDS, range=(1.0, 3600.0), increment=5.0)
    # weight of the gap term in panel fitting (per unit area ratio) for a region of average
    # size; larger regions weigh more, smaller less (panels/gap_weights.py). Against the
    # oversize term (engine.panels.energy.EXCESS_WEIGHT = 1) the default trades coverage
    # (R_A) for fit (D_p) about evenly; twice as much swamps the shape terms and panels grow
    # well past their regions
    w_gap: float = _setting(
        5.0, "Weight of uncovered fabric",
        "How much fabric left uncovered by a panel counts against its excess. Higher: panels cover more "
        "of their regions and carry more excess.",
        FIT, range=(0.0, 1000.0), increment=1.0, decimals=2)
    # most mean oversize of the panels over their regions, D_p - 1 (panels/oversize.py):
    # above it, panels are refitted leaner where that costs the least coverage. The default
    # is the fabric a tailor can fold in as seam allowance on average; 1 or more: no limit
    # in practice (a panel twice its region)
    max_oversize: float = _setting(
        0.10, "Most panel excess",
        "How much larger than their regions the panels may be, on average; above it the panels are made "
        "leaner. The excess is folded in as seam allowance.",
        FIT, unit=SHARE, range=(0.0, 5.0), increment=0.01, decimals=2)
    # weight of E_reach in panel fitting (panels/energy.py): the regions' seam edges that lie
    # beyond the sewing line's reach outside the panel, so each garment's seams can be sewn
    # on its own lines; 0 = the paper's energy. Much higher and the oversize pass has to
    # lean the panels, costing coverage
    w_reach: float = _setting(
        0.25, "Weight of seam lines",
        "How strongly panels are fitted so that each garment's seams can be sewn along its own seam "
        "lines. 0: seam lines are not considered.",
        FIT, range=(0.0, 100.0), increment=0.1, decimals=2)
    min_edge: float = _setting(
        0.03, "Shortest panel edge", "Panel edges shorter than this are merged away, so every edge can be sewn.",
        FIT, unit=METRES, range=(0.0, 1.0), increment=0.005, decimals=3)
    # Nelder-Mead iterations per panel fitting run
    fit_iterations: int = _setting(
        300, "Fitting iterations per panel", "How long the fit of each panel may refine it.",
        FIT, range=(1, 100000), shown=False)
    # 0: the fit starts from the best of several candidate panels instead, which is as good
    # and several times faster
    fit_restarts: int = _setting(
        0, "Fitting restarts per panel",
        "Extra fits of each panel from jittered starts, per corner count (0: start from the best of "
        "several candidate panels).",
        FIT, range=(0, 100), shown=False)
    # the fit reads it too: it sets how far the sewing lines reach
    seam_allowance: float = _setting(
        0.01, "Seam allowance",
        "Added around each piece, beyond its sewing line: in the cutting templates, and Fit panels takes "
        "it into account.",
        FIT, unit=METRES, range=(0.0, 0.05), increment=0.001, decimals=3)
    # how far past the panel's edge (beyond half the allowance) a piece may be extended so
    # each garment's sewing line stays on the garment's own seam line; the cut line bulges
    # there (engine.assembly.sewing), which costs a little fabric. 0 = the paper's simple
    # panels, the seam lines cut short and listed as gaps
    seam_extension: float = _setting(
        0.02, "Seam line extension",
        "How far a piece may reach past its panel's edge so that each garment's sewing line stays on that "
        "garment's own seam line; the cut line bulges there. 0: simple panels, with the gaps listed instead.",
        FIT, unit=METRES, range=(0.0, 0.1), increment=0.001, decimals=3)


SCHEMA: Dict[str, Setting] = {
    f.name: Setting(name=f.name, kind=type(f.default), default=f.default, **f.metadata["setting"])
    for f in dataclasses.fields(Settings)
}

# The settings each step reads.
STEP_SETTINGS: Dict[str, Tuple[str, ...]] = {
    step: tuple(name for name, s in SCHEMA.items() if s.step == step) for step in STEPS
}


def check_setting(name: str, value: Any, who: Optional[str] = None) -> Any:
    """``value`` if setting ``name`` can take it, else SettingsError (see Setting.check)."""
    return SCHEMA[name].check(value, who)


def validate(settings: Settings, step: Optional[str] = None) -> Settings:
    """``settings`` if every setting (or every one ``step`` reads) is in its range, else
    SettingsError naming the first one that is not."""
    for name, spec in SCHEMA.items():
        if step is None or spec.step == step:
            spec.check(getattr(settings, name))
    if (step is None or step == DECOMPOSE) and settings.segment_min > settings.segment_max:
        lo, hi = SCHEMA["segment_min"], SCHEMA["segment_max"]
        raise SettingsError(
            f"{lo.label} ({settings.segment_min}) is more than {hi.label} ({settings.segment_max}): no region "
            f"could be made. Lower the first or raise the second.")
    return settings
