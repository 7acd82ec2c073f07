"""The distance matrix leaves no thread behind that a fork would have to join: its FFTs
run in the engine's kernel threads (stopped before a fork), never in scipy.fft's own
pool, whose fork handler once hung a design for ever (engine/distance/window.py)."""

import subprocess
import sys
import textwrap

import pytest

SCRIPT = textwrap.dedent("""
    import os
    import numpy as np
    from engine.distance.matrices import turning_distance_matrices
    from engine.kernels.jit import sole_thread

    before = len(os.listdir("/proc/self/task"))  # BLAS's own threads, from the imports
    rng = np.random.default_rng(0)
    def outline(n):  # a star-shaped polygon of n vertices: large pairs, the FFT bound
        t = np.sort(rng.uniform(0, 2 * np.pi, n))
        r = 1.0 + 0.3 * rng.uniform(size=n)
        return np.stack([r * np.cos(t), r * np.sin(t)], axis=1)
    polys = [outline(120) for _ in range(40)]
    turning_distance_matrices(polys, polys, (False, True), samples=256, refine_max_vertices=16,
                              tolerance=1e-3)
    assert sole_thread()
    print(before, len(os.listdir("/proc/self/task")))
""")


@pytest.mark.skipif(not sys.platform.startswith("linux"), reason="counts the threads in /proc/self/task")
def test_a_distance_matrix_leaves_no_thread_of_its_own_running():
    out = subprocess.run([sys.executable, "-c", SCRIPT], capture_output=True, text=True, timeout=300)
    assert out.returncode == 0, out.stderr[-2000:]
    before, after = out.stdout.split()[-2:]
    assert after == before  # no thread pool of the FFTs left running
