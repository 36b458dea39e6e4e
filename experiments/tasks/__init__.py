"""Single runs: one descriptor on one dataset (``task=retrieval``, ``classification``, ``robustness``),
each writing ``metrics.json`` with its provenance."""
