# PyInstaller spec: a one-folder build of reconfig-gui with its resources.
#   pyinstaller --noconfirm --distpath packaging/dist --workpath packaging/build packaging/reconfig.spec
import os
from PyInstaller.utils.hooks import collect_all, collect_submodules

ROOT = os.path.abspath(os.path.join(SPECPATH, ".."))

datas = [(os.path.join(ROOT, "resources"), "resources")]
binaries = []
hiddenimports = collect_submodules("engine") + collect_submodules("reconfig_gui")

# What PyInstaller's own hooks miss: pymeshlab loads its filter plugins from a folder next
# to the module; OR-Tools and libigl ship compiled extensions found only at run time; pyvista
# imports VTK modules lazily by name.
for pkg in ("pymeshlab", "ortools", "igl", "pyvista", "pyvistaqt", "superqt", "ezdxf", "reportlab", "shapely", "trimesh"):
    d, b, h = collect_all(pkg)
    datas += d
    binaries += b
    hiddenimports += h
hiddenimports += [
    "vtkmodules.all",
    "vtkmodules.util.numpy_support",
    "vtkmodules.qt.QVTKRenderWindowInteractor",
    "vtkmodules.vtkRenderingOpenGL2",
    "vtkmodules.vtkInteractionStyle",
    "vtkmodules.vtkRenderingFreeType",
    "scipy.sparse.linalg",
    "scipy.optimize",
    "scipy.spatial",
]

a = Analysis(
    [os.path.join(SPECPATH, "launcher.py")],
    pathex=[ROOT],
    binaries=binaries,
    datas=datas,
    hiddenimports=hiddenimports,
    excludes=["tkinter", "IPython", "PySide6.QtWebEngineCore", "PySide6.QtWebEngineWidgets", "torch"],
    noarchive=False,
)
pyz = PYZ(a.pure)
exe = EXE(
    pyz,
    a.scripts,
    [],
    exclude_binaries=True,
    name="reconfig-gui",
    console=True,
    icon=os.path.join(ROOT, "resources", "icons", "app", "reconfig-256.png"),
)
coll = COLLECT(exe, a.binaries, a.datas, strip=False, upx=False, name="reconfig-gui")
