"""Compare the predicted shape with the target.

Distances are measured both ways, from points spread uniformly by area on one
surface to the other surface (predicted -> target and target -> predicted), plus
the predicted backbone (the ribbons' midpoints) against the target's section
y = 0. Each distance to a surface is the exact distance to its nearest point, found
through a bounding-box tree over the triangles (libigl's ``AABB``), so the check
stays fast on large meshes.
"""

from __future__ import annotations

from dataclasses import asdict, dataclass

import numpy as np
import numpy.typing as npt

from ..core.geometry import point_polyline_distance, sample_surface

__all__ = ["Distances", "Surface", "compare", "surface_distance"]

Array = npt.NDArray[np.float64]


@dataclass(frozen=True)
class Distances:
    """How far the predicted shape is from the target (mm).

    Attributes
    ----------
    length : float
        The target's extent along the stretch axis: the scale of the fractions.
    to_target_rms, to_target_max : float
        From the predicted surface to the target.
    to_predicted_rms, to_predicted_max : float
        From the target to the predicted surface.
    backbone_rms, backbone_max : float
        From the predicted backbone to the target's section y = 0.
    """

    length: float
    to_target_rms: float
    to_target_max: float
    to_predicted_rms: float
    to_predicted_max: float
    backbone_rms: float
    backbone_max: float

    def as_dict(self) -> dict[str, float]:
        """The distances in mm and, with the suffix ``_fraction``, over the target's length."""
        values = asdict(self)
        out = dict(values)
        for name, value in values.items():
            if name != "length":
                out[f"{name}_fraction"] = value / self.length
        return out


class Surface:
    """A triangle mesh made ready for the check: its triangles, ``samples`` points spread
    on it by area (``seed``), and a bounding-box tree over its triangles.

    Preparing the target's takes most of the check's time on a large target and needs
    only the target: :func:`kiri_inverse.design` starts it on its helper thread while the
    geodesic is traced (the sampling overlaps; the tree's build holds the GIL).
    """

    def __init__(self, vertices: Array, faces: npt.NDArray[np.intp], samples: int = 0, seed: int = 0) -> None:
        import igl  # imported here: importing the package stays light

        self._vertices = np.ascontiguousarray(vertices, dtype=np.float64)
        self._faces = np.ascontiguousarray(faces, dtype=np.int64)
        self.triangles = np.take(self._vertices, self._faces, axis=0)
        self.samples = sample_surface(self.triangles, samples, seed) if samples else np.empty((0, 3))
        self._tree = igl.AABB()
        self._tree.init(self._vertices, self._faces)

    def distance(self, points: Array) -> Array:
        """Distance from each of ``points (n, 3)`` to the surface: to its nearest point."""
        points = np.ascontiguousarray(points, dtype=np.float64).reshape(-1, 3)
        squared, _, _ = self._tree.squared_distance(self._vertices, self._faces, points)
        return np.sqrt(np.maximum(squared, 0.0))


def surface_distance(points: Array, vertices: Array, faces: npt.NDArray[np.intp]) -> Array:
    """Distance from each of ``points (n, 3)`` to a triangle mesh."""
    return Surface(vertices, faces).distance(points)


def _rms(values: Array) -> float:
    return float(np.sqrt(np.mean(values**2)))


def compare(
    predicted: Surface,
    predicted_backbone: Array,
    target: Surface,
    target_backbone: Array,
    length: float,
) -> Distances:
    """Distances between a predicted surface and its target, both ways, from the points
    sampled on each (see :class:`Surface`, and ``defaults.CHECK_SAMPLES``)."""
    to_target = target.distance(predicted.samples)
    to_predicted = predicted.distance(target.samples)
    backbone = point_polyline_distance(predicted_backbone, target_backbone)
    return Distances(
        length=float(length),
        to_target_rms=_rms(to_target),
        to_target_max=float(to_target.max()),
        to_predicted_rms=_rms(to_predicted),
        to_predicted_max=float(to_predicted.max()),
        backbone_rms=_rms(backbone),
        backbone_max=float(backbone.max()),
    )


