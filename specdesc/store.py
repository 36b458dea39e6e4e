"""The on-disk store behind every specdesc cache: spectra, perturbed meshes, unpacked data.

:class:`NpzStore` is a directory of ``.npz`` entries, each named by a key (the SHA-256 of what the
entry depends on, with a version), sharded by the key's first two hex digits. An entry is written
to a temporary file beside its place and renamed into place when complete, so an interrupted run
never leaves a half-written entry; it carries its own key, so a foreign or corrupt file is
recognised, logged once and treated as a miss (the caller recomputes and rewrites it).
"""

from __future__ import annotations

import hashlib
import json
import logging
import os
import tempfile
import zipfile
from pathlib import Path
from typing import Any, Callable, TypeVar

import numpy as np

log = logging.getLogger(__name__)

T = TypeVar("T")

#: stores this process could not write to (warned about once)
_UNWRITABLE: set[str] = set()


def cache_root() -> Path:
    """``$SPECDESC_CACHE`` if set, else ``$XDG_CACHE_HOME/specdesc`` (default ``~/.cache/specdesc``).

    Every specdesc cache lives below this folder (spectra in ``spectra/``, features in ``features/``).
    An empty ``SPECDESC_CACHE`` counts as unset. The folder is not created here.

    Returns
    -------
    pathlib.Path
        The root folder of the caches, read from the environment at each call.

    Examples
    --------
    >>> import os
    >>> from unittest import mock
    >>> with mock.patch.dict(os.environ, {"SPECDESC_CACHE": "/data/specdesc-cache"}):
    ...     print(cache_root().as_posix())
    /data/specdesc-cache
    >>> with mock.patch.dict(os.environ, {"XDG_CACHE_HOME": "/xdg"}):
    ...     _ = os.environ.pop("SPECDESC_CACHE", None)  # restored when the block ends
    ...     print(cache_root().as_posix())
    /xdg/specdesc
    """
    root = os.environ.get("SPECDESC_CACHE")
    if root:
        return Path(root)
    return Path(os.environ.get("XDG_CACHE_HOME", Path.home() / ".cache")) / "specdesc"


def atomic_savez(path: Path, **arrays: np.ndarray) -> None:
    """``np.savez`` to a temporary file beside ``path``, renamed into place only when complete.

    The parent folders are created. The temporary file (``.tmp-*.npz`` in ``path``'s folder) is
    removed when writing fails, so an interrupted write leaves either the old file or the new one,
    never a half-written ``path``.

    Parameters
    ----------
    path : pathlib.Path
        Where the archive goes, taken as it is: no ``.npz`` suffix is added.
    **arrays : numpy.ndarray
        The arrays to store, by name (as for ``np.savez``).

    Raises
    ------
    OSError
        The folder cannot be created or written to (the error of ``mkdir``, the write or the rename).

    Examples
    --------
    >>> import tempfile
    >>> with tempfile.TemporaryDirectory() as d:
    ...     target = Path(d) / "sub" / "entry.npz"
    ...     atomic_savez(target, x=np.arange(3.0))
    ...     print(np.load(target)["x"], sorted(p.name for p in target.parent.iterdir()))
    [0. 1. 2.] ['entry.npz']
    """
    path.parent.mkdir(parents=True, exist_ok=True)
    fd, tmp = tempfile.mkstemp(dir=path.parent, prefix=".tmp-", suffix=".npz")
    try:
        with os.fdopen(fd, "wb") as fh:
            np.savez(fh, **arrays)
        os.replace(tmp, path)
    except BaseException:
        try:
            os.unlink(tmp)
        except OSError:
            pass
        raise


def store_key(version: int, **parts: Any) -> str:
    """The SHA-256 (hex) of ``parts`` and ``version`` as canonical JSON (values by ``repr`` if not JSON).

    The JSON has sorted keys, so the order in which ``parts`` are given does not matter.

    Parameters
    ----------
    version : int
        The format version of what is keyed: bumping it makes every older key a miss.
    **parts : Any
        What the entry depends on, by name. JSON values are hashed as such, any other value by its
        ``repr``. A part named ``v`` is hashed in place of ``version`` (the two share the JSON key ``"v"``).

    Returns
    -------
    str
        64 lowercase hex digits.

    Examples
    --------
    >>> key = store_key(1, mesh="abc", k=3)
    >>> len(key), key == store_key(1, k=3, mesh="abc"), key == store_key(2, mesh="abc", k=3)
    (64, True, False)
    """
    blob = json.dumps({"v": version, **parts}, sort_keys=True, default=repr)
    return hashlib.sha256(blob.encode()).hexdigest()


class NpzStore:
    """A directory of keyed ``.npz`` entries: sharded, atomic, self-checking.

    The entry of ``key`` is ``root/<key[:2]>/<key>.npz``; it holds the arrays written and a JSON
    ``meta`` record that includes the key itself. Nothing is created until the first write.

    Parameters
    ----------
    root : str or os.PathLike
        The store's folder.
    what : str, default "cache"
        What an entry holds ("spectrum", "perturbed mesh"), for log messages.

    Examples
    --------
    >>> import tempfile
    >>> with tempfile.TemporaryDirectory() as d:
    ...     store = NpzStore(d, "demo")
    ...     key = store_key(1, name="x")
    ...     store.write(key, {"note": "hello"}, x=np.arange(4.0))
    ...     print(store.read(key, lambda meta, z: (meta["note"], float(z["x"].sum()))))
    ('hello', 6.0)
    """

    def __init__(self, root: str | os.PathLike, what: str = "cache"):
        self.root = Path(root)
        self.what = what

    def path(self, key: str) -> Path:
        """Where the entry ``key`` lives (whether or not it exists): sharded by the key's first two characters.

        Parameters
        ----------
        key : str
            The entry's key (a :func:`store_key`).

        Returns
        -------
        pathlib.Path
            ``root / key[:2] / f"{key}.npz"``.

        Examples
        --------
        >>> NpzStore("/tmp/store").path("ab12cd").as_posix()
        '/tmp/store/ab/ab12cd.npz'
        """
        return self.root / key[:2] / f"{key}.npz"

    def read(self, key: str, reader: Callable[[dict, Any], T], *, quiet: bool = False) -> T | None:
        """``reader(meta, npz)`` on the entry ``key``; None when it is absent or unreadable.

        ``npz`` is the open (lazy) ``np.load`` archive, ``meta`` the dict stored with the entry.
        ``reader`` may return None (the entry does not hold enough) or raise (it is malformed:
        logged as such unless ``quiet``, and treated as a miss).

        Parameters
        ----------
        key : str
            The entry's key.
        reader : callable ``(meta: dict, npz) -> T or None``
            Makes the result from the entry. The archive is closed when it returns, so it must copy
            (``np.array(z["x"])``) what it keeps.
        quiet : bool, default False
            Do not log an unreadable entry (a file that is not an ``.npz`` archive, one holding another
            key, or one on which ``reader`` raises).

        Returns
        -------
        T or None
            What ``reader`` returned; None when there is no such entry or it is unreadable. No exception
            of reading or of ``reader`` escapes.

        Examples
        --------
        >>> import tempfile
        >>> with tempfile.TemporaryDirectory() as d:
        ...     store = NpzStore(d)
        ...     print(store.read("ab12", lambda meta, z: 1))  # no such entry
        ...     store.write("ab12", {}, x=np.ones(2))
        ...     print(store.read("ab12", lambda meta, z: np.array(z["x"])))
        ...     _ = store.path("ab12").write_bytes(b"torn")  # a torn write is a miss
        ...     print(store.read("ab12", lambda meta, z: 1, quiet=True))
        None
        [1. 1.]
        None
        """
        p = self.path(key)
        if not p.exists():
            return None
        try:
            if not zipfile.is_zipfile(p):
                raise ValueError("not an .npz archive (a torn or foreign write)")
            with np.load(p, allow_pickle=False) as z:
                meta = json.loads(str(z["meta"]))
                if meta.get("key") != key:
                    raise ValueError("it holds another key")
                return reader(meta, z)
        except Exception as exc:  # corrupt, torn or foreign file: recompute
            if not quiet:
                log.warning("ignoring unreadable %s cache entry %s (%s: %s)", self.what, p, type(exc).__name__,
                            str(exc).splitlines()[0] if str(exc) else "")
            return None

    def write(self, key: str, meta: dict, **arrays: np.ndarray) -> None:
        """Store ``arrays`` and ``meta`` (JSON) as the entry ``key``, atomically.

        An ``OSError`` (read-only or full disk) is logged, not raised: a cache never stops a run.
        It is logged once per store folder and process.

        Parameters
        ----------
        key : str
            The entry's key; it is added to the stored ``meta`` (as ``"key"``), so that a read can
            recognise the entry.
        meta : dict
            What the entry says of itself, stored as JSON (a value that is not JSON by its ``repr``).
        **arrays : numpy.ndarray
            The arrays to store, by name (``meta`` is taken).

        Examples
        --------
        >>> import tempfile
        >>> with tempfile.TemporaryDirectory() as d:
        ...     store = NpzStore(d)
        ...     store.write("ab12", {"n": 3}, x=np.arange(3))
        ...     print(store.read("ab12", lambda meta, z: (sorted(meta), z["x"].tolist())))
        (['key', 'n'], [0, 1, 2])
        """
        blob = np.array(json.dumps({**meta, "key": key}, default=repr))
        try:
            atomic_savez(self.path(key), meta=blob, **arrays)
        except OSError as exc:
            if str(self.root) in _UNWRITABLE:  # said once per store and process, not once per entry
                return
            _UNWRITABLE.add(str(self.root))
            log.warning("cannot write to the %s store %s (%s): the run goes on without caching them; set "
                        "SPECDESC_CACHE (Hydra: paths.cache=...) to a writable folder", self.what, self.root,
                        exc.strerror or exc)

    def clear(self) -> int:
        """Delete every entry; returns how many were removed.

        Every ``*/*.npz`` file below :attr:`root` is deleted; the folders stay.

        Returns
        -------
        int
            How many files were deleted (0 when the folder does not exist).

        Examples
        --------
        >>> import tempfile
        >>> with tempfile.TemporaryDirectory() as d:
        ...     store = NpzStore(d)
        ...     for key in ("ab12", "cd34"):
        ...         store.write(key, {}, x=np.zeros(1))
        ...     print(store.clear(), store.clear())
        2 0
        """
        n = 0
        for f in self.root.glob("*/*.npz"):
            f.unlink()
            n += 1
        return n


#: file digests of this process, by (path, size, mtime): a file is hashed once however many records read it
_DIGESTS: dict[tuple, str] = {}


def file_digest(path: str | os.PathLike) -> str:
    """SHA-256 (hex) of a file's bytes, memoized per (resolved path, size, modification time).

    A file is read once per process however often it is asked for, until its size or modification
    time (in nanoseconds) changes.

    Parameters
    ----------
    path : str or os.PathLike
        The file.

    Returns
    -------
    str
        64 lowercase hex digits.

    Raises
    ------
    OSError
        The file does not exist or cannot be read (``FileNotFoundError`` for a missing one).

    Examples
    --------
    >>> import tempfile
    >>> with tempfile.TemporaryDirectory() as d:
    ...     f = Path(d) / "hello.txt"
    ...     _ = f.write_bytes(b"hello")
    ...     print(file_digest(f))
    2cf24dba5fb0a30e26e83b2ac5b9e29e1b161e5c1fa7425e73043362938b9824
    """
    p = Path(path).resolve()
    st = p.stat()
    memo = (str(p), st.st_size, st.st_mtime_ns)
    hit = _DIGESTS.get(memo)
    if hit is None:
        h = hashlib.sha256()
        with open(p, "rb") as fh:
            for block in iter(lambda: fh.read(1 << 20), b""):
                h.update(block)
        hit = _DIGESTS[memo] = h.hexdigest()
    return hit
