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

import logging
import os
import re
from pathlib import Path
from typing import Any

from specdesc import SpecdescError

log = logging.getLogger(__name__)

def conf_dir() -> Path:
    """The config tree: the one the wheel carries (``experiments/conf``), else the checkout's ``conf/``."""
    packaged = Path(__file__).resolve().parent / "conf"
    return packaged if (packaged / "config.yaml").is_file() else Path(__file__).resolve().parents[1] / "conf"


#: the config tree (the wheel's, or the checkout's)
CONF_DIR = conf_dir()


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
    on the search path, through :func:`specdesc.load_plugins` (which has every worker process of a
    dataset run import them too); an import that fails is an error naming the module."""
    from specdesc import load_plugins as load

    return load(plugin_modules(argv))


def _plain(value: Any) -> Any:
    """A yaml-friendly copy of a default (tuples become lists)."""
    if isinstance(value, (tuple, list)):
        return [_plain(v) for v in value]
    if isinstance(value, dict):
        return {k: _plain(v) for k, v in value.items()}
    return value


def config_type(hint: Any) -> Any:
    """The type a structured config field takes for a parameter's declared type: bool, int, float
    and str as they are (so that a wrong type fails at composition: ``n_eigs=3.5``,
    ``normalize=maybe``), a choice (``Literal``) as its values' type, a range (``Annotated``) as the
    number, ``X | None`` as ``Optional[X]``; anything else unchecked here (the registry checks it)."""
    import typing

    origin, args = typing.get_origin(hint), typing.get_args(hint)
    if origin is typing.Annotated:
        return config_type(args[0])
    if origin is typing.Literal:
        kinds = {type(a) for a in args}
        return kinds.pop() if len(kinds) == 1 and kinds <= {str, int, float, bool} else Any
    if origin is typing.Union or str(origin) == "<class 'types.UnionType'>":
        inner = [a for a in args if a is not type(None)]
        if len(inner) == 1 and type(None) in args:
            t = config_type(inner[0])
            return Any if t is Any else typing.Optional[t]
        return Any
    return hint if hint in (bool, int, float, str) else Any


def params_type(qualname: str, defaults: dict[str, Any], types_: dict[str, Any]):
    """A dataclass with one typed field per parameter and its default: the structured config of a
    plugin's parameters, made from its signature."""
    import dataclasses
    import typing

    from specdesc.registry import REQUIRED

    fields = []
    for k, v in defaults.items():
        t = config_type(types_.get(k, Any))
        v = None if v is REQUIRED else _plain(v)
        if v is None and t is not Any and typing.get_origin(t) is not typing.Union:
            t = typing.Optional[t]
        if isinstance(v, (list, dict)):
            fields.append((k, Any, dataclasses.field(default_factory=lambda v=v: _plain(v))))
        else:
            fields.append((k, t, dataclasses.field(default=v)))
    return dataclasses.make_dataclass(qualname, fields)


def _camel(name: str) -> str:
    return "".join(part.capitalize() for part in name.split("_")) or "Plugin"


def operator_params_node() -> dict:
    """Every registered operator's parameters, each None (the operator's own default), typed: the
    ``operator_params`` of every descriptor node. One an operator lacks is refused by the registry."""
    from specdesc import OPERATORS
    from specdesc.registry import parameter_types

    hints, names = {}, []
    for op in OPERATORS.names():
        for k, t in parameter_types(OPERATORS.get(op)).items():
            hints.setdefault(k, t)
            names.append(k)
    return params_type("OperatorParams", {k: None for k in dict.fromkeys(names)}, hints)


def descriptor_node(name: str) -> dict:
    """The config node of a registered descriptor: its name, its parameters typed from its
    signature, ``operator: null`` (its own for the kind of shape: :meth:`specdesc.Descriptor.for_kind`)
    and every operator's parameters."""
    from specdesc import DESCRIPTORS
    from specdesc.registry import parameter_types

    cls = DESCRIPTORS.get(name)
    defaults = {k: v for k, v in cls.defaults().items() if k not in ("operator", "operator_params")}
    return {"name": name, "setting": None,
            "params": params_type(f"{_camel(name)}Params", defaults, parameter_types(cls)),
            "operator": None, "operator_params": operator_params_node()}


def dataset_node(name: str) -> dict:
    """The config node of a registered dataset: its name and its parameters typed from its signature."""
    from specdesc.datasets import DATASETS
    from specdesc.registry import parameter_types

    return {"name": name, "params": params_type(f"{_camel(name)}DatasetParams", DATASETS.parameters(name),
                                                parameter_types(DATASETS.get(name)))}


def perturbation_node(name: str) -> dict:
    """A transformation's node: its five strengths when it takes ``strength``, else its defaults."""
    from specdesc.perturbations import PERTURBATIONS, STRENGTHS

    has_strength = "strength" in PERTURBATIONS.parameters(name)
    return {"name": name, "settings": [{"strength": s} for s in STRENGTHS] if has_strength else [{}], "seed": 0}


def register_nodes() -> list[str]:
    """Store in Hydra's ConfigStore the node of every registered descriptor, dataset and
    transformation (a yaml of the same name under ``conf/``, a preset, takes precedence); returns
    ``group/name`` of each stored. Called when ``experiments`` is imported, so that ``descriptor=NAME``
    works for the built-ins, entry-point plugins and modules given by ``plugins=[...]`` alike."""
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


def _operator_of(descriptor: str | None = None, operator: str | None = None, representation: str | None = None) -> str:
    """``${specdesc.operator:NAME,OP,REPRESENTATION}``: the operator a run directory is named for (OP, else
    the one NAME reads on the representation's kind of shape)."""
    if operator:
        return str(operator)
    from specdesc import DESCRIPTORS

    if not descriptor or descriptor not in DESCRIPTORS:
        return ""
    kind = "pointcloud" if representation == "pointcloud" else "mesh"
    try:
        return DESCRIPTORS.get(descriptor)().operator_for(kind)
    except Exception:  # a descriptor whose defaults cannot be built alone: its declared operator
        return DESCRIPTORS.get(descriptor).default_operator


def register_resolvers() -> None:
    from omegaconf import OmegaConf

    if not OmegaConf.has_resolver("specdesc.operator"):
        OmegaConf.register_new_resolver("specdesc.operator", _operator_of)
