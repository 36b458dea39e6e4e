"""Dispatch a composed config to its task; the glue between ``run.py`` (Hydra) and the tasks."""

from __future__ import annotations

import json
import logging
import sys
import traceback
from pathlib import Path

from hydra.experimental.callback import Callback
from omegaconf import DictConfig, OmegaConf

from specdesc import SpecdescError

from .plugins import load_plugins
from .report import write_json
from .reports import descriptors, paper, pointclouds, robustness_benchmark, tuning
from .tasks import classification, retrieval, robustness

log = logging.getLogger(__name__)

TASKS = {"retrieval": retrieval.run, "classification": classification.run, "robustness": robustness.run,
         "paper": paper.run, "pointclouds": pointclouds.run,
         "descriptors": descriptors.run, "robustness_benchmark": robustness_benchmark.run,
         "tune": tuning.run}


def apply_paths(cfg: DictConfig) -> None:
    """``paths.cache`` and ``paths.data``, when set, become this process's ``SPECDESC_CACHE`` and
    ``SPECDESC_DATA``: one knob each moves everything specdesc stores (spectra, features, kept meshes
    and the unpacked archives) and where it finds the benchmark archives, in this process and in every
    worker it starts (they inherit the environment)."""
    import os

    for key, env in (("cache", "SPECDESC_CACHE"), ("data", "SPECDESC_DATA")):
        value = OmegaConf.select(cfg, f"paths.{key}")
        if value:
            os.environ[env] = str(Path(str(value)).expanduser().resolve())


def run(cfg: DictConfig, outdir: str | Path | None = None) -> dict:
    """Run the task ``cfg.task.name`` and return its metrics; outputs go to ``outdir``."""
    apply_paths(cfg)
    name = cfg.task.name
    if name not in TASKS:
        raise SpecdescError(f"unknown task {name!r}; known: {', '.join(sorted(TASKS))}")
    out = Path(outdir) if outdir is not None else Path(cfg.paths.output) / "runs" / "latest"
    out.mkdir(parents=True, exist_ok=True)
    (out / "config.yaml").write_text(OmegaConf.to_yaml(cfg, resolve=True))
    return TASKS[name](cfg, out)


def hydra_job(cfg: DictConfig):
    """Called by ``run.py`` inside Hydra: output in the run directory. A single run that fails on bad
    input says so in one line and exits 1; in a multirun, a failed job is logged (one line for an
    input error, the traceback for anything else) and written to ``error.json``, and the sweep goes
    on (:class:`SweepSummary` then ends it non-zero)."""
    from hydra.core.hydra_config import HydraConfig
    from hydra.types import RunMode

    hc = HydraConfig.get()
    outdir = Path(hc.runtime.output_dir)
    try:
        load_plugins([f"plugins=[{','.join(cfg.get('plugins') or [])}]"])  # again in a launcher's worker process
        return run(cfg, outdir)
    except Exception as exc:
        if hc.mode != RunMode.MULTIRUN:
            if isinstance(exc, SpecdescError):
                log.error("%s", exc)
                raise SystemExit(f"error: {exc}") from None
            raise
        job = f"job {hc.job.num} ({' '.join(hc.overrides.task)})"
        if isinstance(exc, SpecdescError):
            log.error("%s failed: %s", job, exc)
        else:
            log.error("%s failed: %s\n%s", job, exc, traceback.format_exc())
        write_json({"task": cfg.task.name, "descriptor": OmegaConf.select(cfg, "descriptor.name"),
                    "operator": OmegaConf.select(cfg, "descriptor.operator"),
                    "dataset": OmegaConf.select(cfg, "dataset.name"), "overrides": list(hc.overrides.task),
                    "error": f"{type(exc).__name__}: {exc}"}, outdir / "error.json")
        return None


def sweep_failures(sweep_dir: str | Path) -> tuple[int, list[dict]]:
    """(jobs, failures) of a multirun directory: its job folders (those Hydra wrote ``.hydra`` into)
    and the ``error.json`` of those that failed."""
    root = Path(sweep_dir)
    jobs = {p.parent for p in root.rglob(".hydra") if p.parent != root}
    errors = []
    for e in sorted(root.rglob("error.json")):
        try:
            errors.append({"dir": str(e.parent), **json.loads(e.read_text())})
        except (OSError, ValueError):
            errors.append({"dir": str(e.parent), "error": "error.json unreadable"})
    return max(len(jobs), len(errors)), errors


class SweepSummary(Callback):
    """Hydra callback (``hydra.callbacks`` in ``conf/config.yaml``): at the end of a multirun, say how
    many jobs failed and why, and end the process with status 2 when any did (1 when all did), as
    a failed single run ends with 1: a sweep whose jobs failed never looks like a success."""

    def on_multirun_end(self, config: DictConfig, **kwargs) -> None:
        n, errors = sweep_failures(config.hydra.sweep.dir)
        if not errors:
            return
        lines = [f"{len(errors)} of {n} jobs failed:"] + [f"  {Path(e['dir']).name}: {e.get('error')}" for e in errors]
        print("\n".join(lines), file=sys.stderr)
        raise SystemExit(1 if len(errors) >= n else 2)
