"""Read a target mesh file and check it can be used.

trimesh does not protect us here: it returns an empty scene, with no exception, for
an empty file, a text file named ``.stl`` or a truncated STL, and silently drops
faces with NaN vertices. So the file is read without processing, checked, and only
then cleaned (vertices merged, degenerate and duplicate faces removed).
"""

from __future__ import annotations

import os
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import numpy.typing as npt

from ..core.geometry import (
    Topology,
    boundary_loops,
    bounds,
    doubled_areas,
    edge_topology,
    group_rows,
    merge_vertices,
)
from ..defaults import MAX_COORDINATE, MERGE_TOLERANCE, UNITS
from ..errors import MeshError, TargetFileError, term
from ..io.files import check_input_file
from ..validate import one_of, positive

__all__ = ["FORMATS", "Mesh", "load_mesh", "mesh_from_arrays"]

#: File suffixes read as targets.
FORMATS = (".stl", ".obj", ".ply", ".off")


@dataclass(frozen=True)
class Mesh:
    """A checked triangle mesh in millimetres.

    Attributes
    ----------
    vertices : (n, 3) float
    faces : (m, 3) int
    source : str
        Where it came from (a path, or ``"<arrays>"``).
    scale : float
        Millimetres per unit of the source's coordinates.
    loops : list of (b,) int
        The boundary loops, each an ordered array of vertex indices.
    repairs : dict
        What cleaning changed: ``merged_vertices``, ``removed_faces`` (degenerate or
        duplicate), ``dropped_pieces`` and ``dropped_piece_faces`` (pieces other than
        the largest).
    """

    vertices: npt.NDArray[np.float64]
    faces: npt.NDArray[np.intp]
    source: str
    repairs: dict[str, int]
    scale: float
    loops: list[npt.NDArray[np.intp]]


def _units_scale(units: str, scale: float = 1.0) -> float:
    return UNITS[one_of(units, UNITS, "units")] * positive(scale, "scale", unit=None)


def _largest_component(
    vertices: npt.NDArray[np.float64], faces: npt.NDArray[np.intp], topology: Topology
) -> tuple[npt.NDArray[np.bool_], int]:
    """Faces of the largest edge-connected piece of a mesh by area (not by its faces'
    count: a finely meshed speck is no target), and the number of pieces."""
    from scipy.sparse import csr_array
    from scipy.sparse.csgraph import connected_components

    # The edges come sorted (lower index first, then higher): a CSR graph as they are.
    n_vertices = len(vertices)
    low, high = topology.edges.T
    indptr = np.zeros(n_vertices + 1, dtype=np.intp)
    np.cumsum(np.bincount(low, minlength=n_vertices), out=indptr[1:])
    graph = csr_array((np.ones(len(low), dtype=np.int8), high, indptr), shape=(n_vertices,) * 2)
    count, label = connected_components(graph, directed=True, connection="weak")
    if count == 1:
        return np.ones(len(faces), dtype=bool), 1
    face_label = label[faces[:, 0]]
    sizes = np.bincount(face_label, weights=doubled_areas(np.take(vertices, faces, axis=0)))
    return face_label == np.argmax(sizes), int(np.count_nonzero(np.bincount(face_label)))


def mesh_from_arrays(
    vertices: npt.ArrayLike,
    faces: npt.ArrayLike,
    units: str = "mm",
    source: str = "<arrays>",
    scale: float = 1.0,
    strict: bool = False,
) -> Mesh:
    """Check and clean a mesh given as arrays; scale it to millimetres.

    Cleaning merges duplicate vertices, removes degenerate and duplicate faces and, when
    the mesh is in several pieces, keeps the largest (``strict`` refuses instead). What
    was changed is recorded in ``Mesh.repairs``.

    Raises
    ------
    MeshError
        No faces, faces that are not triangles or index missing vertices, coordinates
        that are not finite, or (with ``strict``) several pieces.
    OptionError
        An unknown ``units`` or a scale that is not positive.
    """
    factor = _units_scale(units, scale)
    vertices = np.asarray(vertices, dtype=float)
    faces = np.asarray(faces)
    if faces.size == 0 or vertices.size == 0:
        raise MeshError(f"{source}: the mesh has no faces")
    if faces.ndim != 2 or faces.shape[1] != 3:
        raise MeshError(f"{source}: faces must be triangles, not of shape {faces.shape}")
    if vertices.ndim != 2 or vertices.shape[1] != 3:
        raise MeshError(f"{source}: vertices must be 3D points, not of shape {vertices.shape}")
    if not np.issubdtype(faces.dtype, np.integer):
        raise MeshError(f"{source}: face indices must be integers, not {faces.dtype}")
    if faces.min() < 0 or faces.max() >= len(vertices):
        raise MeshError(
            f"{source}: a face refers to vertex {int(faces.max())} or {int(faces.min())},"
            f" but there are {len(vertices)} vertices"
        )
    if not np.isfinite(vertices).all():
        bad = ~np.isfinite(vertices).all(axis=1)
        raise MeshError(
            f"{source}: {int(bad.sum())} vertices have NaN or infinite coordinates"
        )
    if factor != 1.0:
        vertices = vertices * factor
    if not np.isfinite(vertices).all() or np.abs(vertices).max() > MAX_COORDINATE:
        raise MeshError(f"{source}: coordinates reach {float(np.abs(vertices).max()):.3g} mm (as read); no sheet is "
                        f"larger than {MAX_COORDINATE:.0e} mm")
    vertices, faces, repairs, topology = _clean(vertices, faces.astype(np.intp, copy=False), source, strict)
    if (topology.counts > 2).any():
        raise MeshError(
            f"{source}: {int((topology.counts > 2).sum())} edges are shared by more than two faces "
            "(non-manifold); the geodesic needs a manifold surface"
        )
    if not topology.consistent:
        import trimesh

        mesh = trimesh.Trimesh(vertices, faces, process=False, validate=False)
        trimesh.repair.fix_winding(mesh)
        faces = np.asarray(mesh.faces, dtype=np.intp)
        repairs["fixed_winding"] = 1
    return Mesh(
        vertices=vertices,
        faces=faces,
        source=source,
        repairs=repairs,
        scale=factor,
        loops=boundary_loops(faces, topology),
    )


def _clean(
    vertices: npt.NDArray[np.float64], faces: npt.NDArray[np.intp], source: str, strict: bool
) -> tuple[npt.NDArray[np.float64], npt.NDArray[np.intp], dict[str, int], Topology]:
    """Merge vertices, drop degenerate and duplicate faces, keep the largest piece; the
    cleaned mesh's edge topology."""
    n_used = int(np.count_nonzero(np.bincount(faces.ravel(), minlength=len(vertices))))
    vertices, faces = merge_vertices(vertices, faces, MERGE_TOLERANCE)
    merged = n_used - len(vertices)
    low, high = bounds(vertices)
    span = float((high - low).max()) or 1.0
    n_faces = len(faces)
    doubled_area = doubled_areas(np.take(vertices, faces, axis=0))
    keep = doubled_area > (MERGE_TOLERANCE * span) ** 2
    keep &= (faces[:, 0] != faces[:, 1]) & (faces[:, 1] != faces[:, 2]) & (faces[:, 2] != faces[:, 0])
    if not keep.all():
        faces = faces[keep]
    if len(faces) == 0:
        raise MeshError(f"{source}: every face of the mesh is degenerate")
    topology: Topology | None = edge_topology(faces)
    # A duplicate face puts a third face on one of its edges at least, unless it is a
    # piece of its own (then it goes with the pieces): look for duplicates only then.
    if (topology.counts > 2).any():
        faces = faces[~_duplicates(faces)]
        topology = edge_topology(faces)
    cleaned = len(faces)
    largest, pieces = _largest_component(vertices, faces, topology)
    if pieces > 1:
        if strict:
            raise MeshError(
                f"{source}: the mesh is in {pieces} separate pieces ({term('strict')} refuses; without it "
                "the largest is used)"
            )
        faces = faces[largest]
        topology = None  # found again for the piece kept, below
    if len(faces) < n_faces:
        used = np.zeros(len(vertices), dtype=bool)
        used[faces.ravel()] = True
        remap = np.cumsum(used) - 1
        vertices, faces = vertices[used], remap[faces].astype(np.intp)
        if topology is not None:
            topology = topology._replace(edges=remap[topology.edges])
    return vertices, faces, {
        "merged_vertices": merged,
        "removed_faces": n_faces - cleaned,
        "dropped_pieces": pieces - 1,
        "dropped_piece_faces": cleaned - len(faces),
        "fixed_winding": 0,
    }, edge_topology(faces) if topology is None else topology


def _duplicates(faces: npt.NDArray[np.intp]) -> npt.NDArray[np.bool_]:
    """Which faces repeat an earlier one (the same corners in any order)."""
    first, _ = group_rows(np.sort(faces, axis=1).astype(np.uint64))
    duplicate = np.ones(len(faces), dtype=bool)
    duplicate[first] = False
    return duplicate


#: How each text format must begin (its first bytes, spaces and comments aside), checked
#: before a file is read whole.
_HEADS = {".ply": (b"ply",), ".off": (b"off", b"coff", b"noff", b"cnoff", b"stoff", b"#")}


def _check_head(path: Path, suffix: str) -> None:
    """Refuse a file whose first 4 KiB are not what its format begins with (a PLY or an OFF
    without its keyword, or an OBJ or OFF with NUL bytes), before it is read whole; and
    one whose mesh would need more memory than this machine has."""
    with path.open("rb") as stream:
        head = stream.read(4096)
    if suffix != ".stl":
        starts = _HEADS.get(suffix)
        if (starts and not head.lstrip().lower().startswith(starts)) or (suffix != ".ply" and b"\0" in head):
            article = "an" if suffix in (".obj", ".off") else "a"
            raise TargetFileError(f"{path}: not {article} {suffix[1:].upper()} file (its first bytes are "
                                  f"{head[:16]!r})")
    # About 800 bytes a face at 10^6 faces (benchmarks/); a text file takes ~60 bytes a face.
    faces = path.stat().st_size / (50 if suffix == ".stl" else 60)
    needed, physical = 800.0 * faces, _physical_memory()
    if physical and needed > 0.8 * physical:
        raise TargetFileError(f"{path}: about {faces:.3g} faces would need about {_bytes(needed)}; this machine "
                              f"has {_bytes(physical)}")


def _bytes(count: float) -> str:
    return f"{count / 2**30:.1f} GiB" if count >= 2**30 else f"{count / 2**20:.0f} MiB"


def _physical_memory() -> float:
    try:
        return float(os.sysconf("SC_PHYS_PAGES") * os.sysconf("SC_PAGE_SIZE"))
    except (OSError, ValueError):  # pragma: no cover - a system that does not say
        return 0.0


def _read_binary_stl(path: Path) -> tuple[npt.NDArray[np.float64], npt.NDArray[np.intp]] | None:
    """Read a binary STL, its bit-identical vertices joined, or return None for an ASCII one.

    Raises
    ------
    TargetFileError
        A binary STL whose size does not match its triangle count (truncated).
    """
    size = path.stat().st_size
    with path.open("rb") as stream:
        head = stream.read(84)
    if len(head) == 84:
        count = int(np.frombuffer(head, dtype="<u4", count=1, offset=80)[0])
        if size != 84 + 50 * count and head.lstrip()[:5].lower() != b"solid":  # before it is read whole
            raise TargetFileError(f"{path}: a binary STL of {count} triangles should be {84 + 50 * count} bytes, "
                                  f"not {size} (truncated or not an STL)")
    data = path.read_bytes()
    if len(data) >= 84:
        if len(data) == 84 + 50 * count:
            record = np.dtype([("normal", "<f4", 3), ("corners", "<f4", (3, 3)), ("attribute", "<u2")])
            corners = np.frombuffer(data, dtype=record, count=count, offset=84)["corners"].reshape(-1, 3)
            # An STL stores each vertex once per face, bit for bit: join those copies first.
            corners = corners + np.float32(0.0)  # -0.0 becomes 0.0, so that the bits agree
            first, group = group_rows(corners.view(np.uint32))
            return corners[first].astype(float), group.reshape(-1, 3)
    if data.lstrip()[:5].lower() == b"solid":
        return None  # ASCII: trimesh reads it
    if len(data) >= 84:
        raise TargetFileError(
            f"{path}: a binary STL of {count} triangles should be {84 + 50 * count} bytes, "
            f"not {len(data)} (truncated or not an STL)"
        )
    raise TargetFileError(f"{path}: too short for an STL ({len(data)} bytes)")


def load_mesh(
    path: str | os.PathLike[str], units: str = "mm", scale: float = 1.0, strict: bool = False
) -> Mesh:
    """Read a target mesh (STL, OBJ, PLY or OFF) into millimetres.

    Raises
    ------
    TargetFileError
        The file is missing, not a file, empty, of an unknown format, or no mesh can
        be read from it.
    MeshError
        Its mesh cannot be used (see :func:`mesh_from_arrays`).
    OptionError
        ``units`` is not one of ``defaults.UNITS``, or ``scale`` is not positive.
    """
    _units_scale(units, scale)
    path = check_input_file(path)
    suffix = path.suffix.lower()
    if suffix not in FORMATS:
        raise TargetFileError(
            f"{path}: unknown format {suffix or '(no suffix)'!r}; must be one of {', '.join(FORMATS)}"
        )
    if path.stat().st_size == 0:
        raise TargetFileError(f"{path}: the file is empty")
    _check_head(path, suffix)
    if suffix == ".stl":
        binary = _read_binary_stl(path)
        if binary is not None:
            # Its bit-identical copies are joined; the merge grid still joins near copies
            # (a seam whose two sides differ by rounding, -0.0 and 1e-16).
            return mesh_from_arrays(*binary, units=units, source=str(path), scale=scale, strict=strict)
    import trimesh

    try:
        loaded = trimesh.load(path, file_type=suffix[1:], process=False)
        if isinstance(loaded, trimesh.Scene):  # a file of several meshes, or none
            loaded = loaded.to_mesh() if loaded.geometry else None
    except Exception as error:  # trimesh raises many kinds for a broken file
        message = str(error).splitlines()[0] if str(error) else type(error).__name__
        raise TargetFileError(f"{path}: cannot be read as {suffix[1:].upper()} ({message})") from None
    faces = getattr(loaded, "faces", None)
    vertices = getattr(loaded, "vertices", None)
    if faces is None or vertices is None or len(faces) == 0:
        raise TargetFileError(f"{path}: no triangles could be read from the file (empty or broken)")
    return mesh_from_arrays(vertices, faces, units=units, source=str(path), scale=scale, strict=strict)
