"""Command line: ``python -m specdesc list | describe FILE | demo``."""

from __future__ import annotations

import argparse
import json
import sys

import numpy as np

from . import DESCRIPTORS, OPERATORS, SpecdescError, build_descriptor, describe_many
from .registry import describe_parameters


def _parse_value(s: str):
    try:
        return json.loads(s)
    except json.JSONDecodeError:
        return s


def _first_sentence(doc: str | None) -> str:
    """A docstring's first paragraph on one line (a summary that wraps is not cut mid-sentence)."""
    return " ".join((doc or "").strip().split("\n\n")[0].split())


def cmd_list(args) -> int:
    for name in DESCRIPTORS.names():
        cls = DESCRIPTORS.get(name)
        params = ", ".join(f"{k}={v!r}" for k, v in cls.defaults().items())
        doc = _first_sentence(cls.__doc__)
        vec = ", eigenvectors" if cls.needs_vectors else ""
        ops = ", ".join(cls.operators())
        print(f"{name:20s} [{cls.default_operator}{vec}; operators: {ops}]  {params}")
        if doc:
            print(f"{'':20s} {doc}")
    print("\noperators (descriptor parameter operator=NAME, operator_params={...}):")
    for name in OPERATORS.names():
        op = OPERATORS.get(name)
        for kind in op.kinds:
            doc = _first_sentence(op.funcs[kind].__doc__)
            print(f"{name if kind == op.kinds[0] else '':20s} on a {'point cloud' if kind == 'pointcloud' else kind}: "
                  f"{describe_parameters(op.parameters(kind)) or '(no parameters)'}")
            print(f"{'':20s}   {doc}")
        for kind, alt in op.instead.items():
            print(f"{'':20s} on a {'point cloud' if kind == 'pointcloud' else kind}: refused (use {alt})")
    return 0


def cmd_describe(args) -> int:
    """One descriptor of each file: its values (one file), or ``path<TAB>values`` rows (several).

    A file that cannot be described is reported on stderr with the fault; the others are still
    described, and the exit status is 2 if any failed.
    """
    bad = [kv for kv in args.param if "=" not in kv]
    if bad:
        raise SpecdescError(f"-p takes NAME=VALUE (e.g. -p n_eigs=50 or -p operator=robust), got {bad[0]!r}")
    params = dict(kv.split("=", 1) for kv in args.param)
    d = build_descriptor(args.descriptor, **{k: _parse_value(v) for k, v in params.items()})
    d.request()  # bad parameters fail once, before any file is read
    failed = 0
    for path in args.paths:
        try:
            x = describe_many(path, [d], cache=not args.no_cache)[d.name]
        except SpecdescError as exc:
            print(f"specdesc: error: {exc}", file=sys.stderr)
            failed += 1
            continue
        row = np.array2string(x, separator=" ", max_line_width=1 << 30, formatter={"float_kind": "{:.10g}".format})
        print(row.strip("[]").strip() if len(args.paths) == 1 else f"{path}\t{row.strip('[]').strip()}")
    return 2 if failed else 0


def cmd_demo(args) -> int:
    """Compute and print the five paper descriptors of one generated mesh."""
    from .mesh.shapes import blob

    mesh = blob(4, seed=args.seed)
    print(f"mesh: {mesh.name}, {mesh.n_verts} vertices, {mesh.n_faces} faces (generated, seed {args.seed})")
    out = describe_many(mesh, DESCRIPTORS.names(), cache=False)
    with np.printoptions(precision=4, suppress=True, linewidth=110, threshold=40, edgeitems=4):
        for name, x in out.items():
            print(f"{name} ({x.size} values): {x}")
    return 0


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(prog="specdesc", description=__doc__)
    sub = ap.add_subparsers(dest="cmd", required=True)
    sub.add_parser("list", help="list every registered descriptor with its parameters").set_defaults(func=cmd_list)
    p = sub.add_parser("describe", help="print one descriptor of each mesh file")
    p.add_argument("paths", nargs="+", metavar="FILE", help="mesh or point-cloud files (OFF, PLY, OBJ, STL, XYZ, PTS, TXT)")
    p.add_argument("-d", "--descriptor", default="lesi", help="a registered descriptor (default: lesi)")
    p.add_argument("-p", "--param", action="append", default=[],
                   help="descriptor parameter NAME=VALUE (repeatable), e.g. -p n_eigs=50 -p operator=robust; "
                        "the operator's parameters as JSON: -p 'operator_params={\"n_neighbors\": 6}'")
    p.add_argument("--no-cache", action="store_true", help="do not read or write the spectrum cache")
    p.set_defaults(func=cmd_describe)
    p = sub.add_parser("demo", help="the five paper descriptors of one generated mesh")
    p.add_argument("--seed", type=int, default=0)
    p.set_defaults(func=cmd_demo)
    args = ap.parse_args(argv)
    try:
        return args.func(args)
    except SpecdescError as exc:
        print(f"specdesc: error: {exc}", file=sys.stderr)
        return 2


if __name__ == "__main__":
    sys.exit(main())
