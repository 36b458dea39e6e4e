"""The notebooks run on a saved run of the synthetic dataset, without solving any eigenproblem."""

from pathlib import Path

import pytest
from hydra import compose, initialize_config_dir

ROOT = Path(__file__).resolve().parents[1]
NOTEBOOKS = sorted((ROOT / "notebooks").glob("*.ipynb"))


@pytest.fixture(scope="module")
def synthetic_run(tmp_path_factory):
    from experiments.runner import run

    out = tmp_path_factory.mktemp("run")
    with initialize_config_dir(config_dir=str(ROOT / "conf"), version_base="1.3"):
        cfg = compose(config_name="config", overrides=["compute.n_jobs=1", "task.figures=false"])
    run(cfg, out)
    return out


def test_there_is_a_notebook_paired_with_a_script():
    assert NOTEBOOKS
    for nb in NOTEBOOKS:
        assert nb.with_suffix(".py").exists(), f"{nb.name} has no jupytext .py twin"


@pytest.mark.parametrize("nb_path", NOTEBOOKS, ids=[p.name for p in NOTEBOOKS])
def test_notebook_matches_its_script(nb_path):
    jupytext = pytest.importorskip("jupytext")
    a = jupytext.read(nb_path)
    b = jupytext.read(nb_path.with_suffix(".py"))
    assert [c.source for c in a.cells] == [c.source for c in b.cells], "run: jupytext --sync notebooks/*.py"


@pytest.mark.parametrize("nb_path", NOTEBOOKS, ids=[p.name for p in NOTEBOOKS])
def test_notebook_executes_on_a_saved_run(nb_path, synthetic_run, monkeypatch, tmp_path):
    nbformat = pytest.importorskip("nbformat")
    nbclient = pytest.importorskip("nbclient")
    empty_cache = tmp_path / "cache"
    monkeypatch.setenv("RUN_DIR", str(synthetic_run))
    monkeypatch.setenv("FIGURE_DIR", str(tmp_path))
    monkeypatch.setenv("SPECDESC_CACHE", str(empty_cache))
    nb = nbformat.read(nb_path, as_version=4)
    nbclient.NotebookClient(nb, timeout=300, kernel_name="python3", resources={"metadata": {"path": str(tmp_path)}}).execute()
    assert (tmp_path / "notebook_descriptors.png").stat().st_size > 10_000
    assert not empty_cache.exists() or not any(empty_cache.rglob("*.npz")), "the notebook solved an eigenproblem"
