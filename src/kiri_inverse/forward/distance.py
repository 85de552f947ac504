"""Compare the predicted shape with the target.

Distances are measured both ways, from points spread uniformly by area on one
surface to the other surface (predicted -> target and target -> predicted), plus
the predicted backbone (the ribbons' midpoints) against the target's section
y = 0. Each distance to a surface is the exact distance to its nearest point, found
through a bounding-box tree over the triangles (libigl's ``AABB``), so the check
stays fast on large meshes. A large target's tree may be built and queried in a forked
child process on a CPU of its own (:class:`ForkedSurface`): libigl holds the GIL while it
builds the tree, so a thread that builds it holds the main thread up for as long.
"""

from __future__ import annotations

import functools
import time
from dataclasses import asdict, dataclass

import numpy as np
import numpy.typing as npt

from ..core.geometry import point_polyline_distance, sample_surface

__all__ = ["Distances", "ForkedSurface", "Surface", "compare", "surface_distance"]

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
    geodesic is traced (the sampling overlaps; the tree's build holds the GIL), or, on a
    large target, as a :class:`ForkedSurface`.
    """

    def __init__(self, vertices: Array, faces: npt.NDArray[np.intp], samples: int = 0, seed: int = 0) -> None:
        import igl  # imported here: importing the package stays light

        self._vertices = np.ascontiguousarray(vertices, dtype=np.float64)
        self._faces = np.ascontiguousarray(faces, dtype=np.int64)
        self.samples = sample_surface(self.triangles, samples, seed) if samples else np.empty((0, 3))
        self._tree = igl.AABB()
        self._tree.init(self._vertices, self._faces)

    @functools.cached_property
    def triangles(self) -> Array:
        """The triangles' corners, ``(n, 3, 3)`` (made when first asked for)."""
        return np.take(self._vertices, self._faces, axis=0)

    def distance(self, points: Array) -> Array:
        """Distance from each of ``points (n, 3)`` to the surface: to its nearest point."""
        points = np.ascontiguousarray(points, dtype=np.float64).reshape(-1, 3)
        squared, _, _ = self._tree.squared_distance(self._vertices, self._faces, points)
        return np.sqrt(np.maximum(squared, 0.0))


class ForkedSurface:
    """A :class:`Surface` whose tree is built and queried in forked child processes
    (:mod:`kiri_inverse.core.forked`), each over one of ``pieces`` runs of its triangles,
    while this process goes on: the same samples (made here) and the same distances (the
    nearest of the pieces'). libigl holds the GIL while it builds a tree (1.3-1.8 s for
    10^6 triangles here), so a thread that builds it holds the main thread up as long,
    and two pieces on two CPUs are built in about two thirds of the time one takes. The
    caller checks :func:`kiri_inverse.core.forked.available` first and :meth:`close` s it
    when done; should a child end without an answer, the whole tree is built here instead.
    """

    def __init__(self, vertices: Array, faces: npt.NDArray[np.intp], samples: int = 0, seed: int = 0,
                 pieces: int = 2) -> None:
        from ..core.forked import Forked

        self._vertices = np.ascontiguousarray(vertices, dtype=np.float64)
        self._faces = np.ascontiguousarray(faces, dtype=np.int64)
        self._children = [Forked(functools.partial(_serve, self._vertices, piece))
                          for piece in np.array_split(self._faces, pieces)]
        self._built: dict[int, float] = {}  # each child's seconds to build its tree, once said
        self._here: Surface | None = None  # the whole surface, should a child fail
        self.samples = np.empty((0, 3))
        if samples:
            self.samples = sample_surface(np.take(self._vertices, self._faces, axis=0), samples, seed)

    @property
    def seconds(self) -> float:
        """How long the slowest piece's tree took to build (known once a distance is asked for)."""
        return max(self._built.values(), default=0.0)

    def distance(self, points: Array) -> Array:
        """:meth:`Surface.distance`, answered by the children."""
        points = np.ascontiguousarray(points, dtype=np.float64).reshape(-1, 3)
        if self._here is None:
            for child in self._children:
                child.send(points)
            answers = [self._answer(n) for n in range(len(self._children))]
            if all(answer is not None for answer in answers):
                return np.minimum.reduce(answers)
            start = time.perf_counter()
            self._here = Surface(self._vertices, self._faces)
            self._built = {0: time.perf_counter() - start}
        return self._here.distance(points)

    def _answer(self, n: int) -> Array | None:
        """Child ``n``'s next answer (after the time its build took, its first message); None
        where it has ended without one."""
        messages: list = []
        while len(messages) < (1 if n in self._built else 2):
            more = self._children[n].receive(timeout=None)
            if not more:
                return None
            messages += more
        if n not in self._built:
            self._built[n] = messages.pop(0)
        return messages[0]

    def close(self) -> None:
        """End the children."""
        for child in self._children:
            child.close()


def _serve(vertices: Array, faces: npt.NDArray[np.intp], pipe) -> None:
    """A :class:`ForkedSurface`'s child (``pipe`` its end of the pipe): build the tree of
    ``faces``, say how long it took, then answer each array of points sent with their
    distances to those triangles."""
    start = time.perf_counter()
    surface = Surface(vertices, faces)
    pipe.send(time.perf_counter() - start)
    while True:
        pipe.send(surface.distance(pipe.recv()))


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


