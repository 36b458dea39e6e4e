"""Finding the benchmark data: a data directory of archives, unpacked once into a cache.

The data directory is given explicitly or by the ``SPECDESC_DATA`` environment variable. It
holds archives such as ``tosca_hires.tar.xz`` (or already unpacked folders of the same name).
An archive is unpacked on first use into ``$SPECDESC_CACHE/data`` (default
``~/.cache/specdesc/data``): into a temporary folder first, renamed into place when complete,
so an interrupted unpacking is never mistaken for a finished one. A process that reads an unpacked
archive holds it (:func:`specdesc.caches.hold`), so that ``specdesc cache prune`` leaves it alone.
"""

from __future__ import annotations

import os
import shutil
import tarfile
import tempfile
from pathlib import Path

from ..caches import hold
from ..store import cache_root
from ..errors import SpecdescError

ARCHIVE_SUFFIXES = (".tar.xz", ".tar.gz", ".tgz", ".tar")


def data_root(root: str | os.PathLike | None = None) -> Path | None:
    """The data directory: ``root`` if given, else ``$SPECDESC_DATA``, else None."""
    r = root if root is not None else os.environ.get("SPECDESC_DATA")
    return Path(r).expanduser() if r else None


def data_cache_dir() -> Path:
    return cache_root() / "data"


def benchmark_dir(name: str, root: str | os.PathLike | None = None) -> Path:
    """The unpacked folder of benchmark ``name`` (e.g. "tosca_hires"), unpacking it if needed.

    Raises
    ------
    SpecdescError
        No data directory is configured, or it holds neither the folder nor an archive of it.
    """
    base = data_root(root)
    if base is None:
        raise SpecdescError(
            f"benchmark {name!r}: no data directory; set SPECDESC_DATA or pass root= (the folder holding {name}.tar.xz)"
        )
    if (base / name).is_dir():
        return base / name
    archive = next((base / f"{name}{s}" for s in ARCHIVE_SUFFIXES if (base / f"{name}{s}").is_file()), None)
    if archive is None:
        raise SpecdescError(f"benchmark {name!r}: neither {name}/ nor {name}.tar.xz in {base}")
    dest_parent = data_cache_dir()
    dest = dest_parent / name
    if dest_parent.is_dir():
        hold(dest)  # in use until this process ends: `specdesc cache prune` leaves it (it waits for a removal)
    if dest.is_dir():
        return dest
    try:
        dest_parent.mkdir(parents=True, exist_ok=True)
        tmp = Path(tempfile.mkdtemp(prefix=f".{name}-", dir=dest_parent))
    except OSError as exc:  # a read-only or full cache: say where and what to do
        raise SpecdescError(f"benchmark {name!r}: cannot unpack {archive.name} into the cache {dest_parent} "
                            f"({exc.strerror or exc}); set SPECDESC_CACHE (Hydra: paths.cache=...) to a writable "
                            f"folder, or unpack the archive yourself and point the dataset's root at it") from None
    try:
        with tarfile.open(archive) as tf:
            try:
                tf.extractall(tmp, filter="data")
            except TypeError:  # Python without extraction filters (< 3.10.12)
                tf.extractall(tmp)
        inner = tmp / name if (tmp / name).is_dir() else tmp
        try:
            os.replace(inner, dest)
        except OSError:
            if not dest.is_dir():  # another process may have won the race
                raise
    except (tarfile.TarError, OSError) as exc:
        raise SpecdescError(f"cannot unpack {archive}: {exc}") from None
    finally:
        shutil.rmtree(tmp, ignore_errors=True)
    hold(dest)
    return dest
