"""Step 2: put a target in the frame of MODEL.md section 1.

The frame is found from the target itself:

- ``z`` is the normal of the best-fit plane of the open boundary, pointing to the
  side where the surface is;
- ``x``, the stretch axis, is the principal axis of the boundary in that plane
  (or the ``stretch_axis`` given, projected into the plane), signed so that the
  area centroid of the boundary lies at ``x >= 0`` (the fuller end at ``+x``);
- ``y = z cross x``;
- the origin is the centre of the boundary's bounding box in the plane, at the
  height of that plane.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import numpy.typing as npt

from .errors import MeshError, OptionError
from .geometry import boundary_loops, signed_area
from .load import Mesh

__all__ = ["Target", "orient", "parse_axis"]

Array = npt.NDArray[np.float64]

_AXES = {"x": (1.0, 0.0, 0.0), "y": (0.0, 1.0, 0.0), "z": (0.0, 0.0, 1.0)}


@dataclass(frozen=True)
class Target:
    """A target surface in the design frame (millimetres).

    Attributes
    ----------
    vertices : (n, 3) float
        In the design frame.
    faces : (m, 3) int
    loop : (b,) int
        Vertex indices of the open boundary, in order, counter-clockwise seen from +z.
    rotation : (3, 3) float
        Rows are the frame's x, y and z axes in the file's coordinates.
    origin : (3,) float
        The frame's origin in the file's coordinates (mm).
    source : str
    repairs : dict
    """

    vertices: Array
    faces: npt.NDArray[np.intp]
    loop: npt.NDArray[np.intp]
    rotation: Array
    origin: Array
    source: str
    repairs: dict[str, int]

    @property
    def boundary(self) -> Array:
        """Gamma: the boundary loop projected on z = 0, ``(b, 2)``."""
        return self.vertices[self.loop, :2]

    @property
    def length(self) -> float:
        """Extent of the boundary along the stretch axis (mm)."""
        x = self.vertices[self.loop, 0]
        return float(x.max() - x.min())

    def to_file_frame(self, points: Array) -> Array:
        """Map design-frame points ``(n, 3)`` back to the file's coordinates."""
        return points @ self.rotation + self.origin


def parse_axis(text: str) -> Array:
    """Parse ``--stretch-axis``: ``x``, ``-y`` or three numbers ``"1,0,0"``."""
    raw = text.strip().lower()
    sign = -1.0 if raw.startswith("-") and raw[1:] in _AXES else 1.0
    if raw.lstrip("+-") in _AXES:
        return sign * np.array(_AXES[raw.lstrip("+-")])
    try:
        vector = np.array([float(part) for part in raw.replace(" ", ",").split(",") if part])
    except ValueError:
        vector = np.array([])
    if vector.shape != (3,) or not np.isfinite(vector).all() or np.linalg.norm(vector) == 0:
        raise OptionError(
            f"--stretch-axis: {text!r} is not an axis; give x, y, z (with a sign) or three numbers"
        )
    return np.asarray(vector / np.linalg.norm(vector))


def orient(mesh: Mesh, stretch_axis: npt.ArrayLike | None = None) -> Target:
    """Find the design frame of a target and express the target in it.

    Raises
    ------
    MeshError
        The mesh has no open boundary, or more than one boundary loop.
    OptionError
        ``stretch_axis`` lies along the boundary plane's normal.
    """
    loops = boundary_loops(mesh.faces)
    if not loops:
        raise MeshError(
            f"{mesh.source}: the mesh is closed (no open boundary); the target must be an open "
            "surface whose boundary is the sheet's outline"
        )
    if len(loops) > 1:
        sizes = sorted((len(loop) for loop in loops), reverse=True)
        raise MeshError(
            f"{mesh.source}: the mesh has {len(loops)} boundary loops (edges {sizes[:5]}); "
            "a target has one outline and no holes"
        )
    loop = loops[0]
    ring = mesh.vertices[loop]
    centre = ring.mean(axis=0)
    _, _, vt = np.linalg.svd(ring - centre, full_matrices=False)
    normal = vt[2]
    if np.mean((mesh.vertices - centre) @ normal) < 0:
        normal = -normal
    if stretch_axis is None:
        axis = vt[0] - (vt[0] @ normal) * normal
    else:
        given = np.asarray(stretch_axis, dtype=float)
        axis = given - (given @ normal) * normal
        if np.linalg.norm(axis) < 1e-6 * np.linalg.norm(given):
            raise OptionError(
                "--stretch-axis: the axis given is normal to the target's boundary plane"
            )
    axis = axis / np.linalg.norm(axis)
    rotation = np.array([axis, np.cross(normal, axis), normal])
    planar = (ring - centre) @ rotation.T
    low, high = planar[:, :2].min(axis=0), planar[:, :2].max(axis=0)
    shift = np.array([0.5 * (low[0] + high[0]), 0.5 * (low[1] + high[1]), 0.0])
    if stretch_axis is None and _centroid_x(planar[:, :2] - shift[:2]) < 0:
        rotation = rotation * np.array([[-1.0], [-1.0], [1.0]])
        shift = shift * np.array([-1.0, -1.0, 1.0])
    origin = centre + shift @ rotation
    vertices = (mesh.vertices - origin) @ rotation.T
    if signed_area(vertices[loop, :2]) < 0:
        loop = loop[::-1].copy()
    return Target(
        vertices=vertices,
        faces=mesh.faces,
        loop=loop,
        rotation=rotation,
        origin=origin,
        source=mesh.source,
        repairs=mesh.repairs,
    )


def _centroid_x(loop: Array) -> float:
    """x of the area centroid of a loop ``(n, 2)``."""
    x, y = loop[:, 0], loop[:, 1]
    xn, yn = np.roll(x, -1), np.roll(y, -1)
    cross = x * yn - xn * y
    return float(((x + xn) * cross).sum() / (3.0 * cross.sum()))
