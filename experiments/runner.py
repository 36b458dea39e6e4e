"""Dispatch a composed config to its task; the glue between ``run.py`` (Hydra) and the tasks."""

from __future__ import annotations

import logging
import traceback
from pathlib import Path

from omegaconf import DictConfig, OmegaConf

from specdesc import SpecdescError

from . import classification, descriptors, paper, pointclouds, retrieval, robustness, robustness_benchmark
from .common import write_json

log = logging.getLogger(__name__)

TASKS = {"retrieval": retrieval.run, "classification": classification.run, "robustness": robustness.run,
         "paper": paper.run, "pointclouds": pointclouds.run,
         "descriptors": descriptors.run, "robustness_benchmark": robustness_benchmark.run}


def run(cfg: DictConfig, outdir: str | Path | None = None) -> dict:
    """Run the task ``cfg.task.name`` and return its metrics; outputs go to ``outdir``."""
    name = cfg.task.name
    if name not in TASKS:
        raise SpecdescError(f"unknown task {name!r}; known: {', '.join(sorted(TASKS))}")
    out = Path(outdir) if outdir is not None else Path(cfg.paths.output) / "runs" / "latest"
    out.mkdir(parents=True, exist_ok=True)
    (out / "config.yaml").write_text(OmegaConf.to_yaml(cfg, resolve=True))
    return TASKS[name](cfg, out)


def hydra_job(cfg: DictConfig):
    """Called by ``run.py`` inside Hydra: output in the run directory; in a multirun, a failed job is
    logged (and written to ``error.json``) and the sweep goes on."""
    from hydra.core.hydra_config import HydraConfig
    from hydra.types import RunMode

    hc = HydraConfig.get()
    outdir = Path(hc.runtime.output_dir)
    try:
        return run(cfg, outdir)
    except Exception as exc:
        if hc.mode != RunMode.MULTIRUN:
            if isinstance(exc, SpecdescError):
                log.error("%s", exc)
                raise SystemExit(f"error: {exc}") from None
            raise
        log.error("job failed: %s\n%s", exc, traceback.format_exc())
        write_json({"task": cfg.task.name, "descriptor": OmegaConf.select(cfg, "descriptor.name"),
                    "operator": OmegaConf.select(cfg, "descriptor.operator"),
                    "dataset": OmegaConf.select(cfg, "dataset.name"), "error": f"{type(exc).__name__}: {exc}"},
                   outdir / "error.json")
        return None
