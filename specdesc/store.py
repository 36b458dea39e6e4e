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
    """``$SPECDESC_CACHE`` if set, else ``$XDG_CACHE_HOME/specdesc`` (default ``~/.cache/specdesc``)."""
    root = os.environ.get("SPECDESC_CACHE")
    if root:
        return Path(root)
    return Path(os.environ.get("XDG_CACHE_HOME", Path.home() / ".cache")) / "specdesc"


def atomic_savez(path: Path, **arrays: np.ndarray) -> None:
    """``np.savez`` to a temporary file beside ``path``, renamed into place only when complete."""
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
    """The SHA-256 (hex) of ``parts`` and ``version`` as canonical JSON (values by ``repr`` if not JSON)."""
    blob = json.dumps({"v": version, **parts}, sort_keys=True, default=repr)
    return hashlib.sha256(blob.encode()).hexdigest()


class NpzStore:
    """A directory of keyed ``.npz`` entries: sharded, atomic, self-checking.

    Parameters
    ----------
    root : path
    what : str
        What an entry holds ("spectrum", "perturbed mesh"), for log messages.
    """

    def __init__(self, root: str | os.PathLike, what: str = "cache"):
        self.root = Path(root)
        self.what = what

    def path(self, key: str) -> Path:
        return self.root / key[:2] / f"{key}.npz"

    def read(self, key: str, reader: Callable[[dict, Any], T], *, quiet: bool = False) -> T | None:
        """``reader(meta, npz)`` on the entry ``key``; None when it is absent or unreadable.

        ``npz`` is the open (lazy) ``np.load`` archive, ``meta`` the dict stored with the entry.
        ``reader`` may return None (the entry does not hold enough) or raise (it is malformed:
        logged as such unless ``quiet``, and treated as a miss).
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
        """Delete every entry; returns how many were removed."""
        n = 0
        for f in self.root.glob("*/*.npz"):
            f.unlink()
            n += 1
        return n


#: file digests of this process, by (path, size, mtime): a file is hashed once however many records read it
_DIGESTS: dict[tuple, str] = {}


def file_digest(path: str | os.PathLike) -> str:
    """SHA-256 (hex) of a file's bytes, memoized per (resolved path, size, modification time)."""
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
