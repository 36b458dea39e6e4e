"""Warm start: does the clean shape's spectrum make a transformed shape's solve cheaper?

    python benchmarks/warmstart.py [--shapes cat0,horse0,david0] [--k 33] [--extra 8] [--tol 1e-8]
                                   [--transformations noise,shotnoise,...] [--json OUT]

Most SHREC'10 transformations keep the clean shape's vertices, or a subset of them. For each TOSCA shape,
transformation and strength 1..5 (seed 0, the benchmark's), the cotangent problem with lumped mass
(``A x = lambda B x``, ``k`` nonzero eigenvalues, the benchmark's Shape-DNA) is solved two ways:

* **cold**: :func:`specdesc.eigensolve`, the default path (factorization, then the thick-restarted block
  Lanczos with its margin), eigenvalues only;
* **warm**: the same factorization of ``A - sigma B``, then subspace iteration
  ``X <- (A - sigma B)^-1 B X`` with Rayleigh-Ritz on ``(A, B)`` after each step, started from the clean
  shape's ``k + 1`` eigenvectors carried to the transformed shape's vertices (by index when the vertices
  are the same ones, by exact coordinates when some were removed) plus ``extra`` random columns, until
  every wanted Ritz pair has a relative residual ``|A x - theta B x| / (theta |B x|)`` below ``tol``
  (the block Lanczos's own test), or four steps, which cost more columns than the cold solve;
* **warm Lanczos**: the default path's block Lanczos with the carried vectors as its first block (its width,
  ``k + extra``, is then the block size).

Columns counts operator applications (right-hand sides solved), the cost unit of both methods. The largest
relative eigenvalue difference is against ARPACK (``eigsh`` in shift-invert mode at the same shift, tol 0),
on which the solver's 1e-10 promise is stated. Each measurement is timed in this process, single-threaded,
as the median of ``--reps``.

The transformations that move vertices off the clean shape's (remesh, sampling) or add and drop vertices
(topology welds them) get no warm start and are not measured.
"""

from __future__ import annotations

import argparse
import json
import os
import statistics
import time

for _v in ("OMP_NUM_THREADS", "OPENBLAS_NUM_THREADS", "MKL_NUM_THREADS"):
    os.environ.setdefault(_v, "1")

import numpy as np  # noqa: E402
import scipy.linalg as sla  # noqa: E402
import scipy.sparse as sp  # noqa: E402
from scipy.spatial import cKDTree  # noqa: E402

import specdesc  # noqa: E402
from specdesc.datasets import benchmark_dir  # noqa: E402
from specdesc.mesh.clean import clean_shape  # noqa: E402
from specdesc.operators import OperatorSpec, get_operator  # noqa: E402
from specdesc.perturbations.base import perturb, shape_seed  # noqa: E402
from specdesc.spectrum.backend import (  # noqa: E402
    BLOCK_REORTH, BLOCK_TOL, SolveInfo, _null_components, default_margin, default_sigma, eigensolve)
from specdesc.spectrum.lanczos import LanczosInfo, block_lanczos  # noqa: E402
from specdesc.spectrum.factorize import factorize  # noqa: E402

KEEP_VERTICES = ("noise", "shotnoise", "scale", "local_scale", "flips", "holes", "microholes", "partial")


def problem(mesh):
    cleaned, _ = clean_shape(mesh, drop_zero_area=True)
    A, B = get_operator("cotangent").assemble(cleaned, OperatorSpec.make("cotangent").for_kind("mesh"))
    return cleaned, sp.csc_matrix(A), sp.csc_matrix(B)


def carry(clean_verts, verts, X):
    """The clean eigenvectors ``X`` on ``verts``: by index when the vertex count is the same, else by exact
    coordinates (vertices that a cut kept); None when some vertex has no clean counterpart."""
    if len(verts) == len(clean_verts):
        return X
    d, idx = cKDTree(clean_verts).query(verts)
    if d.max() > 1e-9 * np.ptp(clean_verts, axis=0).max():
        return None
    return X[idx]


def warm_solve(A, B, X0, k, tol, max_steps=4):
    """Subspace iteration from ``X0``: (eigenvalues, steps, columns, factorization seconds). At most
    ``max_steps`` steps: with ``k + extra`` columns a step, four steps (168 columns for k = 34) cost more
    operator applications than the cold block Lanczos needs (about 144), so a warm start that has not
    converged by then cannot pay; its eigenvalue error at that point is reported."""
    sigma = default_sigma(A, B)
    t = time.perf_counter()
    solve, _ = factorize((A - sigma * B).tocsc(), "auto")
    t_fact = time.perf_counter() - t
    X = np.asarray(X0, dtype=np.float64)
    cols = 0
    theta = None
    for step in range(1, max_steps + 1):
        Y = solve(np.asfortranarray(B @ X))
        cols += Y.shape[1]
        Q, _ = np.linalg.qr(B.diagonal()[:, None] ** 0.5 * Y)  # B-orthonormal basis: Q / sqrt(b)
        Y = Q / B.diagonal()[:, None] ** 0.5
        H = Y.T @ (A @ Y)
        theta, V = sla.eigh((H + H.T) / 2)
        X = Y @ V
        R = A @ X[:, :k] - (B @ X[:, :k]) * theta[:k]
        BX = np.linalg.norm(B @ X[:, :k], axis=0)
        res = np.linalg.norm(R, axis=0) / np.maximum(np.abs(theta[:k]) * BX, 1e-300)
        res[0] = 0.0  # the zero mode: exact whatever its residual's rounding
        if res.max() < tol:
            break
    return np.sort(theta)[:k], step, cols, t_fact


def warm_lanczos(A, B, X0, k, extra):
    """The block Lanczos of the default path, its first block the carried clean eigenvectors (scaled as the
    solver scales its problem) and ``extra`` random columns: (eigenvalues, steps, columns, factorization s)."""
    sigma = default_sigma(A, B)
    d = np.sqrt(B.diagonal())
    dinv = sp.diags(1.0 / d)
    t = time.perf_counter()
    solve, _ = factorize((dinv @ (A - sigma * B) @ dinv).tocsc(), "auto")
    t_fact = time.perf_counter() - t
    Z = _null_components(A)
    locked = Z * d[:, None]
    locked /= np.linalg.norm(locked, axis=0)
    c = locked.shape[1]
    m = k - c + default_margin(k, "block")
    run = LanczosInfo()
    start = X0[:, c:] * d[:, None]  # the nonzero modes' vectors, B-orthonormal -> orthonormal
    theta, _ = block_lanczos(solve, A.shape[0], m, locked=locked, tol=np.full(m, BLOCK_TOL), reorth=BLOCK_REORTH,
                             vectors=False, info=run, start=start)
    lam = np.sort(sigma + 1.0 / theta)
    return np.concatenate([np.zeros(c), lam])[:k], run.steps, run.columns, t_fact


def arpack(A, B, k):
    from scipy.sparse.linalg import eigsh

    sigma = default_sigma(A, B)
    w = eigsh(A, k=k, M=B, sigma=sigma, which="LM", tol=0, v0=np.ones(A.shape[0]))[0]
    w = np.sort(w)
    w[0] = 0.0
    return w


def timed(f, reps):
    out, ts = None, []
    for _ in range(reps):
        t = time.perf_counter()
        out = f()
        ts.append(time.perf_counter() - t)
    return out, statistics.median(ts)


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--shapes", default="cat0,horse0,david0")
    ap.add_argument("--transformations", default=",".join(KEEP_VERTICES))
    ap.add_argument("--strengths", default="1,2,3,4,5")
    ap.add_argument("--k", type=int, default=33, help="nonzero eigenvalues (the benchmark's Shape-DNA: 33)")
    ap.add_argument("--extra", type=int, default=8, help="random columns added to the start block")
    ap.add_argument("--tol", type=float, default=BLOCK_TOL, help="Ritz residual test (the block Lanczos's: 1e-5)")
    ap.add_argument("--reps", type=int, default=1)
    ap.add_argument("--json")
    a = ap.parse_args(argv)
    k = a.k + 1  # with the zero mode
    rows = []
    for shape in a.shapes.split(","):
        mesh = specdesc.read_mesh(benchmark_dir("tosca_hires") / f"{shape}.off")
        cleaned, A0, B0 = problem(mesh)
        _, X0 = eigensolve(A0, B0, k, vectors=True)
        for tname in a.transformations.split(","):
            for s in map(int, a.strengths.split(",")):
                try:
                    t_mesh = perturb(mesh, tname, seed=shape_seed(0, f"{shape}.off"), strength=s)
                except specdesc.SpecdescError as exc:
                    rows.append({"shape": shape, "transformation": tname, "strength": s, "error": exc.fault})
                    continue
                tc, A, B = problem(t_mesh)
                start = carry(cleaned.verts, tc.verts, X0)
                if start is None:
                    rows.append({"shape": shape, "transformation": tname, "strength": s, "error": "no vertex map"})
                    continue
                rng = np.random.default_rng(0)
                start = np.hstack([start, rng.standard_normal((len(tc.verts), a.extra))])
                info = SolveInfo()
                (cold, _), t_cold = timed(lambda: eigensolve(A, B, k, info=info), a.reps)
                (lz, lz_steps, lz_cols, lz_fact), t_lz = timed(lambda: warm_lanczos(A, B, start, k, a.extra), a.reps)
                (warm, steps, cols, t_fact), t_warm = timed(lambda: warm_solve(A, B, start, k, a.tol), a.reps)
                ref = arpack(A, B, k)
                rel = lambda w: float(np.max(np.abs(w[1:] - ref[1:]) / ref[1:]))  # noqa: E731
                rows.append({"shape": shape, "transformation": tname, "strength": s, "n_verts": len(tc.verts),
                             "cold_s": t_cold, "cold_columns": info.n_solves, "cold_err": rel(cold),
                             "lanczos_s": t_lz, "lanczos_columns": lz_cols, "lanczos_factor_s": lz_fact,
                             "lanczos_err": rel(lz),
                             "warm_s": t_warm, "warm_factor_s": t_fact, "warm_steps": steps, "warm_columns": cols,
                             "warm_err": rel(warm)})
                r = rows[-1]
                print(f"{shape} {tname} {s}: cold {t_cold:.2f} s ({info.n_solves} cols, err {r['cold_err']:.1e}); "
                      f"warm Lanczos {t_lz:.2f} s ({lz_cols} cols, factor {lz_fact:.2f} s, err {r['lanczos_err']:.1e}); "
                      f"subspace {t_warm:.2f} s ({steps} steps, {cols} cols, err {r['warm_err']:.1e})", flush=True)
    if a.json:
        with open(a.json, "w") as fh:
            json.dump(rows, fh, indent=1)
    print()
    print("| transformation | strength | cold s | cold columns | warm Lanczos s | its columns | subspace iteration s "
          "| its steps | its columns | best warm / cold time | max eigenvalue diff: cold, warm Lanczos, subspace |")
    print("|---|---|---|---|---|---|---|---|---|---|---|")
    by = {}
    for r in rows:
        if "error" not in r:
            by.setdefault((r["transformation"], r["strength"]), []).append(r)
    for (t, s), rs in by.items():
        med = lambda key: statistics.median(x[key] for x in rs)  # noqa: E731
        best = min(med("lanczos_s"), med("warm_s")) / med("cold_s")
        print(f"| {t} | {s} | {med('cold_s'):.2f} | {med('cold_columns'):.0f} | {med('lanczos_s'):.2f} | "
              f"{med('lanczos_columns'):.0f} | {med('warm_s'):.2f} | {med('warm_steps'):.0f} | "
              f"{med('warm_columns'):.0f} | {best:.2f} | {max(x['cold_err'] for x in rs):.1e}, "
              f"{max(x['lanczos_err'] for x in rs):.1e}, {max(x['warm_err'] for x in rs):.1e} |")
    errs = [r for r in rows if "error" in r]
    if errs:
        print("\nnot measured: " + "; ".join(f"{r['shape']} {r['transformation']} {r['strength']}: {r['error']}"
                                             for r in errs))


if __name__ == "__main__":
    main()
