"""The frozen build's stand-in for VTK's ``vtk`` module.

The real ``vtk.py`` is ``from vtkmodules.all import *``: all ~150 VTK modules, several
hundred MB, most of which the application never touches (web, parallel IO, VR...). The
build bundles the VTK modules pyvista can load (packaging/hooks/hook-pyvista.py) and
this module re-exports every one of them, so ``vtk.vtkCellPicker`` and friends work as
in the source tree. PyInstaller finds this file first (``pathex`` in reconfig.spec);
running from source, the real ``vtk`` is used.
"""

import importlib as _importlib
import os as _os

import vtkmodules as _vtkmodules


def _bundled_modules():
    names = set()
    for folder in _vtkmodules.__path__:
        try:
            entries = _os.listdir(folder)
        except OSError:
            continue
        for entry in entries:
            if entry.startswith("vtk") and entry.endswith((".so", ".pyd")):
                names.add(entry.split(".", 1)[0])
    return sorted(names)


_MODULES = _bundled_modules()
for _name in _MODULES:
    try:
        _mod = _importlib.import_module("vtkmodules." + _name)
    except ImportError:  # a module whose libraries were left out: skip it, as vtk.py cannot
        continue
    globals().update({k: v for k, v in vars(_mod).items() if not k.startswith("_")})
del _name


def __getattr__(name):
    raise AttributeError(
        f"vtk.{name} is not in this build of reconfig: add the vtkmodules module that defines "
        f"it to VTK_EXTRA in packaging/hooks/hook-pyvista.py")
