"""Compile (or load from numba's disk cache) every kernel of the engine: ``python -m
engine.warm``, which `make` runs after installing. Apart from engine/kernels, which must not
import the algorithms whose kernels it builds."""

from __future__ import annotations


def warm() -> float:
    """Compiles (or loads from the cache) every kernel of the engine on tiny inputs;
    returns the seconds it took. `make` runs it after installing, so the first design
    does not wait for the compiler (about 10-20 s on this machine)."""
    import time

    import numpy as np

    from .distance import turning_distance_matrices
    from .matching import enumeration
    from .matching.program import build_program, relax
    from .matching.synthetic import synthetic_instance

    t0 = time.perf_counter()
    rng = np.random.default_rng(0)
    polys = []
    for n in (6, 9, 40, 60):  # small pairs (the exact sweep) and large ones (bound + windows)
        ang = np.sort(rng.uniform(0.0, 2.0 * np.pi, n))
        polys.append(np.c_[np.cos(ang), np.sin(ang)] * rng.uniform(0.8, 1.2, (n, 1)))
    turning_distance_matrices(polys, polys, (False, True))
    sa, sb, D = synthetic_instance(8, 40, 4, seed=0)  # the enumeration's searches
    prog = build_program(sa, sb, 8, 8, D)
    enumeration.search(prog, relax(prog), None, time.perf_counter() + 30.0)
    from .panels.energy import reach_ratio  # E_reach's kernel

    square = np.array([[0.0, 0.0], [1.0, 0.0], [1.0, 1.0], [0.0, 1.0]])
    reach_ratio(square * 1.5 - 0.25, square, 0.1)
    from .geometry.flatten import flatten_faces  # ARAP's local step, the polygon reduction
    from .geometry.polygon import reduce_polygon
    from .model import Garment

    grid = np.array([[x, y, 0.1 * x * y] for y in range(3) for x in range(3)], dtype=float)
    tris = np.array([[0, 1, 4], [0, 4, 3], [1, 2, 5], [1, 5, 4], [3, 4, 7], [3, 7, 6], [4, 5, 8], [4, 8, 7]])
    flatten_faces(Garment("warm", grid, tris), np.arange(len(tris)), iterations=2)
    reduce_polygon(np.array([[0.0, 0.0], [1.0, 0.0], [1.0, 1.0], [0.5, 1.2], [0.0, 1.0]]), 4)
    return time.perf_counter() - t0


if __name__ == "__main__":
    print(f"engine kernels ready ({warm():.1f} s)")
