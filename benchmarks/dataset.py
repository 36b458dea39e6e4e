"""Dataset benchmark: the five paper descriptors over whole datasets, cold and warm.

    python benchmarks/dataset.py [--datasets tosca,shrec07] [--jobs 1,2] [--json OUT]

For each dataset (found through ``SPECDESC_DATA``) and worker count: a cold run (an empty spectrum
cache in a temporary folder) and a warm run (the same cache, now full), wall time of
``compute_features(dataset, [lesi, shapedna, shapedna_normalized, cshapedna, gps], n_jobs=...)``.
The single-process cold run is timed shape by shape, which gives the scaling of time with vertex
count (least-squares exponent ``p`` in ``t ~ n^p``) and the process's peak memory. It also clocks the
floor: the time spent in factorizations (each with its test solve) and in the factors' triangular
solves, which an eigensolver of the shift-invert kind cannot skip. The rest is the Lanczos's own
work (Gram-Schmidt, restarts), cleaning, assembly, reading meshes and computing the descriptors.
"""

from __future__ import annotations

import argparse
import json
import os
import resource
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

DESCRIPTORS = ["lesi", "shapedna", "shapedna_normalized", "cshapedna", "gps"]


class FloorClock:
    """Seconds spent in ``specdesc.spectrum.backend.factorize`` and in the solves it returns, while active.

    ``backend`` looks ``factorize`` up at call time, so replacing the module attribute times every
    factorization made in this process (not in worker processes).
    """

    def __init__(self):
        self.factor_s = self.solve_s = 0.0
        self.n_factor = 0

    def __enter__(self):
        from specdesc.spectrum import backend

        self._backend, self._factorize = backend, backend.factorize

        def factorize(M, method="auto", **kw):
            t = time.perf_counter()
            solve, name = self._factorize(M, method, **kw)
            self.factor_s += time.perf_counter() - t
            self.n_factor += 1

            def timed(b):
                t = time.perf_counter()
                try:
                    return solve(b)
                finally:
                    self.solve_s += time.perf_counter() - t

            return timed, name

        backend.factorize = factorize
        return self

    def __exit__(self, *exc):
        self._backend.factorize = self._factorize


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--datasets", default="tosca,shrec07")
    ap.add_argument("--jobs", default="1,2")
    ap.add_argument("--json", help="write the results here")
    args = ap.parse_args(argv)
    os.environ.setdefault("OMP_NUM_THREADS", "1")
    from specdesc.pipeline import compute_features, describe_shape
    from specdesc.datasets import build_dataset
    from specdesc.descriptors import descriptor_labels
    from specdesc.spectrum import SpectrumCache

    out = []
    print(f"{'dataset':10s} {'shapes':>6s} {'n_jobs':>6s} {'cold s':>8s} {'warm s':>7s} {'failed':>6s}  notes")
    for name in args.datasets.split(","):
        ds = build_dataset(name)
        for jobs in [int(j) for j in args.jobs.split(",")]:
            with tempfile.TemporaryDirectory(prefix="specdesc-bench-") as tmp:
                cache = SpectrumCache(tmp)
                note = ""
                row = {"dataset": name, "n_shapes": len(ds), "n_jobs": jobs}
                t0 = time.perf_counter()
                if jobs == 1:  # shape by shape, for the scaling fit
                    items = descriptor_labels(DESCRIPTORS)
                    per = []
                    failed = 0
                    with FloorClock() as floor:
                        for r in ds:
                            t = time.perf_counter()
                            _, res = describe_shape(ds, r, items, cache=cache)
                            dt = time.perf_counter() - t
                            failed += any(not isinstance(v, np.ndarray) for v in res.values())
                            per.append((r, dt))
                    cold = time.perf_counter() - t0
                    # vertex counts for the fit, read outside the timed run
                    per = [(ds.load(r).n_verts, dt) for r, dt in per]
                    n, t = np.array(per, dtype=float).T
                    p, c = np.polyfit(np.log(n), np.log(t), 1)
                    row.update({"scaling_exponent": float(p), "peak_rss_mb": resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024,
                                "per_shape": [{"n_verts": int(a), "time_s": float(b)} for a, b in per],
                                "factor_s": floor.factor_s, "solve_s": floor.solve_s, "n_factor": floor.n_factor})
                    note = (f"t ~ n^{p:.2f}; peak RSS {row['peak_rss_mb']:.0f} MB; floor {floor.factor_s + floor.solve_s:.1f} s "
                            f"({floor.n_factor} factorizations {floor.factor_s:.1f} s, solves {floor.solve_s:.1f} s)")
                else:
                    fs = compute_features(ds, DESCRIPTORS, n_jobs=jobs, cache=cache, progress=False)
                    cold = time.perf_counter() - t0
                    failed = max(f.n_failed for f in fs.values())
                t0 = time.perf_counter()
                compute_features(ds, DESCRIPTORS, n_jobs=jobs, cache=cache, progress=False)
                warm = time.perf_counter() - t0
                row.update({"cold_s": cold, "warm_s": warm, "failed": int(failed)})
                out.append(row)
                print(f"{name:10s} {len(ds):6d} {jobs:6d} {cold:8.1f} {warm:7.1f} {failed:6d}  {note}", flush=True)
    if args.json:
        Path(args.json).write_text(json.dumps(out, indent=2))
    return 0


if __name__ == "__main__":
    sys.exit(main())
