"""What a SHREC'10 transformation does to the surface, against what it is meant to change.

    SPECDESC_DATA=../shared/data python benchmarks/transformations.py \
        [--transformations remesh,flips,sampling,microholes] [--strengths 1,2,3,4,5]
        [--shapes cat0,cat1,...] [--jobs 2] [--json OUT]

For every shape (default: two per TOSCA class, the first two of each in the dataset's order) and every
transformation and
strength, the transformed mesh against the clean one:

* ``hausdorff``: the two-sided Hausdorff distance of the surfaces (vertices, edges and faces sampled,
  :func:`specdesc.perturbations.remesh.hausdorff_to` both ways), over the clean mesh's mean edge
  length, so that "a new triangulation of the same surface" reads as a fraction of an edge;
* ``area``, ``volume``: relative change;
* ``spectrum``: the median relative change of the first 33 nonzero cotangent eigenvalues, raw and
  multiplied by each shape's area (which removes a change of size);
* ``shapedna``, ``heat_trace``: the displacement ``d(x', x)`` of the default descriptor over the median
  distance between two clean shapes of one class (the benchmark's own normalization), the scale
  taken over the shapes measured.

The table gives medians and maxima over the shapes. A transformation that promises to keep the
surface should move it by a fraction of an edge and change the area by about what it removes
(``microholes``: its holes; ``sampling``: nothing but the resolution).
"""

from __future__ import annotations

import argparse
import json
import os
import sys
from pathlib import Path

import numpy as np

def measure(name: str, path: str, transformations: list[str], strengths: list[int]) -> list[dict]:
    import specdesc
    from specdesc.perturbations import perturb, shape_seed
    from specdesc.perturbations.remesh import hausdorff_to

    clean = specdesc.read_mesh(path)
    edge = float(np.mean(np.linalg.norm(clean.verts[clean.edges[:, 0]] - clean.verts[clean.edges[:, 1]], axis=1)))
    ref = specdesc.compute_spectrum(clean, "cotangent", n_nonzero=33, cache=False)
    base = {d: specdesc.describe(clean, d, cache=False) for d in ("shapedna", "heat_trace")}
    rows = [{"shape": name, "transformation": "clean", "strength": 0, **{d: base[d].tolist() for d in base}}]
    for t in transformations:
        for s in strengths:
            row = {"shape": name, "transformation": t, "strength": s}
            try:
                out = perturb(clean, t, seed=shape_seed(0, f"{name}.off"), strength=s)
            except specdesc.SpecdescError as exc:
                rows.append({**row, "error": str(exc)})
                continue
            h = max(hausdorff_to(out, clean), hausdorff_to(clean, out))
            spec = specdesc.compute_spectrum(out, "cotangent", n_nonzero=33, cache=False)
            a, b = ref.nonzero(33), spec.nonzero(33)
            vol = (out.volume() - clean.volume()) / clean.volume() if clean.is_closed() and out.is_closed() else None
            rows.append({**row, "n_verts": out.n_verts, "hausdorff_edges": h / edge,
                         "area": (out.area - clean.area) / clean.area, "volume": vol,
                         "spectrum": float(np.median(np.abs(b - a) / a)),
                         "spectrum_area": float(np.median(np.abs(b * spec.area - a * ref.area) / (a * ref.area))),
                         **{d: specdesc.describe(out, d, cache=False).tolist() for d in base}})
    return rows


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--transformations", default="remesh,flips,sampling,microholes")
    ap.add_argument("--strengths", default="1,2,3,4,5")
    ap.add_argument("--shapes", help="TOSCA shapes (file stems); default the first two of each class")
    ap.add_argument("--jobs", type=int, default=2)
    ap.add_argument("--json", help="write every measurement here")
    args = ap.parse_args(argv)
    if not os.environ.get("SPECDESC_DATA"):
        print("set SPECDESC_DATA to the folder holding tosca_hires.tar.xz", file=sys.stderr)
        return 1
    from joblib import Parallel, delayed

    from specdesc.datasets import benchmark_dir

    from specdesc.datasets import build_dataset

    root = benchmark_dir("tosca_hires")
    if args.shapes:
        names = args.shapes.split(",")
    else:
        names = [r.name.removesuffix(".off") for r in build_dataset("tosca").subset(n_per_class=2)]
    ts, ss = args.transformations.split(","), [int(s) for s in args.strengths.split(",")]
    rows = [r for part in Parallel(n_jobs=args.jobs)(delayed(measure)(n, str(root / f"{n}.off"), ts, ss)
                                                       for n in names) for r in part]
    clean = {r["shape"]: r for r in rows if r["transformation"] == "clean"}
    label = {n: n.rstrip("0123456789") for n in names}  # TOSCA's files are <class><number>.off
    scale = {}
    for d in ("shapedna", "heat_trace"):
        X = {n: np.asarray(clean[n][d]) for n in names}
        same = [np.linalg.norm(X[a] - X[b]) for i, a in enumerate(names) for b in names[i + 1:] if label[a] == label[b]]
        scale[d] = float(np.median(same))
    for r in rows:
        if r["transformation"] != "clean" and "error" not in r:
            for d in scale:
                r[f"{d}_displacement"] = float(np.linalg.norm(np.asarray(r[d]) - np.asarray(clean[r["shape"]][d])) / scale[d])
    cols = ("hausdorff_edges", "area", "volume", "spectrum", "spectrum_area", "shapedna_displacement",
            "heat_trace_displacement")
    print(f"{len(names)} TOSCA shapes; medians (max) over the shapes; hausdorff in mean clean edge lengths; area, "
          f"volume, spectrum as relative changes")
    print(f"{'transformation':14s} {'s':>2s} {'failed':>6s} " + " ".join(f"{c:>22s}" for c in cols))
    summary = []
    for t in ts:
        for s in ss:
            got = [r for r in rows if r["transformation"] == t and r["strength"] == s]
            ok = [r for r in got if "error" not in r]
            cells = {}
            for c in cols:
                v = np.array([abs(r[c]) for r in ok if r.get(c) is not None])
                cells[c] = (float(np.median(v)), float(v.max())) if len(v) else (float("nan"), float("nan"))
            summary.append({"transformation": t, "strength": s, "failed": len(got) - len(ok), **cells})
            print(f"{t:14s} {s:2d} {len(got) - len(ok):6d} "
                  + " ".join(f"{cells[c][0]:10.4f} ({cells[c][1]:8.4f})" for c in cols))
    if args.json:
        Path(args.json).write_text(json.dumps({"summary": summary, "rows": rows, "scale": scale}, indent=1))
    return 0


if __name__ == "__main__":
    sys.exit(main())
