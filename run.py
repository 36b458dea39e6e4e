"""Hydra entry point: ``python run.py descriptor=lesi dataset=tosca task=retrieval``.

Thin on purpose: the work is in ``experiments/``; the library (``specdesc``) knows nothing of Hydra.
"""

import hydra
from omegaconf import DictConfig


@hydra.main(version_base="1.3", config_path="conf", config_name="config")
def main(cfg: DictConfig):
    from experiments.runner import hydra_job

    return hydra_job(cfg)


if __name__ == "__main__":
    main()
