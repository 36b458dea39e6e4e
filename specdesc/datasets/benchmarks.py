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
        Keep the ``gorilla`` class, where the copy has it.
    classes : str or list of str, optional
        Keep only these classes.

    Raises
    ------
    SpecdescError
        No data directory, or neither the folder nor its archive in it (see
        :func:`~specdesc.datasets.benchmark_dir`); a malformed ``labels.csv``; an unknown class.

    References
    ----------
    .. [1] A. M. Bronstein, M. M. Bronstein, R. Kimmel, "Numerical Geometry of Non-Rigid Shapes",
       Springer, 2008.

    Examples
    --------
    A stand-in for the unpacked benchmark (its meshes and ``labels.csv``); ``TOSCA()`` reads the real
    one from ``$SPECDESC_DATA``:

    >>> import tempfile
    >>> from specdesc import write_mesh
    >>> from specdesc.mesh.shapes import icosphere
    >>> tmp = tempfile.TemporaryDirectory()
    >>> root, rows = Path(tmp.name), ["file,class"]
    >>> for f, c in [("cat0.off", "cat"), ("cat1.off", "cat"), ("wolf0.off", "wolf"), ("gorilla1.off", "gorilla")]:
    ...     _ = write_mesh(icosphere(0), root / f)
    ...     rows.append(f"{f},{c}")
    >>> _ = (root / "labels.csv").write_text("\\n".join(rows) + "\\n")
    >>> TOSCA(root)
    TOSCA(3 shapes, 2 classes)
    >>> TOSCA(root, include_gorilla=True).classes
    ['cat', 'wolf', 'gorilla']
    >>> [r.name for r in TOSCA(root, classes="wolf")]
    ['wolf0.off']
    >>> tmp.cleanup()
    """

    description = "TOSCA high-resolution, 76 meshes in 8 classes (gorillas excluded as in the paper)"
    label = "TOSCA"
    reference = "Bronstein, Bronstein, Kimmel 2008"
    kind = "mesh"
    archive = "tosca_hires"

    def __init__(self, root: str | os.PathLike | None = None, include_gorilla: bool = False,
                 classes: str | list[str] | None = None):
        super().__init__(_locate(self.archive, root))
        if not include_gorilla:
            self._records = [r for r in self._records if r.label != "gorilla"]
        self.keep_classes(classes)


@register_dataset("shrec07")
class SHREC07(FolderDataset):
    """SHREC'07 watertight track (Giorgi, Biasotti, Paraboschi 2007): 400 meshes, 20 classes of 20.

    Parameters
    ----------
    root : path, optional
        The unpacked folder, or a folder holding ``shrec07_watertight.tar.xz``; default
        ``$SPECDESC_DATA``.
    classes : str or list of str, optional
        Keep only these classes.

    Raises
    ------
    SpecdescError
        No data directory, or neither the folder nor its archive in it (see
        :func:`~specdesc.datasets.benchmark_dir`); a malformed ``labels.csv``; an unknown class.

    References
    ----------
    .. [1] D. Giorgi, S. Biasotti, L. Paraboschi, "SHape REtrieval Contest 2007: Watertight Models
       Track", SHREC 2007.

    Examples
    --------
    A stand-in for the unpacked benchmark (meshes and ``labels.csv``); ``SHREC07()`` reads the real one
    from ``$SPECDESC_DATA``:

    >>> import tempfile
    >>> from specdesc import write_mesh
    >>> from specdesc.mesh.shapes import icosphere
    >>> tmp = tempfile.TemporaryDirectory()
    >>> root = Path(tmp.name)
    >>> for f in ("1.off", "2.off", "21.off"):
    ...     _ = write_mesh(icosphere(0), root / f)
    >>> _ = (root / "labels.csv").write_text("file,class\\n1.off,human\\n2.off,human\\n21.off,cup\\n")
    >>> SHREC07(root)
    SHREC07(3 shapes, 2 classes)
    >>> SHREC07(root, classes=["cup"]).records()[0].name
    '21.off'
    >>> tmp.cleanup()
    """

    description = ("SHREC'07 watertight, 400 meshes in 20 classes (half of them rigid objects: cups, chairs, "
                   "tables, ...)")
    label = "SHREC'07"
    reference = "Giorgi, Biasotti, Paraboschi 2007"
    kind = "mesh"
    archive = "shrec07_watertight"

    def __init__(self, root: str | os.PathLike | None = None, classes: str | list[str] | None = None):
        super().__init__(_locate(self.archive, root), classes=classes)


#: SHREC'07's classes that are McGill's articulated ones, with McGill's names
MCGILL_CLASSES = {"ant": "ants", "glasses": "spectacles", "hand": "hands", "human": "humans", "octopus": "octopuses",
                  "plier": "pliers", "teddy": "teddy bears"}
#: McGill's articulated classes that SHREC'07 does not have
MCGILL_MISSING = ("crabs", "snakes", "spiders")


@register_dataset("shrec07_mcgill")
class SHREC07McGill(SHREC07):
    """SHREC'07 restricted to the seven classes it shares with McGill's articulated set: a McGill stand-in.

    McGill's articulated set (Siddiqi et al. 2008: 255 meshes, 10 classes) is not obtainable
    here. Seven of its classes are SHREC'07 classes: ant, glasses (McGill's spectacles), hand,
    human, octopus, plier and teddy (McGill: ants, spectacles, hands, humans, octopuses, pliers,
    teddy bears), 20 meshes each, 140 in all. McGill's crabs, snakes and spiders have no
    counterpart and are missing; the meshes are SHREC'07's (watertight, other poses and
    resolutions), not McGill's, so numbers on it are comparable to the paper's McGill values only
    as a stand-in.

    Parameters
    ----------
    root : path, optional
        As for ``shrec07``.
    classes : str or list of str, optional
        A further restriction, among the seven.

    Raises
    ------
    SpecdescError
        As for :class:`SHREC07`; also a copy that lacks one of the seven classes, or a class of
        ``classes`` that is not among them.

    References
    ----------
    .. [1] D. Giorgi, S. Biasotti, L. Paraboschi, "SHape REtrieval Contest 2007: Watertight Models
       Track", SHREC 2007.
    .. [2] K. Siddiqi, J. Zhang, D. Macrini, A. Shokoufandeh, S. Bouix, S. Dickinson, "Retrieving
       articulated 3-D models using medial surfaces", Machine Vision and Applications 19(4), 2008.

    Examples
    --------
    A stand-in for SHREC'07 with one mesh of each of the seven classes and a chair:

    >>> import tempfile
    >>> from specdesc import write_mesh
    >>> from specdesc.mesh.shapes import icosphere
    >>> tmp = tempfile.TemporaryDirectory()
    >>> root, rows = Path(tmp.name), ["file,class"]
    >>> for i, c in enumerate(list(MCGILL_CLASSES) + ["chair"]):
    ...     _ = write_mesh(icosphere(0), root / f"{i + 1}.off")
    ...     rows.append(f"{i + 1}.off,{c}")
    >>> _ = (root / "labels.csv").write_text("\\n".join(rows) + "\\n")
    >>> ds = SHREC07McGill(root)
    >>> ds
    SHREC07McGill(7 shapes, 7 classes)
    >>> ", ".join(f"{c} ({MCGILL_CLASSES[c]})" for c in ds.classes)
    'ant (ants), glasses (spectacles), hand (hands), human (humans), octopus (octopuses), plier (pliers),
    teddy (teddy bears)'
    >>> SHREC07McGill(root, classes="hand")
    SHREC07McGill(1 shapes, 1 classes)
    >>> tmp.cleanup()
    """

    description = ("SHREC'07's 7 McGill articulated classes, 140 meshes (ant, glasses = McGill's spectacles, hand, "
                   "human, octopus, plier, teddy); McGill's crabs, snakes and spiders are missing")

    def __init__(self, root: str | os.PathLike | None = None, classes: str | list[str] | None = None):
        super().__init__(root, classes=list(MCGILL_CLASSES))
        self.keep_classes(classes)


MCGILL_HELP = (
    "the McGill 3D Shape Benchmark (articulated set, 255 meshes in 10 classes) is not bundled; "
    "download it from the McGill Shape Analysis Group (www.cim.mcgill.ca/~shape/benchMark/), unpack "
    "it so that each class folder holds its '<class>Ply' folder of .ply files, and set "
    "dataset.params.root=/path/to/that/folder (or pass root= in Python)"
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
    classes : str or list of str, optional
        Keep only these classes.

    Raises
    ------
    SpecdescError
        No ``root``, a ``root`` that is not a folder or holds no ``<class>/<class>Ply/*.ply`` file (the
        message says where to get the data and how to lay it out), a ``.ply`` file directly in ``root``,
        or an unknown class.

    References
    ----------
    .. [1] K. Siddiqi, J. Zhang, D. Macrini, A. Shokoufandeh, S. Bouix, S. Dickinson, "Retrieving
       articulated 3-D models using medial surfaces", Machine Vision and Applications 19(4), 2008.

    Examples
    --------
    A stand-in for the published layout, with an image folder and an ``.off`` copy that are not read:

    >>> import tempfile
    >>> from specdesc import write_mesh
    >>> from specdesc.mesh.shapes import icosphere
    >>> tmp = tempfile.TemporaryDirectory()
    >>> root = Path(tmp.name)
    >>> for f in ("ants/antsPly/b1.ply", "ants/antsPly/b2.ply", "hands/handsPly/h1.ply", "hands/h1.off",
    ...           "ants/antsIm/b1.ply"):
    ...     (root / f).parent.mkdir(parents=True, exist_ok=True)
    ...     _ = write_mesh(icosphere(0), root / f)
    >>> ds = McGill(root)
    >>> [(r.name, r.label) for r in ds]
    [('ants/antsPly/b1.ply', 'ants'), ('ants/antsPly/b2.ply', 'ants'), ('hands/handsPly/h1.ply', 'hands')]
    >>> tmp.cleanup()
    >>> try:
    ...     McGill()
    ... except SpecdescError as e:
    ...     print(e)
    dataset 'mcgill' needs a root: the McGill 3D Shape Benchmark ... (or pass root= in Python)
    """

    description = "McGill articulated shapes, 255 meshes in 10 classes (needs dataset.params.root)"
    label = "McGill"
    reference = "Siddiqi, Zhang, Macrini, Shokoufandeh, Bouix, Dickinson 2008"
    kind = "mesh"

    def __init__(self, root: str | os.PathLike | None = None, classes: str | list[str] | None = None):
        if root is None:
            raise SpecdescError("dataset 'mcgill' needs a root: " + MCGILL_HELP)
        r = Path(root).expanduser()
        if not r.is_dir():
            raise SpecdescError("McGill root not found: " + MCGILL_HELP, str(r))
        if not any(r.glob("*/*Ply/*.ply")):
            raise SpecdescError("no '<class>/<class>Ply/*.ply' files under this root: " + MCGILL_HELP, str(r))
        super().__init__(r, labels="__no_labels_file__", extensions=(".ply",))
        self._records = [x for x in self._records if Path(x.path).parent.name.lower().endswith("ply")]
        self.keep_classes(classes)
