"""Gather the runs of a multirun (or any folder of runs) into one table, Markdown and CSV.

    python -m experiments.collect outputs/multirun/2026-12-13/10-00-00 [--out DIR]

Reads every ``metrics.json`` (and ``error.json`` of failed jobs) below the folder and writes
``results.md`` and ``results.csv`` there (or in ``--out``), one row per run, and prints the Markdown.
Every key a sweep overrode with more than one value (``descriptor.params.n_eigs=10,33``,
``task.distance=euclidean,wesd``) gets a column, read from each job's ``.hydra/overrides.yaml``,
so that no two rows look alike; keys overridden with one value for every run are listed above the
table; the last column is each run's directory. Where the runs recorded their provenance, a column
gives the specdesc version and commit of each, and ``--provenance`` adds every package version and how
the solves went, one line per run (a change of dependency is then visible between two rows).
"""

from __future__ import annotations

import argparse
import csv
import json
import sys
from pathlib import Path

RETRIEVAL = ["NN", "FT", "ST", "E", "DCG", "mAP"]
CLASSIFICATION = ["accuracy_mean", "accuracy_std"]


def overrides_of(run_dir: Path) -> dict[str, str]:
    """``key -> value`` of the overrides Hydra recorded for a job (``.hydra/overrides.yaml``), else {}."""
    f = run_dir / ".hydra" / "overrides.yaml"
    if not f.is_file():
        return {}
    import yaml

    out = {}
    for item in yaml.safe_load(f.read_text()) or []:
        key, _, value = str(item).partition("=")
        out[key.lstrip("+~")] = value
    return out


def gather(root: Path) -> list[dict]:
    rows = []
    for p in sorted(root.rglob("metrics.json")) + sorted(root.rglob("error.json")):
        m = json.loads(p.read_text())
        m["run_dir"] = str(p.parent.relative_to(root)) if p.parent != root else "."
        m["_overrides"] = overrides_of(p.parent)
        rows.append(m)
    return rows


def swept(rows: list[dict]) -> tuple[list[str], dict[str, str]]:
    """The override keys whose values differ between runs (columns), and those set to one value in
    every run (a note)."""
    keys = list(dict.fromkeys(k for r in rows for k in r.get("_overrides", {})))
    varying = [k for k in keys if len({r.get("_overrides", {}).get(k, "") for r in rows}) > 1]
    fixed = {k: rows[0]["_overrides"][k] for k in keys if k not in varying
             and all(k in r.get("_overrides", {}) for r in rows)}
    return varying, fixed


def _fmt(v, key):
    if v is None or v == "":
        return ""
    if key in ("accuracy_mean", "accuracy_std"):
        return f"{100 * v:.2f}%"
    if key == "p":
        return f"{v:.3g}"
    if key == "wall_time_s":
        return f"{v:.1f}"
    if isinstance(v, dict):
        return " ".join(f"{k}={x}" for k, x in sorted(v.items()))
    if isinstance(v, float):
        return f"{v:.4f}"
    return str(v)


def table(rows: list[dict]) -> tuple[list[str], list[list[str]]]:
    has_r = any("NN" in r for r in rows)
    has_c = any("accuracy_mean" in r for r in rows)
    cols = ["task", "dataset", "descriptor"] + (["operator"] if any(r.get("operator") for r in rows) else [])
    seen: dict = {}
    for r in rows:  # the operator's parameters, where runs of one operator differ in them
        seen.setdefault(r.get("operator"), set()).add(_fmt(r.get("operator_params"), "operator_params"))
    if any(len(v) > 1 for v in seen.values()):
        cols.append("operator_params")
    varying, _ = swept(rows)
    over = [k for k in varying if k not in cols]  # a swept group (descriptor=...) is a column already
    cols += over
    cols += (RETRIEVAL if has_r else []) + (CLASSIFICATION if has_c else [])
    if any("ttest" in r for r in rows):
        cols += ["t-test vs", "p"]
    cols += ["n_shapes", "n_failed", "wall_time_s", "error"]
    if any(r.get("provenance") for r in rows):
        cols.append("specdesc")
    cols.append("run_dir")
    body = []
    order = ("task", "dataset", "descriptor", "operator")
    for r in sorted(rows, key=lambda r: tuple(str(r.get(k) or "") for k in order)):
        tt = r.get("ttest") or {}
        vals = {**r, "t-test vs": tt.get("against", ""), "p": tt.get("p", ""), "specdesc": _specdesc(r),
                **{k: r.get("_overrides", {}).get(k, "") for k in over}}
        body.append([_fmt(vals.get(c, ""), c) for c in cols])
    return cols, body


def markdown(cols, body) -> str:
    from .report import markdown_table

    return markdown_table(cols, body)


def _specdesc(r: dict) -> str:
    p = (r.get("provenance") or {}).get("specdesc") or {}
    commit = p.get("commit") or ""
    return f"{p.get('version', '')} {commit[:10]}{'+dirty' if commit.endswith('+dirty') else ''}".strip()


def provenance_lines(rows: list[dict]) -> str:
    """One line per run: its directory, specdesc's version and commit, the packages, the solves, the BLAS."""
    from .provenance import footer

    return "\n".join(f"- `{r['run_dir']}`: {footer(r['provenance'])}" for r in rows if r.get("provenance")) + "\n"


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("root", help="a multirun folder (or any folder holding run folders)")
    ap.add_argument("--out", help="where to write results.md and results.csv (default: root)")
    ap.add_argument("--provenance", action="store_true", help="also list each run's package versions and solves")
    args = ap.parse_args(argv)
    root = Path(args.root)
    rows = gather(root)
    if not rows:
        print(f"no metrics.json below {root}", file=sys.stderr)
        return 1
    cols, body = table(rows)
    out = Path(args.out) if args.out else root
    out.mkdir(parents=True, exist_ok=True)
    _, fixed = swept(rows)
    md = markdown(cols, body)
    if args.provenance:
        md += "\nProvenance:\n\n" + provenance_lines(rows)
    if fixed:
        md = "Every run: " + ", ".join(f"`{k}={v}`" for k, v in fixed.items()) + "\n\n" + md
    (out / "results.md").write_text(md)
    with open(out / "results.csv", "w", newline="") as fh:
        w = csv.writer(fh)
        w.writerow(cols)
        w.writerows(body)
    print(md, end="")
    return 0


if __name__ == "__main__":
    sys.exit(main())
