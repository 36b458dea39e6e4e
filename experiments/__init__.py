"""Experiments driven by Hydra configs (``conf/``): one module per task.

``python run.py`` composes a config and calls :func:`experiments.runner.run`; each task module
(`retrieval`, `classification`) takes the composed config and an output directory, computes
features through the library, and writes ``metrics.json``, ``features.npz``, ``failures.csv`` and
figures there.
"""
