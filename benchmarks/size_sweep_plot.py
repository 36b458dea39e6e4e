"""Plot the size sweep of benchmarks/spectrum.py (cotangent, k=35, barycentric lumped mass).

    python benchmarks/size_sweep_plot.py [JSON ...] [--out benchmarks/size_sweep.png]

Reads the JSON files written by ``spectrum.py --json`` (default: benchmarks/size_sweep*.json), draws
time vs vertices (left) and peak memory vs vertices (right), log-log, one line per run and mode
(eigenvalues only / with eigenvectors), with a dashed slope-1 reference line through the smallest
specdesc point, and prints the local slopes d log(time) / d log(n) between consecutive sizes.
"""

from __future__ import annotations

import argparse
import json
import math
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

HERE = Path(__file__).resolve().parent


def mode_name(vectors) -> str:
    if not vectors:
        return "eigenvalues"
    if vectors is True:
        return "all vectors"
    return f"{vectors} vectors"


def load(paths):
    """{(run, mode): {n: row}} over all files."""
    series: dict[tuple[str, str], dict[int, dict]] = {}
    for p in paths:
        d = json.loads(Path(p).read_text())
        mode = mode_name(d.get("vectors"))
        for row in d["rows"]:
            if "median_s" not in row or row.get("op", "cotangent") != "cotangent":
                continue
            series.setdefault((row["run"], mode), {})[row["n_verts"]] = row
    return series


def slopes(pts: dict[int, dict], key: str = "median_s"):
    ns = sorted(pts)
    return [(a, b, math.log(pts[b][key] / pts[a][key]) / math.log(b / a)) for a, b in zip(ns, ns[1:])]


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("json", nargs="*")
    ap.add_argument("--out", default=str(HERE / "size_sweep.png"))
    ap.add_argument("--note", default="", help="figure subtitle: the day and the conditions of the sweep")
    args = ap.parse_args(argv)
    paths = args.json or sorted(str(p) for p in HERE.glob("size_sweep*.json"))
    series = load(paths)
    if not series:
        raise SystemExit(f"no cotangent rows in {paths}")
    colors = {"specdesc": "C0", "lapy+cholmod": "C3", "floor": "C2"}
    labels = {"specdesc": "specdesc", "lapy+cholmod": "LaPy 1.7 (cholespy; always all 35 vectors)",
              "floor": "floor (factor + specdesc's solves)"}
    styles = {"eigenvalues": ("-", "o"), "16 vectors": ("--", "s")}
    fig, (ax_t, ax_m) = plt.subplots(1, 2, figsize=(13, 5.5))
    order = {"eigenvalues": 0}
    for (run, mode), pts in sorted(series.items(), key=lambda kv: (kv[0][0], order.get(kv[0][1], 1))):
        ns = sorted(pts)
        ls, mk = styles.get(mode, (":", "^"))
        kw = dict(color=colors.get(run, "k"), ls=ls, marker=mk, label=f"{labels.get(run, run)}, {mode}")
        ax_t.plot(ns, [pts[n]["median_s"] for n in ns], **kw)
        ax_m.plot(ns, [pts[n]["peak_rss_mb"] for n in ns], **kw)
        if run == "floor" and mode == "eigenvalues" and all(pts[n].get("factor_s") for n in ns):
            ax_t.plot(ns, [pts[n]["factor_s"] for n in ns], color="C2", ls="-.", marker="x",
                      label="factorization alone (from floor)")
    # slope-1 references through the smallest specdesc point (time) and the smallest LaPy point (memory)
    for ax, key, run in ((ax_t, "median_s", "specdesc"), (ax_m, "peak_rss_mb", "lapy+cholmod")):
        pts = series.get((run, "eigenvalues")) or next(iter(series.values()))
        n0 = min(pts)
        n1 = max(n for s in series.values() for n in s)
        y0 = pts[n0][key]
        ax.plot([n0, n1], [y0, y0 * n1 / n0], color="0.5", ls="--", lw=1, label="slope 1 (linear)")
    ax_t.set(xscale="log", yscale="log", xlabel="vertices", ylabel="time, s (median)",
             title="cotangent Laplacian, k=35, lumped mass: time")
    ax_m.set(xscale="log", yscale="log", xlabel="vertices", ylabel="peak RSS of the child process, MB",
             title="peak memory (ru_maxrss, whole process)")
    for ax in (ax_t, ax_m):
        ax.grid(True, which="both", alpha=0.3)
        ax.legend(fontsize=7.5, loc="upper left")
    fig.suptitle(args.note, fontsize=9)
    fig.tight_layout()
    fig.savefig(args.out, dpi=120)
    print(f"wrote {args.out}")
    print("\nlocal slopes d log t / d log n between consecutive sizes:")
    for (run, mode), pts in sorted(series.items()):
        s = ", ".join(f"{a}->{b}: {k:.2f}" for a, b, k in slopes(pts))
        print(f"  {run:14s} {mode:12s} {s}")
        if run == "floor" and all(pts[n].get("factor_s") for n in pts):
            s = ", ".join(f"{a}->{b}: {k:.2f}" for a, b, k in slopes(pts, "factor_s"))
            print(f"  {'  factor only':14s} {mode:12s} {s}")
    for key in ("peak_rss_mb", "rss_growth_mb"):
        print(f"\nlocal slopes of {key}:")
        for (run, mode), pts in sorted(series.items()):
            if all(pts[n].get(key) for n in pts):
                s = ", ".join(f"{a}->{b}: {k:.2f}" for a, b, k in slopes(pts, key))
                print(f"  {run:14s} {mode:12s} {s}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
