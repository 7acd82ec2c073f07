"""The reconfig desktop application (PySide6 + pyvista).

The engine (``engine/``) is the model and knows nothing of Qt; this package only shows
engine results and sends the designer's actions back as new, immutable designs.
"""
