"""The command line application: ``specdesc run OVERRIDES...`` (installed) and ``python run.py
OVERRIDES...`` (a checkout) compose the Hydra config of ``conf/`` and run its task.

Plugins named by ``plugins=[...]`` are imported before composition, every registered plugin gets its
config node, a single run that fails on bad input says why in one line (exit 1), a multirun lists its
failed jobs at the end (exit 2, or 1 when every job failed), and Ctrl-C ends a run in one line (130).
"""

from __future__ import annotations

import sys

from .plugins import conf_dir


def _job(cfg):
    from .runner import hydra_job

    return hydra_job(cfg)


def _check_output(argv: list[str]) -> None:
    """The output folder (``paths.output=...``, default ``outputs``) is made and written to before Hydra
    starts: Hydra's own failure there is three chained tracebacks."""
    import re
    import tempfile
    from pathlib import Path

    from specdesc import SpecdescError

    if any(a in ("--help", "-h", "--cfg", "-c", "--info", "-i") or a.startswith(("--help", "hydra.run.dir", "hydra.sweep.dir"))
           for a in argv):
        return
    given = [m.group(1) for a in argv if (m := re.fullmatch(r"\+{0,2}paths\.output=(.+)", a))]
    folder = Path(given[-1].strip("'\"") if given else "outputs").expanduser()
    try:
        folder.mkdir(parents=True, exist_ok=True)
        with tempfile.TemporaryFile(dir=folder):
            pass
    except OSError as exc:
        raise SpecdescError(f"the output folder {folder} cannot be written ({exc.strerror or exc}); set "
                            f"paths.output=DIR to one that can") from None


def main(argv: list[str] | None = None, prog: str = "specdesc run") -> int:
    """Run the Hydra application with ``argv`` (overrides and Hydra's own flags: ``-m``, ``--help``, ...)."""
    import hydra

    from specdesc import SpecdescError

    from .plugins import load_plugins, register_nodes

    argv = sys.argv[1:] if argv is None else list(argv)
    try:  # plugins=[module, ...] are imported before composition, so that what they register is selectable
        load_plugins(argv)
        register_nodes()
        _check_output(argv)
    except SpecdescError as exc:
        print(f"error: {exc}", file=sys.stderr)
        return 1
    sys.argv = [prog, *argv]
    try:
        hydra.main(version_base="1.3", config_path=str(conf_dir()), config_name="config")(_job)()
    except KeyboardInterrupt:  # Ctrl-C: what is cached stays cached; no traceback
        print("specdesc: interrupted", file=sys.stderr)
        return 130
    return 0
