# pyvista (>= 0.45) imports its VTK modules lazily, by name, through pyvista._vtk, so
# PyInstaller's import scan sees none of them. Collect every module that mapping names
# except the file readers of simulation formats the application never opens (it reads
# garments through the engine, never through VTK).
from PyInstaller.utils.hooks import collect_entry_point, exec_statement  # noqa: F401

import pyvista._vtk as _pv_vtk

# Readers and parallel IO of formats reconfig never opens (CGNS, Exodus, Fluent, ...).
SKIP = {
    "vtkIOCGNSReader", "vtkIOChemistry", "vtkIOEnSight", "vtkIOExodus", "vtkIOFLUENTCFF", "vtkIOHDF",
    "vtkIOInfovis", "vtkIOMINC", "vtkIOParallel", "vtkIOParallelExodus", "vtkIOParallelXML", "vtkIOSegY",
    "vtkIOXdmf2", "vtkDomainsChemistry", "vtkFiltersParallelDIY2",
}
# Imported for their side effects (object factories), or by reconfig itself.
VTK_EXTRA = ["vtkRenderingOpenGL2", "vtkInteractionStyle", "vtkRenderingFreeType", "vtkRenderingUI",
             "vtkRenderingContextOpenGL2", "vtkRenderingVolumeOpenGL2", "vtkRenderingCore"]

_modules = set(_pv_vtk._VTK_CLASS_TO_MODULE.values()) | set(VTK_EXTRA)
hiddenimports = sorted(f"vtkmodules.{m}" for m in _modules if m not in SKIP)

# What the stock hook (pyinstaller-hooks-contrib) does: pyvista's plotter plug-ins.
datas, _entry_points = collect_entry_point("pyvista.plotter_components")
hiddenimports += _entry_points
