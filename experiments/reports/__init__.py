"""Reports: several descriptors and datasets composed into one ``report.md`` and ``results.json``
(``experiment=paper``, ``descriptors``, ``pointclouds``, ``robustness_benchmark``). A report reads the
config, calls the library and writes; it names no descriptor or transformation in code (the task's
config does) and imports no other report."""
