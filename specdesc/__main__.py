"""Command line: ``python -m specdesc list | describe FILE | demo | cache``."""

from __future__ import annotations

import argparse
import ast
import csv
import json
import os
import sys
from pathlib import Path

import numpy as np

_package = sys.modules.get(__package__ or "specdesc")
if getattr(_package, "__file__", None) is None:  # a namespace package: a folder named specdesc, no __init__.py
    _where = ", ".join(os.path.abspath(p) for p in getattr(_package, "__path__", []))
    sys.exit(f"specdesc: the folder {_where} shadows the installed package (a clone of the repository in the "
             "current folder? Python imports it as an empty namespace package). Run the command from another "
             "folder or from inside the clone, or use the installed `specdesc` command.")

from . import DESCRIPTORS, OPERATORS, SpecdescError, build_descriptor, describe_many  # noqa: E402
from .registry import describe_parameters  # noqa: E402


def _parse_value(s: str):
    """A ``-p`` value: JSON (``true``, ``50``, ``{"t": 1}``), else a Python literal (``False``,
    ``None``, ``(0.1, 0.9)``), else the string itself. The descriptor checks its type."""
    try:
        return json.loads(s)
    except json.JSONDecodeError:
        pass
    try:
        return ast.literal_eval(s)
    except (ValueError, SyntaxError):
        return s


def _first_sentence(doc: str | None) -> str:
    """A docstring's first paragraph on one line (a summary that wraps is not cut mid-sentence)."""
    return " ".join((doc or "").strip().split("\n\n")[0].split())


#: the families ``specdesc list`` prints, in order
FAMILIES = ("descriptors", "operators", "datasets", "transformations")


def cmd_list(args) -> int:
    families = args.family or list(FAMILIES)
    bad = [f for f in families if f not in FAMILIES]
    if bad:
        raise SpecdescError(f"unknown family {bad[0]!r}; choose from {', '.join(FAMILIES)}")
    for i, family in enumerate(families):
        if i:
            print()
        globals()[f"_list_{family}"]()
    return 0


def _list_descriptors() -> None:
    print("descriptors (descriptor=NAME; parameters descriptor.params.NAME=VALUE):")
    for name in DESCRIPTORS.names():
        cls = DESCRIPTORS.get(name)
        params = ", ".join(f"{k}={v!r}" for k, v in cls.defaults().items())
        doc = _first_sentence(cls.__doc__)
        vec = ", eigenvectors" if cls.needs_vectors else ""
        ops = ", ".join(cls.operators())
        print(f"{name:20s} [{cls.default_operator}{vec}; operators: {ops}]  {params}")
        if doc:
            print(f"{'':20s} {doc}")
        if cls.search_space:
            print(f"{'':20s} tuning grid: " + "; ".join(f"{a}: {', '.join(map(str, v))}" for a, v in cls.search_space.items()))
        for sname, sp in cls.named_settings.items():
            print(f"{'':20s} setting {sname!r}: " + ", ".join(f"{k}={v!r}" for k, v in sp.items()))


def _list_operators() -> None:
    print("operators (descriptor parameter operator=NAME, operator_params={...}):")
    for name in OPERATORS.names():
        op = OPERATORS.get(name)
        for kind in op.kinds:
            doc = _first_sentence(op.funcs[kind].__doc__)
            print(f"{name if kind == op.kinds[0] else '':20s} on a {'point cloud' if kind == 'pointcloud' else kind}: "
                  f"{describe_parameters(op.parameters(kind)) or '(no parameters)'}")
            print(f"{'':20s}   {doc}")
        for kind, alt in op.instead.items():
            print(f"{'':20s} on a {'point cloud' if kind == 'pointcloud' else kind}: refused (use {alt})")


def _list_family(registry, header: str, note) -> None:
    """One line per registered name with its parameters and defaults, then ``note(name, meta)`` (what it
    is, or what its strengths mean) when it says anything."""
    print(header)
    for name in registry.names():
        params = ", ".join(f"{k}={v!r}" for k, v in registry.parameters(name).items())
        print(f"{name:20s} {params}")
        what = note(name, registry.meta(name))
        if what:
            print(f"{'':20s} {what}")


def _list_datasets() -> None:
    from .datasets import DATASETS

    _list_family(DATASETS, "datasets (dataset=NAME; parameters dataset.params.NAME=VALUE):",
                 lambda name, meta: getattr(DATASETS.get(name), "description", "") or meta["summary"])


def _list_transformations() -> None:
    from .perturbations import PERTURBATIONS

    _list_family(PERTURBATIONS, "transformations (perturbation=NAME with task=robustness; task.transformations=[...] "
                                "in the benchmark):",
                 lambda name, meta: f"strengths 1-5: {meta['strengths']}" if meta.get("strengths") else meta["summary"])


def _describe_file(path: str, d, cache: bool):
    """(path, vector) or (path, error message) for one file; never raises for a bad file."""
    try:
        return path, describe_many(path, [d], cache=cache)[d.name]
    except SpecdescError as exc:
        return path, str(exc)
    except Exception as exc:  # not an input fault we know: still one line, and the other files go on
        return path, f"{path}: unexpected {type(exc).__name__}: {exc}"


def cmd_describe(args) -> int:
    """One descriptor of each file: its values (one file), or ``path<TAB>values`` rows (several), or
    a table written to ``--out`` (``.csv``: a ``file`` column and one per value; ``.npy``: the
    matrix of the files described, in the order given; ``.npz``: the matrix and the file names).

    A file that cannot be described is reported on stderr with the fault; the others are still
    described, and the exit status is 2 if any failed.
    """
    bad = [kv for kv in args.param if "=" not in kv]
    if bad:
        raise SpecdescError(f"-p takes NAME=VALUE (e.g. -p n_eigs=50 or -p operator=robust), got {bad[0]!r}")
    params = dict(kv.split("=", 1) for kv in args.param)
    d = build_descriptor(args.descriptor, **{k: _parse_value(v) for k, v in params.items()})
    d.request()  # bad parameters fail once, before any file is read
    out = Path(args.out) if args.out else None
    if out is not None and out.suffix.lower() not in OUT_FORMATS:
        raise SpecdescError(f"--out takes a .csv, .npy or .npz file, got {out.name!r}")
    if out is not None and not out.parent.is_dir():
        raise SpecdescError(f"--out: the folder {out.parent} does not exist")
    if out is not None:
        _check_writable(out)
    if args.jobs == 0 or args.jobs < -1:
        raise SpecdescError(f"--jobs takes a number of processes (1, 2, ...; -1 for one per core), got {args.jobs}")
    cache = not args.no_cache
    if args.jobs != 1 and len(args.paths) > 1:
        from joblib import Parallel, delayed

        results = Parallel(n_jobs=args.jobs)(delayed(_describe_file)(p, d, cache) for p in args.paths)
    else:
        results = (_describe_file(p, d, cache) for p in args.paths)
    rows, failed = [], 0
    for path, x in results:
        if isinstance(x, str):
            print(f"specdesc: error: {x}", file=sys.stderr)
            failed += 1
            continue
        rows.append((path, x))
        if out is None:
            row = np.array2string(x, separator=" ", max_line_width=1 << 30, formatter={"float_kind": "{:.10g}".format})
            print(row.strip("[]").strip() if len(args.paths) == 1 else f"{path}\t{row.strip('[]').strip()}")
    if out is not None:
        _write_rows(out, rows)
        print(f"specdesc: {len(rows)} of {len(args.paths)} files described ({d.name}) -> {out}", file=sys.stderr)
    return 2 if failed else 0


def _check_writable(out: Path) -> None:
    """Open ``out`` for writing once before any work (and leave no file behind): a folder that cannot be
    written is found before every file is described, not after."""
    existed = out.exists()
    try:
        with open(out, "ab"):
            pass
    except OSError as exc:
        raise SpecdescError(f"--out: cannot write {out} ({exc.strerror or exc})") from None
    if not existed:
        out.unlink()


#: what ``describe --out`` writes
OUT_FORMATS = (".csv", ".npy", ".npz")


def _write_rows(out: Path, rows: list) -> None:
    X = np.vstack([x for _, x in rows]) if rows else np.zeros((0, 0))
    names = np.array([p for p, _ in rows])
    if out.suffix.lower() == ".npy":
        np.save(out, X)
    elif out.suffix.lower() == ".npz":
        np.savez(out, X=X, names=names)
    else:
        with open(out, "w", newline="") as fh:
            w = csv.writer(fh)
            w.writerow(["file", *[f"x{i}" for i in range(X.shape[1] if rows else 0)]])
            for p, x in rows:
                w.writerow([p, *[f"{v:.17g}" for v in x]])


def cmd_demo(args) -> int:
    """Compute and print every registered descriptor of one generated mesh."""
    from .mesh.shapes import blob

    mesh = blob(4, seed=args.seed)
    print(f"mesh: {mesh.name}, {mesh.n_verts} vertices, {mesh.n_faces} faces (generated, seed {args.seed})")
    out = describe_many(mesh, DESCRIPTORS.names(), cache=False)
    with np.printoptions(precision=4, suppress=True, linewidth=110, threshold=40, edgeitems=4):
        for name, x in out.items():
            print(f"{name} ({x.size} values): {x}")
    return 0


def cmd_cache(args) -> int:
    from .caches import KINDS, entries, human, parse_age, parse_size, prune, summary
    from .store import cache_root

    root = Path(args.root) if args.root else cache_root()
    kinds = tuple(args.kind) if args.kind else KINDS
    if args.action == "prune":
        if args.older_than is None and args.max_size is None and not args.kind and args.dataset is None:
            raise SpecdescError("cache prune needs what to prune: --kind, --dataset, --older-than or --max-size "
                                "(`--kind spectra --kind features --kind meshes --kind data` empties it)")
        held: list = []
        gone = prune(root, kinds=kinds, dataset=args.dataset,
                     older_than=parse_age(args.older_than) if args.older_than else None,
                     max_size=parse_size(args.max_size) if args.max_size else None, dry_run=args.dry_run,
                     in_use=held)
        verb = "would remove" if args.dry_run else "removed"
        print(f"{verb} {len(gone)} entries ({human(sum(e.size for e in gone))}) from {root}")
        for e in held:
            print(f"  kept, in use by a running process: {e.kind} {e.dataset} ({human(e.size)}) {e.path}")
        if args.dry_run:  # what would go, entry by entry, oldest first; nothing else
            if gone:
                w = max(len(e.dataset) for e in gone)
                for e in sorted(gone, key=lambda e: e.mtime):
                    print(f"  {e.kind:<9} {e.dataset:<{w}} {human(e.size):>10}  {e.path.relative_to(root)}")
            return 0
        print("left:")
    items = [e for e in entries(root, kinds) if args.dataset is None or e.dataset == args.dataset
             or (args.dataset.endswith("*") and e.dataset.startswith(args.dataset[:-1]))]
    rows = summary(items)
    print(f"cache {root}: {len(items)} entries, {human(sum(e.size for e in items))}")
    if rows:
        w = max(len(d) for _, d, _, _ in rows)
        print(f"  {'kind':<9} {'dataset':<{w}} {'entries':>8} {'size':>10}")
        for kind, d, n, b in rows:
            print(f"  {kind:<9} {d:<{w}} {n:>8} {human(b):>10}")
    return 0


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(prog="specdesc", description=__doc__)
    sub = ap.add_subparsers(dest="cmd", required=True)
    p = sub.add_parser("list", help="list the registered descriptors, operators, datasets and transformations")
    p.add_argument("family", nargs="*", metavar="FAMILY", help=f"only these: {', '.join(FAMILIES)} (default: all four)")
    p.set_defaults(func=cmd_list)
    p = sub.add_parser("describe", help="print one descriptor of each mesh file")
    p.add_argument("paths", nargs="+", metavar="FILE", help="mesh or point-cloud files (OFF, PLY, OBJ, STL, XYZ, PTS, TXT)")
    p.add_argument("-d", "--descriptor", default="lesi", help="a registered descriptor (default: lesi)")
    p.add_argument("-p", "--param", action="append", default=[],
                   help="descriptor parameter NAME=VALUE (repeatable), e.g. -p n_eigs=50 -p operator=robust; "
                        "the operator's parameters as JSON: -p 'operator_params={\"n_neighbors\": 6}'")
    p.add_argument("--no-cache", action="store_true", help="do not read or write the spectrum cache")
    p.add_argument("-o", "--out", metavar="FILE", help="write the descriptors to FILE (.csv: a file column and one "
                                                        "per value; .npy: the matrix; .npz: matrix and file names)")
    p.add_argument("-j", "--jobs", type=int, default=1, help="worker processes for several files (-1: one per core)")
    p.set_defaults(func=cmd_describe)
    p = sub.add_parser("demo", help="every registered descriptor of one generated mesh")
    p.add_argument("--seed", type=int, default=0)
    p.set_defaults(func=cmd_demo)
    p = sub.add_parser("cache", help="what the caches hold, by kind and dataset; prune them",
                       description="Show the cache (spectra, features, kept transformed meshes, tetrahedralized "
                                   "solids, unpacked data) by kind and dataset, or prune it. Entries of a direct "
                                   "library call name no dataset ('?').")
    p.add_argument("action", nargs="?", choices=("show", "prune"), default="show")
    p.add_argument("--root", help="the cache root (default: $SPECDESC_CACHE, else ~/.cache/specdesc)")
    p.add_argument("--kind", action="append", choices=("spectra", "features", "meshes", "tetmeshes", "data"),
                   help="only this kind (repeatable)")
    p.add_argument("--dataset", help="only this dataset (e.g. tosca+noise; a trailing * matches a prefix: tosca*)")
    p.add_argument("--older-than", metavar="AGE", help="prune entries not modified for AGE (30d, 12h, 90m)")
    p.add_argument("--max-size", metavar="SIZE", help="prune oldest first until the cache is at most SIZE (3G, 500M)")
    p.add_argument("--dry-run", action="store_true", help="say what prune would remove, remove nothing")
    p.set_defaults(func=cmd_cache)
    args = ap.parse_args(argv)
    try:
        return args.func(args)
    except SpecdescError as exc:
        print(f"specdesc: error: {exc}", file=sys.stderr)
        return 2
    except BrokenPipeError:  # `specdesc list | head`: the reader has what it wanted
        devnull = os.open(os.devnull, os.O_WRONLY)
        os.dup2(devnull, sys.stdout.fileno())  # so that Python's flush at exit does not fail again
        return 0


if __name__ == "__main__":
    sys.exit(main())
