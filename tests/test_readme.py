"""Every command of the README works: its `python run.py` lines compose (each is one valid Hydra run),
its Python quickstart runs, and it stays a front door of at most 150 lines."""

import re
import subprocess
import sys
from pathlib import Path

from hydra import compose, initialize_config_dir

import experiments.runner  # noqa: F401  (registers the config nodes made from the registries, as the app does)

ROOT = Path(__file__).resolve().parents[1]
README = (ROOT / "README.md").read_text()


def _blocks(lang):
    return re.findall(rf"```{lang}\n(.*?)```", README, re.S)


def test_the_readme_is_a_front_door():
    assert len(README.splitlines()) <= 150
    first = _blocks("bash")[0]
    assert "make run" in first and "make test" in first  # the two commands, first


def test_every_run_command_of_the_readme_composes():
    lines = [ln.split("#")[0].strip() for b in _blocks("bash") for ln in b.splitlines()]
    runs = [ln for ln in lines if ln.startswith("python run.py")]
    assert len(runs) >= 6
    with initialize_config_dir(config_dir=str(ROOT / "conf"), version_base="1.3"):
        for ln in runs:
            overrides = [a for a in ln.split()[2:] if a != "-m"]
            cfg = compose(config_name="config", overrides=overrides)
            assert cfg.task.name, ln


def test_the_python_quickstart_runs(tmp_path):
    from specdesc import write_mesh
    from specdesc.mesh.shapes import blob

    write_mesh(blob(2, seed=1), tmp_path / "cat0.off")
    code = _blocks("python")[0].replace("n_jobs=2", "n_jobs=1")
    code += "\nassert x.shape == (33,) and 0 <= scores['mAP'] <= 1\nprint('ok')\n"
    r = subprocess.run([sys.executable, "-c", code], cwd=tmp_path, capture_output=True, text=True, timeout=600,
                       env={**__import__("os").environ, "SPECDESC_CACHE": str(tmp_path / "cache")})
    assert r.returncode == 0 and r.stdout.strip().endswith("ok"), r.stderr[-2000:]
