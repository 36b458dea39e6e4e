"""Meshing the enclosed solid of every shape of a benchmark: success, the reason of each failure, seconds,
size and element quality (issue 35's choice of mesher).

    python benchmarks/tetrahedralize.py --dataset tosca [--every 1] [--mesher tetgen] [--edge-length 1.0]
                                        [--out tet_tosca.jsonl]

Each shape is cleaned as the volume operator cleans it (zero-area faces dropped), then meshed with
``specdesc.mesh.tetrahedralize`` (no cache), single-threaded. One JSON line per shape (name, class, surface
and solid vertex counts, seconds, the worst and median dihedral angle and radius ratio, or the one-line
reason of a refusal), then a summary: successes by class, the reasons counted, medians of the rest.
Needs ``SPECDESC_DATA`` (the archives) for the benchmarks; ``synthetic`` needs nothing.
"""

from __future__ import annotations

import argparse
import collections
import json
import statistics
import sys
import time


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--dataset", default="tosca")
    ap.add_argument("--every", type=int, default=1, help="every n-th shape (1: all)")
    ap.add_argument("--mesher", default="tetgen", choices=("tetgen", "ftetwild"))
    ap.add_argument("--edge-length", type=float, default=1.0)
    ap.add_argument("--out", help="also write the JSON lines here")
    args = ap.parse_args(argv)

    from threadpoolctl import threadpool_limits

    from specdesc import SpecdescError
    from specdesc.datasets import build_dataset
    from specdesc.mesh.clean import clean_mesh
    from specdesc.mesh.tetrahedralize import tetrahedralize

    threadpool_limits(1)
    ds = build_dataset(args.dataset)
    rows = []
    sink = open(args.out, "w") if args.out else None
    for rec in ds.records()[:: args.every]:
        mesh = ds.load(rec)
        surface, _ = clean_mesh(mesh, drop_zero_area=True)
        row = {"name": rec.name, "label": rec.label, "n_surface": surface.n_verts}
        t = time.perf_counter()
        try:
            solid = tetrahedralize(surface, edge_length=args.edge_length, mesher=args.mesher, cache=False)
            row.update(ok=True, n_verts=solid.n_verts, n_tets=solid.n_tets, **solid.quality())
        except SpecdescError as exc:
            row.update(ok=False, reason=exc.fault)
        row["seconds"] = time.perf_counter() - t
        rows.append(row)
        line = json.dumps(row)
        print(line, flush=True)
        if sink:
            sink.write(line + "\n")
            sink.flush()
    ok = [r for r in rows if r["ok"]]
    print(f"\n{args.dataset}, {args.mesher}, edge_length {args.edge_length}: {len(ok)} of {len(rows)} meshed")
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
    return 0


if __name__ == "__main__":
    sys.exit(main())
