"""Plugins for the command line: modules imported before Hydra composes, and config nodes for
registered plugins that have no yaml.

``python run.py plugins=[my_descriptors] descriptor=my_heat_trace`` imports ``my_descriptors``
(from the working directory or ``PYTHONPATH``; ``SPECDESC_PLUGINS=a,b`` does the same) before the
config is composed, so that what it registers is selectable at once. A registered descriptor,
dataset or transformation without a yaml of its own under ``conf/`` gets a node made from its
signature's defaults (:func:`register_nodes`): ``descriptor=NAME``, ``dataset=NAME`` and
``perturbation=NAME`` work for it as for the built-ins, and so do entry-point plugins.
"""

from __future__ import annotations

import importlib
import logging
import os
import re
import sys
from pathlib import Path
from typing import Any

from specdesc import SpecdescError

log = logging.getLogger(__name__)

#: the config tree shipped with the repository
CONF_DIR = Path(__file__).resolve().parents[1] / "conf"


def plugin_modules(argv: list[str]) -> list[str]:
    """The modules named by a ``plugins=...`` override (``plugins=[a,b]``, ``plugins=a``, ``+plugins=a``)
    in ``argv`` and by ``$SPECDESC_PLUGINS`` (comma-separated), in that order, each once."""
    names = [n for n in os.environ.get("SPECDESC_PLUGINS", "").split(",") if n.strip()]
    for arg in argv:
        m = re.fullmatch(r"\+{0,2}plugins=\[?([^\]]*)\]?", arg)
        if m:
            names += [n for n in m.group(1).split(",") if n.strip()]
    return list(dict.fromkeys(n.strip().strip("'\"") for n in names))


def load_plugins(argv: list[str]) -> list[str]:
    """Import the plugin modules of ``argv`` (see :func:`plugin_modules`), the working directory first
    on the search path; an import that fails is an error naming the module."""
    names = plugin_modules(argv)
    if names and os.getcwd() not in sys.path:
        sys.path.insert(0, os.getcwd())
    for name in names:
        try:
            importlib.import_module(name)
        except Exception as exc:
            raise SpecdescError(f"plugin module {name!r} could not be imported ({type(exc).__name__}: {exc}); it "
                                f"must be importable from the working directory or PYTHONPATH") from exc
    return names


def _plain(value: Any) -> Any:
    """A yaml-friendly copy of a default (tuples become lists)."""
    if isinstance(value, (tuple, list)):
        return [_plain(v) for v in value]
    if isinstance(value, dict):
        return {k: _plain(v) for k, v in value.items()}
    return value


def descriptor_node(name: str) -> dict:
    """The config node of a registered descriptor: its name, default operator and parameters."""
    from specdesc import DESCRIPTORS

    cls = DESCRIPTORS.get(name)
    params = {k: _plain(v) for k, v in cls.defaults().items() if k not in ("operator", "operator_params")}
    return {"defaults": [{"operator_params": "default"}, "_self_"], "name": name, "operator": cls.default_operator,
            "params": params}


def dataset_node(name: str) -> dict:
    from specdesc.datasets import DATASETS
    from specdesc.registry import REQUIRED

    params = {k: (None if v is REQUIRED else _plain(v)) for k, v in DATASETS.parameters(name).items()}
    return {"name": name, "params": params}


def perturbation_node(name: str) -> dict:
    """A transformation's node: its five strengths when it takes ``strength``, else its defaults."""
    from specdesc.perturbations import PERTURBATIONS
    from specdesc.perturbations import STRENGTHS

    has_strength = "strength" in PERTURBATIONS.parameters(name)
    return {"name": name, "settings": [{"strength": s} for s in STRENGTHS] if has_strength else [{}], "seed": 0}


def register_nodes() -> list[str]:
    """Store in Hydra's ConfigStore a node for every registered descriptor, dataset and
    transformation that has no yaml under ``conf/``; returns ``group/name`` of each."""
    from hydra.core.config_store import ConfigStore

    from specdesc import DESCRIPTORS
    from specdesc.datasets import DATASETS
    from specdesc.perturbations import PERTURBATIONS

    cs = ConfigStore.instance()
    made = []
    for group, registry, node in (("descriptor", DESCRIPTORS, descriptor_node), ("dataset", DATASETS, dataset_node),
                                  ("perturbation", PERTURBATIONS, perturbation_node)):
        for name in registry.names():
            if (CONF_DIR / group / f"{name}.yaml").is_file():
                continue
            try:
                cs.store(group=group, name=name, node=node(name))
            except Exception as exc:  # a plugin whose defaults a config cannot hold: selectable from Python only
                log.warning("no config node for %s %r (%s)", group, name, exc)
                continue
            made.append(f"{group}/{name}")
    return made
