"""Reading and writing shapes: meshes keeping polygon faces (OFF, OBJ and STL by own readers, PLY
by plyfile) and point clouds (the same formats without faces, and XYZ / PTS / TXT columns).

plyfile reads PLY (ASCII and binary) robustly with its face lists. meshio was tried and left: its
OFF reader accepts triangles only, its PLY reader loops forever on a header cut short, and its OBJ
reader rejects files with fewer texture coordinates than vertices. OFF is the format of TOSCA and SHREC'07,
so the small OFF reader here keeps quads and mixed polygons, ignores per-vertex and per-face
colours and comments, and says which line is at fault. STL (binary or ASCII) is a triangle soup,
every facet with its own corners: cleaning welds it.

The format is read off the file's first bytes where they say it (``ply``, ``OFF`` and its
variants), else off the suffix; a UTF-8 byte-order mark is skipped, and bytes that are not UTF-8
in a comment do not make a text file "binary". A gzip-compressed file (``cat0.off.gz``, or any
file starting with gzip's magic bytes) is read as the file it holds, its format sniffed the same way
(its suffix is the name's without ``.gz``).

:func:`read_mesh` always returns a :class:`Mesh` and refuses a file without faces;
:func:`read_shape` returns a :class:`PointCloud` for one.
"""

from __future__ import annotations

import gzip
import io
import os
import re
import warnings
import zlib
from pathlib import Path

import numpy as np

from ..errors import SpecdescError
from .core import Mesh
from .pointcloud import PointCloud

SUPPORTED = (".off", ".ply", ".obj", ".stl")
#: formats that only hold points: whitespace (or comma) separated columns x y z [nx ny nz]
POINT_FORMATS = (".xyz", ".pts", ".txt")
#: every format :func:`read_shape` reads
SHAPE_FORMATS = SUPPORTED + POINT_FORMATS
WRITABLE = (".off", ".ply", ".obj")
WRITABLE_POINTS = (".xyz", ".ply", ".off")

PathLike = str | os.PathLike

NO_FACES_HINT = "(a point cloud? specdesc.read_shape reads it as one)"


def read_mesh(path: PathLike) -> Mesh:
    """Read a mesh from an OFF, PLY, OBJ or STL file, keeping polygon faces.

    Parameters
    ----------
    path : str or PathLike
        The file; its first bytes pick the format where they name it (PLY, OFF), else its suffix.

    Returns
    -------
    Mesh
        With ``name`` set to the path.

    Raises
    ------
    SpecdescError
        The file is missing, of an unknown format, malformed (truncated, non-numeric, a face index
        out of range), has NaN/inf coordinates or no faces (the message then says that
        :func:`read_shape` reads it as a point cloud). The message names the file.

    See Also
    --------
    read_shape : The same formats, and a point cloud for a file without faces.

    Examples
    --------
    >>> import tempfile
    >>> from pathlib import Path
    >>> from specdesc import SpecdescError, read_mesh
    >>> with tempfile.TemporaryDirectory() as folder:
    ...     path = Path(folder) / "quad.off"
    ...     _ = path.write_text("OFF\\n4 1 0\\n0 0 0\\n1 0 0\\n1 1 0\\n0 1 0\\n4 0 1 2 3\\n")
    ...     mesh = read_mesh(path)
    ...     try:
    ...         read_mesh(Path(folder) / "missing.off")
    ...     except SpecdescError as e:
    ...         print(e.fault)
    file not found
    >>> mesh
    Mesh(n_verts=4, n_faces=1 polygons, name='...quad.off')
    >>> mesh.faces.tolist()  # the quad is kept
    [[0, 1, 2, 3]]
    """
    p, raw, ext = _format(path, SUPPORTED)
    if ext in POINT_FORMATS:
        raise SpecdescError(f"{ext} files hold points, not a mesh {NO_FACES_HINT}", str(p))
    verts, faces, _ = _READERS[ext](str(p), raw)
    if faces is None:
        raise SpecdescError(f"mesh has no faces {NO_FACES_HINT}", str(p))
    return Mesh(verts, faces, name=str(p))


def read_shape(path: PathLike) -> Mesh | PointCloud:
    """Read a mesh, or a point cloud when the file has no faces, or a solid's tetrahedral mesh.

    Meshes: OFF, PLY, OBJ, STL. Point clouds: PLY with a vertex element and no faces (``nx ny nz``
    read as normals), OFF/NOFF or OBJ without faces (OBJ's ``vn`` lines are the normals when there
    is one per vertex), and XYZ / PTS / TXT text columns ``x y z [nx ny nz]``, separated by
    whitespace or commas, ``#`` or ``//`` comments, an optional first line holding the point count
    (a PTS's ``x y z intensity [r g b]`` columns keep the points only). Any of them may be gzipped.
    Solids: ``.msh`` (Gmsh), ``.vtk``/``.vtu`` and ``.mesh`` (Medit) tetrahedra, read as a
    :class:`~specdesc.mesh.tetmesh.TetMesh` (:func:`~specdesc.mesh.tetmesh.read_tetmesh`).

    Parameters
    ----------
    path : str or PathLike
        The file; its first bytes pick the format where they name it (PLY, OFF), else its suffix.

    Returns
    -------
    Mesh, PointCloud or TetMesh
        A :class:`Mesh` when the file has faces, else a :class:`PointCloud` (with normals when the
        file has them), a ``TetMesh`` for a tetrahedral file; ``name`` is set to the path.

    Raises
    ------
    SpecdescError
        As :func:`read_mesh` (but for a file without faces); also a PLY with edges but no faces, or
        an OBJ with polylines but no faces (a wireframe). The message names the file and the fault.

    Examples
    --------
    >>> import tempfile
    >>> from pathlib import Path
    >>> from specdesc import read_shape
    >>> with tempfile.TemporaryDirectory() as folder:
    ...     path = Path(folder) / "scan.xyz"
    ...     _ = path.write_text("0 0 0\\n1 0 0\\n0 1 0\\n")
    ...     cloud = read_shape(path)
    ...     off = Path(folder) / "tri.off"
    ...     _ = off.write_text("OFF\\n3 1 0\\n0 0 0\\n1 0 0\\n0 1 0\\n3 0 1 2\\n")
    ...     mesh = read_shape(off)
    >>> cloud, mesh.n_faces
    (PointCloud(n_points=3, name='...scan.xyz'), 1)
    """
    from .tetmesh import TET_SUFFIXES, read_tetmesh

    if Path(path).suffix.lower() in TET_SUFFIXES:  # a solid: Gmsh, VTK, Medit
        return read_tetmesh(path)
    p, raw, ext = _format(path, SHAPE_FORMATS)
    verts, faces, normals = _READERS[ext](str(p), raw)
    if faces is None:
        return PointCloud(verts, normals, name=str(p))
    return Mesh(verts, faces, name=str(p))


#: gzip's first two bytes
GZIP_MAGIC = b"\x1f\x8b"


def _format(path: PathLike, supported) -> tuple[Path, bytes, str]:
    """The file, its bytes (decompressed when gzipped) and its format."""
    p = Path(path)
    src = str(p)
    if not p.is_file():
        raise SpecdescError("file not found" if not p.exists() else "not a regular file", src)
    try:
        raw = p.read_bytes()
    except OSError as exc:
        raise SpecdescError(f"cannot read: {exc}", src) from None
    suffix = p.suffix.lower()
    if raw.startswith(GZIP_MAGIC):
        try:
            raw = gzip.decompress(raw)
        except (OSError, EOFError, zlib.error) as exc:
            raise SpecdescError(f"gzip-compressed, but cannot be decompressed ({exc})", src) from None
        if suffix == ".gz":
            suffix = Path(p.stem).suffix.lower()
    ext = _sniff(raw) or suffix
    if ext not in _READERS:
        raise SpecdescError(f"unknown {'shape' if supported is SHAPE_FORMATS else 'mesh'} format "
                            f"{suffix or '(no suffix)'!r}; supported: {', '.join(supported)} "
                            f"(each may be gzipped)", src)
    return p, raw, ext


def _sniff(raw: bytes) -> str | None:
    """The format the file's first bytes name (``.ply`` or ``.off``), or None."""
    head = raw[:256].removeprefix(b"\xef\xbb\xbf")
    first = head.split(None, 1)[0] if head.split() else b""
    if first == b"ply":
        return ".ply"
    word = first.upper()
    if word.endswith(b"OFF") and not set(word[:-3].decode("latin-1")) - set("STCN4"):
        return ".off"
    return None


def _text(raw: bytes, src: str, what: str) -> str:
    """The file as text: a UTF-8 BOM skipped, bytes that are not UTF-8 replaced (comments may hold them)."""
    if b"\x00" in raw:
        raise SpecdescError(f"not a text {what} file (it holds NUL bytes: binary {what} is not supported)", src)
    return raw.removeprefix(b"\xef\xbb\xbf").decode("utf-8", errors="replace")


def write_mesh(mesh: Mesh, path: PathLike) -> Path:
    """Write ``mesh`` as OFF (ASCII), PLY (binary, through plyfile) or OBJ (ASCII), polygons kept.

    The format is the suffix's; coordinates are written in full precision (OFF and OBJ: 17
    significant digits; PLY: float64), so :func:`read_mesh` gives the same mesh back.

    Parameters
    ----------
    mesh : Mesh
        The mesh to write (its name is not written).
    path : str or PathLike
        The file to write (replaced if it exists); its folder must exist.

    Returns
    -------
    pathlib.Path
        ``path``.

    Raises
    ------
    SpecdescError
        A suffix other than ``.off``, ``.ply`` or ``.obj``, or a folder that does not exist.

    Examples
    --------
    >>> import tempfile
    >>> from pathlib import Path
    >>> from specdesc import read_mesh, write_mesh
    >>> from specdesc.mesh.shapes import torus
    >>> quads = torus(8, 4, quads=True)
    >>> with tempfile.TemporaryDirectory() as folder:
    ...     paths = [write_mesh(quads, Path(folder) / f"t{ext}") for ext in (".off", ".ply", ".obj")]
    ...     same = [read_mesh(p) == quads for p in paths]
    >>> same
    [True, True, True]
    """
    p = Path(path)
    ext = p.suffix.lower()
    if ext not in WRITABLE:
        raise SpecdescError(f"cannot write mesh format {ext!r}; writable: {', '.join(WRITABLE)}", str(p))
    _check_folder(p)
    if ext == ".off":
        _write_off(mesh, p)
    elif ext == ".ply":
        _write_ply(mesh, p)
    else:
        _write_obj(mesh, p)
    return p


def _read_off(src: str, raw: bytes):
    """OFF and its variants: (verts, faces or None when there are none, normals of an NOFF or None)."""
    text = _text(raw, src, "OFF")
    fast = _read_off_uniform(text)
    if fast is not None:
        return (*fast, None)
    # (line number, tokens) of every non-empty line, comments removed
    lines: list[tuple[int, list[str]]] = []
    for no, raw in enumerate(text.splitlines(), start=1):
        body = raw.split("#", 1)[0].split()
        if body:
            lines.append((no, body))
    if not lines:
        raise SpecdescError("empty file", src)
    no, head = lines[0]
    kw = head[0].upper()
    if not kw.endswith("OFF") or set(kw[:-3]) - set("STCN"):
        raise SpecdescError(f"not an OFF file: line {no} starts with {head[0]!r}, expected 'OFF'", src)
    if any(t.upper() == "BINARY" for t in head[1:]):
        raise SpecdescError("binary OFF is not supported (the header says OFF BINARY)", src)
    rest = head[1:]
    pos = 1
    if len(rest) < 2:  # counts on the next line
        if len(lines) < 2:
            raise SpecdescError("truncated: no vertex/face counts after the OFF header", src)
        no, rest = lines[1]
        pos = 2
    try:
        n_verts, n_faces = int(rest[0]), int(rest[1])
    except (ValueError, IndexError):
        raise SpecdescError(f"line {no}: expected 'n_verts n_faces n_edges', got {' '.join(rest)!r}", src) from None
    if n_verts < 0 or n_faces < 0:
        raise SpecdescError(f"line {no}: negative counts {n_verts} {n_faces}", src)
    vlines = lines[pos : pos + n_verts]
    flines = lines[pos + n_verts : pos + n_verts + n_faces]
    if len(vlines) < n_verts:
        raise SpecdescError(f"truncated: header declares {n_verts} vertices, file has {len(vlines)}", src)
    if len(flines) < n_faces:
        raise SpecdescError(
            f"truncated: header declares {n_faces} faces, file has {len(flines)} face lines", src
        )
    extra = lines[pos + n_verts + n_faces :]
    if extra:
        raise SpecdescError(f"line {extra[0][0]}: the header declares {n_verts} vertices and {n_faces} faces, "
                            f"but {len(extra)} more lines follow them", src)
    try:
        verts = np.array([t[:3] for _, t in vlines] or np.zeros((0, 3)), dtype=np.float64)
    except ValueError:
        for no, t in vlines:
            if len(t) < 3:
                raise SpecdescError(f"line {no}: a vertex needs 3 coordinates, got {' '.join(t)!r}", src) from None
            try:
                [float(x) for x in t[:3]]
            except ValueError:
                raise SpecdescError(f"line {no}: vertex coordinates are not numbers: {' '.join(t)!r}", src) from None
        raise  # pragma: no cover
    if verts.ndim != 2 or verts.shape[1] != 3:
        bad = next(no for no, t in vlines if len(t) < 3)
        raise SpecdescError(f"line {bad}: a vertex needs 3 coordinates", src)
    faces: list[list[int]] = []
    for no, t in flines:
        try:
            k = int(t[0])
            idx = [int(x) for x in t[1 : 1 + k]]
        except ValueError:
            raise SpecdescError(f"line {no}: face indices are not integers: {' '.join(t)!r}", src) from None
        if k < 3 or len(idx) < k:
            raise SpecdescError(
                f"line {no}: face declares {k} vertices but lists {len(idx)}"
                if len(idx) < k
                else f"line {no}: a face needs at least 3 vertices, got {k}",
                src,
            )
        bad = [i for i in idx if not 0 <= i < n_verts]  # before any conversion (an index may exceed int64)
        if bad:
            raise SpecdescError(f"line {no}: face {len(faces)} has vertex index {bad[0]} out of range "
                                f"[0, {n_verts - 1}]", src)
        faces.append(idx)
    if n_faces == 0:
        normals = None
        if "N" in kw[:-3] and vlines and all(len(t) >= 6 for _, t in vlines):
            try:
                normals = np.array([t[3:6] for _, t in vlines], dtype=np.float64)
            except ValueError:
                raise SpecdescError("NOFF: vertex normals are not numbers", src) from None
        return verts, None, normals
    # uniform faces: hand Mesh a 2-D array (fast path)
    if all(len(f) == len(faces[0]) for f in faces):
        return verts, np.asarray(faces, dtype=np.int64), None
    return verts, faces, None


def _read_off_uniform(text: str):
    """Fast path for the common OFF layout: no comments, ``OFF`` alone on the first line, the counts
    on the second, ``x y z`` vertex lines, ``k i1 .. ik`` faces of one size ``k``, nothing else.

    numpy's C ``loadtxt`` parses each block and rejects ragged rows, so a file that deviates in any
    way returns None and goes to the line-by-line parser, which says what is wrong.
    """
    if "#" in text:
        return None
    parts = text.split("\n", 2)
    if len(parts) < 3 or parts[0].strip() != "OFF":
        return None
    counts = parts[1].split()
    try:
        n, m = int(counts[0]), int(counts[1])
    except (ValueError, IndexError):
        return None
    if len(counts) != 3 or n <= 0 or m <= 0:
        return None
    rest = parts[2]
    try:
        newlines = np.flatnonzero(np.frombuffer(rest.encode("ascii"), dtype=np.uint8) == 10)
    except UnicodeEncodeError:
        return None
    if len(newlines) < n:
        return None
    cut = int(newlines[n - 1])
    try:
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")  # loadtxt warns on empty input
            verts = np.loadtxt(io.StringIO(rest[:cut]), dtype=np.float64, ndmin=2)
            faces = np.loadtxt(io.StringIO(rest[cut + 1 :]), dtype=np.int64, ndmin=2)
    except (ValueError, OverflowError):  # the line parser says which line is at fault
        return None
    if verts.shape != (n, 3) or faces.shape[0] != m or faces.shape[1] < 4:
        return None
    k = faces.shape[1] - 1
    if (faces[:, 0] != k).any() or faces[:, 1:].min() < 0 or faces[:, 1:].max() >= n:
        return None  # the line parser names the line of a bad index
    return verts, faces[:, 1:]


def _read_ply(src: str, raw: bytes):
    """PLY through plyfile: a ``face`` element of vertex lists, or a ``tristrips`` one (strips of
    vertex indices separated by -1, each made into triangles of alternating orientation); without
    either it is a point cloud, unless it has an ``edge`` element (a wireframe is refused)."""
    import plyfile

    try:
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")  # numpy's "input contained no data" on an empty element
            ply = plyfile.PlyData.read(io.BytesIO(raw))
        v = ply["vertex"].data
        verts = np.column_stack([v["x"], v["y"], v["z"]]).astype(np.float64)
    except Exception as exc:  # plyfile's parse errors, missing elements or properties
        raise SpecdescError(f"cannot read PLY: {type(exc).__name__}: {exc}", src) from None
    names = [e.name for e in ply.elements]
    if ("face" not in names or ply["face"].count == 0) and "tristrips" in names and ply["tristrips"].count:
        return verts, _strip_triangles(ply["tristrips"].data, src), None
    if "face" not in names or ply["face"].count == 0:
        if "edge" in names and ply["edge"].count:
            raise SpecdescError(f"the PLY has {ply['edge'].count} edges but no faces: a wireframe is not a surface "
                                f"(specdesc reads meshes with faces, and point clouds without edges)", src)
        normals = None
        if {"nx", "ny", "nz"} <= set(v.dtype.names):
            normals = np.column_stack([v["nx"], v["ny"], v["nz"]]).astype(np.float64)
        return verts, None, normals
    fd = ply["face"].data
    prop = next((n for n in ("vertex_indices", "vertex_index") if n in fd.dtype.names), None)
    if prop is None:
        raise SpecdescError(f"PLY faces have no vertex_indices property (have: {', '.join(fd.dtype.names)})", src)
    return verts, [np.asarray(f, dtype=np.int64) for f in fd[prop]], None


def _strip_triangles(data, src: str) -> np.ndarray:
    """(n, 3) triangles of PLY triangle strips (``vertex_indices`` lists, -1 ending a strip);
    triangles repeating a vertex (the joints of stitched strips) are dropped."""
    prop = next((n for n in ("vertex_indices", "vertex_index") if n in data.dtype.names), None)
    if prop is None:
        raise SpecdescError(f"PLY tristrips have no vertex_indices property (have: {', '.join(data.dtype.names)})",
                            src)
    tris = []
    for lst in data[prop]:
        seq = np.asarray(lst, dtype=np.int64)
        for strip in np.split(seq, np.flatnonzero(seq < 0)):
            strip = strip[strip >= 0]
            for i in range(len(strip) - 2):
                a, b, c = strip[i], strip[i + 1], strip[i + 2]
                if a != b and b != c and a != c:
                    tris.append((a, b, c) if i % 2 == 0 else (b, a, c))
    if not tris:
        raise SpecdescError("PLY tristrips hold no triangle", src)
    return np.asarray(tris, dtype=np.int64)


def _read_obj(src: str, raw: bytes):
    """Wavefront OBJ: ``v x y z [w]`` and ``f i[/t][/n] ...`` lines; negative indices count back.
    Without ``f`` lines it is a point cloud, its ``vn`` lines the normals when one per vertex.

    Texture, normal, group and material lines are ignored (meshio's OBJ reader rejects files whose
    texture-coordinate count differs from the vertex count, which is most textured OBJs). An index
    out of range is reported as the file writes it, with its line. A file of ``l`` (polyline) lines
    and no faces is refused: a wireframe is not a surface.
    """
    text = _text(raw, src, "OBJ")
    verts: list[list[str]] = []
    vnormals: list[list[str]] = []
    faces: list[list[int]] = []
    forward: list[tuple[int, int]] = []  # (line, index) of positive indices, checked against the final count
    n_lines = 0
    for no, raw in enumerate(text.splitlines(), start=1):
        t = raw.split("#", 1)[0].split()
        if not t:
            continue
        if t[0] == "l":
            n_lines += 1
            continue
        if t[0] == "vn" and len(t) >= 4:
            vnormals.append(t[1:4])
        elif t[0] == "v":
            if len(t) < 4:
                raise SpecdescError(f"line {no}: a vertex needs 3 coordinates, got {raw.strip()!r}", src)
            verts.append(t[1:4])
        elif t[0] == "f":
            try:
                idx = [int(x.split("/", 1)[0]) for x in t[1:]]
            except ValueError:
                raise SpecdescError(f"line {no}: face indices are not integers: {raw.strip()!r}", src) from None
            if len(idx) < 3:
                raise SpecdescError(f"line {no}: a face needs at least 3 vertices, got {len(idx)}", src)
            if 0 in idx:
                raise SpecdescError(f"line {no}: OBJ indices start at 1, found 0", src)
            n = len(verts)
            back = [i for i in idx if i < -n]
            if back:
                raise SpecdescError(f"line {no}: face index {back[0]} counts back past the first vertex: "
                                    f"{n} vertices are defined before this line", src)
            forward += [(no, i) for i in idx if i > 0]
            faces.append([i - 1 if i > 0 else n + i for i in idx])
    try:
        v = np.array(verts, dtype=np.float64).reshape(-1, 3)
    except ValueError:
        raise SpecdescError("vertex coordinates are not numbers", src) from None
    beyond = [(no, i) for no, i in forward if i > len(v)]
    if beyond:
        raise SpecdescError(f"line {beyond[0][0]}: face index {beyond[0][1]} out of range: the file defines "
                            f"{len(v)} vertices (OBJ indices run 1..{len(v)}, or -1..-{len(v)} counting back)", src)
    if not faces and n_lines:
        raise SpecdescError(f"the OBJ has {n_lines} polyline (l) elements but no faces: a wireframe is not a surface "
                            f"(specdesc reads meshes with faces, and point clouds without lines)", src)
    if not faces:
        normals = None
        if vnormals and len(vnormals) == len(v):
            try:
                normals = np.array(vnormals, dtype=np.float64)
            except ValueError:
                raise SpecdescError("vertex normals (vn) are not numbers", src) from None
        return v, None, normals
    return v, faces, None


def _read_stl(src: str, raw: bytes):
    """STL, binary (80-byte header, a count, 50-byte facets) or ASCII (``facet ... vertex x y z``)."""
    if len(raw) >= 84:
        n = int(np.frombuffer(raw, dtype="<u4", count=1, offset=80)[0])
        if len(raw) == 84 + 50 * n:  # binary: the size is exact
            rec = np.dtype([("normal", "<f4", 3), ("v", "<f4", (3, 3)), ("attr", "<u2")])
            tri = np.frombuffer(raw, dtype=rec, count=n, offset=84)["v"].astype(np.float64)
            if n == 0:
                raise SpecdescError("mesh has no faces (binary STL with 0 facets)", src)
            return tri.reshape(-1, 3), np.arange(3 * n).reshape(-1, 3), None
    text = raw.removeprefix(b"\xef\xbb\xbf").decode("utf-8", errors="replace")
    tokens = text.split()
    if not tokens or tokens[0].lower() != "solid":
        raise SpecdescError("not an STL file: neither a binary STL (84 + 50 n bytes) nor ASCII ('solid ...')", src)
    coords = []
    for i, t in enumerate(tokens):
        if t.lower() == "vertex":
            try:
                coords.append([float(x) for x in tokens[i + 1 : i + 4]])
            except ValueError:
                raise SpecdescError(f"ASCII STL: vertex {len(coords)} has coordinates that are not numbers", src) from None
            if len(coords[-1]) != 3:
                raise SpecdescError(f"ASCII STL: truncated at vertex {len(coords) - 1}", src)
    if not coords:
        raise SpecdescError("mesh has no faces (ASCII STL without facets)", src)
    if len(coords) % 3:
        raise SpecdescError(f"ASCII STL: {len(coords)} vertices is not three per facet", src)
    return np.array(coords), np.arange(len(coords)).reshape(-1, 3), None


_SEP = re.compile(r"[\s,;]+")


def _read_xyz(src: str, raw: bytes):
    """Point columns: ``x y z`` or ``x y z nx ny nz`` per line (a PTS may add intensity and colour)."""
    text = _text(raw, src, "point")
    rows: list[tuple[int, list[str]]] = []
    for no, raw in enumerate(text.splitlines(), start=1):
        body = raw.split("#", 1)[0].split("//", 1)[0].strip()
        if body:
            rows.append((no, [t for t in _SEP.split(body) if t]))
    if not rows:
        raise SpecdescError("point cloud has no points (empty file)", src)
    declared = None
    if len(rows[0][1]) == 1:  # a count line
        try:
            declared = int(rows[0][1][0])
        except ValueError:
            raise SpecdescError(f"line {rows[0][0]}: expected a point count or 'x y z', got {rows[0][1][0]!r}",
                                src) from None
        rows = rows[1:]
        if declared != len(rows):
            raise SpecdescError(f"the first line declares {declared} points, the file has {len(rows)} point lines",
                                src)
        if not rows:
            raise SpecdescError("point cloud has no points", src)
    ncol = len(rows[0][1])
    pts = src.lower().removesuffix(".gz").endswith(".pts")
    allowed = (3, 4, 6, 7) if pts else (3, 6)
    if ncol not in allowed:
        raise SpecdescError(f"line {rows[0][0]}: expected {' or '.join(map(str, allowed))} columns "
                            f"(x y z{' [intensity] [r g b]' if pts else ' [nx ny nz]'}), got {ncol}", src)
    for no, t in rows:
        if len(t) != ncol:
            raise SpecdescError(f"line {no}: {len(t)} columns, the first point line has {ncol}", src)
    try:
        a = np.array([t for _, t in rows], dtype=np.float64)
    except ValueError:
        for no, t in rows:
            try:
                [float(x) for x in t]
            except ValueError:
                raise SpecdescError(f"line {no}: not numbers: {' '.join(t)!r}", src) from None
        raise  # pragma: no cover
    normals = a[:, 3:6] if ncol == 6 and not pts else None
    return a[:, :3], None, normals


_READERS = {".off": _read_off, ".ply": _read_ply, ".obj": _read_obj, ".stl": _read_stl,
            ".xyz": _read_xyz, ".pts": _read_xyz, ".txt": _read_xyz}


def write_points(cloud: PointCloud, path: PathLike) -> Path:
    """Write a point cloud as XYZ (``x y z [nx ny nz]`` lines), PLY (binary, vertex element only) or
    OFF (no faces; ``NOFF`` with the normals). Returns the path.

    The normals are written when the cloud has them (PLY: as ``nx ny nz``), so :func:`read_shape`
    reads the same cloud back; coordinates are in full precision.

    Parameters
    ----------
    cloud : PointCloud
        The cloud to write (its name is not written).
    path : str or PathLike
        The file to write (replaced if it exists); its suffix picks the format (``.xyz``, ``.ply``
        or ``.off``) and its folder must exist.

    Returns
    -------
    pathlib.Path
        ``path``.

    Raises
    ------
    SpecdescError
        Another suffix, or a folder that does not exist.

    Examples
    --------
    >>> import tempfile
    >>> from pathlib import Path
    >>> from specdesc import PointCloud, read_shape
    >>> from specdesc.mesh import write_points
    >>> cloud = PointCloud([[0, 0, 0], [1, 0, 0], [0, 1, 0]], normals=[[0, 0, 1]] * 3)
    >>> with tempfile.TemporaryDirectory() as folder:
    ...     paths = [write_points(cloud, Path(folder) / f"c{ext}") for ext in (".xyz", ".ply", ".off")]
    ...     same = [read_shape(p) == cloud for p in paths]
    >>> same
    [True, True, True]
    """
    p = Path(path)
    ext = p.suffix.lower()
    if ext not in WRITABLE_POINTS:
        raise SpecdescError(f"cannot write point-cloud format {ext!r}; writable: {', '.join(WRITABLE_POINTS)}", str(p))
    _check_folder(p)
    cols = cloud.points if cloud.normals is None else np.column_stack([cloud.points, cloud.normals])
    out = io.StringIO()
    if ext == ".ply":
        import plyfile

        names = ["x", "y", "z"] + ([] if cloud.normals is None else ["nx", "ny", "nz"])
        v = np.empty(cloud.n_points, dtype=[(n, "f8") for n in names])
        for j, n in enumerate(names):
            v[n] = cols[:, j]
        plyfile.PlyData([plyfile.PlyElement.describe(v, "vertex")], text=False).write(str(p))
        return p
    if ext == ".off":
        out.write(f"{'N' if cloud.normals is not None else ''}OFF\n{cloud.n_points} 0 0\n")
    np.savetxt(out, cols, fmt="%.17g")
    p.write_text(out.getvalue())
    return p


def _check_folder(p: Path) -> None:
    if not p.parent.is_dir():
        raise SpecdescError(f"cannot write: the folder {p.parent} does not exist", str(p))


def write_shape(shape: Mesh | PointCloud, path: PathLike) -> Path:
    """:func:`write_mesh` or :func:`write_points`, by the kind of shape.

    Parameters
    ----------
    shape : Mesh or PointCloud
        The shape to write.
    path : str or PathLike
        The file; its suffix picks the format (a mesh: ``.off``, ``.ply``, ``.obj``; a point cloud:
        ``.xyz``, ``.ply``, ``.off``) and its folder must exist.

    Returns
    -------
    pathlib.Path
        ``path``.

    Raises
    ------
    SpecdescError
        As :func:`write_mesh` or :func:`write_points`.

    Examples
    --------
    >>> import tempfile
    >>> from pathlib import Path
    >>> from specdesc import read_shape, sample_points, write_shape
    >>> from specdesc.mesh.shapes import icosphere
    >>> cloud = sample_points(icosphere(1), 50, seed=0)
    >>> with tempfile.TemporaryDirectory() as folder:
    ...     path = write_shape(cloud, Path(folder) / "cloud.xyz")
    ...     back = read_shape(path)
    >>> path.name, back == cloud
    ('cloud.xyz', True)
    """
    return write_points(shape, path) if isinstance(shape, PointCloud) else write_mesh(shape, path)


def _face_lists(mesh: Mesh) -> list[np.ndarray]:
    return np.split(np.asarray(mesh.face_data), mesh.face_offsets[1:-1])


def _write_ply(mesh: Mesh, p: Path) -> None:
    import plyfile

    v = np.empty(mesh.n_verts, dtype=[("x", "f8"), ("y", "f8"), ("z", "f8")])
    v["x"], v["y"], v["z"] = mesh.verts.T
    f = np.empty(mesh.n_faces, dtype=[("vertex_indices", "O")])
    f["vertex_indices"] = [a.astype(np.int32) for a in _face_lists(mesh)]
    plyfile.PlyData(
        [plyfile.PlyElement.describe(v, "vertex"),
         plyfile.PlyElement.describe(f, "face", val_types={"vertex_indices": "i4"}, len_types={"vertex_indices": "u1"})],
        text=False,
    ).write(str(p))


def _write_obj(mesh: Mesh, p: Path) -> None:
    out = io.StringIO()
    np.savetxt(out, mesh.verts, fmt="v %.17g %.17g %.17g")
    for face in _face_lists(mesh):
        out.write("f " + " ".join(str(i + 1) for i in face.tolist()) + "\n")
    p.write_text(out.getvalue())


def _write_off(mesh: Mesh, p: Path) -> None:
    out = io.StringIO()
    out.write(f"OFF\n{mesh.n_verts} {mesh.n_faces} 0\n")
    np.savetxt(out, mesh.verts, fmt="%.17g")
    d, o = mesh.face_data, mesh.face_offsets
    if mesh.n_faces and (mesh.face_sizes == mesh.face_sizes[0]).all():
        k = int(mesh.face_sizes[0])
        f = np.column_stack([np.full(mesh.n_faces, k), d.reshape(-1, k)])
        np.savetxt(out, f, fmt="%d")
    else:
        for i in range(mesh.n_faces):
            face = d[o[i] : o[i + 1]]
            out.write(f"{len(face)} " + " ".join(map(str, face.tolist())) + "\n")
    tmp = p.with_name(p.name + ".tmp")
    tmp.write_text(out.getvalue())
    os.replace(tmp, p)
