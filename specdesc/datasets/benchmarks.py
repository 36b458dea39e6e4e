"""The paper's benchmarks: TOSCA high-resolution, SHREC'07 watertight, McGill articulated."""

from __future__ import annotations

import os
from pathlib import Path

from ..errors import SpecdescError
from .archive import benchmark_dir
from .base import register_dataset
from .folder import FolderDataset


def _locate(archive_name: str, root) -> Path:
    """``root`` itself when it is the unpacked benchmark (has labels.csv), else look in ``root`` or
    ``$SPECDESC_DATA`` for the folder or its archive."""
    if root is not None and (Path(root).expanduser() / "labels.csv").is_file():
        return Path(root).expanduser()
    return benchmark_dir(archive_name, root)


@register_dataset("tosca")
class TOSCA(FolderDataset):
    """TOSCA high-resolution (Bronstein, Bronstein, Kimmel 2008): 8 classes of non-rigid poses.

    The paper's set is the 76 non-gorilla meshes (cat 11, centaur 6, david 7, dog 9, horse 8,
    michael 20, victoria 12, wolf 3); the gorillas contain isolated points. ``include_gorilla``
    keeps them where a copy has them.

    Parameters
    ----------
    root : path, optional
        The unpacked folder, or a folder holding ``tosca_hires.tar.xz``; default ``$SPECDESC_DATA``.
    include_gorilla : bool, default False
    """

    description = "TOSCA high-resolution, 76 meshes in 8 classes (gorillas excluded as in the paper)"
    archive = "tosca_hires"

    def __init__(self, root: str | os.PathLike | None = None, include_gorilla: bool = False):
        super().__init__(_locate(self.archive, root))
        if not include_gorilla:
            self._records = [r for r in self._records if r.label != "gorilla"]


@register_dataset("shrec07")
class SHREC07(FolderDataset):
    """SHREC'07 watertight track (Giorgi, Biasotti, Paraboschi 2007): 400 meshes, 20 classes of 20.

    Parameters
    ----------
    root : path, optional
        The unpacked folder, or a folder holding ``shrec07_watertight.tar.xz``; default
        ``$SPECDESC_DATA``.
    """

    description = "SHREC'07 watertight, 400 meshes in 20 classes"
    archive = "shrec07_watertight"

    def __init__(self, root: str | os.PathLike | None = None):
        super().__init__(_locate(self.archive, root))


MCGILL_HELP = (
    "the McGill 3D Shape Benchmark (articulated set, 255 meshes in 10 classes) is not bundled; "
    "download it from the McGill Shape Analysis Group (www.cim.mcgill.ca/~shape/benchMark/), unpack "
    "it so that each class folder holds its '<class>Ply' folder of .ply files, and set "
    "dataset.root=/path/to/that/folder (or pass root= in Python)"
)


@register_dataset("mcgill")
class McGill(FolderDataset):
    """McGill articulated benchmark (Siddiqi et al. 2008): 255 meshes in 10 classes.

    Read in its published layout: ``root/<class>/<class>Ply/*.ply`` (e.g. ``ants/antsPly/b1.ply``);
    the label is the class folder's name. Other files (the ``*Im`` image folders, ``.off``
    copies) are ignored.

    Parameters
    ----------
    root : path
        The folder holding the class folders. Required: the data are not on this machine.
    """

    description = "McGill articulated shapes, 255 meshes in 10 classes (needs dataset.root)"

    def __init__(self, root: str | os.PathLike | None = None):
        if root is None:
            raise SpecdescError("dataset 'mcgill' needs a root: " + MCGILL_HELP)
        r = Path(root).expanduser()
        if not r.is_dir():
            raise SpecdescError("McGill root not found: " + MCGILL_HELP, str(r))
        if not any(r.glob("*/*Ply/*.ply")):
            raise SpecdescError("no '<class>/<class>Ply/*.ply' files under this root: " + MCGILL_HELP, str(r))
        super().__init__(r, labels="__no_labels_file__", extensions=(".ply",))
        self._records = [x for x in self._records if Path(x.path).parent.name.lower().endswith("ply")]
