"""The installed ``specdesc`` command: ``specdesc run OVERRIDES...`` is the Hydra application
(:mod:`experiments.app`); every other subcommand (``list``, ``describe``, ``demo``) is the library's own
command line (``python -m specdesc``), which needs no Hydra."""

from __future__ import annotations

import sys


#: what ``specdesc --help`` says of ``run`` before the library's own help
RUN_HELP = """specdesc run OVERRIDES...   an experiment (the Hydra application): specdesc run experiment=paper_quick,
                            specdesc run descriptor=lesi dataset=tosca; specdesc run --help for its options
"""


def main(argv: list[str] | None = None) -> int:
    argv = sys.argv[1:] if argv is None else list(argv)
    if not argv or argv[0] in ("-h", "--help"):
        print(RUN_HELP)
    if argv[:1] == ["run"]:
        try:
            from .app import main as run

            return run(argv[1:])
        except KeyboardInterrupt:  # while Hydra is still being imported
            print("specdesc: interrupted", file=sys.stderr)
            return 130
    from specdesc.__main__ import main as library

    return library(argv)


if __name__ == "__main__":
    sys.exit(main())
