"""Run every benchmark in bench/ in turn (``make bench``); each prints its own table.

    .venv/bin/python bench/run_all.py [--quick]

--quick skips the slowest (Table 1 on all pairs, whole designs on every pair, its sweep over patch counts, and the
marker bench, which designs those pairs again and nests each for 20 s).
"""

import subprocess
import sys
from pathlib import Path

HERE = Path(__file__).resolve().parent
ORDER = ["bench_mesh_import.py", "bench_layout.py", "bench_segments.py", "bench_matching.py", "bench_panels.py",
         "bench_large_mesh.py", "table1.py", "bench_designs.py", "bench_seams.py", "patch_sweep.py", "bench_marker.py"]


def main() -> int:
    quick = "--quick" in sys.argv[1:]
    failed = []
    for name in ORDER:
        if quick and name in ("table1.py", "bench_designs.py", "bench_seams.py", "patch_sweep.py", "bench_marker.py"):
            continue
        path = HERE / name
        if not path.exists():
            continue
        print(f"\n===== {name} =====", flush=True)
        rc = subprocess.call([sys.executable, str(path)], cwd=HERE.parent)
        if rc != 0:
            failed.append(name)
    if failed:
        print("failed: " + ", ".join(failed))
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main())
