"""The tailor's exports: tiled and single-sheet PDF templates, SVG, DXF (AAMA layers),
assembly sheets and the fabric marker. Entry point: :func:`export_design`."""

from .options import ExportOptions, ExportResult, Reconstruction
from .dispatch import FORMATS, export_design

__all__ = ["ExportOptions", "ExportResult", "Reconstruction", "FORMATS", "export_design"]
