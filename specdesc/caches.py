"""What specdesc's caches hold, what a run will add to them, and pruning them (``specdesc cache``).

The cache root (:func:`specdesc.store.cache_root`) holds four kinds of entries:

- ``spectra``: eigenvalues (and, for a dataset's own shapes, eigenvectors) per shape and operator spec;
- ``features``: descriptor outputs per shape, descriptor and code version;
- ``meshes``: transformed shapes whose transformation costs more to redo than to read, and point clouds;
- ``data``: unpacked benchmark archives (one folder per archive).

Every store entry records the dataset it was made for (``tosca``, ``tosca+noise``), so that the cache can
be shown and pruned by kind and by dataset.
"""

from __future__ import annotations

import json
import os
import re
import shutil
import time
import zipfile
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from .errors import SpecdescError
from .store import cache_root

KINDS = ("spectra", "features", "meshes", "tetmeshes", "data")


@dataclass(frozen=True)
class Entry:
    """One cache entry: a store file, or an unpacked archive (a folder) for ``data``.

    Parameters
    ----------
    kind : {"spectra", "features", "meshes", "tetmeshes", "data"}
        The part of the cache it is in.
    dataset : str
        The dataset it was made for, as its metadata says (``"?"`` when it says none); for ``data``,
        the archive's name.
    path : Path
        The file, or the folder for ``data``.
    size : int
        Bytes (a folder's: all its files').
    mtime : float
        Last modification, in seconds since the epoch (a folder's: the newest of its own and its files').

    Examples
    --------
    >>> e = Entry("spectra", "tosca", Path("spectra/ab/ab12.npz"), 724, 0.0)
    >>> e.kind, e.dataset, human(e.size)
    ('spectra', 'tosca', '724 B')
    """

    kind: str
    dataset: str
    path: Path
    size: int
    mtime: float


def _dir_size(path: Path) -> tuple[int, float]:
    size, newest = 0, path.stat().st_mtime
    for dirpath, _, files in os.walk(path):
        for f in files:
            try:
                st = os.stat(os.path.join(dirpath, f))
            except OSError:
                continue
            size += st.st_size
            newest = max(newest, st.st_mtime)
    return size, newest


def _dataset_of(path: Path) -> str:
    """The dataset an entry's metadata names ("?" when it names none: written by a direct call)."""
    try:
        with zipfile.ZipFile(path) as zf, zf.open("meta.npy") as fh:
            meta = json.loads(str(np.lib.format.read_array(fh, allow_pickle=False)))
    except (OSError, KeyError, ValueError, zipfile.BadZipFile):
        return "?"
    return str(meta.get("dataset") or "?")


def entries(root: str | os.PathLike | None = None, kinds=KINDS) -> list[Entry]:
    """Every entry of the cache at ``root`` (default :func:`cache_root`) of the given kinds.

    Store entries are the ``<kind>/*/*.npz`` files, each named for the dataset its metadata records;
    ``data`` entries are the unpacked archives (folders not starting with ``.``). A kind whose folder is
    missing has none.

    Parameters
    ----------
    root : str or path, optional
        The cache root; default ``$SPECDESC_CACHE`` (else ``~/.cache/specdesc``).
    kinds : iterable of str, default ("spectra", "features", "meshes", "tetmeshes", "data")
        The kinds to list, in this order.

    Returns
    -------
    list of Entry
        By kind in the order of ``kinds``, then by path.

    Examples
    --------
    >>> import tempfile
    >>> from specdesc.store import NpzStore
    >>> tmp = tempfile.TemporaryDirectory()
    >>> root = Path(tmp.name)
    >>> NpzStore(root / "spectra").write("ab12", {"dataset": "tosca"}, evals=np.zeros(10))
    >>> NpzStore(root / "spectra").write("ab13", {}, evals=np.zeros(10))
    >>> NpzStore(root / "features").write("cd34", {"dataset": "tosca+noise"}, x=np.zeros(3))
    >>> (root / "data" / "toy").mkdir(parents=True)
    >>> [(e.kind, e.dataset, e.path.relative_to(root).as_posix()) for e in entries(root)]
    [('spectra', 'tosca', 'spectra/ab/ab12.npz'), ('spectra', '?', 'spectra/ab/ab13.npz'),
     ('features', 'tosca+noise', 'features/cd/cd34.npz'), ('data', 'toy', 'data/toy')]
    >>> [e.dataset for e in entries(root, kinds=("data",))]
    ['toy']
    >>> tmp.cleanup()
    """
    root = Path(root) if root is not None else cache_root()
    out: list[Entry] = []
    for kind in kinds:
        base = root / kind
        if not base.is_dir():
            continue
        if kind == "data":
            for d in sorted(p for p in base.iterdir() if p.is_dir() and not p.name.startswith(".")):
                size, mtime = _dir_size(d)
                out.append(Entry(kind, d.name, d, size, mtime))
            continue
        for f in sorted(base.glob("*/*.npz")):
            try:
                st = f.stat()
            except OSError:
                continue
            out.append(Entry(kind, _dataset_of(f), f, st.st_size, st.st_mtime))
    return out


def summary(items: list[Entry]) -> list[tuple[str, str, int, int]]:
    """``(kind, dataset, entries, bytes)`` rows, by kind then dataset.

    Parameters
    ----------
    items : list of Entry
        Entries, as :func:`entries` lists them.

    Returns
    -------
    list of (str, str, int, int)
        One row per kind and dataset: the number of entries and their total size in bytes; kinds in
        the order spectra, features, meshes, tetmeshes, data, datasets sorted by name.

    Examples
    --------
    >>> summary([Entry("data", "tosca_hires", Path("data/tosca_hires"), 10**9, 0.0),
    ...          Entry("spectra", "tosca", Path("a.npz"), 1500, 0.0),
    ...          Entry("spectra", "tosca", Path("b.npz"), 500, 0.0)])
    [('spectra', 'tosca', 2, 2000), ('data', 'tosca_hires', 1, 1000000000)]
    """
    rows: dict[tuple[str, str], list[int]] = {}
    for e in items:
        r = rows.setdefault((e.kind, e.dataset), [0, 0])
        r[0] += 1
        r[1] += e.size
    order = {k: i for i, k in enumerate(KINDS)}
    return [(k, d, n, b) for (k, d), (n, b) in sorted(rows.items(), key=lambda kv: (order[kv[0][0]], kv[0][1]))]


def parse_size(text: str) -> int:
    """``"3G"``, ``"500M"``, ``"2.5GB"``, ``"1024"`` (bytes) -> bytes (powers of 1024).

    Parameters
    ----------
    text : str
        A number, optionally followed by K, M, G or T (either case), optionally ``i`` and ``B``
        (``"2.5GB"``, ``"1KiB"``); spaces around are allowed.

    Returns
    -------
    int
        Bytes, rounded down.

    Raises
    ------
    SpecdescError
        Text that is not such a size.

    Examples
    --------
    >>> parse_size("3G"), parse_size("500M"), parse_size("2.5GB"), parse_size("1024")
    (3221225472, 524288000, 2684354560, 1024)
    >>> try:
    ...     parse_size("lots")
    ... except SpecdescError as e:
    ...     print(e)
    cannot read 'lots' as a size: give a number with K, M, G or T (e.g. 3G)
    """
    m = re.fullmatch(r"\s*([0-9]*\.?[0-9]+)\s*([kKmMgGtT]?)[iI]?[bB]?\s*", str(text))
    if not m:
        raise SpecdescError(f"cannot read {text!r} as a size: give a number with K, M, G or T (e.g. 3G)")
    return int(float(m.group(1)) * 1024 ** " KMGT".index(m.group(2).upper() or " "))


def parse_age(text: str) -> float:
    """``"30d"``, ``"12h"``, ``"90m"``, ``"45s"`` -> seconds.

    Parameters
    ----------
    text : str
        A number followed by one unit: ``s``, ``m`` (minutes), ``h``, ``d`` or ``w`` (lowercase).

    Returns
    -------
    float
        Seconds.

    Raises
    ------
    SpecdescError
        Text that is not such an age.

    Examples
    --------
    >>> parse_age("30d"), parse_age("12h"), parse_age("90m"), parse_age("2w")
    (2592000.0, 43200.0, 5400.0, 1209600.0)
    >>> try:
    ...     parse_age("30 days")
    ... except SpecdescError as e:
    ...     print(e)
    cannot read '30 days' as an age: give a number with s, m, h, d or w (e.g. 30d)
    """
    m = re.fullmatch(r"\s*([0-9]*\.?[0-9]+)\s*([smhdw])\s*", str(text))
    if not m:
        raise SpecdescError(f"cannot read {text!r} as an age: give a number with s, m, h, d or w (e.g. 30d)")
    return float(m.group(1)) * {"s": 1, "m": 60, "h": 3600, "d": 86400, "w": 604800}[m.group(2)]


#: the shared locks this process holds on unpacked archives (path -> open lock file), for its lifetime
_HELD: dict[str, object] = {}


def _lock_file(folder: Path) -> Path:
    """The lock file of an unpacked archive: beside it, hidden, so that it is no entry of its own."""
    return folder.parent / f".{folder.name}.lock"


def hold(folder: str | os.PathLike) -> None:
    """Mark the unpacked archive ``folder`` as in use by this process until it exits.

    A shared lock (``flock``) on a lock file beside the folder, which any number of readers hold at
    once and the operating system releases when the process ends, however it ends; :func:`prune`
    leaves a folder alone while anyone holds it. Where locks cannot be taken (no ``fcntl``, a file
    system without them) nothing is marked.

    Parameters
    ----------
    folder : str or path
        An unpacked archive (``<cache>/data/<name>``); it need not exist yet.

    Examples
    --------
    >>> import tempfile
    >>> root = Path(tempfile.mkdtemp())
    >>> (root / "data" / "toy").mkdir(parents=True)
    >>> hold(root / "data" / "toy")
    >>> [(e.dataset, _is_held(e)) for e in entries(root, kinds=("data",))]
    [('toy', True)]
    >>> import shutil; shutil.rmtree(root)  # the example's folder (the hold ends with the process)
    """
    folder = Path(folder)
    key = str(folder.resolve())
    if key in _HELD:
        return
    try:
        import fcntl

        fh = open(_lock_file(folder), "a+b")  # noqa: SIM115 (held open for the process's lifetime)
    except (ImportError, OSError):
        return
    try:
        fcntl.flock(fh.fileno(), fcntl.LOCK_SH)
    except OSError:
        fh.close()
        return
    _HELD[key] = fh


def _take(folder: Path):
    """An exclusive lock on ``folder``'s lock file if no one holds it (the open file, to close after the
    removal), else None; ``True`` where locks cannot be taken."""
    try:
        import fcntl

        fh = open(_lock_file(folder), "a+b")  # noqa: SIM115
    except (ImportError, OSError):
        return True
    try:
        fcntl.flock(fh.fileno(), fcntl.LOCK_EX | fcntl.LOCK_NB)
    except OSError:
        fh.close()
        return None
    return fh


def _is_held(entry: Entry) -> bool:
    """Whether a process holds the entry (an unpacked archive some run is reading, see :func:`hold`)."""
    if entry.kind != "data":
        return False
    if str(entry.path.resolve()) in _HELD:
        return True
    fh = _take(entry.path)
    if fh is None:
        return True
    if fh is not True:
        fh.close()
    return False


def prune(root=None, *, kinds=KINDS, dataset: str | None = None, older_than: float | None = None,
          max_size: int | None = None, dry_run: bool = False, in_use: list | None = None) -> list[Entry]:
    """Delete cache entries; returns those deleted (or that would be, with ``dry_run``).

    The candidates are the entries of ``kinds`` (and ``dataset``, a name or a prefix ending in ``*``,
    when given). With ``older_than`` (seconds), candidates not modified for that long go. With
    ``max_size`` (bytes), candidates go oldest first until the whole cache is at most that size. With
    neither, every candidate goes. An unpacked archive that a running process reads (:func:`hold`) is
    never a candidate: it is appended to ``in_use`` when that list is given.

    Parameters
    ----------
    root : str or path, optional
        The cache root; default ``$SPECDESC_CACHE`` (else ``~/.cache/specdesc``).
    kinds : iterable of str, default ("spectra", "features", "meshes", "tetmeshes", "data")
        The kinds whose entries are candidates.
    dataset : str, optional
        Only the entries of this dataset, or of the datasets starting with ``pattern`` for
        ``"pattern*"``.
    older_than : float, optional
        Seconds: only candidates last modified longer ago go.
    max_size : int, optional
        Bytes: candidates go, oldest first, until the whole cache (every kind) is at most this size.
    dry_run : bool, default False
        Delete nothing; return what would go.
    in_use : list, optional
        Gets the unpacked archives left alone because a process holds them.

    Returns
    -------
    list of Entry
        The entries deleted (or, with ``dry_run``, that would be).

    See Also
    --------
    parse_size, parse_age : ``max_size`` and ``older_than`` from text (``"3G"``, ``"30d"``).

    Examples
    --------
    >>> import tempfile
    >>> from specdesc.store import NpzStore
    >>> tmp = tempfile.TemporaryDirectory()
    >>> root = Path(tmp.name)
    >>> NpzStore(root / "spectra").write("ab12", {"dataset": "tosca"}, evals=np.zeros(10))
    >>> NpzStore(root / "spectra").write("ab13", {}, evals=np.zeros(10))
    >>> NpzStore(root / "features").write("cd34", {"dataset": "tosca+noise"}, x=np.zeros(3))
    >>> (root / "data" / "toy").mkdir(parents=True)
    >>> [e.dataset for e in prune(root, kinds=("spectra",), dry_run=True)], len(entries(root))
    (['tosca', '?'], 4)
    >>> [e.dataset for e in prune(root, dataset="tosca*")]
    ['tosca', 'tosca+noise']
    >>> [(e.kind, e.dataset) for e in entries(root)]
    [('spectra', '?'), ('data', 'toy')]
    >>> tmp.cleanup()
    """
    everything = entries(root)
    cand = [e for e in everything if e.kind in kinds and _matches(e.dataset, dataset)]
    held = [e for e in cand if _is_held(e)]
    if in_use is not None:
        in_use.extend(held)
    cand = [e for e in cand if e not in held]
    now = time.time()
    gone: list[Entry] = []
    if older_than is not None:
        gone = [e for e in cand if now - e.mtime > older_than]
    elif max_size is None:
        gone = list(cand)
    if max_size is not None:
        total = sum(e.size for e in everything) - sum(e.size for e in gone)
        chosen = {e.path for e in gone}
        for e in sorted(cand, key=lambda e: e.mtime):
            if total <= max_size:
                break
            if e.path not in chosen:
                gone.append(e)
                total -= e.size
    if not dry_run:
        for e in list(gone):
            if e.path.is_dir():
                lock = _take(e.path)  # held while the folder goes, so that no run starts reading it meanwhile
                if lock is None:  # a run started reading it since
                    gone.remove(e)
                    if in_use is not None:
                        in_use.append(e)
                    continue
                try:
                    shutil.rmtree(e.path, ignore_errors=True)
                finally:
                    if lock is not True:
                        lock.close()
            else:
                try:
                    e.path.unlink()
                except FileNotFoundError:
                    pass
    return gone


def _matches(name: str, pattern: str | None) -> bool:
    if pattern is None:
        return True
    return name.startswith(pattern[:-1]) if pattern.endswith("*") else name == pattern


def human(n: float) -> str:
    """A byte count for people: ``"512 B"``, ``"1.5 KB"``, ``"3.0 GB"`` (powers of 1024; GB at most).

    Parameters
    ----------
    n : float
        Bytes.

    Returns
    -------
    str
        Whole bytes below 1 KB, else one decimal in KB, MB or GB.

    Examples
    --------
    >>> human(512), human(1536), human(3 * 1024**3), human(5 * 1024**4)
    ('512 B', '1.5 KB', '3.0 GB', '5120.0 GB')
    """
    for unit in ("B", "KB", "MB", "GB"):
        if abs(n) < 1024 or unit == "GB":
            return f"{n:.0f} {unit}" if unit == "B" else f"{n:.1f} {unit}"
        n /= 1024
    return f"{n:.1f} GB"


def check_free_space(root: str | os.PathLike, need: int, what: str) -> None:
    """Raise before any work when the disk holding ``root`` has less than ``need`` bytes free (plus 5%).

    ``root`` need not exist yet: the disk is that of its nearest existing parent. When the free space
    cannot be read, nothing is checked.

    Parameters
    ----------
    root : str or path
        The cache folder.
    need : int
        Bytes the work will write there (:func:`estimate_bytes`).
    what : str
        The work, for the message (``"describing 76 shapes of tosca"``).

    Raises
    ------
    SpecdescError
        ``1.05 * need`` is more than the free space; the message says how to point the cache elsewhere,
        prune it or turn caching off.

    Examples
    --------
    >>> import tempfile
    >>> tmp = tempfile.TemporaryDirectory()
    >>> check_free_space(tmp.name, 1024, "a small run")  # room enough: nothing happens
    >>> try:
    ...     check_free_space(Path(tmp.name) / "not-yet", 10**18, "describing 76 shapes of tosca")
    ... except SpecdescError as e:
    ...     print(str(e).split(", but")[0])
    describing 76 shapes of tosca would add about 931322574.6 GB to the cache at .../not-yet
    >>> tmp.cleanup()
    """
    p = Path(root)
    while not p.exists() and p != p.parent:
        p = p.parent
    try:
        free = shutil.disk_usage(p).free
    except OSError:
        return
    if need * 1.05 > free:
        raise SpecdescError(
            f"{what} would add about {human(need)} to the cache at {root}, but only {human(free)} is free there: "
            f"point the cache at a larger disk (SPECDESC_CACHE, Hydra: paths.cache=...), free space with "
            f"`specdesc cache prune`, or turn caching off (Hydra: compute.cache=false)")


#: bytes an entry costs beyond its arrays (zip headers, metadata, the file system's block)
ENTRY_OVERHEAD = 4096
#: bytes per vertex of a kept triangle mesh (float64 coordinates, int64 faces with offsets, about 2 faces a vertex)
MESH_BYTES_PER_VERTEX = 88


def vertex_count_estimate(path: str | os.PathLike) -> int:
    """A shape file's vertex count read from its header (OFF, PLY), else a bound from its size (text
    formats hold at least about 30 bytes a vertex).

    Only the file's first 4 KB are read.

    Parameters
    ----------
    path : str or path
        A shape file.

    Returns
    -------
    int
        The header's vertex count, else the file's size over 30; 0 for a file that cannot be read.

    Examples
    --------
    >>> import tempfile
    >>> from specdesc import write_mesh
    >>> from specdesc.mesh.shapes import icosphere
    >>> tmp = tempfile.TemporaryDirectory()
    >>> paths = [write_mesh(icosphere(1), Path(tmp.name) / f"ball{ext}") for ext in (".off", ".ply", ".obj")]
    >>> [vertex_count_estimate(p) for p in paths]  # 42 vertices; OBJ has no count: a bound from its size
    [42, 42, 93]
    >>> vertex_count_estimate(Path(tmp.name) / "missing.off")
    0
    >>> tmp.cleanup()
    """
    p = Path(path)
    try:
        with open(p, "rb") as fh:
            head = fh.read(4096)
        size = p.stat().st_size
    except OSError:
        return 0
    text = head.decode("latin-1", "replace")
    if text.startswith("ply"):
        m = re.search(r"element\s+vertex\s+(\d+)", text)
        if m:
            return int(m.group(1))
    tokens = [t for line in text.splitlines() for t in line.split("#", 1)[0].split()]
    if len(tokens) > 1 and tokens[0].upper().endswith("OFF") and tokens[1].isdigit():
        return int(tokens[1])
    return size // 30


def estimate_bytes(dataset, descriptors, *, records=None, keep_vectors: bool | None = None,
                   features: bool = True) -> int:
    """About how many bytes computing ``descriptors`` (name -> Descriptor, or Descriptors) on ``dataset``
    adds to the caches, from its files' vertex counts: spectra (eigenvalues, mass, and eigenvectors when
    kept), features, and kept transformed meshes. An upper bound for a cold run; generated shapes count 0.

    Descriptors reading one operator with the same parameters count once (one solve), sized for the
    most eigenpairs any of them needs; a transformed dataset's shapes count with the vertex bound its
    transformation registered (``size``), if any.

    Parameters
    ----------
    dataset : Dataset
        Its records' files are looked at (:func:`vertex_count_estimate`), not read.
    descriptors : dict of str to Descriptor, or iterable of Descriptor
        Built descriptors (not names).
    records : list of ShapeRecord, optional
        Only these records (default: all of the dataset's).
    keep_vectors : bool, optional
        Whether the spectrum cache keeps eigenvectors; default: yes unless the dataset is
        ``transformed``.
    features : bool, default True
        Count the feature cache's entries too.

    Returns
    -------
    int
        Bytes.

    Examples
    --------
    >>> import tempfile
    >>> from specdesc import build_descriptor, write_mesh
    >>> from specdesc.datasets import FolderDataset, Synthetic
    >>> from specdesc.mesh.shapes import icosphere
    >>> tmp = tempfile.TemporaryDirectory()
    >>> (Path(tmp.name) / "ball").mkdir()
    >>> _ = write_mesh(icosphere(3), Path(tmp.name) / "ball" / "a.off")  # 642 vertices
    >>> ds = FolderDataset(tmp.name)
    >>> dna, hks = build_descriptor("shapedna"), build_descriptor("hks")
    >>> estimate_bytes(ds, [dna]), estimate_bytes(ds, [dna, hks]), estimate_bytes(ds, [dna, hks], keep_vectors=False)
    (18728, 99864, 17688)
    >>> estimate_bytes(Synthetic(n_classes=2, per_class=3), [dna])  # generated: nothing is estimated
    0
    >>> tmp.cleanup()
    """
    from .spectrum.request import SpectrumRequest

    ds = list(descriptors.values()) if isinstance(descriptors, dict) else list(descriptors)
    keep = not getattr(dataset, "transformed", False) if keep_vectors is None else bool(keep_vectors)
    groups: dict = {}
    for d in ds:
        r = d.request()
        if isinstance(r, SpectrumRequest):
            k, v = groups.get(r.spec, (0, 0))
            groups[r.spec] = (max(k, r.n_nonzero), max(v, r.n_vectors))
    kept_meshes = getattr(dataset, "store", None) is not None
    size = None
    if getattr(dataset, "perturbation", None):  # a transformed shape's own vertex count, where its plugin bounds it
        from .perturbations.base import PERTURBATIONS

        size = PERTURBATIONS.meta(dataset.perturbation).get("size")
        params = dict(getattr(dataset, "params", {}) or {})
    total = 0
    for rec in dataset.records() if records is None else records:
        if rec.path is None:
            continue
        n = vertex_count_estimate(rec.path)
        if size is not None:
            n = min(n, int(size(params, n)))
        for k, v in groups.values():
            total += 8 * (k + n * (1 + (v + 1) * keep)) + ENTRY_OVERHEAD
        if features:
            total += len(ds) * ENTRY_OVERHEAD
        if kept_meshes:
            total += MESH_BYTES_PER_VERTEX * n + ENTRY_OVERHEAD
    return total
