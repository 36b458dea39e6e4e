"""Where a run's numbers came from: specdesc's version and commit, the versions of what computed
them, how the solves went, and the BLAS and its threads. Every results file holds it."""

from __future__ import annotations

import functools
import subprocess
from importlib import metadata
from pathlib import Path

#: the distributions whose versions a result depends on (the factorizations among them where installed)
PACKAGES = ("numpy", "scipy", "libigl", "pymeshlab", "robust-laplacian", "scikit-learn", "cholespy",
            "scikit-sparse", "sksparse_minimal", "hydra-core")


def _version(dist: str) -> str | None:
    try:
        return metadata.version(dist)
    except metadata.PackageNotFoundError:
        return None


@functools.lru_cache(maxsize=1)
def _commit() -> str | None:
    """The git commit of the checkout specdesc runs from (with ``+dirty`` for local changes), else None
    (an installed wheel)."""
    import specdesc

    root = Path(specdesc.__file__).resolve().parents[1]
    if not (root / ".git").exists():
        return None
    try:
        sha = subprocess.run(["git", "-C", str(root), "rev-parse", "HEAD"], capture_output=True, text=True,
                             timeout=10).stdout.strip()
        dirty = subprocess.run(["git", "-C", str(root), "status", "--porcelain", "--untracked-files=no"],
                               capture_output=True, text=True, timeout=10).stdout.strip()
    except (OSError, subprocess.SubprocessError):
        return None
    return (sha + ("+dirty" if dirty else "")) or None


def _blas() -> list[dict]:
    """The BLAS and OpenMP libraries loaded, with their thread counts (threadpoolctl)."""
    try:
        from threadpoolctl import threadpool_info
    except ImportError:  # pragma: no cover
        return []
    return [{k: i.get(k) for k in ("user_api", "internal_api", "version", "num_threads", "filepath")}
            for i in threadpool_info()]


def provenance() -> dict:
    """The provenance block: ``specdesc`` (version, commit), ``packages`` (versions), ``solves`` (how
    this process's spectra were made: cached, dense, block Lanczos, ARPACK, fallbacks, factorizations),
    ``blas`` (libraries and threads) and the factorization ``auto`` picks here."""
    import os

    import specdesc
    from specdesc.spectrum.compute import solve_counts

    return {"specdesc": {"version": specdesc.__version__, "commit": _commit()},
            "packages": {p: v for p in PACKAGES if (v := _version(p)) is not None},
            "solves": solve_counts(), "blas": _blas(),
            "factorization_env": os.environ.get("SPECDESC_FACTORIZATION")}


def footer(p: dict) -> str:
    """The provenance block in two lines, for the end of a report."""
    spec = p["specdesc"]
    solves = ", ".join(f"{k} {v}" for k, v in sorted(p["solves"].items())) or "none"
    blas = "; ".join(f"{b.get('internal_api')} {b.get('version')} ({b.get('num_threads')} threads)"
                     for b in p["blas"] if b.get("user_api") == "blas") or "unknown"
    return (f"*Provenance*: specdesc {spec['version']}" + (f" at {spec['commit']}" if spec["commit"] else "")
            + "; " + ", ".join(f"{k} {v}" for k, v in p["packages"].items())
            + f". Spectra: {solves}. BLAS: {blas}.")
