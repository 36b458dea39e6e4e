"""The installed ``specdesc`` command: ``specdesc run OVERRIDES...`` is the Hydra application
(:mod:`experiments.app`); every other subcommand (``list``, ``describe``, ``demo``) is the library's own
command line (``python -m specdesc``), which needs no Hydra."""

from __future__ import annotations

import sys


def main(argv: list[str] | None = None) -> int:
    argv = sys.argv[1:] if argv is None else list(argv)
    if argv[:1] == ["run"]:
        from .app import main as run

        return run(argv[1:])
    from specdesc.__main__ import main as library

    return library(argv)


if __name__ == "__main__":
    sys.exit(main())
