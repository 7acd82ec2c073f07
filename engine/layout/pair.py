"""Both garments' patch layouts at once: garment B's in a child process while A's is
computed here, so that on two cores the step takes about as long as the larger layout.

The child runs the same code on the same arrays, so B's layout is the one computed here
would be. It cannot report its progress, so while it runs on after A is done the bar
says so each second. A garment too small to pay for a child, a machine with one core,
or a child that cannot start or dies (out of memory), and B is computed here after A.
"""

from __future__ import annotations

import os
import time
from typing import Optional, Tuple

from ..model import Garment, PatchLayout, Settings
from ..progress import CancelFlag, ProgressFn, check, no_progress
from .layout import compute_layout

# B's layout goes to a child only from this many faces: below it a layout takes well
# under a second, about what starting a child from a fork server costs.
CHILD_MIN_FACES = 3000
SAY_EVERY_S = 1.0


def _layout_in_child(garment: Garment, n_patches: int, settings: Settings) -> PatchLayout:
    return compute_layout(garment, n_patches, settings)


def compute_layouts(garment_a: Garment, n_a: int, garment_b: Garment, n_b: int, settings: Settings,
                    progress_a: Optional[ProgressFn] = None, progress_b: Optional[ProgressFn] = None,
                    cancel: Optional[CancelFlag] = None) -> Tuple[PatchLayout, PatchLayout]:
    """(layout of A with about ``n_a`` patches, layout of B with about ``n_b``), each as
    :func:`compute_layout` gives it; progress_b hears from B only when it starts and while
    it is waited for."""
    from ..parallel import Child, ChildDied

    progress_a = progress_a or no_progress
    progress_b = progress_b or no_progress
    child = None
    if garment_b.n_faces >= CHILD_MIN_FACES and (os.cpu_count() or 1) > 1:
        try:
            child = Child(_layout_in_child, (garment_b, n_b, settings), preload=[__name__])
        except Exception:  # no fork server, an unpicklable garment: B after A, here
            child = None
    if child is None:
        layout_a = compute_layout(garment_a, n_a, settings, progress_a, cancel)
        check(cancel)
        return layout_a, compute_layout(garment_b, n_b, settings, progress_b, cancel)
    with child:
        layout_a = compute_layout(garment_a, n_a, settings, progress_a, cancel)
        check(cancel)
        t0 = time.perf_counter()
        said = [0.0]

        def tick(_elapsed: float) -> None:
            waited = time.perf_counter() - t0
            if waited - said[0] >= SAY_EVERY_S:
                said[0] = waited
                progress_b(0.0, f"computing beside A's layout, {waited:.0f} s more so far")

        try:
            layout_b = child.wait(tick, cancel)
        except ChildDied:  # killed (out of memory): once more, here
            layout_b = compute_layout(garment_b, n_b, settings, progress_b, cancel)
    progress_b(1.0, f"{layout_b.n_patches} patches")
    return layout_a, layout_b
