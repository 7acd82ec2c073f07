"""Both garments at one scale: after each view's camera is fitted to its garment, every
camera is moved back along its own view direction to the farthest fitted distance, so a
centimetre is as long on screen in both views (a knee-length skirt beside leggings looks
shorter, as it is). The largest garment still fills its view."""

from __future__ import annotations

from typing import Iterable

import numpy as np


def match_scale(views: Iterable) -> None:
    """``views``: GarmentViews with a mesh, each just fitted (reset_camera). Renders
    nothing; the caller renders."""
    cams = [v.plotter.renderer.GetActiveCamera() for v in views if v.has_mesh()]
    if len(cams) < 2:
        return
    # perspective: the same distance and view angle give the same metres per pixel at the
    # focal plane; parallel projection: the same parallel scale
    far = max(c.GetDistance() for c in cams)
    widest = max(c.GetParallelScale() for c in cams)
    for cam, view in zip(cams, [v for v in views if v.has_mesh()]):
        focal = np.asarray(cam.GetFocalPoint())
        direction = np.asarray(cam.GetDirectionOfProjection())
        cam.SetPosition(*(focal - direction * far))
        cam.SetParallelScale(widest)
        view.plotter.renderer.ResetCameraClippingRange()
