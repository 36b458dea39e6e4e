"""The embedded synthetic dataset's coiled tubes."""

import pytest

from specdesc import SpecdescError


def test_coiled_tubes_are_closed_single_surfaces_whose_turns_the_topology_transformation_welds():
    """Dataset parameter coil (trial finding 13): a helix of 1.5 turns, each turn COIL_GAP above the one below it
    wherever they face each other; the profile, and so the class, is the planar tube's."""
    import numpy as np

    from specdesc.datasets import Synthetic
    from specdesc.datasets.synthetic import COIL_GAP
    from specdesc.perturbations import PERTURBATIONS

    coiled, planar = Synthetic(n_classes=6, per_class=1, coil=1.5), Synthetic(n_classes=6, per_class=1)
    assert [r.label for r in coiled.records()] == [r.label for r in planar.records()]
    for r in coiled.records():
        m = coiled.load(r)
        assert m.is_closed() and m.components()[0] == 1
        v, f = m.verts, m.triangles
        assert np.einsum("ij,ij->i", v[f[:, 0]], np.cross(v[f[:, 1]], v[f[:, 2]])).sum() > 0  # outward
        scale = dict(r.spec)["scale"]
        assert v[:, 2].max() - v[:, 2].min() > (1 + COIL_GAP) * scale  # it climbs: more than a turn high
        welded = PERTURBATIONS.get("topology")(m, strength=5, seed=0)
        assert welded.n_verts == m.n_verts - 5
    planar_shape = planar.load(planar.records()[0])
    with pytest.raises(SpecdescError, match="found 0 pairs of vertices to weld"):
        PERTURBATIONS.get("topology")(planar_shape, strength=1, seed=0)
    with pytest.raises(SpecdescError, match="coil must be a number of turns"):
        Synthetic(coil=-1)
