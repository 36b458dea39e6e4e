"""A plugin is one file, for all four families: a package installed with entry points adds a descriptor,
an operator, a dataset and a transformation, each one module and no yaml, and the command line selects
each by name (issue 23)."""

import json
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]

FILES = {
    # a descriptor: the first nonzero eigenvalues over the first one
    "toyplug/ratios.py": '''
from specdesc import Descriptor, register_descriptor

@register_descriptor("eigen_ratios")
class EigenRatios(Descriptor):
    """The first nonzero eigenvalues over the first: scale invariant."""

    label = "eigen ratios"
    n_eigs: int = 5

    def compute(self, spectrum):
        lam = spectrum.nonzero(self.n_eigs)
        return lam / lam[0]
''',
    # an operator: the combinatorial (uniform-weight) graph Laplacian of a mesh's edges
    "toyplug/umbrella.py": '''
import numpy as np
import scipy.sparse as sp
from specdesc.operators.base import register_operator

@register_operator("umbrella", area_mass=False)
def umbrella(mesh, *, weight: float = 1.0):
    """L = D - W with every edge weighted ``weight``; B = D."""
    e = mesh.edges
    n = mesh.n_verts
    W = sp.coo_matrix((np.full(len(e), weight), (e[:, 0], e[:, 1])), shape=(n, n))
    W = (W + W.T).tocsc()
    D = sp.diags(np.asarray(W.sum(axis=1)).ravel(), format="csc")
    return (D - W).tocsc(), D
''',
    # a dataset: generated spheres and tori
    "toyplug/blobs.py": '''
from specdesc.datasets.base import Dataset, ShapeRecord, register_dataset
from specdesc.mesh.shapes import blob

@register_dataset("toy_blobs")
class ToyBlobs(Dataset):
    """Seeded random blobs in two classes (subdivision 2 and 3)."""

    kind = "mesh"

    def __init__(self, per_class: int = 3, classes: list | None = None):
        super().__init__()
        self._records = [ShapeRecord(f"{c}{i}", c, None, ((c, i),)) for c in ("coarse", "fine")
                         for i in range(per_class)]
        self.keep_classes(classes)

    def load(self, record):
        (c, i), = record.spec
        return blob(2 if c == "coarse" else 3, seed=i).renamed(record.name)
''',
    # a transformation at five strengths: every vertex pushed out along the x axis
    "toyplug/stretch.py": '''
import numpy as np
from specdesc.perturbations.base import Strength, at_strength, register_perturbation

@register_perturbation("stretch", label="stretch", strengths="x scaled by 1.1, 1.2, 1.4, 1.7, 2")
def stretch(mesh, *, strength: Strength = 3, seed: int = 0):
    """Scale the x coordinates by the strength's factor."""
    f = at_strength("stretch", (1.1, 1.2, 1.4, 1.7, 2.0), strength)
    return mesh.with_verts(mesh.verts * np.array([f, 1.0, 1.0]))
''',
    "toyplug/__init__.py": "",
    # what pip writes when it installs such a package: its metadata and entry points
    "toyplug-0.1.dist-info/METADATA": "Metadata-Version: 2.1\nName: toyplug\nVersion: 0.1\n",
    "toyplug-0.1.dist-info/entry_points.txt": '''
[specdesc.descriptors]
eigen_ratios = toyplug.ratios:EigenRatios

[specdesc.operators]
umbrella = toyplug.umbrella:umbrella

[specdesc.datasets]
toy_blobs = toyplug.blobs:ToyBlobs

[specdesc.perturbations]
stretch = toyplug.stretch:stretch
''',
}


@pytest.fixture(scope="module")
def installed(tmp_path_factory):
    """The toy package installed into a folder of its own, as pip leaves one: its modules beside its
    dist-info with the entry points (no pip, no network)."""
    site = tmp_path_factory.mktemp("toyplug") / "site"
    for name, text in FILES.items():
        (site / name).parent.mkdir(parents=True, exist_ok=True)
        (site / name).write_text(text.lstrip())
    (site / "toyplug-0.1.dist-info" / "RECORD").write_text(
        "".join(f"{n},,\n" for n in FILES) + "toyplug-0.1.dist-info/RECORD,,\n")
    return site


def _run(site: Path, tmp: Path, *overrides: str) -> dict:
    tmp.mkdir(parents=True, exist_ok=True)
    env = {**__import__("os").environ, "PYTHONPATH": f"{site}:{ROOT}"}
    r = subprocess.run([sys.executable, str(ROOT / "run.py"), *overrides, "compute.n_jobs=1", "compute.prefetch=[]",
                        "task.figures=false", f"paths.output={tmp}", f"paths.cache={tmp / 'cache'}"],
                       cwd=tmp, capture_output=True, text=True, timeout=600, env=env)
    assert r.returncode == 0, r.stderr[-3000:]
    (m,) = tmp.rglob("metrics.json")
    return json.loads(m.read_text())


def test_each_one_file_plugin_runs_from_the_command_line(installed, tmp_path):
    tiny = ["dataset.params.n_classes=2", "dataset.params.per_class=3"]
    m = _run(installed, tmp_path / "d", "descriptor=eigen_ratios", *tiny)
    assert m["descriptor"] == "eigen_ratios" and m["n_shapes"] == 6 and m["operator"] == "cotangent"
    m = _run(installed, tmp_path / "o", "descriptor=lesi", "descriptor.operator=umbrella", *tiny)
    assert m["operator"] == "umbrella" and m["n_shapes"] == 6
    m = _run(installed, tmp_path / "s", "dataset=toy_blobs", "dataset.params.per_class=2")
    assert m["dataset"] == "toy_blobs" and m["n_shapes"] == 4
    m = _run(installed, tmp_path / "t", "task=robustness", "perturbation=stretch", *tiny)
    assert set(m["settings"]) == {"clean", *(f"stretch {s}" for s in range(1, 6))}
    assert m["settings"]["stretch 5"]["against_clean"]["displacement"] > 0


def test_the_plugin_descriptor_passes_the_contract_check(installed):
    code = ("from specdesc import DESCRIPTORS, OPERATORS; from specdesc.testing import check_descriptor; "
            "out = check_descriptor(DESCRIPTORS.get('eigen_ratios'), operators=['cotangent', 'umbrella'], "
            "pointcloud=False); print(sorted(out), DESCRIPTORS.label('eigen_ratios'), 'umbrella' in OPERATORS)")
    env = {**__import__("os").environ, "PYTHONPATH": f"{installed}:{ROOT}"}
    r = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=300, env=env)
    assert r.returncode == 0, r.stderr[-3000:]
    assert r.stdout.strip() == "['cotangent', 'umbrella'] eigen ratios True"


def test_the_docs_show_a_plugin_of_each_family_and_each_runs(tmp_path):
    """The documentation's operator, dataset and transformation (each one module) register and run as shown."""
    import re

    section = (ROOT / "docs" / "extending.md").read_text()
    blocks = re.findall(r"```python\n(.*?)```", section, re.S)
    modules = {m.group(1): code for code in blocks if (m := re.match(r"# (\w+)\.py\n", code))}
    assert {"my_heat_trace", "umbrella", "toy_blobs", "stretch"} <= set(modules)
    for name, code in modules.items():
        (tmp_path / f"{name}.py").write_text(code)
    check = ("import my_heat_trace, umbrella, toy_blobs, stretch, specdesc\n"
             "from specdesc.datasets import build_dataset\n"
             "from specdesc.perturbations import perturb\n"
             "ds = build_dataset('toy_blobs', per_class=1)\n"
             "m = ds.load(ds.records()[0])\n"
             "print(specdesc.describe(m, 'lesi', operator='umbrella', n_eigs=3, cache=False).shape,\n"
             "      specdesc.describe(perturb(m, 'stretch', strength=5), 'my_heat_trace', cache=False).shape)\n")
    r = subprocess.run([sys.executable, "-c", check], cwd=tmp_path, capture_output=True, text=True, timeout=300)
    assert r.returncode == 0, r.stderr[-3000:]
    assert r.stdout.split() == ["(3,)", "(16,)"]


def _docs_plugins(tmp_path: Path) -> Path:
    import re

    tmp_path.mkdir(parents=True, exist_ok=True)
    section = (ROOT / "docs" / "extending.md").read_text()
    blocks = re.findall(r"```python\n(.*?)```", section, re.S)
    for code in blocks:
        m = re.match(r"# (\w+)\.py\n", code)
        if m:
            (tmp_path / f"{m.group(1)}.py").write_text(code)
    return tmp_path


def test_the_docs_fitted_descriptor_keeps_the_contract_and_runs_with_workers(tmp_path):
    """The extending page's fitted descriptor (one module): the contract check, and ``run.py`` with two workers,
    its vocabulary from the held-out half of the dataset and its retrieval among the other half."""
    import os

    folder = _docs_plugins(tmp_path / "plugins")
    check = ("import my_bins\nfrom specdesc.testing import check_descriptor\n"
             "out = check_descriptor(my_bins.MyBins, operators=['cotangent'], pointcloud=False)\n"
             "print(out['cotangent'].shape, round(float(out['cotangent'].sum()), 6))\n")
    r = subprocess.run([sys.executable, "-c", check], cwd=folder, capture_output=True, text=True, timeout=300)
    assert r.returncode == 0, r.stderr[-3000:]
    assert r.stdout.split() == ["(8,)", "1.0"]
    out = tmp_path / "run"
    args = [sys.executable, str(ROOT / "run.py"), "plugins=[my_bins]", "descriptor=my_bins", "compute.n_jobs=2",
            "dataset.params.n_classes=2", "dataset.params.per_class=4", "task.figures=false",
            f"paths.output={out}", f"paths.cache={out / 'cache'}"]
    r = subprocess.run(args, cwd=folder, capture_output=True, text=True, timeout=600,
                       env={**os.environ, "PYTHONPATH": str(ROOT)})
    assert r.returncode == 0, r.stderr[-3000:]
    (m,) = out.rglob("metrics.json")
    metrics = json.loads(m.read_text())
    assert metrics["n_shapes"] == 4 and "held-out 4 of 8" in metrics["vocabulary"]


@pytest.mark.parametrize("how", ["override", "environment"])
def test_the_extending_pages_commands_run_with_worker_processes(tmp_path, how):
    """Issue 33: plugins were imported in the parent only, so an operator or a transformation named by a
    string was unknown in every joblib worker ("every one of the 60 shapes of synthetic failed for shapedna
    ... unknown operator 'umbrella'"). The extending page's commands with two worker processes, the plugin
    named by ``plugins=[...]`` or by ``SPECDESC_PLUGINS``."""
    import os

    folder = _docs_plugins(tmp_path / "plugins")
    env = {**os.environ, "PYTHONPATH": str(ROOT)}
    runs = {"operator": (["umbrella"], ["descriptor=shapedna", "descriptor.operator=umbrella",
                                       "dataset.params.n_classes=2", "dataset.params.per_class=3"]),
            "transformation": (["stretch", "toy_blobs"], ["dataset=toy_blobs", "dataset.params.per_class=3",
                                                          "task=robustness", "perturbation=stretch"])}
    for what, (modules, overrides) in runs.items():
        out = tmp_path / what
        args = [sys.executable, str(ROOT / "run.py"), *overrides, "compute.n_jobs=2", "compute.backend=joblib",
                "task.figures=false", f"paths.output={out}", f"paths.cache={out / 'cache'}"]
        if how == "override":
            args.insert(2, f"plugins=[{','.join(modules)}]")
            run_env = env
        else:
            run_env = {**env, "SPECDESC_PLUGINS": ",".join(modules)}
        r = subprocess.run(args, cwd=folder, capture_output=True, text=True, timeout=600, env=run_env)
        assert r.returncode == 0, r.stderr[-3000:]
        (m,) = out.rglob("metrics.json")
        metrics = json.loads(m.read_text())
        if what == "operator":
            assert metrics["operator"] == "umbrella" and metrics["n_shapes"] == 6 and not metrics.get("failures")
        else:
            assert set(metrics["settings"]) == {"clean", *(f"stretch {s}" for s in range(1, 6))}
            assert metrics["settings"]["stretch 5"]["against_clean"]["displacement"] > 0


def test_an_unknown_name_says_which_plugin_modules_were_imported(tmp_path, monkeypatch):
    import specdesc
    from specdesc import OPERATORS, SpecdescError
    from specdesc._plugins import _LOADED

    (tmp_path / "nothing_here.py").write_text("X = 1\n")
    monkeypatch.setattr("specdesc._plugins._LOADED", dict(_LOADED))
    specdesc.load_plugins(["nothing_here"], search=str(tmp_path))
    with pytest.raises(SpecdescError, match=r"plugin modules imported in this process: .*nothing_here.*none of them "
                                            r"registers the operator 'umbrela'"):
        OPERATORS.get("umbrela")
