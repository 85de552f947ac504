"""An isometric design that uses every geodesic.

Eq. 4 takes one geodesic and scales the whole boundary by two factors. Here every
station of the target has its own geodesic, measured with one solver build and a
query each (:func:`kiri_inverse.inverse.curves.geodesics`):

- each ribbon keeps its length: the precursor's half-width at a station is half the
  station's geodesic;
- the boundary ribbon keeps its length locally: between two neighbouring stations the
  precursor's boundary is exactly as long as the target's (``ds``), so the stations'
  spacing in the precursor is ``du = sqrt(ds^2 - dh^2)``, ``dh`` the change of the
  half-width; the same from the outermost stations to the sheet's ends on the axis;
- where both cannot hold, because the geodesics change faster than the boundary allows
  (``|dh| > ds``; not so on the shipped targets, whose steps reach 0.99999 of the arc
  at most, at their ends), the boundary keeps its length and the half-widths are the nearest to the geodesics' in least
  squares with ``|dh| <= ds`` (a small convex problem): those ribbons are shorter than
  their geodesics;
- ``eps_re`` is the ratio of the ends' separations, target over precursor, less one.

The target is taken as mirror-symmetric about the xz plane (as :func:`orient` checks).
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import cached_property

import numpy as np
import numpy.typing as npt

from ..core import sqp
from ..core.geometry import polyline_length, upper_half
from ..core.numeric import one_blas_thread
from ..errors import InfeasibleError
from ..mesh.orient import Target
from .curves import geodesics
from .eq4 import Precursor

__all__ = ["Stations", "map_isometric", "measure_stations", "precursor_from_lengths"]

Array = npt.NDArray[np.float64]

#: Steps :func:`_half_width_steps`' quadratic program may take (it takes one).
HALF_WIDTH_ITERATIONS = 40


@dataclass(frozen=True)
class Stations:
    """The target's stations and their geodesics (design frame, mm).

    Attributes
    ----------
    x : (n,) float
        The stations, evenly across the target.
    lengths, chords : (n,) float
        Each station's geodesic length and chord.
    arcs : (n + 1,) float
        The target's upper boundary's arc length from its left end to the first station,
        between neighbouring stations, and from the last to its right end.
    span : float
        The target's extent along x.
    """

    x: Array
    lengths: Array
    chords: Array
    arcs: Array
    span: float


def measure_stations(target: Target, stations: int | None = None) -> Stations:
    """Measure ``stations`` geodesics evenly across the target (default 120, the same at
    any scale, so that the design scales with the target) with one solver build.

    Raises
    ------
    InfeasibleError
        When a geodesic is no longer than its chord (flat there).
    """
    boundary = target.boundary
    x0, x1 = boundary[:, 0].min(), boundary[:, 0].max()
    count = stations or 120
    xs = np.linspace(x0, x1, count + 2)[1:-1]
    paths = geodesics(target, xs)
    lengths = np.array([polyline_length(p) for p in paths])
    chords = np.array([np.linalg.norm(p[-1] - p[0]) for p in paths])
    if np.any(lengths <= chords * (1 + 1e-6)):
        flat = xs[lengths <= chords * (1 + 1e-6)]
        raise InfeasibleError(f"the target is flat at x = {flat[0]:.2f} mm: a geodesic no longer than its chord")
    # Arc length of the target's upper boundary up to each station and to the right end.
    upper = upper_half(boundary)
    arc = np.concatenate([[0.0], np.cumsum(np.linalg.norm(np.diff(upper, axis=0), axis=1))])
    at = np.interp(xs, upper[:, 0], arc)  # the upper half runs monotonically in x here
    arcs = np.diff(np.concatenate([[0.0], at, [arc[-1]]]))
    return Stations(x=xs, lengths=lengths, chords=chords, arcs=arcs, span=float(x1 - x0))


def precursor_from_lengths(stations: Stations, lengths: Array) -> Precursor:
    """The precursor whose ribbons at the ``stations`` are ``lengths`` long and whose
    boundary is as long as the target's between neighbouring stations (design frame,
    centred like Gamma)."""
    ds = stations.arcs
    dh = _half_width_steps(np.asarray(lengths, dtype=float) / 2.0, ds)
    du = np.sqrt(np.maximum(ds**2 - dh**2, 0.0))
    u = np.concatenate([[0.0], np.cumsum(du)])
    top = np.column_stack([u, np.concatenate([[0.0], np.cumsum(dh)])])
    top[-1, 1] = 0.0
    loop = np.vstack([top[::-1], (top * [1, -1])[1:-1]])  # counter-clockwise from the right end
    loop = loop - 0.5 * (loop.min(axis=0) + loop.max(axis=0))
    eps_re = stations.span / u[-1] - 1.0
    widest = int(np.argmax(stations.chords))
    return Precursor(
        boundary=loop,
        eta_x=float(1.0 / (1.0 + eps_re)),
        eta_y=float(lengths[widest] / stations.chords[widest]),
        eps_re=float(eps_re),
    )


def map_isometric(target: Target, stations: int | None = None) -> Precursor:
    """The isometric precursor of a target (design frame, centred like Gamma): each ribbon
    as long as its station's geodesic (``stations`` of them, see :func:`measure_stations`).

    Raises
    ------
    InfeasibleError
        When a geodesic is no longer than its chord (flat there).
    """
    measured = measure_stations(target, stations)
    return precursor_from_lengths(measured, measured.lengths)


@dataclass(frozen=True)
class _HalfWidths:
    """:func:`_half_width_steps`' least squares as a problem for
    :func:`kiri_inverse.core.sqp.minimize`: the steps ``dh`` whose half-widths
    ``below @ dh`` come nearest ``wanted``, summing to 0, each within ``[-ds, ds]``."""

    wanted: Array
    ds: Array

    @property
    def scale(self) -> float:
        """The gradient's scale: its size where the half-widths are off by their own size.
        (The steps clipped to the arcs, the start, can be stationary but for the ends'
        condition: their gradient, 1e-13, is no scale.)"""
        return 2.0 * float(np.abs(self.wanted).sum())

    @cached_property
    def below(self) -> Array:
        n = len(self.wanted)
        return np.tril(np.ones((n, n + 1)))  # half-width at station i = sum of the steps before it

    @cached_property
    def bounds(self) -> Array:
        return np.vstack([-np.eye(len(self.ds)), np.eye(len(self.ds))])

    def at(self, dh: Array) -> sqp.Point:
        error = self.below @ dh - self.wanted
        return sqp.Point(float(error @ error), 2.0 * self.below.T @ error, np.array([dh.sum()]),
                         np.ones((1, len(dh))), np.concatenate([self.ds - dh, self.ds + dh]), self.bounds)

    def hessian(self, dh: Array, point: sqp.Point, y: Array, z: Array) -> Array:
        return 2.0 * self.below.T @ self.below  # the constraints are linear


def _half_width_steps(wanted: Array, ds: Array) -> Array:
    """Steps ``dh`` (``n + 1``) of the half-width from the left end through the ``n``
    stations to the right end: the half-widths ``cumsum(dh)`` nearest ``wanted`` in least
    squares, each step no longer than the boundary's arc ``ds`` there, the ends at 0.

    Where the wanted half-widths never change faster than the arc, they are the answer;
    elsewhere the convex quadratic program is solved by :func:`kiri_inverse.core.sqp.minimize`
    from the steps clipped to the arcs (an active set: exact, in one step in each of the
    vase's tuning's 81 solves that need it).
    """
    steps = np.diff(np.concatenate([[0.0], wanted, [0.0]]))
    if np.all(np.abs(steps) <= ds):
        return steps
    with one_blas_thread():  # small dense factorizations
        result = sqp.minimize(_HalfWidths(wanted, ds), np.clip(steps, -ds, ds), HALF_WIDTH_ITERATIONS)
    if not result.success:
        raise InfeasibleError(f"the isometric precursor cannot be found: its least squares did not converge in "
                              f"{HALF_WIDTH_ITERATIONS} steps")
    # A step held at its arc is the arc exactly: the boundary then runs straight across x
    # (its du = sqrt(ds^2 - dh^2) is 0), where a step within roundoff of it would leave a
    # du of sqrt(2 ds 1e-16), some 1e-8 mm, and a straight end some 1e-7 mm out of true.
    at_top, at_bottom = result.z[: len(ds)] > 0.0, result.z[len(ds):] > 0.0  # the bounds dh <= ds, dh >= -ds
    return np.where(at_top, ds, np.where(at_bottom, -ds, np.clip(result.x, -ds, ds)))
