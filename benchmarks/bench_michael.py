"""Cold spectrum times on TOSCA michael0.off (52,565 vertices): specdesc beside LaPy, one run.

    python benchmarks/bench_michael.py [--mesh PATH] [--reps 3] [--json OUT]

Times, single-threaded BLAS, medians of ``--reps`` alternating repetitions, no spectrum cache:
* ``lesi``: the graph spectrum LESI reads (33 nonzero eigenvalues), assembly + solve;
* ``shapedna``: the cotangent spectrum Shape-DNA reads (33 nonzero), Voronoi mass (the default) and
  barycentric mass (LaPy's ``lump=True``, the same problem LaPy solves);
* LaPy: ``Solver(TriaMesh(v, f), lump=True).eigs(k=34)`` (assembly + solve), and with
  ``use_cholmod=True`` when scikit-sparse is installed.
The largest relative eigenvalue difference against LaPy is printed so that a fast wrong answer shows.
"""

from __future__ import annotations

import argparse
import json
import statistics
import sys
import time
from pathlib import Path

import numpy as np
from threadpoolctl import threadpool_limits

import specdesc
from specdesc.datasets import benchmark_dir


def timed(fn):
    t = time.perf_counter()
    out = fn()
    return time.perf_counter() - t, out


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--mesh", help="mesh file (default: michael0.off from SPECDESC_DATA's TOSCA)")
    ap.add_argument("--reps", type=int, default=3)
    ap.add_argument("--json", help="write the results here")
    args = ap.parse_args(argv)
    path = Path(args.mesh) if args.mesh else benchmark_dir("tosca_hires") / "michael0.off"
    t_read, mesh = timed(lambda: specdesc.read_mesh(path))
    print(f"{path.name}: {mesh.n_verts} vertices, {mesh.n_faces} faces, read in {t_read:.2f} s")

    import lapy

    try:
        import sksparse.cholmod  # noqa: F401

        cholmod = True
    except ImportError:
        cholmod = False
    v, f = np.asarray(mesh.verts), np.asarray(mesh.triangles)
    runs = {
        "specdesc lesi (graph, 33 nonzero)": lambda: specdesc.compute_spectrum(mesh, "graph", k=34, cache=False).evals,
        "specdesc shapedna (cotangent, voronoi, 33 nonzero)": lambda: specdesc.compute_spectrum(mesh, "cotangent", k=34, cache=False).evals,
        "specdesc shapedna (cotangent, barycentric, 33 nonzero)": lambda: specdesc.compute_spectrum(
            mesh, "cotangent", k=34, mass="barycentric", cache=False).evals,
        "lapy Solver(lump=True).eigs(34)": lambda: lapy.Solver(lapy.TriaMesh(v, f), lump=True).eigs(k=34)[0],
    }
    if cholmod:
        runs["lapy Solver(lump=True, use_cholmod=True).eigs(34)"] = lambda: lapy.Solver(
            lapy.TriaMesh(v, f), lump=True, use_cholmod=True).eigs(k=34)[0]
    times = {k: [] for k in runs}
    evals = {}
    with threadpool_limits(limits=1):
        for _ in range(args.reps):
            for name, fn in runs.items():  # alternate, so that load drifts hit every row alike
                dt, ev = timed(fn)
                times[name].append(dt)
                evals[name] = np.asarray(ev)
    ref = evals["lapy Solver(lump=True).eigs(34)"]
    lapy_t = statistics.median(times["lapy Solver(lump=True).eigs(34)"])
    rows = []
    print(f"\n{'run':58s} {'median s':>9s} {'min s':>7s} {'vs LaPy':>8s} {'max rel diff vs LaPy':>21s}")
    for name in runs:
        med = statistics.median(times[name])
        diff = float(np.max(np.abs(evals[name][1:] - ref[1:]) / ref[1:])) if "lesi" not in name else float("nan")
        rows.append({"run": name, "median_s": med, "min_s": min(times[name]), "ratio_to_lapy": med / lapy_t,
                     "max_rel_diff_vs_lapy": diff})
        print(f"{name:58s} {med:9.2f} {min(times[name]):7.2f} {med / lapy_t:7.2f}x {diff:21.2e}")
    if not cholmod:
        print("\n(LaPy with CHOLMOD not run: scikit-sparse is not installed)")
    if args.json:
        Path(args.json).write_text(json.dumps({"mesh": str(path), "n_verts": mesh.n_verts, "reps": args.reps,
                                               "rows": rows}, indent=2))
    return 0


if __name__ == "__main__":
    sys.exit(main())
