"""Hydra entry point: ``python run.py descriptor=lesi dataset=tosca task=retrieval``.

Thin on purpose: the work is in ``experiments/``; the library (``specdesc``) knows nothing of Hydra.
"""

import sys

import hydra
from omegaconf import DictConfig


@hydra.main(version_base="1.3", config_path="conf", config_name="config")
def main(cfg: DictConfig):
    from experiments.runner import hydra_job

    return hydra_job(cfg)


if __name__ == "__main__":
    from experiments.plugins import load_plugins, register_nodes
    from specdesc import SpecdescError

    try:  # plugins=[module, ...] are imported before composition, so that what they register is selectable
        load_plugins(sys.argv[1:])
        register_nodes()
    except SpecdescError as exc:
        sys.exit(f"error: {exc}")
    try:
        main()
    except KeyboardInterrupt:  # Ctrl-C: what is cached stays cached; no traceback
        print("specdesc: interrupted", file=sys.stderr)
        sys.exit(130)
