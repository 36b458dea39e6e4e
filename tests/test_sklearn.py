"""specdesc.sklearn.DescriptorTransformer in scikit-learn pipelines and grid searches."""

import numpy as np
import pytest
from sklearn.base import clone
from sklearn.model_selection import GridSearchCV
from sklearn.pipeline import Pipeline
from sklearn.preprocessing import StandardScaler
from sklearn.svm import SVC

import specdesc
from specdesc import SpecdescError
from specdesc.datasets import Synthetic
from specdesc.sklearn import DescriptorTransformer


@pytest.fixture(scope="module")
def shapes():
    ds = Synthetic(n_classes=3, per_class=4)
    return [ds.load(r) for r in ds], ds.labels


def test_transform_equals_describe_for_meshes_and_paths(shapes, tmp_path):
    meshes, _ = shapes
    paths = [specdesc.write_mesh(m, tmp_path / f"m{i}.off") for i, m in enumerate(meshes[:3])]
    t = DescriptorTransformer("shapedna", n_eigs=8, operator="robust", cache=False)
    X = t.fit_transform(paths)
    assert X.shape == (3, 8) and t.n_features_out_ == 8
    for i, m in enumerate(meshes[:3]):
        np.testing.assert_allclose(X[i], specdesc.describe(m, "shapedna", n_eigs=8, operator="robust", cache=False),
                                   rtol=1e-9)
    assert list(t.get_feature_names_out()[:2]) == ["shapedna0", "shapedna1"]


def test_parameters_clone_and_repr():
    t = DescriptorTransformer("lesi", n_eigs=10, operator_params={"t": 2.0})
    assert t.get_params() == {"descriptor": "lesi", "cache": True, "check": False, "n_jobs": 1, "n_eigs": 10,
                              "operator_params": {"t": 2.0}}
    c = clone(t)
    assert c.get_params() == t.get_params() and c is not t
    assert "n_eigs=10" in repr(t) and t.n_eigs == 10
    t.set_params(n_eigs=5, operator="cotangent", operator_params=None)
    assert t.make_descriptor().get_params()["operator"] == "cotangent"
    with pytest.raises(SpecdescError, match="no parameter bogus"):
        DescriptorTransformer("lesi", bogus=1).fit()


def test_grid_search_over_descriptor_parameters(shapes):
    meshes, y = shapes
    pipe = Pipeline([("d", DescriptorTransformer("lesi")), ("s", StandardScaler()), ("svm", SVC(kernel="linear"))])
    grid = GridSearchCV(pipe, {"d__n_eigs": [4, 12], "d__operator": ["graph", "cotangent"]}, cv=2).fit(meshes, y)
    assert set(grid.cv_results_["param_d__operator"]) == {"graph", "cotangent"}
    assert 0.0 <= grid.best_score_ <= 1.0 and grid.predict(meshes[:2]).shape == (2,)


def test_a_shape_that_cannot_be_described_is_named(shapes, tmp_path):
    meshes, _ = shapes
    bad = tmp_path / "broken.off"
    bad.write_text("OFF\n10 4 0\n0 0 0\n")
    with pytest.raises(SpecdescError, match=r"shape 1 of 2 .*broken.off"):
        DescriptorTransformer("lesi", cache=False).transform([meshes[0], bad])
