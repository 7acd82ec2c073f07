"""The one place that knows which engine functions exist yet.

The engine is written in parallel with the application; looking functions up here, at
call time, lets the window enable exactly the steps the installed engine can run and
say plainly which ones it cannot, instead of failing at import.
"""

from __future__ import annotations

import importlib
from typing import Callable, Optional

from engine.model import Design, Garment, Settings


def _module(name: str):
    try:
        return importlib.import_module(name)
    except ImportError:
        return None


def function(module: str, name: str) -> Optional[Callable]:
    """``module.name`` if the engine has it, else None."""
    mod = _module(module)
    return getattr(mod, name, None) if mod is not None else None


def pipeline(name: str) -> Optional[Callable]:
    return function("engine.pipeline", name)


def has(name: str) -> bool:
    return pipeline(name) is not None


def new_design(garment_a: Garment, garment_b: Garment, settings: Optional[Settings] = None) -> Design:
    fn = pipeline("new_design")
    if fn is not None:
        return fn(garment_a, garment_b, settings)
    # Design is a plain dataclass: building it directly is what new_design does.
    return Design(garment_a=garment_a, garment_b=garment_b, settings=settings or Settings())


def exporter() -> Optional[Callable]:
    """The engine's ``export_design(design, fmt, path, options)``, when it exists."""
    return function("engine.export", "export_design")


def export_formats() -> tuple:
    formats = function("engine.export", "FORMATS")
    return tuple(formats) if formats else ()


def export_options(**kwargs):
    cls = function("engine.export", "ExportOptions")
    return cls(**kwargs) if cls is not None else None
