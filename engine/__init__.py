"""Reconfigurable garment design engine.

A pure-Python library (no Qt, no pyvista) that implements He, Tang, Chen & Song,
"Computational Reconfigurable Garments": patch layout, candidate segments, seam-aware
turning distance, the matching integer program, shared panel fitting, reconstruction,
measures and exports. Everything is in metres; the 3D vertical (+y) is the grainline.
"""

__version__ = "0.1.0"
