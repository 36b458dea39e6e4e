"""The descriptor contract: the public check over every registered descriptor on every operator it
accepts, the check's own power to fail, and each descriptor's YAML."""

import importlib
import json
import subprocess
import re
import sys
from pathlib import Path

import numpy as np
import pytest

import specdesc
from specdesc import DESCRIPTORS, OPERATORS, Descriptor, SpecdescError, describe, fit_descriptor
from specdesc.datasets import Synthetic
from specdesc.mesh.shapes import icosphere
from specdesc.spectrum import compute as compute_mod
from specdesc.testing import check_descriptor

ROOT = Path(__file__).resolve().parents[2]
CONF = ROOT / "conf" / "descriptor"
NAMES = DESCRIPTORS.names()
PAIRS = [(n, op) for n in NAMES for op in DESCRIPTORS.get(n).operators()]


def test_the_five_paper_descriptors_are_registered():
    assert {"lesi", "shapedna", "shapedna_normalized", "cshapedna", "gps"} <= set(NAMES)


def test_every_descriptor_reads_every_operator_but_where_it_cannot():
    accepted = {n: DESCRIPTORS.get(n).operators() for n in NAMES}
    assert set(accepted["lesi"]) == set(accepted["shapedna"]) == set(OPERATORS.names())
    assert accepted["cshapedna"] == ["cotangent", "robust", "volume"]  # Weyl's law needs an area (or volume) mass
    assert "volume" not in accepted["hks"] and "volume" not in accepted["gps"]  # surface eigenvectors


@pytest.mark.parametrize("name,operator", PAIRS, ids=[f"{n}-{op}" for n, op in PAIRS])
def test_public_contract_check(name, operator):
    out = check_descriptor(DESCRIPTORS.get(name), operators=[operator])
    assert operator in out and (f"{operator}@pointcloud" in out) == ("pointcloud" in OPERATORS.get(operator).kinds)


def test_default_operator_reproduces_the_class_constant_it_replaced(small_blob):
    for name in NAMES:
        cls = DESCRIPTORS.get(name)
        d = cls()
        assert d.operator == cls.default_operator == {"lesi": "graph", "diffusion_map": "graph", "isomap": "graph", "lle": "lle"}.get(
            name, "cotangent")
        if getattr(cls, "needs_fit", False):  # a fitted descriptor: both fitted on the same training shapes
            train = Synthetic(n_classes=2, per_class=1)
            a = fit_descriptor(cls(n_words=4, n_samples=50), train, cache=False)
            b = fit_descriptor(cls(n_words=4, n_samples=50, operator=cls.default_operator), train, cache=False)
            np.testing.assert_array_equal(describe(small_blob, a, cache=False), describe(small_blob, b, cache=False))
            continue
        np.testing.assert_array_equal(describe(small_blob, name, cache=False),
                                      describe(small_blob, name, operator=cls.default_operator, cache=False))


def test_a_refused_operator_fails_before_any_solve(small_blob, monkeypatch):
    calls = []
    monkeypatch.setattr(compute_mod, "eigensolve", lambda *a, **k: calls.append(1))
    with pytest.raises(SpecdescError) as ei:
        describe(small_blob, "cshapedna", operator="graph")
    msg = str(ei.value)
    assert "cshapedna" in msg and "'graph'" in msg and "cotangent, robust" in msg
    with pytest.raises(SpecdescError, match="shapedna on 'graph'.*area"):
        describe(small_blob, "shapedna", operator="graph", normalize="area")
    with pytest.raises(SpecdescError, match="operator 'robust' has no parameter mass"):
        describe(small_blob, "shapedna", operator="robust", operator_params={"mass": "barycentric"})
    with pytest.raises(SpecdescError, match="unknown operator 'cotan'.*Did you mean 'cotangent'"):
        describe(small_blob, "lesi", operator="cotan")
    assert calls == []


@pytest.mark.parametrize("name", NAMES)
def test_too_many_eigenvalues_is_a_clear_error(name):
    tiny = icosphere(0).renamed("tiny.off")  # 12 vertices
    with pytest.raises(SpecdescError) as ei:
        describe(tiny, name, cache=False, n_eigs=40, **({"n_coeffs": 5} if name == "cshapedna" else {}))
    msg = str(ei.value)
    assert "tiny.off" in msg and "12 vertices" in msg and "40" in msg


@pytest.mark.parametrize("name", NAMES)
def test_unknown_parameter_rejected_with_the_known_ones(name, small_blob):
    with pytest.raises(SpecdescError, match="no parameter not_a_param; its parameters: n_eigs="):
        describe(small_blob, name, cache=False, not_a_param=1)


@pytest.mark.parametrize("name", NAMES)
def test_the_config_node_is_the_signature(name):
    """No yaml restates a descriptor's defaults: its node is made from its signature, typed, and a value of
    the wrong type fails at composition."""
    from hydra import compose, initialize_config_dir
    from hydra.errors import ConfigCompositionException

    import experiments  # noqa: F401  (stores the nodes)

    cls = DESCRIPTORS.get(name)
    assert not (CONF / f"{name}.yaml").exists()
    with initialize_config_dir(config_dir=str(ROOT / "conf"), version_base="1.3"):
        cfg = compose(config_name="config", overrides=[f"descriptor={name}"])
        with pytest.raises(ConfigCompositionException):
            compose(config_name="config", overrides=[f"descriptor={name}", "descriptor.params.n_eigs=2.5"])
    node = cfg.descriptor
    listed = {k: list(v) if isinstance(v, tuple) else v for k, v in cls.defaults().items()
              if k not in ("operator", "operator_params")}
    assert node.name == name and node.operator is None and dict(node.params) == listed
    every = {p for op in OPERATORS.names() for p in OPERATORS.get(op).defaults()}
    assert set(node.operator_params) == every and all(v is None for v in node.operator_params.values())


@pytest.mark.parametrize("name", NAMES)
def test_docstring_cites_a_paper(name):
    doc = DESCRIPTORS.get(name).__doc__
    assert "References" in doc and "Parameters" in doc


# --- the check itself must be able to fail ----------------------------------------------------------

class FirstEigenvalues(Descriptor):
    """The first nonzero eigenvalues (a correct plugin, the base of the broken ones below)."""

    n_eigs: int = 5

    def compute(self, spectrum):
        return spectrum.nonzero(self.n_eigs).copy()


class OrderDependent(FirstEigenvalues):
    def compute(self, spectrum):
        return spectrum.mass[:5] / spectrum.mass.sum()  # the first vertices' masses: depends on numbering


class WrongLength(FirstEigenvalues):
    def compute(self, spectrum):
        return spectrum.nonzero(self.n_eigs)[:-1]


class AltersParams(FirstEigenvalues):
    def __init__(self, n_eigs=5, operator="cotangent", operator_params=None):
        super().__init__(n_eigs=int(n_eigs), operator=operator, operator_params=dict(operator_params or {}))


class NotFinite(FirstEigenvalues):
    def compute(self, spectrum):
        with np.errstate(divide="ignore"):
            return np.log(spectrum.nonzero(self.n_eigs) - spectrum.nonzero(self.n_eigs)[0])


class Padded(FirstEigenvalues):
    def compute(self, spectrum):  # silently pads a short spectrum instead of saying so
        ev = spectrum.evals[spectrum.n_components:]
        return np.pad(ev[: self.n_eigs], (0, max(0, self.n_eigs - len(ev))))


def test_a_correct_plugin_passes():
    out = check_descriptor(FirstEigenvalues)
    clouds = {f"{op}@pointcloud" for op in OPERATORS.names() if "pointcloud" in OPERATORS.get(op).kinds}
    assert set(out) == set(OPERATORS.names()) | clouds and all(v.shape == (5,) for v in out.values())


@pytest.mark.parametrize("cls,fault", [
    (OrderDependent, "renumbering"), (WrongLength, "n_features"), (AltersParams, "verbatim"),
    (NotFinite, "non-finite"), (Padded, "too few eigenpairs"),
])
def test_the_check_catches_broken_descriptors(cls, fault):
    with pytest.raises(AssertionError, match=fault):
        check_descriptor(cls, operators=["cotangent"])


def test_a_plugin_from_an_entry_point_passes_without_a_yaml(monkeypatch):
    import specdesc.registry as reg

    class _EP:
        name, value = "first_eigenvalues", "someone_elses_package:FirstEigenvalues"

        def load(self):
            return FirstEigenvalues

    r = reg.Registry("descriptor", entry_point_group="specdesc.descriptors")
    monkeypatch.setattr(reg, "entry_points", lambda group: [_EP()])
    cls = r.get("first_eigenvalues")
    assert cls.name == "first_eigenvalues" and not (CONF / "first_eigenvalues.yaml").exists()
    check_descriptor(cls, operators=["graph"])


def test_the_documented_descriptor_example_is_one_short_file_that_passes_the_check(scratch_descriptors, tmp_path,
                                                                                  monkeypatch):
    section = (ROOT / "docs" / "extending.md").read_text()
    code = re.search(r"```python\n(.*?)```", section, re.S).group(1)
    body = [ln for ln in code.splitlines() if ln.strip()]
    assert len(body) <= 20, f"the documented descriptor is {len(body)} lines"
    name = re.search(r'@register_descriptor\("(\w+)"\)', code).group(1)
    module = re.search(r"# (\w+)\.py", code).group(1)
    (tmp_path / f"{module}.py").write_text(code)
    monkeypatch.syspath_prepend(str(tmp_path))
    monkeypatch.delitem(sys.modules, module, raising=False)
    importlib.import_module(module)  # registers it, as a user's import would
    cls = DESCRIPTORS.get(name)
    check_descriptor(cls)
    assert specdesc.describe(icosphere(3), name, cache=False).shape == (cls().n_features(),)


# --- declared parameter types (issue 22, finding 2) ------------------------------------------------
@pytest.mark.parametrize("name", ["lesi", "lle", "diffusion_map"])
def test_normalize_takes_a_boolean_only(name):
    """normalize=False, 'no' and 'none' all gave the normalized descriptor (their truthiness)."""
    m = icosphere(3)
    raw = describe(m, name, normalize=False, cache=False, n_eigs=5)
    assert not np.allclose(raw, describe(m, name, cache=False, n_eigs=5))
    for bad in ("no", "none", "False", 0, 1):
        with pytest.raises(SpecdescError, match=r"normalize must be true or false, got"):
            describe(m, name, normalize=bad, cache=False, n_eigs=5)
    # the command line reads False / false / 0-free JSON as a boolean, and refuses a word it cannot read as one
    cli = [sys.executable, "-m", "specdesc", "describe", str(ROOT / "tests/data/bad/utf8_bom.off"), "-d", name,
           "-p", "n_eigs=2", "--no-cache"]
    for spelling in ("False", "false"):
        r = subprocess.run(cli + ["-p", f"normalize={spelling}"], capture_output=True, text=True, timeout=120)
        off = describe(ROOT / "tests/data/bad/utf8_bom.off", name, normalize=False, n_eigs=2, cache=False)
        assert r.returncode == 0 and np.allclose([float(v) for v in r.stdout.split()], off), r.stderr
    r = subprocess.run(cli + ["-p", "normalize=no"], capture_output=True, text=True, timeout=120)
    assert r.returncode == 2 and "normalize must be true or false, got 'no'" in r.stderr


def test_hydra_holds_a_boolean_to_its_type(tmp_path):
    """The descriptor's node is typed from its signature: a word that is not a boolean fails at composition,
    and yes/no are YAML's booleans (``normalize=no`` is the raw spectrum, not a truthy string)."""
    from hydra import compose, initialize_config_dir
    from hydra.errors import ConfigCompositionException

    from experiments.runner import run

    with initialize_config_dir(config_dir=str(ROOT / "conf"), version_base="1.3"):
        with pytest.raises(ConfigCompositionException):
            compose(config_name="config", overrides=["descriptor.params.normalize=maybe"])
        cfg = compose(config_name="config", overrides=["descriptor.params.normalize=no", "dataset.params.n_classes=2",
                                                       "dataset.params.per_class=3", "task.figures=false",
                                                       "compute.n_jobs=1", "compute.prefetch=[]"])
    assert cfg.descriptor.params.normalize is False
    m = run(cfg, tmp_path)
    assert json.loads((tmp_path / "metrics.json").read_text())["descriptor"] == "lesi" and m["n_shapes"] == 6
    with np.load(tmp_path / "features.npz") as z:
        assert json.loads(str(z["params"]))["normalize"] is False and (z["X"][:, 0] > 0).all()  # raw eigenvalues


def test_every_choice_parameter_of_every_descriptor_is_declared_and_checked():
    import typing

    from specdesc.registry import parameter_types

    choices = {}
    for n in NAMES:
        for k, h in parameter_types(DESCRIPTORS.get(n)).items():
            if typing.get_origin(h) is typing.Literal:
                choices[(n, k)] = typing.get_args(h)
    # the choice parameters the built-ins have, each declared as a Literal (so the contract check tries each)
    assert {("shapedna", "normalize"), ("heat_trace", "normalization"), ("gps", "sampling"),
            ("diffusion_map", "t_rule")} <= set(choices)
    with pytest.raises(SpecdescError, match="sampling must be one of 'area', 'vertex', got 'areas'"):
        describe(icosphere(2), "gps", sampling="areas", cache=False)


class LooseFlag(Descriptor):
    """A flag declared as an int, so that "no" would pass: the contract check must say so."""

    n_eigs: int = 3
    flag: int = True

    def compute(self, spectrum):
        return spectrum.nonzero(self.n_eigs) * (2.0 if self.flag else 1.0)


class StrictFlag(Descriptor):
    n_eigs: int = 3
    flag: bool = True

    def compute(self, spectrum):
        return spectrum.nonzero(self.n_eigs) * (2.0 if self.flag else 1.0)


def test_the_contract_check_catches_an_undeclared_or_unchecked_boolean():
    with pytest.raises(AssertionError, match="flag defaults to True but is not declared bool"):
        check_descriptor(LooseFlag, operators=["graph"], pointcloud=False)
    check_descriptor(StrictFlag, operators=["graph"], pointcloud=False)
