"""The application: Hydra configs (``conf/``) read, the library called, reports written.

``python run.py`` (or ``specdesc run``) composes a config and calls :func:`experiments.runner.run`:
``tasks/`` are single runs (one descriptor on one dataset: ``metrics.json``, ``features.npz``,
``failures.csv``, figures), ``reports/`` compose several (``report.md``, ``results.json``).
:mod:`experiments.config` reads a config into the library's values, :mod:`experiments.report`
writes. Importing the package stores every registered plugin's config node (a descriptor, dataset
or transformation needs no yaml) and the resolvers the configs use.
"""

from .plugins import register_nodes, register_resolvers

register_resolvers()
register_nodes()
