"""E_reach's inner loop compiled: how far a region's seam points lie beyond a reach
outside a panel polygon. numpy needs a dozen (m, k) temporaries for this, about 100 us a
call, and Nelder-Mead calls it thousands of times per design; compiled it is a few us."""

from __future__ import annotations

import numpy as np

from ..kernels.jit import njit


@njit
def beyond_reach_sum(points: np.ndarray, poly: np.ndarray, reach: float) -> float:
    """Sum over (m, 2) points of max(0, distance outside the (k, 2) polygon - reach);
    points inside count 0 (crossing-number test)."""
    m, k = points.shape[0], poly.shape[0]
    total = 0.0
    for i in range(m):
        px, py = points[i, 0], points[i, 1]
        inside = False
        best = np.inf
        for j in range(k):
            ax, ay = poly[j, 0], poly[j, 1]
            bx, by = poly[(j + 1) % k, 0], poly[(j + 1) % k, 1]
            if (ay > py) != (by > py):
                if px < ax + (py - ay) / (by - ay) * (bx - ax):
                    inside = not inside
            ex, ey = bx - ax, by - ay
            l2 = ex * ex + ey * ey
            t = 0.0
            if l2 > 0.0:
                t = ((px - ax) * ex + (py - ay) * ey) / l2
                t = min(max(t, 0.0), 1.0)
            dx, dy = px - ax - t * ex, py - ay - t * ey
            d = dx * dx + dy * dy
            if d < best:
                best = d
        if not inside:
            over = np.sqrt(best) - reach
            if over > 0.0:
                total += over
    return total
