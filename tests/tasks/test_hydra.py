"""The Hydra front end: every config option composes, tasks run end to end on synthetic data."""

import json
import subprocess
import sys
from pathlib import Path

import pytest
from hydra import compose, initialize_config_dir
from omegaconf import OmegaConf

from experiments.config import dataset_from_cfg, descriptor_from_cfg
from experiments.runner import run
from specdesc import SpecdescError

ROOT = Path(__file__).resolve().parents[2]
CONF = ROOT / "conf"
#: groups a run selects (svm is a block the classifying tasks take through their defaults lists)
GROUPS = sorted({p.name for p in CONF.iterdir() if p.is_dir() and p.name != "svm"} | {"descriptor", "dataset"})


def _options():
    """Every option of every group: the yaml presets and the nodes made from the registries."""
    import experiments  # noqa: F401  (stores the registries' nodes)
    from specdesc import DESCRIPTORS
    from specdesc.datasets import DATASETS
    from specdesc.perturbations import PERTURBATIONS

    made = {"descriptor": DESCRIPTORS.names(), "dataset": DATASETS.names(), "perturbation": PERTURBATIONS.names()}
    return sorted({(g, p.stem) for g in GROUPS for p in (CONF / g).glob("*.yaml")}
                  | {(g, n) for g, names in made.items() for n in names})


OPTIONS = _options()
GRAPH = {"t_rule": "dmax", "alpha": 0.0, "n_neighbors": 10}
TINY = ["dataset.params.n_classes=3", "dataset.params.per_class=4", "compute.n_jobs=1", "compute.prefetch=[]"]


def cfg_with(overrides):
    with initialize_config_dir(config_dir=str(CONF), version_base="1.3"):
        return compose(config_name="config", overrides=overrides)


def test_groups_exist():
    assert {"descriptor", "dataset", "task", "compute", "paths"} <= set(GROUPS)


@pytest.mark.parametrize("group,option", OPTIONS, ids=[f"{g}={o}" for g, o in OPTIONS])
def test_every_option_composes(group, option, tmp_path):
    extra = ["dataset.params.root=" + str(tmp_path)] if (group, option) == ("dataset", "folder") else []
    if group == "perturbation":  # the group belongs to task=robustness
        extra.append("task=robustness")
    cfg = cfg_with([f"{group}={option}"] + extra)
    if group == "experiment":  # presets write into the global config
        preset = option.removesuffix("_quick")
        # experiment=tuning runs task=tune; experiment=robustness_bags is the benchmark with the bags as its rows
        assert cfg.task.name == {"tuning": "tune", "robustness_bags": "robustness_benchmark"}.get(preset, preset)
    else:
        assert cfg[group] is not None
    if group == "descriptor":
        d = descriptor_from_cfg(cfg.descriptor, kind="mesh")
        assert d.name == option and cfg.descriptor.operator is None and d.operator_params is None
        assert d.operator == type(d).default_operator  # its own operator for meshes
    if group == "dataset":
        try:
            ds = dataset_from_cfg(cfg)
            assert len(ds) > 0
        except SpecdescError as exc:  # real data absent, or an empty folder: a clear message
            assert option in ("tosca", "shrec07", "shrec07_mcgill", "mcgill", "folder"), exc
            assert str(exc)


def test_retrieval_end_to_end(tmp_path):
    cfg = cfg_with(TINY)
    m = run(cfg, tmp_path)
    for k in ("NN", "FT", "ST", "E", "DCG"):
        assert 0.0 <= m[k] <= 1.0
    assert m["n_shapes"] == 12 and m["n_failed"] == 0
    saved = json.loads((tmp_path / "metrics.json").read_text())
    assert saved["NN"] == m["NN"] and saved["descriptor"] == "lesi" and saved["dataset"] == "synthetic"
    assert saved["ci"]["NN"][0] <= saved["NN"] <= saved["ci"]["NN"][1]  # bootstrap 95% interval over the queries
    prov = saved["provenance"]  # where the numbers came from
    assert prov["specdesc"]["version"] and {"numpy", "scipy", "libigl", "pymeshlab", "cholespy"} <= set(prov["packages"])
    # where each of the 12 came from: a solve, the spectrum cache, or the feature cache (a docs build before the
    # tests fills it with these very shapes)
    assert sum(v for k, v in prov["solves"].items() if k in ("dense", "block-lanczos", "arpack", "cache", "features")) >= 12, \
        prov["solves"]
    assert any(b["user_api"] == "blas" for b in prov["blas"])
    for f in ("features.npz", "pca.png", "distances.png", "config.yaml"):
        assert (tmp_path / f).stat().st_size > 0


def test_classification_end_to_end_with_ttest(tmp_path):
    cfg = cfg_with(TINY + ["task=classification", "task.n_splits=3", "task.n_repeats=2", "descriptor=shapedna_normalized",
                           "task.compare_to=lesi"])
    m = run(cfg, tmp_path)
    assert len(m["fold_accuracies"]) == 6 and 0 <= m["accuracy_mean"] <= 1
    assert m["ttest"]["against"] == "lesi" and len(m["ttest"]["accuracies_a"]) == 6  # 2 repeats x 3 folds
    assert (tmp_path / "confusion.png").exists() and (tmp_path / "features_lesi.npz").exists()


def test_multirun_collect_and_failed_job_isolation(tmp_path):
    """A real `python run.py -m` sweep: two jobs fail (9 synthetic classes; there are 8), the sweep
    goes on, and experiments.collect tables the rest."""
    sweep = tmp_path / "sweep"
    tiny = [o for o in TINY if "n_classes" not in o]
    cmd = [sys.executable, "run.py", "-m", "descriptor=lesi,shapedna", "dataset.params.n_classes=3,9",
           *tiny, "task.figures=false", f"hydra.sweep.dir={sweep}", f"paths.output={tmp_path}"]
    r = subprocess.run(cmd, cwd=ROOT, capture_output=True, text=True, timeout=300)
    assert r.returncode == 2, r.stderr[-2000:]  # some jobs failed: the sweep says so (all failed: 1)
    assert "2 of 4 jobs failed:" in r.stderr and "Traceback" not in r.stderr, r.stderr[-2000:]
    errors = sorted(sweep.rglob("error.json"))
    assert len(errors) == 2 and "n_classes must be 1..8" in json.loads(errors[0].read_text())["error"]
    c = subprocess.run([sys.executable, "-m", "experiments.collect", str(sweep)], cwd=ROOT, capture_output=True,
                       text=True, check=True)
    table = (sweep / "results.md").read_text()
    assert table == c.stdout
    assert "| specdesc |" in table or " specdesc |" in table.splitlines()[2]  # each run's version and commit
    p = subprocess.run([sys.executable, "-m", "experiments.collect", str(sweep), "--provenance"], cwd=ROOT,
                       capture_output=True, text=True, check=True)
    assert "Provenance:" in p.stdout and "numpy" in p.stdout and "Spectra:" in p.stdout
    assert "| retrieval | synthetic | lesi |" in table and "| retrieval | synthetic | shapedna |" in table
    assert (sweep / "results.csv").read_text().count("\n") == 5  # header + 4 runs (2 failed)


def test_joblib_launcher_sweep(tmp_path):
    pytest.importorskip("hydra_plugins.hydra_joblib_launcher")
    sweep = tmp_path / "sweep"
    cmd = [sys.executable, "run.py", "-m", "hydra/launcher=joblib", "hydra.launcher.n_jobs=2",
           "descriptor=lesi,shapedna_normalized", *TINY, "task.figures=false", f"hydra.sweep.dir={sweep}",
           f"paths.output={tmp_path}"]
    r = subprocess.run(cmd, cwd=ROOT, capture_output=True, text=True, timeout=300)
    assert r.returncode == 0, r.stderr[-2000:]
    got = sorted(json.loads(p.read_text())["descriptor"] for p in sweep.rglob("metrics.json"))
    assert got == ["lesi", "shapedna_normalized"]


@pytest.mark.parametrize("overrides,operator,params", [
    (["descriptor=shapedna", "descriptor.operator=robust"], "robust", {"mollify_factor": 1e-5, "n_neighbors": 30}),
    (["descriptor=shapedna", "descriptor.operator_params.mass=barycentric"], "cotangent", {"mass": "barycentric"}),
    (["descriptor=lesi", "descriptor.operator=cotangent"], "cotangent", {"mass": "voronoi"}),
    (["descriptor=lesi", "descriptor.operator_params.t=0.5"], "graph", {"t": 0.5, **GRAPH}),
    (["descriptor=gps", "descriptor.operator=graph"], "graph", {"t": None, **GRAPH}),
])
def test_the_operator_is_one_override(overrides, operator, params):
    d = descriptor_from_cfg(cfg_with(overrides).descriptor)
    req = d.request()
    assert req.operator == operator and req.operator_params == params


def test_an_operator_parameter_the_operator_lacks_is_refused(tmp_path):
    cfg = cfg_with(TINY + ["descriptor=shapedna", "descriptor.operator=robust",
                           "descriptor.operator_params.mass=barycentric"])
    with pytest.raises(SpecdescError, match="operator 'robust' has no parameter mass"):
        run(cfg, tmp_path)


def test_an_operator_sweep_solves_each_operator_once_per_shape(tmp_path, monkeypatch):
    """The issue's sweep, in process: shapedna and lesi on cotangent, graph and robust share one
    solve per (shape, operator) through the cache, whichever descriptor asked first."""
    from specdesc.spectrum import compute as compute_mod

    calls = []
    real = compute_mod.eigensolve
    monkeypatch.setattr(compute_mod, "eigensolve", lambda A, B, k, **kw: calls.append(k) or real(A, B, k, **kw))
    got = {}
    for d in ("shapedna", "lesi"):
        for op in ("cotangent", "graph", "robust"):
            cfg = cfg_with(TINY[:-1] + [f"descriptor={d}", f"descriptor.operator={op}", f"paths.cache={tmp_path}",
                                        "task.figures=false"])
            m = run(cfg, tmp_path / f"{d}_{op}")
            assert m["operator"] == op and m["n_failed"] == 0
            got[d, op] = m["FT"]
    assert len(calls) == 3 * 12  # 12 shapes, three operators
    assert len(list((tmp_path / "spectra").rglob("*.npz"))) == 3 * 12
    assert got["lesi", "graph"] != got["lesi", "cotangent"]


def test_the_paper_preset_composes_groups_and_refuses_single_ones(tmp_path):
    cfg = cfg_with(["experiment=paper"])
    assert "descriptor" not in cfg and "dataset" not in cfg and "perturbation" not in cfg
    assert set(cfg.task.datasets) == {"tosca", "shrec07", "shrec07_mcgill"} and cfg.task.datasets.tosca.name == "tosca"
    assert cfg.task.svm_dataset == "shrec07_mcgill"  # Table 2 on the McGill stand-in
    import yaml

    for p in ("noise", "scale", "downsample"):  # perturbation settings live only in conf/perturbation
        assert OmegaConf.to_container(cfg.task.robustness.perturbations[p]) == yaml.safe_load(
            (CONF / "perturbation" / f"{p}.yaml").read_text())
    quick = cfg_with(["experiment=paper_quick"])
    assert set(quick.task.datasets) == {"synthetic"}
    for extra, fix in ((["descriptor=gps"], "task.descriptors"), (["dataset=tosca"], "task.datasets"),
                       (["+perturbation=noise"], "task.robustness.perturbations")):
        with pytest.raises(SpecdescError, match=f"does not use the .* group.*{fix}"):
            run(cfg_with(["experiment=paper_quick"] + extra), tmp_path)
    assert cfg_with(["task=paper"]).get("descriptor") is None


def test_classification_runs_on_the_default_dataset(tmp_path):
    """The trial's finding: `python run.py task=classification` failed after computing every feature."""
    m = run(cfg_with(["task=classification", "compute.n_jobs=1", "task.figures=false"]), tmp_path)
    assert m["n_splits"] == 10 and m["n_shapes"] == 60 and 0 <= m["accuracy_mean"] <= 1


def test_too_few_shapes_for_the_folds_is_refused_before_any_solve(tmp_path, solves):
    cfg = cfg_with(TINY + ["task=classification"])
    with pytest.raises(SpecdescError, match=r"10-fold .* largest class of synthetic has 4 .*task\.n_splits=4"):
        run(cfg, tmp_path)
    assert solves == []


def test_a_folder_or_mcgill_without_root_names_the_override():
    """The trial's finding: the messages suggested dataset.root=..., which Hydra refuses, and began '???:'."""
    for name in ("folder", "mcgill"):
        with pytest.raises(SpecdescError) as ei:
            dataset_from_cfg(cfg_with([f"dataset={name}"]))
        msg = str(ei.value)
        assert "dataset.params.root=" in msg and not msg.startswith("???") and "dataset.root=" not in msg


def test_a_sweep_whose_jobs_all_fail_says_so_in_one_line_each_and_exits_non_zero(tmp_path):
    """Issue 22, finding 5: such a sweep exited 0, with a whole traceback for a config error."""
    sweep = tmp_path / "sweep"
    r = subprocess.run([sys.executable, "run.py", "-m", "descriptor=lesi,shapedna", "descriptor.params.n_eigs=-1",
                        *TINY, f"hydra.sweep.dir={sweep}", f"paths.output={tmp_path}"], cwd=ROOT, capture_output=True,
                       text=True, timeout=300)
    assert r.returncode == 1, r.stderr[-2000:]
    assert "Traceback" not in r.stderr and "2 of 2 jobs failed:" in r.stderr
    assert r.stderr.count("n_eigs must be an integer >= 1, got -1") >= 2


def test_collect_puts_every_swept_key_in_a_column(tmp_path):
    """Issue 22: a sweep over n_eigs x distance gave four identical-looking rows."""
    sweep = tmp_path / "sweep"
    cmd = [sys.executable, "run.py", "-m", "descriptor=shapedna", "descriptor.params.n_eigs=5,10",
           "task.distance=euclidean,wesd", *TINY, "task.figures=false", f"hydra.sweep.dir={sweep}",
           f"paths.output={tmp_path}"]
    r = subprocess.run(cmd, cwd=ROOT, capture_output=True, text=True, timeout=600)
    assert r.returncode == 0, r.stderr[-2000:]
    c = subprocess.run([sys.executable, "-m", "experiments.collect", str(sweep)], cwd=ROOT, capture_output=True,
                       text=True, check=True)
    lines = c.stdout.splitlines()
    head = next(ln for ln in lines if ln.startswith("| task"))
    cols = [x.strip() for x in head.strip("|").split("|")]
    assert "descriptor.params.n_eigs" in cols and "task.distance" in cols and cols[-1] == "run_dir"
    rows = [ln for ln in lines if ln.startswith("| retrieval")]
    assert len(rows) == 4 and len(set(rows)) == 4
    keyed = {tuple(x.strip() for x in (row.strip("|").split("|")[cols.index("descriptor.params.n_eigs")],
                                       row.strip("|").split("|")[cols.index("task.distance")])) for row in rows}
    assert keyed == {("5", "euclidean"), ("5", "wesd"), ("10", "euclidean"), ("10", "wesd")}
    assert "Every run: " in c.stdout and "dataset.params.n_classes=3" in c.stdout


def test_a_plugin_module_is_selectable_without_a_yaml(tmp_path):
    """Issue 22: a plugin had to be packaged with an entry point before run.py could use it."""
    (tmp_path / "my_plugin.py").write_text(
        "from specdesc import Descriptor, register_descriptor\n\n"
        "@register_descriptor('first_two')\n"
        "class FirstTwo(Descriptor):\n"
        "    n_eigs: int = 2\n\n"
        "    def compute(self, spectrum):\n"
        "        return spectrum.nonzero(self.n_eigs).copy()\n")
    r = subprocess.run([sys.executable, str(ROOT / "run.py"), "plugins=[my_plugin]", "descriptor=first_two",
                        "descriptor.operator=graph", *TINY, "task.figures=false", f"paths.output={tmp_path / 'out'}"],
                       cwd=tmp_path, capture_output=True, text=True, timeout=300)
    assert r.returncode == 0, r.stderr[-2000:]
    (m,) = (tmp_path / "out").rglob("metrics.json")
    saved = json.loads(m.read_text())
    assert saved["descriptor"] == "first_two" and saved["operator"] == "graph" and saved["n_shapes"] == 12
    r = subprocess.run([sys.executable, str(ROOT / "run.py"), "plugins=[no_such_module]"], cwd=tmp_path,
                       capture_output=True, text=True, timeout=120)
    assert r.returncode == 1 and "plugin module 'no_such_module' could not be imported" in r.stderr


def test_late_checks_fail_before_any_work(tmp_path, monkeypatch):
    """Issue 22, finding 15: representation.n_points=0 failed once per shape, wesd on LESI after every
    descriptor was computed."""
    import specdesc.pipeline

    monkeypatch.setattr(specdesc.pipeline, "describe_shape", lambda *a, **k: pytest.fail("work was done"))
    with pytest.raises(SpecdescError, match="n_points must be an integer >= 1 or null, got 0"):
        run(cfg_with([*TINY, "representation=pointcloud", "representation.n_points=0"]), tmp_path)
    with pytest.raises(SpecdescError, match="wesd is a distance between spectra .*lesi's values are not eigenvalues"):
        run(cfg_with([*TINY, "task.distance=wesd"]), tmp_path)
    with pytest.raises(SpecdescError, match="t must be a number > 0 or null, got -1"):
        run(cfg_with([*TINY, "descriptor.operator_params.t=-1"]), tmp_path)
    with pytest.raises(SpecdescError, match="n_jobs must be a number of worker processes"):
        run(cfg_with([*TINY, "compute.n_jobs=0"]), tmp_path)


def test_robustness_runs_write_their_features(tmp_path):
    run(cfg_with([*TINY, "task=robustness", "perturbation=noise", "task.figures=false"]), tmp_path)
    names = sorted(p.name for p in tmp_path.glob("features*.npz"))
    assert names[0] == "features.npz" and len(names) == 4, names  # clean + three noise levels


def _interrupt_when(tmp_path, sign) -> tuple[int, str]:
    """Start a parallel run, wait (without a fixed sleep) until ``sign(run_dir, stderr_so_far)`` says it
    got there, send SIGINT to its process group as a terminal does; returns (exit code, stderr), or None
    when the run ended before the sign."""
    import os
    import signal
    import threading
    import time

    p = subprocess.Popen([sys.executable, "run.py", "compute.cache=false", "compute.n_jobs=2",
                          "dataset.params.per_class=60", f"paths.output={tmp_path}"], cwd=ROOT,
                         stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True, start_new_session=True)
    err: list[str] = []
    reader = threading.Thread(target=lambda: err.extend(iter(lambda: p.stderr.read(1), "")), daemon=True)
    reader.start()
    while not sign(tmp_path, "".join(err), p.pid):
        if p.poll() is not None:
            return None
        time.sleep(0.05)  # polling for the sign, not waiting for a time
    os.killpg(p.pid, signal.SIGINT)
    p.wait(timeout=120)
    reader.join(timeout=10)
    return p.returncode, "".join(err)


def test_ctrl_c_stops_a_parallel_run_in_one_line(tmp_path):
    """Issue 22: Ctrl-C printed a joblib traceback (and one per worker). Issue 33: in the first seconds (while
    importing) it gave a raw KeyboardInterrupt traceback, and a test that slept a fixed 6 s failed on a
    loaded machine. SIGINT to the whole process group at three signs: the application is importing, the run has
    written its config (the workers start), the progress bar moves (the workers compute); the first read off
    the process's memory (it has loaded numpy: its imports are under way)."""
    def rss_mb(pid: int) -> float:
        try:
            with open(f"/proc/{pid}/status") as fh:
                return next(int(line.split()[1]) for line in fh if line.startswith("VmRSS")) / 1024
        except (OSError, StopIteration):
            return 0.0

    signs = {  # importing: numpy and more loaded (run.py's imports are under way), no config written yet
        "importing": lambda d, err, pid: rss_mb(pid) > 60 and not any(d.rglob("config.yaml")),
        "config written": lambda d, err, pid: any(d.rglob("config.yaml")),
        "computing": lambda d, err, pid: "shape/s" in err or "s/shape" in err,
    }
    if not Path("/proc/self/status").exists():
        signs.pop("importing")
    for what, sign in signs.items():
        out = _interrupt_when(tmp_path / what.replace(" ", "_"), sign)
        if out is None:
            continue  # it ended before the sign: nothing to interrupt
        code, err = out
        if code == 0 and "interrupted" not in err:
            continue  # it ended between the sign and the signal
        assert code == 130 and "Traceback" not in err and "specdesc: interrupted" in err, (what, err[-2000:])


def test_an_output_folder_that_cannot_be_written_is_one_line(tmp_path):
    """Issue 33, finding 3: three chained tracebacks and Hydra's HYDRA_FULL_ERROR hint."""
    blocker = tmp_path / "a_file"
    blocker.write_text("")
    r = subprocess.run([sys.executable, "run.py", f"paths.output={blocker / 'out'}"], cwd=ROOT, capture_output=True,
                       text=True, timeout=300)
    assert r.returncode == 1 and "Traceback" not in r.stderr and "HYDRA_FULL_ERROR" not in r.stderr
    assert "cannot be written" in r.stderr and len(r.stderr.strip().splitlines()) == 1


def test_a_named_setting_is_chosen_on_the_command_line():
    from experiments.config import descriptor_from_cfg

    cfg = cfg_with(["descriptor=shapedna_normalized", "descriptor.setting=paper"])
    assert descriptor_from_cfg(cfg.descriptor).n_eigs == 33  # the paper's, where the default is now 10
    cfg = cfg_with(["descriptor=shapedna_normalized", "descriptor.setting=paper", "descriptor.params.n_eigs=20"])
    assert descriptor_from_cfg(cfg.descriptor).n_eigs == 20  # a parameter set away from the default wins
    assert descriptor_from_cfg(cfg_with(["descriptor=shapedna_normalized"]).descriptor).n_eigs == 10
