# OR-Tools: the CP-SAT solver is a pybind11 extension linked against ~80 shared libraries
# in ortools/.libs (found through its RUNPATH); protobuf message modules are imported
# from compiled code. Collect the libraries where the RUNPATH expects them, and the
# Python modules the extensions import at run time.
from PyInstaller.utils.hooks import collect_dynamic_libs, collect_submodules

binaries = collect_dynamic_libs("ortools")
hiddenimports = (
    collect_submodules("ortools.sat", filter=lambda n: ".colab" not in n and "_test" not in n)
    + collect_submodules("ortools.util", filter=lambda n: "_test" not in n)
    + ["google.protobuf", "absl", "immutabledict"]
)
