"""Step 1: read a target mesh file and check it can be used.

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

from .defaults import UNITS
from .errors import MeshError, OptionError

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
    repairs : dict
        What cleaning changed: ``merged_vertices``, ``removed_faces``.
    """

    vertices: npt.NDArray[np.float64]
    faces: npt.NDArray[np.intp]
    source: str
    repairs: dict[str, int]


def _units_scale(units: str) -> float:
    try:
        return UNITS[units]
    except KeyError:
        raise OptionError(
            f"--units: unknown unit {units!r}; must be one of {', '.join(UNITS)}"
        ) from None


def mesh_from_arrays(
    vertices: npt.ArrayLike, faces: npt.ArrayLike, units: str = "mm", source: str = "<arrays>"
) -> Mesh:
    """Check and clean a mesh given as arrays; scale it to millimetres.

    Raises
    ------
    MeshError
        No faces, faces that are not triangles or index missing vertices, or
        coordinates that are not finite.
    """
    scale = _units_scale(units)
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
    bad = ~np.isfinite(vertices).all(axis=1)
    if bad.any():
        raise MeshError(
            f"{source}: {int(bad.sum())} vertices have NaN or infinite coordinates"
        )
    import trimesh

    mesh = trimesh.Trimesh(vertices * scale, faces, process=False, validate=False)
    n_vertices, n_faces = len(mesh.vertices), len(mesh.faces)
    mesh.merge_vertices()
    mesh.update_faces(mesh.nondegenerate_faces() & mesh.unique_faces())
    mesh.remove_unreferenced_vertices()
    if len(mesh.faces) == 0:
        raise MeshError(f"{source}: every face of the mesh is degenerate")
    return Mesh(
        vertices=np.asarray(mesh.vertices, dtype=float),
        faces=np.asarray(mesh.faces, dtype=np.intp),
        source=source,
        repairs={
            "merged_vertices": n_vertices - len(mesh.vertices),
            "removed_faces": n_faces - len(mesh.faces),
        },
    )


def load_mesh(path: str | os.PathLike[str], units: str = "mm") -> Mesh:
    """Read a target mesh (STL, OBJ, PLY or OFF) into millimetres.

    Raises
    ------
    MeshError
        The file is missing, not a file, of an unknown format, unreadable, or its
        mesh is empty or broken.
    OptionError
        ``units`` is not one of ``defaults.UNITS``.
    """
    path = Path(path)
    _units_scale(units)
    if not path.exists():
        raise MeshError(f"{path}: no such file")
    if not path.is_file():
        raise MeshError(f"{path}: not a file")
    suffix = path.suffix.lower()
    if suffix not in FORMATS:
        raise MeshError(
            f"{path}: unknown format {suffix or '(no suffix)'!r}; must be one of {', '.join(FORMATS)}"
        )
    if path.stat().st_size == 0:
        raise MeshError(f"{path}: the file is empty")
    import trimesh

    try:
        loaded = trimesh.load(path, file_type=suffix[1:], process=False, force="mesh")
    except Exception as error:  # trimesh raises many kinds for a broken file
        raise MeshError(f"{path}: cannot be read as {suffix[1:].upper()} ({error})") from None
    faces = getattr(loaded, "faces", None)
    vertices = getattr(loaded, "vertices", None)
    if faces is None or vertices is None or len(faces) == 0:
        raise MeshError(f"{path}: no triangles could be read from the file (empty or broken)")
    return mesh_from_arrays(vertices, faces, units=units, source=str(path))
