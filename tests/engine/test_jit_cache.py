"""The engine's compiled kernels: `python -m engine.warm` (run by make after installing,
and by the window in the background) fills numba's disk cache, and later processes load
them from it instead of compiling again."""

import os
import subprocess
import sys
import time

from repo import ROOT


def _run(code_or_module, cache, module=False):
    env = dict(os.environ, NUMBA_CACHE_DIR=str(cache))
    cmd = [sys.executable, "-m", code_or_module] if module else [sys.executable, "-c", code_or_module]
    t0 = time.perf_counter()
    out = subprocess.run(cmd, cwd=ROOT, env=env, capture_output=True, text=True, timeout=600)
    assert out.returncode == 0, out.stderr[-2000:]
    return out.stdout, time.perf_counter() - t0


def test_warming_fills_the_cache_and_the_next_process_loads_it(tmp_path):
    probe = "from engine.kernels.cache import kernels_cached; print(kernels_cached())"
    assert _run(probe, tmp_path)[0].strip() == "False"
    _, cold = _run("engine.warm", tmp_path, module=True)
    assert _run(probe, tmp_path)[0].strip() == "True"
    _, warm = _run("engine.warm", tmp_path, module=True)
    assert warm < cold  # loaded, not compiled again (measured: ~1 s against 9-15 s)
