"""Any folder of meshes or point clouds, labelled by ``labels.csv`` (file,class) or by one subfolder
per class."""

from __future__ import annotations

import csv
import logging
import os
from collections import Counter
from pathlib import Path, PurePosixPath

from ..errors import SpecdescError
from ..mesh.io import SUPPORTED

#: files read as shapes in the subfolder layout: the mesh formats, and the point-cloud formats
#: but ``.txt`` (a folder's notes are .txt too; list .txt files in labels.csv, or in extensions)
EXTENSIONS = SUPPORTED + (".xyz", ".pts")
from .base import Dataset, ShapeRecord, register_dataset

log = logging.getLogger(__name__)


def read_labels_csv(path: Path) -> list[tuple[int, str, str]]:
    """(line, file, class) rows of a labels CSV with header ``file,class``.

    A UTF-8 byte-order mark (as Excel's "CSV UTF-8" writes) is skipped. ``file`` is normalized as a
    relative POSIX path (``./a/b.off`` and ``a//b.off`` are ``a/b.off``), so that one file cannot
    be listed twice under two spellings; a file listed twice is an error naming both lines.
    """
    with open(path, newline="", encoding="utf-8-sig") as fh:
        rows = list(csv.reader(fh))
    if not rows or [c.strip().lower() for c in rows[0][:2]] != ["file", "class"]:
        got = ",".join(rows[0])[:60] if rows else "an empty file"
        raise SpecdescError(f"labels CSV must start with the header 'file,class', got {got!r}", str(path))
    out, first = [], {}
    for i, row in enumerate(rows[1:], start=2):
        if not row or not "".join(row).strip():
            continue
        if len(row) < 2 or not row[0].strip() or not row[1].strip():
            raise SpecdescError(f"line {i}: expected 'file,class', got {','.join(row)!r}", str(path))
        f = PurePosixPath(os.path.normpath(row[0].strip().replace("\\", "/"))).as_posix()
        if f.startswith("../") or f == ".." or PurePosixPath(f).is_absolute():
            raise SpecdescError(f"line {i}: {row[0].strip()!r} is not inside the dataset folder", str(path))
        if f in first:
            j, c = first[f]
            same = "the same class" if c == row[1].strip() else f"classes {c!r} and {row[1].strip()!r}"
            raise SpecdescError(f"{f} is listed twice, on lines {j} and {i} ({same})", str(path))
        first[f] = (i, row[1].strip())
        out.append((i, f, row[1].strip()))
    return out


def hidden(rel: Path) -> bool:
    """Whether a path relative to the dataset root is hidden or inside a hidden folder
    (``.ipynb_checkpoints/``, ``.git/``, ``.DS_Store``)."""
    return any(part.startswith(".") for part in rel.parts)


@register_dataset("folder")
class FolderDataset(Dataset):
    """Meshes or point clouds in a directory (a file without faces is read as a point cloud).

    Labels come from ``labels.csv`` in ``root`` when it exists (paths relative to ``root``), else
    from the name of each file's parent folder (one subfolder per class, searched recursively;
    hidden files and folders, such as ``.ipynb_checkpoints``, are skipped).

    A record is named by its file's path relative to ``root``, suffix included (``cat0.off``,
    ``ant/1.off``), so that ``a.off`` and ``a.ply`` in one folder are two shapes.

    Parameters
    ----------
    root : path
        The folder (``~`` is expanded). Required; None is refused.
    labels : str, default "labels.csv"
        The labels file's name, relative to ``root``. Its rows ``file,class`` are read in order; shape
        files it does not list are not read (a warning names them).
    extensions : tuple of str, default (".off", ".ply", ".obj", ".stl", ".xyz", ".pts")
        Files read as shapes in the subfolder layout (the others are counted in the log); in the
        ``labels.csv`` layout, the files whose absence from it is warned about. Case-insensitive.
    classes : str or list of str, optional
        Keep only these classes (see :meth:`Dataset.keep_classes`).

    Raises
    ------
    SpecdescError
        No ``root``, or not a folder; a malformed labels file (no ``file,class`` header, a short row, a
        file outside ``root`` or listed twice); without a labels file, a shape file directly in
        ``root``; no shapes at all; an unknown class.

    Examples
    --------
    One subfolder per class:

    >>> import tempfile
    >>> from specdesc import write_mesh
    >>> from specdesc.mesh.shapes import icosphere, torus
    >>> tmp = tempfile.TemporaryDirectory()
    >>> root = Path(tmp.name)
    >>> for f, mesh in [("ball/a.off", icosphere(1)), ("ball/b.off", icosphere(2)), ("ring/a.off", torus(12, 6))]:
    ...     (root / f).parent.mkdir(exist_ok=True)
    ...     _ = write_mesh(mesh, root / f)
    >>> ds = FolderDataset(root)
    >>> ds
    FolderDataset(3 shapes, 2 classes)
    >>> [(r.name, r.label) for r in ds]
    [('ball/a.off', 'ball'), ('ball/b.off', 'ball'), ('ring/a.off', 'ring')]
    >>> ds.load(ds.records()[2]).n_verts
    72

    A ``labels.csv`` takes precedence (here it leaves ``ball/b.off`` out, with a warning):

    >>> _ = (root / "labels.csv").write_text("file,class\\nball/a.off,sphere\\nring/a.off,torus\\n")
    >>> [(r.name, r.label) for r in FolderDataset(root)]
    [('ball/a.off', 'sphere'), ('ring/a.off', 'torus')]
    >>> tmp.cleanup()
    """

    description = "any directory of meshes or point clouds with labels.csv (file,class) or one subfolder per class"

    def __init__(self, root: str | os.PathLike | None = None, labels: str = "labels.csv", extensions=EXTENSIONS,
                 classes: str | list[str] | None = None):
        super().__init__()
        if root is None:
            raise SpecdescError("dataset 'folder' needs a root: the folder of meshes "
                                "(dataset.params.root=/path in Hydra, root= in Python)")
        self.root = Path(root).expanduser()
        if not self.root.is_dir():
            raise SpecdescError("dataset folder not found", str(self.root))
        exts = tuple(e.lower() for e in extensions)
        lab = self.root / labels
        if lab.is_file():
            for _, f, c in read_labels_csv(lab):
                self._records.append(ShapeRecord(f, c, str(self.root / f)))
            listed = {Path(r.name).as_posix() for r in self._records}
            unlisted = sorted(p.relative_to(self.root).as_posix() for p in self.root.rglob("*")
                              if p.is_file() and p.suffix.lower() in exts and not hidden(p.relative_to(self.root))
                              and p.relative_to(self.root).as_posix() not in listed)
            if unlisted:
                log.warning("%s: %d shape files are not in %s and are not read: %s", self.root, len(unlisted), labels,
                            ", ".join(unlisted[:10]) + (", ..." if len(unlisted) > 10 else ""))
        else:
            every = [p for p in self.root.rglob("*") if p.is_file() and not hidden(p.relative_to(self.root))]
            files = sorted(p for p in every if p.suffix.lower() in exts)
            skipped = Counter(p.suffix.lower() or p.name for p in every if p.suffix.lower() not in exts)
            if skipped:
                log.info("%s: %d files are not read as shapes (%s)", self.root, sum(skipped.values()),
                         ", ".join(f"{k}: {v}" for k, v in sorted(skipped.items())))
            for p in files:
                if p.parent == self.root:
                    raise SpecdescError(f"{p.name} is not in a class subfolder and there is no {labels}", str(self.root))
                self._records.append(ShapeRecord(p.relative_to(self.root).as_posix(), self.class_of(p), str(p)))
        if not self._records:
            raise SpecdescError(f"no shapes ({', '.join(exts)}) found", str(self.root))
        self.keep_classes(classes)

    def class_of(self, path: Path) -> str:
        """The class of a mesh file in the subfolder layout: its top-level folder under root.

        Subclasses with another layout override it.

        Parameters
        ----------
        path : Path
            A file under ``root``.

        Returns
        -------
        str
            The name of the first folder of ``path`` relative to ``root``.

        Raises
        ------
        ValueError
            ``path`` is not under ``root``.

        Examples
        --------
        >>> import tempfile
        >>> from specdesc import write_mesh
        >>> from specdesc.mesh.shapes import icosphere
        >>> tmp = tempfile.TemporaryDirectory()
        >>> (Path(tmp.name) / "ball").mkdir()
        >>> _ = write_mesh(icosphere(1), Path(tmp.name) / "ball" / "a.off")
        >>> ds = FolderDataset(tmp.name)
        >>> ds.class_of(ds.root / "ant" / "set2" / "7.off")
        'ant'
        >>> tmp.cleanup()
        """
        return path.relative_to(self.root).parts[0]
