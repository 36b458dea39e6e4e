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
    """The data directory: ``root`` if given, else ``$SPECDESC_DATA``, else None.

    Parameters
    ----------
    root : str or path, optional
        The data directory; ``~`` is expanded. Not checked for existence.

    Returns
    -------
    Path or None
        None when neither ``root`` nor a non-empty ``$SPECDESC_DATA`` is given.

    Examples
    --------
    >>> data_root("/srv/benchmarks")
    PosixPath('/srv/benchmarks')
    >>> data_root("~/data") == Path.home() / "data"
    True
    """
    r = root if root is not None else os.environ.get("SPECDESC_DATA")
    return Path(r).expanduser() if r else None


def data_cache_dir() -> Path:
    return cache_root() / "data"


def benchmark_dir(name: str, root: str | os.PathLike | None = None) -> Path:
    """The unpacked folder of benchmark ``name`` (e.g. "tosca_hires"), unpacking it if needed.

    A folder ``<data>/<name>`` is used as it is. Otherwise the first of ``<name>.tar.xz``, ``.tar.gz``,
    ``.tgz``, ``.tar`` in the data directory is unpacked into ``$SPECDESC_CACHE/data/<name>`` (once: a
    later call finds it there; when the archive holds a top-level folder ``<name>``, that folder is the
    result). The unpacked folder is held (:func:`specdesc.caches.hold`) until the process ends.

    Parameters
    ----------
    name : str
        The benchmark's folder and archive name, without suffix.
    root : str or path, optional
        The data directory (see :func:`data_root`); default ``$SPECDESC_DATA``.

    Returns
    -------
    Path
        The folder in the data directory, or the unpacked one in the cache.

    Raises
    ------
    SpecdescError
        No data directory is configured, or it holds neither the folder nor an archive of it, or
        the archive cannot be unpacked (a read-only or full cache, a damaged archive).

    Examples
    --------
    >>> import tempfile
    >>> tmp = tempfile.TemporaryDirectory()
    >>> (Path(tmp.name) / "toy_set").mkdir()
    >>> benchmark_dir("toy_set", tmp.name) == Path(tmp.name) / "toy_set"  # a folder: nothing to unpack
    True
    >>> try:
    ...     benchmark_dir("tosca_hires", tmp.name)
    ... except SpecdescError as e:
    ...     print(e)
    benchmark 'tosca_hires': neither tosca_hires/ nor tosca_hires.tar.xz in /...
    >>> tmp.cleanup()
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
