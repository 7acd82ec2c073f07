"""flatten_faces on a real garment (the straight skirt, in cm in its file)."""

import numpy as np

from engine.geometry.flatten import flatten_faces
from engine.model import Garment


def test_front_of_the_skirt_flattens_with_its_waist_up(shared_garments):
    import trimesh

    mesh = trimesh.load(str(shared_garments / "skirt_fixed.obj"), process=True, force="mesh")
    g = Garment("skirt", np.asarray(mesh.vertices, float) * 0.01, np.asarray(mesh.faces, np.int64), units="cm",
                scale=0.01)
    c = g.vertices[g.faces].mean(axis=1)
    centre = g.vertices.mean(axis=0)
    front = np.nonzero(c[:, 2] > centre[2])[0]  # half of a tube: a disk
    fl = flatten_faces(g, front)
    assert not fl.overlapping
    assert fl.distortion < 0.03
    assert np.isclose(fl.area_2d, g.face_areas()[front].sum())
    y3 = g.vertices[fl.vertex_ids, 1]
    top, bottom = y3 > np.quantile(y3, 0.9), y3 < np.quantile(y3, 0.1)
    assert fl.uv[top, 1].mean() > fl.uv[bottom, 1].mean() + 0.5 * np.ptp(y3)
    assert np.quantile(np.abs(fl.stretch), 0.9) < 0.05
