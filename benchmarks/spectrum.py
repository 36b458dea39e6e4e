"""Spectrum benchmark: specdesc's eigen-backend against LaPy and the factorization floor.

    python benchmarks/spectrum.py [--sizes 2562,10242,40962,163842,torus1000000] [--tosca cat0,michael0]
                                  [--ops cotangent,graph] [--k 35] [--vectors [N]] [--reps 3] [--json OUT]
                                  [--runs specdesc,lapy+cholmod,floor]

For every mesh (subdivided unit spheres of the given vertex counts, ``torus<N>`` entries of
``--sizes`` as regular torus grids of about N vertices, plus TOSCA meshes when ``SPECDESC_DATA`` has
them) and operator, each run gets the ``k`` smallest eigenvalues (with ``--vectors``, eigenpairs; with
``--vectors N``, all eigenvalues and N eigenvectors after the zero modes on the specdesc side) of the
same generalized problem:

* ``specdesc``: ``specdesc.compute_spectrum(mesh, op, k=k, cache=False)`` (operator assembly + solve; the
  block Lanczos, which is the default for lumped mass; its default factorization);
* ``specdesc+simplicial``, ``specdesc+supernodal``, ``specdesc+cholespy``, ``specdesc+cholmod``: the same
  with that factorization (``--runs`` picks them; ``cholmod`` needs scikit-sparse);
* ``specdesc-arpack``: the same with ``method="arpack"``, the solver specdesc used before;
* ``lapy+cholmod`` / ``lapy``: ``Solver(TriaMesh(v, f), lump=True[, use_cholmod=True]).eigs(k)``
  (assembly + solve; cotangent only). LaPy 1.7, what ``pip install lapy`` gives, runs its CHOLMOD
  path through cholespy (scikit-sparse where installed); the row says which one it used. LaPy's
  ``eigs`` always returns all ``k`` eigenvectors, so its time includes them in every mode;
* ``eigsh(sigma=-0.01)``: the graph problem solved the way LaPy solves its own (scipy's eigsh,
  SuperLU, LaPy's fixed shift), since LaPy has no graph Laplacian;
* ``floor``: one Cholesky factorization of ``A - sigma B`` (the factorization and ordering specdesc's
  ``auto`` chooses, from the mesh's coordinates) plus the triangular solves specdesc's Lanczos run made,
  in the same blocks (as many right-hand sides, as many per call): what that run must pay whatever its
  orthogonalization costs.

The cotangent problem uses barycentric lumped mass, LaPy's ``lump=True``, so that all rows solve the
same problem. Every measurement runs in its own child process (single-threaded BLAS), so that its
peak memory (``ru_maxrss`` growth) is its own; runs alternate across repetitions; the table shows
medians, the ratio to specdesc, and the largest relative eigenvalue difference against the
reference row (LaPy with CHOLMOD where available, else LaPy; eigsh for the graph), so that a
fast wrong answer shows.
"""

from __future__ import annotations

import argparse
import json
import os
import statistics
import subprocess
import sys
import time
from pathlib import Path

SINGLE_THREAD = {k: "1" for k in ("OMP_NUM_THREADS", "OPENBLAS_NUM_THREADS", "MKL_NUM_THREADS")}


def torus_grid(n: int, R: float = 1.0, r: float = 0.4):
    """A regular triangulated torus: an nu x nv grid (nu * nv about ``n``, nu about 2.5 nv, so that
    the cells are about square at the outer equator), every quad split along the same diagonal,
    faces oriented outward. Returns (verts, faces) arrays."""
    import numpy as np

    nv = max(3, round((n / 2.5) ** 0.5))
    nu = max(3, round(n / nv))
    u = 2 * np.pi * np.arange(nu) / nu  # around the central axis
    w = 2 * np.pi * np.arange(nv) / nv  # around the tube
    U, W = np.meshgrid(u, w, indexing="ij")
    rho = R + r * np.cos(W)
    verts = np.stack([rho * np.cos(U), rho * np.sin(U), r * np.sin(W)], axis=-1).reshape(-1, 3)
    i, j = np.meshgrid(np.arange(nu), np.arange(nv), indexing="ij")
    a = i * nv + j
    b = ((i + 1) % nu) * nv + j
    c = ((i + 1) % nu) * nv + (j + 1) % nv
    d = i * nv + (j + 1) % nv
    faces = np.concatenate([np.stack([a, b, c], -1).reshape(-1, 3), np.stack([a, c, d], -1).reshape(-1, 3)])
    return verts, faces.astype(np.int64)


def _load(spec: dict):
    import specdesc
    from specdesc.mesh.shapes import icosphere

    if spec["mesh"].startswith("sphere"):
        n = int(spec["mesh"][6:])
        level = {10 * 4**s + 2: s for s in range(9)}[n]
        return icosphere(level)
    if spec["mesh"].startswith("torus"):
        v, f = torus_grid(int(spec["mesh"][5:]))
        return specdesc.Mesh(v, f, name=spec["mesh"])
    from specdesc.datasets import benchmark_dir

    return specdesc.read_mesh(benchmark_dir("tosca_hires") / f"{spec['mesh']}.off")


def child(spec: dict) -> dict:
    """One measurement, in this (fresh) process."""
    import resource

    import numpy as np

    mesh = _load(spec)
    op, k, vec, run = spec["op"], spec["k"], spec["vectors"], spec["run"]
    v, f = np.asarray(mesh.verts), np.asarray(mesh.triangles)
    params = {"mass": "barycentric"} if op == "cotangent" else {}
    rss0 = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss
    info = None
    t = time.perf_counter()
    used = None
    factor_s = None
    if run.startswith("specdesc"):
        from specdesc.spectrum import compute_spectrum
        from specdesc.spectrum.backend import SolveInfo

        info = SolveInfo()
        solver = {"info": info, "method": "arpack" if run == "specdesc-arpack" else "auto"}
        if "+" in run:
            solver["factorization"] = run.split("+", 1)[1]
        evals = compute_spectrum(mesh, op, k=k, vectors=vec, cache=False, solver=solver, **params).evals
        used = info.factorization
    elif run.startswith("lapy"):
        import lapy

        solver = lapy.Solver(lapy.TriaMesh(v, f), lump=True, use_cholmod=run == "lapy+cholmod")
        evals, _ = solver.eigs(k=k)
        used = ("scikit-sparse" if "sksparse.cholmod" in sys.modules else "cholespy" if "cholespy" in sys.modules
                else "superlu") + f" (lapy {lapy.__version__})"
    elif run == "eigsh(sigma=-0.01)":
        from scipy.sparse.linalg import eigsh

        from specdesc.operators import get_operator

        A, B = get_operator(op)(mesh)
        out = eigsh(A, k=k, M=B, sigma=-0.01, which="LM", return_eigenvectors=bool(vec))
        evals = np.sort(out[0] if vec else out)
    elif run == "floor":
        from specdesc.operators import get_operator
        from specdesc.spectrum.backend import default_sigma, factorize

        A, B = get_operator(op)(mesh, **params)
        t = time.perf_counter()  # the floor excludes assembly
        sigma = default_sigma(A, B)
        solve, _ = factorize((A - sigma * B).tocsc(), coords=mesh.verts)  # the factorization specdesc chooses
        factor_s = time.perf_counter() - t  # shift + factorization; the rest of the floor is the solves
        width = int(spec["block"])
        x = np.random.default_rng(0).random((A.shape[0], width) if width > 1 else A.shape[0])
        for _ in range(int(spec["n_solves"]) // width):
            x = solve(x)
            x /= np.linalg.norm(x, axis=0)
        evals = None
    else:
        raise SystemExit(f"unknown run {run}")
    dt = time.perf_counter() - t
    rss1 = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss
    return {"time_s": dt, "peak_rss_mb": rss1 / 1024, "rss_growth_mb": (rss1 - rss0) / 1024,
            "evals": None if evals is None else [float(e) for e in evals],
            "n_solves": None if info is None else info.n_solves, "block": None if info is None else info.block,
            "method": None if info is None else info.method, "n_verts": mesh.n_verts, "cholmod": used,
            "factor_s": factor_s}


def measure(spec: dict) -> dict:
    env = {**os.environ, **SINGLE_THREAD}
    r = subprocess.run([sys.executable, __file__, "--child", json.dumps(spec)], capture_output=True, text=True, env=env)
    if r.returncode != 0:
        return {"error": r.stderr.strip().splitlines()[-1] if r.stderr.strip() else f"exit {r.returncode}"}
    return json.loads(r.stdout.strip().splitlines()[-1])


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--child", help=argparse.SUPPRESS)
    ap.add_argument("--sizes", default="2562,10242,40962,163842",
                    help="sphere vertex counts (10*4^s+2), or torus<N> for a torus grid of about N vertices")
    ap.add_argument("--tosca", default="cat0,michael0", help="TOSCA meshes (skipped without SPECDESC_DATA)")
    ap.add_argument("--ops", default="cotangent,graph")
    ap.add_argument("--k", type=int, default=35)
    ap.add_argument("--vectors", nargs="?", const=True, default=False, type=int, metavar="N",
                    help="eigenpairs instead of eigenvalues; with N, N eigenvectors after the zero modes "
                         "(specdesc's vectors=N; LaPy always computes all k)")
    ap.add_argument("--reps", type=int, default=3)
    ap.add_argument("--json", help="write all measurements here")
    ap.add_argument("--runs", help="only these rows (comma-separated, e.g. specdesc,lapy+cholmod,floor); the "
                                   "reference row of the eigenvalue comparison always runs")
    args = ap.parse_args(argv)
    if args.child:
        print(json.dumps(child(json.loads(args.child))))
        return 0
    import importlib.util

    # LaPy's use_cholmod=True: cholespy (LaPy 1.7) or scikit-sparse; not imported here (a child does it)
    have_cholmod = any(importlib.util.find_spec(m) is not None for m in ("cholespy", "sksparse"))
    meshes = [s if s.startswith("torus") else f"sphere{int(s)}" for s in args.sizes.split(",") if s]
    if os.environ.get("SPECDESC_DATA") and args.tosca:
        meshes += args.tosca.split(",")
    rows = []
    mode = ("eigenvalues" if not args.vectors else "eigenpairs" if args.vectors is True
            else f"eigenvalues + {args.vectors} eigenvectors (LaPy: all {args.k} vectors either way)")
    print(f"k={args.k} {mode}, {args.reps} repetitions, medians; "
          f"LaPy+CHOLMOD {'included' if have_cholmod else 'not available (neither cholespy nor scikit-sparse)'}\n")
    header = (f"{'mesh':12s} {'n':>7s} {'op':9s} {'run':20s} {'time s':>8s} {'x specdesc':>10s} {'peak MB':>8s} "
              f"{'max rel diff':>12s}  factorization")
    print(header)
    for mesh in meshes:
        for op in args.ops.split(","):
            runs = ["specdesc", "specdesc+simplicial", "specdesc+supernodal", "specdesc+cholespy", "specdesc+cholmod",
                    "specdesc-arpack"]
            if not args.runs:  # the factorization rows on request only
                runs = [r for r in runs if "+" not in r]
            if op == "cotangent":
                runs += (["lapy+cholmod"] if have_cholmod else []) + ["lapy"]
            else:
                runs += ["eigsh(sigma=-0.01)"]
            runs += ["floor"]
            ref_run = "lapy+cholmod" if "lapy+cholmod" in runs else ("lapy" if "lapy" in runs else "eigsh(sigma=-0.01)")
            if args.runs:
                wanted = {"specdesc", ref_run, *args.runs.split(",")}
                runs = [r for r in runs if r in wanted]
            res = {r: [] for r in runs}
            n_solves, block = None, 1
            for _ in range(args.reps):
                for r in runs:  # alternate
                    spec = {"mesh": mesh, "op": op, "k": args.k, "vectors": args.vectors, "run": r,
                            "n_solves": n_solves or 0, "block": block}
                    if r == "floor" and not n_solves:
                        continue
                    out = measure(spec)
                    res[r].append(out)
                    if r == "specdesc" and "n_solves" in out:
                        n_solves, block = out["n_solves"], out["block"]
            ref = next((o["evals"] for o in res[ref_run] if o.get("evals")), None)
            base = statistics.median([o["time_s"] for o in res["specdesc"] if "time_s" in o] or [float("nan")])
            for r in runs:
                ok = [o for o in res[r] if "time_s" in o]
                if not ok:
                    err = res[r][0]["error"] if res[r] else "not run"
                    print(f"{mesh:12s} {'':>7s} {op:9s} {r:20s} failed: {err}")
                    rows.append({"mesh": mesh, "op": op, "run": r, "error": err})
                    continue
                med = statistics.median(o["time_s"] for o in ok)
                mem = max(o["peak_rss_mb"] for o in ok)
                ev = ok[0]["evals"]
                diff = float("nan")
                if ev and ref:
                    import numpy as np

                    a, b = np.asarray(ev[1:]), np.asarray(ref[1:])
                    diff = float(np.max(np.abs(a - b) / np.abs(b)))
                n = ok[0]["n_verts"]
                fac = [o["factor_s"] for o in ok if o.get("factor_s") is not None]
                fac = statistics.median(fac) if fac else None
                print(f"{mesh:12s} {n:7d} {op:9s} {r:20s} {med:8.3f} {med / base:9.2f}x {mem:8.0f} {diff:12.1e}  "
                      f"{ok[0].get('cholmod') or ''}" + (f"factorization {fac:.3f} s of it" if fac is not None else ""))
                rows.append({"mesh": mesh, "n_verts": n, "op": op, "run": r, "median_s": med,
                             "times_s": [o["time_s"] for o in ok], "ratio_to_specdesc": med / base,
                             "peak_rss_mb": mem,
                             "rss_growth_mb": max(o["rss_growth_mb"] for o in ok), "factor_s": fac,
                             "factor_times_s": [o.get("factor_s") for o in ok], "max_rel_diff_vs_ref": diff, "reference": ref_run,
                             "n_solves": ok[0].get("n_solves") or (n_solves if r == "floor" else None),
                             "block": ok[0].get("block") or (block if r == "floor" else None),
                             "method": ok[0].get("method"), "factorization": ok[0].get("cholmod")})
    if args.json:
        Path(args.json).write_text(json.dumps({"k": args.k, "vectors": args.vectors, "reps": args.reps,
                                               "rows": rows}, indent=2))
    return 0


if __name__ == "__main__":
    sys.exit(main())
