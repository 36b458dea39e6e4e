"""Any folder of meshes or point clouds, labelled by ``labels.csv`` (file,class) or by one subfolder
per class."""

from __future__ import annotations

import csv
import logging
import os
from collections import Counter
from pathlib import Path

from ..errors import SpecdescError
from ..mesh.io import SUPPORTED

#: files read as shapes in the subfolder layout: the mesh formats, and the point-cloud formats
#: but ``.txt`` (a folder's notes are .txt too; list .txt files in labels.csv, or in extensions)
EXTENSIONS = SUPPORTED + (".xyz", ".pts")
from .base import Dataset, ShapeRecord, register_dataset

log = logging.getLogger(__name__)


def read_labels_csv(path: Path) -> list[tuple[str, str]]:
    """(file, class) rows of a labels CSV with header ``file,class``."""
    with open(path, newline="") as fh:
        rows = list(csv.reader(fh))
    if not rows or [c.strip().lower() for c in rows[0][:2]] != ["file", "class"]:
        raise SpecdescError("labels CSV must start with the header 'file,class'", str(path))
    out = []
    for i, row in enumerate(rows[1:], start=2):
        if not row or not "".join(row).strip():
            continue
        if len(row) < 2 or not row[0].strip() or not row[1].strip():
            raise SpecdescError(f"line {i}: expected 'file,class', got {','.join(row)!r}", str(path))
        out.append((row[0].strip(), row[1].strip()))
    return out


@register_dataset("folder")
class FolderDataset(Dataset):
    """Meshes or point clouds in a directory (a file without faces is read as a point cloud).

    Labels come from ``labels.csv`` in ``root`` when it exists (paths relative to ``root``), else
    from the name of each file's parent folder (one subfolder per class, searched recursively).

    Parameters
    ----------
    root : path
    labels : str, default "labels.csv"
    extensions : tuple of str, default (".off", ".ply", ".obj", ".stl", ".xyz", ".pts")
        Files read as shapes in the subfolder layout (the others are counted in the log).
    classes : list of str, optional
        Keep only these classes (see :meth:`Dataset.keep_classes`).
    """

    description = "any directory of meshes or point clouds with labels.csv (file,class) or one subfolder per class"

    def __init__(self, root: str | os.PathLike | None = None, labels: str = "labels.csv", extensions=EXTENSIONS,
                 classes: list[str] | None = None):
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
            for f, c in read_labels_csv(lab):
                p = self.root / f
                self._records.append(ShapeRecord(Path(f).stem if "/" not in f else f.rsplit(".", 1)[0], c, str(p)))
        else:
            every = [p for p in self.root.rglob("*") if p.is_file() and not p.name.startswith(".")]
            files = sorted(p for p in every if p.suffix.lower() in exts)
            skipped = Counter(p.suffix.lower() or p.name for p in every if p.suffix.lower() not in exts)
            if skipped:
                log.info("%s: %d files are not read as shapes (%s)", self.root, sum(skipped.values()),
                         ", ".join(f"{k}: {v}" for k, v in sorted(skipped.items())))
            for p in files:
                if p.parent == self.root:
                    raise SpecdescError(f"{p.name} is not in a class subfolder and there is no {labels}", str(self.root))
                self._records.append(ShapeRecord(str(p.relative_to(self.root).with_suffix("")), self.class_of(p), str(p)))
        if not self._records:
            raise SpecdescError(f"no shapes ({', '.join(exts)}) found", str(self.root))
        self.keep_classes(classes)

    def class_of(self, path: Path) -> str:
        """The class of a mesh file in the subfolder layout: its top-level folder under root."""
        return path.relative_to(self.root).parts[0]
