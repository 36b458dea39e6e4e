import subprocess
import sys

import numpy as np
import pytest

import specdesc
from specdesc import DESCRIPTORS, Descriptor, SpecdescError
from specdesc.registry import REQUIRED, Registry


def test_unknown_name_lists_known_names_and_closest():
    with pytest.raises(SpecdescError) as ei:
        DESCRIPTORS.get("shapedan")
    msg = str(ei.value)
    assert "lesi" in msg and "gps" in msg and "Did you mean 'shapedna'" in msg


def test_duplicates_and_bad_names_are_errors():
    r = Registry("thing")
    r.add("a", 1)
    r.add("a", 1)  # the same object again is harmless (module reloads)
    with pytest.raises(SpecdescError, match="already registered"):
        r.add("a", 2)
    with pytest.raises(SpecdescError, match="lowercase"):
        r.add("Bad", 3)
    with pytest.raises(SpecdescError, match="already registered"):
        specdesc.register_descriptor("lesi")(type("Other", (Descriptor,), {}))


def test_build_passes_parameters():
    d = DESCRIPTORS.build("lesi", n_eigs=7, normalize=False)
    assert d.get_params() == {"n_eigs": 7, "normalize": False, "operator": "graph", "operator_params": None}


class _EP:
    def __init__(self, name, obj):
        self.name, self.value, self._obj = name, f"plugin:{name}", obj

    def load(self):
        return self._obj


class TwiceFirst(Descriptor):
    """First nonzero cotangent eigenvalue, twice.

    Parameters
    ----------
    scale : float

    References
    ----------
    None; a test plugin.
    """

    n_eigs: int = 1
    scale: float = 2.0

    def compute(self, spectrum):
        return self.scale * spectrum.nonzero(1)


def test_entry_point_plugins_load_lazily(monkeypatch):
    import specdesc.registry as reg

    r = Registry("descriptor", entry_point_group="specdesc.descriptors")
    r.add("builtin", 0)
    monkeypatch.setattr(reg, "entry_points", lambda group: [_EP("twice_first", TwiceFirst)])
    assert r.names() == ["builtin", "twice_first"]
    assert r.get("twice_first") is TwiceFirst
    r2 = Registry("descriptor", entry_point_group="specdesc.descriptors")
    r2.add("twice_first", 1)
    with pytest.raises(SpecdescError, match="already registered"):
        r2.names()


def test_a_descriptor_added_in_one_file_works_end_to_end(scratch_descriptors):
    name = "twice_first_test"
    specdesc.register_descriptor(name)(type("TF", (TwiceFirst,), {}))
    m = specdesc.mesh.shapes.blob(2, seed=61)
    got = specdesc.describe(m, name, cache=False, scale=3.0)
    lam = specdesc.compute_spectrum(m, "cotangent", k=2, cache=False).evals[1]
    np.testing.assert_allclose(got, [3.0 * lam])
    on_graph = specdesc.describe(m, name, cache=False, operator="graph")
    np.testing.assert_allclose(on_graph, [2.0 * specdesc.compute_spectrum(m, "graph", k=2, cache=False).evals[1]])


class HandWritten(Descriptor):
    """A scikit-learn style constructor written by hand; a subclass of it keeps it."""

    def __init__(self, scale: float = 2.0, n_eigs: int = 1, operator: str = "graph", operator_params=None):
        super().__init__(n_eigs=n_eigs, operator=operator, operator_params=operator_params)
        self.scale = scale

    def compute(self, spectrum):
        return self.scale * spectrum.nonzero(1)


class HandWrittenChild(HandWritten):
    pass


def test_a_hand_written_constructor_is_kept_and_inherited():
    from specdesc.testing import check_descriptor

    for cls in (HandWritten, HandWrittenChild):
        assert cls.defaults() == {"scale": 2.0, "n_eigs": 1, "operator": "graph", "operator_params": None}
        assert cls(scale=5.0).scale == 5.0
        check_descriptor(cls, operators=["graph"])


def test_registry_resolve_checks_every_kind_of_plugin_alike():
    from specdesc.datasets import DATASETS
    from specdesc.operators import OPERATORS
    from specdesc.perturbations import PERTURBATIONS

    assert OPERATORS.parameters("cotangent") == {"mass": "voronoi"}  # the mesh is an input
    assert PERTURBATIONS.parameters("noise") == {"level": None, "strength": 4}  # so are the mesh and the seed
    assert DATASETS.resolve("synthetic", {"per_class": 3})["per_class"] == 3
    for reg, name in ((OPERATORS, "graph"), (PERTURBATIONS, "noise"), (DATASETS, "synthetic"),
                      (DESCRIPTORS, "lesi")):
        with pytest.raises(SpecdescError, match=rf"{reg.kind} '{name}' has no parameter bogus; its parameters: "):
            reg.resolve(name, {"bogus": 1})
    with pytest.raises(SpecdescError, match="Did you mean 'level'"):
        PERTURBATIONS.resolve("noise", {"levle": 0.1})
    r = Registry("thing")
    r.add("f", lambda x, *, a, b=2: None)
    assert r.parameters("f") == {"x": REQUIRED, "a": REQUIRED, "b": 2}
    with pytest.raises(SpecdescError, match="needs x, a"):
        r.resolve("f", {"b": 3})


def test_cli_list_prints_every_descriptor_with_parameters():
    out = subprocess.run([sys.executable, "-m", "specdesc", "list"], capture_output=True, text=True, check=True).stdout
    for name in ["lesi", "shapedna", "shapedna_normalized", "cshapedna", "gps"]:
        assert name in out
    assert "n_eigs=33" in out and "normalize=True" in out and "n_shells=4" in out


def test_cli_describe_and_error(tmp_path):
    p = specdesc.write_mesh(specdesc.mesh.shapes.blob(2, seed=62), tmp_path / "b.off")
    r = subprocess.run([sys.executable, "-m", "specdesc", "describe", str(p), "-d", "lesi", "-p", "n_eigs=5",
                        "--no-cache"], capture_output=True, text=True, check=True)
    vals = np.array(r.stdout.split(), float)
    np.testing.assert_allclose(vals, specdesc.describe(p, "lesi", n_eigs=5, cache=False), rtol=1e-9, atol=1e-12)
    bad = subprocess.run([sys.executable, "-m", "specdesc", "describe", str(tmp_path / "none.off")],
                         capture_output=True, text=True)
    assert bad.returncode == 2 and "none.off: file not found" in bad.stderr


def test_cli_parameter_without_a_value_is_a_clear_error(tmp_path):
    """The trial's finding: `-p n_eigs` (no '=') ended in a traceback."""
    p = specdesc.write_mesh(specdesc.mesh.shapes.blob(1, seed=63), tmp_path / "b.off")
    r = subprocess.run([sys.executable, "-m", "specdesc", "describe", str(p), "-d", "shapedna", "-p", "n_eigs"],
                       capture_output=True, text=True)
    assert r.returncode == 2 and "Traceback" not in r.stderr
    assert "-p takes NAME=VALUE" in r.stderr and "'n_eigs'" in r.stderr


def test_every_boolean_and_choice_parameter_of_every_plugin_refuses_other_values():
    """Issue 22, finding 2, for the other families: operators, transformations, datasets."""
    import typing

    from specdesc import OPERATORS
    from specdesc.datasets import DATASETS
    from specdesc.perturbations import PERTURBATIONS
    from specdesc.registry import parameter_types

    checked = 0
    for registry in (OPERATORS, PERTURBATIONS, DATASETS):
        for name in registry.names():
            hints = parameter_types(registry.get(name))
            for k, default in registry.parameters(name).items():
                h = hints.get(k)
                if isinstance(default, bool):
                    assert h is bool, f"{registry.kind} {name}: {k} defaults to {default} but is declared {h}"
                if h is bool:
                    bads = ("no", 0)
                elif typing.get_origin(h) is typing.Literal:
                    bads = ("not-a-choice",)
                else:
                    continue
                for bad in bads:
                    with pytest.raises(SpecdescError, match=f"{k} must be"):
                        registry.resolve(name, {k: bad})
                checked += 1
    assert checked >= 4  # cotangent's mass, graph's t_rule, sample_points' method, tosca's include_gorilla


def test_numeric_ranges_are_refused_before_any_work():
    """Issue 22, finding 15: t=-1 failed shape by shape with 'all edges of zero length?'."""
    with pytest.raises(SpecdescError, match="t must be a number > 0 or null, got -1"):  # when it is built
        specdesc.build_descriptor("lesi", operator_params={"t": -1})
    with pytest.raises(SpecdescError, match="t must be a number > 0 or null, got -1"):  # before the file is read
        specdesc.describe("there-is-no-such-file.off", "lesi", operator_params={"t": -1}, cache=False)
    for params, msg in (({"alpha": 1.5}, r"alpha must be a number in \[0, 1\]"),
                        ({"n_neighbors": 0}, "n_neighbors must be an integer >= 1")):
        with pytest.raises(SpecdescError, match=msg):
            specdesc.build_descriptor("lesi", operator_params=params)


def test_a_named_setting_builds_its_parameters_and_an_unknown_one_is_named(scratch_descriptors):
    from specdesc import Descriptor, SpecdescError, build_descriptor, register_descriptor
    from specdesc.descriptors import setting_params

    @register_descriptor("with_settings")
    class WithSettings(Descriptor):
        named_settings = {"old": {"n_eigs": 12, "scale": 2.0}}
        scale: float = 1.0

        def compute(self, spectrum):
            return self.scale * spectrum.nonzero(self.n_eigs)

    d = build_descriptor("with_settings", setting="old")
    assert (d.n_eigs, d.scale) == (12, 2.0)
    assert build_descriptor("with_settings", setting="old", n_eigs=5).n_eigs == 5  # given parameters win
    assert setting_params("with_settings", "old") == {"n_eigs": 12, "scale": 2.0}
    with pytest.raises(SpecdescError, match="has no setting 'new'; its named settings: old"):
        build_descriptor("with_settings", setting="new")
    with pytest.raises(SpecdescError, match="not both"):
        build_descriptor(d, setting="old")


@pytest.mark.parametrize("func, params, message", [
    ("cotangent.cotangent", {"mass": "lumped"},
     "operator 'cotangent': mass must be one of 'voronoi', 'barycentric', 'full', got 'lumped'"),
    ("graph.graph", {"t_rule": "mean"}, "operator 'graph': t_rule must be one of 'dmax', 'median', got 'mean'"),
    ("lle.lle", {"reg": 0.0}, "operator 'lle': reg must be a number > 0, got 0.0"),
    ("lle.lle_points", {"n_neighbors": 0}, "operator 'lle': n_neighbors must be an integer >= 1, got 0"),
    ("graph.graph_knn", {"n_neighbors": 2.5}, "operator 'graph': n_neighbors must be an integer, got 2.5"),
])
def test_an_operator_parameter_is_declared_once_and_checked_by_that_declaration(func, params, message):
    """Issue 33: ``mass`` was checked twice (its Literal and the function's body, with two messages), the graph's
    and LLE's ranges again for every shape. The declaration is the one check: the registry applies it when a
    spec is made, and an operator function called directly applies the same one, with the same message."""
    import importlib

    from specdesc.mesh.shapes import icosphere
    from specdesc.mesh.pointcloud import PointCloud
    from specdesc.operators import OperatorSpec

    mod, name = func.split(".")
    f = getattr(importlib.import_module(f"specdesc.operators.{mod}"), name)
    shape = icosphere(1)
    if name in ("lle_points", "graph_knn"):
        shape = PointCloud(shape.verts, name="cloud")
    with pytest.raises(SpecdescError, match="^" + message.replace("[", r"\[").replace(".", r"\.") + "$"):
        f(shape, **params)
    with pytest.raises(SpecdescError, match=message.split(": ", 1)[1].replace(".", r"\.")):
        OperatorSpec.make(mod, params)


def test_the_parameters_are_checked_once_per_descriptor_not_once_per_shape(monkeypatch):
    """A dataset of 2 shapes and one of 6 make as many type checks: none is repeated for a shape."""
    import specdesc.registry as registry
    from specdesc.datasets import Synthetic
    from specdesc.pipeline import compute_features

    calls = []
    real = registry.type_problem
    monkeypatch.setattr(registry, "type_problem", lambda hint, value: calls.append(1) or real(hint, value))
    counts = []
    for per_class in (1, 3):
        calls.clear()
        d = specdesc.build_descriptor("lesi", n_eigs=5, operator_params={"t_rule": "median", "alpha": 0.5})
        compute_features(Synthetic(n_classes=2, per_class=per_class), [d], n_jobs=1, cache=False,
                                  feature_cache=False, progress=False)
        counts.append(len(calls))
    assert counts[0] == counts[1] and counts[0] > 0, counts


def test_an_operator_parameter_of_the_other_kind_of_shape_is_refused_not_ignored(tmp_path, capsys, caplog):
    """Trial finding 1: ``describe sphere.off -d lesi -p 'operator_params={"n_neighbors": 5}'`` printed the
    ordinary 1-ring LESI vector (exit 0); the kNN graph's parameter is a point cloud's. Refused in the library
    (describe, compute_features), the CLI says why (exit 2, as for every file it cannot describe); a configuration that serves both kinds
    (Descriptor.for_kind) drops it with a warning; and a mesh run's record lists only the mesh's parameters."""
    import logging

    from specdesc.__main__ import main
    from specdesc.datasets import Synthetic
    from specdesc.mesh.io import write_mesh
    from specdesc.mesh.shapes import icosphere
    from specdesc.pipeline import compute_features

    d = specdesc.build_descriptor("lesi", operator_params={"n_neighbors": 5})
    with pytest.raises(SpecdescError, match="operator 'graph' on a mesh takes t, t_rule, alpha; n_neighbors is "
                                            "a point cloud's parameter and would be ignored"):
        specdesc.describe(icosphere(2), d)
    with pytest.raises(SpecdescError, match="n_neighbors is a point cloud's parameter"):
        compute_features(Synthetic(n_classes=1, per_class=2), [d], cache=False, feature_cache=False)
    path = tmp_path / "sphere.off"
    write_mesh(icosphere(2), path)
    assert main(["describe", str(path), "-d", "lesi", "-p", 'operator_params={"n_neighbors": 5}']) == 2
    assert "n_neighbors is a point cloud's parameter" in capsys.readouterr().err
    with caplog.at_level(logging.WARNING, logger="specdesc.descriptors.base"):
        mesh_d = d.for_kind("mesh")
    assert mesh_d.operator_params == {} and "n_neighbors not used" in caplog.text
    assert d.for_kind("pointcloud").operator_params == {"n_neighbors": 5}
    specdesc.describe(icosphere(2), mesh_d)  # served

    from experiments.config import run_info

    assert "n_neighbors" not in run_info("retrieval", "lesi", specdesc.build_descriptor("lesi"), "synthetic")[
        "operator_params"]
