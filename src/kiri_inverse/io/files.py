"""Writing output files so that nothing is ever half-written or lost.

Each file is written to a temporary file in the folder it goes to, then renamed
over the destination: a failure (or Ctrl-C) leaves any earlier file as it was. Inside
:func:`output_set` the renames wait until every file of the set is written, and then
happen together, under a lock on each folder, so that a run leaves its whole set or
none of it, and concurrent runs on the same paths leave one run's set.
:func:`check_output_paths` refuses, before any work, outputs that would overwrite an
input or each other, devices and FIFOs, and names too long for their temporary file.
"""

from __future__ import annotations

import json
import os
import stat
import tempfile
from collections.abc import Callable, Iterator, Sequence
from contextlib import contextmanager
from contextvars import ContextVar
from pathlib import Path
from typing import TYPE_CHECKING, Any

from ..core import stops
from ..errors import OutputError, TargetFileError, term

if TYPE_CHECKING:
    import numpy as np
    import numpy.typing as npt

__all__ = ["Y_UP", "atomic_write", "check_input_file", "check_output_paths", "output_set", "write_glb", "write_json", "write_mesh"]

#: Suffixes of the predicted-surface file (PLY and GLB can carry vertex colours).
MESH_FORMATS = (".stl", ".ply", ".glb")


#: What a temporary file's name adds to its destination's: ``.NAME.XXXXXXXX.part``.
_TEMPORARY_EXTRA = len("..XXXXXXXX.part")
#: The files written inside :func:`output_set`, waiting for their rename: (temporary, path).
_PENDING: ContextVar[list[tuple[str, Path]] | None] = ContextVar("pending_outputs", default=None)


def check_input_file(path: str | os.PathLike[str]) -> Path:
    """An input file that can be read: it exists and is a file.

    Raises
    ------
    TargetFileError
        No such file, not a file (a folder), or it cannot be looked at (a name too long,
        no permission).
    """
    path = Path(path)
    try:
        info = path.stat()
    except FileNotFoundError:
        raise TargetFileError(f"{path}: no such file") from None
    except OSError as error:
        raise TargetFileError(f"{path}: cannot be read ({error.strerror})") from None
    if not stat.S_ISREG(info.st_mode):
        raise TargetFileError(f"{path}: not a file")
    return path


def check_output_paths(
    outputs: Sequence[tuple[str | os.PathLike[str] | None, str]],
    inputs: Sequence[str | os.PathLike[str]] = (),
    no_clobber: bool = False,
) -> None:
    """Check, before any work, that each output ``(path, parameter)`` given can be written;
    ``inputs`` may name what is no file (a primitive), which no output then is.

    Raises
    ------
    OutputError
        An output is a directory, a device, a FIFO or a socket; its folder does not
        exist or is not writable; its name is too long for its temporary file; it is an
        input (the same path, or the same file through a link) or another output; or
        (with ``no_clobber``) it exists already.
    """
    seen: dict[Any, str] = {}
    for path in inputs:
        seen.update(dict.fromkeys(_identities(Path(path)), "the input"))
    for given, parameter in outputs:
        if given is None:
            continue
        path = Path(given)
        mode = _mode(path)
        if mode is not None and stat.S_ISDIR(mode):
            raise OutputError(f"{path} is a directory, not a file", parameter=parameter)
        if mode is not None and not stat.S_ISREG(mode):
            raise OutputError(f"{path} is not a regular file (a device, FIFO or socket): kiri-inverse would "
                              "replace it", parameter=parameter)
        if no_clobber and mode is not None:
            raise OutputError(f"{path} exists already ({term('no_clobber')})", parameter=parameter)
        folder = path.parent if str(path.parent) else Path(".")
        if not folder.is_dir():
            raise OutputError(f"the folder {folder} does not exist", parameter=parameter)
        if not os.access(folder, os.W_OK):
            raise OutputError(f"the folder {folder} is not writable", parameter=parameter)
        try:  # what the write will do: make its temporary file there (a read-only or special file system)
            with _temporary(folder, ".kiri-inverse."):
                pass
        except OSError as error:
            raise OutputError(f"{path}: cannot write there ({error.strerror})", parameter=parameter) from None
        longest = _name_max(folder) - _TEMPORARY_EXTRA
        if len(os.fsencode(path.name)) > longest:
            raise OutputError(f"the file name is {len(os.fsencode(path.name))} bytes long; at most {longest} here "
                              f"(its temporary file's name adds {_TEMPORARY_EXTRA})", parameter=parameter)
        identities = _identities(path)
        for identity in identities:
            if identity in seen:
                raise OutputError(f"{path} is {seen[identity]}: writing it would lose that", parameter=parameter)
        seen.update(dict.fromkeys(identities, f"also the output of {term(parameter)}"))


def _mode(path: Path) -> int | None:
    """The file mode of what ``path`` names (links followed), None if nothing (or it
    cannot be looked at)."""
    try:
        return path.stat().st_mode
    except OSError:
        return None


def _identities(path: Path) -> list[Any]:
    """What makes two paths one file: the resolved path, and the inode of an existing file."""
    found: list[Any] = [str(path.resolve())]
    try:
        info = path.stat()
        found.append((info.st_dev, info.st_ino))
    except OSError:
        pass
    return found


def _name_max(folder: Path) -> int:
    try:
        return int(os.pathconf(folder, "PC_NAME_MAX"))
    except (OSError, ValueError):  # pragma: no cover - a file system that does not say
        return 255


@contextmanager
def output_set(no_clobber: bool = False) -> Iterator[None]:
    """Write every file of a run together: inside, :func:`atomic_write` leaves each file
    as its temporary; at the end they are renamed into place under a lock on each folder
    (so that concurrent runs on the same paths end with one run's whole set), or, if
    anything failed or was interrupted, all removed (earlier files stay as they were).

    With ``no_clobber`` each is linked into place and refused if it exists by then
    (OutputError): none of the set is written unless all can be.
    """
    pending: list[tuple[str, Path]] = []
    token = _PENDING.set(pending)
    try:
        yield
        _PENDING.reset(token)
        token = None
        _commit(pending, no_clobber)
    finally:
        if token is not None:
            _PENDING.reset(token)
        for temporary, _ in pending:
            if os.path.exists(temporary):
                os.unlink(temporary)


def _commit(pending: list[tuple[str, Path]], no_clobber: bool) -> None:
    import fcntl

    folders = sorted({str(path.parent.resolve()) for _, path in pending})
    handles = [os.open(folder, os.O_RDONLY) for folder in folders]
    try:
        for handle in handles:
            fcntl.flock(handle, fcntl.LOCK_EX)
        if no_clobber:
            taken = [path for _, path in pending if os.path.lexists(path)]
            if taken:
                raise OutputError(f"{taken[0]} exists already ({term('no_clobber')})")
        # The renames are one step: a stop (Ctrl-C, SIGTERM, SIGHUP) that comes during
        # them is held until they are all done, or it would leave part of the new set
        # beside part of the earlier one.
        with stops.held():
            for temporary, path in pending:
                try:
                    if no_clobber:
                        os.link(temporary, path)
                        os.unlink(temporary)
                    else:
                        os.replace(temporary, path)
                except OSError as error:
                    raise OutputError(f"{path}: cannot write there ({error.strerror})") from None
    finally:
        for handle in handles:
            os.close(handle)  # and with it the lock


def atomic_write(path: str | os.PathLike[str], write: Callable[[str], Any]) -> None:
    """Call ``write(temporary_path)`` and rename the result to ``path`` (inside
    :func:`output_set`, when the whole set is written).

    Raises
    ------
    OutputError
        When the file cannot be created or renamed.
    """
    path = Path(path)
    folder = path.parent if str(path.parent) else Path(".")
    pending = _PENDING.get()
    try:
        with _temporary(folder, f".{path.name}.") as made:
            (temporary,) = made
            write(temporary)
            os.chmod(temporary, 0o644)
            if pending is not None:
                pending.append((temporary, path))
            else:
                os.replace(temporary, path)
            made.clear()  # renamed, or handed on to the set
    except OSError as error:
        raise OutputError(f"{path}: cannot write there ({error.strerror})") from None


@contextmanager
def _temporary(folder: Path, prefix: str) -> Iterator[list[str]]:
    """A new empty file in ``folder`` to write (``[its path]``), removed on the way out
    unless the caller has emptied the list (renamed it, or handed it on). The stops are
    held while it is made, so that none comes between the file's making and its path
    being known here (one there would leave the file behind). Raises OSError as
    :func:`tempfile.mkstemp` does."""
    made: list[str] = []
    try:
        with stops.held():  # a stop that came meanwhile is raised as it ends
            handle, name = tempfile.mkstemp(prefix=prefix, suffix=".part", dir=folder)
            made.append(name)
            os.close(handle)
        yield made
    finally:
        for name in made:
            if os.path.exists(name):
                os.unlink(name)


def write_json(data: dict[str, Any], path: str | os.PathLike[str]) -> None:
    """Write ``data`` as indented JSON, atomically."""
    text = json.dumps(data, indent=2, allow_nan=False) + "\n"
    atomic_write(path, lambda temporary: Path(temporary).write_text(text, encoding="utf-8"))


def write_mesh(
    vertices: npt.NDArray[np.float64],
    faces: npt.NDArray[np.intp],
    path: str | os.PathLike[str],
    colours: npt.NDArray[np.uint8] | None = None,
) -> None:
    """Write a triangle mesh as STL, PLY or GLB (by the path's suffix), atomically.

    ``colours`` ``(n, 4)`` RGBA per vertex are kept in PLY and GLB (STL has none).

    Raises
    ------
    OutputError
        For another suffix.
    """
    path = Path(path)
    suffix = path.suffix.lower()
    if suffix not in MESH_FORMATS:
        raise OutputError(f"{path}: the mesh format must be one of {', '.join(MESH_FORMATS)}")
    if suffix == ".glb":
        write_glb({path.stem: (vertices, faces, colours)}, path)
        return
    import trimesh

    mesh = trimesh.Trimesh(vertices, faces, process=False, vertex_colors=colours)
    atomic_write(path, lambda temporary: mesh.export(temporary, file_type=suffix[1:]))


#: The design frame (z up) -> glTF's (y up, x and z across): x stays, z becomes y, y becomes -z.
Y_UP = ((1.0, 0.0, 0.0), (0.0, 0.0, 1.0), (0.0, -1.0, 0.0))


def write_glb(
    meshes: dict[str, tuple[npt.NDArray[np.float64], npt.NDArray[np.intp], npt.NDArray[np.uint8] | None]],
    path: str | os.PathLike[str],
) -> None:
    """Write named meshes (``name -> (vertices, faces, colours)``, design frame, mm) as one
    binary glTF scene, atomically, turned Y-up as glTF viewers expect; each mesh and its
    node carry its name."""
    import numpy as np
    import trimesh

    scene = trimesh.Scene()
    for name, (vertices, faces, colours) in meshes.items():
        mesh = trimesh.Trimesh(np.asarray(vertices) @ np.array(Y_UP).T, faces, process=False, vertex_colors=colours)
        scene.add_geometry(mesh, geom_name=name, node_name=name)
    atomic_write(path, lambda temporary: scene.export(temporary, file_type="glb"))
