"""engine.export and the export command import with every GUI library blocked."""

import subprocess
import sys

from repo import ROOT

CHECK = r"""
import sys, importlib, pkgutil
class Block:
    def find_spec(self, name, path=None, target=None):
        if name.split('.')[0] in ('PySide6', 'PyQt5', 'PyQt6', 'qtpy', 'pyvista', 'pyvistaqt', 'superqt', 'vtk',
                                  'vtkmodules', 'reconfig_gui'):
            raise ImportError('blocked: ' + name)
        return None
sys.meta_path.insert(0, Block())
import engine.export
for m in pkgutil.walk_packages(engine.export.__path__, 'engine.export.'):
    importlib.import_module(m.name)
import engine.cli.commands.export
print('ok')
"""


def test_export_modules_need_no_gui():
    out = subprocess.run([sys.executable, "-c", CHECK], cwd=ROOT, capture_output=True, text=True)
    assert out.returncode == 0, out.stderr
    assert out.stdout.strip() == "ok"
