"""engine/ is the model: it must import and run with no Qt, pyvista or GUI installed."""

import subprocess
import sys

from repo import ROOT

BLOCKER = r"""
import sys, importlib, pkgutil
class Block:
    def find_spec(self, name, path=None, target=None):
        root = name.split('.')[0]
        if root in ('PySide6', 'PyQt5', 'PyQt6', 'qtpy', 'pyvista', 'pyvistaqt', 'superqt', 'vtk', 'vtkmodules',
                    'reconfig_gui'):
            raise ImportError('blocked for the headless check: ' + name)
        return None
sys.meta_path.insert(0, Block())
import engine
for m in pkgutil.walk_packages(engine.__path__, 'engine.'):
    if not m.name.endswith('__main__'):
        importlib.import_module(m.name)
from engine.cli import build_parser
build_parser()
print('ok')
"""


def test_engine_imports_without_gui_libraries():
    out = subprocess.run([sys.executable, "-c", BLOCKER], cwd=ROOT, capture_output=True, text=True)
    assert out.returncode == 0, out.stderr
    assert out.stdout.strip().endswith("ok")
