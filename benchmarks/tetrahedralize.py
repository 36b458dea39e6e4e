"""Meshing the enclosed solid of every shape of a benchmark: success, the reason of each failure, seconds,
size, element quality, and the volume spectrum's cost and movement between two resolutions (issue 35's
choice of mesher).

    python benchmarks/tetrahedralize.py --dataset tosca [--every 1] [--mesher lattice] [--edge-length 2.0]
                                        [--spectrum [--second 3.0] [--k 20]] [--jobs 2] [--out tet_tosca.jsonl]

Each shape is cleaned as the volume operator cleans it (zero-area faces dropped), then meshed with
``specdesc.mesh.tetrahedralize`` (no cache), single-threaded, in a child process of its own (one per shape,
``--jobs`` at a time), so that its peak memory (``ru_maxrss``) is its own. With ``--spectrum`` the child also
solves the first ``k`` nonzero Neumann eigenvalues of the solid (``volume``, lumped mass) and meshes and
solves again at ``--second`` times the edge length: the seconds and peak memory of the solve, and the
largest relative difference of the eigenvalues between the two resolutions. One JSON line per shape (name,
class, surface and solid vertex counts, seconds, the worst and median dihedral angle and radius ratio, or
the one-line reason of a refusal), then a summary: successes by class, the reasons counted, medians of the
rest. Needs ``SPECDESC_DATA`` (the archives) for the benchmarks; ``synthetic`` needs nothing.
"""

from __future__ import annotations

import argparse
import collections
import json
import statistics
import sys
import time


def _one(dataset: str, index: int, mesher: str, edge_length: float, spectrum: bool, second: float, k: int) -> dict:
    """Mesh (and solve) one shape; runs in a child process of its own."""
    import resource

    from threadpoolctl import threadpool_limits

    import specdesc
    from specdesc import SpecdescError
    from specdesc.datasets import build_dataset
    from specdesc.mesh.clean import clean_mesh
    from specdesc.mesh.stuffing import solid_pieces
    from specdesc.mesh.tetrahedralize import tetrahedralize

    threadpool_limits(1)
    ds = build_dataset(dataset)
    rec = ds.records()[index]
    surface, _ = clean_mesh(ds.load(rec), drop_zero_area=True)
    row = {"name": rec.name, "label": rec.label, "n_surface": surface.n_verts}
    before = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss
    t = time.perf_counter()
    try:
        solid = tetrahedralize(surface, edge_length=edge_length, mesher=mesher, cache=False)
        row.update(ok=True, n_verts=solid.n_verts, n_tets=solid.n_tets,
                   n_components=solid_pieces(solid.tets, solid.n_verts)[0],
                   **solid.quality())
    except SpecdescError as exc:
        row.update(ok=False, reason=exc.fault)
    row["seconds"] = time.perf_counter() - t
    row["mesh_peak_mb"] = (resource.getrusage(resource.RUSAGE_SELF).ru_maxrss - before) / 1024
    if row["ok"] and spectrum:
        t = time.perf_counter()
        lam = specdesc.compute_spectrum(solid, "volume", n_nonzero=k, cache=False).nonzero(k)
        row["solve_seconds"] = time.perf_counter() - t
        row["peak_mb"] = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024
        try:
            coarse = tetrahedralize(surface, edge_length=second * edge_length, mesher=mesher, cache=False)
            mu = specdesc.compute_spectrum(coarse, "volume", n_nonzero=k, cache=False).nonzero(k)
            row["n_verts_second"] = coarse.n_verts
            row["moves"] = float((abs(mu - lam) / lam).max())
            row["moves_first5"] = float((abs(mu[:5] - lam[:5]) / lam[:5]).max())
        except SpecdescError as exc:
            row["second_reason"] = exc.fault
    return row


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--dataset", default="tosca")
    ap.add_argument("--every", type=int, default=1, help="every n-th shape (1: all)")
    ap.add_argument("--mesher", default="lattice", choices=("lattice", "tetgen", "ftetwild"))
    ap.add_argument("--edge-length", type=float, default=2.0)
    ap.add_argument("--spectrum", action="store_true", help="also solve the solid, at two resolutions")
    ap.add_argument("--second", type=float, default=1.5, help="the second resolution, times the edge length")
    ap.add_argument("--k", type=int, default=20, help="nonzero eigenvalues solved")
    ap.add_argument("--jobs", type=int, default=1, help="shapes meshed at once (each in a process of its own)")
    ap.add_argument("--out", help="also write the JSON lines here")
    args = ap.parse_args(argv)

    import multiprocessing
    from concurrent.futures import ProcessPoolExecutor

    from specdesc.datasets import build_dataset

    indices = list(range(len(build_dataset(args.dataset).records())))[:: args.every]
    rows = []
    sink = open(args.out, "w") if args.out else None
    t0 = time.perf_counter()
    with ProcessPoolExecutor(args.jobs, mp_context=multiprocessing.get_context("spawn"), max_tasks_per_child=1) as pool:
        jobs = [pool.submit(_one, args.dataset, i, args.mesher, args.edge_length, args.spectrum, args.second, args.k)
                for i in indices]
        for job in jobs:
            row = job.result()
            rows.append(row)
            line = json.dumps(row)
            print(line, flush=True)
            if sink:
                sink.write(line + "\n")
                sink.flush()
    wall = time.perf_counter() - t0
    ok = [r for r in rows if r["ok"]]
    print(f"\n{args.dataset}, {args.mesher}, edge_length {args.edge_length}: {len(ok)} of {len(rows)} meshed "
          f"({wall:.0f} s with {args.jobs} processes)")
    by_class = collections.Counter((r["label"], r["ok"]) for r in rows)
    for label in sorted({r["label"] for r in rows}):
        print(f"  {label:12s} {by_class[(label, True)]} of {by_class[(label, True)] + by_class[(label, False)]}")
    reasons = collections.Counter(r["reason"].split(";")[0].split(" (")[0] for r in rows if not r["ok"])
    for reason, n in reasons.most_common():
        print(f"  {n:3d} x {reason}")
    if ok:
        med = statistics.median
        print(f"  seconds: median {med(r['seconds'] for r in ok):.2f}, max {max(r['seconds'] for r in ok):.1f}")
        print(f"  solid / surface vertices: median {med(r['n_verts'] / r['n_surface'] for r in ok):.1f}, "
              f"max {max(r['n_verts'] / r['n_surface'] for r in ok):.1f}")
        print(f"  worst dihedral (deg): median {med(r['min_dihedral'] for r in ok):.2f}; worst radius ratio: "
              f"median {med(r['min_radius_ratio'] for r in ok):.4f}; median radius ratio: median "
              f"{med(r['median_radius_ratio'] for r in ok):.3f}")
        print(f"  solids in more than one piece: {sum(r['n_components'] > 1 for r in ok)} "
              f"(pieces: max {max(r['n_components'] for r in ok)})")
        print(f"  meshing peak memory (MB): median {med(r['mesh_peak_mb'] for r in ok):.0f}, "
              f"max {max(r['mesh_peak_mb'] for r in ok):.0f}")
        solved = [r for r in ok if "solve_seconds" in r]
        if solved:
            print(f"  solve ({args.k} eigenvalues): median {med(r['solve_seconds'] for r in solved):.2f} s, max "
                  f"{max(r['solve_seconds'] for r in solved):.1f} s; peak memory median "
                  f"{med(r['peak_mb'] for r in solved):.0f} MB, max {max(r['peak_mb'] for r in solved):.0f} MB")
            moved = [r for r in solved if "moves" in r]
            if moved:
                print(f"  at {args.second}x the edge length the eigenvalues move: median "
                      f"{med(r['moves'] for r in moved):.2%}, max {max(r['moves'] for r in moved):.2%} (first five: "
                      f"median {med(r['moves_first5'] for r in moved):.2%}); second resolution failed on "
                      f"{sum('second_reason' in r for r in solved)}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
