"""Point-cloud benchmark: building the operators against solving them, and sampling.

    python benchmarks/pointcloud.py [--sizes 2000,10000,40000] [--k 35] [--reps 3] [--json OUT]

For uniform samples of the unit sphere of each size (the cloud of the issue's figure is 10,000
points), the median over ``--reps`` runs of:

* ``graph build``: the kNN graph operator (``n_neighbors=10``: cKDTree query, symmetrized edges,
  heat weights, ``D - W``);
* ``robust build``: robust-laplacian's point-cloud Laplacian (``n_neighbors=30``), with specdesc's
  centring and reordering;
* ``graph solve`` / ``robust solve``: the eigen-backend on the built matrices (``k`` eigenvalues,
  lumped mass, the block Lanczos), the time an operator build is compared with;
* ``sample uniform`` / ``sample poisson``: :func:`specdesc.sample_points` of that many points on a
  40,962-vertex sphere mesh.

Everything runs single-threaded (BLAS threads set to 1 before numpy loads) in this one process;
the table gives seconds and the ratio of each build to its own solve.
"""

from __future__ import annotations

import argparse
import json
import os
import statistics
import time

for _k in ("OMP_NUM_THREADS", "OPENBLAS_NUM_THREADS", "MKL_NUM_THREADS"):
    os.environ.setdefault(_k, "1")

import numpy as np  # noqa: E402


def _median_time(fn, reps: int) -> tuple[float, object]:
    out, times = None, []
    for _ in range(reps):
        t0 = time.perf_counter()
        out = fn()
        times.append(time.perf_counter() - t0)
    return statistics.median(times), out


def main(argv=None) -> dict:
    import specdesc
    from specdesc.mesh.shapes import icosphere
    from specdesc.operators import get_operator
    from specdesc.spectrum.backend import eigensolve

    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--sizes", default="2000,10000,40000")
    ap.add_argument("--k", type=int, default=35)
    ap.add_argument("--reps", type=int, default=3)
    ap.add_argument("--json", default=None)
    args = ap.parse_args(argv)
    mesh = icosphere(6)
    rows = []
    for n in (int(s) for s in args.sizes.split(",")):
        p = np.random.default_rng(0).normal(size=(n, 3))
        cloud = specdesc.PointCloud(p / np.linalg.norm(p, axis=1)[:, None], name=f"sphere{n}")
        row = {"n_points": n}
        for op in ("graph", "robust"):
            t_build, (A, B) = _median_time(lambda: get_operator(op)(cloud), args.reps)
            t_solve, _ = _median_time(lambda: eigensolve(A, B, args.k, n_zero=1), args.reps)
            row[f"{op} build"], row[f"{op} solve"] = t_build, t_solve
        for method in ("uniform", "poisson"):
            row[f"sample {method}"], _ = _median_time(
                lambda: specdesc.sample_points(mesh, n, seed=0, method=method), args.reps)
        rows.append(row)
        print(f"{n:>7,} points: graph build {row['graph build']:.3f} s, solve {row['graph solve']:.3f} s "
              f"(build / solve {row['graph build'] / row['graph solve']:.2f}); robust build {row['robust build']:.3f} s, "
              f"solve {row['robust solve']:.3f} s ({row['robust build'] / row['robust solve']:.2f}); sampling: "
              f"uniform {row['sample uniform']:.3f} s, poisson {row['sample poisson']:.3f} s", flush=True)
    out = {"k": args.k, "reps": args.reps, "rows": rows}
    if args.json:
        with open(args.json, "w") as fh:
            json.dump(out, fh, indent=2)
    return out


if __name__ == "__main__":
    main()
