"""The contract checks of every plugin family (specdesc.testing) on the built-ins, and what they catch."""

import numpy as np
import pytest
import scipy.sparse as sp

from specdesc import OPERATORS, SpecdescError
from specdesc.datasets import DATASETS
from specdesc.perturbations import PERTURBATIONS
from specdesc.testing import check_dataset, check_operator, check_transformation


@pytest.mark.parametrize("name", sorted(OPERATORS.names()))
def test_every_built_in_operator_keeps_the_contract(name):
    out = check_operator(name)
    assert "mesh" in out or "pointcloud" in out


@pytest.mark.parametrize("name", sorted(set(PERTURBATIONS.names()) - {"remesh"}))
def test_every_built_in_transformation_keeps_the_contract(name):
    mesh = None
    if name == "topology":  # welds need parts close in space and far along the surface: two spheres 0.1 apart
        from specdesc.mesh.shapes import disjoint_union, icosphere

        mesh = disjoint_union(icosphere(4), icosphere(4), offsets=[(0, 0, 0), (2.1, 0, 0)])
    check_transformation(name, mesh=mesh)


@pytest.mark.slow
def test_remesh_keeps_the_transformation_contract():
    check_transformation("remesh")


def test_the_synthetic_dataset_keeps_the_contract():
    recs = check_dataset("synthetic", n_classes=2, per_class=3)
    assert len(recs) == 6


def test_the_checks_catch_a_broken_plugin(tmp_path):
    from specdesc.operators.base import OPERATORS as REG, Operator
    from specdesc.perturbations.base import register_perturbation

    def lopsided(mesh, *, weight: float = 1.0):  # an A that is not symmetric
        n = len(mesh.verts)
        A = sp.random(n, n, density=0.01, random_state=0, format="csc")
        return A, sp.identity(n, format="csc")

    REG.add("lopsided_for_test", Operator("lopsided_for_test", {"mesh": lopsided}))
    try:
        with pytest.raises(AssertionError, match="A is not symmetric"):
            check_operator("lopsided_for_test", pointcloud=False)
    finally:
        REG._items.pop("lopsided_for_test")

    with pytest.raises(SpecdescError, match="takes no seed"):  # refused when it registers
        @register_perturbation("seedless_for_test")
        def seedless(mesh, *, strength: int = 3):
            return mesh
    assert "seedless_for_test" not in PERTURBATIONS.names()

    @register_perturbation("restless_for_test")
    def restless(mesh, *, seed: int = 0):  # another shape on every call, whatever the seed
        return mesh.with_verts(mesh.verts + np.random.default_rng().normal(0, 1e-3, mesh.verts.shape))
    try:
        with pytest.raises(AssertionError, match="another shape for the same seed"):
            check_transformation("restless_for_test")
    finally:
        PERTURBATIONS._items.pop("restless_for_test")
