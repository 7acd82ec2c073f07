# PyInstaller spec: the one-folder build of reconfig-gui with its resources.
#   packaging/build.sh   (or: pyinstaller --noconfirm --distpath packaging/dist
#                              --workpath packaging/build packaging/reconfig.spec)
# Hooks for what PyInstaller misses are in packaging/hooks/ (pyvista's lazily imported VTK
# modules, OR-Tools' libraries); pymeshlab's filter plug-ins come with the stock hook in
# pyinstaller-hooks-contrib. packaging/shims/vtk.py replaces VTK's all-modules ``vtk``.
import os
import re
import shutil
import subprocess

from PyInstaller.utils.hooks import collect_data_files, collect_submodules

ROOT = os.path.abspath(os.path.join(SPECPATH, ".."))

# Resources travel as <bundle>/resources/ (reconfig_gui.startup looks for ROOT/resources).
datas = [
    (os.path.join(ROOT, "resources", "icons"), os.path.join("resources", "icons")),
    (os.path.join(ROOT, "resources", "samples"), os.path.join("resources", "samples")),
]
# Fonts and templates the exports read (not found by the import scan).
datas += collect_data_files("reportlab", excludes=["**/tests/**"])
datas += collect_data_files("ezdxf", excludes=["**/tests/**"])

hiddenimports = (
    collect_submodules("engine")
    + collect_submodules("reconfig_gui")
)

# Not needed by the application; most are pulled in by optional imports of its
# dependencies. Qt: only Core, Gui, Widgets, OpenGL(Widgets) are used.
QT_UNUSED = [
    "QtWebEngineCore", "QtWebEngineWidgets", "QtWebEngineQuick", "QtWebChannel", "QtWebSockets", "QtWebView",
    "QtQuick", "QtQuick3D", "QtQuickControls2", "QtQuickWidgets", "QtQml", "Qt3DCore", "Qt3DRender",
    "Qt3DInput", "Qt3DLogic", "Qt3DAnimation", "Qt3DExtras", "QtMultimedia", "QtMultimediaWidgets",
    "QtDataVisualization", "QtGraphs", "QtCharts", "QtPdf", "QtPdfWidgets", "QtBluetooth", "QtNfc",
    "QtPositioning", "QtLocation", "QtSensors", "QtSerialPort", "QtSerialBus", "QtSql", "QtTest",
    "QtDesigner", "QtHelp", "QtUiTools", "QtScxml", "QtRemoteObjects", "QtTextToSpeech",
    "QtSpatialAudio", "QtHttpServer", "QtNetworkAuth", "QtStateMachine", "QtSvgWidgets", "QtAxContainer",
]
excludes = [f"PySide6.{m}" for m in QT_UNUSED] + [
    "PyQt5", "PyQt6", "PySide2", "tkinter", "_tkinter", "IPython", "jupyter", "jupyter_client",
    "ipykernel", "ipywidgets", "notebook", "nbformat", "trame", "trame_vtk", "trame_client",
    "vtkmodules.all", "vtkmodules.web", "vtkmodules.test", "vtkmodules.tk", "vtkmodules.gtk",
    "vtkmodules.wx", "vtkmodules.qt", "vtkmodules.generate_pyi",
    "matplotlib.backends.backend_tkagg", "matplotlib.backends._backend_tk", "matplotlib.tests",
    "numpy.tests", "scipy.tests", "pandas.tests", "pytest", "pytest_qt", "pytestqt", "_pytest",
    "sphinx", "docutils", "torch", "tensorflow", "sympy", "dask", "pyarrow",
    "pymeshlab.tests", "pyvista.examples", "pyvista.demos", "pyvista.trame",
]

a = Analysis(
    [os.path.join(SPECPATH, "launcher.py")],
    pathex=[os.path.join(SPECPATH, "shims"), ROOT],
    binaries=[],
    datas=datas,
    hiddenimports=hiddenimports,
    hookspath=[os.path.join(SPECPATH, "hooks")],
    excludes=excludes,
    noarchive=False,
    # numba keys its on-disk cache of compiled kernels on the source files: ship the
    # engine's sources beside its bytecode (engine/kernels/cache.py puts the cache in the user's
    # cache folder), or every start would compile them again (seconds).
    module_collection_mode={"engine": "pyz+py"},
)

# Qt plug-ins that pull in QML/Quick, PDF and the embedded-Linux back ends, with the
# libraries only they need (bindepend collected them with the plug-ins).
UNUSED_QT = re.compile(
    r"(platforminputcontexts/libqtvirtualkeyboardplugin|imageformats/libqpdf|platforms/libqeglfs"
    r"|platforms/libqvkkhrdisplay|platforms/libqvnc|platforms/libqlinuxfb|egldeviceintegrations/.*)\.so$"
    r"|(^|/)libQt6(Qml\w*|Quick\w*|VirtualKeyboard\w*|Pdf\w*|EglFS\w*|EglFs\w*)\.so\.6$")


def _soname(path):
    try:
        out = subprocess.run(["readelf", "-d", path], capture_output=True, text=True, check=True).stdout
    except (OSError, subprocess.CalledProcessError):
        return None
    m = re.search(r"Library soname: \[([^\]]+)\]", out)
    return m.group(1) if m else None


def _prune(toc):
    """Drop the unused Qt parts, and the copies of pymeshlab's libraries under names
    nothing loads (its wheel holds libfoo.so, libfoo.so.1 and libfoo.so.1.2.3 as three
    files; the loader only ever asks for the soname)."""
    names = {dest for dest, _, _ in toc}
    out = []
    for dest, src, kind in toc:
        if UNUSED_QT.search(dest.replace(os.sep, "/")):
            continue
        if dest.startswith("pymeshlab/lib/") and "/plugins/" not in dest and ".so" in dest and shutil.which("readelf"):
            soname = _soname(src)
            if soname and soname != os.path.basename(dest) and f"pymeshlab/lib/{soname}" in names:
                continue
        out.append((dest, src, kind))
    return out


a.binaries = _prune(a.binaries)
a.datas = _prune(a.datas)
pyz = PYZ(a.pure)
exe = EXE(
    pyz,
    a.scripts,
    [],
    exclude_binaries=True,
    name="reconfig-gui",
    console=True,  # --selftest and errors print to the terminal; the .desktop entry hides it
    icon=os.path.join(ROOT, "resources", "icons", "app", "reconfig-256.png"),
)
coll = COLLECT(exe, a.binaries, a.datas, strip=False, upx=False, name="reconfig-gui")
