"""The affine forward model of MODEL.md section 5.

Given a precursor boundary Gamma^P, the ribbon stations ``u`` and a strain ``eps``:

- the sheet maps ``x -> (1 + eps) x`` and ``y -> r y`` about its centre, with one ``r``
  for the whole sheet such that the boundary keeps its perimeter;
- every ribbon buckles into the elastica of modulus ``k(r)``; the ribbon at ``u``
  has the flat length ``L(u)``, the chord of Gamma^P there, and rises ``A = k L / K``;
- it tilts by ``a`` from the sheet plane with ``cos a = -(dA/du) / (df/du)``,
  ``f = (1 + eps) u`` (the ribbon is a geodesic: its normal at the midpoint is the
  surface normal), and lies at ``P(s) = (f + w cos a, y_c + y(s), w sin a)``; where that
  would lay it past the stretched outline in the top view (the short ribbons at a round
  end), it is tilted up until it meets the outline.

The surface is the ribbons joined row to row, closed at the two ends of the sheet
by fans to the boundary's extreme points.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import numpy.typing as npt

from ..core.elastica import modulus_from_chord_ratio, ribbon, rise
from ..core.geometry import (
    axis_run,
    chords,
    in_intervals,
    perimeter,
    perimeter_preserving_scale,
    rows_to_mesh,
    signed_area,
    widths,
)
from ..defaults import MIN_STRAIN, RIBBON_SAMPLES
from ..errors import InfeasibleError, OptionError

__all__ = ["Predicted", "close_ends", "forward", "place_ribbons", "pop_signs", "strain_limit", "tilt_bounds"]

Array = npt.NDArray[np.float64]

#: The most points of the outline that :func:`tilt_bounds` measures against.
OUTLINE_POINTS = 1024


@dataclass(frozen=True)
class Path:
    """The way a model that follows the stretch step by step took to its shape (the fe
    model's): at each converged step from the flat sheet, the strain, the reaction
    between the clamps (N), which ribbons are still flat (rise below ``FLAT_RISE`` of their
    length; ``(n, q)``, in the order of the stations) and the sag of the upper edge's
    middle below the line between the outermost ribbons' upper roots (mm; negative: that
    edge is still concave there; nan at the flat start)."""

    strains: Array
    forces: Array
    flat: npt.NDArray[np.bool_]
    sags: Array

    def critical_strain(self) -> float:
        """The strain at which the upper edge turns straight (its sag crosses 0), linearly
        interpolated between steps.

        Raises
        ------
        InfeasibleError
            When the sag does not cross 0 along the path.
        """
        crossing = np.flatnonzero((self.sags[:-1] < 0.0) & (self.sags[1:] >= 0.0))
        if not crossing.size:
            raise InfeasibleError("the upper edge does not turn straight along the path")
        i = crossing[0]
        s0, s1 = self.sags[i], self.sags[i + 1]
        return float(self.strains[i] + (self.strains[i + 1] - self.strains[i]) * -s0 / (s1 - s0))

    def flat_at(self, strain: float) -> int:
        """How many ribbons are still flat at the last step not past ``strain``."""
        return int(self.flat[np.searchsorted(self.strains, strain + 1e-12) - 1].sum())


@dataclass(frozen=True)
class Predicted:
    """The predicted 3D shape of a stretched precursor (design frame, mm).

    Attributes
    ----------
    vertices : (n, 3) float
    faces : (m, 3) int
    stations : (q,) float
        The ribbons' stations ``u`` in the precursor, from its centre.
    lengths : (q,) float
        Each ribbon's flat length ``L``.
    rises : (q,) float
        Each ribbon's midpoint rise ``A``.
    tilts : (q,) float
        Each ribbon's tilt ``a`` from the sheet plane (radians).
    backbone : (q, 3) float
        The ribbons' midpoints.
    ribbons : (q, s, 3) float
        The points of each ribbon, from its end at low y to the one at high y.
    k, r, eps : float
        The common modulus, chord ratio and the strain.
    moduli : (q,) float
        Each ribbon's modulus (all ``k`` in the affine model).
    force : float or None
        The reaction between the clamps (N) in the mechanics model: the derivative of its
        minimum energy with respect to their separation; None in the affine model, which
        has no energy.
    pops : (q,) float or None
        The side each ribbon pops to: +1 up, -1 down (None: all up).
    snaps : (b,) float or None
        The fe model's strains where its static path stopped, or where its shape at the
        strain asked was no stable equilibrium, and a damped transient carried the sheet
        on to a new one (where the sheet snaps); None in the models that follow no path.
    path : Path or None
        The fe model's path to the shape; None in the models that follow no path.
    stability : float or None
        The fe model's lowest eigenvalue of the sheet's tangent stiffness at the shape, the
        grip held (:meth:`kiri_inverse.forward.fe._Model.lowest_eigenvalues`): below 0
        where the shape is no stable equilibrium, which a sheet leaves for another at the
        least disturbance; None in the other models.
    """

    vertices: Array
    faces: npt.NDArray[np.intp]
    stations: Array
    lengths: Array
    rises: Array
    tilts: Array
    backbone: Array
    ribbons: Array
    k: float
    r: float
    eps: float
    moduli: Array
    force: float | None = None
    pops: Array | None = None
    snaps: Array | None = None
    path: Path | None = None
    stability: float | None = None

    @property
    def stable(self) -> bool | None:
        """Whether the shape is a stable equilibrium (its :attr:`stability` above zero);
        None where the model does not say."""
        return None if self.stability is None else self.stability > 0.0

    @property
    def buckled(self) -> npt.NDArray[np.bool_]:
        """Which ribbons have buckled: a rise at least ``FLAT_RISE`` of their length."""
        from ..defaults import FLAT_RISE

        return np.abs(self.rises) >= FLAT_RISE * self.lengths

    def off_branch(self) -> tuple[npt.NDArray[np.intp], npt.NDArray[np.intp]]:
        """The ribbons not on the branch they were meant for: those buckled (rise at least
        ``FLAT_RISE`` of their length) to the other side than ``pops`` says, and those not
        in their first mode (their largest distance from the line between their ends lies
        away from their middle: an S, a double bow). Indices into ``stations``; the affine
        and the mechanics models put every ribbon on its branch by construction, a
        simulation need not."""
        buckled = self.buckled
        seeds = np.ones(len(self.rises)) if self.pops is None else np.asarray(self.pops)
        against = np.flatnonzero(buckled & (np.sign(self.rises) != np.sign(seeds)))
        ends = self.ribbons[:, [0], :], self.ribbons[:, [-1], :]
        chord = ends[1] - ends[0]
        along = np.sum((self.ribbons - ends[0]) * chord, axis=2, keepdims=True) / np.sum(chord**2, axis=2, keepdims=True)
        away = np.linalg.norm(self.ribbons - ends[0] - along * chord, axis=2)
        middle = away[:, away.shape[1] // 2]
        higher = np.flatnonzero(buckled & (middle < 0.9 * away.max(axis=1)))
        return against, higher


def pop_signs(pop: str, count: int) -> Array:
    """One sign per ribbon from a pop pattern of ``+`` and ``-``, repeated along the ribbons."""
    if not pop or set(pop) - {"+", "-"}:
        raise OptionError(f"{pop!r} must be + and - signs", parameter="pop")
    return np.resize(np.array([1.0 if c == "+" else -1.0 for c in pop]), count)


def place_ribbons(
    f: Array, y_mid: Array, lengths: Array, moduli: Array, cos_tilt: Array, pop: Array, samples: int,
    outline: Array,
) -> tuple[Array, Array, Array, Array]:
    """Lay each ribbon in its tilted plane (MODEL.md section 3), within the sheet's outline.

    Ribbon ``i``, its chord's midpoint at ``(f, y_mid, 0)``, of flat length ``L`` and modulus
    ``k``, lies at ``P(s) = (f + w cos a, y_mid + y(s), pop w sin a)``. Its top view must
    stay inside the stretched ``outline (n, 2)`` (the ribbon is held by the boundary
    ribbon, which it cannot cross): where the geodesic tilt would lay it past the outline
    (the short ribbons at a round end, whose length changes fastest), it is tilted up
    until its top view meets the outline (:func:`tilt_bounds`). Returns its points
    ``(q, samples, 3)``, the midpoints (the backbone, ``(q, 3)``), the rises ``A`` and the
    tilts' cosines used.
    """
    _, y1, w1 = ribbon(1.0, np.maximum(moduli, 1e-6), samples)  # a unit ribbon per modulus, (q, samples)
    length = lengths[:, None]
    towards_high, towards_low = tilt_bounds(f, y_mid[:, None] + length * y1, length * w1, outline)
    cos_tilt = np.clip(cos_tilt, -towards_low, towards_high)
    sin_tilt = np.sqrt(np.clip(1.0 - cos_tilt**2, 0.0, None))
    rows = np.stack(
        [
            f[:, None] + length * w1 * cos_tilt[:, None],
            y_mid[:, None] + length * y1,
            (pop[:, None] * length) * w1 * sin_tilt[:, None],
        ],
        axis=-1,
    )
    amplitude = rise(lengths, moduli)
    backbone = np.column_stack([f + amplitude * cos_tilt, y_mid, pop * amplitude * sin_tilt])
    return rows, backbone, amplitude, cos_tilt


def tilt_bounds(f: Array, y: Array, w: Array, outline: Array) -> tuple[Array, Array]:
    """The largest ``|cos a|`` that keeps each ribbon's top view inside ``outline``, leaning
    towards +x and towards -x.

    Ribbon ``i``'s point ``j`` is at ``(f_i + w_ij cos a, y_ij)`` in the top view
    (``w >= 0``): it stays inside while ``w_ij |cos a|`` is at most the distance from
    ``(f_i, y_ij)`` along x to the outline's nearest crossing of the line ``Y = y_ij`` on
    that side. Points with ``w = 0`` (the ribbon's ends, on the outline) set no bound. A
    dense outline (a large target's boundary) is taken at every few points, at most
    ``OUTLINE_POINTS``: the curve between moves by a sagitta far below a micrometre. The
    points whose level an edge crosses are found by :func:`~kiri_inverse.core.geometry.in_intervals`,
    not by measuring every edge against every point.
    """
    start = outline[:: -(-len(outline) // OUTLINE_POINTS)]
    end = np.roll(start, -1, axis=0)
    span = float(np.ptp(start[:, 0]))
    ribbon, point = np.nonzero(w > 1e-9 * span)  # the lifted points
    levels = y[ribbon, point]
    # Edge e is crossed by the levels in [min y, max y) of its ends.
    edge, crossing = in_intervals(levels, np.minimum(start[:, 1], end[:, 1]), np.maximum(start[:, 1], end[:, 1]))
    i, level, lift = ribbon[crossing], levels[crossing], w[ribbon[crossing], point[crossing]]
    a, b = start[edge], end[edge]
    x = a[:, 0] + (level - a[:, 1]) / (b[:, 1] - a[:, 1]) * (b[:, 0] - a[:, 0])  # where they cross
    bounds = np.ones((2, len(f)))
    for side, sign in enumerate((1.0, -1.0)):
        reach = sign * (x - f[i])
        room = np.where(reach >= -1e-9 * span, np.maximum(reach, 0.0), np.inf)
        np.minimum.at(bounds[side], i, room / lift)
    return bounds[0], bounds[1]


def strain_limit(boundary: Array) -> float:
    """The largest strain a precursor takes: where its boundary turns straight.

    ``eps_lim = (half perimeter) / (length along x) - 1``, for a boundary ``(n, 2)``
    whose extent along x is run over twice (a shape with one width per station).
    """
    return perimeter(boundary) / axis_run(boundary, 0) - 1.0


def forward(
    boundary: Array,
    stations: Array,
    eps: float,
    centre: Array | None = None,
    samples: int = RIBBON_SAMPLES,
    pop: npt.ArrayLike | None = None,
) -> Predicted:
    """Predict the shape of a precursor stretched by ``eps`` along x.

    Parameters
    ----------
    boundary : (n, 2) float
        Gamma^P (mm).
    stations : (q,) float
        x of the ribbons' centre lines, in the same frame as ``boundary``.
    eps : float
        Uniaxial strain.
    centre : (2,) float, optional
        The point the stretch is measured from; default the centre of the
        boundary's bounding box.
    samples : int
        Points along each ribbon.
    pop : (q,) float, optional
        +1 where a ribbon pops up (towards +z), -1 where it pops down (the bistable
        state, mirrored through the sheet's plane); default all up.

    Raises
    ------
    InfeasibleError
        When ``eps`` is not positive or passes the precursor's limit (boundary straight).
    """
    boundary = np.asarray(boundary, dtype=float)
    if centre is None:
        centre = 0.5 * (boundary.min(axis=0) + boundary.max(axis=0))
    loop = boundary - centre
    stations = np.asarray(stations, dtype=float)
    order = np.argsort(stations)
    u = stations[order] - centre[0]
    pop = np.ones(len(u)) if pop is None else np.sign(np.asarray(pop, dtype=float))[order]
    stretch = 1.0 + eps
    r = perimeter_preserving_scale(loop, stretch, fixed_axis=0) if eps >= MIN_STRAIN else float("nan")
    if not 0.0 < r < 1.0:
        raise InfeasibleError(
            f"strain {eps:.4g} is outside what this precursor takes: [{MIN_STRAIN:g}, {strain_limit(loop):.4g})"
            " (at the limit its boundary is straight)"
        )
    k = modulus_from_chord_ratio(r)
    x_low, x_high = loop[:, 0].min(), loop[:, 0].max()
    inside = (u > x_low) & (u < x_high)
    u, pop = u[inside], pop[inside]
    span = x_high - x_low
    low, high = chords(loop, u)
    length = high - low
    # dL/du by central differences, one-sided where the station is near an end.
    ahead = np.minimum(u + 1e-6 * span, x_high - 1e-12 * span)
    behind = np.maximum(u - 1e-6 * span, x_low + 1e-12 * span)
    slope = (widths(loop, ahead) - widths(loop, behind)) / (ahead - behind)
    cos_tilt = np.clip(-rise(slope, k) / stretch, -1.0, 1.0)
    moduli = np.full(len(u), k)
    deformed = loop * [stretch, r]
    rows, backbone, amplitude, cos_tilt = place_ribbons(stretch * u, r * 0.5 * (low + high), length, moduli,
                                                        cos_tilt, pop, samples, deformed)
    vertices, faces = close_ends(rows, u, loop, deformed, samples)
    return Predicted(
        vertices=vertices,
        faces=faces,
        stations=u,
        lengths=length,
        rises=pop * amplitude,
        tilts=np.arccos(cos_tilt),
        backbone=backbone,
        ribbons=rows,
        k=k,
        r=r,
        eps=float(eps),
        moduli=moduli,
        pops=pop,
    )


def close_ends(
    rows: Array, stations: Array, loop: Array, deformed: Array, samples: int
) -> tuple[Array, npt.NDArray[np.intp]]:
    """Mesh the ribbon rows, closed at each end of the sheet by its boundary there.

    ``loop`` is the precursor boundary and ``deformed`` the same points after the
    stretch (in z = 0); ``stations`` the ribbons' x in the precursor. A straight end (a
    rectangle's side) is the boundary ribbon across it, straight between its deformed
    ends. Any other end is the part of the sheet beyond the outermost ribbon: its
    deformed boundary is joined to that ribbon by a fan from the boundary's extreme point.
    Either way round a loop may run; the fans take it counter-clockwise.
    """
    if signed_area(loop) < 0:
        loop, deformed = loop[::-1], deformed[::-1]
    span = float(np.ptp(loop[:, 0]))
    caps: list[Array | None] = []
    for x_end in (loop[:, 0].min(), loop[:, 0].max()):
        on_end = np.abs(loop[:, 0] - x_end) <= 1e-9 * span
        if np.ptp(loop[on_end, 1]) > 1e-6 * span:
            side = deformed[on_end]
            low, high = side[np.argmin(loop[on_end, 1])], side[np.argmax(loop[on_end, 1])]
            t = np.linspace(0.0, 1.0, samples)[:, None]
            caps.append(np.column_stack([low + t * (high - low), np.zeros(samples)]))
        else:
            caps.append(None)
    stack = [cap[None] for cap in caps[:1] if cap is not None] + [rows]
    stack += [cap[None] for cap in caps[1:] if cap is not None]
    grid = np.concatenate(stack)
    vertices, faces = rows_to_mesh(grid, None, None)
    vertices, faces = [vertices], [faces]
    count = len(vertices[0])
    q, s = grid.shape[:2]
    for end, cap in enumerate(caps):
        if cap is not None:
            continue
        # The boundary beyond the outermost ribbon, in the loop's counter-clockwise order.
        edge_x = stations[0] if end == 0 else stations[-1]
        beyond = loop[:, 0] < edge_x - 1e-9 * span if end == 0 else loop[:, 0] > edge_x + 1e-9 * span
        index = np.flatnonzero(beyond)
        if len(index):
            gap = np.flatnonzero(np.diff(index) > 1)
            index = np.roll(index, -(gap[0] + 1)) if len(gap) else index
        run = deformed[index]
        row = np.arange(s) if end == 0 else np.arange(s)[::-1] + (q - 1) * s
        if not len(run):  # nothing beyond: a fan from the middle of the outermost ribbon's ends
            outer = grid[0 if end == 0 else -1]
            apex = np.append(0.5 * (outer[0, :2] + outer[-1, :2]), 0.0)
            after, before = np.empty((0, 2)), np.empty((0, 2))
        else:
            tip = int(np.argmin(loop[index, 0]) if end == 0 else np.argmax(loop[index, 0]))
            apex = np.append(run[tip], 0.0)
            after, before = run[tip + 1 :], run[:tip]
        points = np.concatenate([after, before])
        chain = np.concatenate([count + 1 + np.arange(len(after)), row,
                                count + 1 + len(after) + np.arange(len(before))])
        vertices += [apex[None], np.column_stack([points, np.zeros(len(points))])]
        faces.append(np.column_stack([np.full(len(chain) - 1, count), chain[:-1], chain[1:]]))
        count += 1 + len(points)
    return np.concatenate(vertices), np.concatenate(faces).astype(np.intp)
